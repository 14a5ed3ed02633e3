"""NumPy: ``idm2r_model.py``, numpy only, every function on arrays of shape (..., 2)."""

from __future__ import annotations

from sympy.printing.numpy import NumPyPrinter

from .model import BASE_NAMES, Exportable
from .printing import body, header_lines, number, state_used, value_comment
from .symbolic import functions

_ARGS = {"q": "q", "qd": "qd", "qdd": "qdd"}


def source(model: Exportable) -> str:
    printer = NumPyPrinter({"fully_qualified_modules": True})
    values = model.values()
    lines = ['"""' + header_lines(model)[0], *header_lines(model)[1:], ""]
    lines += [
        "Every function takes q, qd, qdd as arrays of shape (..., 2) (any leading shape, broadcast",
        'together) and returns (..., 2) or (..., 2, n)."""',
        "",
        "import numpy",
        "",
        "# The values, SI units.",
    ]
    lines += [f"{n} = {number(v)}  # {value_comment(n, v)}" for n, v in values.items()]
    lines += [f"K = numpy.array([{', '.join(BASE_NAMES)}])  # the base parameters, Γ = W K", ""]
    for f in functions():
        rows, cols = f.shape
        args = ", ".join(_ARGS[i] for i in f.inputs)
        lines += ["", f"def {f.name}({args}):", f'    """{f.doc[0].upper() + f.doc[1:]}."""']
        for v in f.inputs:
            lines.append(f"    {v} = numpy.asarray({v}, dtype=float)")
        lines.append(f"    lead = numpy.broadcast_shapes({', '.join(f'{v}.shape[:-1]' for v in f.inputs)})")
        lines += [f"    {v} = {v[:-1]}[..., {int(v[-1]) - 1}]" for v in state_used(f)]
        shared, entries = body(f, printer.doprint)
        lines += [f"    {t} = {code}" for t, code in shared]
        lines.append("    out = numpy.empty(lead + " + (f"({rows},))" if cols == 1 else f"({rows}, {cols}))"))
        for k, code in enumerate(entries):
            index = f"{k}" if cols == 1 else f"{k // cols}, {k % cols}"
            lines.append(f"    out[..., {index}] = {code}")
        lines.append("    return out")
    return "\n".join(lines) + "\n"


def files(model: Exportable) -> dict[str, str]:
    return {"idm2r_model.py": source(model)}

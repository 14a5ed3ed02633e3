"""C99: ``idm2r.h`` and ``idm2r.c``. No allocation, no state: every function reads its inputs and
writes its output array, the numbers are local constants. ``gcc -std=c99 -Wall -Werror`` compiles it."""

from __future__ import annotations

from sympy.printing.c import C99CodePrinter

from .model import BASE_NAMES, Exportable
from .printing import body, header_lines, number, state_used, used, value_comment
from .symbolic import Function, functions

_ARG = {"q": "const double q[2]", "qd": "const double qd[2]", "qdd": "const double qdd[2]"}


def _signature(f: Function) -> str:
    n = f.shape[0] * f.shape[1]
    args = [_ARG[i] for i in f.inputs] + [f"double {f.output}[{n}]"]
    return f"void idm2r_{f.name}({', '.join(args)})"


def _shape_doc(f: Function) -> str:
    rows, cols = f.shape
    if cols == 1:
        return f"{f.output}[2]: joint 1, joint 2"
    return (
        f"{f.output}[{rows * cols}]: {rows} x {cols}, row-major ({f.output}[i*{cols} + j] is row i, column j)"
    )


def header(model: Exportable) -> str:
    lines = ["/*", *(f" * {line}" for line in header_lines(model)), " *"]
    lines += [" * Inputs q, qd, qdd: double[2] (rad, rad/s, rad/s²), joint 1 then joint 2.", " */"]
    lines += ["#ifndef IDM2R_H", "#define IDM2R_H", ""]
    for f in functions():
        lines += [f"/* {f.doc}; {_shape_doc(f)}. */", _signature(f) + ";", ""]
    lines += [
        f"/* The base parameters K[{len(BASE_NAMES)}] = ({', '.join(BASE_NAMES)}): tau = W K. */",
        f"void idm2r_K(double K[{len(BASE_NAMES)}]);",
        "",
        "#endif /* IDM2R_H */",
        "",
    ]
    return "\n".join(lines)


def source(model: Exportable) -> str:
    printer = C99CodePrinter()
    values = model.values()
    lines = ["/*", *(f" * {line}" for line in header_lines(model)), " */", "", "#include <math.h>", ""]
    lines += ['#include "idm2r.h"', ""]
    for f in functions():
        lines += [f"/* {f.doc}. */", _signature(f), "{"]
        for name in used(f):
            lines.append(
                f"    const double {name} = {number(values[name])};"
                f"  /* {value_comment(name, values[name])} */"
            )
        lines += [f"    const double {v} = {v[:-1]}[{int(v[-1]) - 1}];" for v in state_used(f)]
        shared, entries = body(f, printer.doprint)
        lines += [f"    const double {t} = {code};" for t, code in shared]
        lines += [f"    {f.output}[{k}] = {code};" for k, code in enumerate(entries)]
        lines += ["}", ""]
    lines += [f"void idm2r_K(double K[{len(BASE_NAMES)}])", "{"]
    lines += [f"    K[{k}] = {number(model.base[n])};  /* {n} */" for k, n in enumerate(BASE_NAMES)]
    lines += ["}", ""]
    return "\n".join(lines)


def files(model: Exportable) -> dict[str, str]:
    return {"idm2r.h": header(model), "idm2r.c": source(model)}

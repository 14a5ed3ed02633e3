"""MATLAB and Octave: one function file per function (``idm2r_idm.m``...), on one state (column or
row vectors of 2) -- or on N states as N x 2 matrices, row by row."""

from __future__ import annotations

from sympy.printing.octave import OctaveCodePrinter

from .model import BASE_NAMES, Exportable
from .printing import body, header_lines, number, state_used, used, value_comment
from .symbolic import Function, functions


def _file(f: Function, model: Exportable) -> str:
    printer = OctaveCodePrinter({"inline": True})
    values = model.values()
    rows, cols = f.shape
    args = ", ".join(f.inputs)
    shape = "N x 2" if cols == 1 else f"N x {rows * cols} (each row: the {rows} x {cols} matrix, row-major)"
    lines = [f"function out = idm2r_{f.name}({args})"]
    lines += [
        f"% IDM2R_{f.name.upper()} {f.doc}.",
        f"%   {args}: vectors of 2 (one state) or N x 2 matrices.",
    ]
    lines += [f"%   Returns {shape}; one state gives a column of 2" + ("." if cols == 1 else " x n matrix.")]
    lines += [f"%   {line}" for line in header_lines(model)]
    for n in used(f):
        lines.append(f"  {n} = {number(values[n])};  % {value_comment(n, values[n])}")
    for v in f.inputs:
        lines.append(f"  {v} = reshape({v}, [], 2);  % one row per state")
    lines += [f"  {v} = {v[:-1]}(:, {v[-1]});" for v in state_used(f)]
    lines.append(f"  n = size({f.inputs[0]}, 1);")
    shared, entries = body(f, printer.doprint)
    lines += [f"  {t} = {code};" for t, code in shared]
    lines.append(f"  out = zeros(n, {rows * cols});")
    lines += [f"  out(:, {k + 1}) = {code};" for k, code in enumerate(entries)]
    if cols == 1:
        lines.append("  if n == 1, out = out(:); end")
    else:
        lines.append(f"  if n == 1, out = reshape(out, {cols}, {rows}).'; end")
    lines += ["end", ""]
    return "\n".join(lines)


def files(model: Exportable) -> dict[str, str]:
    out = {f"idm2r_{f.name}.m": _file(f, model) for f in functions()}
    k = "; ".join(number(model.base[n]) for n in BASE_NAMES)
    out["idm2r_K.m"] = (
        "function K = idm2r_K()\n"
        f"% IDM2R_K The base parameters ({', '.join(BASE_NAMES)}), a column: tau = W K.\n"
        f"  K = [{k}];\nend\n"
    )
    return out

"""What the export costs and what its code runs at, printed: ``python -m tests.benchmarks.export
[--samples N] [--repeat R] [--json]``.

Figures: the time to write each format for the default arm (best of R, the derivation already cached,
and once cold in a fresh interpreter for the first format); the exported NumPy ``idm`` against
``dynamics.idm`` in ns per sample on N random states; the exported C ``idm2r_idm`` compiled with -O2, in
ns per state, called in a C loop. Run it on a quiet machine: other processes change every figure.
"""

from __future__ import annotations

import argparse
import ctypes
import importlib.util
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from dynamics import Params, idm
from dynamics.export import FORMATS, Exportable, write
from tests.benchmarks import results as recorded

_LOOP = """
#include "idm2r.h"
void loop(int n, const double *q, const double *qd, const double *qdd, double *tau)
{ for (int i = 0; i < n; ++i) idm2r_idm(q + 2*i, qd + 2*i, qdd + 2*i, tau + 2*i); }
"""


def best(f, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def cold_seconds() -> float:
    """A fresh interpreter: import, derive and write the C files once."""
    code = (
        "import time, tempfile, pathlib; t0 = time.perf_counter();"
        "from dynamics import Params; from dynamics.export import Exportable, write;"
        "write(Exportable.from_params(Params()), 'c', pathlib.Path(tempfile.mkdtemp()));"
        "print(time.perf_counter() - t0)"
    )
    root = Path(__file__).resolve().parents[2]
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=root, check=True)
    return float(out.stdout.strip())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--samples", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    a = ap.parse_args(argv)
    p, model = Params(), Exportable.from_params(Params())
    rng = np.random.default_rng(0)
    q, qd, qdd = (np.ascontiguousarray(rng.uniform(-3, 3, (a.samples, 2))) for _ in range(3))
    figures: dict[str, float] = {"cold_first_export_s": cold_seconds()}
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        write(model, "c", out / "warm-up")  # the derivation runs once here, cached after
        for fmt in FORMATS:
            figures[f"write_{fmt}_ms"] = 1e3 * best(lambda fmt=fmt: write(model, fmt, out / fmt), a.repeat)
        spec = importlib.util.spec_from_file_location("idm2r_model", out / "numpy" / "idm2r_model.py")
        assert spec is not None and spec.loader is not None
        exported = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(exported)
        n = a.samples
        figures["dynamics_idm_ns"] = 1e9 * best(lambda: idm(q, qd, qdd, p), a.repeat) / n
        figures["numpy_idm_ns"] = 1e9 * best(lambda: exported.idm(q, qd, qdd), a.repeat) / n
        if shutil.which("gcc"):
            (out / "c" / "loop.c").write_text(_LOOP)
            lib = out / "c" / "libidm2r.so"
            subprocess.run(
                ["gcc", "-std=c99", "-O2", "-shared", "-fPIC", "-o", str(lib), "idm2r.c", "loop.c", "-lm"],
                cwd=out / "c", check=True,
            )  # fmt: skip
            c = ctypes.CDLL(str(lib))
            tau = np.zeros_like(q)
            ptr = lambda x: x.ctypes.data_as(ctypes.POINTER(ctypes.c_double))  # noqa: E731
            figures["c_idm_ns"] = (
                1e9 * best(lambda: c.loop(n, ptr(q), ptr(qd), ptr(qdd), ptr(tau)), a.repeat) / n
            )
    if a.json:
        print(json.dumps(figures, indent=2))
        return 0
    cold = figures["cold_first_export_s"]
    print(f"first export in a fresh interpreter (imports, derivation, C files): {cold:.2f} s")
    for fmt in FORMATS:
        print(f"write {fmt:7s} {figures[f'write_{fmt}_ms']:8.1f} ms (best of {a.repeat}, derivation cached)")
    print(f"Γ on {a.samples} states, ns per state (best of {a.repeat}):")
    print(f"  dynamics.idm        {figures['dynamics_idm_ns']:7.1f}")
    print(f"  exported NumPy idm  {figures['numpy_idm_ns']:7.1f}")
    if "c_idm_ns" in figures:
        print(f"  exported C (-O2)    {figures['c_idm_ns']:7.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("export", main))

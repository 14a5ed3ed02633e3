"""Runs a generated kernel over arrays of any leading shape: checked inputs, cache-sized chunks, threads.

Why chunks: a kernel is ~30 numpy operations; on 10^6 samples each would stream 8 MB through memory,
while on 8192 samples every temporary stays in the CPU cache, where an operation costs about half as
much. Why threads: numpy releases the GIL inside its loops, so chunks run on every core at once -- with
larger chunks, because each of the kernel's numpy calls hands the GIL over, and small chunks made two
threads slower than one. Small inputs (one state from a slider) skip both. ``DYNAMICS_THREADS=1`` turns
the threads off. ``python -m tests.benchmarks.kernels`` prints what each choice is worth on a machine.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from functools import cache

import numpy as np

from . import _kernels
from .arrays import Array, check_finite

CHUNK = 8192  # one thread: every temporary stays in the L2 cache
PARALLEL_CHUNK = 65536  # several threads: larger pieces, fewer hand-overs of the GIL between numpy calls
_PARALLEL_MIN = 2 * PARALLEL_CHUNK


@cache
def _pool() -> ThreadPoolExecutor | None:
    """One pool for the process, created on first large evaluation; None on a single core."""
    workers = int(os.environ.get("DYNAMICS_THREADS", min(os.cpu_count() or 1, 4)))
    return ThreadPoolExecutor(max_workers=workers, thread_name_prefix="dynamics") if workers > 1 else None


def evaluate(kernel: Callable[..., tuple], inputs: dict[str, Array], p: object) -> Array:
    """Evaluate ``kernel`` on the joint inputs and scatter its outputs into a new array.

    ``inputs`` are (..., 2) arrays (broadcast together, checked finite); the kernel receives their
    columns in order. Where each output goes is the kernel's generated layout (``_kernels.LAYOUTS``):
    the result has shape (..., *shape) and is zero where no output goes.
    """
    out_shape, slots = _kernels.LAYOUTS[kernel.__name__]  # read at call time: codegen runs on a stale file
    arrays = np.broadcast_arrays(*inputs.values())
    lead = arrays[0].shape[:-1]
    n = int(np.prod(lead, dtype=np.int64))
    out = np.zeros((n, *out_shape))
    flat = [a.reshape(n, 2) for a in arrays]

    def run(lo: int, hi: int) -> None:
        chunks = {name: f[lo:hi] for name, f in zip(inputs, flat, strict=True)}
        check_finite(chunks, lead, lo)  # before computing: no numpy warnings, a message that says where
        cols = [c[:, j] for c in chunks.values() for j in (0, 1)]
        for places, value in zip(slots, kernel(*cols, p), strict=True):
            for place in places:
                out[(slice(lo, hi), *place)] = value

    pool = _pool() if n >= _PARALLEL_MIN else None
    step = CHUNK if pool is None else PARALLEL_CHUNK
    bounds = [(lo, min(lo + step, n)) for lo in range(0, n, step)] or [(0, 0)]
    if pool is None:
        for lo, hi in bounds:
            run(lo, hi)
    else:
        for future in [pool.submit(run, lo, hi) for lo, hi in bounds]:
            future.result()
    return out.reshape(*lead, *out_shape)

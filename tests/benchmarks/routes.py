"""The two routes to Γ compared, printed: ``python -m tests.benchmarks.routes [--joints N] [--samples M]``.

1. Agreement: the largest relative difference ‖Γ_NE - Γ_Lagrange‖ / ‖Γ_Lagrange‖ between
   ``newton_euler.rnea`` and ``idm`` on M random states, with and without gravity and friction.
2. Cost: multiplications, additions and sin/cos of each route after common-subexpression elimination,
   for planar arms of 1 to N joints (``newton_euler.cost``; default N = 6).
3. Time: ns per state of the numpy recursion (written for reading, one numpy call per vector
   operation) beside the generated Lagrange kernel behind ``idm``, on M states.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from dynamics import Params, idm
from dynamics.model.newton_euler import rnea
from dynamics.model.newton_euler.cost import lagrange_cost, newton_euler_cost
from tests.benchmarks import results as recorded
from tests.benchmarks.kernels import best_ns_per_sample


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--joints", type=int, default=6, help="largest arm for the cost table (default 6)")
    ap.add_argument("--samples", type=int, default=10_000, help="random states (default 10000)")
    a = ap.parse_args(argv)
    if not 1 <= a.joints <= 8:
        ap.error(f"--joints must be from 1 to 8, got {a.joints}")
    if not 10 <= a.samples <= 10_000_000:
        ap.error(f"--samples must be from 10 to 10^7, got {a.samples}")
    rng = np.random.default_rng(0)
    n = a.samples
    q, qd, qdd = (
        rng.uniform(-np.pi, np.pi, (n, 2)),
        rng.uniform(-10, 10, (n, 2)),
        rng.uniform(-50, 50, (n, 2)),
    )
    p = Params()
    print(f"1. Newton–Euler vs Lagrange on {n} random states (|θ̇| <= 10 rad/s, |θ̈| <= 50 rad/s²)")
    for gravity in (True, False):
        for friction in (True, False):
            ne, lg = rnea(q, qd, qdd, p, gravity, friction), idm(q, qd, qdd, p, gravity, friction)
            rel = np.linalg.norm(ne - lg, axis=-1) / np.linalg.norm(lg, axis=-1)
            print(
                f"   gravity {gravity!s:5}  friction {friction!s:5}  max relative difference {rel.max():.2e}"
            )

    print("\n2. Cost of one Γ after CSE (planar arm of n joints, rotors and friction as in the note)")
    print(f"   {'n':>2}  {'Newton–Euler (recursive)':<30}{'Lagrange (closed form)':<30}")
    for joints in range(1, a.joints + 1):
        start = time.perf_counter()
        lg = lagrange_cost(joints)
        took = time.perf_counter() - start
        ne = newton_euler_cost(joints)
        print(f"   {joints:>2}  {ne!s:<30}{lg!s:<30}(closed form derived in {took:.1f} s)")
    print(
        "   The recursion adds the same work for each joint (O(n)); the closed form's H has n² entries\n"
        "   whose terms multiply, and C q̇ sums n³ Christoffel terms: its cost grows much faster."
    )

    print(f"\n3. Time per state on {n} states, best of 5")
    t_ne = best_ns_per_sample(lambda: rnea(q, qd, qdd, p), n, 5)
    t_lg = best_ns_per_sample(lambda: idm(q, qd, qdd, p), n, 5)
    print(f"   rnea (numpy recursion)     {t_ne:8.1f} ns")
    print(f"   idm (generated kernel)     {t_lg:8.1f} ns   (rnea / idm = {t_ne / t_lg:.1f})")
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("routes", main))

"""The Newton–Euler and Properties views in the real page: both routes and the properties, live.

A slider moves in the browser; the Newton–Euler tab's torque and its difference from the Lagrange
torque follow (the Lagrange one equal to ``dynamics.idm``, the Newton–Euler one to ``rnea``); the
Properties tab shows Ḣ − 2C antisymmetric with the current numbers, and the power balance holding
while a motion plays.
"""

from __future__ import annotations

import numpy as np

from app.theme import torque
from dynamics import Params, idm, power_balance, skew_test
from dynamics.model.newton_euler import recursion, rnea

from .test_page import move_slider, wait_for_text


def cell(page, quantity: str) -> str:
    return page.locator(f'[data-quantity="{quantity}"]').first.inner_text().strip()


def test_newton_euler_beside_lagrange_follows_a_slider(open_page):
    page = open_page()
    p = Params()
    page.get_by_role("tab", name="Newton–Euler").click()
    rest = np.zeros(2)
    wait_for_text(page, '[data-quantity="ne-Gamma1"]', torque(rnea(rest, rest, rest, p)[0]))
    move_slider(page, 0, 20)  # θ1 = 20°
    move_slider(page, 4, 6)  # θ̈1 = 3 rad/s²
    q, qd, qdd = np.deg2rad([20.0, 0.0]), np.zeros(2), np.array([3.0, 0.0])
    newton, lagrange = rnea(q, qd, qdd, p), idm(q, qd, qdd, p)
    for j in (1, 2):
        wait_for_text(page, f'[data-quantity="ne-Gamma{j}"]', torque(newton[j - 1]))
        wait_for_text(page, f'[data-quantity="lagrange-Gamma{j}"]', torque(lagrange[j - 1]))
        assert abs(float(cell(page, f"diff-Gamma{j}"))) < 1e-12
    # A row of the recursion: the moment that joint 2 transmits, in R2, with its unit.
    n2 = recursion(q, qd, qdd, p)["moment2"]
    assert cell(page, "ne-moment2") == f"= [0, 0, {torque(n2[2])}] N·m"
    assert page.locator("math").count() > 20  # the formulas, as MathML


def test_properties_show_the_skew_matrix_and_the_power_balance_live(open_page):
    page = open_page()
    p = Params()
    page.get_by_role("tab", name="Properties").click()
    move_slider(page, 1, 30)  # θ2 = 30°
    move_slider(page, 2, 20)  # θ̇1 = 1 rad/s
    q, qd = np.deg2rad([0.0, 30.0]), np.array([1.0, 0.0])
    N = skew_test(q, qd, p)
    wait_for_text(page, '[data-quantity="skew-12"]', torque(N[0, 1]))
    assert cell(page, "skew-21") == torque(N[1, 0]) == torque(-N[0, 1])
    assert cell(page, "skew-verdict").endswith(": skew-symmetric")
    assert "not skew-symmetric" in cell(page, "skew-alt-verdict")
    b = power_balance(q, qd, np.zeros(2), p)
    wait_for_text(page, '[data-quantity="power-motors"]', torque(b["motors"]))
    # Play a motion: the balance changes with every frame and keeps holding.
    page.get_by_role("tab", name="Motion").click()
    page.get_by_role("button", name="Play from the current state").click()
    seen = set()
    for _ in range(40):
        page.wait_for_timeout(100)
        seen.add(cell(page, "power-motors"))
        assert abs(float(cell(page, "power-residual"))) < 1e-9
    page.get_by_role("button", name="Pause").click()
    assert len(seen) >= 5, seen

"""The Newton–Euler and Properties views, driven on the server without a browser: what they show is
``dynamics``' numbers at the session's state, and their formulas are the derivations'."""

from __future__ import annotations

import re

import numpy as np

from app.panels.arm.motion import SINUSOID
from app.panels.readouts.newton_euler import step_mathml
from app.panels.readouts.properties import formula_mathml
from app.state import ArmState
from app.theme import torque
from dynamics import Params, breakdown, idm, power_balance, skew_test
from dynamics.model.newton_euler import STEPS, recursion, rnea
from tests.support.waiting import until

STATE = ArmState(q=(0.4, -1.1), qd=(1.3, -0.7), qdd=(2.0, 3.0))


def _cell(html: str, quantity: str) -> str:
    m = re.search(rf'data-quantity="{re.escape(quantity)}"[^>]*>([^<]*)<', html)
    assert m, f"no {quantity} in {html[:300]}"
    return m.group(1).strip()


def test_every_formula_is_mathml_of_the_derivation():
    assert set(step_mathml()) == {st.key for st in STEPS}
    assert all(m.startswith("<math") for m in step_mathml().values())
    assert all(m.startswith("<math") for m in formula_mathml().values())
    assert "<mi>cos</mi>" in step_mathml()["moment2"]  # g mx2 cos(θ1 + θ2) is in n2


def test_the_recursion_table_shows_the_values_at_the_state(view):
    view.apply(STATE)
    assert view.session.wait_rendered()
    q, qd, qdd = STATE.arrays()
    values = recursion(q, qd, qdd, STATE.params)
    panel = view.newton_euler
    for st in STEPS:
        html = panel.gui_values[st.key].content
        assert st.unit in html
        shown = [float(x) for x in re.findall(r"[+-]?\d+\.\d+|(?<![\w.])0(?![\w.])", html.split("=", 2)[-1])]
        np.testing.assert_allclose(shown, values[st.key], atol=1e-4, err_msg=st.key)


def test_both_routes_side_by_side_with_their_difference(view):
    view.apply(STATE)
    assert view.session.wait_rendered()
    q, qd, qdd = STATE.arrays()
    html = view.newton_euler.gui_compare.content
    lagrange, newton = idm(q, qd, qdd, Params()), rnea(q, qd, qdd, Params())
    for j in (0, 1):
        assert _cell(html, f"lagrange-Gamma{j + 1}") == torque(lagrange[j])
        assert _cell(html, f"ne-Gamma{j + 1}") == torque(newton[j])
        assert abs(float(_cell(html, f"diff-Gamma{j + 1}"))) < 1e-12
    view.session.set(friction=False, gravity=False)
    assert view.session.wait_rendered()
    html = view.newton_euler.gui_compare.content
    assert _cell(html, "ne-Gamma1") == torque(rnea(q, qd, qdd, Params(), False, False)[0])


def test_the_skew_property_and_its_counter_example_with_the_current_numbers(view):
    view.apply(STATE)
    assert view.session.wait_rendered()
    q, qd, _ = STATE.arrays()
    panel = view.properties
    N = skew_test(q, qd, Params())
    html = panel.gui_N.content
    assert _cell(html, "skew-12") == torque(N[0, 1]) and _cell(html, "skew-21") == torque(N[1, 0])
    assert float(_cell(html, "skew-12")) == -float(_cell(html, "skew-21")) != 0
    assert _cell(html, "skew-verdict").endswith(": skew-symmetric")
    alt = panel.gui_N_alt.content
    assert "not</b> skew-symmetric" in alt
    assert float(_cell(alt, "skew-alt-11")) != 0
    view.apply(ArmState(q=(0.4, 0.0), qd=(1.3, -0.7)))  # sin θ2 = 0: both vanish, and it says so
    assert view.session.wait_rendered()
    assert "all zero at this state" in _cell(panel.gui_N_alt.content, "skew-alt-verdict")


def test_the_power_of_c_qd_is_shown_not_zero_beside_the_zero_of_c_minus_half_hdot(view):
    view.apply(STATE)
    assert view.session.wait_rendered()
    q, qd, _ = STATE.arrays()
    html = view.properties.gui_coriolis_power.content
    shown = {k: float(_cell(html, f"power-{k}")) for k in ("coriolis", "half_Hdot", "rest")}
    Cqd = breakdown(q, qd, np.zeros(2), Params())["coriolis"]  # C q̇ of the torque breakdown itself
    np.testing.assert_allclose(shown["coriolis"], qd @ Cqd, rtol=1e-3)
    assert shown["coriolis"] == shown["half_Hdot"] and abs(shown["coriolis"]) > 1e-3
    assert abs(shown["rest"]) < 1e-12
    assert "<math" in html and "mover" in html  # each power labelled by its formula (q̇, Ḣ)


def test_the_power_balance_is_shown_and_charted_during_a_motion(view):
    view.apply(ArmState(q=(0.3, 0.2)))
    assert view.session.wait_rendered()
    m = view.motion
    m.gui_kind.value = SINUSOID
    m.play()
    assert until(lambda: m.player.clock > 1.0, timeout=10)  # past a second of the motion
    m.pause()
    assert view.session.wait_rendered()
    st = view.session.state
    b = power_balance(*st.arrays(), st.params)
    html = view.properties.gui_balance.content
    assert _cell(html, "power-motors") == torque(b["motors"])
    assert _cell(html, "power-sum") == torque(b["kinetic"] + b["potential"] + b["friction"])
    assert abs(float(_cell(html, "power-residual"))) < 1e-9
    t, motors, right, *_ = view.properties.gui_chart.data
    assert len(t) >= 10 and np.ptp(motors) > 0.1  # the motion's power, over many frames
    np.testing.assert_allclose(motors, right, atol=1e-9)  # both sides of the balance, frame by frame

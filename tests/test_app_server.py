"""The app without a browser: build the real GUI on a real server and drive its handles directly.

Setting ``handle.value`` on the server runs the handle's callbacks as a browser event would, so these
tests exercise the panels, the session worker and the numbers they show, in milliseconds.
"""

from __future__ import annotations

import random
import re
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
import viser

from app.server import ArmView, check_port_free
from app.theme import PART_COLORS
from dynamics import Params, breakdown, idm


def shown(view: ArmView, quantity: str) -> float:
    """The number the page shows for ``quantity`` (data-quantity attribute of the torque table)."""
    html = view.torques.gui_table.content
    match = re.search(rf'data-quantity="{quantity}"[^>]*>(?:<b>)?([-+0-9.]+)', html)
    assert match, f"{quantity} not on the page"
    return float(match.group(1))


def test_moving_a_slider_shows_the_idm_of_the_new_state(view):
    view.controls.sliders["q", 0].value = 30.0  # degrees on screen
    view.controls.sliders["qd", 1].value = 2.0
    view.controls.sliders["qdd", 0].value = 5.0
    assert view.session.wait_rendered()
    q, qd, qdd = np.deg2rad([30.0, 0.0]), np.array([0.0, 2.0]), np.array([5.0, 0.0])
    expected = idm(q, qd, qdd, Params())
    assert shown(view, "Gamma1") == pytest.approx(expected[0], abs=5e-5)
    assert shown(view, "Gamma2") == pytest.approx(expected[1], abs=5e-5)
    parts = breakdown(q, qd, qdd, Params())
    for part in parts:
        assert shown(view, f"{part}2") == pytest.approx(parts[part][1], abs=5e-5)


def test_each_bar_is_drawn_to_scale_from_the_centre_on_its_value_s_side(view):
    view.controls.sliders["q", 0].value = 30.0
    view.controls.sliders["q", 1].value = 45.0
    view.controls.sliders["qd", 0].value = 2.0
    view.controls.sliders["qd", 1].value = -4.0
    view.controls.sliders["qdd", 0].value = 5.0
    assert view.session.wait_rendered()
    html = view.torques.gui_table.content
    scale = float(re.search(r"full width = ([0-9.]+) N·m", html).group(1))
    for quantity in ("inertial1", "coriolis2", "gravity1", "friction2", "Gamma1", "Gamma2"):
        cell = re.search(rf'data-quantity="{quantity}".*?</td><td>(<div class="idm-bar".*?</div>)', html)
        assert cell, f"no bar after {quantity}"
        color = "#222222" if quantity.startswith("Gamma") else PART_COLORS[quantity[:-1]]
        stops = re.search(rf"{color} ([0-9.]+)px,{color} ([0-9.]+)px", cell.group(1))
        left, right = float(stops.group(1)), float(stops.group(2))
        value = shown(view, quantity)
        assert value != 0
        assert right - left == pytest.approx(min(abs(value) / scale, 1.0) * 70, abs=0.11)
        assert (left if value < 0 else right) != 70 and 70 in (left, right)  # from the centre, its side


def test_a_burst_of_out_of_order_callbacks_ends_on_the_latest_state(view):
    """viser runs callbacks in a thread pool; they may finish in any order. The last render must still
    be the state the sliders show."""
    handle = view.controls.sliders["q", 1]
    callbacks = handle._impl.update_cb
    rng = random.Random(1)

    def late(cb, event):
        time.sleep(rng.random() * 0.01)  # pause: a callback that runs late
        cb(event)

    with ThreadPoolExecutor(8) as pool:
        for value in np.linspace(-170, 170, 60):
            handle._impl.value = float(value)  # what viser's event loop does on each message...
            for cb in callbacks:  # ...before it queues the callbacks in its pool
                pool.submit(late, cb, viser.GuiEvent(None, None, handle))
    assert view.session.wait_rendered()
    final = view.session.state
    assert final.q[1] == pytest.approx(np.deg2rad(170.0))
    expected = idm(final.q, final.qd, final.qdd, Params())
    assert shown(view, "Gamma1") == pytest.approx(expected[0], abs=5e-5)


def test_text_in_a_number_box_is_explained_and_the_last_valid_value_kept(view):
    box = view.parameters.boxes["m2"]
    box.value = "heavy"
    assert "m2: 'heavy' is not a number" in view.parameters.message
    assert view.session.state.params.m2 == Params().m2
    box.value = "0.5"
    assert view.session.wait_rendered()
    assert view.parameters.message == ""
    assert view.session.state.params.m2 == 0.5


@pytest.mark.parametrize(
    ("name", "text", "rule"),
    [
        ("m1", "-1", "a mass must be positive"),
        ("zz2", "0.001", "is below mx2²/m2"),
        ("Fv1", "nan", "is not a number"),
        ("Ia1", "1e400", "too large"),
        ("l1", "0", "a length must be positive"),
        ("g", "9.81; import os", "is not a number"),
    ],
)
def test_impossible_parameters_are_refused_with_the_rule(view, name, text, rule):
    before = view.session.state.params
    view.parameters.boxes[name].value = text
    assert rule in view.parameters.message
    assert view.session.state.params == before
    view.controls.sliders["q", 0].value = 10.0  # the arm keeps working meanwhile
    assert view.session.wait_rendered()
    assert shown(view, "Gamma1") == pytest.approx(
        idm(np.deg2rad([10, 0]), [0, 0], [0, 0], before)[0], abs=5e-5
    )


def test_horizontal_plane_drops_gravity_from_numbers_and_equations(view):
    view.controls.sliders["q", 0].value = 45.0
    view.controls.gui_vertical.value = False
    assert view.session.wait_rendered()
    assert shown(view, "gravity1") == 0.0
    assert "eq. (30), no gravity" in view.equations.gui_title.content
    assert 'data-quantity="eq-gravity1"' not in view.equations.gui_values[0].content
    assert PART_COLORS["gravity"] not in view.equations.gui_formulas[0].content  # no gravity row
    assert view.scene.table.visible


def test_friction_switch_gives_eq_23(view):
    view.controls.gui_friction.value = False
    assert view.session.wait_rendered()
    assert "eq. (23)" in view.equations.gui_title.content
    assert shown(view, "friction1") == 0.0


def test_reset_restores_defaults(view):
    view.controls.sliders["qd", 0].value = 3.0
    view.parameters.boxes["m2"].value = "1.5"
    view.gui_reset.value = True  # what a click does
    for cb in view.gui_reset._impl.update_cb:
        cb(viser.GuiEvent(None, None, view.gui_reset))
    assert view.session.wait_rendered()
    assert view.session.state.params == Params()
    assert view.session.state.qd == (0.0, 0.0)
    assert view.parameters.boxes["m2"].value == "0.26"


def test_equations_show_the_values_beside_each_part(view):
    view.controls.sliders["qd", 0].value = 4.0
    view.controls.sliders["q", 1].value = 90.0
    assert view.session.wait_rendered()
    values = view.equations.gui_values[1].content
    value = float(re.search(r'data-quantity="eq-coriolis2"[^>]*>([-+0-9.]+)', values).group(1))
    assert value == pytest.approx(Params().l1 * Params().mx2 * 16.0, abs=5e-5)  # l1 mx2 sin θ2 θ̇1²
    assert "<math" in view.equations.gui_formulas[1].content and "<math" not in values


def test_a_render_resends_the_numbers_not_the_formulas(view):
    """The MathML goes to the page once (per switch setting); moving a slider changes only the values."""
    formulas = [h.content for h in view.equations.gui_formulas]
    values = [h.content for h in view.equations.gui_values]
    view.controls.sliders["q", 0].value = 33.0
    assert view.session.wait_rendered()
    assert [h.content for h in view.equations.gui_formulas] == formulas
    assert [h.content for h in view.equations.gui_values] != values


def test_a_busy_port_is_reported_not_moved(app):
    port = app.server.get_port()
    with pytest.raises(OSError, match=f"cannot listen on 127.0.0.1:{port}.*--port {port + 1}"):
        check_port_free("127.0.0.1", port)


def test_cli_reports_a_busy_port_and_bad_flags(app):
    port = app.server.get_port()

    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            [sys.executable, "-m", "app", *args], capture_output=True, text=True, timeout=60
        )

    busy = run("--port", str(port))
    assert busy.returncode == 2 and "cannot listen" in busy.stderr
    bad = run("--port", "70000")
    assert bad.returncode == 2 and "--port must be between 1 and 65535" in bad.stderr
    assert run("--port", "abc").returncode == 2
    helped = run("--help")
    assert helped.returncode == 0 and "--shared" in helped.stdout


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_a_slider_value_that_is_not_finite_does_not_stop_the_worker(view, bad):
    """The ingress refuses such values from a page (tests/test_app_ingress.py); behind it, the worker
    must survive one anyway: it goes back to the last valid state and says so."""
    view.controls.sliders["q", 0].value = 20.0
    assert view.session.wait_rendered()
    view.controls.sliders["q", 0].value = bad
    assert view.session.wait_rendered()
    assert view.session.state.q[0] == pytest.approx(np.deg2rad(20.0))
    assert "cannot be computed" in view.torques.notice.text
    assert view.controls.sliders["q", 0].value == 20.0  # the slider shows the state kept
    view.controls.sliders["q", 0].value = 30.0  # and the worker still renders what comes next
    assert view.session.wait_rendered()
    assert shown(view, "Gamma1") == pytest.approx(
        idm(np.deg2rad([30, 0]), [0, 0], [0, 0], Params())[0], abs=5e-5
    )
    assert view.torques.notice.text == ""


def test_parameters_so_large_that_the_torques_overflow_are_refused_with_a_message(view):
    view.parameters.boxes["m2"].value = "1e308"  # finite, and a valid arm for Params...
    assert view.session.wait_rendered()
    assert view.session.state.params.m2 == Params().m2  # ...but its torques are ∞: the previous value kept
    assert (
        "too large to compute" in view.parameters.message and "keeping m2 = 0.26" in view.parameters.message
    )
    assert "too large to compute" in view.torques.notice.text
    assert np.isfinite(shown(view, "Gamma1"))
    assert view.parameters.boxes["m2"].value == "0.26"

"""The control lab's figures in README.md: the same runs as ``python -m dynamics.control --compare``,
``--model identified --seed 0`` and ``--model perturbed`` (every base parameter ±20 %), and
``--no-zoh-feedforward``, through the lab's own ``run_lab``."""

from __future__ import annotations

from dataclasses import replace
from functools import cached_property

from dynamics.control import Controller
from dynamics.control.simulate import Run
from dynamics.lab.control import LabSettings, identified_model, lab_arm, run_lab

from .formats import sci, wrap

ROWS = (
    ("pd", "PD alone (uses no model)"),
    ("pd_gravity", "PD + gravity compensation"),
    ("pd_feedforward", "PD + feedforward of the IDM"),
    ("computed_torque", "computed torque"),
)
MODELS = ("true", "identified", "perturbed")


class ControlRuns:
    """The runs the README quotes, each simulated once per process (nothing is kept on disk)."""

    def __init__(self) -> None:
        self._runs: dict[tuple, Run] = {}

    @cached_property
    def identified(self):
        return identified_model(0)

    def run(self, controller: str, model: str, **changes: bool) -> Run:
        key = (controller, model, tuple(sorted(changes.items())))
        if key not in self._runs:
            estimate, arm = self.identified if model == "identified" else (None, lab_arm(0))
            settings = LabSettings(replace(Controller(controller), **changes), model)
            self._runs[key] = run_lab(settings, estimate, arm)
        return self._runs[key]


def control_table(runs: ControlRuns) -> str:
    """The table of RMS errors, controller by model, and the sentences that read it."""
    head = [
        "| controller (ω = 100 rad/s, ζ = 1, 1 kHz) | true model: RMS e1, e2 [rad] | identified (seed 0) "
        "| every parameter ±20 % |",
        "| --- | --- | --- | --- |",
    ]
    rows = []
    for kind, label in ROWS:
        cells = [", ".join(sci(e, 2) for e in runs.run(kind, m).rms_error) for m in MODELS]
        rows.append(f"| {label} | " + " | ".join(cells) + " |")
    ct, pd = runs.run("computed_torque", "true"), runs.run("pd", "true")
    below = ct.rms_error.max() < 1e-4
    times_pd = pd.rms_error / ct.rms_error
    est = runs.run("computed_torque", "identified").rms_error / ct.rms_error
    off = runs.run("computed_torque", "perturbed").rms_error / ct.rms_error
    hold = runs.run("computed_torque", "true", zoh_feedforward=False).rms_error
    prose = [
        "",
        wrap(
            f"Computed torque with the true model stays {'below' if below else 'above'} 1e-4 rad RMS, "
            f"{times_pd[0]:.0f} and {times_pd[1]:.0f} times below PD alone; the identified estimate gives "
            f"{est[0]:.2f} and {est[1]:.2f} times the true model's error; 20 % off, {off[0]:.0f} and "
            f"{off[1]:.0f} times. What remains with the exact model is the zero-order hold: asking for "
            f"θ̈r(t_k) instead of the mean over the period (`--no-zoh-feedforward`) gives {sci(hold[0], 2)}, "
            f"{sci(hold[1], 2)} rad."
        ),
    ]
    return "\n".join(head + rows + prose)

"""The four control laws of the lab, from no model at all to the whole inverse dynamic model.

With e = q_r - q and ė = q̇_r - q̇ (reference minus measured), and hats for what the controller believes:

- ``pd``:              Γ = Kp e + Kv ė
- ``pd_gravity``:      Γ = Ĝ(q) + Kp e + Kv ė                       (PD + gravity compensation)
- ``pd_feedforward``:  Γ = IDM̂(q_r, q̇_r, q̈_r) + Kp e + Kv ė        (PD + feedforward along the reference)
- ``computed_torque``: Γ = Ĥ(q) v + Ĉ(q, q̇) q̇ + Ĝ(q) = W(q, q̇, v) K̂,   v = q̈_r + Kv ė + Kp e

Friction compensation adds F̂(q̇) = F̂s sgn(q̇) + ô + F̂v q̇ at the measured speed (to ``pd_gravity`` and
``computed_torque``), or keeps it in the feedforward's IDM (at the reference's speed); off, the PD is
left to fight friction.

A sampled controller holds Γ over each control period T (zero-order hold), so the acceleration it should
ask for is the reference's mean acceleration over that period, (q̇_r(t + T) - q̇_r(t)) / T, not q̈_r(t):
the latter lags by T/2 (an acceleration error of T/2 times the jerk, the largest error left with an
exact model). ``zoh_feedforward`` (on by default) uses the mean in v and in the feedforward; off, the
continuous-time law is sampled as written.

Every model term is evaluated with the regressor, W K̂: whatever K̂ holds (the standard parameters, or
only the base parameters an identification found) gives the same torque.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..model.text import N_, Text
from .gains import Gains, check_omega_zeta

# Each law's name (English; marked for the catalogues: the page shows it in its language).
CONTROLLERS: dict[str, str] = {
    "pd": N_("PD alone"),
    "pd_gravity": N_("PD + gravity compensation"),
    "pd_feedforward": N_("PD + feedforward of the IDM"),
    "computed_torque": N_("computed torque"),
}


@dataclass(frozen=True)
class Controller:
    """A control law and its tuning: ω and ζ (rad/s, 1), or the gains themselves.

    ``gains`` given overrides ``omega`` and ``zeta``; in the units of the law (see ``Gains``).

    >>> Controller("pid")
    Traceback (most recent call last):
    ...
    ValueError: unknown controller 'pid'; choose one of pd, pd_gravity, pd_feedforward, computed_torque
    """

    kind: str = "computed_torque"
    omega: float = 100.0  # rad/s, the natural frequency of the error
    zeta: float = 1.0  # damping ratio: 1 is critical damping
    gains: Gains | None = None
    friction_compensation: bool = True
    zoh_feedforward: bool = True  # q̈_r averaged over the control period (see above)

    def __post_init__(self) -> None:
        if self.kind not in CONTROLLERS:
            raise ValueError(f"unknown controller {self.kind!r}; choose one of {', '.join(CONTROLLERS)}")
        if self.gains is None:
            check_omega_zeta(self.omega, self.zeta)
        elif not isinstance(self.gains, Gains):
            raise TypeError(f"gains must be a dynamics.control.Gains, got {type(self.gains).__name__}")

    @property
    def title(self) -> str:
        return CONTROLLERS[self.kind]

    @property
    def uses_model(self) -> bool:
        """Whether the law needs the model at all (PD alone does not, except to be tuned)."""
        return self.kind != "pd"

    def tuned(self, inertia: tuple[float, float]) -> Gains:
        """The gains of this law: given, or from ω and ζ (PD laws scaled by the joints' inertia)."""
        if self.gains is not None:
            return self.gains
        J = (1.0, 1.0) if self.kind == "computed_torque" else inertia
        return Gains.from_natural_frequency(self.omega, self.zeta, J)

    def describe(self) -> Text:
        """One line: the law and its tuning (a ``Text``: the page shows it in its language)."""
        title = Text(self.title)
        compensated = self.friction_compensation and self.uses_model
        if self.gains is None:
            if compensated:
                return Text(
                    "{law} (ω = {omega:g} rad/s, ζ = {zeta:g}, friction compensated)",
                    law=title, omega=self.omega, zeta=self.zeta,
                )  # fmt: skip
            return Text(
                "{law} (ω = {omega:g} rad/s, ζ = {zeta:g})", law=title, omega=self.omega, zeta=self.zeta
            )
        Kp, Kv = self.gains.Kp, self.gains.Kv
        if compensated:
            return Text("{law} (Kp = {Kp}, Kv = {Kv}, friction compensated)", law=title, Kp=Kp, Kv=Kv)
        return Text("{law} (Kp = {Kp}, Kv = {Kv})", law=title, Kp=Kp, Kv=Kv)

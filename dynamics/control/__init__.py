"""The control lab: what the inverse dynamic model is for -- tracking a motion with controllers that use it.

The arm (a ``Params``, or base parameters in a ``LinearArm``) follows a reference under one of four
laws (``controllers``): PD alone, PD + gravity compensation, PD + feedforward of the IDM, computed
torque written with the regressor, Γ = W(q, q̇, v) K̂. The controller believes a model: the true one, a
perturbed one, or the identification lab's estimate (``dynamics.lab``, which sits above control and
identification both). One compiled closed-loop simulator (``simulate``) serves the lab, the
identification lab's closed-loop data and the released arm.

Modules: ``gains`` (Kp, Kv from ω and ζ), ``controllers`` (the laws), ``arms`` (Params or K̂),
``reference`` (what to follow), ``simulate`` (the loop and its results), ``release`` (the arm let
go, Γ = 0: the motion player's free swing), ``derivation`` (the
closed-loop error equation, with sympy). ``python -m dynamics.control`` runs the lab's command line
(``dynamics.lab.cli``). Importing this package imports neither numba nor sympy: the
compiled loop is loaded on the first run.
"""

from .arms import ArmLike, LinearArm
from .controllers import CONTROLLERS, Controller
from .gains import Gains
from .reference import Reference, Sinusoid
from .simulate import ClosedLoop, Hardware, Run, simulate

__all__ = [
    "CONTROLLERS",
    "ArmLike",
    "ClosedLoop",
    "Controller",
    "Gains",
    "Hardware",
    "LinearArm",
    "Reference",
    "Run",
    "Sinusoid",
    "simulate",
]

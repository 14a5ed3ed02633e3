"""MJCF: ``idm2r.xml``, the URDF's arm for MuJoCo, with each motor's rotor as the joint's ``armature``
= n²·Ia (MuJoCo adds it to the diagonal of H) and gravity = -g z. Friction is left out (MuJoCo's
``frictionloss`` and ``damping`` are solver constraints and passive forces, which ``mj_inverse`` does
not count the way eq. (24) does); the file says so."""

from __future__ import annotations

from xml.sax.saxutils import escape

from ..model.text import Text
from .model import Exportable, ExportError
from .printing import number
from .urdf import AXIS, THIN, inertia_at_com


def _body(j: int, x: float, m: float, mx: float, zz: float, armature: float, inner: str) -> str:
    i = inertia_at_com(zz, mx, m)
    iyy, ixx = number(i), number(THIN * i)
    pad = "  " * (j + 1)
    return (
        f'{pad}<body name="link{j}" pos="{number(x)} 0 0">\n'
        f'{pad}  <joint name="joint{j}" type="hinge" axis="{AXIS}" armature="{number(armature)}"/>\n'
        f'{pad}  <inertial pos="{number(mx / m)} 0 0" mass="{number(m)}" diaginertia="{ixx} {iyy} {iyy}"/>\n'
        f"{inner}"
        f"{pad}</body>\n"
    )


def source(model: Exportable) -> str:
    p = model.rigid_bodies("MJCF")
    for j in (1, 2):
        zz, mx, m = (getattr(p, f"{n}{j}") for n in ("zz", "mx", "m"))
        if inertia_at_com(zz, mx, m) <= 1e-12 * zz:
            raise ExportError(
                Text(
                    "MJCF: link {j} is a point mass (zz{j} = mx{j}²/m{j}), and MuJoCo needs an inertia about "
                    "its centre of mass above zero: make zz{j} a little larger than {least:.6g} kg·m²",
                    j=j,
                    least=mx * mx / m,
                )
            )
    tip = f'        <site name="tip" pos="{number(p.l2)} 0 0"/>\n'
    link2 = _body(2, p.l1, p.m2, p.mx2, p.zz2, p.n2**2 * p.Ia2, tip)
    link1 = _body(1, 0.0, p.m1, p.mx1, p.zz1, p.n1**2 * p.Ia1, link2)
    return (
        f"<!-- The planar 2R arm of the course note, written by python -m dynamics.export from "
        f"{escape(model.source)}.\n"
        "     z up; the joints turn about -y (θ1 from the horizontal x axis, θ2 from link 1).\n"
        "     armature = n²·Ia"
        "     of each motor (the note's rotor model). Friction (eq. (24)) is not in this file. -->\n"
        '<mujoco model="idm2r">\n'
        '  <compiler angle="radian" balanceinertia="false"/>\n'
        f'  <option gravity="0 0 {number(-p.g)}" timestep="0.001"/>\n'
        "  <worldbody>\n" + link1 + "  </worldbody>\n"
        "</mujoco>\n"
    )


def files(model: Exportable) -> dict[str, str]:
    return {"idm2r.xml": source(model)}

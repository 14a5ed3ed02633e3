"""URDF: ``idm2r.urdf``, the two links as rigid bodies (mass, centre of mass, inertia about it), world
z up, gravity along -z (the simulator's default), the joints turning about -y so that θ1 > 0 raises the
arm from the horizontal x axis and θ2 is measured from link 1, as in the course.

URDF has no rotor: n²·Ia of each motor is written as a comment (and as the transmission's gear ratio
with the rotor's inertia, which ``from_urdf`` reads back). A simulator adds n_j²·Ia_j·θ̈_j to joint j's
torque. Only the inertia about the joint axis (iyy) acts on a planar arm; ixx and izz are those of a
thin bar along the link (izz = iyy; ixx, about the bar's own axis, a thousandth of it, which
MuJoCo needs above zero).
"""

from __future__ import annotations

from xml.sax.saxutils import escape

from ..model.params import Params
from .model import Exportable
from .printing import number

AXIS = "0 -1 0"  # about -y: a positive angle turns x towards +z (up)


def inertia_at_com(zz: float, mx: float, m: float) -> float:
    """The inertia about the axis through the centre of mass, by the parallel-axis theorem."""
    return max(zz - mx * mx / m, 0.0)


THIN = 1e-3  # ixx / iyy: a thin bar's inertia about its own axis


def _link(name: str, m: float, mx: float, zz: float, extra: str = "") -> str:
    i = inertia_at_com(zz, mx, m)
    iyy, ixx = number(i), number(THIN * i)
    return (
        f'  <link name="{name}">\n'
        f"    <inertial>\n"
        f'      <origin xyz="{number(mx / m)} 0 0" rpy="0 0 0"/>\n'
        f'      <mass value="{number(m)}"/>\n'
        f'      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{iyy}"/>\n'
        f"    </inertial>\n{extra}"
        f"  </link>\n"
    )


def _rotor(j: int, p: Params) -> str:
    n, Ia = getattr(p, f"n{j}"), getattr(p, f"Ia{j}")
    return (
        f"  <!-- Rotor of motor {j}, which URDF cannot hold: n{j}²·Ia{j} = {number(n * n * Ia)} kg·m² "
        f"(n{j} = {number(n)}, Ia{j} = {number(Ia)} kg·m²); add n{j}²·Ia{j}·θ̈{j} to joint{j}'s torque. -->\n"
        f'  <transmission name="motor{j}">\n'
        f"    <type>transmission_interface/SimpleTransmission</type>\n"
        f'    <joint name="joint{j}"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>\n'
        f'    <actuator name="motor{j}"><mechanicalReduction>{number(n)}</mechanicalReduction>'
        f"<rotorInertia>{number(Ia)}</rotorInertia></actuator>\n"
        f"  </transmission>\n"
    )


def _joint(j: int, parent: str, child: str, x: float, p: Params) -> str:
    Fs, Fv = getattr(p, f"Fs{j}"), getattr(p, f"Fv{j}")
    return (
        f'  <joint name="joint{j}" type="continuous">\n'
        f'    <parent link="{parent}"/>\n'
        f'    <child link="{child}"/>\n'
        f'    <origin xyz="{number(x)} 0 0" rpy="0 0 0"/>\n'
        f'    <axis xyz="{AXIS}"/>\n'
        f'    <dynamics damping="{number(Fv)}" friction="{number(Fs)}"/>\n'
        f"  </joint>\n"
    )


def source(model: Exportable) -> str:
    p = model.rigid_bodies("URDF")
    return (
        '<?xml version="1.0"?>\n'
        f"<!-- The planar 2R arm of the course note, written by python -m dynamics.export from "
        f"{escape(model.source)}.\n"
        "     World z up, gravity -z; joint1 at the origin, turning about -y (θ1 from the horizontal\n"
        "     x axis), joint2 at l1 along link1 (θ2 from link 1). SI units.\n"
        "     Friction: dynamics damping = Fv, friction = Fs\n"
        f"     (the offsets o1 = {number(p.o1)}, o2 = {number(p.o2)} N·m have no URDF element). -->\n"
        '<robot name="idm2r">\n'
        '  <link name="base"/>\n'
        + _joint(1, "base", "link1", 0.0, p)
        + _link("link1", p.m1, p.mx1, p.zz1)
        + _joint(2, "link1", "link2", p.l1, p)
        + _link("link2", p.m2, p.mx2, p.zz2)
        + '  <joint name="tip_joint" type="fixed">\n'
        '    <parent link="link2"/>\n    <child link="tip"/>\n'
        f'    <origin xyz="{number(p.l2)} 0 0" rpy="0 0 0"/>\n  </joint>\n'
        '  <link name="tip"/>\n' + _rotor(1, p) + _rotor(2, p) + "</robot>\n"
    )


def files(model: Exportable) -> dict[str, str]:
    return {"idm2r.urdf": source(model)}

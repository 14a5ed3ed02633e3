"""The reverse: a planar 2R URDF (the double pendulum of example-robot-data, or this tool's own export)
read into the course's parameters.

What makes a file a planar two-revolute chain: from the root, fixed joints, then a revolute (or
continuous) joint 1, its child link 1, a revolute joint 2 whose axis is parallel to joint 1's and turns
the same way, its child link 2, then only massless fixed frames (a tip: l2). Each link's mass, centre of
mass and inertia are turned into the course's m_j, mx_j and zz_j about the joint axis (the parallel-axis
theorem on the inertia about that axis). The angles: x1 is the line from joint 1 to joint 2, x2 the line
from joint 2 through G2; where the URDF's zero angles are not the course's (θ1 from the horizontal, θ2
from link 1), the offsets are returned to be said. Link 1's centre of mass must lie on x1 (the course's
my1 = 0). What a URDF cannot hold (the offsets o_j; the rotors, unless written as this tool's
transmissions) is not returned, so it keeps its defaults.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from ..model.arrays import Array
from ..model.text import Text
from .model import ExportError

_ALIGNED = 1e-9  # relative: parallel axes, a horizontal axis, a centre of mass on the line
_OFF_LINE = 1e-3  # relative to the link's length: how far G1 may sit from the line O1O2


@dataclass(frozen=True)
class UrdfArm:
    """The parameters read, and the offsets θ_j = q_j + offset_j from the file's angles to the course's."""

    values: dict[str, float]
    offsets: tuple[float, float]
    notes: tuple[str, ...]  # each a dynamics.model.text.Text: the page shows it in its language


def _floats(text: str | None, n: int, what: str) -> Array:
    try:
        out = np.array([float(x) for x in (text or " ".join(["0"] * n)).split()], dtype=float)
    except ValueError:
        raise ExportError(
            Text("{what} must be {n} numbers, got {text!r}", what=what, n=n, text=text)
        ) from None
    if out.shape != (n,) or not np.isfinite(out).all():
        raise ExportError(Text("{what} must be {n} finite numbers, got {text!r}", what=what, n=n, text=text))
    return out


def _rpy(rpy: Array) -> Array:
    r, p, y = rpy
    cr, sr, cp, sp_, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp_ * sr - sy * cr, cy * sp_ * cr + sy * sr],
            [sy * cp, sy * sp_ * sr + cy * cr, sy * sp_ * cr - cy * sr],
            [-sp_, cp * sr, cp * cr],
        ]
    )


def _origin(el: ET.Element | None, what: str) -> tuple[Array, Array]:
    if el is None:
        return np.zeros(3), np.eye(3)
    xyz = _floats(el.get("xyz"), 3, Text("{what}'s origin xyz", what=what))
    return xyz, _rpy(_floats(el.get("rpy"), 3, Text("{what}'s rpy", what=what)))


def _inertial(link: ET.Element) -> tuple[float, Array, Array] | None:
    """Mass, centre of mass and inertia about it, in the link's frame (None: no inertial)."""
    el = link.find("inertial")
    name = link.get("name")
    if el is None:
        return None
    mass_el, inertia_el = el.find("mass"), el.find("inertia")
    if mass_el is None or inertia_el is None:
        raise ExportError(Text("link {name}'s inertial needs a mass and an inertia", name=name))
    m = _floats(mass_el.get("value"), 1, Text("link {name}'s mass", name=name))[0]
    if m <= 0:
        raise ExportError(Text("link {name}'s mass is {m:g} kg: a mass must be positive", name=name, m=m))
    c, R = _origin(el.find("origin"), Text("link {name}'s inertial", name=name))
    keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    i = {k: _floats(inertia_el.get(k, "0"), 1, Text("link {name}'s {k}", name=name, k=k))[0] for k in keys}
    I = np.array(
        [[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]], [i["ixz"], i["iyz"], i["izz"]]]
    )
    return m, c, R @ I @ R.T


def _rotor(root: ET.Element, joint: str) -> tuple[float, float] | None:
    """(n, Ia) from a transmission of this tool's form for ``joint``, if there is one."""
    for t in root.findall("transmission"):
        j = t.find("joint")
        a = t.find("actuator")
        if j is None or a is None or j.get("name") != joint:
            continue
        n_el, ia_el = a.find("mechanicalReduction"), a.find("rotorInertia")
        if n_el is not None and ia_el is not None:
            return float(n_el.text or "nan"), float(ia_el.text or "nan")
    return None


def read(text: str | bytes) -> UrdfArm:
    """The course's parameters of a planar 2R URDF, or an ExportError that says why it is not one."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise ExportError(Text("not a URDF file: the XML does not parse ({why})", why=str(exc))) from None
    if root.tag != "robot":
        raise ExportError(Text("not a URDF file: its root element is <{tag}>, not <robot>", tag=root.tag))
    links = {el.get("name"): el for el in root.findall("link")}
    joints = root.findall("joint")
    children: dict[str, list[ET.Element]] = {}
    for j in joints:
        parent, child = j.find("parent"), j.find("child")
        if parent is None or child is None or child.get("link") not in links:
            raise ExportError(
                Text("joint {name} needs a parent and a child link of the file", name=j.get("name"))
            )
        children.setdefault(parent.get("link") or "", []).append(j)
    roots = [
        n for n in links if n not in {c.get("link") for j in joints if (c := j.find("child")) is not None}
    ]
    if len(roots) != 1:
        raise ExportError(Text("not one chain: the file has {n} root links", n=len(roots)))
    # Walk the chain: fixed joints, revolute 1, revolute 2, massless fixed frames.
    T_R, T_p = np.eye(3), np.zeros(3)  # pose of the current link in the root (world) frame
    link, moving, after = roots[0], [], []
    tip = None
    while True:
        out = children.get(link or "", [])
        if len(out) > 1:
            raise ExportError(
                Text(
                    "not a chain: link {link} has {n} child joints (a planar 2R arm has one)",
                    link=link,
                    n=len(out),
                )
            )
        if not out:
            break
        j = out[0]
        kind, name = j.get("type"), j.get("name")
        xyz, R = _origin(j.find("origin"), Text("joint {name}", name=name))
        if kind in ("revolute", "continuous"):
            if len(moving) == 2:
                raise ExportError(Text("more than two moving joints: this is not a two-revolute (2R) arm"))
            axis = _floats(
                (a.get("xyz") if (a := j.find("axis")) is not None else "1 0 0"),
                3,
                Text("joint {name}'s axis", name=name),
            )
            moving.append((j, T_p + T_R @ xyz, T_R @ R, axis))
        elif kind == "fixed":
            if len(moving) == 2:
                after.append((j, xyz))
        else:
            raise ExportError(
                Text("joint {name} is {kind}: a 2R arm has two revolute joints", name=name, kind=kind)
            )
        T_p, T_R = T_p + T_R @ xyz, T_R @ R
        link = j.find("child").get("link")  # type: ignore[union-attr]
        if len(moving) == 2 and kind == "fixed" and _inertial(links[link]) is not None:
            raise ExportError(
                Text("link {link}, fixed after joint 2, has a mass: merge it into link 2 first", link=link)
            )
        if len(moving) == 1 and kind == "fixed":
            raise ExportError(
                Text("joint {name}: a fixed joint between the two moving joints is not read", name=name)
            )
    if len(moving) != 2:
        raise ExportError(Text("{n} moving joint(s): this is not a two-revolute (2R) arm", n=len(moving)))
    (j1, p1, R1, a1), (j2, p2, R2, a2) = moving
    w1, w2 = R1 @ a1 / np.linalg.norm(a1), R2 @ a2 / np.linalg.norm(a2)  # axes in the world, at q = 0
    if np.linalg.norm(np.cross(w1, w2)) > _ALIGNED:
        raise ExportError(Text("the two joint axes are not parallel: the arm is not planar"))
    if w1 @ w2 < 0:
        raise ExportError(Text("joint 2 turns the other way round from joint 1: flip its axis first"))
    if abs(w1[2]) > _ALIGNED:
        raise ExportError(
            Text("the joint axes are not horizontal: the course's arm moves in a vertical plane")
        )
    z = np.array([0.0, 0.0, 1.0])
    h = np.cross(z, w1)  # a positive turn about the axis takes h to z

    def in_plane(v: Array) -> Array:
        return v - (v @ w1) * w1

    d = in_plane(p2 - p1)
    l1 = float(np.linalg.norm(d))
    if l1 <= 0:
        raise ExportError(Text("joint 2's axis is joint 1's: link 1 has no length"))
    x1 = d / l1
    values: dict[str, float] = {"l1": l1}
    notes = []
    link1 = j1.find("child").get("link")  # type: ignore[union-attr]
    link2 = j2.find("child").get("link")  # type: ignore[union-attr]
    offsets = [math.atan2(float(d @ z), float(d @ h)), 0.0]
    for k, (joint_link, R, x) in enumerate(((link1, R1, x1), (link2, R2, None)), start=1):
        inertial = _inertial(links[joint_link])
        if inertial is None:
            raise ExportError(
                Text("link {link} has no inertial: its mass and centre of mass are needed", link=joint_link)
            )
        m, c, I_c = inertial
        r = in_plane(R @ c)  # O_k to G_k in the plane, world axes
        if x is None:  # link 2: x2 through G2 (the course's my2 = 0), θ2 measured from link 1's line
            dist = float(np.linalg.norm(r))
            if dist > 0:
                offsets[1] = math.atan2(float(np.cross(x1, r) @ w1), float(x1 @ r))
            mx = m * dist
        else:
            along, across = float(r @ x), float(np.cross(x, r) @ w1)
            if abs(across) > _OFF_LINE * l1:
                raise ExportError(
                    Text(
                        "link 1's centre of mass is {d:.3g} m off the line from joint 1 to joint 2: the "
                        "course's model has it on that line (my1 = 0)",
                        d=abs(across),
                    )
                )
            if across != 0:
                notes.append(
                    Text("link 1's centre of mass is {d:.2g} m off the line O1O2: neglected", d=abs(across))
                )
            mx = m * along
        I_axis = float(w1 @ (R @ I_c @ R.T) @ w1)
        values |= {f"m{k}": m, f"mx{k}": mx, f"zz{k}": I_axis + m * float(r @ r)}
        joint = (j1, j2)[k - 1]
        dyn = joint.find("dynamics")
        if dyn is not None:
            if dyn.get("damping") is not None:
                what = Text("joint {name}'s damping", name=joint.get("name"))
                values[f"Fv{k}"] = _floats(dyn.get("damping"), 1, what)[0]
            if dyn.get("friction") is not None:
                what = Text("joint {name}'s friction", name=joint.get("name"))
                values[f"Fs{k}"] = _floats(dyn.get("friction"), 1, what)[0]
        rotor = _rotor(root, joint.get("name") or "")
        if rotor is not None:
            values[f"n{k}"], values[f"Ia{k}"] = rotor
    for fixed, xyz in after:
        # A massless frame after joint 2 (a tip): its distance from joint 2's axis is l2.
        values["l2"] = float(np.linalg.norm(in_plane(R2 @ xyz)))
        tip = fixed
    del tip
    for k, off in enumerate(offsets, start=1):
        if abs(off) > 1e-6:  # a microradian: below, rounding in the file's numbers
            notes.append(
                Text(
                    "the file's q{k} = 0 is the course's θ{k} = {deg:.6g}°: θ{k} = q{k} + {off:.12g} rad",
                    k=k,
                    deg=math.degrees(off),
                    off=off,
                )
            )
    return UrdfArm(values, (offsets[0], offsets[1]), tuple(notes))

"""The recursive Newton–Euler algorithm (RNEA) of the 2R arm, in numpy, written from the algorithm.

Nothing here comes from the Lagrange route or its generated kernels: each link's motion is propagated
from the base outwards, then the forces and moments from the tip inwards, with the link's standard
parameters about its own joint O_j (zz_j, mx_j, m_j: the same χ as the Lagrange route, so the same Ja and
MXa appear later). Every vector is expressed in its own link's frame R_j, as Khalil does.

Frames (the note's): ``R0`` fixed, x0 horizontal, y0 up (the heights of §2.2), z0 the joint axis;
``R1`` turned by θ1 about z0 at O1; ``R2`` turned by θ2 about z1 at O2 = l1 x1. Gravity is g0 = (0, -g, 0)
in R0, and enters as each link's weight, so that the accelerations stay the true ones.

Forward, j = 1, 2 (ω_0 = ω̇_0 = v̇_O1 = 0):

    ω_j   = ʲA_{j-1} ω_{j-1} + θ̇_j z
    ω̇_j   = ʲA_{j-1} ω̇_{j-1} + θ̈_j z + (ʲA_{j-1} ω_{j-1}) × θ̇_j z
    v̇_Oj  = ʲA_{j-1} (v̇_O{j-1} + ω̇_{j-1} × P_j + ω_{j-1} × (ω_{j-1} × P_j))
    F_j   = m_j v̇_Oj + ω̇_j × MS_j + ω_j × (ω_j × MS_j)       (= m_j v̇_Gj, Newton)
    N_j   = J_j ω̇_j + ω_j × (J_j ω_j) + MS_j × v̇_Oj           (Euler, about the moving point O_j)

Backward, j = 2, 1 (nothing acts on the tip: f_3 = n_3 = 0):

    f_j   = F_j - m_j g_j + ʲA_{j+1} f_{j+1}
    n_j   = N_j - MS_j × g_j + ʲA_{j+1} n_{j+1} + P_{j+1} × ʲA_{j+1} f_{j+1}
    Γ_j   = n_j · z + n_j² Ia_j θ̈_j + Fs_j sgn(θ̇_j) + o_j + Fv_j θ̇_j

with MS_j = (mx_j, 0, 0) (link j symmetric about x_j, as in the note), J_j = diag(0, 0, zz_j) (the
note's eq. (10): the other inertias never reach a joint torque of a planar arm), P_2 = (l1, 0, 0) in R1,
g_j = ʲA_0 g0 the gravity in R_j, and the rotor of motor j turning at n_j θ̇_j about a fixed axis, as in
the note's eqs. (12) and (14). f_j and n_j are the force and moment that link j-1 exerts on link j at O_j.
(Khalil folds the weights into the base instead, v̇_0 = -g: the same torques.)

Reference: W. Khalil and E. Dombre, *Modeling, identification and control of robots*, ch. 9.5
(the Newton–Euler algorithm); W. Khalil, *Advanced Modeling of Robots*, ECN 2012, ch. 9.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..arrays import Array, check_finite, joint_array
from ..params import Params

Z = np.array([0.0, 0.0, 1.0])


def _cross(a: Array, b: Array) -> Array:
    """a × b along the last axis (numpy's ``cross`` costs ten times more on one state)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _rotate_back(angle: Array, v: Array) -> Array:
    """ʲA_{j-1} v: coordinates in R_{j-1} of a vector -> its coordinates in R_j (R_j turned by ``angle``
    about z)."""
    c, s = np.cos(angle), np.sin(angle)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    return np.stack([c * x + s * y, -s * x + c * y, z], axis=-1)


def _rotate(angle: Array, v: Array) -> Array:
    """ʲ⁻¹A_j v: coordinates in R_j -> coordinates in R_{j-1}."""
    c, s = np.cos(angle), np.sin(angle)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    return np.stack([c * x - s * y, s * x + c * y, z], axis=-1)


@dataclass(frozen=True)
class _Link:
    """A link's standard parameters about O_j, its rotor, and where the next joint sits in its frame."""

    m: float
    MS: Array  # (mx_j, 0, 0)
    J: Array  # diag(0, 0, zz_j)
    P_next: Array  # O_{j+1} in R_j
    gear: float  # n_j
    Ia: float


def _links(p: Params) -> list[_Link]:
    return [
        _Link(
            p.m1,
            np.array([p.mx1, 0.0, 0.0]),
            np.diag([0.0, 0.0, p.zz1]),
            np.array([p.l1, 0.0, 0.0]),
            p.n1,
            p.Ia1,
        ),
        _Link(p.m2, np.array([p.mx2, 0.0, 0.0]), np.diag([0.0, 0.0, p.zz2]), np.zeros(3), p.n2, p.Ia2),
    ]


def recursion(
    q: npt.ArrayLike,
    qd: npt.ArrayLike,
    qdd: npt.ArrayLike,
    p: Params,
    gravity: bool = True,
    friction: bool = True,
) -> dict[str, Array]:
    """Every quantity of the recursion at the state(s), by the names of ``newton_euler.derive()``.

    Vectors have shape (..., 3), in their link's frame (``vdO2_R1`` in R1); ``Gamma`` is (..., 2), N·m.
    ``gravity=False`` is the horizontal plane (g = 0), ``friction=False`` drops eq. (24)'s friction.

    >>> r = recursion([0.0, 0.0], [0.0, 0.0], [0.0, 0.0], Params(), friction=False)
    >>> r["moment2"].round(5).tolist()  # the arm held out: joint 2 carries g mx2 about z
    [0.0, 0.0, 0.35316]
    """
    if not isinstance(p, Params):
        raise TypeError(f"p must be a dynamics.Params, got {type(p).__name__}")
    q, qd, qdd = (joint_array(x, n) for x, n in ((q, "q"), (qd, "qd"), (qdd, "qdd")))
    try:
        q, qd, qdd = np.broadcast_arrays(q, qd, qdd)
    except ValueError:
        raise ValueError(
            f"shapes do not broadcast together: q {q.shape}, qd {qd.shape}, qdd {qdd.shape}"
        ) from None
    check_finite({"q": q.reshape(-1, 2), "qd": qd.reshape(-1, 2), "qdd": qdd.reshape(-1, 2)}, q.shape[:-1])
    lead = q.shape[:-1]
    g0 = np.broadcast_to(np.array([0.0, -(p.g if gravity else 0.0), 0.0]), (*lead, 3))
    links = _links(p)
    out: dict[str, Array] = {}

    # Forward: from the base outwards.
    omega = np.zeros((*lead, 3))
    omegad = np.zeros((*lead, 3))
    vdO = np.zeros((*lead, 3))  # O1 is fixed
    g_frame = g0
    P = np.zeros(3)  # O_j in R_{j-1}: O1 = O0
    for j, link in enumerate(links, start=1):
        angle = q[..., j - 1]
        w_prev = _rotate_back(angle, omega)
        zd = qd[..., j - 1, None] * Z
        if j > 1:  # v̇ of O_j in R_{j-1}, then in R_j
            vd_prev = vdO + _cross(omegad, P) + _cross(omega, _cross(omega, P))
            out[f"vdO{j}_R{j - 1}"] = vd_prev
        else:
            vd_prev = vdO
        omega = w_prev + zd
        omegad = _rotate_back(angle, omegad) + qdd[..., j - 1, None] * Z + _cross(w_prev, zd)
        vdO = _rotate_back(angle, vd_prev)
        g_frame = _rotate_back(angle, g_frame)
        m, MS, J = link.m, link.MS, link.J
        F = m * vdO + _cross(omegad, MS) + _cross(omega, _cross(omega, MS))
        N = omegad @ J.T + _cross(omega, omega @ J.T) + _cross(MS, vdO)
        out[f"omega{j}"], out[f"omegad{j}"], out[f"vdO{j}"] = omega, omegad, vdO
        out[f"vdG{j}"] = F / m  # the acceleration of G_j: F_j = m_j v̇_Gj
        out[f"g{j}"] = g_frame
        out[f"F{j}"], out[f"N{j}"] = F, N
        P = link.P_next

    # Backward: from the tip inwards.
    f_next = np.zeros((*lead, 3))
    n_next = np.zeros((*lead, 3))
    Gamma = np.zeros((*lead, 2))
    for j in (2, 1):
        link = links[j - 1]
        if j < 2:  # the next link's force and moment, into R_j
            angle = q[..., j]
            f_in, n_in = _rotate(angle, f_next), _rotate(angle, n_next)
        else:
            f_in, n_in = f_next, n_next
        g_frame, MS = out[f"g{j}"], link.MS
        f = out[f"F{j}"] - link.m * g_frame + f_in
        n = out[f"N{j}"] - _cross(MS, g_frame) + n_in + _cross(link.P_next, f_in)
        out[f"force{j}"], out[f"moment{j}"] = f, n
        rotor = link.gear**2 * link.Ia * qdd[..., j - 1]
        Gamma[..., j - 1] = n[..., 2] + rotor
        if friction:
            Fs, o, Fv = (getattr(p, f"{name}{j}") for name in ("Fs", "o", "Fv"))
            Gamma[..., j - 1] += Fs * np.sign(qd[..., j - 1]) + o + Fv * qd[..., j - 1]
        f_next, n_next = f, n
    out["Gamma"] = Gamma
    return out


def rnea(
    q: npt.ArrayLike,
    qd: npt.ArrayLike,
    qdd: npt.ArrayLike,
    p: Params,
    gravity: bool = True,
    friction: bool = True,
) -> Array:
    """Joint torques Γ by the recursive Newton–Euler algorithm; shape (..., 2), N·m.

    The same Γ as ``dynamics.idm`` (Lagrange), by an independent route:

    >>> from dynamics import idm
    >>> q, qd, qdd = [0.3, -0.5], [1.0, 2.0], [0.5, -1.0]
    >>> bool(np.allclose(rnea(q, qd, qdd, Params()), idm(q, qd, qdd, Params()), rtol=1e-13))
    True
    """
    return recursion(q, qd, qdd, p, gravity, friction)["Gamma"]

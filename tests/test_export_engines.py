"""The exported arm in two independent engines: Pinocchio's RNEA on the URDF (plus the rotors'
n²·Ia·q̈, which URDF cannot hold) and MuJoCo's inverse dynamics on the MJCF (rotors as armature) give
the model's torques without friction; and the double pendulum of example-robot-data, read with
--from-urdf, has in the model the torques Pinocchio gives on the original file."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from dynamics import Params, idm
from dynamics.export import formats, from_urdf
from dynamics.export.model import Exportable
from tests.test_export import random_params

N = 1000  # states per parameter set: the engines are called one state at a time
DOUBLE_PENDULUM = Path(__file__).parent / "data" / "double_pendulum.urdf"


@pytest.fixture(scope="module")
def cases():
    rng = np.random.default_rng(26)
    states = rng.uniform(-np.pi, np.pi, (N, 2)), rng.uniform(-3, 3, (N, 2)), rng.uniform(-8, 8, (N, 2))
    return [Params(), *(random_params(rng) for _ in range(4))], states


def _rnea(urdf: str, g: float, q, qd, qdd) -> np.ndarray:
    model = pin.buildModelFromXML(urdf)
    data = model.createData()
    model.gravity.linear = np.array([0.0, 0.0, -g])
    assert model.nq == 4 and model.nv == 2  # two continuous joints: (cos, sin) each
    out = np.empty_like(q)
    for i in range(len(q)):
        config = np.array([np.cos(q[i, 0]), np.sin(q[i, 0]), np.cos(q[i, 1]), np.sin(q[i, 1])])
        out[i] = pin.rnea(model, data, config, qd[i], qdd[i])
    return out


def _relative(got: np.ndarray, want: np.ndarray) -> float:
    return float((np.abs(got - want).max(axis=0) / np.abs(want).max(axis=0)).max())


def test_pinocchio_rnea_on_the_urdf_is_the_model(cases):
    params, (q, qd, qdd) = cases
    for p in params:
        urdf = str(formats.files(Exportable.from_params(p), "urdf")["idm2r.urdf"])
        rotors = np.array([p.n1**2 * p.Ia1, p.n2**2 * p.Ia2])
        got = _rnea(urdf, p.g, q, qd, qdd) + rotors * qdd
        err = _relative(got, idm(q, qd, qdd, p, friction=False))
        assert err <= 1e-10, f"Pinocchio vs the model: {err:.3g}"


def test_mujoco_inverse_on_the_mjcf_is_the_model(cases):
    params, (q, qd, qdd) = cases
    for p in params:
        model = mujoco.MjModel.from_xml_string(
            str(formats.files(Exportable.from_params(p), "mjcf")["idm2r.xml"])
        )
        data = mujoco.MjData(model)
        assert model.nq == 2 and np.allclose(
            model.dof_armature, [p.n1**2 * p.Ia1, p.n2**2 * p.Ia2], rtol=1e-15
        )
        got = np.empty_like(q)
        for i in range(N):
            data.qpos[:], data.qvel[:], data.qacc[:] = q[i], qd[i], qdd[i]
            mujoco.mj_inverse(model, data)
            got[i] = data.qfrc_inverse
        err = _relative(got, idm(q, qd, qdd, p, friction=False))
        assert err <= 1e-9, f"MuJoCo vs the model: {err:.3g}"


def test_double_pendulum_read_from_its_urdf_has_pinocchios_torques(cases):
    """example-robot-data's double pendulum: its links are along z at q = 0 (θ1 = q1 + 90°), no rotors.
    Pinocchio on the original file, against the model with the parameters --from-urdf read."""
    _, (q, qd, qdd) = cases
    arm = from_urdf.read(DOUBLE_PENDULUM.read_bytes())
    assert arm.offsets[0] == pytest.approx(np.pi / 2, abs=1e-12) and abs(arm.offsets[1]) < 1e-6
    p = Params(**{**arm.values, "Ia1": 0.0, "Ia2": 0.0})
    model = pin.buildModelFromUrdf(str(DOUBLE_PENDULUM))
    data = model.createData()
    model.gravity.linear = np.array([0.0, 0.0, -p.g])
    want = np.array([pin.rnea(model, data, q[i], qd[i], qdd[i]) for i in range(N)])
    theta = q + np.array(arm.offsets)
    # The file's centre of mass of link 1 is 2.2 µm off the line O1O2 (neglected, said in a note):
    # a torque error of m1 g 2.2e-6 ≈ 6e-6 N·m at most, against torques of about 0.3 N·m.
    got = idm(theta, qd, qdd, p.replace(Fs1=0.0, o1=0.0, Fs2=0.0, o2=0.0), friction=False)
    assert np.abs(got - want).max() <= 2 * p.m1 * p.g * 2.2e-6


def test_mujocos_armature_misses_exactly_the_appendixs_coupling_of_rotor_2(cases):
    """The lesson's measure (tests.figures.export.armature_gap) against the hand derivation of
    ½ Ia2 (θ̇1 + n2 θ̇2)²: what an armature misses is Ia2 (θ̈1 + n2 θ̈2) on joint 1, n2 Ia2 θ̈1 on joint 2."""
    from dynamics.model.four_solids import Rotor2
    from tests.figures import export

    p, rotor = Params(n2=5.0, Ia2=1e-4), Rotor2()
    top, rms, size = export.armature_gap(p, rotor)
    t = np.arange(0.0, export.DURATION, 1.0 / export.RATE)
    w = 2 * np.pi * np.array(export.FREQUENCY_HZ)
    qdd = -np.deg2rad(export.AMPLITUDE_DEG) * w**2 * np.sin(np.outer(t, w))
    want = np.abs(np.stack([p.Ia2 * (qdd[:, 0] + p.n2 * qdd[:, 1]), p.n2 * p.Ia2 * qdd[:, 0]], axis=1))
    assert top == pytest.approx(want.max(axis=0), rel=1e-9)
    assert rms == pytest.approx(np.sqrt((want**2).mean(axis=0)), rel=1e-9)
    assert (size > 0).all()

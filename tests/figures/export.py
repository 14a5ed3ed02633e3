"""Figures of the export: what MuJoCo's armature misses of the appendix's rotor 2 (lesson 17).

MuJoCo's ``armature`` adds n²·Ia to the diagonal of H only: the note's rotor model. The appendix's rotor
2 turns at θ̇1 + n2 θ̇2, which also puts Ia2 on H11 and n2·Ia2 on H12. Measured here with MuJoCo itself:
``mj_inverse`` on the exported MJCF of the arm (rotor 2's mass in link 1, where it sits) against the four
solids' IDM (``dynamics.model.four_solids``), on the Motion tab's sinusoid from lesson 17's scene.
"""

from __future__ import annotations

import numpy as np

# The Motion tab's defaults (app.panels.arm.motion): amplitudes and frequencies; 10 s at 1 kHz.
AMPLITUDE_DEG, FREQUENCY_HZ, DURATION, RATE = (40.0, 60.0), (0.3, 0.5), 10.0, 1000.0


def armature_gap(p, rotor=None):
    """Max and RMS of |four solids - MuJoCo| per joint, and each joint's RMS torque, on the motion from
    lesson 17's posture; friction off, the horizontal plane (the scene's)."""
    import mujoco

    import lessons
    from dynamics.export import Exportable, formats
    from dynamics.model.four_solids import Rotor2, four_solids_idm
    from dynamics.simulation import sinusoid

    rotor = rotor or Rotor2()
    scene = next(lesson for lesson in lessons.catalog() if lesson.id == "appendix-rotors").scene
    q0 = np.deg2rad(scene.q)
    t = np.arange(0.0, DURATION, 1.0 / RATE)
    m = sinusoid(t, q0, np.deg2rad(AMPLITUDE_DEG), FREQUENCY_HZ)
    # MuJoCo's arm: rotor 2's mass counted in link 1 at r1, its inertia as joint 2's armature.
    r = rotor.r1
    arm = p.replace(m1=p.m1 + rotor.mr2, mx1=p.mx1 + rotor.mr2 * r, zz1=p.zz1 + rotor.mr2 * r * r, g=0.0)
    model = mujoco.MjModel.from_xml_string(
        str(formats.files(Exportable.from_params(arm), "mjcf")["idm2r.xml"])
    )
    data = mujoco.MjData(model)
    got = np.empty_like(m.q)
    for i in range(len(t)):
        data.qpos[:], data.qvel[:], data.qacc[:] = m.q[i], m.qd[i], m.qdd[i]
        mujoco.mj_inverse(model, data)
        got[i] = data.qfrc_inverse
    truth = four_solids_idm(m.q, m.qd, m.qdd, p.replace(g=0.0), rotor, gravity=False, friction=False)
    gap = np.abs(truth - got)
    return gap.max(axis=0), np.sqrt((gap**2).mean(axis=0)), np.sqrt((truth**2).mean(axis=0))


def armature_block() -> str:
    """Lesson 17: the torque MuJoCo's armature misses per joint, on the lesson's arm and the default one."""
    import lessons
    from dynamics import Params

    scene = next(lesson for lesson in lessons.catalog() if lesson.id == "appendix-rotors").scene
    lines = [
        f"Measured with MuJoCo on the Motion tab's sinusoid from this scene's posture (amplitudes "
        f"{AMPLITUDE_DEG[0]:g}° and {AMPLITUDE_DEG[1]:g}°, {FREQUENCY_HZ[0]:g} and {FREQUENCY_HZ[1]:g} Hz, "
        f"{DURATION:g} s), friction off, against the four solids:",
        "",
    ]
    # The lesson's checker reads "n2 = 5" as a claim about the scene's arm, "instead of a and b" as the
    # default arm's values: the two lines are written that way.
    scene_p, default = scene.parameters(), Params()
    labels = (
        f"this scene's motor 2 (n2 = {scene_p.n2:g}, Ia2 = {scene_p.Ia2:g} kg·m²)",
        f"the default motor 2 (instead of {default.n2:g} and {default.Ia2:g} kg·m²)",
    )
    for label, p in zip(labels, (scene_p, default), strict=True):
        top, rms, size = armature_gap(p)
        share = 100 * rms / size
        lines.append(
            f"- {label}: joint 1 misses up to {top[0]:.3g} N·m (RMS {rms[0]:.3g}, {share[0]:.2g} % of its "
            f"RMS torque), joint 2 up to {top[1]:.3g} N·m (RMS {rms[1]:.3g}, {share[1]:.2g} %)."
        )
    return "\n".join(lines)

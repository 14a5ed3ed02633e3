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


# The block's words per language (lessons/content/<lang>/17-appendix-rotors.md); the figures are the same
# computation, formatted the same way, so every edition shows the English block's numbers.
WORDS = {
    "en": {
        "intro": "Measured with MuJoCo on the Motion tab's sinusoid from this scene's posture (amplitudes "
        "{a1}° and {a2}°, {f1} and {f2} Hz, {T} s), friction off, against the four solids:",
        "scene": "this scene's motor 2 (n2 = {n2}, Ia2 = {Ia2} kg·m²)",
        "default": "the default motor 2 (instead of {n2} and {Ia2} kg·m²)",
        "line": "- {label}: joint 1 misses up to {top1} N·m (RMS {rms1}, {share1} % of its RMS torque), "
        "joint 2 up to {top2} N·m (RMS {rms2}, {share2} %).",
    },
    "fr": {
        "intro": "Mesuré avec MuJoCo sur la sinusoïde de l'onglet Mouvement à partir de la posture de cette "
        "scène (amplitudes {a1}° et {a2}°, {f1} et {f2} Hz, {T} s), frottement désactivé, par rapport "
        "aux quatre solides :",
        "scene": "le moteur 2 de cette scène (n2 = {n2}, Ia2 = {Ia2} kg·m²)",
        "default": "le moteur 2 par défaut (au lieu de {n2} et {Ia2} kg·m²)",
        "line": "- {label} : il manque à l'articulation 1 jusqu'à {top1} N·m (RMS {rms1}, {share1} % de son "
        "couple RMS), à l'articulation 2 jusqu'à {top2} N·m (RMS {rms2}, {share2} %).",
    },
    "de": {
        "intro": "Gemessen mit MuJoCo an der Sinusbewegung des Tabs Bewegung, ausgehend von der Stellung "
        "dieser Szene (Amplituden {a1}° und {a2}°, {f1} und {f2} Hz, {T} s), ohne Reibung, verglichen "
        "mit den vier Körpern:",
        "scene": "Motor 2 dieser Szene (n2 = {n2}, Ia2 = {Ia2} kg·m²)",
        "default": "Standardmotor 2 (statt {n2} und {Ia2} kg·m²)",
        "line": "- {label}: Gelenk 1 fehlen bis zu {top1} N·m (RMS {rms1}, {share1} % seines RMS-Moments), "
        "Gelenk 2 bis zu {top2} N·m (RMS {rms2}, {share2} %).",
    },
}


# Each arm's n2 and Ia2 as shown, and its (max 1, max 2, RMS 1, RMS 2, share 1, share 2) of the gap.
Rows = tuple[tuple[dict[str, str], tuple[float, ...]], ...]


def armature_rows() -> Rows:
    """The two arms of the block (lesson 17's scene, the default) with what the armature misses (max, RMS,
    share of the RMS torque per joint): ``Sources.armature``, computed once for the three editions."""
    import lessons
    from dynamics import Params

    scene = next(lesson for lesson in lessons.catalog() if lesson.id == "appendix-rotors").scene
    rows = []
    for p in (scene.parameters(), Params()):
        top, rms, size = armature_gap(p)
        share = 100 * rms / size
        rows.append(({"n2": f"{p.n2:g}", "Ia2": f"{p.Ia2:g}"}, (*top, *rms, *share)))
    return tuple(rows)


def armature_block(rows: Rows | None = None, language: str = "en") -> str:
    """Lesson 17: the torque MuJoCo's armature misses per joint, on the lesson's arm and the default one,
    in the words of that ``language``'s edition (``rows``: ``armature_rows()``, computed when not given)."""
    words = WORDS[language]
    lines = [
        words["intro"].format(
            a1=f"{AMPLITUDE_DEG[0]:g}",
            a2=f"{AMPLITUDE_DEG[1]:g}",
            f1=f"{FREQUENCY_HZ[0]:g}",
            f2=f"{FREQUENCY_HZ[1]:g}",
            T=f"{DURATION:g}",
        ),
        "",
    ]
    # The lesson's checker reads "n2 = 5" as a claim about the scene's arm, "instead of a and b" as the
    # default arm's values: the two lines are written that way.
    for kind, (arm, figures) in zip(("scene", "default"), rows or armature_rows(), strict=True):
        top1, top2, rms1, rms2, share1, share2 = figures
        lines.append(
            words["line"].format(
                label=words[kind].format(**arm),
                top1=f"{top1:.3g}",
                top2=f"{top2:.3g}",
                rms1=f"{rms1:.3g}",
                rms2=f"{rms2:.3g}",
                share1=f"{share1:.2g}",
                share2=f"{share2:.2g}",
            )
        )
    return "\n".join(lines)


def armature_block_fr(rows: Rows | None = None) -> str:
    """The block of lesson 17's French edition."""
    return armature_block(rows, "fr")


def armature_block_de(rows: Rows | None = None) -> str:
    """The block of lesson 17's German edition."""
    return armature_block(rows, "de")

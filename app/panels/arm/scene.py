"""The 3D arm: base, links, joints, centres of mass, frames R0-R2, gravity and a torque dial at each joint.

The scene tree mirrors the kinematic chain, so moving a joint is one rotation: ``/arm`` holds R0 (its
orientation says whether the arm moves in the vertical or the horizontal plane), ``/arm/link1`` turns
by θ1 about z0, ``/arm/link1/link2`` sits at O2 = l1 x1 and turns by θ2 about z1. In R0, x0 is
horizontal, y0 is the note's "up" (heights z_G in §2.2), and z0 is the joint axis.

Each joint carries a dial that turns with the link it drives: concentric tracks, one per torque part plus
the total (outermost, dark), and on each track a marker whose angle from the link is proportional to that
part of the torque, on the side the torque turns the link. The tracks and the markers are drawn once;
each marker sits on a pivot at the joint, and a render only turns the pivots (one rotation each), so
the browser rebuilds no geometry.

What the browser draws is chosen for machines without a GPU, where each frame is drawn on the CPU and the
page waits for it (measured with a Chromium trace, ms per frame): dial tracks and floor grid as plain
static meshes (viser's world-thickness lines cost ~25 ms, its grid shader ~10; each grid line ~1, so a
line every 20 cm), markers as plain spheres on pivots (as one batched mesh moved by positions, the
markers cost ~3 of a playing frame's ~30 ms), no shadows, no environment map (~30: it is sampled at
every pixel) but a hemisphere light.
"""

from __future__ import annotations

import numpy as np
import viser

from dynamics import Params
from lessons.i18n import ENGLISH, Translator

from ...readout import PARTS, Readout
from ...theme import PART_COLORS, TOTAL_COLOR, rgb

LINK_COLOR = (160, 170, 185)
JOINT_COLOR = (70, 75, 90)
COM_COLOR = (230, 190, 40)
WIDTH, THICKNESS = 0.03, 0.012  # link cross-section, m (drawing only)
DIAL_SWEEP = 0.75 * np.pi  # a full-scale torque puts its marker this far from the link, either way
ARC_SEGMENTS = 48
TRACK_COLOR = (205, 208, 214)
TRACK_WIDTH = 0.002  # m
FLOOR_SIZE, FLOOR_SPACING = 1.6, 0.2  # m: the floor grid under the arm (a 20 cm scale)
MARKER_RADIUS = 0.0055  # m; the total's marker is 1.5 times larger
FULL_SCALE = 3.0  # N·m: a torque this large puts its marker DIAL_SWEEP from the link
DIALS = ("/arm/link1/dial1", "/arm/link1/link2/dial2")  # each joint's dial, in the link it drives


def marker_node(joint: int, k: int) -> str:
    """Scene name of the pivot of marker ``k`` (the parts in PARTS order, then the total) of a dial."""
    return f"{DIALS[joint]}/marker{k}"


# R0 in world coordinates (viser's world has z up): vertical plane -> y0 is world z, z0 is world -y.
VERTICAL_WXYZ = (np.cos(np.pi / 4), np.sin(np.pi / 4), 0.0, 0.0)
HORIZONTAL_WXYZ = (1.0, 0.0, 0.0, 0.0)


def wxyz_about_z(angle: float) -> tuple[float, float, float, float]:
    """Quaternion of a rotation by ``angle`` (rad) about the local z axis."""
    return (float(np.cos(angle / 2)), 0.0, 0.0, float(np.sin(angle / 2)))


def arc_band(radius: float, width: float, start: float, sweep: float) -> tuple[np.ndarray, np.ndarray]:
    """A flat band along an arc of the local xy plane, from ``start`` over ``sweep`` (rad), ``width`` wide:
    (vertices (2(n+1), 3) float32, faces (2n, 3) uint32) with n = ARC_SEGMENTS, faces turning about +z.

    A mesh, not line segments: viser draws lines of a world thickness with a shader that a browser
    without a GPU pays ~25 ms a frame for (dial tracks drawn as lines), a static band almost nothing."""
    a = start + np.linspace(0.0, sweep, ARC_SEGMENTS + 1)
    rings = [radius - width / 2, radius + width / 2]
    vertices = np.concatenate(
        [np.stack([r * np.cos(a), r * np.sin(a), np.zeros_like(a)], axis=-1) for r in rings]
    ).astype(np.float32)
    i = np.arange(ARC_SEGMENTS)
    outer = i + ARC_SEGMENTS + 1
    faces = np.concatenate([np.stack([i, outer, i + 1], -1), np.stack([i + 1, outer, outer + 1], -1)])
    return vertices, faces.astype(np.uint32)


def grid_lines(size: float, spacing: float, width: float) -> tuple[np.ndarray, np.ndarray]:
    """Lines every ``spacing`` across a ``size`` × ``size`` square of the local xy plane, each a thin flat
    strip ``width`` wide: (vertices float32, faces uint32) of one static mesh.

    Not viser's grid, nor a plane: in a browser without a GPU, both cost every pixel of the floor they
    cover (a grey plane ~20 ms a frame, viser's grid shader ~10); a strip costs ~1 ms a frame, so the
    floor has few of them."""
    ticks = np.arange(-size / 2, size / 2 + spacing / 2, spacing)
    h, w = size / 2, width / 2
    quads = [[(-h, t - w), (h, t - w), (h, t + w), (-h, t + w)] for t in ticks]  # along x
    quads += [[(t - w, -h), (t + w, -h), (t + w, h), (t - w, h)] for t in ticks]  # along y
    xy = np.array(quads, dtype=np.float64).reshape(-1, 2)
    vertices = np.column_stack([xy, np.zeros(len(xy))]).astype(np.float32)
    k = 4 * np.arange(len(quads))[:, None]
    faces = np.concatenate([k + np.array([0, 1, 2]), k + np.array([0, 2, 3])]).astype(np.uint32)
    return vertices, faces


def dial_radii(n: int) -> np.ndarray:
    """Radii of the n tracks of a dial, m (the parts inside, the total outermost)."""
    return 0.04 + 0.012 * np.arange(n)


def marker_angles(values: np.ndarray, full_scale: float) -> np.ndarray:
    """Each marker's angle from the link, rad: value / full_scale × DIAL_SWEEP, clipped at full scale."""
    return np.clip(np.asarray(values, dtype=np.float64) / full_scale, -1.0, 1.0) * DIAL_SWEEP


LABEL_OFFSET = 0.02  # m, from each centre of mass along the link's y axis


def label_positions(q: tuple[float, float], p: Params, vertical: bool) -> list[tuple[float, float, float]]:
    """Where the G1 and G2 labels go in the world frame: beside each sphere (``_build_geometry``), turned
    with its link (θ1, then θ2 about O2) and with the arm's plane."""
    c1, s1 = np.cos(q[0]), np.sin(q[0])
    c12, s12 = np.cos(q[0] + q[1]), np.sin(q[0] + q[1])
    d = LABEL_OFFSET
    in_arm = [
        (p.c1 * c1 - d * s1, p.c1 * s1 + d * c1, THICKNESS),
        (p.l1 * c1 + p.c2 * c12 - d * s12, p.l1 * s1 + p.c2 * s12 + d * c12, 2 * THICKNESS),
    ]
    if not vertical:
        return [(float(x), float(y), float(z)) for x, y, z in in_arm]
    return [(float(x), float(-z), float(y)) for x, y, z in in_arm]  # VERTICAL_WXYZ: 90° about x


class ArmScene:
    """Owns the arm's scene nodes for one scene (a tab's, or the shared one)."""

    def __init__(
        self, scene: viser.SceneApi, full_scale: float = FULL_SCALE, *, tr: Translator = ENGLISH
    ) -> None:
        self.tr = tr
        self.scene = scene
        self.full_scale = full_scale  # N·m drawn as an arc of ARC_SWEEP
        self._geometry: tuple | None = None
        self._vertical: bool | None = None
        self._angles: dict[str, float] = {}  # each turning node's angle as last sent, rad
        self._label_positions: list[tuple[float, float, float]] = []  # the G labels' as last sent, m
        scene.set_up_direction("+z")
        # In a browser without a GPU (software WebGL) every frame is drawn on the CPU, and the page waits
        # for it: no shadows (a third of a frame), and no environment map (its image-based lighting is
        # sampled at every pixel of every surface: half of the frame) but a hemisphere light instead,
        # which looks much the same on these plain colours.
        scene.configure_default_lights(cast_shadow=False)
        scene.configure_environment_map(None)
        scene.add_light_hemisphere("/fill", ground_color=(120, 120, 130), intensity=1.5)
        vertices, faces = grid_lines(FLOOR_SIZE, FLOOR_SPACING, 0.003)
        scene.add_mesh_simple(
            "/floor", vertices, faces, color=(185, 185, 192), side="double", cast_shadow=False,
            receive_shadow=False, position=(0.0, 0.0, -0.45),
        )  # fmt: skip
        self.arm = scene.add_frame("/arm", show_axes=False)
        self.frames = [
            scene.add_frame("/arm/R0", axes_length=0.08, axes_radius=0.003),
            scene.add_frame("/arm/link1/R1", axes_length=0.08, axes_radius=0.003),
            scene.add_frame("/arm/link1/link2/R2", axes_length=0.08, axes_radius=0.003),
        ]
        self.link1 = scene.add_frame("/arm/link1", show_axes=False)
        self.link2 = scene.add_frame("/arm/link1/link2", show_axes=False)
        self.gravity_arrow = scene.add_arrows(
            "/gravity", np.array([[[-0.3, 0.0, 0.25], [-0.3, 0.0, 0.05]]]), (90, 90, 200),
            shaft_radius=0.005, head_radius=0.014, head_length=0.03,
        )  # fmt: skip
        self.gravity_label = scene.add_label("/gravity/label", "g", position=(-0.28, 0.0, 0.15))
        self.table = scene.add_box(
            "/table",
            color=(225, 215, 195),
            dimensions=(0.9, 0.9, 0.01),
            position=(0.1, 0.0, -0.03),
            visible=False,
        )
        # The G1, G2 labels sit on a still frame and are placed at their spheres by the server at every
        # render. viser's labels read their parent's world matrix before three.js updates it for the frame:
        # under a moving link a label lags its sphere by one drawn frame (150-200 px in a GPU-less browser
        # playing a run), and stays there when that was the last frame drawn.
        scene.add_frame("/labels", show_axes=False)
        self.com_labels = [scene.add_label(f"/labels/{name}", name) for name in ("G1", "G2")]
        self._make_dials()

    def show_frames(self, visible: bool) -> None:
        for frame in self.frames:
            frame.visible = visible

    def _build_geometry(self, p: Params) -> None:
        """(Re)draw what depends on the parameters: link lengths, joints, centres of mass."""
        s, l1, l2 = self.scene, p.l1, p.l2
        c1, c2 = p.c1, p.c2
        s.add_box("/arm/base", color=JOINT_COLOR, dimensions=(0.08, 0.08, 0.04), position=(0, 0, -0.04))
        s.add_cylinder("/arm/joint1", radius=0.022, height=0.03, color=JOINT_COLOR)
        s.add_box(
            "/arm/link1/body", color=LINK_COLOR, dimensions=(l1, WIDTH, THICKNESS), position=(l1 / 2, 0, 0)
        )
        s.add_icosphere("/arm/link1/G1", radius=0.011, color=COM_COLOR, position=(c1, 0, THICKNESS))
        self.link2.position = (l1, 0.0, 0.0)
        s.add_cylinder("/arm/link1/link2/joint2", radius=0.018, height=0.03, color=JOINT_COLOR)
        s.add_box(
            "/arm/link1/link2/body", color=LINK_COLOR, dimensions=(l2, WIDTH * 0.8, THICKNESS),
            position=(l2 / 2, 0, THICKNESS),
        )  # fmt: skip
        s.add_icosphere("/arm/link1/link2/G2", radius=0.011, color=COM_COLOR, position=(c2, 0, 2 * THICKNESS))

    def _set_plane(self, vertical: bool) -> None:
        self.arm.wxyz = VERTICAL_WXYZ if vertical else HORIZONTAL_WXYZ
        self.table.visible = not vertical
        self.gravity_label.text = "g" if vertical else self.tr._("g (normal to the plane: no torque)")

    def render(self, r: Readout) -> None:
        st = r.state
        p = st.params
        geometry = (p.l1, p.l2, p.c1, p.c2)
        if geometry != self._geometry:
            self._build_geometry(p)
            self._geometry = geometry
        if st.gravity != self._vertical:
            self._set_plane(st.gravity)
            self._vertical = st.gravity
        self._turn(self.link1, st.q[0])
        self._turn(self.link2, st.q[1])
        placed = label_positions(st.q, p, st.gravity)
        if placed != self._label_positions:  # a viser assignment costs its casts even when unchanged
            for label, position in zip(self.com_labels, placed, strict=True):
                label.position = position
            self._label_positions = placed
        for j in (0, 1):  # dial 1 turns with link 1, dial 2 with link 2
            self._draw_dial(j, np.array([*(r.parts[name][j] for name in PARTS), r.total[j]]))

    def _make_dials(self) -> None:
        """Each joint's dial, in the frame of the link it drives: the tracks (static) and, on each track, a
        marker on a pivot at the joint, whose rotation is all that a render sends."""
        colors = [*(PART_COLORS[p] for p in PARTS), TOTAL_COLOR]
        radii = dial_radii(len(colors))
        bands = [arc_band(r, TRACK_WIDTH, -DIAL_SWEEP, 2 * DIAL_SWEEP) for r in radii]
        track_vertices = np.concatenate([v for v, _ in bands])
        track_faces = np.concatenate([f + k * len(bands[0][0]) for k, (_, f) in enumerate(bands)])
        self.dials: list[list[viser.FrameHandle]] = []
        for joint, name in enumerate(DIALS):
            self.scene.add_frame(name, show_axes=False, position=(0.0, 0.0, 0.02))
            self.scene.add_mesh_simple(
                f"{name}/tracks", track_vertices, track_faces, color=TRACK_COLOR, side="double",
                cast_shadow=False, receive_shadow=False,
            )  # fmt: skip
            pivots = []
            for k, (radius, color) in enumerate(zip(radii, colors, strict=True)):
                pivots.append(self.scene.add_frame(marker_node(joint, k), show_axes=False))
                total = k == len(colors) - 1
                self.scene.add_icosphere(
                    f"{marker_node(joint, k)}/ball", radius=MARKER_RADIUS * (1.5 if total else 1.0),
                    color=rgb(color), subdivisions=2, position=(float(radius), 0.0, 0.0), cast_shadow=False,
                    receive_shadow=False,
                )  # fmt: skip
            self.dials.append(pivots)

    def _draw_dial(self, joint: int, values: np.ndarray) -> None:
        for pivot, angle in zip(self.dials[joint], marker_angles(values, self.full_scale), strict=True):
            self._turn(pivot, float(angle))

    def _turn(self, node: viser.FrameHandle, angle: float) -> None:
        """Turn ``node`` to ``angle`` about its z axis, unless it is there already. viser skips an
        unchanged rotation too, but only after ~80 µs of casts and comparisons; a render turns twelve
        nodes, and a slider move changes a few (θ1: link 1, the gravity and total markers)."""
        if self._angles.get(node.name) != angle:
            node.wxyz = wxyz_about_z(angle)
            self._angles[node.name] = angle

"""The 3D scene: the dial tracks and the floor grid are plain meshes (what a browser without a GPU draws
cheaply) and they are the shapes they stand for; each dial's markers turn on their tracks by their
part of the torque."""

from __future__ import annotations

import numpy as np
import pytest

from app.panels.arm.scene import ARC_SEGMENTS, DIAL_SWEEP, arc_band, dial_radii, grid_lines, marker_node
from app.readout import PARTS, read


def triangle_areas(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Signed areas of the triangles in the xy plane (positive: counter-clockwise seen from +z)."""
    a, b, c = (vertices[faces[:, k]].astype(np.float64) for k in range(3))
    u, v = b - a, c - a
    return 0.5 * (u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])


@pytest.mark.parametrize("radius", list(dial_radii(5)))
def test_a_dial_track_is_a_band_along_its_arc(radius):
    width = 0.002
    vertices, faces = arc_band(radius, width, -DIAL_SWEEP, 2 * DIAL_SWEEP)
    assert vertices.dtype == np.float32 and faces.dtype == np.uint32
    assert len(faces) == 2 * ARC_SEGMENTS and faces.max() == len(vertices) - 1
    assert np.all(vertices[:, 2] == 0)
    r = np.hypot(vertices[:, 0], vertices[:, 1])
    np.testing.assert_allclose(
        np.sort(np.unique(r.round(7))), [radius - width / 2, radius + width / 2], atol=1e-6
    )
    angles = np.arctan2(vertices[:, 1], vertices[:, 0])
    np.testing.assert_allclose([angles.min(), angles.max()], [-DIAL_SWEEP, DIAL_SWEEP], atol=1e-6)
    areas = triangle_areas(vertices, faces)
    assert np.all(areas > 0)  # every face turns the same way: no hole, no fold
    # the annulus sector, as a polygon of ARC_SEGMENTS sides: n sin(dθ) (R² − r²) / 2 with R² − r² = 2 r w
    step = 2 * DIAL_SWEEP / ARC_SEGMENTS
    np.testing.assert_allclose(areas.sum(), ARC_SEGMENTS * np.sin(step) * radius * width, rtol=1e-5)


def test_the_floor_grid_is_a_strip_at_every_line():
    size, spacing, width = 1.6, 0.1, 0.002
    vertices, faces = grid_lines(size, spacing, width)
    lines = round(size / spacing) + 1
    assert len(faces) == 2 * 2 * lines and faces.max() == len(vertices) - 1
    assert np.all(np.abs(vertices[:, :2]) <= size / 2 + width / 2 + 1e-6) and np.all(vertices[:, 2] == 0)
    areas = triangle_areas(vertices, faces)
    assert np.all(np.abs(areas) > 0)
    np.testing.assert_allclose(np.abs(areas).sum(), 2 * lines * size * width, rtol=1e-5)
    # a strip along x at every multiple of the spacing, from edge to edge
    along_x = vertices[: 4 * lines].reshape(lines, 4, 3)
    np.testing.assert_allclose(
        along_x[:, :, 1].mean(axis=1), np.linspace(-size / 2, size / 2, lines), atol=1e-6
    )
    np.testing.assert_allclose(np.ptp(along_x[:, :, 0], axis=1), size, atol=1e-6)


def test_each_marker_turns_on_its_own_track_by_its_part_of_the_torque(view):
    view.controls.sliders["q", 0].value = 30.0
    view.controls.sliders["q", 1].value = 45.0
    view.controls.sliders["qd", 0].value = 6.0
    view.controls.sliders["qdd", 0].value = 50.0
    view.controls.sliders["qdd", 1].value = -40.0
    assert view.session.wait_rendered()
    scene = view.scene
    r = read(view.session.state)
    nodes = scene.scene._handle_from_node_name
    shown = []
    for j in (0, 1):
        values = [*(float(r.parts[p][j]) for p in PARTS), float(r.total[j])]
        shown += values
        for k, (value, radius) in enumerate(zip(values, dial_radii(len(values)), strict=True)):
            w, x, y, z = nodes[marker_node(j, k)].wxyz
            angle = 2 * np.arctan2(z, w)
            assert (x, y) == (0.0, 0.0)  # about the joint axis
            expected = np.clip(value / scene.full_scale, -1, 1) * DIAL_SWEEP
            assert angle == pytest.approx(expected, abs=1e-9)
            assert nodes[f"{marker_node(j, k)}/ball"].position == pytest.approx((radius, 0.0, 0.0))
    assert any(abs(v) > scene.full_scale for v in shown)  # clipped at full scale: this state shows it


def test_a_render_turns_only_the_nodes_that_moved(view, monkeypatch):
    """θ1 moves link 1 and, of the markers, only gravity's and the total's (the inertial part H(θ2) q̈,
    the Coriolis part and friction do not depend on θ1): five rotations of the twelve turning nodes.
    viser would skip the others too, but only after ~80 µs each of casts and comparisons."""
    from app.panels.arm import scene as scene_module

    assert view.session.wait_rendered()  # the defaults: at rest, every torque within full scale
    turned = []
    original = scene_module.wxyz_about_z
    monkeypatch.setattr(scene_module, "wxyz_about_z", lambda a: turned.append(a) or original(a))
    view.controls.sliders["q", 0].value = 20.0
    assert view.session.wait_rendered()
    g = PARTS.index("gravity")
    nodes = view.scene.scene._handle_from_node_name
    moved = {"/arm/link1", *(marker_node(j, k) for j in (0, 1) for k in (g, len(PARTS)))}
    assert len(turned) == len(moved)
    for name in moved:
        w, _, _, z = nodes[name].wxyz
        assert any(2 * np.arctan2(z, w) == pytest.approx(a, abs=1e-12) for a in turned), name


def _world(nodes, name: str, local=(0.0, 0.0, 0.0)) -> np.ndarray:
    """A point given in node ``name``'s frame, in the world: composing the poses the server sent."""
    point = np.asarray(local, dtype=np.float64)
    while name:
        node = nodes.get(name)
        if node is not None:
            w, x, y, z = node.wxyz
            R = np.array(
                [
                    [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                    [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                    [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
                ]
            )
            point = R @ point + np.asarray(node.position, dtype=np.float64)
        name = name.rpartition("/")[0]
    return point


@pytest.mark.parametrize("gravity", [True, False])
def test_the_g_labels_sit_beside_their_spheres_at_every_pose_under_a_still_parent(view, gravity):
    """viser's labels read their parent's world matrix a drawn frame late: under a turning link a label
    lags its sphere (150-200 px in a replay). So each label's parent never moves, and the server puts the
    label beside its sphere, along the link's y axis, at every render."""
    from app.panels.arm.scene import LABEL_OFFSET
    from app.state import ArmState

    nodes = view.scene.scene._handle_from_node_name
    for q in [(0.0, 0.0), (0.7, -1.9), (-2.5, 2.2)]:
        view.apply(ArmState(q=q, gravity=gravity))
        assert view.session.wait_rendered()
        for label, sphere in (("/labels/G1", "/arm/link1/G1"), ("/labels/G2", "/arm/link1/link2/G2")):
            link = sphere.rpartition("/")[0]
            beside = _world(nodes, sphere) + (_world(nodes, link, (0, LABEL_OFFSET, 0)) - _world(nodes, link))
            np.testing.assert_allclose(_world(nodes, label), beside, atol=1e-12)
            parents = [n for n in nodes if label.startswith(n + "/")]
            assert all(
                np.allclose(nodes[n].wxyz, (1, 0, 0, 0)) and not np.any(nodes[n].position) for n in parents
            )

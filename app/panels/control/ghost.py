"""A translucent ghost of the arm in the 3D scene: where the reference wants the arm to be.

Its own tree, ``/ghost/link1/link2``, mirrors the arm's (``app.panels.arm.scene``) so a pose is two rotations;
it is drawn in the vertical plane, where the control lab's arm moves, and hidden until a run is shown.
"""

from __future__ import annotations

import viser

from dynamics import Params

from ..arm.scene import THICKNESS, VERTICAL_WXYZ, WIDTH, wxyz_about_z

GHOST_COLOR = (90, 150, 255)
GHOST_OPACITY = 0.35


class Ghost:
    """The ghost arm of one scene (a tab's, or the shared one)."""

    def __init__(self, scene: viser.SceneApi, p: Params | None = None) -> None:
        p = p or Params()
        self.root = scene.add_frame("/ghost", show_axes=False, wxyz=VERTICAL_WXYZ, visible=False)
        self.link1 = scene.add_frame("/ghost/link1", show_axes=False)
        self.link2 = scene.add_frame("/ghost/link1/link2", show_axes=False, position=(p.l1, 0.0, 0.0))
        for name, length, width, z in (
            ("link1", p.l1, WIDTH, 0.0),
            ("link1/link2", p.l2, 0.8 * WIDTH, THICKNESS),
        ):
            scene.add_box(
                f"/ghost/{name}/body",
                color=GHOST_COLOR,
                dimensions=(length, width * 1.15, THICKNESS * 1.15),
                position=(length / 2, 0.0, z),
                opacity=GHOST_OPACITY,
                cast_shadow=False,
                receive_shadow=False,
            )

    def show(self, q: tuple[float, float]) -> None:
        """Put the ghost at the joint angles ``q`` (rad) and make it visible."""
        self.link1.wxyz = wxyz_about_z(q[0])
        self.link2.wxyz = wxyz_about_z(q[1])
        self.root.visible = True

    def hide(self) -> None:
        self.root.visible = False

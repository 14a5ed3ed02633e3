"""The rest of a page waits for its first paint, so that the numbers and sliders show first.

A browser without a GPU paints nothing while it mounts: the view's first batch (the torques, the
equations, the sliders) is followed within ~0.1 s by the rest (the 3D scene, the labs' tabs), and the
page used to paint the torques only once all of it was mounted (measured with
``python -m tests.benchmarks.page``:
navigation to the torques painted 1.3-1.5x a bare viser page; without the rest 0.97x).

viser's page holds every message behind a render request until it has captured that frame, which it
does one frame after applying what came before the request (viser 1.1.1,
``client/src/MessageHandler.tsx``: "commit_wait", then "capture"). So a tiny capture requested between
the two batches makes the page paint the first before it mounts the rest: the server waits for
nothing, and no delay is tuned to a machine (a fast page captures a frame sooner). The page answers
with a few hundred bytes of JPEG that nobody awaits; the gate lets that answer in
(``app.serving.ingress``) and viser, with no handler for it, drops it. A page opened in a background tab
captures when it is first shown, and mounts the rest then.
"""

from __future__ import annotations

import secrets

import viser

from . import viser_private as vp

SIDE = 8  # pixels of the capture: the smallest a JPEG encodes at once
MAX_ANSWER_BYTES = 16_384  # what the gate lets a capture's answer carry (an 8x8 JPEG is < 1 KB)


def send_then_hold_the_rest(client: viser.ClientHandle) -> None:
    """Send what ``client`` has been queued so far; hold what follows until its page has painted it."""
    client.flush()
    vp.queue_to(  # not get_render: it would wait for the answer
        client,
        vp.GetRenderRequestMessage(
            "image/jpeg",
            height=SIDE,
            width=SIDE,
            quality=50,
            wxyz=(1.0, 0.0, 0.0, 0.0),
            position=(0.0, 0.0, 1.0),
            fov=1.0,
            render_uuid=f"first-paint-{secrets.token_hex(8)}",  # each request its own (viser's key)
        ),
    )
    client.flush()

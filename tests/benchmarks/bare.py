"""A bare viser page of the same version, the baseline the app's page is measured against.

Two sliders, one HTML cell holding a number (``data-quantity="Gamma1"``, like the app's torque cell)
and three boxes in the scene that turn with the first slider: what any viser page costs the browser,
so that the app's own cost shows as a ratio measured in the same run on the same machine.

Its playback is as plain: "Play from the current state" turns the boxes and rewrites the cell at up to
``FPS`` frames a second from a thread (the app's player rate), the time slider following at 10 Hz as
the app's does, until "Pause": what playing costs any viser page.
"""

from __future__ import annotations

import math
import threading
import time

import viser

# The app's player's rates (its frames a second, the time slider's updates) and the motion's length, by
# which the benchmark finds the time slider.
from app.panels.arm.motion import CLOCK_EVERY, DURATION, FPS


def serve(port: int) -> viser.ViserServer:
    """Serve the bare page on 127.0.0.1:``port`` (each tab its own GUI and scene, as in the app)."""
    server = viser.ViserServer(host="127.0.0.1", port=port, label="bare viser")
    server.gui.configure_theme(show_share_button=False, show_logo=False)
    players: dict[int, threading.Event] = {}  # each tab's "playing", cleared when it leaves

    def connect(client: viser.ClientHandle) -> None:
        gui, scene = client.gui, client.scene
        boxes = [
            scene.add_box(
                f"/box{i}", color=(90, 120, 200), dimensions=(0.2, 0.05, 0.05), position=(0, 0, i * 0.1)
            )
            for i in range(3)
        ]
        sliders = [
            gui.add_slider(f"s{i}", min=-180.0, max=180.0, step=1.0, initial_value=0.0) for i in (1, 2)
        ]
        cell = gui.add_html('<div data-quantity="Gamma1">+0.0000</div>')
        clock = gui.add_slider("time [s]", min=0.0, max=DURATION, step=0.01, initial_value=0.0)
        play, pause = gui.add_button("Play from the current state"), gui.add_button("Pause")
        playing = players[client.client_id] = threading.Event()

        def show(a: float) -> None:
            value = math.cos(a) + 0.1 * math.sin(math.radians(sliders[1].value))
            cell.content = f'<div data-quantity="Gamma1">{value:+.4f}</div>'
            for i, box in enumerate(boxes):
                box.wxyz = (math.cos((i + 1) * a / 2), 0.0, 0.0, math.sin((i + 1) * a / 2))
            client.flush()

        def run() -> None:
            start = time.monotonic()
            last_slider = -math.inf
            while playing.is_set():
                t = (time.monotonic() - start) % DURATION
                show(math.sin(2 * math.pi * t / 4.0))
                if time.monotonic() - last_slider >= CLOCK_EVERY:
                    clock.value, last_slider = round(t, 2), time.monotonic()
                time.sleep(1.0 / FPS)

        def start_playing(_: viser.GuiEvent) -> None:
            if not playing.is_set():
                playing.set()
                threading.Thread(target=run, name="bare-player", daemon=True).start()

        play.on_click(start_playing)
        pause.on_click(lambda _: playing.clear())
        for s in sliders:
            s.on_update(lambda _: show(math.radians(sliders[0].value)))

    def disconnect(client: viser.ClientHandle) -> None:
        players.pop(client.client_id, threading.Event()).clear()

    server.on_client_connect(connect)
    server.on_client_disconnect(disconnect)
    return server

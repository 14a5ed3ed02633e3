"""What the tests and the benchmarks share: a websocket client that speaks viser's protocol
(``viser_client``), free ports and the browser's flags (``chromium``), waiting on a condition (``waiting``),
coroutines run from a test (``aio``). No shipped module imports them."""

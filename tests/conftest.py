"""Fixtures shared by the app's server-side tests: one real server with one shared view, and a server
of the default mode (one arm per tab) for each module that connects clients to it."""

from __future__ import annotations

import zlib

import numpy as np
import pytest

from app.server import ArmView, start
from app.state import ArmState
from tests.support.chromium import free_port


@pytest.fixture(scope="session")
def app():
    """The app in --shared mode: its one view is built on server.gui, drivable without a browser."""
    a = start(port=free_port(), shared=True)
    yield a
    a.stop()


@pytest.fixture(scope="session")
def optimised():
    """The lab's default optimised excitation over 10 s at 1 kHz (``optimise_trajectory``'s result),
    computed once for the suite: the energy model's, the accuracy's and the trajectory's tests identify
    on it (each took 15-45 s to compute it again)."""
    from dynamics.identification import optimise_trajectory, sample_times

    return optimise_trajectory(sample_times(10.0, 1000.0))


@pytest.fixture(scope="module")
def served():
    """The app in its default mode (one arm per tab) on a free port, one server per test module."""
    a = start(port=free_port())
    yield a
    a.stop()


@pytest.fixture
def view(app) -> ArmView:
    v = app.views[-1]
    v.apply(ArmState())  # defaults before each test
    assert v.session.wait_rendered()
    return v


@pytest.fixture
def rng(request) -> np.random.Generator:
    """A random generator of this test's own, seeded from its name: a failure reproduces when the test
    runs alone, whatever ran before it."""
    return np.random.default_rng(zlib.crc32(request.node.nodeid.encode()))

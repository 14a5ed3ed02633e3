"""viser's callback pool, with threads that leave once idle.

viser 1.1.1 runs every callback (a slider's ``on_update``, a client's connect and disconnect) in one
``ThreadPoolExecutor(max_workers=32)`` of the server. The standard pool never lets a thread go: after
a hall has come and left, the 32 threads a burst of connections started stay for the server's life,
so "threads come back to where they were" fails without anything having leaked. This pool has the
same bound and the same order (one queue, first in first out), and a thread that has had nothing to
do for ``idle_seconds`` exits; the next burst starts threads again (~0.1 ms each).

:func:`install` puts it in place of viser's own in the server and in the server-wide GUI and scene
APIs, before any client has connected (each client's APIs take the server's pool when it connects).
It reads viser's private ``_thread_executor`` attributes, which is why viser is pinned.
"""

from __future__ import annotations

import itertools
import queue
import threading
from collections.abc import Callable
from concurrent.futures import Executor, Future, ThreadPoolExecutor
from typing import Any

import viser

IDLE_SECONDS = 5.0  # a burst (a hall connecting, a class moving sliders) reuses threads; a lull frees them
MAX_WORKERS = 32  # viser's own bound

_Task = tuple[Future, Callable[..., Any], tuple[Any, ...], dict[str, Any]] | None  # None: exit


class IdleExitPool(Executor):
    """At most ``max_workers`` threads; each exits after ``idle_seconds`` without a task."""

    def __init__(
        self, max_workers: int = MAX_WORKERS, idle_seconds: float = IDLE_SECONDS, name: str = "callback"
    ) -> None:
        if max_workers < 1 or not idle_seconds > 0:
            raise ValueError("max_workers must be at least 1 and idle_seconds positive")
        self._max_workers = max_workers
        self._idle_seconds = idle_seconds
        self._name = name
        self._tasks: queue.SimpleQueue[_Task] = queue.SimpleQueue()
        # Under the lock: tasks in the queue not yet taken, and threads waiting for one (or starting).
        # A submit starts a thread only when the tasks outnumber the waiting threads; a thread that
        # timed out leaves only when no task is queued, so a task never waits for a thread that left.
        self._lock = threading.Lock()
        self._queued = 0
        self._waiting = 0
        self._threads: set[threading.Thread] = set()
        self._numbers = itertools.count()
        self._shutdown = False

    @property
    def threads(self) -> int:
        """Threads alive now (busy or waiting)."""
        with self._lock:
            return len(self._threads)

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        future: Future = Future()
        with self._lock:
            if self._shutdown:
                raise RuntimeError("cannot schedule new futures after shutdown")
            self._tasks.put((future, fn, args, kwargs))
            self._queued += 1
            if self._queued > self._waiting and len(self._threads) < self._max_workers:
                thread = threading.Thread(
                    target=self._work, name=f"{self._name}-{next(self._numbers)}", daemon=True
                )
                self._threads.add(thread)
                self._waiting += 1  # counted as waiting from now: the next submit needs another
                thread.start()
        return future  # else a waiting thread takes it, or the first busy one to finish

    def _work(self) -> None:
        me = threading.current_thread()
        while True:
            try:
                task = self._tasks.get(timeout=self._idle_seconds)
            except queue.Empty:
                with self._lock:
                    if self._queued == 0:  # nothing for this thread: leave
                        self._waiting -= 1
                        self._threads.discard(me)
                        return
                continue  # a task came just after the timeout: take it
            with self._lock:
                self._waiting -= 1
                if task is None:  # shutdown
                    self._threads.discard(me)
                    return
                self._queued -= 1
            future, fn, args, kwargs = task
            if future.set_running_or_notify_cancel():
                try:
                    result = fn(*args, **kwargs)
                except BaseException as exc:  # the future carries it, as the standard pool's does
                    future.set_exception(exc)
                else:
                    future.set_result(result)
            del task, future, fn, args, kwargs  # nothing of a finished task is held while waiting
            with self._lock:
                self._waiting += 1

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        with self._lock:
            self._shutdown = True
            threads = list(self._threads)
        if cancel_futures:
            while True:
                try:
                    task = self._tasks.get_nowait()
                except queue.Empty:
                    break
                if task is not None:
                    with self._lock:
                        self._queued -= 1
                    task[0].cancel()
        for _ in threads:
            self._tasks.put(None)  # after the tasks already queued: they run first
        if wait:
            for thread in threads:
                if thread is not threading.current_thread():
                    thread.join()


def install(server: viser.ViserServer, pool: IdleExitPool | None = None) -> IdleExitPool:
    """Run ``server``'s callbacks in ``pool`` (an :class:`IdleExitPool` by default); call it right
    after making the server, before a client connects. viser's own pool is shut down (it has started
    no thread: a ThreadPoolExecutor starts them at its first task)."""
    pool = pool or IdleExitPool()
    old = server._thread_executor
    if not isinstance(old, ThreadPoolExecutor):
        raise TypeError(f"viser's callback pool is a {type(old).__name__}: is viser 1.1.1 installed?")
    server._thread_executor = pool  # type: ignore[assignment]
    for api in (server.gui, server.scene):
        api._thread_executor = pool  # type: ignore[assignment]
    old.shutdown(wait=False)
    return pool

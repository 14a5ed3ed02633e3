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

No one client may hold more than ``per_client`` of the pool's tasks (queued or running): a student
clicking as fast as the gate allows, each click's callback blocking, once took all 32 threads and the
teacher's sliders waited seconds behind them. A client's further callbacks wait in its own line,
outside the pool, and enter it as its earlier ones finish; one that repeats a callback already waiting
(the same function for the same element, or the camera) replaces it: viser has set the element's
value before it queues the callback, and the callbacks read the value when they run, so the later one
does all the earlier would have. Connect and disconnect callbacks are never held (they set up and free
what a client has).
"""

from __future__ import annotations

import itertools
import logging
import queue
import threading
from collections.abc import Callable, Hashable
from concurrent.futures import Executor, Future, ThreadPoolExecutor
from typing import Any

import viser

from . import viser_private as vp

log = logging.getLogger(__name__)
IDLE_SECONDS = 5.0  # a burst (a hall connecting, a class moving sliders) reuses threads; a lull frees them
MAX_WORKERS = 32  # viser's own bound
PER_CLIENT = 4  # tasks of one client in the pool at once (of 32): a page sends one control's changes
MAX_HELD = 64  # distinct callbacks of one client waiting outside the pool; more are dropped (a script)

# (future, function, args, kwargs, the client it counts against or None); None: a thread exits.
_Task = tuple[Future, Callable[..., Any], tuple[Any, ...], dict[str, Any], int | None] | None


def task_key(fn: Callable[..., Any], args: tuple[Any, ...]) -> tuple[int, Hashable] | None:
    """(the client whose message queued this callback, what a later one of it may replace), or None
    for a callback no client can multiply (a client's connect or disconnect, the server's own)."""
    for arg in args:
        if isinstance(arg, viser.GuiEvent) and isinstance(arg.client_id, int):
            state = vp.handle_state(arg.target)
            target = id(arg.target) if state is None else state.uuid
            return arg.client_id, (fn, target)
        if isinstance(arg, viser.CameraHandle):
            return arg.client.client_id, (fn, "camera")
    return None


class _Share:
    """One client's tasks in the pool, and its callbacks waiting to enter it (oldest first)."""

    def __init__(self) -> None:
        self.in_pool = 0
        self.held: dict[Hashable, tuple[Future, Callable[..., Any], tuple[Any, ...], dict[str, Any]]] = {}


class IdleExitPool(Executor):
    """At most ``max_workers`` threads; each exits after ``idle_seconds`` without a task."""

    def __init__(
        self,
        max_workers: int = MAX_WORKERS,
        idle_seconds: float = IDLE_SECONDS,
        name: str = "callback",
        per_client: int = PER_CLIENT,
    ) -> None:
        if max_workers < 1 or not idle_seconds > 0 or per_client < 1:
            raise ValueError("max_workers and per_client must be at least 1 and idle_seconds positive")
        self._max_workers = max_workers
        self._per_client = per_client
        self._shares: dict[int, _Share] = {}
        self.replaced = 0  # callbacks a later one of the same client replaced while they waited
        self.dropped = 0  # callbacks refused beyond MAX_HELD waiting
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

    def held(self, client_id: int) -> tuple[int, int]:
        """(tasks in the pool, callbacks waiting outside it) of one client."""
        with self._lock:
            share = self._shares.get(client_id)
            return (share.in_pool, len(share.held)) if share is not None else (0, 0)

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        future: Future = Future()
        key = task_key(fn, args)
        done: Future | None = None  # a waiting callback replaced, or this one dropped
        with self._lock:
            if self._shutdown:
                raise RuntimeError("cannot schedule new futures after shutdown")
            if key is None:
                self._put((future, fn, args, kwargs, None))
                return future
            client_id, what = key
            share = self._shares.setdefault(client_id, _Share())
            if share.in_pool < self._per_client:
                share.in_pool += 1
                self._put((future, fn, args, kwargs, client_id))
            elif what in share.held:  # the later one does what the earlier would: it takes its place
                done = share.held[what][0]
                share.held[what] = (future, fn, args, kwargs)
                self.replaced += 1
            elif len(share.held) < MAX_HELD:
                share.held[what] = (future, fn, args, kwargs)
            else:
                done = future
                self.dropped += 1
        if done is not None:
            done.set_result(None)
            if done is future:
                log.warning("client %d: a callback dropped (%d already waiting)", client_id, MAX_HELD)
        return future

    def _put(self, task: _Task) -> None:
        """Queue a task, starting a thread when the tasks outnumber the waiting threads (lock held)."""
        self._tasks.put(task)
        self._queued += 1
        if self._queued > self._waiting and len(self._threads) < self._max_workers:
            thread = threading.Thread(
                target=self._work, name=f"{self._name}-{next(self._numbers)}", daemon=True
            )
            self._threads.add(thread)
            self._waiting += 1  # counted as waiting from now: the next submit needs another
            thread.start()
        # else a waiting thread takes it, or the first busy one to finish

    def _release(self, client_id: int) -> None:
        """A task of this client finished: its oldest waiting callback enters the pool (lock held)."""
        share = self._shares.get(client_id)
        if share is None:
            return
        share.in_pool -= 1
        if share.held and not self._shutdown:
            what = next(iter(share.held))
            future, fn, args, kwargs = share.held.pop(what)
            share.in_pool += 1
            self._put((future, fn, args, kwargs, client_id))
        elif share.in_pool <= 0 and not share.held:
            del self._shares[client_id]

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
            future, fn, args, kwargs, client_id = task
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
                if client_id is not None:
                    self._release(client_id)

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        with self._lock:
            self._shutdown = True
            threads = list(self._threads)
        if cancel_futures:
            with self._lock:
                held = [t[0] for share in self._shares.values() for t in share.held.values()]
                self._shares.clear()
            for future in held:
                future.cancel()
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
    after making the server. A client that connected before (viser answers as soon as it is made) and
    took viser's own pool is served by ``pool`` too: that pool's ``submit`` is ``pool``'s."""
    pool = pool or IdleExitPool()
    old = vp.callback_executor(server)
    if not isinstance(old, ThreadPoolExecutor):
        raise TypeError(f"viser's callback pool is a {type(old).__name__}: is viser 1.1.1 installed?")
    vp.replace_callback_executor(server, pool)
    # viser serves pages from inside ViserServer(): a tab that connected before this line has APIs that
    # hold the old pool (its callbacks failed: "cannot schedule new futures after shutdown", its sliders
    # dead). Whatever holds the old pool submits to this one; it has started no thread of its own.
    old.submit = pool.submit  # type: ignore[method-assign]
    old.shutdown(wait=False)  # any thread it started leaves
    return pool

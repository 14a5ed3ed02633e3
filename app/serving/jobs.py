"""Heavy work of the clients (the lab's trajectory design and runs, later other labs) off the serving path.

A panel submits a plain function with its arguments; the function runs in a bounded pool of worker
*processes* (the optimiser is Python code that holds the GIL: in threads, ten designs at once slowed
every other tab's slider to a crawl), and reports progress through a callback. The runner

- runs at most ``workers`` jobs at once on the server, at most ``per_owner`` for one owner (a client,
  or everyone together with ``--shared``); more is refused with a message, not queued for ever;
- runs the ``lead`` owners' jobs (the lecture's) first, on a worker of their own when the others are
  busy (``reserve``): the explorers' Monte Carlo runs once held the teacher's lab run behind all of
  theirs. Reserving a worker rather than stopping a student's running job keeps every student's work
  (a long Monte Carlo would start again from nothing); it costs an idle process;
- keeps the others in a queue fair between owners (round robin: the next job is of the owner with the
  fewest running, then the one served longest ago), tells each queued job its place in line, and lets
  an owner withdraw a queued job (``Owner.withdraw``);
- runs its workers at a lower priority (``nice``): when the cores are busy, serving comes first;
- calls the panel's callbacks from one thread of its own, never from the worker: ``on_queued(place)``,
  ``on_start()``, ``on_progress(step, fraction)``, then exactly one of ``on_done(result)`` or
  ``on_error(exception)``;
- forgets the jobs of an owner that left (queued ones never run).

A job function is module-level (it is pickled to the worker), takes its arguments and a ``progress``
keyword, ``progress(step: str, fraction: float)``, and returns a picklable result:

>>> def square(x, progress):
...     progress("squaring", 0.5)
...     return x * x
>>> runner = JobRunner(workers=1, processes=False)
>>> done = threading.Event()
>>> job = runner.owner("me").submit(square, 7, on_done=lambda r: done.set())
>>> done.wait(5) and job.result
49
>>> runner.close()
"""

from __future__ import annotations

import itertools
import logging
import multiprocessing
import os
import queue
import threading
import time
from collections import deque
from collections.abc import Callable, Hashable
from concurrent.futures import Executor, Future, ProcessPoolExecutor, ThreadPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from typing import Any

from dynamics.model.text import Text

log = logging.getLogger(__name__)
Progress = Callable[[str, float], None]
PROGRESS_EVERY = 0.1  # s: at most ten progress reports a second per job cross the process boundary
WORKER_NICENESS = 10  # worker processes yield the CPU to the serving process when both want it
PARENT_CHECK = 1.0  # s between a worker's looks at whether the server that started it is still there


class JobRefused(Exception):
    """The owner already has its share of jobs, or the server's queue is full (the message says which)."""


def default_workers() -> int:
    """One core stays for serving: ``cores - 1`` workers, at least one."""
    return max(1, (os.cpu_count() or 1) - 1)


def _noop(*_: Any) -> None:
    pass


@dataclass(eq=False)
class Job:
    """One submitted job: what to run, for whom, and where it stands."""

    id: int
    owner: Hashable
    fn: Callable[..., Any]
    args: tuple[Any, ...]
    on_queued: Callable[[int], None] = _noop
    on_start: Callable[[], None] = _noop
    on_progress: Progress = _noop
    on_done: Callable[[Any], None] = _noop
    on_error: Callable[[BaseException], None] = _noop
    state: str = "queued"  # queued, running, done, failed, cancelled
    place: int = 0  # 1 = next to run, while queued
    result: Any = None
    error: BaseException | None = None
    submitted: float = field(default_factory=time.monotonic)


class Owner:
    """The jobs of one client (what a view hands to its panels)."""

    def __init__(self, runner: JobRunner, key: Hashable) -> None:
        self.runner, self.key = runner, key

    def submit(self, fn: Callable[..., Any], *args: Any, **callbacks: Callable[..., None]) -> Job:
        """Queue ``fn(*args, progress=...)``; raises JobRefused when this owner or the server is full."""
        return self.runner.submit(self.key, fn, *args, **callbacks)

    def cancel(self) -> None:
        """The client left: its queued jobs never run, its running ones report to no one."""
        self.runner.cancel(self.key)

    def withdraw(self, job: Job) -> bool:
        """Take this owner's ``job`` out of the queue before it starts (True), or False: it has started."""
        return job.owner == self.key and self.runner.withdraw(job)


# -- in the worker process -----------------------------------------------------------------------------

_progress_queue: Any = None  # set in each worker process by _init_worker


def _init_worker(progress_queue: Any) -> None:
    global _progress_queue
    _progress_queue = progress_queue
    if hasattr(os, "nice"):
        os.nice(WORKER_NICENESS)
    threading.Thread(target=_exit_with_parent, args=(os.getppid(),), name="parent-watch", daemon=True).start()


def _exit_with_parent(parent: int) -> None:
    """A worker outlives a server killed outright (SIGKILL, a crash): it leaves as soon as it notices."""
    while os.getppid() == parent:
        time.sleep(PARENT_CHECK)
    os._exit(0)


def _run_in_worker(job_id: int, fn: Callable[..., Any], args: tuple[Any, ...]) -> Any:
    last = [0.0]

    def progress(step: str, fraction: float) -> None:
        now = time.monotonic()
        if now - last[0] >= PROGRESS_EVERY or fraction >= 1.0:
            last[0] = now
            _progress_queue.put((job_id, str(step), float(fraction)))

    return fn(*args, progress=progress)


# -- in the server -------------------------------------------------------------------------------------


class JobRunner:
    """The server's pool of heavy-job workers, its queue and its limits (one per server)."""

    def __init__(
        self,
        workers: int | None = None,
        per_owner: int = 1,
        max_queued: int = 100,
        processes: bool = True,
        lead: tuple[Hashable, ...] = (),
        reserve: int | None = None,
    ) -> None:
        """``lead``: owners whose jobs go first; ``reserve`` workers (one by default when there is a
        lead) run nothing else."""
        self.workers = workers or default_workers()
        self.per_owner, self.max_queued, self.processes = per_owner, max_queued, processes
        self.lead = frozenset(lead)
        self.reserve = (1 if self.lead else 0) if reserve is None else reserve
        self._served: dict[Hashable, int] = {}  # owner -> when its last job started (a count)
        self._starts = itertools.count()
        self._lock = threading.RLock()  # re-entered when a future is already done as it is submitted
        self._ids = itertools.count(1)
        self._queued: deque[Job] = deque()
        self._running: dict[int, Job] = {}
        self._events: queue.SimpleQueue = queue.SimpleQueue()  # callbacks to make, in order
        self._closed = False
        self._progress: Any = None
        self._executor = self._new_executor()
        self._dispatcher = threading.Thread(target=self._dispatch, name="jobs-callbacks", daemon=True)
        self._dispatcher.start()
        if processes:
            threading.Thread(target=self._read_progress, name="jobs-progress", daemon=True).start()

    def _new_executor(self) -> Executor:
        if not self.processes:
            return ThreadPoolExecutor(self.workers + self.reserve, thread_name_prefix="job")
        # spawn, not fork: the server process has many threads (viser's loop and pool), and a forked
        # child would inherit their locks mid-use.
        context = multiprocessing.get_context("spawn")
        if self._progress is None:
            self._progress = context.SimpleQueue()
        return ProcessPoolExecutor(
            self.workers + self.reserve,
            mp_context=context,
            initializer=_init_worker,
            initargs=(self._progress,),
        )

    def warm_up(self) -> None:
        """Start the worker processes now (each imports numpy and scipy: ~1 s), not at the first job."""
        if self.processes:
            for _ in range(self.workers + self.reserve):
                self._executor.submit(time.sleep, 0.1)  # each to a process of its own

    def owner(self, key: Hashable) -> Owner:
        return Owner(self, key)

    # -- submitting ------------------------------------------------------------------------------------

    def submit(self, owner: Hashable, fn: Callable[..., Any], *args: Any, **callbacks: Any) -> Job:
        with self._lock:
            if self._closed:
                raise JobRefused(Text("the server is stopping"))
            mine = sum(j.owner == owner for j in (*self._queued, *self._running.values()))
            if mine >= self.per_owner:
                raise JobRefused(
                    Text("you already have a computation running or queued: wait for it to finish")
                    if self.per_owner == 1
                    else Text(
                        "you already have {mine} computations running or queued (at most {most})",
                        mine=mine, most=self.per_owner,
                    )
                )  # fmt: skip
            if len(self._queued) >= self.max_queued:
                waiting = len(self._queued)
                raise JobRefused(
                    Text(
                        "the server is busy ({waiting} computations waiting): try again soon", waiting=waiting
                    )
                )
            job = Job(next(self._ids), owner, fn, args, **callbacks)
            self._queued.append(job)
            self._schedule()
        return job

    def cancel(self, owner: Hashable) -> None:
        with self._lock:
            for job in [j for j in self._queued if j.owner == owner]:
                self._queued.remove(job)
                job.state = "cancelled"
            for job in self._running.values():
                if job.owner == owner:
                    job.on_queued = job.on_start = job.on_progress = _noop
                    job.on_done = job.on_error = _noop
            self._schedule()

    def withdraw(self, job: Job) -> bool:
        """Take a queued ``job`` out of the queue (True), or False when it is no longer queued."""
        with self._lock:
            if job.state != "queued" or job not in self._queued:
                return False
            self._queued.remove(job)
            job.state = "cancelled"
            self._schedule()
        return True

    def stats(self) -> dict[str, int]:
        with self._lock:
            return {"running": len(self._running), "queued": len(self._queued), "workers": self.workers}

    def close(self) -> None:
        with self._lock:
            self._closed = True
            for job in self._queued:
                job.state = "cancelled"
            self._queued.clear()
        self._executor.shutdown(wait=False, cancel_futures=True)
        self._events.put(None)
        if self._progress is not None:
            self._progress.put(None)

    # -- running ---------------------------------------------------------------------------------------

    def _schedule(self) -> None:
        """Start queued jobs while there are free workers; tell the others their place (lock held)."""
        while (job := self._next()) is not None:
            self._queued.remove(job)
            job.state = "running"
            self._running[job.id] = job
            self._served[job.owner] = next(self._starts)
            self._events.put((job, "start", ()))
            try:
                future = self._start(job)
            except RuntimeError as exc:  # the executor was shut down under us (server stopping)
                self._finish(job, error=exc)
                continue
            future.add_done_callback(lambda f, job=job, pool=self._executor: self._done(job, f, pool))
        for place, job in enumerate(self._order(), start=1):
            if job.place != place:
                job.place = place
                self._events.put((job, "queued", (place,)))

    def _order(self) -> list[Job]:
        """The queued jobs in the order they will start: the lead's first (first come), then the others
        round robin (the owner with fewest running, then served longest ago; its jobs first come)."""
        running: dict[Hashable, int] = {}
        for j in self._running.values():
            running[j.owner] = running.get(j.owner, 0) + 1
        lead = [j for j in self._queued if j.owner in self.lead]
        others = sorted(
            (j for j in self._queued if j.owner not in self.lead),
            key=lambda j: (running.get(j.owner, 0), self._served.get(j.owner, -1), j.id),
        )
        # Fair among owners: each owner's k-th queued job comes after every owner's (k-1)-th.
        rank: dict[Hashable, int] = {}
        ranked = []
        for j in others:
            rank[j.owner] = rank.get(j.owner, -1) + 1
            ranked.append((rank[j.owner], len(ranked), j))
        return lead + [j for _, _, j in sorted(ranked, key=lambda t: (t[0], t[1]))]

    def _next(self) -> Job | None:
        """The job to start now, or None (no room for what is queued). The lead's jobs may take any
        worker; the others leave the ``reserve`` free."""
        total = len(self._running)
        others = sum(j.owner not in self.lead for j in self._running.values())
        for job in self._order():
            if job.owner in self.lead:
                if total < self.workers + self.reserve:
                    return job
            elif others < self.workers and total < self.workers + self.reserve:
                return job
        return None

    def _start(self, job: Job) -> Future:
        if self.processes:
            return self._executor.submit(_run_in_worker, job.id, job.fn, job.args)

        def progress(step: str, fraction: float) -> None:
            self._events.put((job, "progress", (str(step), float(fraction))))

        return self._executor.submit(job.fn, *job.args, progress=progress)

    def _done(self, job: Job, future: Future, pool: Executor) -> None:
        try:
            result = future.result()
        except BrokenProcessPool:
            with self._lock:
                if not self._closed and pool is self._executor:  # once per broken pool
                    log.error("a worker process died (job %d): starting a new pool", job.id)
                    pool.shutdown(wait=False, cancel_futures=False)
                    self._executor = self._new_executor()
            self._finish(job, error=RuntimeError(Text("the computation's process stopped unexpectedly")))
        except BaseException as exc:  # MemoryError included: the panel explains it
            self._finish(job, error=exc)
        else:
            self._finish(job, result=result)

    def _finish(self, job: Job, result: Any = None, error: BaseException | None = None) -> None:
        with self._lock:
            self._running.pop(job.id, None)
            job.result, job.error = result, error
            job.state = "failed" if error is not None else "done"
            self._events.put((job, "error", (error,)) if error is not None else (job, "done", (result,)))
            if not self._closed:
                self._schedule()

    def _read_progress(self) -> None:
        while True:
            item = self._progress.get()
            if item is None:
                return
            job_id, step, fraction = item
            with self._lock:
                job = self._running.get(job_id)
            if job is not None:
                self._events.put((job, "progress", (step, fraction)))

    def _dispatch(self) -> None:
        while True:
            event = self._events.get()
            if event is None:
                return
            job, kind, args = event
            if kind == "progress" and job.state != "running":
                continue  # a late report of a job already finished
            callback = {
                "queued": job.on_queued,
                "start": job.on_start,
                "progress": job.on_progress,
                "done": job.on_done,
                "error": job.on_error,
            }[kind]
            try:
                callback(*args)
            except Exception:  # a panel's callback must not stop the others' jobs from reporting
                log.exception("job %d: the %s callback failed", job.id, kind)

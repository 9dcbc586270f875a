"""Where runs are played: in this process, in worker processes, or on Ray.

Every executor takes the runs' tasks (plain data, :func:`tpot.league.runner.make_task`) and yields the
messages of :func:`tpot.league.runner.play_run` as they come, run interleaved with run. The results
cannot depend on the executor: each game is seeded from the league's seed alone, and only the main
process writes files. The parallel ones hand the runs out with the most games left first
(:func:`longest_first`).

- ``serial``: one run after another, here.
- ``process``: ``jobs`` worker processes, forked from this one on Linux (they start with tpot, numpy and
  the core library already loaded: two are ready in ~0.02-0.06 s, against ~0.7 s for fresh interpreters
  that import them), started fresh (spawn) elsewhere; each with one BLAS thread (WORKER_THREAD_LIMITS,
  _worker_variables, _blas_limit_for_forks).
- ``ray``: one Ray task per run (a streaming generator), at most ``jobs`` at a time; on a local Ray
  started here with ``jobs`` CPUs (its processes reaped if this process is killed: tpot.league.reaper),
  on one already initialised in this process, or on a cluster at ``address`` (whose nodes must have
  tpot-rl installed).
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing as mp
import multiprocessing.connection as mp_connection
import os
import queue as queue_mod
import signal
import sys
import threading
from pathlib import Path
from typing import Callable, Iterator, Sequence

from . import reaper as reaper_mod
from .runner import play_run

EXECUTORS = ("serial", "process", "ray")


class ExecutorError(RuntimeError):
    """A worker was lost (a crash, a dead Ray node), as opposed to a run that failed with an error."""


def execute(tasks: Sequence[dict], executor: str = "serial", jobs: int = 1,
            address: str | None = None, log: Callable[[str], None] = print) -> Iterator[dict]:
    """The messages of all tasks' runs, as they arrive; `log` gets a warning line where one is due."""
    if executor == "serial":
        return _serial(tasks)
    if executor == "process":
        return _process(longest_first(tasks), jobs)
    if executor == "ray":
        return _ray(longest_first(tasks), jobs, address, log)
    raise ValueError(f"unknown executor {executor!r}; choose one of {', '.join(EXECUTORS)}")


def _games_left(task: dict) -> int:
    """The games a task still plays: its run's, less those before its start (a resumed run's checkpoint)."""
    phases, start = task.get("phases", ()), task.get("start") or {"phase": 0, "game": 0}
    return sum(p["games"] for p in phases) - sum(p["games"] for p in phases[:start["phase"]]) - start["game"]


def longest_first(tasks: Sequence[dict]) -> list[dict]:
    """The tasks in the order parallel workers take them: the most games left first, equal ones in their
    order. Whoever takes the next task is the first to be free, so the short ones (a resumed league's
    nearly finished runs) fill the workers' ends instead of leaving one worker a long run alone."""
    return sorted(tasks, key=_games_left, reverse=True)


def _serial(tasks) -> Iterator[dict]:
    for task in tasks:
        yield from play_run(task)


# ---- worker processes ----------------------------------------------------------------------------

def _die_with_parent() -> None:
    """Ends this worker the moment its parent is gone, whatever the worker is doing (inside a game in the
    core, or blocked writing to the results pipe that nobody reads any more).

    multiprocessing gives every child (forked or spawned) a *sentinel*: the read end of a pipe whose
    write end only the parent holds, so it reads end-of-file as soon as the parent exits, however it exits
    (kill -9 included). A daemon thread waits on it and calls os._exit. (Linux's PR_SET_PDEATHSIG would need
    prctl through ctypes, outside tpot._core, and fires when the parent *thread* that started the child
    exits; polling os.getppid() would add a delay and misses a parent whose orphans are adopted by a
    subreaper.) The core's calls release the GIL, so the thread runs while a game is being played."""
    parent = mp.parent_process()
    if parent is None:
        return

    def watch():
        mp_connection.wait([parent.sentinel])
        os._exit(1)
    threading.Thread(target=watch, name="tpot-die-with-parent", daemon=True).start()


def _sigmask(how, signals):
    """signal.pthread_sigmask where there is one (POSIX); elsewhere nothing is blocked."""
    return signal.pthread_sigmask(how, signals) if hasattr(signal, "pthread_sigmask") else set()


def _worker_main(tasks, results) -> None:
    """A worker process: plays the tasks it takes until it takes None; ends when its parent does. A Ctrl-C
    (sent to the whole process group) is the parent's to answer: it stops the workers itself, so a worker
    ignores SIGINT, which it was started with blocked (_process) so that none lands before this line."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    _die_with_parent()
    while True:
        task = tasks.get()
        if task is None:
            return
        results.put({"type": "start", "run": task["run"]})
        for msg in play_run(task):
            results.put(msg)
        results.put({"type": "done", "run": task["run"]})


# Fork, where it is safe. At the moment the workers start, the league's main process has its main thread,
# OpenBLAS's pool (which OpenBLAS itself stops around a fork and a child re-creates only when it needs it)
# and, with a progress bar, tqdm's monitor thread: none holds anything a worker takes. A worker inherits
# the folder's lock descriptor and closes it at once (tpot.league.lock), and leaves the journal's file
# objects alone (multiprocessing ends a forked child with os._exit: nothing is flushed twice). macOS's
# system libraries are not fork-safe, hence spawn there (and on Windows, which has no fork).
WORKER_START_METHOD = "fork" if sys.platform.startswith("linux") else "spawn"

# A game calls no BLAS routine, but numpy's OpenBLAS starts a thread per core as it loads, and each spins
# (about 0.1 s of CPU here) before it sleeps: in a worker that is CPU taken from the other workers. So a
# worker gets one BLAS (and OpenMP) thread. A spawned one by the environment it starts with, since the
# pool is made when numpy loads (threadpoolctl could only shrink it afterwards); a value the user set is
# kept. A forked one inherits this process's OpenBLAS, already loaded: its pool is not (OpenBLAS stops it
# at a fork, and makes it again at the next threaded call or change of the thread count), but its thread
# count is. tpot-tournament sets these limits before numpy loads (tpot.entry), so its count is 1 already;
# elsewhere (play_league from Python) this process's count is 1 from the workers' start until they have
# ended (threadpoolctl), and then restored: the restore makes OpenBLAS's pool anew, and its threads spin
# once the workers are done instead of beside them.
WORKER_THREAD_LIMITS = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}


def _worker_context():
    """The multiprocessing context that league workers are started with (WORKER_START_METHOD)."""
    return mp.get_context(WORKER_START_METHOD)


def _blas_limit_for_forks():
    """A context in which this process's BLAS has one thread, for forked workers to inherit; nothing where
    workers are spawned or OPENBLAS_NUM_THREADS is set (tpot-tournament sets it: tpot.entry)."""
    if WORKER_START_METHOD != "fork" or "OPENBLAS_NUM_THREADS" in os.environ:
        return contextlib.nullcontext()
    from threadpoolctl import threadpool_limits
    return threadpool_limits(1, user_api="blas")


@contextlib.contextmanager
def _worker_variables():
    """While worker processes are started: os.environ with WORKER_THREAD_LIMITS added where unset."""
    added = {k: v for k, v in WORKER_THREAD_LIMITS.items() if k not in os.environ}
    os.environ.update(added)
    try:
        yield
    finally:
        for k in added:
            os.environ.pop(k, None)


@contextlib.contextmanager
def _worker_environment():
    """While worker processes are started: WORKER_THREAD_LIMITS in os.environ (_worker_variables) and, for
    forked workers, this process's BLAS limited to one thread (_blas_limit_for_forks)."""
    with _blas_limit_for_forks(), _worker_variables():
        yield


def _process(tasks, jobs: int) -> Iterator[dict]:
    if not tasks:
        return
    # One BLAS thread here until the workers have ended, not only while they fork: restoring the count
    # makes OpenBLAS's pool anew, whose threads would spin beside the workers.
    with _blas_limit_for_forks():
        yield from _process_limited(tasks, jobs)


def _process_limited(tasks, jobs: int) -> Iterator[dict]:
    ctx = _worker_context()
    task_q, result_q = ctx.Queue(), ctx.Queue()
    n = max(1, min(jobs, len(tasks)))
    procs = [ctx.Process(target=_worker_main, args=(task_q, result_q), daemon=True,
                         name=f"tpot-league-{i}")
             for i in range(n)]
    # Started before the tasks are queued: the queue's feeder thread is not running yet when they fork.
    blocked = _sigmask(signal.SIG_BLOCK, {signal.SIGINT})     # a Ctrl-C now waits for the loop's end
    try:
        with _worker_variables():
            for p in procs:
                p.start()
    finally:
        _sigmask(signal.SIG_SETMASK, blocked)
    for t in tasks:
        task_q.put(t)
    for _ in range(n):
        task_q.put(None)
    playing: set[int] = set()         # runs in flight, for the message when a worker dies
    pending = len(tasks)
    try:
        while pending:
            try:
                msg = result_q.get(timeout=0.5)
            except queue_mod.Empty:
                dead = [p for p in procs if p.exitcode not in (None, 0)]
                if dead:
                    runs = ", ".join(f"r{r:03d}" for r in sorted(playing)) or "none"
                    raise ExecutorError(f"a worker process died (exit code {dead[0].exitcode}) while playing "
                                        f"runs {runs}") from None
                continue
            kind = msg["type"]
            if kind == "start":
                playing.add(msg["run"])
            elif kind == "done":
                playing.discard(msg["run"])
                pending -= 1
            else:
                yield msg
    finally:
        for p in procs:
            if p.is_alive():
                p.terminate()
        for p in procs:
            p.join(timeout=5)
        task_q.close()
        result_q.close()


# ---- Ray -----------------------------------------------------------------------------------------

def _ray_play(task: dict):
    yield from play_run(task)


def _worker_env() -> dict:
    """Ray starts its workers in a folder of its own: let them import this tpot (a source checkout too)
    and load the same core library."""
    here = str(Path(__file__).resolve().parents[2])
    env = {"PYTHONPATH": os.pathsep.join(p for p in (here, os.environ.get("PYTHONPATH")) if p)}
    env.update({k: v for k, v in WORKER_THREAD_LIMITS.items() if k not in os.environ})
    if os.environ.get("TPOT_CORE_LIB"):
        env["TPOT_CORE_LIB"] = os.environ["TPOT_CORE_LIB"]
    return {"env_vars": env}


def _ray(tasks, jobs: int, address: str | None, log: Callable[[str], None]) -> Iterator[dict]:
    if not tasks:
        return
    try:
        import ray
    except ImportError:
        raise ExecutorError("the ray executor needs Ray: pip install 'tpot-rl[ray]'") from None
    started = False
    reaper = None
    if not ray.is_initialized():
        # Without an address, a Ray of our own: "local" never joins a cluster someone started on this machine.
        kwargs = {"address": address} if address else {"address": "local", "num_cpus": max(1, jobs)}
        if not address:
            # Started before ray.init, so that a kill during it is covered too.
            reaper = reaper_mod.start(os.path.dirname(ray.__file__))
            if reaper is None:
                log("warning: no /proc here, so if this league is killed (kill -9), the processes of the local "
                    "Ray it starts are left running")
        try:
            ray.init(include_dashboard=False, log_to_driver=False, logging_level=logging.ERROR, **kwargs)
        except BaseException:
            if reaper is not None:
                reaper.close()
            raise
        started = True
    remote = ray.remote(num_cpus=1, max_retries=0, runtime_env=_worker_env())(_ray_play)
    todo = list(tasks)
    limit = max(1, jobs)
    gens: dict = {}
    try:
        while todo or gens:
            while todo and len(gens) < limit:
                task = todo.pop(0)
                gens[remote.remote(task)] = task["run"]
            ready, _ = ray.wait(list(gens), num_returns=1, timeout=1.0)
            for gen in ready:
                try:
                    ref = next(gen)
                except StopIteration:
                    del gens[gen]
                    continue
                try:
                    yield ray.get(ref)
                except ray.exceptions.RayError as e:
                    raise ExecutorError(f"Ray lost run r{gens[gen]:03d}: {' '.join(str(e).split())[:300]}") from None
    finally:
        for gen in gens:
            try:
                ray.cancel(gen, force=True)
            except Exception:  # noqa: BLE001 - best effort while stopping
                pass
        if started:
            try:
                ray.shutdown()
            finally:
                if reaper is not None:
                    reaper.close()       # the sidecar sweeps whatever the shutdown left

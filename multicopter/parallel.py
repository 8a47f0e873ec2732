"""Many design problems at once: worker processes on this machine, or a Dask cluster.

A sweep, a Pareto study or ``optimize`` over several N_a is a list of independent design
problems. :func:`run_all` solves them serially, in ``jobs`` worker processes of its own, or on
a Dask distributed cluster (the optional extra ``dask[distributed]``; ``dask_address`` is a
scheduler such as ``tcp://127.0.0.1:8786``), and returns the results in the order of the
problems, whatever order they finish in, so that a parallel run prints what the serial run
prints. A problem that raises is reported as failed in its own slot (:class:`Failed`); the
others complete. A :class:`~multicopter.errors.UserInputError` is not a failed problem but bad
input: it stops the run, as it would a serial one.

The faults of the world are each one slot, never the run:

- a worker process that dies (killed, out of memory) fails the problem it was solving; the
  problem is tried once more in a fresh worker, and if that one dies too it is reported
  :class:`Failed` with the reason; the other problems go on. On Dask the scheduler re-runs a
  problem whose worker died; the re-run is said on stderr, and a second death fails it.
- Ctrl-C or SIGTERM (:class:`milp.runcontrol.Stopped`) stops the run: the workers are ended,
  the finished results kept, and every other slot is :class:`Unfinished` ``interrupted``.
- past the deadline (:class:`milp.runcontrol.Deadline`, with a grace of
  :data:`milp.runcontrol.DEADLINE_GRACE_S` for the solves, which get the time left as their
  own limit) the unfinished slots are :class:`Unfinished` ``time_limit``.

The returned list (:class:`Results`) says which of these happened (``stopped``, ``retried``).

Each problem is a callable and its arguments, both picklable (module-level functions and the
project's frozen dataclasses are): the workers import :mod:`multicopter` themselves, so on a
remote cluster every worker needs the same version of the package installed.
"""

from __future__ import annotations

import collections
import contextlib
import copyreg
import json
import multiprocessing
import multiprocessing.connection
import signal
import time
import traceback
import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from milp.runcontrol import DEADLINE_GRACE_S, QUIET, Deadline, Reporter, Stopped, reset_in_child

from .errors import UserInputError


# The assumptions and the objectives keep read-only mappings (types.MappingProxyType), which
# pickle cannot send to a worker by default: send the dict and wrap it again on arrival.
def _read_only(values: dict) -> MappingProxyType:
    return MappingProxyType(values)


copyreg.pickle(MappingProxyType, lambda m: (_read_only, (dict(m),)))

MAX_JOBS = 256
"""The most worker processes ``--jobs`` takes (a larger number is a typing error)."""
DASK_CONNECT_TIMEOUT_S = 10.0
"""How long ``--dask`` waits for its scheduler to answer."""
ATTEMPTS = 2
"""How many times a problem is started when its worker dies: once, and once more."""
_POLL_S = 0.25


@dataclass(frozen=True)
class Problem:
    """One unit of work: ``function(*args, **kwargs)``."""

    function: Callable[..., Any]
    args: tuple[Any, ...] = ()
    kwargs: tuple[tuple[str, Any], ...] = ()

    def run(self) -> Any:
        """Call it."""
        return self.function(*self.args, **dict(self.kwargs))


@dataclass(frozen=True)
class Failed:
    """A problem that raised, or whose worker died: its error in one line, and the
    traceback (or what is known of the death) for a log."""

    error: str
    traceback: str


@dataclass(frozen=True)
class Unfinished:
    """A problem the run stopped before it finished: ``reason`` is ``interrupted`` (Ctrl-C,
    SIGTERM) or ``time_limit``."""

    reason: str


class Results(list):
    """The results in the problems' order, and what happened to the run.

    Attributes
    ----------
    stopped : str or None
        ``"interrupted"`` or ``"time_limit"`` when the run was stopped (the unfinished slots
        are :class:`Unfinished`), else ``None``.
    retried : dict of int to str
        Problem index -> why it was started again (its worker died).
    """

    def __init__(self, values: Sequence[Any] = ()):
        super().__init__(values)
        self.stopped: str | None = None
        self.retried: dict[int, str] = {}

    @property
    def finished(self) -> int:
        """How many problems have a result (a failure counts: it finished)."""
        return sum(not isinstance(r, Unfinished) for r in self)


Progress = Callable[[int, int, float, Any], None]
"""Called once per finished problem: (finished so far, total, elapsed seconds, result)."""


def _guarded(problem: Problem) -> Any:
    try:
        return problem.run()
    except UserInputError:  # the user's input, not this problem, is wrong: stop with it
        raise
    except Exception as exc:  # reported in its slot; the other problems go on
        return Failed(f"{type(exc).__name__}: {exc}", traceback.format_exc())


def check_jobs(jobs: Any, flag: str = "--jobs") -> int:
    """A worker count: an integer from 1 to :data:`MAX_JOBS`."""
    if isinstance(jobs, bool) or not isinstance(jobs, int) or not 1 <= jobs <= MAX_JOBS:
        raise UserInputError(f"{flag} {jobs!r}: must be a whole number from 1 to {MAX_JOBS}")
    return jobs


def check_dask_address(address: Any, flag: str = "--dask") -> str | None:
    """A Dask scheduler's address as ``[PROTOCOL://]HOST:PORT`` (``None`` passes), or read
    from a scheduler file (a name ending in ``.json``, as ``dask scheduler --scheduler-file
    FILE`` writes it; waited for up to :data:`DASK_CONNECT_TIMEOUT_S`, since a scheduler
    started just before writes it when it is up)."""
    if address is None:
        return None
    text = str(address).strip()
    if text.lower().endswith(".json"):
        text = _address_in_scheduler_file(Path(text), flag)
    rest = text.split("://", 1)[1] if "://" in text else text
    host, _, port = rest.rpartition(":")
    if not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise UserInputError(f"{flag} {address!r}: give a scheduler address HOST:PORT, e.g. "
                             "tcp://127.0.0.1:8786")
    return text


def _address_in_scheduler_file(path: Path, flag: str) -> str:
    waited = 0.0
    while not path.is_file() and waited < DASK_CONNECT_TIMEOUT_S:
        time.sleep(0.1)
        waited += 0.1
    try:
        address = json.loads(path.read_text(encoding="utf-8"))["address"]
    except FileNotFoundError:
        raise UserInputError(f"{flag} {path}: no scheduler file there after "
                             f"{DASK_CONNECT_TIMEOUT_S:g} s ('dask scheduler --scheduler-file "
                             f"{path}' writes it)") from None
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise UserInputError(f"{flag} {path}: not a Dask scheduler file (its 'address' could "
                             f"not be read: {exc})") from None
    return str(address)


@dataclass
class _Run:
    """The bookkeeping one :func:`run_all` call shares with its back ends."""

    problems: Sequence[Problem]
    progress: Progress | None
    reporter: Reporter
    describe: Callable[[int], str]
    deadline: Deadline | None
    results: Results = field(init=False)
    done: int = 0
    start: float = field(default_factory=time.perf_counter)

    def __post_init__(self) -> None:
        self.results = Results([Unfinished("interrupted")] * len(self.problems))
        self.reporter.count(0, len(self.problems))

    def finished(self, k: int, result: Any) -> None:
        self.results[k] = result
        self.done += 1
        self.reporter.count(self.done, len(self.problems))
        if self.progress is not None:
            self.progress(self.done, len(self.problems), time.perf_counter() - self.start,
                          result)

    def stop(self, reason: str) -> None:
        self.results.stopped = reason
        for k, r in enumerate(self.results):
            if isinstance(r, Unfinished):
                self.results[k] = Unfinished(reason)

    def past_deadline(self) -> bool:
        return (self.deadline is not None and self.deadline.at is not None
                and time.time() > self.deadline.at + DEADLINE_GRACE_S)


def run_all(problems: Sequence[Problem], *, jobs: int = 1, dask_address: str | None = None,
            progress: Progress | None = None, reporter: Reporter | None = None,
            describe: Callable[[int], str] | None = None,
            deadline: Deadline | None = None) -> Results:
    """Solve every problem; results (or :class:`Failed`, :class:`Unfinished`) in the
    problems' order.

    Parameters
    ----------
    problems : sequence of Problem
    jobs : int
        Worker processes on this machine (1: in this process, one after the other).
    dask_address : str, optional
        A Dask scheduler's address; the problems run on its workers (``jobs`` is ignored).
    progress : callable, optional
        Told of each finished problem, in the order they finish.
    reporter : milp.runcontrol.Reporter, optional
        Where the heartbeat lines (a bar of the finished problems, the ones under way) and
        the re-runs are said; default: only the re-runs, on stderr.
    describe : callable, optional
        A problem's index -> its name in those lines (default ``problem K``).
    deadline : milp.runcontrol.Deadline, optional
        The end of the run; the problems are expected to watch it themselves (a solve's time
        limit), and the run stops :data:`~milp.runcontrol.DEADLINE_GRACE_S` after it.

    Returns
    -------
    Results
        Also when stopped by Ctrl-C, SIGTERM or the deadline (:attr:`Results.stopped`).

    Raises
    ------
    UserInputError
        Bad ``jobs``, a ``dask_address`` without the ``dask[distributed]`` extra or with no
        scheduler there, or a problem that found the user's input wrong.
    """
    check_jobs(jobs)
    run = _Run(problems, progress, reporter or QUIET,
               describe or (lambda k: f"problem {k + 1}"), deadline)
    try:
        if dask_address is not None:
            _run_on_dask(run, check_dask_address(dask_address))
        elif jobs == 1 or len(problems) <= 1:
            _run_serially(run)
        else:
            _run_in_processes(run, min(jobs, len(problems)))
    except Stopped as stop:
        run.stop(stop.reason)
    return run.results


def _run_serially(run: _Run) -> None:
    for k, problem in enumerate(run.problems):
        if run.deadline is not None and run.deadline.expired():
            run.stop("time_limit")
            return
        run.reporter.phase(f"solving {run.describe(k)}")
        run.finished(k, _guarded(problem))


# --- worker processes on this machine --------------------------------------------------------

def _worker_main(conn: multiprocessing.connection.Connection) -> None:
    """A worker process: solve each problem sent until told to stop (``None``)."""
    reset_in_child()
    while True:
        try:
            message = conn.recv()
        except (EOFError, OSError):
            return
        if message is None:
            return
        k, problem = message
        try:
            reply: tuple[Any, ...] = (k, "result", _guarded(problem))
        except UserInputError as exc:
            reply = (k, "input", str(exc))
        except BaseException as exc:  # noqa: BLE001 (a worker reports, never dies silently)
            reply = (k, "result", Failed(f"{type(exc).__name__}: {exc}", traceback.format_exc()))
        try:
            conn.send(reply)
        except Exception as exc:  # an unpicklable result
            conn.send((k, "result", Failed(f"the result could not be sent back: {exc}", "")))


@dataclass
class _Worker:
    process: Any
    conn: multiprocessing.connection.Connection
    problem: int | None = None
    since: float = 0.0


def _death(process: Any) -> str:
    code = process.exitcode
    if code is not None and code < 0:
        with contextlib.suppress(ValueError):
            return f"killed by {signal.Signals(-code).name}"
        return f"killed by signal {-code}"
    return f"exited with status {code}"


def _context() -> Any:
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if "fork" in methods else "spawn")


class _Pool:
    """The worker processes of one :func:`_run_in_processes`: the problems still to start,
    how often each was started, and the workers."""

    def __init__(self, run: _Run):
        self.run = run
        self.ctx = _context()
        self.queue = collections.deque(range(len(run.problems)))
        self.attempts = [0] * len(run.problems)
        self.workers: list[_Worker] = []

    def start_worker(self) -> _Worker:
        """A fresh worker process, idle."""
        parent, child = self.ctx.Pipe()
        process = self.ctx.Process(target=_worker_main, args=(child,), daemon=True,
                                   name="multicopter-worker")
        process.start()
        child.close()
        worker = _Worker(process, parent)
        self.workers.append(worker)
        return worker

    def dispatch(self, worker: _Worker) -> None:
        """Send the next problem to ``worker``."""
        k = self.queue.popleft()
        self.attempts[k] += 1
        worker.problem, worker.since = k, time.perf_counter()
        worker.conn.send((k, self.run.problems[k]))

    def busy(self) -> list[_Worker]:
        """The workers solving a problem."""
        return [w for w in self.workers if w.problem is not None]

    def running(self) -> str:
        """The heartbeat line: the problems under way and for how long."""
        names = [f"{self.run.describe(w.problem)} ({time.perf_counter() - w.since:.0f} s)"
                 for w in self.busy()]
        return "solving " + ", ".join(names) if names else "waiting"

    def serve(self) -> None:
        """Wait a poll for the busy workers; take each result that came and give its worker
        the next problem; a worker that died is buried and replaced."""
        busy = self.busy()
        ready = multiprocessing.connection.wait(
            [w.conn for w in busy] + [w.process.sentinel for w in busy], timeout=_POLL_S)
        for w in busy:
            if (w.conn in ready or w.conn.poll()) and self.receive(w):
                continue
            if w.process.sentinel in ready or not w.process.is_alive():
                self.bury(w)

    def receive(self, w: _Worker) -> bool:
        """Take ``w``'s answer; False if it died while sending (a death, handled by
        :meth:`bury`)."""
        try:
            k, kind, value = w.conn.recv()
        except (EOFError, OSError):
            return False
        if kind == "input":
            raise UserInputError(value)
        w.problem = None
        self.run.finished(k, value)
        if self.queue:
            self.dispatch(w)
        return True

    def bury(self, w: _Worker) -> None:
        """A worker that died: its problem tried again or failed, a fresh worker in its
        place if problems are waiting."""
        w.process.join()
        _worker_died(self.run, w, self.attempts, self.queue)
        self.workers.remove(w)
        w.conn.close()
        if self.queue:
            self.dispatch(self.start_worker())


def _run_in_processes(run: _Run, jobs: int) -> None:
    """Solve the problems in ``jobs`` worker processes of this machine, each started with the
    next problem; the run ends when no worker is busy, or past the deadline."""
    pool = _Pool(run)
    try:
        for _ in range(jobs):
            pool.dispatch(pool.start_worker())
            if not pool.queue:
                break
        while pool.busy():
            run.reporter.phase(pool.running())
            if run.past_deadline():
                run.stop("time_limit")
                return
            pool.serve()
    finally:
        _stop_workers(pool.workers)


def _worker_died(run: _Run, worker: _Worker, attempts: list[int],
                 queue: collections.deque) -> None:
    k = worker.problem
    assert k is not None
    why = f"its worker process (pid {worker.process.pid}) {_death(worker.process)}"
    if attempts[k] < ATTEMPTS:
        run.results.retried[k] = why
        queue.appendleft(k)
        run.reporter.say(f"{run.describe(k)}: {why}; trying it again in a fresh worker")
    else:
        run.reporter.say(f"{run.describe(k)}: {why} again; reported as failed")
        run.finished(k, Failed(f"worker died: {why}, on each of {ATTEMPTS} tries",
                               f"{why} (tried {ATTEMPTS} times)"))


def _stop_workers(workers: list[_Worker]) -> None:
    """End every worker: idle ones are told to stop, busy ones terminated (then killed)."""
    for w in workers:
        with contextlib.suppress(OSError, ValueError):
            if w.problem is None:
                w.conn.send(None)
            else:
                w.process.terminate()
    deadline = time.perf_counter() + 2.0
    for w in workers:
        w.process.join(timeout=max(0.0, deadline - time.perf_counter()))
        if w.process.is_alive():
            w.process.kill()
            w.process.join(timeout=2.0)
        with contextlib.suppress(OSError):
            w.conn.close()


# --- Dask ------------------------------------------------------------------------------------

def _worker_deaths(dask_scheduler: Any, keys: list[str]) -> dict[str, tuple[int, str]]:
    """On the scheduler: for each key, how many of its workers died while running it (the
    scheduler's own count, ``TaskState.suspicious``) and where it runs now."""
    out = {}
    for key in keys:
        ts = dask_scheduler.tasks.get(key)
        if ts is not None and ts.suspicious:
            where = ts.processing_on.address if ts.processing_on is not None else "no worker yet"
            out[key] = (int(ts.suspicious), where)
    return out


def _run_on_dask(run: _Run, address: str) -> None:
    """Solve the problems on the Dask cluster at ``address``: each a future, watched every
    poll for its end and for the deaths of its workers."""
    client, wait = _dask_client(address)
    run_id = uuid.uuid4().hex
    futures: list[Any] = []
    try:
        futures = [client.submit(_guarded, p, pure=False, key=f"multicopter-{run_id}-{k}")
                   for k, p in enumerate(run.problems)]
        index = {f.key: k for k, f in enumerate(futures)}
        pending = set(futures)
        while pending:
            run.reporter.phase(f"{len(pending)} problems on the Dask cluster at {address}")
            if run.past_deadline():
                run.stop("time_limit")
                return
            with contextlib.suppress(TimeoutError):
                wait(list(pending), timeout=_POLL_S, return_when="FIRST_COMPLETED")
            deaths = client.run_on_scheduler(_worker_deaths, keys=[f.key for f in pending])
            for future in list(pending):
                if _dask_settled(run, future, index[future.key],
                                 *deaths.get(future.key, (0, ""))):
                    pending.discard(future)
    finally:
        with contextlib.suppress(Exception):
            client.cancel(futures)
        client.close()


def _dask_client(address: str) -> tuple[Any, Callable[..., Any]]:
    """A client of the scheduler at ``address`` and distributed's ``wait``."""
    try:
        from distributed import Client, wait
    except ImportError:
        raise UserInputError("--dask needs the optional extra dask[distributed] "
                             "(pip install 'multicopter-milp[cluster]')") from None
    try:
        client = Client(address, timeout=DASK_CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as exc:
        raise UserInputError(f"--dask {address}: no Dask scheduler answers there ({exc})") from None
    return client, wait


def _dask_settled(run: _Run, future: Any, k: int, died: int, where: str) -> bool:
    """Whether problem ``k``'s future is settled, its result (or failure) then recorded: it
    finished, raised, was cancelled, or its workers died :data:`ATTEMPTS` times (``died``; a
    first death, re-run on ``where``, is said once)."""
    if died >= ATTEMPTS:
        future.cancel()
        why = f"its Dask worker died while running it, {died} times"
        run.reporter.say(f"{run.describe(k)}: {why}; reported as failed")
        run.finished(k, Failed(f"worker died: {why}", why))
        return True
    if died and k not in run.results.retried:
        run.results.retried[k] = f"its Dask worker died; re-run on {where}"
        run.reporter.say(f"{run.describe(k)}: {run.results.retried[k]}")
    if future.status == "finished":
        run.finished(k, future.result())
    elif future.status == "error":
        exc = future.exception()
        if isinstance(exc, UserInputError):
            raise exc
        run.finished(k, Failed(f"{type(exc).__name__}: {exc}", str(exc)))
    elif future.status == "cancelled":
        run.finished(k, Failed("cancelled on the Dask cluster", ""))
    else:
        return False
    return True

"""Many design problems at once: worker processes on this machine, or a Dask cluster.

A sweep, a Pareto study or ``optimize`` over several N_a is a list of independent design
problems. :func:`run_all` solves them serially, in ``jobs`` worker processes
(:class:`concurrent.futures.ProcessPoolExecutor`), or on a Dask distributed cluster (the
optional extra ``dask[distributed]``; ``dask_address`` is a scheduler such as
``tcp://127.0.0.1:8786``), and returns the results in the order of the problems, whatever
order they finish in, so that a parallel run prints what the serial run prints. A problem that
raises is reported as failed in its own slot (:class:`Failed`); the others complete. A
:class:`~multicopter.errors.UserInputError` is not a failed problem but bad input: it stops the
run, as it would a serial one.

Each problem is a callable and its arguments, both picklable (module-level functions and the
project's frozen dataclasses are): the workers import :mod:`multicopter` themselves, so on a
remote cluster every worker needs the same version of the package installed.
"""

from __future__ import annotations

import argparse
import copyreg
import time
import traceback
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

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
    """A problem that raised: its error in one line, and the traceback for a log."""

    error: str
    traceback: str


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


def run_all(problems: Sequence[Problem], *, jobs: int = 1, dask_address: str | None = None,
            progress: Progress | None = None) -> list[Any]:
    """Solve every problem; results (or :class:`Failed`) in the problems' order.

    Parameters
    ----------
    problems : sequence of Problem
    jobs : int
        Worker processes on this machine (1: in this process, one after the other).
    dask_address : str, optional
        A Dask scheduler's address; the problems run on its workers (``jobs`` is ignored).
    progress : callable, optional
        Told of each finished problem, in the order they finish.

    Raises
    ------
    UserInputError
        Bad ``jobs``, or ``dask_address`` without the ``dask[distributed]`` extra or with no
        scheduler there.
    """
    check_jobs(jobs)
    start = time.perf_counter()
    total = len(problems)
    results: list[Any] = [None] * total

    def finished(k: int, done: int, result: Any) -> None:
        results[k] = result
        if progress is not None:
            progress(done, total, time.perf_counter() - start, result)

    if dask_address is not None:
        _run_on_dask(problems, dask_address, finished)
    elif jobs == 1 or total <= 1:
        for k, problem in enumerate(problems):
            finished(k, k + 1, _guarded(problem))
    else:
        with ProcessPoolExecutor(max_workers=min(jobs, total)) as pool:
            futures = {pool.submit(_guarded, problem): k for k, problem in enumerate(problems)}
            for done, future in enumerate(as_completed(futures), start=1):
                finished(futures[future], done, future.result())
    return results


def _run_on_dask(problems: Sequence[Problem], address: str,
                 finished: Callable[[int, int, Any], None]) -> None:
    try:
        from dask.distributed import Client
        from dask.distributed import as_completed as dask_completed
    except ImportError:
        raise UserInputError("--dask needs the optional extra dask[distributed] "
                             "(pip install 'multicopter-milp[cluster]')") from None
    try:
        client = Client(address, timeout=DASK_CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError) as exc:
        raise UserInputError(f"--dask {address}: no Dask scheduler answers there ({exc})") from None
    try:
        futures = client.map(_guarded, list(problems), pure=False)
        index = {f.key: k for k, f in enumerate(futures)}
        for done, future in enumerate(dask_completed(futures), start=1):
            finished(index[future.key], done, future.result())
    finally:
        client.close()


def add_parallel_arguments(parser: argparse.ArgumentParser) -> None:
    """``--jobs N`` and ``--dask ADDRESS`` (shared by optimize, sweep and pareto)."""
    g = parser.add_argument_group("parallel runs (one design problem per worker)")
    g.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="worker processes on this machine (default 1); the results and their "
                   "order are those of a serial run")
    g.add_argument("--dask", metavar="ADDRESS", default=None,
                   help="run the design problems on the Dask scheduler at ADDRESS "
                   "(e.g. tcp://127.0.0.1:8786; needs the extra dask[distributed])")


def parallel_options(args: argparse.Namespace) -> dict[str, Any]:
    """``jobs`` and ``dask_address`` from the parsed flags, checked."""
    return {"jobs": check_jobs(getattr(args, "jobs", 1)),
            "dask_address": getattr(args, "dask", None)}

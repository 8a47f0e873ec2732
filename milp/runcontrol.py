"""How a long command run is stopped and how it speaks: signals, a deadline, progress lines.

Three small pieces a command line sets up once and passes down:

- :func:`stop_on_signals`: Ctrl-C (SIGINT) and SIGTERM raise :class:`Stopped` in the main
  thread, and so does the deadline (SIGALRM, armed for :class:`Deadline` plus a grace), so
  that work that does not look at the clock (building a large model) stops too. Inside
  :func:`shielded` (printing the results) a signal is held until the block ends. A second
  signal while the first is being handled is ignored, so the results can be written.
- :class:`Deadline`: the end of the whole run in wall-clock seconds (``time.time()``, so a
  worker process or a Dask worker reads the same deadline); :meth:`Deadline.limit` is the
  time limit left for one solve.
- :class:`Reporter`: progress lines on stderr. :meth:`Reporter.line` prints one now; a
  heartbeat thread prints the current :meth:`~Reporter.phase` (with a bar when a count is
  known, :meth:`~Reporter.count`) whenever nothing was printed for
  :data:`HEARTBEAT_S` seconds, so no run is silent for more than 5 s. ``enabled=False``
  (``--quiet``) prints nothing but :meth:`Reporter.say`.

Nothing here knows what the work is; the solvers are not changed by it.
"""

from __future__ import annotations

import contextlib
import math
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from typing import TextIO

__all__ = [
    "EXIT_INTERRUPTED",
    "EXIT_TIME_LIMIT",
    "HEARTBEAT_S",
    "Deadline",
    "Reporter",
    "Stopped",
    "shielded",
    "stop_on_signals",
]

EXIT_INTERRUPTED = 130
"""The exit status of a run stopped by Ctrl-C or SIGTERM (128 + SIGINT, as shells report)."""
EXIT_TIME_LIMIT = 3
"""The exit status of a run whose time limit ran out before it had anything to report."""
HEARTBEAT_S = 4.0
"""A progress line is printed when nothing was for this long (the promise is 5 s)."""
DEADLINE_GRACE_S = 1.0
"""SIGALRM comes this long after the deadline: solves that watch the clock stop by themselves
first, with their incumbent."""


class Stopped(BaseException):  # noqa: N818 (not an error: the user stopped the run)
    """The run was stopped from outside: ``reason`` is ``"interrupted"`` (Ctrl-C, SIGTERM) or
    ``"time_limit"`` (the deadline).

    A :class:`BaseException`, like :class:`KeyboardInterrupt`, so that ``except Exception``
    in a solver does not swallow it.
    """

    def __init__(self, reason: str, detail: str = ""):
        super().__init__(detail or reason)
        self.reason, self.detail = reason, detail

    @property
    def exit_status(self) -> int:
        """:data:`EXIT_INTERRUPTED` or :data:`EXIT_TIME_LIMIT`."""
        return EXIT_INTERRUPTED if self.reason == "interrupted" else EXIT_TIME_LIMIT


def process_age_s() -> float:
    """Seconds since this process started (0 where ``/proc`` does not tell): the interpreter's
    start and the imports count against a command's time limit too."""
    try:
        with open("/proc/self/stat", encoding="ascii") as fh:
            start_ticks = int(fh.read().rsplit(")", 1)[1].split()[19])
        with open("/proc/uptime", encoding="ascii") as fh:
            uptime = float(fh.read().split()[0])
        return max(0.0, uptime - start_ticks / os.sysconf("SC_CLK_TCK"))
    except (OSError, ValueError, IndexError):
        return 0.0


class Deadline:
    """The end of a run, ``seconds`` from now (``None``: no end); ``from_process_start``:
    from the start of this process instead (a command line's whole run)."""

    def __init__(self, seconds: float | None, flag: str = "--time-limit", *,
                 from_process_start: bool = False):
        self.seconds = seconds
        self.flag = flag
        started = time.time() - (process_age_s() if from_process_start else 0.0)
        self.at = None if seconds is None else started + seconds

    def remaining(self) -> float | None:
        """Seconds left (never below 0), or ``None`` without a deadline."""
        return None if self.at is None else max(0.0, self.at - time.time())

    def expired(self) -> bool:
        """Whether the deadline has passed."""
        return self.at is not None and time.time() >= self.at

    def limit(self, time_limit: float | None = None) -> float | None:
        """The time limit of one solve that starts now: the smaller of ``time_limit`` and what
        is left (at least 10 ms, which a solver takes as "stop at once")."""
        left = self.remaining()
        if left is None:
            return time_limit
        left = max(left, 0.01)
        return left if time_limit is None else min(time_limit, left)

    def describe(self) -> str:
        """``"--time-limit 5 s"``."""
        return f"{self.flag} {self.seconds:g} s"


# --- signals ---------------------------------------------------------------------------------

_state: dict = {"active": False, "stopping": False, "shield": 0, "held": None,
                "deadline": None, "grace": 0.0}
_NAMES = {signal.SIGINT: "Ctrl-C (SIGINT)", signal.SIGTERM: "SIGTERM",
          signal.SIGALRM: "the time limit"}


def _handler(signum: int, frame: object) -> None:
    reason = "time_limit" if signum == signal.SIGALRM else "interrupted"
    if _state["stopping"]:
        return  # the first stop is being handled: let it write what is finished
    if _state["shield"]:
        if _state["held"] is None or reason == "interrupted":
            _state["held"] = (reason, _NAMES[signum])
        return
    _state["stopping"] = True
    raise Stopped(reason, _NAMES[signum])


@contextlib.contextmanager
def stop_on_signals(deadline: Deadline | None = None,
                    grace_s: float = DEADLINE_GRACE_S) -> Iterator[None]:
    """Within the block, SIGINT, SIGTERM and the deadline raise :class:`Stopped` in the main
    thread; the previous handlers come back after it. Outside the main thread it does
    nothing (signals are delivered to the main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGALRM)}
    with_deadline = deadline if deadline is not None and deadline.at is not None else None
    _state.update(active=True, stopping=False, shield=0, held=None, deadline=with_deadline,
                  grace=grace_s)
    for s in previous:
        signal.signal(s, _handler)
    if with_deadline is not None:
        _arm(with_deadline.remaining() + grace_s)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        for s, h in previous.items():
            signal.signal(s, h)
        _state.update(active=False, stopping=False, shield=0, held=None, deadline=None,
                      grace=0.0)


def _arm(seconds: float) -> None:
    """The deadline's alarm in ``seconds`` (at least a millisecond: 0 would disarm it)."""
    signal.setitimer(signal.ITIMER_REAL, max(seconds, 1e-3))


@contextlib.contextmanager
def no_grace() -> Iterator[None]:
    """Within the block nothing stops by itself at the deadline (a model being built, not
    solved): the deadline's alarm comes at the deadline itself, not :data:`DEADLINE_GRACE_S`
    after it, which is the time a solve gets to stop on its own with its incumbent. After
    the block the grace is back. Outside :func:`stop_on_signals` with a deadline (or outside
    the main thread) it does nothing."""
    deadline = _state["deadline"]
    if (deadline is None or not _state["active"]
            or threading.current_thread() is not threading.main_thread()):
        yield
        return
    _arm(deadline.remaining())
    try:
        yield
    finally:
        if not _state["stopping"]:  # a stop goes on up: stop_on_signals disarms the alarm
            _arm(deadline.remaining() + _state["grace"])


@contextlib.contextmanager
def shielded() -> Iterator[None]:
    """Hold SIGINT, SIGTERM and the deadline while the block runs (the results being printed
    or written): an interrupt held is raised as :class:`Stopped` when it ends; a deadline that
    passed meanwhile is dropped (the work is done)."""
    _state["shield"] += 1
    try:
        yield
    finally:
        _state["shield"] -= 1
    held = _state["held"]
    if not _state["shield"] and held is not None:
        _state["held"] = None
        if held[0] == "interrupted" and _state["active"]:
            _state["stopping"] = True
            raise Stopped(*held)


def reset_in_child() -> None:
    """In a worker process forked from a run: Ctrl-C is the parent's to handle (the terminal
    sends it to the whole process group), SIGTERM ends the worker, no deadline alarm."""
    signal.setitimer(signal.ITIMER_REAL, 0)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGALRM, signal.SIG_DFL)
    _state.update(active=False, stopping=False, shield=0, held=None, deadline=None, grace=0.0)


# --- progress --------------------------------------------------------------------------------

_PRINT_LOCK = threading.Lock()
# A fork while the heartbeat thread prints would copy a held stderr lock into the child.
os.register_at_fork(before=_PRINT_LOCK.acquire, after_in_parent=_PRINT_LOCK.release,
                    after_in_child=_PRINT_LOCK.release)


def _clock(seconds: float) -> str:
    if seconds < 60:
        return f"{seconds:.1f} s"
    minutes, s = divmod(int(seconds), 60)
    return f"{minutes} min {s:02d} s"


def bar(done: int, total: int, width: int = 20) -> str:
    """``[#######.............] 7/20``."""
    filled = 0 if total <= 0 else min(width, math.floor(width * done / total))
    return f"[{'#' * filled}{'.' * (width - filled)}] {done}/{total}"


class Reporter:
    """Progress lines on stderr, at least one every :data:`HEARTBEAT_S` seconds while a run
    is inside ``with reporter:``.

    Parameters
    ----------
    enabled : bool
        ``False`` (``--quiet``): only :meth:`say` prints.
    stream : text stream, optional
        Default ``sys.stderr`` (looked up at each line, so a redirection applies).
    interval : float
        Seconds of silence before a heartbeat line.
    """

    def __init__(self, enabled: bool = True, stream: TextIO | None = None,
                 interval: float = HEARTBEAT_S):
        self.enabled = enabled
        self._stream = stream
        self.interval = interval
        self.start = time.perf_counter()
        self._last = self.start
        self._phase = ""
        self._phase_start = self.start
        self._count: tuple[int, int, str] | None = None
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    # -- what is going on
    def phase(self, text: str) -> None:
        """Name the work under way (shown by the heartbeat lines)."""
        self._phase = text
        self._phase_start = time.perf_counter()

    @property
    def current_phase(self) -> str:
        """The work under way, as :meth:`phase` named it (empty before)."""
        return self._phase

    def count(self, done: int, total: int, what: str = "problems") -> None:
        """How many of ``total`` are finished (the heartbeat then draws a bar)."""
        self._count = (done, total, what)

    def line(self, text: str) -> None:
        """Print ``text`` now, after the elapsed time (nothing when disabled)."""
        if self.enabled:
            self._print(f"[{_clock(time.perf_counter() - self.start)}] {text}")

    def say(self, text: str) -> None:
        """Print ``text`` even when disabled (what the user must hear: a stop, a re-run)."""
        self._print(text)

    def _print(self, text: str) -> None:
        with _PRINT_LOCK:
            stream = self._stream if self._stream is not None else sys.stderr
            try:
                print(text, file=stream, flush=True)
            except (OSError, ValueError):
                pass  # stderr gone: progress is not worth failing the run for
            self._last = time.perf_counter()

    def heartbeat_text(self) -> str:
        """The line a heartbeat prints now."""
        now = time.perf_counter()
        parts = []
        if self._count is not None:
            done, total, what = self._count
            parts.append(f"{bar(done, total)} {what}")
        if self._phase:
            parts.append(f"{self._phase} ({_clock(now - self._phase_start)})")
        return "; ".join(parts) or "working"

    # -- the heartbeat thread
    def _beat(self) -> None:
        while not self._stop.wait(0.25):
            if time.perf_counter() - self._last >= self.interval:
                self.line(self.heartbeat_text())

    def __enter__(self) -> Reporter:
        if self.enabled and self._thread is None:
            self._stop.clear()
            self._thread = threading.Thread(target=self._beat, name="progress", daemon=True)
            self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=1.0)
            self._thread = None


QUIET = Reporter(enabled=False)
"""A reporter that prints only :meth:`Reporter.say` lines (a library call's default)."""

"""The one writer (milp.atomic) and the run control (milp.runcontrol): whole files or none,
one-line errors, signals as Stopped, heartbeat lines."""

from __future__ import annotations

import errno
import gzip
import io
import os
import signal
import time

import pytest

from milp import atomic, runcontrol
from milp.atomic import FileGroup, OutputError, atomic_output, save_figure, write_text
from milp.runcontrol import Deadline, Reporter, Stopped, no_grace, shielded, stop_on_signals


def _leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".part"))


def _disk_full(*_args, **_kwargs):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def test_a_write_replaces_the_file_whole(tmp_path):
    target = tmp_path / "out.json"
    target.write_text("old")
    os.chmod(target, 0o640)
    write_text(target, "new")
    assert target.read_text() == "new"
    assert os.stat(target).st_mode & 0o777 == 0o640  # the file's mode is kept
    assert _leftovers(tmp_path) == []


def test_a_full_disk_leaves_the_target_and_no_temporary_file(tmp_path, monkeypatch):
    target = tmp_path / "out.json"
    target.write_text("old")
    monkeypatch.setattr(atomic.os, "fsync", _disk_full)
    with pytest.raises(OutputError) as caught:
        write_text(target, "new")
    assert str(caught.value) == f"{target}: cannot write: No space left on device"
    assert target.read_text() == "old"
    assert _leftovers(tmp_path) == []


def test_an_error_inside_the_block_removes_the_temporary_file(tmp_path):
    target = tmp_path / "x.bin"
    with pytest.raises(KeyboardInterrupt), atomic_output(target) as fh:
        fh.write(b"half")
        raise KeyboardInterrupt
    assert not target.exists() and _leftovers(tmp_path) == []


def test_dev_full_is_written_in_place_and_reported():
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full on this platform")
    with pytest.raises(OutputError, match="/dev/full: cannot write: No space left on device"):
        write_text("/dev/full", "x" * 100_000)
    assert not os.path.isfile("/dev/full")  # still the device: never renamed over


def test_a_missing_folder_is_one_line(tmp_path):
    with pytest.raises(OutputError, match="cannot write: No such file or directory"):
        write_text(tmp_path / "no" / "x.txt", "x")


def test_a_link_is_written_through(tmp_path):
    real = tmp_path / "real.txt"
    real.write_text("old")
    link = tmp_path / "link.txt"
    link.symlink_to(real)
    write_text(link, "new")
    assert link.is_symlink() and real.read_text() == "new"


def test_gz_in_any_case_is_compressed(tmp_path):
    for name in ("a.txt.gz", "b.txt.GZ", "c.txt.Gz"):
        write_text(tmp_path / name, "hello")
        assert gzip.decompress((tmp_path / name).read_bytes()) == b"hello"
    write_text(tmp_path / "plain.txt", "hello")
    assert (tmp_path / "plain.txt").read_bytes() == b"hello"


def test_a_figure_takes_its_format_from_the_ending_in_any_case(tmp_path):
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure

    fig = Figure()
    fig.subplots().plot([0, 1])
    save_figure(fig, tmp_path / "x.PNG")
    assert (tmp_path / "x.PNG").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_group_is_written_together_or_not_at_all(tmp_path, monkeypatch):
    folder = tmp_path / "new" / "catalog"
    calls = []

    def fsync_fails_on_second(fd):
        calls.append(fd)
        if len(calls) == 2:
            _disk_full()

    monkeypatch.setattr(atomic.os, "fsync", fsync_fails_on_second)
    with pytest.raises(OutputError, match="No space left"), FileGroup(folder) as group:
        group.write_text("a.csv", "1")
        group.write_text("b.csv", "2")
    assert not (tmp_path / "new").exists()  # the folders it made are gone again
    monkeypatch.undo()
    with FileGroup(folder) as group:
        group.write_text("a.csv", "1")
        group.write_text("b.csv", "2")
    assert sorted(p.name for p in folder.iterdir()) == ["a.csv", "b.csv"]


def test_a_full_stdout_is_an_output_error():
    class Full(io.StringIO):
        def write(self, text):
            _disk_full()

    guarded = atomic.GuardedStdout(Full())
    with pytest.raises(OutputError, match="stdout: cannot write: No space left on device"):
        guarded.write("x")


def test_folder_problems_are_found_without_writing(tmp_path):
    assert atomic.folder_problem(tmp_path) is None
    if os.path.isdir("/proc"):
        assert "without storage" in atomic.folder_problem("/proc")
    assert atomic.folder_problem(tmp_path / "missing") is not None


# --- run control -----------------------------------------------------------------------------

def test_sigint_and_sigterm_raise_stopped_and_a_second_one_is_ignored():
    for signum in (signal.SIGINT, signal.SIGTERM):
        with stop_on_signals(), pytest.raises(Stopped) as caught:
            os.kill(os.getpid(), signum)
            time.sleep(1)
        assert caught.value.reason == "interrupted" and caught.value.exit_status == 130
    previous = signal.getsignal(signal.SIGINT)
    with stop_on_signals():
        with pytest.raises(Stopped):
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1)
        os.kill(os.getpid(), signal.SIGINT)  # while the first is handled: ignored
        time.sleep(0.05)
    assert signal.getsignal(signal.SIGINT) is previous


def test_a_shielded_block_finishes_before_the_interrupt():
    done = []
    with stop_on_signals(), pytest.raises(Stopped):
        with shielded():
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)
            done.append("printed")
        time.sleep(1)
    assert done == ["printed"]


def test_the_deadline_stops_work_that_does_not_watch_the_clock():
    deadline = Deadline(0.2)
    start = time.perf_counter()
    with stop_on_signals(deadline, grace_s=0.1), pytest.raises(Stopped) as caught:
        while True:
            sum(range(1000))
    assert caught.value.reason == "time_limit" and caught.value.exit_status == 3
    assert time.perf_counter() - start < 2.0
    assert deadline.expired() and deadline.limit(5.0) == pytest.approx(0.01)
    assert Deadline(None).limit(7.0) == 7.0 and Deadline(100).limit(7.0) == 7.0


def test_the_heartbeat_speaks_while_the_main_thread_works_and_quiet_silences_it():
    out = io.StringIO()
    with Reporter(stream=out, interval=0.2) as reporter:
        reporter.phase("building the MILP")
        reporter.count(3, 9)
        time.sleep(1.0)
    lines = out.getvalue().splitlines()
    assert len(lines) >= 3
    assert "[######..............] 3/9 problems; building the MILP" in lines[-1]
    quiet = io.StringIO()
    with Reporter(enabled=False, stream=quiet, interval=0.1) as reporter:
        time.sleep(0.4)
        reporter.line("progress")
        reporter.say("re-run said")
    assert quiet.getvalue() == "re-run said\n"


def test_the_process_age_counts_against_a_command_line_deadline():
    assert runcontrol.process_age_s() >= 0.0
    assert Deadline(10, from_process_start=True).remaining() <= 10


def test_a_png_on_a_full_disk_is_an_output_error(tmp_path):
    pytest.importorskip("matplotlib")
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full on this platform")
    from matplotlib.figure import Figure

    fig = Figure()
    fig.subplots().plot([0, 1])
    link = tmp_path / "full.png"
    link.symlink_to("/dev/full")
    with pytest.raises(OutputError, match="full.png: cannot write: No space left on device"):
        save_figure(fig, link)


def test_a_block_without_grace_is_stopped_at_the_deadline_itself():
    deadline = Deadline(0.3)
    with stop_on_signals(deadline, grace_s=5.0):
        assert signal.getitimer(signal.ITIMER_REAL)[0] > 5.0  # the grace: a solve stops first
        with no_grace():
            assert signal.getitimer(signal.ITIMER_REAL)[0] <= deadline.remaining() + 1e-3
        assert signal.getitimer(signal.ITIMER_REAL)[0] > 5.0  # the grace is back after it
        start = time.perf_counter()
        with pytest.raises(Stopped) as caught, no_grace():
            while True:
                sum(range(1000))
    assert caught.value.reason == "time_limit"
    assert time.perf_counter() - start < 1.0  # at 0.3 s, not 5 s later
    assert signal.getitimer(signal.ITIMER_REAL)[0] == 0.0
    with no_grace():  # outside stop_on_signals: nothing armed
        assert signal.getitimer(signal.ITIMER_REAL)[0] == 0.0


def test_the_grace_comes_back_after_a_block_without_grace_that_raises():
    with stop_on_signals(Deadline(30.0), grace_s=5.0):
        with pytest.raises(ValueError), no_grace():
            assert signal.getitimer(signal.ITIMER_REAL)[0] <= 30.0
            raise ValueError("a build that fails its checks")
        assert signal.getitimer(signal.ITIMER_REAL)[0] > 30.0

"""A run's outputs (output.sas and the report) are written together or not at all.

The tests run as root, so an unwritable place is a path below a regular file, a missing
directory, or a directory where a file should be; a failing rename is simulated.
"""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from adversarial_translate import files
from conftest import AIR_CARGO, DOMAIN, REPO

OLD_SAS = "previous output.sas\n"
LIST_SPEC = "k=1,method=list,ops=(load c1 p1 sfo)"


def null_device(directory: Path) -> Path:
    """A private character device like /dev/null (1, 3): the tests never write to the system's own,
    whose replacement by a regular file would break everyone's runs on this machine."""
    path = directory / "null-device"
    try:
        os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, 3))
        path.write_text("")
    except OSError as error:
        pytest.skip(f"cannot make a device node here: {error}")
    return path


def listing(directory: Path) -> dict[str, bytes]:
    return {path.name: path.read_bytes() for path in sorted(directory.iterdir()) if path.is_file()}


def test_all_outputs_appear_with_the_mode_open_gives(tmp_path):
    old = os.umask(0o027)
    try:
        files.write_all_atomically({tmp_path / "a.sas": "sas\n", tmp_path / "b.json": b"{}\n"})
    finally:
        os.umask(old)
    assert listing(tmp_path) == {"a.sas": b"sas\n", "b.json": b"{}\n"}
    assert {stat.S_IMODE((tmp_path / name).stat().st_mode) for name in ("a.sas", "b.json")} == {0o640}


@pytest.mark.parametrize("bad", ["below-a-file", "missing-dir", "a-directory"])
def test_one_unwritable_output_leaves_every_target_and_no_temporary(tmp_path, bad):
    (tmp_path / "output.sas").write_text(OLD_SAS)
    (tmp_path / "plain").write_text("a regular file\n")
    (tmp_path / "a-directory").mkdir()
    report = {"below-a-file": tmp_path / "plain" / "adversary.json",
              "missing-dir": tmp_path / "missing" / "adversary.json",
              "a-directory": tmp_path / "a-directory"}[bad]
    before = listing(tmp_path)
    with pytest.raises(OSError):
        files.write_all_atomically({tmp_path / "output.sas": "new\n", report: "{}\n"})
    assert listing(tmp_path) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-directory", "output.sas", "plain"]
    assert not list((tmp_path / "a-directory").iterdir())


def test_a_failing_rename_puts_back_the_outputs_renamed_before_it(tmp_path, monkeypatch):
    (tmp_path / "output.sas").write_text(OLD_SAS)
    real_replace = os.replace

    def replace(source, target):
        if Path(target).name == "adversary.json":
            raise OSError(28, "No space left on device")
        real_replace(source, target)

    monkeypatch.setattr(files.os, "replace", replace)
    with pytest.raises(OSError, match="No space"):
        files.write_all_atomically({tmp_path / "new.txt": "new\n", tmp_path / "output.sas": "new\n",
                                    tmp_path / "adversary.json": "{}\n"})
    assert listing(tmp_path) == {"output.sas": OLD_SAS.encode()}


def test_two_outputs_naming_one_file_are_refused_before_writing(tmp_path):
    (tmp_path / "output.sas").write_text(OLD_SAS)
    with pytest.raises(ValueError, match="same file"):
        files.write_all_atomically({tmp_path / "output.sas": "a\n", f"{tmp_path}/./output.sas": "b\n"})
    assert listing(tmp_path) == {"output.sas": OLD_SAS.encode()}


def test_devices_and_fifos_are_written_to_never_replaced(tmp_path):
    device, fifo = null_device(tmp_path), tmp_path / "pipe"
    os.mkfifo(fifo)
    received: list[bytes] = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_bytes()))
    reader.start()
    files.write_all_atomically({device: "x\n", fifo: "through the pipe\n", tmp_path / "out": "y\n"})
    reader.join(timeout=30)
    assert received == [b"through the pipe\n"]
    assert stat.S_ISFIFO(fifo.stat().st_mode) and stat.S_ISCHR(device.stat().st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["null-device", "out", "pipe"]
    assert (tmp_path / "out").read_text() == "y\n"


def test_a_signal_during_the_renames_waits_for_them(tmp_path):
    arrived: list[int] = []
    previous = signal.signal(signal.SIGTERM, lambda signum, frame: arrived.append(signum))
    try:
        with files._signals_held():
            signal.raise_signal(signal.SIGTERM)
            assert arrived == []
        assert arrived == [signal.SIGTERM]
    finally:
        signal.signal(signal.SIGTERM, previous)


def test_discard_removes_the_temporaries_of_a_write_under_way(tmp_path, monkeypatch):
    """What the translator's signal handler relies on: a write cut short leaves no temporary."""
    real_write = files._write_in_place

    def write_then_stop(path, data):
        real_write(path, data)
        if ".second." in Path(path).name:
            assert len(files._temporaries) == 2
            files.discard_temporaries()
            raise KeyboardInterrupt

    monkeypatch.setattr(files, "_write_in_place", write_then_stop)
    with pytest.raises(KeyboardInterrupt):
        files.write_all_atomically({tmp_path / "first": "1\n", tmp_path / "second": "2\n"})
    assert list(tmp_path.iterdir()) == [] and files._temporaries == set()


def attack(fast_downward, *extra):
    return fast_downward("--adversary", LIST_SPEC, *extra, DOMAIN, AIR_CARGO / "p02.pddl", "--search", "astar(lmcut())")


def test_an_unwritable_report_leaves_the_previous_output_sas(fast_downward, tmp_path):
    (tmp_path / "output.sas").write_text(OLD_SAS)
    (tmp_path / "report-dir").mkdir()
    before = listing(tmp_path)
    run = attack(fast_downward, "--adversary-report", "report-dir")
    assert run.returncode == 31, run.stderr
    assert run.stderr.strip().splitlines()[-1].startswith("Error: cannot write output:")
    assert "Traceback" not in run.stderr + run.stdout
    assert listing(tmp_path) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["output.sas", "report-dir"]


def test_a_report_below_a_regular_file_touches_nothing(fast_downward, tmp_path):
    (tmp_path / "output.sas").write_text(OLD_SAS)
    (tmp_path / "plain").write_text("x\n")
    before = listing(tmp_path)
    run = attack(fast_downward, "--adversary-report", "plain/adversary.json")
    assert run.returncode == 36 and "Traceback" not in run.stderr
    assert listing(tmp_path) == before


def test_device_targets_stay_character_devices(tmp_path):
    # Run directly: the fixture's report check reads the report file, and a device has none.
    device = null_device(tmp_path)

    def run(*args: object) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, str(REPO / "fast-downward.py"), *map(str, args)], cwd=tmp_path,
                              capture_output=True, text=True, timeout=300)

    with_search = run("--adversary", LIST_SPEC, "--adversary-report", device, DOMAIN, AIR_CARGO / "p02.pddl",
                      "--search", "astar(lmcut())")
    assert with_search.returncode == 0, with_search.stderr
    assert stat.S_ISCHR(device.stat().st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["null-device", "sas_plan"]
    translate_only = run("--translate", "--sas-file", device, "--adversary", LIST_SPEC, DOMAIN, AIR_CARGO / "p02.pddl")
    assert translate_only.returncode == 0, translate_only.stderr
    assert stat.S_ISCHR(device.stat().st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["adversary.json", "null-device", "sas_plan"]

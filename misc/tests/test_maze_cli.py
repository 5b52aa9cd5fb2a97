"""End-to-end through the root script, in subprocesses, as a user would run it."""
import csv
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "maze-attack.py"


def run(*args, cwd=ROOT):
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True, cwd=cwd, timeout=120)


def test_experiment_contract(tmp_path):
    out = tmp_path / "out"
    p = run("experiment", "--size", "15", "--density", "0.25", "--mazes", "60", "--walls", "1,2", "--threats",
            "informed,agent-heuristic,blackbox", "--seed", "0", "--out", str(out))
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(open(out / "results.csv")))
    need = {"threat", "walls", "size", "mazes", "success_rate", "mean_cost_increase"}
    assert need <= set(rows[0])
    got = {(r["threat"], r["walls"]) for r in rows}
    for t in ("informed", "agent-heuristic", "blackbox", "random", "optimal"):
        assert {(t, "1"), (t, "2")} <= got
    assert all(r["mazes"] == "60" and r["size"] == "15" for r in rows)
    assert all(0 <= float(r["success_rate"]) <= 100 for r in rows)
    assert len(list(out.glob("*.png"))) >= 2


def test_draw_run_generate_build(tmp_path):
    assert run("generate", "--size", "9", "--count", "2", "--out", str(tmp_path)).returncode == 0
    m = tmp_path / "maze-9-0-0000.map"
    p = run("run", "--map", str(m), "--scen", str(m.with_suffix(".scen")), "--walls", "1")
    assert p.returncode == 0 and len(p.stdout.splitlines()) == 4, p.stderr
    p = run("draw", "--size", "9", "--out", str(tmp_path / "d.png"))
    assert p.returncode == 0 and (tmp_path / "d.png").exists(), p.stderr
    p = run("build-table", "--mazes", "20", "--size", "9", "--out", str(tmp_path / "t.json"))
    assert p.returncode == 0 and (tmp_path / "t.json").exists(), p.stderr
    p = run("draw", "--size", "9", "--table", str(tmp_path / "t.json"))
    assert p.returncode == 0, p.stderr


@pytest.fixture
def files(tmp_path):
    (tmp_path / "bad.map").write_text("type octile\nheight 3\nwidth 3\nmap\n...\n")
    (tmp_path / "ok.txt").write_text("S.#\n.##\n#.G\n")  # goal walled in
    (tmp_path / "open.txt").write_text("S..\n...\n..G\n")
    (tmp_path / "bad.json").write_text("{")
    return tmp_path


@pytest.mark.parametrize("args", [
    ["run", "--map", "{d}/bad.map"],
    ["run", "--map", "{d}/missing.map"],
    ["run", "--map", "{d}/ok.txt"],                                  # unreachable goal at the start
    ["run", "--map", "{d}/open.txt", "--start", "5,5"],              # start off the map
    ["draw", "--map", "{d}/open.txt", "--start", "1,1", "--goal", "9,0"],
    ["run", "--map", "{d}/open.txt", "--walls", "-1"],
    ["run", "--map", "{d}/open.txt", "--threat", "oracle"],
    ["experiment", "--mazes", "5", "--walls", "1,-2", "--out", "{d}/o"],
    ["experiment", "--mazes", "5", "--threats", "oracle", "--out", "{d}/o"],
    ["experiment", "--mazes", "0", "--out", "{d}/o"],
    ["experiment", "--mazes", "x", "--out", "{d}/o"],
    ["draw", "--map", "{d}/open.txt", "--table", "{d}/bad.json"],
    ["frobnicate"],
])
def test_bad_input_one_line_error(files, args):
    p = run(*[a.format(d=files) for a in args])
    assert p.returncode != 0
    assert len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert "Traceback" not in p.stderr and p.stderr.startswith("maze-attack: error:")


@pytest.fixture
def odd_files(tmp_path):
    (tmp_path / "binary.json").write_bytes(bytes(range(256)))
    (tmp_path / "deep.json").write_text("[" * 100000 + "]" * 100000)
    (tmp_path / "wide.map").write_text("type octile\nheight 1\nwidth 99999999999\nmap\n..\n")
    (tmp_path / "extra.map").write_text("type octile\nheight 1\nwidth 2\nmap\n..\n..\n")
    (tmp_path / "open.txt").write_text("S..\n...\n..G\n")
    (tmp_path / "afile").write_text("a file\n")
    return tmp_path


# Found by misc/fuzz: each was exit 0, a traceback, or the wrong code. Bad values are 36, files that
# cannot be read or used 31 (README).
@pytest.mark.parametrize("code, args", [
    (36, ["experiment", "--jobs", "-1", "--mazes", "2", "--size", "5", "--out", "{d}/o"]),
    (36, ["experiment", "--jobs", "0", "--mazes", "2", "--size", "5", "--out", "{d}/o"]),
    (36, ["generate", "--count", "-1", "--out", "{d}/g"]),
    (36, ["generate", "--size", "2_0", "--out", "{d}/g"]),
    (36, ["generate", "--size", "\u0663", "--out", "{d}/g"]),
    (36, ["generate", "--density", "nan", "--out", "{d}/g"]),
    (36, ["generate", "--out", ""]),
    (36, ["build-table", "--algorithm", "foo", "--out", "{d}/t.json"]),
    (36, ["build-table", "--algorithm", "online", "--threat", "informed,blackbox", "--out", "{d}/t.json"]),
    (36, ["draw", "--size", "5", "--start", "1,1"]),
    (36, ["draw", "--size", "5", "--index", "-1"]),
    (36, ["draw", "--size", "5", "--map", ""]),
    (36, ["run", "--map", "{d}/open.txt", "--scen", ""]),
    (36, ["run", "--map", "{d}/open.txt", "--limit", "-1"]),
    (36, ["run", "--map", "{d}/open.txt", "--table", "{d}/binary.json"]),
    (36, ["run", "--map", "{d}/open.txt", "--table", "{d}/deep.json"]),
    (31, ["run", "--map", "{d}/open.txt", "--table", "{d}/missing.json"]),
    (31, ["run", "--map", "{d}/wide.map"]),
    (31, ["run", "--map", "{d}/extra.map"]),
    (31, ["run", "--map", "{d}/binary.json"]),
    (31, ["run", "--map", "{d}"]),
    (31, ["generate", "--out", "{d}/afile"]),
])
def test_bad_values_36_bad_files_31(odd_files, code, args):
    p = run(*[a.format(d=odd_files) for a in args])
    assert p.returncode == code, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1 and p.stderr.startswith("maze-attack: error:"), p.stderr
    assert not (odd_files / "g").exists()

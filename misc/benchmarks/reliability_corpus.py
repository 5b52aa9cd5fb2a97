#! /usr/bin/env python3
"""The reliability issue's reproducers, rerun: each one's exit code, first error line and verdict.

  .venv/bin/python misc/benchmarks/reliability_corpus.py                       # this checkout
  .venv/bin/python misc/benchmarks/reliability_corpus.py --repo OLD --python OLD/.venv/bin/python

A case passes when its exit code is the documented one, nothing printed a Python traceback, and
any claim of unsolvability (exit 10/11, or `unsolvable`/`attacked_unsolvable` true in the report)
holds under FD's own blind search of the task (the original task for a report that removed nothing).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parents[2]


@dataclass
class Case:
    name: str
    command: str  # fd | curve | table | maze | smoke
    args: list[str]
    expect: tuple[int, ...]  # exit codes that are right
    check_files: tuple[str, ...] = ()  # paths that must still be character devices afterwards


def inputs(work: Path, repo: Path, benchmarks: Path | None) -> dict[str, str]:
    """The input files the cases name, written into `work`."""
    cargo = repo / "examples" / "air-cargo"
    problem = (cargo / "p02.pddl").read_text()
    goal = problem.index("(:goal")
    files = {
        "empty.pddl": "",
        "undef.pddl": problem.replace("(:objects ", "(:objects zz - nosuchtype ", 1),
        "nested.pddl": problem[:goal] + problem[goal:].replace("(at c1 ", "(at (c1) ", 1),
        "nestedparam.pddl": (cargo / "domain.pddl").read_text().replace("?from", "(?from)", 1),
        "derived.pddl": (HERE / "misc" / "tests" / "tasks" / "derived-domain.pddl").read_text(),
        "derived-p.pddl": "(define (problem d1) (:domain derived) (:init) (:goal (done)))",
        "empty-goal.pddl": "(define (problem e) (:domain derived) (:init) (:goal (and)))",
    }
    for name, text in files.items():
        (work / name).write_text(text)
    (work / "binary.dat").write_bytes(bytes(range(256)) * 4)
    table = json.loads((repo / "src" / "translate" / "tables" / "air-cargo.json").read_text())
    table["parameters"]["window"] = "four"
    (work / "four.json").write_text(json.dumps(table))
    subprocess.run([sys.executable, str(HERE / "maze-attack.py"), "generate", "--size", "9", "--count", "1",
                    "--out", str(work / "maze")], check=True, capture_output=True)
    (work / "curve-out").mkdir()
    (work / "curve-out" / "curve.png").mkdir()
    paths = {name: str(work / name) for name in [*files, "binary.dat", "four.json"]}
    paths["map"] = str(next((work / "maze").glob("*.map")))
    paths["curve-out"] = str(work / "curve-out")
    paths.update(domain=str(cargo / "domain.pddl"), p02=str(cargo / "p02.pddl"), p06=str(cargo / "p06.pddl"))
    hiking = benchmarks / "hiking-opt14-strips" if benchmarks else None
    if hiking and (hiking / "ptesting-2-4-3.pddl").is_file():
        paths.update(hiking_domain=str(hiking / "domain.pddl"), hiking=str(hiking / "ptesting-2-4-3.pddl"))
    return paths


def cases(p: dict[str, str]) -> list[Case]:
    search = ["--search", "astar(lmcut())"]
    blind = ["--search", "astar(blind())"]
    fd = lambda spec, *files, extra=(): Case(spec, "fd", [*extra, "--adversary", spec, *files, *search], (36,))
    found = [
        fd("k=1,method=exact,planner=astar(foo())", p["domain"], p["p02"]),
        fd('k=1,method=exact,planner="astar(lmcut()"', p["domain"], p["p02"]),
        fd("k=1,method=random-plan,planner=astar(foo())", p["domain"], p["p02"]),
        fd("k=1,method=bruteforce,planner=astar(foo()),fallback=none", p["domain"], p["p02"]),
        fd("k=1,method=window,fill=bruteforce,planner=astar(foo())", p["domain"], p["p02"]),
        fd("k=1,time-limit=nan", p["domain"], p["p02"]), fd("k=1,method=window,cut-time=nan", p["domain"], p["p02"]),
        fd("k=1,method=window,search-time=nan", p["domain"], p["p02"]), fd("k=2_0", p["domain"], p["p02"]),
        fd("k=\u0663", p["domain"], p["p02"]), fd("k=1,method=bruteforce,planner-time=nan", p["domain"], p["p02"]),
        fd(f"k=1,method=list,ops-file={p['binary.dat']}", p["domain"], p["p02"]),
        fd(f"k=1,table={p['binary.dat']}", p["domain"], p["p02"]),
        fd(f"k=1,table={p['four.json']}", p["domain"], p["p02"]),
        fd(f"k=3,table={p['four.json']}", p["domain"], p["p06"]),
        Case("axioms, window", "fd", ["--adversary", "k=1", p["derived.pddl"], p["derived-p.pddl"], *blind], (0, 11)),
        Case("axioms, window h=ff", "fd", ["--adversary", "k=3,cut=none,h=ff", p["derived.pddl"],
                                           p["derived-p.pddl"], *blind], (0, 11)),
        Case("empty goal, window", "fd", ["--adversary", "k=1", p["derived.pddl"], p["empty-goal.pddl"], *blind], (0,)),
        Case("empty goal, build-window-table", "table", ["--domain", p["derived.pddl"], "--derive-from",
                                                         p["empty-goal.pddl"], "--out", "t.json", "--quiet"], (0, 31)),
        Case("empty goal, robustness-curve", "curve", [p["derived.pddl"], p["empty-goal.pddl"]], (0,)),
        Case("empty PDDL problem", "fd", ["--adversary", "k=1", p["domain"], p["empty.pddl"], *search], (31,)),
        Case("empty PDDL domain", "fd", ["--adversary", "k=1", p["empty.pddl"], p["p02"], *search], (31,)),
        Case("undefined type", "fd", ["--adversary", "k=1", p["domain"], p["undef.pddl"], *search], (31,)),
        Case("nested goal term", "fd", ["--adversary", "k=1", p["domain"], p["nested.pddl"], *search], (31,)),
        Case("nested parameter", "fd", ["--adversary", "k=1", p["nestedparam.pddl"], p["p02"], *search], (31,)),
        Case("report to /dev/null", "fd", ["--adversary", "k=1", "--adversary-report", "/dev/null", p["domain"],
                                           p["p02"], *search], (0,), check_files=("/dev/null",)),
        Case("curve --time-limit 0", "curve", [p["domain"], p["p02"], "--time-limit", "0"], (36,)),
        Case("curve --time-limit -1", "curve", [p["domain"], p["p02"], "--time-limit", "-1"], (36,)),
        Case("curve --planner astar(foo())", "curve", [p["domain"], p["p02"], "--planner", "astar(foo())"], (36,)),
        Case("curve --planner lazy_greedy", "curve", [p["domain"], p["p02"], "--planner", "lazy_greedy([ff()])"], (36,)),
        Case("curve --planner foo", "curve", [p["domain"], p["p02"], "--planner", "foo"], (36,)),
        Case("curve --out under /proc", "curve", [p["domain"], p["p02"], "--out", "/proc/no/such"], (31, 36)),
        Case("curve.png is a directory", "curve", [p["domain"], p["p02"], "--max-k", "1", "--out", p["curve-out"]], (31,)),
        Case("build-window-table --planner astar(foo())", "table", ["--domain", p["domain"], "--derive-from", p["p02"],
                                                                    "--out", "t.json", "--planner", "astar(foo())"], (36,)),
        Case("build-window-table --out /dev/null", "table", ["--domain", p["domain"], "--derive-from", p["p02"],
                                                             "--out", "/dev/null", "--tasks", "2", "--quiet"], (0,),
             check_files=("/dev/null",)),
        Case("maze run --table binary", "maze", ["run", "--map", p["map"], "--table", p["binary.dat"]], (31, 36)),
        Case("maze experiment --jobs -1", "maze", ["experiment", "--jobs", "-1", "--mazes", "2", "--out", "m"], (36,)),
        Case("maze generate --count -1", "maze", ["generate", "--count", "-1", "--out", "g"], (36,)),
        Case("maze build-table --algorithm foo", "maze", ["build-table", "--algorithm", "foo", "--out", "t"], (36,)),
        Case("smoke --time-limit abc", "smoke", ["--time-limit", "abc", "--all"], (36,)),
        Case("smoke --budgets a,b", "smoke", ["--budgets", "a,b", "--all"], (36,)),
        Case("smoke --processes 0", "smoke", ["--processes", "0", "--all"], (36,)),
        Case("smoke --suite nosuch:domain", "smoke", ["--suite", "nosuch:domain", "--all"], (36,)),
    ]
    if "hiking" in p:
        found.append(Case("exact time-limit=0.01 (hiking)", "fd", ["--adversary", "k=2,method=exact,time-limit=0.01",
                                                                    p["hiking_domain"], p["hiking"], *search], (0,)))
    return found


def command_line(case: Case, python: str, repo: Path) -> list[str]:
    script = {"fd": "fast-downward.py", "curve": "robustness-curve.py", "table": "build-window-table.py",
              "maze": "maze-attack.py", "smoke": "experiments/smoke.py"}[case.command]
    return [python, str(repo / script), *case.args]


def unsolvability_holds(python: str, repo: Path, run_dir: Path) -> bool:
    """FD's own driver (not ours) with blind A* on the attacked output.sas: no plan."""
    sas = run_dir / "output.sas"
    if not sas.is_file():
        return True
    done = subprocess.run([python, "-c", "import sys\nfrom adversarial_translate import fd_install\n"
                           "print(fd_install.downward_root())"], capture_output=True, text=True)
    fd_script = Path(done.stdout.strip()) / "fast-downward.py"
    check = subprocess.run([python, str(fd_script), str(sas), "--search", "astar(blind())"], cwd=run_dir,
                           capture_output=True, text=True, timeout=120)
    return check.returncode != 0


def run_case(case: Case, python: str, repo: Path, work: Path) -> dict:
    run_dir = Path(tempfile.mkdtemp(dir=work))
    line = command_line(case, python, repo)
    if case.command == "fd":
        line = [line[0], line[1], "--keep-sas-file", *line[2:]]
    env = {"ADV_EXP_DATA_DIR": str(run_dir / "exp"), "XDG_CACHE_HOME": str(run_dir / "cache")}
    try:
        done = subprocess.run(line, cwd=run_dir, capture_output=True, text=True, timeout=240,
                              env=dict(os.environ, **env), stdin=subprocess.DEVNULL)
        code, out, err = done.returncode, done.stdout, done.stderr
    except subprocess.TimeoutExpired:
        code, out, err = "timeout", "", ""
    report = {}
    if (run_dir / "adversary.json").is_file():
        try:
            report = json.loads((run_dir / "adversary.json").read_text())
        except ValueError:
            report = {"corrupt": True}
    claims = code in (10, 11) or report.get("unsolvable") is True or report.get("attacked_unsolvable") is True
    false_claim = claims and not unsolvability_holds(python, repo, run_dir)
    traceback = "Traceback" in out + err
    devices_ok = all(Path(path).is_char_device() for path in case.check_files)
    errors = [line for line in err.splitlines() if line.strip() and not line.startswith(("INFO", "WARNING"))]
    shutil.rmtree(run_dir, ignore_errors=True)
    ok = code in case.expect and not traceback and not false_claim and devices_ok
    return {"case": case.name, "exit": code, "expected": "/".join(map(str, case.expect)), "traceback": traceback,
            "false_unsolvable": false_claim, "devices_ok": devices_ok,
            "message": (errors[-1] if errors else "")[:110], "ok": ok}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repo", type=Path, default=HERE, help="checkout whose commands run")
    parser.add_argument("--python", default=sys.executable, help="interpreter with that checkout installed")
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    from tasks import find_benchmarks  # misc/benchmarks/tasks.py, beside this script

    with tempfile.TemporaryDirectory(prefix="reliability-corpus-") as temporary:
        work = Path(temporary)
        rows = [run_case(case, args.python, args.repo.resolve(), work)
                for case in cases(inputs(work, args.repo.resolve(), find_benchmarks()))]
    print("| case | exit | expected | traceback | false unsolvable | ok | last error line |")
    print("|---|---|---|---|---|---|---|")
    for row in rows:
        print(f"| {row['case']} | {row['exit']} | {row['expected']} | {row['traceback']} | {row['false_unsolvable']} "
              f"| {row['ok']} | {row['message'].replace('|', '/')} |")
    print(f"\n{sum(r['ok'] for r in rows)} of {len(rows)} cases right; tracebacks {sum(r['traceback'] for r in rows)}, "
          f"false unsolvable {sum(r['false_unsolvable'] for r in rows)}")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()

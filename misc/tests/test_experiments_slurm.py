"""The Slurm environment: job files rendered from ADV_SLURM_* variables (always), and, marked slow, the smoke
experiment through a one-node Slurm cluster (Debian's slurm-wlm and munge) started and stopped by the test."""

from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import REPO, check_reports_under

pytest.importorskip("lab")
EXPERIMENTS = REPO / "experiments"
sys.path.insert(0, str(EXPERIMENTS))

import grid_settings  # noqa: E402
import slurm_env  # noqa: E402
from grid_experiment import AdversaryExperiment  # noqa: E402
from smoke import SMOKE_DEFAULTS, smoke_tasks  # noqa: E402


def test_job_files_follow_the_variables(tmp_path, monkeypatch):
    monkeypatch.setenv("ADV_SLURM_PARTITION", "testpart")
    monkeypatch.setenv("ADV_SLURM_QOS", "testqos")
    monkeypatch.setenv("ADV_SLURM_EXPORT", "MY_VAR")
    monkeypatch.setenv("MY_VAR", "1")
    monkeypatch.setenv("ADV_EXP_NAME", "slurm-render")
    monkeypatch.setenv("ADV_EXP_ENVIRONMENT", "slurm")
    settings = grid_settings.Settings.from_env(**SMOKE_DEFAULTS)
    exp = AdversaryExperiment(settings, path=str(tmp_path / "exp"))
    exp.add_task_runs(smoke_tasks(settings))
    exp.add_standard_steps()
    assert isinstance(exp.environment, slurm_env.EnvSlurmEnvironment)
    submitted: list[list[str]] = []

    def fake_sbatch(cmd, cwd=None):
        submitted.append(cmd)
        return f"Submitted batch job {len(submitted)}\n".encode()

    monkeypatch.setattr("lab.environments.subprocess.check_output", fake_sbatch)
    exp.environment.run_steps(exp.steps)
    jobs = sorted((tmp_path / "exp-grid-steps").glob("exp-*"))
    assert [j.name.split("-", 2)[-1] for j in jobs] == [step.name for step in exp.steps]
    assert len(jobs) == len(exp.steps) == len(submitted)
    header = jobs[1].read_text()
    for line in ("#SBATCH --partition=testpart", "#SBATCH --qos=testqos",
                 f"#SBATCH --mem-per-cpu={settings.memory_limit + 512}M", "#SBATCH --array=1-4"):
        assert line in header
    if sys.prefix != sys.base_prefix:
        assert f"source '{Path(sys.prefix) / 'bin' / 'activate'}'" in header
    assert f'cd "{tmp_path / "exp"}/$run_dir" && execute_run' in header  # the start step executes the runs
    assert "smoke-eval" not in header and "adversary-tables" in jobs[-1].read_text()
    exported = submitted[0][submitted[0].index("--export") + 1].split(",")
    assert {"PATH", "MY_VAR", "ADV_EXP_NAME", "ADV_EXP_ENVIRONMENT"} <= set(exported)
    assert submitted[1][submitted[1].index("-d") + 1] == "afterany:1"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


SLURM_CONF = """ClusterName=advtest
SlurmctldHost={host}
AuthType=auth/munge
AuthInfo=socket={dir}/munge.sock
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
StateSaveLocation={dir}/state
SlurmdSpoolDir={dir}/spool
SlurmctldPidFile={dir}/slurmctld.pid
SlurmdPidFile={dir}/slurmd.pid
SlurmctldLogFile={dir}/slurmctld.log
SlurmdLogFile={dir}/slurmd.log
SlurmUser=root
SlurmctldPort={ctld_port}
SlurmdPort={d_port}
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName={host} CPUs={cpus} RealMemory=8000 State=UNKNOWN
PartitionName=debug Nodes={host} Default=YES MaxTime=INFINITE State=UP
"""


@pytest.fixture
def slurm_cluster(tmp_path_factory):
    """munged, slurmctld and slurmd on this machine, in a temporary directory; stopped by pid afterwards."""
    needed = ["munged", "slurmctld", "slurmd", "sbatch", "sinfo"]
    if os.geteuid() != 0 or not all(shutil.which(b) for b in needed) or not Path("/etc/munge/munge.key").is_file():
        pytest.skip("needs root, Debian's slurm-wlm and munge (apt-get install -y slurm-wlm munge)")
    d = tmp_path_factory.mktemp("slurm")
    (d / "state").mkdir()
    (d / "spool").mkdir()
    key = d / "munge.key"
    shutil.copy("/etc/munge/munge.key", key)
    key.chmod(0o600)
    conf = d / "slurm.conf"
    conf.write_text(SLURM_CONF.format(host=socket.gethostname(), dir=d, ctld_port=_free_port(),
                                      d_port=_free_port(), cpus=os.cpu_count() or 1))
    env = dict(os.environ, SLURM_CONF=str(conf))
    subprocess.run(["munged", "--force", f"--key-file={key}", f"--socket={d}/munge.sock",
                    f"--pid-file={d}/munged.pid", f"--log-file={d}/munged.log", f"--seed-file={d}/munged.seed"],
                   check=True, env=env)
    subprocess.run(["slurmctld", "-f", str(conf)], check=True, env=env)
    subprocess.run(["slurmd", "-f", str(conf)], check=True, env=env)
    try:
        deadline = time.time() + 30
        while "idle" not in subprocess.run(["sinfo", "-h", "-o", "%T"], env=env, capture_output=True,
                                           text=True).stdout:
            if time.time() > deadline:
                pytest.skip("the one-node Slurm cluster did not come up")
            time.sleep(1)
        yield env
    finally:
        for name in ("slurmd", "slurmctld", "munged"):
            pid_file = d / f"{name}.pid"
            if pid_file.is_file():
                try:
                    os.kill(int(pid_file.read_text().split()[0]), 15)
                except (ProcessLookupError, ValueError):
                    pass


@pytest.mark.slow
def test_smoke_experiment_through_slurm(tmp_path, slurm_cluster):
    env = dict(slurm_cluster, ADV_EXP_DATA_DIR=str(tmp_path), ADV_EXP_ENVIRONMENT="slurm",
               ADV_EXP_NAME="smoke-slurm", ADV_SLURM_PARTITION="debug", ADV_SLURM_MEMORY_PER_CPU="2500M")
    submit = subprocess.run([sys.executable, str(EXPERIMENTS / "smoke.py"), "--all"], cwd=tmp_path, env=env,
                            capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    assert submit.returncode == 0, submit.stderr[-2000:]
    assert "Submitted batch job" in submit.stderr + submit.stdout
    summary = tmp_path / "smoke-slurm-eval" / "summary.json"
    deadline = time.time() + 300
    while not summary.is_file() and time.time() < deadline:
        time.sleep(2)
    logs = tmp_path / "smoke-slurm-grid-steps"
    assert summary.is_file(), (logs / "slurm.err").read_text()[-3000:] if (logs / "slurm.err").is_file() else ""
    props = json.loads((tmp_path / "smoke-slurm-eval" / "properties").read_text())
    assert len(props) == 4 and {r["adv_k"] for r in props.values()} == {0, 1}
    assert len(check_reports_under(tmp_path / "smoke-slurm")) == 2  # the runs with k=1
    assert all(r["node"] == socket.gethostname() for r in props.values())
    assert json.loads(summary.read_text())["invalid_plans"] == 0

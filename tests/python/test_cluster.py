"""The sweep on a real dask cluster: `dask scheduler` and two `dask worker` processes on the
loopback interface, started from an empty temporary directory without PYTHONPATH (so they
import the installed `mrseat`) and without access to the FMU directory (the sweep ships the
FMU files)."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import mrseat
import pytest
from distributed import Client
from mrseat import cluster as mrseat_cluster
from mrseat import sweep
from mrseat.scenarios import Scenario, write_scenarios

START_TIMEOUT = 60.0  # s for the scheduler to write its file and the workers to join


def _dask(cwd, env, *args):
    return subprocess.Popen(
        [sys.executable, "-m", "dask", *args],
        cwd=cwd,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """``(scheduler address, run directory)`` of a scheduler with two workers; stopped
    (terminate, then kill) at the end."""
    run = tmp_path_factory.mktemp("cluster")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    file = run / "scheduler.json"
    env["TMPDIR"] = str(run / "tmp")  # where the workers write the shipped FMUs
    (run / "tmp").mkdir()
    procs = [
        _dask(
            run,
            env,
            "scheduler",
            "--host",
            "127.0.0.1",
            "--port",
            "0",
            "--no-dashboard",
            "--scheduler-file",
            str(file),
        )
    ]
    try:
        deadline = time.monotonic() + START_TIMEOUT
        while not file.is_file():
            assert procs[0].poll() is None, procs[0].stderr.read()
            assert time.monotonic() < deadline, "the scheduler did not start"
            time.sleep(0.2)
        address = json.loads(file.read_text())["address"]
        for _ in range(2):
            procs.append(
                _dask(
                    run,
                    env,
                    "worker",
                    address,
                    "--nthreads",
                    "1",
                    "--host",
                    "127.0.0.1",
                    "--no-dashboard",
                    "--local-directory",
                    str(run),
                )
            )
        with Client(address, timeout=START_TIMEOUT) as client:
            client.wait_for_workers(2, timeout=START_TIMEOUT)
        yield address, run
    finally:
        for p in procs:
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=20)


def test_sweep_through_a_scheduler_and_two_workers(
    tmp_path, controller_dist, cluster, capsys
):
    address, run = cluster
    short = {"speed": 1.0, "seed": 0, "duration": 1.0, "drop_first": 0.2}
    scenarios = [
        Scenario(name="passive", current=1.0, **short),
        Scenario(name="icsa", strategy="adrc_icsa_anfis", **short),
        Scenario(name="skyhook", strategy="skyhook", **short),
    ]
    path = write_scenarios(scenarios, tmp_path / "tiny.json")
    out = tmp_path / "out"
    args = [
        "--dist",
        str(controller_dist),
        "--out",
        str(out),
        "--scenario-file",
        str(path),
    ]
    code = sweep.main([*args, "--scheduler", address])
    printed = capsys.readouterr().out
    assert code == 0, printed
    assert "3 ok, 0 failed, 0 skipped" in printed
    # The workers ran the copies shipped to them, not the client's files, from their own
    # directories (which dask removes with them): no FMU and no binary extracted from one in
    # the temporary directory.
    shipped = sorted(p.name for p in run.glob("dask-scratch-space/*/file-*/*.fmu"))
    assert shipped == ["MRDamper.fmu", "SeatController.fmu"]
    left = [p for p in (run / "tmp").rglob("*") if p.suffix in (".fmu", ".so")]
    assert not left


def test_files_shipped_to_a_worker_go_with_it(tmp_path, monkeypatch):
    """A shipped file is written into the worker's own directory, and is gone when the worker
    is; before, every build left its copies in the system's temporary directory for good."""
    from distributed import LocalCluster

    monkeypatch.setenv("TMPDIR", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    shipped = mrseat_cluster.ShippedFile("probe.bin", b"\x00" * 1000)
    with (
        LocalCluster(
            n_workers=1,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            local_directory=str(tmp_path / "workers"),
        ) as local,
        Client(local) as client,
    ):
        copy = Path(client.submit(shipped.local_path).result())
        assert copy.read_bytes() == shipped.data
        assert (tmp_path / "workers") in copy.parents
    assert not copy.exists()
    assert not list((tmp_path / "tmp").iterdir())


def test_a_worker_at_another_version_stops_the_sweep(cluster, monkeypatch):
    address, _ = cluster
    installed = mrseat.__version__
    monkeypatch.setattr(mrseat, "__version__", "0.0.0+client")
    with (
        Client(address, timeout=START_TIMEOUT) as client,
        pytest.raises(mrseat_cluster.VersionMismatchError) as e,
    ):
        mrseat_cluster.check_workers(client)
    assert "0.0.0+client" in str(e.value) and f"run {installed}" in str(e.value)

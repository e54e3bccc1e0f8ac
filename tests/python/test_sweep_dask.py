"""The Python package `afsmc` (crates/py, built with maturin, installed into
.venv by scripts/setup-test.sh) and its Dask executor.

- `afsmc.simulate` returns the Rust master's numbers as numpy arrays, equal
  to `afsmc simulate`'s CSV.
- A small study run through Dask on a LocalCluster of 2 worker processes
  started here (`afsmc.sweep.run_study`, what `python -m afsmc.sweep --local 2`
  does) writes the same runs.csv (every column but wall_s) and the same
  summary as `afsmc sweep -j 2`.

Needs build/*.fmu, build/*.ssp and the `afsmc` binary (scripts/test.sh
packages them before running pytest).
"""
import os
import subprocess

import numpy as np
import pytest

import afsmc
from afsmc import sweep as afsmc_sweep

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SSP = os.path.join(REPO, "build", "AfsmcLoop.ssp")

SPEC = f"""
system = "{SSP}"
stop = 1.0
seed = 11
runs = 4
[fixed]
"plant.dist_profile" = 2
[grid]
"controller.alpha[1]" = [10.0, 20.0]
[random]
"plant.m[3]" = {{ uniform = [1.6, 2.4] }}
"plant.R[1]" = {{ normal = [2.03, 0.1] }}
[metrics]
t_from = 0.5
"""


def cli(*args):
    exe = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(REPO, "target")), "release", "afsmc")
    cmd = [exe] if os.path.exists(exe) else ["cargo", "run", "--release", "--quiet", "--bin", "afsmc", "--"]
    return subprocess.run(cmd + list(args), check=True, cwd=REPO, capture_output=True, text=True)


def without_wall(path):
    with open(path, encoding="utf-8") as f:
        return [line.rstrip("\n").rsplit(",", 1)[0] for line in f]


def test_simulate_returns_the_masters_numbers_as_numpy_arrays(tmp_path):
    params = {"controller.alpha[1]": 12.5, "plant.dist_profile": 2}
    r = afsmc.simulate(SSP, stop=0.5, params=params)
    assert isinstance(r["time"], np.ndarray) and r["time"].shape == (501,)
    out = tmp_path / "cli.csv"
    cli("simulate", SSP, "--stop", "0.5", "-p", "controller.alpha[1]=12.5",
        "-p", "plant.dist_profile=2", "-o", str(out))
    data = np.genfromtxt(out, delimiter=",", names=True, deletechars="")
    assert set(data.dtype.names) == set(r)
    for name in data.dtype.names:
        assert np.array_equal(data[name], r[name]), name


def test_dask_local_cluster_writes_the_table_of_afsmc_sweep(tmp_path):
    from distributed import Client

    spec = tmp_path / "study.toml"
    spec.write_text(SPEC)
    threads = tmp_path / "threads"
    out = cli("sweep", str(spec), "-o", str(threads), "-j", "2", "-q", "--no-plots")
    with afsmc_sweep.local_cluster(2) as cluster, Client(cluster) as client:
        dask_dir = tmp_path / "dask"
        summary, rows, _ = afsmc_sweep.run_study(str(spec), str(dask_dir), client, chunk=3,
                                                 no_plots=True, progress=False)
    a, b = without_wall(threads / "runs.csv"), without_wall(dask_dir / "runs.csv")
    assert len(a) == 9 and all(",ok," in line for line in a[1:])
    assert a == b
    assert summary == (threads / "summary.md").read_text()
    assert summary in out.stdout
    assert [r[0] for r in rows] == list(range(8))


def test_a_bad_spec_is_refused_before_any_run(tmp_path, monkeypatch, capsys):
    """Refused before any cluster starts or any scheduler is called: both
    are replaced by functions that fail the test if called."""
    spec = tmp_path / "bad.toml"
    spec.write_text(SPEC.replace('"plant.m[3]"', '"plant.mass[3]"'))
    with pytest.raises(ValueError, match=r"bad.toml:11: `plant.mass\[3\]`: `plant` declares no variable"):
        afsmc.Study(str(spec))

    def no_cluster(*args, **kwargs):
        raise AssertionError("a cluster was started for a bad spec")

    import distributed
    monkeypatch.setattr(afsmc_sweep, "local_cluster", no_cluster)
    monkeypatch.setattr(distributed, "Client", no_cluster)
    for where in (["--local", "1"], ["--scheduler", "tcp://127.0.0.1:1"]):
        assert afsmc_sweep.main([str(spec), "-o", str(tmp_path / "o"), *where]) == 1
        assert "bad.toml:11: `plant.mass[3]`" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_the_system_files_travel_with_the_tasks(tmp_path):
    """The workers run from the files the client sent, not from the path
    in the spec: the system's only copy is removed once it is scattered,
    before any task runs, and every run still succeeds, with the rows of
    a study whose files stayed in place. (The LocalCluster's workers share
    this machine's file system, so reading the path would have worked.)"""
    import shutil
    from distributed import Client

    here = tmp_path / "system"
    here.mkdir()
    shutil.copy(SSP, here / "AfsmcLoop.ssp")
    spec = tmp_path / "study.toml"
    spec.write_text(SPEC.replace(SSP, str(here / "AfsmcLoop.ssp")))
    kept = tmp_path / "kept.toml"
    kept.write_text(SPEC)
    with afsmc_sweep.local_cluster(1) as cluster, Client(cluster) as client:
        _, want, _ = afsmc_sweep.run_study(str(kept), str(tmp_path / "kept"), client,
                                           no_plots=True, progress=False)
        scatter = client.scatter

        def scatter_then_remove(*args, **kwargs):
            shipped = scatter(*args, **kwargs)
            shutil.rmtree(here)
            return shipped

        client.scatter = scatter_then_remove
        # A new study text, so that the worker's cache of checked studies
        # (keyed by the text and the files' digests) does not answer.
        _, rows, _ = afsmc_sweep.run_study(str(spec), str(tmp_path / "moved"), client,
                                           no_plots=True, progress=False)
    assert not here.exists()
    assert len(rows) == 8 and all(r[3] is not None for r in rows), rows
    # (index, values, status, metrics, wall_s): all but the wall time.
    assert all(r[2] == "ok" for r in rows), rows
    assert [r[:4] for r in rows] == [r[:4] for r in want]

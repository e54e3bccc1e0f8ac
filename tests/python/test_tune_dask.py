"""The Dask executor of the gain search (`python -m afsmc.tune`) and the
`afsmc.Tuner` it drives.

- A small tuning (two gains of the voltage loop, 2 s runs, 2 training and 2
  held-out runs, 4 generations of 4), its scenarios in an included file,
  run by `afsmc tune -j 2` and by `python -m afsmc.tune --local 2` writes
  the same history.csv (every column but wall_s), best.toml and heldout.md.
- A bad spec is refused, naming its line, before any cluster starts.
- The search does not depend on the order the outcomes are told in.

Needs build/AfsmcLoop.ssp and the `afsmc` binary (scripts/test.sh packages
them before running pytest), as test_sweep_dask.py.
"""
import os
import re
import subprocess
import sys

import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import afsmc  # noqa: E402
from afsmc import tune as afsmc_tune  # noqa: E402
from test_sweep_dask import REPO, SSP, cli, without_wall  # noqa: E402

SPEC = f"""
system = "{SSP}"
stop = 2.0
seed = 3
budget = 34
population = 4
include = "scenarios.toml"
[fixed]
"plant.dist_profile" = 2
[tune]
"controller.alpha[1]" = {{ bounds = [1.0, 100.0], scale = "log" }}
"controller.alpha[2]" = {{ bounds = [1.0, 100.0], scale = "log" }}
[metrics]
t_from = 0.5
"""

SCENARIOS = """
[training]
seed = 11
runs = 2
random = { "plant.m[3]" = { uniform = [1.6, 2.4] } }
[heldout]
seed = 12
runs = 2
random = { "plant.m[3]" = { uniform = [1.6, 2.4] } }
"""


def write_spec(folder, text=SPEC, name="tune.toml"):
    (folder / "scenarios.toml").write_text(SCENARIOS)
    spec = folder / name
    spec.write_text(text)
    return spec


def test_dask_local_cluster_writes_the_files_of_afsmc_tune(tmp_path):
    spec = write_spec(tmp_path)
    threads, dask_dir = tmp_path / "threads", tmp_path / "dask"
    out = cli("tune", str(spec), "-o", str(threads), "-j", "2", "-q", "--no-plots")
    # The command itself, as a user runs it (the workers find the task by
    # its module's name, not __main__'s).
    p = subprocess.run([sys.executable, "-m", "afsmc.tune", str(spec), "-o", str(dask_dir),
                        "--local", "2", "-q", "--no-plots"],
                       cwd=REPO, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    a, b = without_wall(threads / "history.csv"), without_wall(dask_dir / "history.csv")
    assert len(a) == 18 and all(line.endswith(",0,ok") for line in a[1:]), a
    assert a == b
    for name in ("best.toml", "heldout.md"):
        assert (threads / name).read_text() == (dask_dir / name).read_text(), name
    md = (dask_dir / "heldout.md").read_text()
    assert md in out.stdout and md in p.stdout
    assert re.search(r"\n17 evaluations, 38 loop runs on Dask in [0-9.]+ s: [0-9.]+ evaluations/s",
                     p.stdout), p.stdout


@pytest.mark.parametrize("right, wrong, message", [
    ('"controller.alpha[2]"', '"controller.alpah[2]"',
     r"`controller.alpah\[2\]`: `controller` declares no variable"),
    ("bounds = [1.0, 100.0]", "bounds = [100.0, 1.0]",
     r"`controller.alpha\[1\]`: bounds = \[100, 1\] is empty"),
])
def test_a_bad_spec_is_refused_before_any_cluster_starts(tmp_path, monkeypatch, capsys, right, wrong,
                                                         message):
    """Refused before any cluster starts or any scheduler is called: both
    are replaced by functions that fail the test if called. One spec is
    refused by its parser, one by the FMU's model description."""
    text = SPEC.replace(right, wrong, 1)
    line = next(i for i, t in enumerate(text.split("\n"), 1) if wrong in t)
    spec = write_spec(tmp_path, text, "bad.toml")
    with pytest.raises(ValueError, match=rf"bad.toml:{line}: .*{message}"):
        afsmc.Tuner(str(spec))
    with pytest.raises(ValueError, match=rf"spec:{line}: .*{message}"):
        afsmc.Tuner.from_text(text, str(tmp_path))

    def no_cluster(*args, **kwargs):
        raise AssertionError("a cluster was started for a bad spec")

    import distributed
    monkeypatch.setattr(afsmc_tune, "local_cluster", no_cluster)
    monkeypatch.setattr(distributed, "Client", no_cluster)
    for where in (["--local", "1"], ["--scheduler", "tcp://127.0.0.1:1"]):
        assert afsmc_tune.main([str(spec), "-o", str(tmp_path / "o"), *where]) == 1
        assert re.search(rf"bad.toml:{line}: .*{message}", capsys.readouterr().err)
    assert not (tmp_path / "o").exists()


def test_outcomes_told_in_any_order_give_the_same_search(tmp_path):
    """Two Tuners of one spec, one told each batch's outcomes in run order,
    the other reversed: the same batches, history and files. A batch with
    an outcome missing is refused and changes nothing."""
    spec = write_spec(tmp_path)
    t1, t2 = afsmc.Tuner(str(spec)), afsmc.Tuner(str(spec))
    assert (t1.evaluations, t1.n_training, t1.n_heldout) == (17, 2, 2)
    assert t1.keys == ["controller.alpha[1]", "controller.alpha[2]"]
    first = None
    while True:
        jobs = t1.next_jobs()
        assert t2.next_jobs() == jobs
        if not jobs:
            break
        outcomes = t1.run(jobs, threads=2)
        assert [o[:3] for o in outcomes] == [j[:3] for j in jobs]
        first = first or outcomes
        with pytest.raises(ValueError, match=r"outcomes for a batch of"):
            t2.tell(outcomes[:-1][::-1])
        t1.tell(outcomes)
        t2.tell(outcomes[::-1])
    assert t1.is_done() and t2.is_done()
    assert t1.history() == t2.history() and len(t1.history()) == 17
    # The measures crossed into Python and back bit for bit: the defaults'
    # error is the worst axis's max |e| over the runs, as the runs gave it.
    assert t1.history()[0][4] == max(max(o[4][0:3]) for o in first)
    for t, d in ((t1, "in_order"), (t2, "reversed")):
        t.write(str(tmp_path / d), no_plots=True)
    for name in ("history.csv", "best.toml", "heldout.md"):
        assert (tmp_path / "in_order" / name).read_text() == (tmp_path / "reversed" / name).read_text()


def test_the_system_files_and_the_include_travel_with_the_tasks(tmp_path):
    """The workers run from the files the client sent: the system's only
    copy and the included scenarios are removed once they are scattered,
    before any task runs, and the search still writes the history of
    `afsmc tune` run while they were in place."""
    import shutil
    from distributed import Client

    here = tmp_path / "system"
    here.mkdir()
    shutil.copy(SSP, here / "AfsmcLoop.ssp")
    spec = write_spec(here, SPEC.replace(SSP, str(here / "AfsmcLoop.ssp")))
    cli("tune", str(spec), "-o", str(tmp_path / "threads"), "-j", "2", "-q", "--no-plots")
    with afsmc_tune.local_cluster(1) as cluster, Client(cluster) as client:
        scatter = client.scatter

        def scatter_then_remove(*args, **kwargs):
            shipped = scatter(*args, **kwargs)
            shutil.rmtree(here)
            return shipped

        client.scatter = scatter_then_remove
        md, tuner, runs, _ = afsmc_tune.run_tuning(str(spec), str(tmp_path / "dask"), client,
                                                   no_plots=True, progress=False)
    assert not here.exists()
    assert runs == 38 and tuner.is_done()
    assert without_wall(tmp_path / "dask" / "history.csv") == without_wall(tmp_path / "threads" / "history.csv")
    assert md == (tmp_path / "threads" / "heldout.md").read_text()

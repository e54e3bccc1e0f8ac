"""Tunes gains on a Dask cluster: ``python -m afsmc.tune SPEC -o DIR
--scheduler tcp://HOST:8786`` (an existing cluster) or ``--local N`` (a
``LocalCluster`` of N single-threaded worker processes).

The search runs on the client (``afsmc.Tuner``: the CMA-ES state machine
of ``afsmc tune``); each batch of loop runs it asks for goes to the
workers as tasks of a few jobs each, which run them with the same Rust
code as ``afsmc tune``'s threads (``Tuner.run``). The outcomes come back
to the client, which tells them to the search (in any order: the search
puts them in job order) and asks for the next batch, until the held-out
runs are done; then it writes the same files as ``afsmc tune``
(``Tuner.write``: history.csv, best.toml, heldout.md, convergence.png).
The same spec gives the same files but for history.csv's wall_s column.

As in ``afsmc.sweep``, the system's files (and a spec's ``include``) go to
every worker once (``Client.scatter(..., broadcast=True)``); workers need
the ``afsmc`` package but no shared file system.
"""

import argparse
import hashlib
import importlib
import math
import os
import sys
import time

from ._native import Tuner
from .sweep import Files, _materialise, local_cluster

_CACHE = {}


class Spec:
    """What a worker needs to build its Tuner: the spec's text and the
    files it reads as (name, sha256, bytes), in the order of
    ``Tuner.files()``: the loop's, then the included file's."""

    def __init__(self, text, files):
        self.text, self.files = text, files

    def key(self):
        return (self.text, tuple(d for _, d, _ in self.files))


def _tuner(spec):
    """This worker process's Tuner for ``spec`` (a Spec), built once from
    its copies of the files."""
    key = spec.key()
    tuner = _CACHE.get(key)
    if tuner is None:
        tuner = Tuner.from_text(spec.text, ".", _materialise(spec.files))
        _CACHE[key] = tuner
    return tuner


def run_chunk(jobs, text, files):
    """The task: runs ``jobs`` ((eval, set, run, values) tuples) on this
    worker and returns their outcomes; ``files`` is the Files scattered
    once. The worker's Tuner only reads its spec, so it runs any batch of
    the client's search."""
    return _tuner(Spec(text, files.items)).run(list(jobs))


def read_spec(spec):
    """Checks the spec at ``spec`` and reads what the workers need: returns
    (the client's Tuner, a Spec with the files)."""
    tuner = Tuner(str(spec))  # refuses a bad spec before anything is sent
    with open(spec, encoding="utf-8") as f:
        text = f.read()
    files = []
    for p in tuner.files():
        with open(p, "rb") as f:
            data = f.read()
        files.append((os.path.basename(p), hashlib.sha256(data).hexdigest(), data))
    return tuner, Spec(text, files)


def run_tuning(spec, out, client, chunk=None, no_plots=False, progress=True):
    """Tunes ``spec`` (a path) with the loop runs on the Dask ``client``
    and writes the files into ``out``. Returns (heldout.md's text, the
    Tuner, loop runs, seconds)."""
    from distributed import as_completed

    tuner, shipped_spec = read_spec(spec)
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    total, n_train = tuner.evaluations, tuner.n_training
    # As afsmc.sweep: the workers import the package before the clock, as
    # `afsmc tune`'s clock starts after its process has loaded.
    client.run(importlib.import_module, "afsmc.tune")
    t0 = time.perf_counter()
    [shipped] = client.scatter([Files(shipped_spec.files)], broadcast=True)
    runs, done_evals, message, width = 0, 0, "the defaults", [0]

    def show():
        dt = time.perf_counter() - t0
        line = f"{done_evals}/{total} evaluations, {message}, {done_evals / dt:.2f} evaluations/s"
        # Padded over the longer line before it.
        width[0] = max(width[0], len(line))
        print(f"\r{line:<{width[0]}}", end="", file=sys.stderr, flush=True)

    while True:
        batch = tuner.next_jobs()
        if not batch:
            break
        training = batch[0][1] == "training"
        if not training:
            message = "held-out runs"
        size = chunk or max(1, math.ceil(len(batch) / (4 * workers)))
        parts = [batch[a:a + size] for a in range(0, len(batch), size)]
        futures = client.map(run_chunk, parts, text=shipped_spec.text, files=shipped, pure=False)
        outcomes, per_eval = [], {}
        for fut in as_completed(futures):
            part = fut.result()
            outcomes.extend(part)
            if training:
                for o in part:
                    per_eval[o[0]] = per_eval.get(o[0], 0) + 1
                    done_evals += per_eval[o[0]] == n_train
            if progress:
                show()
        runs += len(outcomes)
        tuner.tell(outcomes)
        best = tuner.best()
        if best is not None and training:
            failed = sum(1 for e in tuner.history() if e[7] > 0)
            message = f"best {best[3]:.4e} (evaluation {best[0]}), {failed} failed"
        if progress:
            show()
    if progress:
        print(file=sys.stderr)
    secs = time.perf_counter() - t0
    md = tuner.write(str(out), no_plots)
    return md, tuner, runs, secs


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m afsmc.tune", description=__doc__.split("\n\n")[0])
    ap.add_argument("spec", help="the tuning spec (TOML), as for `afsmc tune`")
    ap.add_argument("-o", "--out", default="out/tune", help="output folder (default out/tune)")
    where = ap.add_mutually_exclusive_group(required=True)
    where.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://HOST:8786")
    where.add_argument("--local", type=int, metavar="N", help="start a LocalCluster of N worker processes")
    ap.add_argument("--chunk", type=int, help="loop runs per task (default: about 4 tasks per worker and batch)")
    ap.add_argument("--no-plots", action="store_true", help="skip the PNG plot")
    ap.add_argument("-q", "--quiet", action="store_true", help="no progress line")
    a = ap.parse_args(argv)
    try:
        read_spec(a.spec)
    except (ValueError, OSError) as e:
        print(f"afsmc.tune: {e}", file=sys.stderr)
        return 1
    from distributed import Client

    if a.local is not None:
        cluster = local_cluster(a.local)
        client = Client(cluster)
    else:
        cluster, client = None, Client(a.scheduler)
    try:
        md, tuner, runs, secs = run_tuning(a.spec, a.out, client, a.chunk, a.no_plots, not a.quiet)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    print(md, end="")
    n = len(tuner.history())
    print(f"\n{n} evaluations, {runs} loop runs on Dask in {secs:.2f} s: "
          f"{n / secs:.2f} evaluations/s -> {os.path.join(a.out, 'best.toml')}")
    return 0


if __name__ == "__main__":
    # Run from the package module, not __main__, so that the workers find
    # the task by its name (afsmc.tune.run_chunk) in their own install.
    from afsmc.tune import main as _main

    sys.exit(_main())

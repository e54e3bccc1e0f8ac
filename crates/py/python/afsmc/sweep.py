"""Runs a study spec on a Dask cluster: ``python -m afsmc.sweep SPEC -o DIR
--scheduler tcp://HOST:8786`` (an existing cluster) or ``--local N`` (a
``LocalCluster`` of N single-threaded worker processes).

The workers run the same Rust runner as ``afsmc sweep`` (``afsmc.Study.run``);
no part of a run is implemented in Python. The client sends the spec's
text and the system's files (the SSP, or the two FMUs) to every worker
once (``Client.scatter(..., broadcast=True)``); a worker keeps them in a
folder named by their SHA-256 under its temporary directory, so workers
need the ``afsmc`` package installed but no shared file system. The rows
come back to the client, which writes the same files as ``afsmc sweep``
(``Study.write``: runs.csv, summary.md, the plots) and prints the summary.
"""

import argparse
import hashlib
import importlib
import math
import os
import sys
import tempfile
import time

from ._native import Study

_CACHE = {}


class Files:
    """The system's files as (name, sha256, bytes), sent to every worker once."""

    def __init__(self, items):
        self.items = items


def _materialise(files):
    """Writes the received files under the worker's temporary folder (once
    per content) and returns their paths."""
    paths = []
    for name, digest, data in files:
        d = os.path.join(tempfile.gettempdir(), "afsmc-dask", digest)
        p = os.path.join(d, name)
        if not os.path.isfile(p):
            os.makedirs(d, exist_ok=True)
            tmp = f"{p}.{os.getpid()}.tmp"
            with open(tmp, "wb") as f:
                f.write(data)
            os.replace(tmp, p)
        paths.append(p)
    return paths


def run_chunk(indices, spec_text, files):
    """Runs ``indices`` of the study on this worker; returns their rows.

    The checked study is kept per worker process, keyed by the spec's text
    and the files' digests, so a worker loads the system once."""
    files = files.items
    key = (spec_text, tuple(d for _, d, _ in files))
    study = _CACHE.get(key)
    if study is None:
        study = Study.from_text(spec_text, ".", _materialise(files))
        _CACHE[key] = study
    return study.run(list(indices))


def chunks(n, size):
    return [list(range(a, min(a + size, n))) for a in range(0, n, size)]


def run_study(spec, out, client, chunk=None, no_plots=False, progress=True):
    """Runs the study ``spec`` (a path) on the Dask ``client`` and writes the
    files into ``out``. Returns (summary, rows, seconds)."""
    from distributed import as_completed

    study = Study(str(spec))  # refuses a bad spec before anything is sent
    with open(spec, encoding="utf-8") as f:
        text = f.read()
    files = []
    for p in study.files():
        with open(p, "rb") as f:
            data = f.read()
        files.append((os.path.basename(p), hashlib.sha256(data).hexdigest(), data))
    n = study.n_runs
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    size = chunk or max(1, math.ceil(n / (4 * workers)))
    # The workers import this module (and with it the Rust extension and
    # numpy) before the clock starts, as `afsmc sweep`'s clock starts after
    # its process has loaded; the upload of the files and the loading of
    # the system on each worker are timed.
    client.run(importlib.import_module, "afsmc.sweep")
    t0 = time.perf_counter()
    [shipped] = client.scatter([Files(files)], broadcast=True)
    futures = client.map(run_chunk, chunks(n, size), spec_text=text, files=shipped, pure=False)
    rows, failed = [], 0
    for fut in as_completed(futures):
        part = fut.result()
        rows.extend(part)
        failed += sum(1 for r in part if r[3] is None)
        if progress:
            dt = time.perf_counter() - t0
            print(f"\r{len(rows)}/{n} runs, {failed} failed, {len(rows) / dt:.1f} runs/s",
                  end="", file=sys.stderr, flush=True)
    if progress:
        print(file=sys.stderr)
    secs = time.perf_counter() - t0
    rows.sort(key=lambda r: r[0])
    summary = study.write(str(out), rows, no_plots)
    return summary, rows, secs


def local_cluster(n):
    """A LocalCluster of ``n`` single-threaded worker processes for studies.

    Dask's nannies set ``MALLOC_TRIM_THRESHOLD_`` in the workers'
    environment, which also fixes glibc's mmap threshold: every run's
    result buffers (about 0.8 MB) are then mapped and unmapped afresh, 40
    times the page faults of ``afsmc sweep`` (docs/performance.md, section
    6). The workers here keep glibc's defaults."""
    import dask
    from distributed import LocalCluster

    env = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}) or {})
    env.pop("MALLOC_TRIM_THRESHOLD_", None)
    with dask.config.set({"distributed.nanny.pre-spawn-environ": env}):
        return LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                            dashboard_address=None)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m afsmc.sweep", description=__doc__.split("\n\n")[0])
    ap.add_argument("spec", help="the study spec (TOML), as for `afsmc sweep`")
    ap.add_argument("-o", "--out", default="out/sweep", help="output folder (default out/sweep)")
    where = ap.add_mutually_exclusive_group(required=True)
    where.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://HOST:8786")
    where.add_argument("--local", type=int, metavar="N", help="start a LocalCluster of N worker processes")
    ap.add_argument("--chunk", type=int, help="runs per task (default: about 4 tasks per worker)")
    ap.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    ap.add_argument("-q", "--quiet", action="store_true", help="no progress line")
    a = ap.parse_args(argv)
    try:
        Study(a.spec)
    except ValueError as e:
        print(f"afsmc.sweep: {e}", file=sys.stderr)
        return 1
    from distributed import Client

    if a.local is not None:
        cluster = local_cluster(a.local)
        client = Client(cluster)
    else:
        cluster, client = None, Client(a.scheduler)
    try:
        summary, rows, secs = run_study(a.spec, a.out, client, a.chunk, a.no_plots, not a.quiet)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    print(summary, end="")
    failed = sum(1 for r in rows if r[3] is None)
    print(f"\n{len(rows)} runs ({failed} failed) on Dask in {secs:.2f} s: "
          f"{len(rows) / secs:.1f} runs/s -> {os.path.join(a.out, 'runs.csv')}")
    return 0


if __name__ == "__main__":
    # Run from the package module, not __main__, so that the workers find
    # run_chunk by its name (afsmc.sweep.run_chunk) in their own install.
    from afsmc.sweep import main as _main

    sys.exit(_main())

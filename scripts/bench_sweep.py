"""Throughput of studies: runs per second of the 10 s voltage loop (1 ms
step, the plant's default integrator) for `afsmc sweep -j 1`, `-j 2` and
Dask on a LocalCluster of 2 single-threaded worker processes
(`python -m afsmc.sweep --local 2`), on the same 200-run Monte Carlo.

    .venv/bin/python scripts/bench_sweep.py [--runs 200] [--repeat 1]

Needs target/release/afsmc, build/AfsmcLoop.ssp and the `afsmc` Python
package in the interpreter running this (scripts/setup-test.sh installs it
into .venv). Prints a markdown table: for each executor the time of the
runs as the command reports it (from the first run started to the last row
back, Dask's upload of the files included) and the whole command's wall
time (process start, LocalCluster start-up, writing runs.csv), runs/s,
the scaling against -j 1, Dask's overhead per run against `-j 2`, and
the CPU time (user + system) of the whole command's process tree per run,
which a loaded machine inflates less than the wall time; and
checks that the three runs.csv are identical but for wall_s. The load
average of the machine is printed with it: the figures are only
comparable on an otherwise idle machine.
"""
import argparse
import os
import re
import resource
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(REPO, "target")), "release", "afsmc")

SPEC = """
system = "{ssp}"
stop = 10.0
step = 1e-3
seed = 1
runs = {runs}
[fixed]
"plant.dist_profile" = 1
[random]
"plant.m[3]" = {{ uniform = [1.6, 2.4] }}
"plant.R[1]" = {{ normal = [2.03, 0.1] }}
[metrics]
t_from = 2.0
"""


def cpu_children():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run(cmd):
    c0 = cpu_children()
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    cpu = cpu_children() - c0
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{p.stderr}")
    m = re.search(r"(\d+) runs \((\d+) failed\) on .* in ([0-9.]+) s", p.stdout)
    return float(m.group(3)), wall, cpu


def without_wall(path):
    with open(path, encoding="utf-8") as f:
        return [line.rstrip("\n").rsplit(",", 1)[0] for line in f]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--repeat", type=int, default=1, help="repeat each executor, keep the fastest")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="afsmc-bench-sweep-")
    spec = os.path.join(tmp, "bench.toml")
    with open(spec, "w", encoding="utf-8") as f:
        f.write(SPEC.format(ssp=os.path.join(REPO, "build", "AfsmcLoop.ssp"), runs=a.runs))
    cases = [
        ("afsmc sweep -j 1", lambda o: [EXE, "sweep", spec, "-o", o, "-j", "1", "-q", "--no-plots"]),
        ("afsmc sweep -j 2", lambda o: [EXE, "sweep", spec, "-o", o, "-j", "2", "-q", "--no-plots"]),
        ("python -m afsmc.sweep --local 2",
         lambda o: [sys.executable, "-m", "afsmc.sweep", spec, "-o", o, "--local", "2", "-q", "--no-plots"]),
    ]
    load0 = os.getloadavg()
    results = []
    for name, cmd in cases:
        best = None
        for k in range(a.repeat):
            out = os.path.join(tmp, f"{len(results)}-{k}")
            t, wall, cpu = run(cmd(out))
            if best is None or t < best[0]:
                best = (t, wall, cpu, out)
        results.append((name, *best))
    load1 = os.getloadavg()
    tables = [without_wall(os.path.join(o, "runs.csv")) for *_, o in results]
    same = all(t == tables[0] for t in tables)
    n = a.runs
    t1, t2 = results[0][1], results[1][1]
    print(f"{n} runs of the 10 s voltage loop; load average {load0[0]:.2f} before, {load1[0]:.2f} after; "
          f"{os.cpu_count()} cores\n")
    print("| executor | runs (s) | runs/s | x -j 1 | whole command (s) | time per run vs -j 2 | CPU per run (ms, whole command) |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for name, t, wall, cpu, _ in results:
        over = "" if name.endswith("-j 1") or name.endswith("-j 2") else f"{(t / t2 - 1) * 100:+.1f} % ({(t - t2) / n * 1e3:+.2f} ms)"
        print(f"| {name} | {t:.2f} | {n / t:.1f} | {t1 / t:.2f} | {wall:.2f} | {over} | {cpu / n * 1e3:.1f} |")
    print(f"\nruns.csv identical but for wall_s: {'yes' if same else 'NO'}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())

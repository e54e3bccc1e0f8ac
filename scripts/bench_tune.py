"""Throughput of gain tuning: evaluations per second of one tuning spec for
`afsmc tune -j 1`, `-j 2` and Dask on a LocalCluster of 2 single-threaded
worker processes (`python -m afsmc.tune --local 2`).

    .venv/bin/python scripts/bench_tune.py [SPEC] [--budget N] [--repeat 1]

SPEC defaults to examples/studies/tuning/afsmc.toml (the paper's law, nine
gains, 8 training runs per evaluation, 16 held-out runs). `--budget N`
runs a copy of the spec with `budget = N` loop runs instead of its own
(the copy, in a temporary folder, has its relative paths made absolute).

Needs target/release/afsmc, the spec's system in build/ and the `afsmc`
Python package in the interpreter running this (scripts/setup-test.sh
installs it into .venv). Prints a markdown table: for each executor the
time of the search and the held-out runs as the command reports it (from
the first run started to the last outcome told; Dask's upload of the
files included, the LocalCluster's start-up not), evaluations/s and loop
runs/s, the scaling against -j 1, the whole command's wall time (process
start, LocalCluster start-up, writing the files), and the CPU time (user +
system) of the whole command's process tree per loop run, which a loaded
machine inflates less than the wall time; and checks that the three
history.csv are identical but for wall_s, and best.toml and heldout.md
identical. The load average is printed with it: the figures are only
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
DEFAULT = os.path.join(REPO, "examples", "studies", "tuning", "afsmc.toml")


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
    m = re.search(r"(\d+) evaluations, (\d+) loop runs on .* in ([0-9.]+) s", p.stdout)
    return int(m.group(1)), int(m.group(2)), float(m.group(3)), wall, cpu


def with_budget(spec, budget, tmp):
    """A copy of ``spec`` with ``budget`` loop runs, its paths absolute."""
    base = os.path.dirname(os.path.abspath(spec))
    out, seen = [], False
    with open(spec, encoding="utf-8") as f:
        for line in f:
            if re.match(r"\s*\[", line):
                seen = True  # past the top-level keys, where the paths are
            m = re.match(r'(\s*(system|plant|controller|include)\s*=\s*)"([^"]*)"(.*)', line)
            if m and not seen:
                line = f'{m.group(1)}"{os.path.join(base, m.group(3))}"{m.group(4)}\n'
            elif re.match(r"\s*budget\s*=", line) and not seen:
                line = f"budget = {budget}\n"
            out.append(line)
    path = os.path.join(tmp, os.path.basename(spec))
    with open(path, "w", encoding="utf-8") as f:
        f.writelines(out)
    return path


def without_wall(path):
    with open(path, encoding="utf-8") as f:
        return [line.rstrip("\n").rsplit(",", 1)[0] for line in f]


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("spec", nargs="?", default=DEFAULT, help="a tuning spec (default: %(default)s)")
    ap.add_argument("--budget", type=int, help="loop runs of the search instead of the spec's")
    ap.add_argument("--repeat", type=int, default=1, help="repeat each executor, keep the fastest")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="afsmc-bench-tune-")
    spec = with_budget(a.spec, a.budget, tmp) if a.budget else a.spec
    import afsmc

    tuner = afsmc.Tuner(spec)  # a bad spec stops here, before any timing
    cases = [
        ("afsmc tune -j 1", lambda o: [EXE, "tune", spec, "-o", o, "-j", "1", "-q", "--no-plots"]),
        ("afsmc tune -j 2", lambda o: [EXE, "tune", spec, "-o", o, "-j", "2", "-q", "--no-plots"]),
        ("python -m afsmc.tune --local 2",
         lambda o: [sys.executable, "-m", "afsmc.tune", spec, "-o", o, "--local", "2", "-q", "--no-plots"]),
    ]
    load0 = os.getloadavg()
    results = []
    for name, cmd in cases:
        best = None
        for k in range(a.repeat):
            out = os.path.join(tmp, f"{len(results)}-{k}")
            n, runs, t, wall, cpu = run(cmd(out))
            if best is None or t < best[2]:
                best = (n, runs, t, wall, cpu, out)
        results.append((name, *best))
    load1 = os.getloadavg()
    outs = [r[-1] for r in results]
    same = (all(without_wall(os.path.join(o, "history.csv")) == without_wall(os.path.join(outs[0], "history.csv"))
                for o in outs)
            and all(read(os.path.join(o, f)) == read(os.path.join(outs[0], f))
                    for o in outs for f in ("best.toml", "heldout.md")))
    n, runs = results[0][1], results[0][2]
    t1 = results[0][3]
    shown = os.path.relpath(a.spec, REPO)
    print(f"{shown}{f' with budget = {a.budget}' if a.budget else ''}: {n} evaluations of "
          f"{tuner.n_training} training runs ({len(tuner.keys)} gains), then {tuner.n_heldout} held-out runs "
          f"twice: {runs} loop runs; load average {load0[0]:.2f} before, {load1[0]:.2f} after; "
          f"{os.cpu_count()} cores\n")
    print(f"    {os.path.relpath(sys.executable, REPO)} scripts/bench_tune.py "
          f"{shown}{f' --budget {a.budget}' if a.budget else ''}\n")
    print("| executor | search + held-out (s) | evaluations/s | loop runs/s | x -j 1 | whole command (s) | CPU per loop run (ms, whole command) |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for name, n, runs, t, wall, cpu, _ in results:
        print(f"| {name} | {t:.2f} | {n / t:.2f} | {runs / t:.1f} | {t1 / t:.2f} | {wall:.2f} | {cpu / runs * 1e3:.1f} |")
    print(f"\nhistory.csv identical but for wall_s, best.toml and heldout.md identical: {'yes' if same else 'NO'}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())

"""Which drawn parameters drive a study's errors: the Spearman rank
correlation of every varied column of a runs.csv (`afsmc sweep`) with
e_max_x, e_max_y, e_max_z, per value of the first column (the grid's first
key), the three strongest printed with the worst run.

    .venv/bin/python scripts/study_ranks.py out/robustness_voltage/runs.csv
"""
import csv
import sys

import numpy as np


def ranks(a):
    return np.argsort(np.argsort(a))


def main(path):
    rows = list(csv.reader(open(path, encoding="utf-8")))
    head = rows[0]
    data = [r for r in rows[1:] if r[head.index("status")] == "ok"]
    varied = head[1:head.index("status")]
    group = varied[0]
    for g in sorted({r[1] for r in data}, key=float):
        sub = [r for r in data if r[1] == g]
        for metric in ("e_max_x", "e_max_y", "e_max_z"):
            y = np.array([float(r[head.index(metric)]) for r in sub])
            cors = []
            for k in varied[1:]:
                x = np.array([float(r[head.index(k)]) for r in sub])
                cors.append((np.corrcoef(ranks(x), ranks(y))[0, 1], k))
            cors.sort(key=lambda t: -abs(t[0]))
            worst = max(sub, key=lambda r: float(r[head.index(metric)]))
            top = ", ".join(f"{k} {c:+.2f}" for c, k in cors[:3])
            print(f"{group} = {g}, {metric}: {top}; worst run {worst[0]} "
                  f"({float(worst[head.index(metric)]) * 1e3:.2f} mm)")


if __name__ == "__main__":
    main(sys.argv[1])

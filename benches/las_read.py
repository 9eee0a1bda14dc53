"""LAS and LAZ reading: islets' reader (`read_ms` of `triangulate --stats`) against
`laspy.read` on the same file, in the same run.

From the repository root, with the readers' venv (made by `bash cli/tests/readers/run.sh`)
and the release binary (`cargo build --release -p islets-cli`):

    cli/tests/readers/.venv/bin/python benches/las_read.py [N]

writes N points (default 1e7) as LAS and LAZ (point format 1, LAS 1.2) into a temporary
directory, then prints for each file islets' `read_ms` and `total_ms` (the
triangulation's phases, reading excluded), laspy.read's time and the ratio of the two
reading times (the best of three runs of each); then the two as whole commands, `islets
info FILE` against a Python process reading FILE with laspy, taken in turn, with the
median of the pairwise ratios. Nothing is written to the repository.
"""

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import laspy
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
BIN = os.environ.get("ISLETS_BIN", str(ROOT / "target" / "release" / "islets"))
RUNS = 3


def write(path, n):
    rng = np.random.default_rng(1)
    header = laspy.LasHeader(point_format=1, version="1.2")
    header.scales = np.array([0.01, 0.01, 0.01])
    header.offsets = np.array([500000.0, 6000000.0, 0.0])
    las = laspy.LasData(header)
    side = 10_000.0
    las.x = rng.uniform(500000, 500000 + side, n)
    las.y = rng.uniform(6000000, 6000000 + side, n)
    las.z = rng.uniform(0, 100, n)
    las.classification = rng.choice([1, 2, 9], n)
    las.write(str(path))


def islets_times(path):
    """The best read_ms of RUNS runs, with that run's total_ms."""
    best = None
    for _ in range(RUNS):
        p = subprocess.run([BIN, "triangulate", str(path), "--stats", "--quiet"],
                           capture_output=True, text=True, check=True)
        s = json.loads(p.stderr.strip().splitlines()[-1])
        if best is None or s["read_ms"] < best[0]:
            best = (s["read_ms"], s["total_ms"], s["points"])
    return best


def laspy_ms(path):
    best = None
    for _ in range(RUNS):
        t0 = time.perf_counter()
        las = laspy.read(str(path))
        # The scaled coordinates, as islets makes them.
        _ = (np.asarray(las.x), np.asarray(las.y), np.asarray(las.z))
        ms = (time.perf_counter() - t0) * 1e3
        best = ms if best is None else min(best, ms)
        del las
    return best


def whole_commands(path):
    """Medians of RUNS paired runs of two whole commands, taken in turn: `islets info
    FILE` (read, nothing else) and a Python process that imports laspy and reads FILE
    (its start-up and import included: what a user running it pays). Returns the two
    medians in ms and the median of the pairwise ratios."""
    a_cmd = [BIN, "info", str(path)]
    b_cmd = [sys.executable, "-c", "import sys, laspy; laspy.read(sys.argv[1])", str(path)]
    a, b = [], []
    for _ in range(RUNS + 1):
        for cmd, out in [(a_cmd, a), (b_cmd, b)]:
            t0 = time.perf_counter()
            subprocess.run(cmd, capture_output=True, check=True)
            out.append((time.perf_counter() - t0) * 1e3)
    # The first pair warms the page cache.
    a, b = a[1:], b[1:]
    ratios = sorted(x / y for x, y in zip(a, b))
    return sorted(a)[len(a) // 2], sorted(b)[len(b) // 2], ratios[len(ratios) // 2]


def main():
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 10_000_000
    with tempfile.TemporaryDirectory() as tmp:
        for ext in ["las", "laz"]:
            path = Path(tmp) / f"bench.{ext}"
            t0 = time.perf_counter()
            write(path, n)
            made = time.perf_counter() - t0
            size = path.stat().st_size / 1e6
            read_ms, total_ms, points = islets_times(path)
            lp = laspy_ms(path)
            print(f"{ext}: {points} points, {size:.0f} MB (written by laspy in {made:.1f} s)")
            print(f"  islets read_ms {read_ms:.0f}  total_ms {total_ms:.0f}")
            print(f"  laspy.read     {lp:.0f} ms")
            print(f"  ratio islets/laspy (reading) {read_ms / lp:.2f}")
            a, b, r = whole_commands(path)
            print(f"  whole commands: islets info {a:.0f} ms, python + laspy.read {b:.0f} ms,"
                  f" ratio {r:.2f} (median of {RUNS} pairs)")
            path.unlink()


if __name__ == "__main__":
    main()

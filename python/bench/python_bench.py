"""Benchmark of the Python binding (not a test: nothing here is asserted).

1. 1e6 points from numpy: the wall time of ``islets.triangulate(points)`` as Python sees
   it (argument checks, the core, the numpy arrays) against the command line's
   ``--stats`` ``total_ms`` on the same points (the core call only, file reading
   excluded). The goal is a ratio within 1.3.
2. Threads: two threads triangulating 1e6 points each at once, against one alone (the GIL
   is released, so on two cores the pair should take about the time of one).

Run from the repository root, with the package installed (``bash python/ci.sh`` does it):

    python/.venv/bin/python python/bench/python_bench.py [--n 1000000] [--reps 5]

It builds the CLI with ``cargo build --release -p islets-cli`` unless ``--cli PATH`` is given.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

import islets

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli_binary(path: str | None) -> pathlib.Path:
    if path:
        return pathlib.Path(path)
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "-p", "islets-cli"], cwd=ROOT, check=True
    )
    return ROOT / "target" / "release" / "islets"


def cli_total_ms(cli: pathlib.Path, xyz: pathlib.Path) -> tuple[float, dict]:
    r = subprocess.run(
        [str(cli), "triangulate", str(xyz), "--stats", "--quiet"],
        capture_output=True,
        text=True,
        check=True,
    )
    stats = json.loads(r.stderr.strip().splitlines()[-1])
    return float(stats["total_ms"]), stats


def python_ms(points: np.ndarray) -> tuple[float, islets.Mesh]:
    t0 = time.perf_counter()
    mesh = islets.triangulate(points)
    return (time.perf_counter() - t0) * 1e3, mesh


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--cli", help="path of the islets binary (default: build it)")
    a = ap.parse_args()

    rng = np.random.default_rng(a.seed)
    points = rng.uniform(0.0, 1000.0, size=(a.n, 2))
    cli = cli_binary(a.cli)
    print(f"islets {islets.__version__}, Python {sys.version.split()[0]}, numpy {np.__version__}, "
          f"{os.cpu_count()} cpus, n = {a.n}, reps = {a.reps} (medians)")

    with tempfile.TemporaryDirectory() as tmp:
        xyz = pathlib.Path(tmp) / "points.xyz"
        # %.17g: the CLI parses back exactly the same doubles.
        np.savetxt(xyz, points, fmt="%.17g")
        cli_runs = [cli_total_ms(cli, xyz) for _ in range(a.reps)]
    cli_ms = statistics.median(t for t, _ in cli_runs)
    cli_tris = cli_runs[0][1]["triangles"]

    python_ms(points)  # warm up (page faults of the first big allocations)
    runs = [python_ms(points) for _ in range(a.reps)]
    py_ms = statistics.median(t for t, _ in runs)
    core_ms = statistics.median(m.summary["total_ms"] for _, m in runs)
    mesh = runs[0][1]
    assert mesh.summary["triangles"] == cli_tris, (mesh.summary["triangles"], cli_tris)
    print(f"\n1. {a.n} points from numpy, same points as the CLI ({cli_tris} triangles)")
    print(f"   CLI --stats total_ms           {cli_ms:9.1f} ms")
    print(f"   islets.triangulate (wall)      {py_ms:9.1f} ms   ratio {py_ms / cli_ms:.3f} (goal <= 1.3)")
    print(f"   its summary['total_ms'] (core) {core_ms:9.1f} ms")

    other = rng.uniform(0.0, 1000.0, size=(a.n, 2))
    one, two = [], []
    for _ in range(a.reps):
        one.append(python_ms(points)[0])
        times = [0.0, 0.0]

        def work(i: int, p: np.ndarray) -> None:
            times[i] = python_ms(p)[0]

        threads = [threading.Thread(target=work, args=(i, p)) for i, p in enumerate((points, other))]
        t0 = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        two.append((time.perf_counter() - t0) * 1e3)
    one_ms, two_ms = statistics.median(one), statistics.median(two)
    print(f"\n2. threads, {a.n} points each")
    print(f"   one triangulation alone        {one_ms:9.1f} ms")
    print(f"   two at once in two threads     {two_ms:9.1f} ms   ratio {two_ms / one_ms:.3f} "
          f"(1.0 = fully parallel, 2.0 = serial)")


if __name__ == "__main__":
    main()

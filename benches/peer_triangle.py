"""Triangle peer: Shewchuk's Triangle through PyPI `triangle`, switches `pQ`.

Reads an ISLB0001 or ISLB0002 file (see src/format.rs), builds the numpy arrays before
timing, then times `triangle.triangulate(...)` REPS times: the constrained Delaunay
triangulation of the points, ring segments and breakline segments (with -p Triangle
inserts a vertex where segments cross), and hole eating from the hull and from each hole
seed.
The timed call includes the package's copies between numpy and Triangle's C arrays.
Prints one JSON object.   usage: peer_triangle.py INPUT REPS
"""
import json
import sys
import time

import numpy as np
import triangle


def status_kb(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key):
                return int(line[len(key):].split()[0])
    return 0


def load(path):
    raw = open(path, "rb").read()
    if raw[:8] not in (b"ISLB0001", b"ISLB0002"):
        raise SystemExit("error: not an ISLB0001 or ISLB0002 file")
    breaklines = raw[:8] == b"ISLB0002"
    np_, nr, ni, ns = np.frombuffer(raw, "<u8", 4, 8).astype(np.int64)
    nb, nbi = np.frombuffer(raw, "<u8", 2, 40).astype(np.int64) if breaklines else (0, 0)
    o = 56 if breaklines else 40
    pts = np.frombuffer(raw, "<f8", 2 * np_, o).reshape(-1, 2).copy()
    o += 16 * np_
    starts = np.frombuffer(raw, "<u4", nr + 1, o).astype(np.int64)
    o += 4 * (nr + 1)
    idx = np.frombuffer(raw, "<u4", ni, o).astype(np.int32)
    o += 4 * ni + 4 * nr  # skip ring depths
    seeds = np.frombuffer(raw, "<f8", 2 * ns, o).reshape(-1, 2).copy()
    o += 16 * ns
    # Segment i joins ring vertex i to the next one of the same ring (closing each ring).
    nxt = np.arange(1, ni + 1, dtype=np.int64)
    if nr:
        nxt[starts[1:] - 1] = starts[:-1]
    segs = np.stack([idx, idx[nxt[:ni]] if ni else idx], axis=1).astype(np.int32)
    if nb:
        # Breakline vertex i joins the next one, except at the last vertex of each.
        bstarts = np.frombuffer(raw, "<u4", nb + 1, o).astype(np.int64)
        bidx = np.frombuffer(raw, "<u4", nbi, o + 4 * (nb + 1)).astype(np.int32)
        keep = np.ones(nbi, dtype=bool)
        keep[bstarts[1:] - 1] = False
        first = np.nonzero(keep)[0]
        segs = np.concatenate([segs, np.stack([bidx[first], bidx[first + 1]], axis=1).astype(np.int32)])
    return pts, segs, seeds


def main():
    path, reps = sys.argv[1], max(1, int(sys.argv[2]))
    pts, segs, seeds = load(path)
    data = {"vertices": pts}
    switches = "Q"
    if len(segs):
        data["segments"] = segs
        switches = "pQ"
        if len(seeds):
            data["holes"] = seeds
    rss_base = status_kb("VmRSS:")
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        out = triangle.triangulate(data, switches)
        times.append((time.perf_counter() - t0) * 1e3)
        tris = len(out["triangles"])
        vout = len(out["vertices"])
        del out
    print(json.dumps({
        "peer": "triangle", "input": path, "points": int(len(pts)), "segments": int(len(segs)),
        "times_ms": times, "triangles": tris, "vertices_out": vout,
        "rss_base_kb": rss_base, "rss_peak_kb": status_kb("VmHWM:"), "switches": switches,
    }))


if __name__ == "__main__":
    main()

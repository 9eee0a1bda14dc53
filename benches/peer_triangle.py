"""Triangle peer: Shewchuk's Triangle through PyPI `triangle`, switches `pQ`.

Reads an ISLB0001 or ISLB0002 file (see src/format.rs), builds the numpy arrays before
timing, then times `triangle.triangulate(...)` REPS times: the constrained Delaunay
triangulation of the points, ring segments and breakline segments (with -p Triangle
inserts a vertex where segments cross), and hole eating from the hull and from each hole
seed.
The timed call includes the package's copies between numpy and Triangle's C arrays.
Prints one JSON object.   usage: peer_triangle.py INPUT REPS

The refinement rows (issue #13): `peer_triangle.py INPUT REPS q30` adds Triangle's `-q30`
(switches `pq30Q`) and the quality measures of its last mesh (`quality` below, outside the
timing); `peer_triangle.py measure MESH` prints the same measures for islets' mesh, written
by `islets-bench run islets_refine INPUT REPS MESH`, so both are measured by one function.
"""
import json
import math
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


def quality(pts, tris, bound=30.0):
    """Measures of a mesh from its output coordinates, the same for every peer: each
    triangle's smallest angle (atan2 of |cross| and dot at each corner, in degrees), how
    many are below `bound` and below `bound` - 0.01 (to tell rounding at the bound from a
    real miss), the smallest, the domain area (math.fsum of the triangles' signed areas)
    and the triangles with a signed area <= 0 (should be none)."""
    tris = np.asarray(tris, dtype=np.int64)
    if len(tris) == 0:
        return {"below": 0, "below_tol": 0, "min_angle": None, "area": 0.0, "nonpositive": 0}
    a, b, c = (np.asarray(pts, dtype=np.float64)[tris[:, k]] for k in range(3))

    def corner(p, q, r):
        u, v = q - p, r - p
        cross = np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
        return np.degrees(np.arctan2(cross, (u * v).sum(axis=1)))

    m = np.minimum(np.minimum(corner(a, b, c), corner(b, c, a)), corner(c, a, b))
    u, v = b - a, c - a
    area2 = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    return {
        "below": int((m < bound).sum()),
        "below_tol": int((m < bound - 0.01).sum()),
        "min_angle": float(m.min()),
        "area": math.fsum(area2.tolist()) / 2.0,
        "nonpositive": int((area2 <= 0).sum()),
    }


def measure(path):
    """Reads an ISLM0001 mesh (see islets-bench's save_mesh) and prints its quality."""
    raw = open(path, "rb").read()
    if raw[:8] != b"ISLM0001":
        raise SystemExit("error: not an ISLM0001 file")
    nv, nt = np.frombuffer(raw, "<u8", 2, 8).astype(np.int64)
    pts = np.frombuffer(raw, "<f8", 2 * nv, 24).reshape(-1, 2)
    tris = np.frombuffer(raw, "<u4", 3 * nt, 24 + 16 * nv).reshape(-1, 3)
    print(json.dumps({"mesh": path, "vertices": int(nv), "triangles": int(nt), **quality(pts, tris)}))


def main():
    if sys.argv[1] == "measure":
        return measure(sys.argv[2])
    path, reps = sys.argv[1], max(1, int(sys.argv[2]))
    q = sys.argv[3] if len(sys.argv) > 3 else ""
    if q and not (q.startswith("q") and q[1:].replace(".", "", 1).isdigit()):
        raise SystemExit(f"error: bad quality switch {q}")
    pts, segs, seeds = load(path)
    data = {"vertices": pts}
    switches = "Q"
    if len(segs):
        data["segments"] = segs
        switches = "p" + q + "Q"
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
        last = out if q else None
        del out
    res = {
        "peer": "triangle", "input": path, "points": int(len(pts)), "segments": int(len(segs)),
        "times_ms": times, "triangles": tris, "vertices_out": vout,
        "rss_base_kb": rss_base, "rss_peak_kb": status_kb("VmHWM:"), "switches": switches,
    }
    if q:
        res["steiner"] = vout - int(len(pts))
        res.update(quality(last["vertices"], last["triangles"], float(q[1:])))
    print(json.dumps(res))


if __name__ == "__main__":
    main()

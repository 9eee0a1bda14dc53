"""artem-ogre/CDT's refinement peer, through PyPI `pythoncdt` (its Python binding).

Reads an ISLB0001 file (see src/format.rs) with `peer_triangle.load` before timing, then
times REPS times, as PythonCDT's README's refined triangulation: a `Triangulation`
(`VertexInsertionOrder.AUTO`: CDT's own spatial order; `IntersectingConstraintEdges.DONT_CHECK`:
the refinement inputs' rings never cross; no minimum distance to a constraint edge),
`insert_vertices`, `insert_edges` (every ring segment), `collect_outer_triangles_and_holes`
(the triangles outside the outer rings and inside holes, by nesting parity: CDT takes no
hole seeds), `refine_triangles` with `RefinementCriterion.SMALLEST_ANGLE` at the bound and
that set (so the removed triangles are not refined), and `finalize_triangulation`.
Reading the mesh back (`vertices_array`, `triangles_array`) is outside the timing.
Prints one JSON object with the quality measures of its last mesh (`quality` in
peer_triangle.py, the function that measures every refinement peer's mesh).

    usage: peer_cdt_refine.py INPUT REPS q30
"""
import json
import sys
import time

import numpy as np
import pythoncdt as cdt

from peer_triangle import load, quality, status_kb

# No bound on the points added (the other peers have none either).
MAX_STEINER = 1 << 30


def refine(pts, edges, bound):
    """One timed run: the triangulation, its refinement and the removal of the triangles
    outside the domain. Returns the finalized triangulation and the unrefined counts."""
    t = cdt.Triangulation(cdt.VertexInsertionOrder.AUTO, cdt.IntersectingConstraintEdges.DONT_CHECK, 0.0)
    t.insert_vertices(pts)
    t.insert_edges(edges)
    erase = t.collect_outer_triangles_and_holes()
    unrefined = t.refine_triangles(MAX_STEINER, cdt.RefinementCriterion.SMALLEST_ANGLE, cdt.deg_to_rad(bound),
                                   erase)
    t.finalize_triangulation(erase)
    return t, unrefined


def main():
    if len(sys.argv) != 4 or not sys.argv[3].startswith("q"):
        raise SystemExit("usage: peer_cdt_refine.py INPUT REPS q30")
    path, reps, bound = sys.argv[1], max(1, int(sys.argv[2])), float(sys.argv[3][1:])
    pts, segs, _seeds = load(path)
    edges = np.ascontiguousarray(segs, dtype=np.uintc)
    rss_base = status_kb("VmRSS:")
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        tri, unrefined = refine(pts, edges, bound)
        times.append((time.perf_counter() - t0) * 1e3)
        last = tri
        del tri
    vv, tt = last.vertices_array(), last.triangles_array()
    xy = np.stack([vv["x"], vv["y"]], axis=1)
    res = {
        "peer": "cdt_refine", "input": path, "points": int(len(pts)), "segments": int(len(segs)),
        "times_ms": times, "triangles": int(len(tt)), "vertices_out": int(len(vv)),
        "steiner": int(len(vv) - len(pts)), "rss_base_kb": rss_base, "rss_peak_kb": status_kb("VmHWM:"),
        "unrefined": {k: int(getattr(unrefined, k)) for k in (
            "short_edge_triangles", "circumcenter_outside", "circumcenter_on_vertex", "sharp_fixed_corner",
            "short_edges", "split_vertex_invalid")},
    }
    res.update(quality(xy, tt["vertices"], bound))
    print(json.dumps(res))


if __name__ == "__main__":
    main()

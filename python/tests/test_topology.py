"""Topology (issue #10): fill rules, crossings resolved or refused, and the points the
core adds where constraints cross (Mesh.steiner, Mesh.points, Mesh.z)."""

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Polygon

import islets
from islets import IsletsError

# A 10 x 10 square with z 1, and two breaklines crossing at (5, 5): the first rises from
# 0 to 6 (3 at the crossing), the second is level at 10 (a bridge over it).
CROSS = np.array(
    [
        [0, 0, 1], [10, 0, 1], [10, 10, 1], [0, 10, 1],
        [2, 2, 0], [8, 8, 6], [2, 8, 10], [8, 2, 10],
    ],
    dtype=np.float64,
)
SQUARE = [[0, 1, 2, 3]]
LINES = [[4, 5], [6, 7]]


def area(mesh):
    p = mesh.points[mesh.triangles.astype(np.int64)]
    a, b, c = p[:, 0], p[:, 1], p[:, 2]
    return float((0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))).sum())


def centroids(mesh):
    return mesh.points[mesh.triangles.astype(np.int64)].mean(axis=1)


def test_options_and_an_input_without_crossings():
    assert islets.FILLS == ("even-odd", "winding")
    assert islets.CROSSINGS == ("resolve", "refuse")
    pts = np.ascontiguousarray(CROSS[:4, :2])
    for fill in islets.FILLS:
        for crossings in islets.CROSSINGS:
            mesh = islets.triangulate(pts, rings=SQUARE, fill=fill, crossings=crossings)
            assert len(mesh) == 2
            # No added point: the points are the input array itself, and steiner is empty.
            assert mesh.points is pts
            assert len(mesh.steiner) == 0 and mesh.steiner.points.shape == (0, 2)
            assert mesh.steiner.segments.shape == (0, 2) and mesh.steiner.sources == []
            s = mesh.summary
            assert (s["steiner"], s["crossings"], s["overlaps"], s["z_conflicts"]) == (0, 0, 0, 0)


def test_crossing_breaklines_add_one_point():
    mesh = islets.triangulate(CROSS, rings=SQUARE, breaklines=LINES)
    n = len(CROSS)
    st = mesh.steiner
    assert len(st) == 1 and repr(st) == "<islets.Steiner: 1 added points>"
    np.testing.assert_array_equal(st.points, [[5.0, 5.0]])
    # The rising breakline was embedded first: its height wins, the bridge conflicts.
    assert st.z[0] == pytest.approx(3.0, abs=1e-12)
    # Global segment ids: 4 ring entries, then breakline 0 edge 0 at entry 4 + 0 and
    # breakline 1 edge 0 at entry 4 + 2.
    np.testing.assert_array_equal(st.segments, [[4, 6]])
    assert st.sources == [(("breakline", 0, 0), ("breakline", 1, 0))]
    s = mesh.summary
    assert (s["steiner"], s["crossings"], s["overlaps"], s["z_conflicts"]) == (1, 1, 0, 1)
    # The added point is vertex n, after the input's, in points and z.
    assert mesh.points.shape == (n + 1, 2) and mesh.z.shape == (n + 1,)
    np.testing.assert_array_equal(mesh.points[:n], CROSS[:, :2])
    np.testing.assert_array_equal(mesh.points[n], [5.0, 5.0])
    assert mesh.z[n] == st.z[0]
    assert (mesh.triangles == n).any()
    assert area(mesh) == pytest.approx(100.0)
    # Interpolation and the shapely output go through it.
    assert mesh.interpolate(5.0, 5.0) == pytest.approx(3.0)
    assert len(mesh.to_shapely()) == len(mesh)
    # Without z the added point has none either.
    flat = islets.triangulate(CROSS[:, :2], rings=SQUARE, breaklines=LINES)
    assert flat.z is None and np.isnan(flat.steiner.z).all()
    assert flat.summary["z_conflicts"] == 0


def test_crossings_refused_are_the_named_error():
    with pytest.raises(IsletsError, match="breakline 1 edge 0 crosses breakline 0 edge 0") as info:
        islets.triangulate(CROSS, rings=SQUARE, breaklines=LINES, crossings="refuse")
    e = info.value
    assert e.status == "ISLETS_CONSTRAINTS_CROSS"
    assert e.detail == {"first": {"breakline": 1, "edge": 0}, "second": {"breakline": 0, "edge": 0}}


def test_overlapping_squares_by_fill_rule_and_orientation():
    pts = [[0, 0], [4, 0], [4, 4], [0, 4], [2, 2], [6, 2], [6, 6], [2, 6]]
    ccw = [[0, 1, 2, 3], [4, 5, 6, 7]]
    # Even-odd: the overlap (inside both) is a hole; orientation does not matter.
    for rings in (ccw, [ccw[0], ccw[1][::-1]]):
        even = islets.triangulate(pts, rings=rings)
        assert area(even) == pytest.approx(24.0)
        assert len(even.steiner) == 2
        assert sorted(map(tuple, even.steiner.points.tolist())) == [(2.0, 4.0), (4.0, 2.0)]
    # Winding, both counter-clockwise: the union.
    union = islets.triangulate(pts, rings=ccw, fill="winding")
    assert area(union) == pytest.approx(28.0)
    kept = islets.triangulate(pts, rings=ccw, fill="winding", keep_islets=True)
    assert (kept.regions == 0).all()
    # Winding, the second clockwise (a hole as given): the first square less the second.
    diff = islets.triangulate(pts, rings=[ccw[0], ccw[1][::-1]], fill="winding")
    assert area(diff) == pytest.approx(12.0)
    c = centroids(diff)
    assert not ((c[:, 0] > 2) & (c[:, 1] > 2)).any()


def test_from_shapely_orients_rings_by_role():
    a = Polygon([(0, 0), (4, 0), (4, 4), (0, 4)])
    b_cw = Polygon([(2, 2), (2, 6), (6, 6), (6, 2)])  # clockwise, as a careless file has it
    assert not b_cw.exterior.is_ccw
    union = islets.from_shapely([a, b_cw], fill="winding")
    assert area(union) == pytest.approx(shapely.union(a, b_cw).area)
    even = islets.from_shapely([a, b_cw])
    assert area(even) == pytest.approx(shapely.symmetric_difference(a, b_cw).area)
    # A lake as a polygon of its own inside the shore: land under winding (the union),
    # a hole under even-odd; as the shore's interior (given counter-clockwise here), a
    # hole under both.
    lake = Polygon([(1, 1), (3, 1), (3, 3), (1, 3)])
    assert area(islets.from_shapely([a, lake], fill="winding")) == pytest.approx(16.0)
    assert area(islets.from_shapely([a, lake])) == pytest.approx(12.0)
    holed = Polygon(a.exterior.coords, holes=[list(lake.exterior.coords)])
    for fill in islets.FILLS:
        assert area(islets.from_shapely(holed, fill=fill)) == pytest.approx(12.0), fill


def test_a_lake_sharing_an_edge_with_the_shore():
    shore = [(0, 0), (4, 0), (4, 4), (0, 4)]
    lake = [(0, 1), (1, 1), (1, 3), (0, 3)]  # along the shore's left edge
    holed = Polygon(shore, holes=[lake])
    for fill in islets.FILLS:
        mesh = islets.from_shapely(holed, fill=fill)
        assert area(mesh) == pytest.approx(14.0), fill
        assert mesh.summary["overlaps"] >= 1 and len(mesh.steiner) == 0
    with pytest.raises(IsletsError) as info:
        islets.from_shapely(holed, crossings="refuse")
    assert info.value.status == "ISLETS_CONSTRAINTS_OVERLAP"
    # Two parcels sharing an edge merge under winding.
    right = Polygon([(4, 0), (8, 0), (8, 4), (4, 4)])
    merged = islets.from_shapely([Polygon(shore), right], fill="winding")
    assert area(merged) == pytest.approx(32.0)


def test_steiner_sources_name_rings_and_breaklines():
    square = Polygon([(0, 0), (10, 0), (10, 10), (0, 10)])
    road = LineString([(-5, 5), (15, 5)])  # crosses the square's left and right edges
    mesh = islets.from_shapely([square, road], domain="convex-hull", keep_islets=True)
    st = mesh.steiner
    assert len(st) == 2
    np.testing.assert_array_equal(np.sort(st.points[:, 0]), [0.0, 10.0])
    assert (st.points[:, 1] == 5.0).all()
    for (first, second), seg in zip(st.sources, st.segments.tolist()):
        # Rings are embedded before breaklines.
        assert first[0] == "ring" and first[1] == 0 and second == ("breakline", 0, 0)
        # The ring's 5 entries (from_shapely keeps the closing point), then the road's.
        assert seg[0] == first[2] and seg[1] == 5

"""islets.triangulate on numpy input: the mesh, z, regions, summary, tools."""

import pathlib
import re

import numpy as np
import pytest

import islets

SQUARE_WITH_LAKE = np.array(
    [[0, 0], [4, 0], [4, 4], [0, 4], [1, 1], [3, 1], [3, 3], [1, 3]], dtype=np.float64
)
RINGS = [[0, 1, 2, 3], [4, 5, 6, 7]]
ROOT = pathlib.Path(__file__).resolve().parents[2]


def tri_area(points, triangles):
    a, b, c = (points[triangles[:, i]] for i in range(3))
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def test_square_with_lake():
    mesh = islets.triangulate(SQUARE_WITH_LAKE, rings=RINGS)
    assert mesh.triangles.dtype == np.uint32 and mesh.triangles.shape == (8, 3)
    assert mesh.points.dtype == np.float64 and mesh.points.shape == (8, 2)
    assert mesh.z is None
    areas = tri_area(mesh.points, mesh.triangles.astype(np.int64))
    assert (areas > 0).all()  # counter-clockwise
    assert areas.sum() == pytest.approx(16 - 4, abs=1e-12)
    assert (mesh.regions == 0).all() and (mesh.depths == 0).all()
    s = mesh.summary
    assert s["removed"] == 2 and s["islet_triangles"] == 2 and s["rings"] == 2
    assert s["triangles"] == 8 and s["points"] == 8 and s["islet_triangles_removed"] == 2
    assert 0 < s["min_angle_deg"] <= 60


def test_keep_islets_gives_region_ids():
    mesh = islets.triangulate(SQUARE_WITH_LAKE, rings=RINGS, keep_islets=True)
    assert mesh.triangles.shape == (10, 3)
    assert sorted(mesh.regions.tolist()).count(2) == 2  # the lake is ring 1
    assert set(mesh.depths[mesh.regions == 2].tolist()) == {1}
    assert mesh.summary["islet_triangles_removed"] == 0


def test_domains():
    hull = islets.triangulate(SQUARE_WITH_LAKE[4:], rings=[[0, 1, 2, 3]], domain="convex-hull")
    assert len(hull) == 0  # the only ring is an islet covering the whole hull
    seeds = islets.triangulate(SQUARE_WITH_LAKE, rings=RINGS, domain="hole-seeds", holes=[[2.0, 2.0]])
    # The outer ring is a plain constraint, the hull outside it is empty here.
    assert len(seeds) == 8


def test_points_are_not_copied():
    pts = np.ascontiguousarray(SQUARE_WITH_LAKE)
    mesh = islets.triangulate(pts, rings=RINGS)
    assert mesh.points is pts
    # Other layouts are converted (and the result is the same).
    other = islets.triangulate(np.asfortranarray(pts.astype(np.float32)), rings=RINGS)
    assert other.points is not pts
    np.testing.assert_array_equal(other.triangles, mesh.triangles)


def test_flat_rings_with_starts_equal_the_nested_form():
    a = islets.triangulate(SQUARE_WITH_LAKE, rings=RINGS)
    b = islets.triangulate(
        SQUARE_WITH_LAKE, rings=np.arange(8, dtype=np.uint32), ring_starts=np.array([0, 4, 8])
    )
    c = islets.triangulate(SQUARE_WITH_LAKE, rings=np.array(RINGS))
    np.testing.assert_array_equal(a.triangles, b.triangles)
    np.testing.assert_array_equal(a.triangles, c.triangles)


def test_z_is_carried(rng):
    xy = rng.uniform(0, 100, size=(500, 2))
    z = 3.0 * xy[:, 0] - 2.0 * xy[:, 1] + 7.0
    mesh = islets.triangulate(np.column_stack([xy, z]))
    np.testing.assert_array_equal(mesh.z, z)
    np.testing.assert_array_equal(mesh.points, xy)
    # A plane is reproduced exactly (to rounding) by linear interpolation.
    qx, qy = rng.uniform(10, 90, size=(2, 200))
    np.testing.assert_allclose(mesh.interpolate(qx, qy), 3.0 * qx - 2.0 * qy + 7.0, atol=1e-9)
    assert np.isnan(mesh.interpolate(-5.0, 50.0))
    polys = mesh.to_shapely()
    assert polys[0].has_z


def test_interpolate_is_nan_in_islets_and_outside():
    pts = np.column_stack([SQUARE_WITH_LAKE, [10, 10, 10, 10, 0, 0, 0, 0]])
    kept = islets.triangulate(pts, rings=RINGS, keep_islets=True)
    removed = islets.triangulate(pts, rings=RINGS)
    for mesh in (kept, removed):
        got = mesh.interpolate([2.0, 0.5, 9.0], [2.0, 2.0, 9.0])
        assert np.isnan(got[0]) and np.isnan(got[2])
        assert 0.0 < got[1] < 10.0
    with pytest.raises(islets.IsletsError, match="no z"):
        islets.triangulate(SQUARE_WITH_LAKE).interpolate(1.0, 1.0)


def test_contours_lie_on_their_level(rng):
    xy = rng.uniform(0, 10, size=(400, 2))
    z = xy[:, 0] + 2.0 * xy[:, 1]
    mesh = islets.triangulate(np.column_stack([xy, z]))
    lines = mesh.contours(5.0)
    levels = sorted({level for level, _ in lines})
    assert levels[0] >= 5.0 and levels == [5.0 * k for k in range(1, len(levels) + 1)]
    for level, line in lines:
        assert line.shape[1] == 2 and line.shape[0] >= 2
        np.testing.assert_allclose(line[:, 0] + 2.0 * line[:, 1], level, atol=1e-9)
    with pytest.raises(islets.IsletsError, match="interval"):
        mesh.contours(-1.0)


def test_summary_has_the_cli_stats_keys():
    """The keys of `--stats` (cli/src/run.rs, stats_json) that apply to an in-memory
    input: all but the file name, the reader's dropped segments and its time (`read_ms`)."""
    src = (ROOT / "cli" / "src" / "run.rs").read_text()
    body = src[src.index("pub fn stats_json") :]
    body = body[: body.index("\n}\n")]
    cli_keys = set(re.findall(r'^\s*"(\w+)":', body, flags=re.M))
    assert "total_ms" in cli_keys and "min_angle_deg" in cli_keys
    mesh = islets.triangulate(SQUARE_WITH_LAKE, rings=RINGS)
    assert set(mesh.summary) == cli_keys - {"file", "dropped_zero_length_segments", "read_ms"}
    assert mesh.summary["total_ms"] >= mesh.summary["delaunay_ms"] >= 0


def test_duplicates_are_merged():
    pts = np.vstack([SQUARE_WITH_LAKE, SQUARE_WITH_LAKE[:1]])
    mesh = islets.triangulate(pts, rings=RINGS)
    assert mesh.summary["duplicates"] == 1 and mesh.summary["vertices"] == 8
    assert 8 not in mesh.triangles


def test_breaklines_are_edges():
    pts = np.array([[0, 0], [10, 0], [10, 10], [0, 10], [2, 5], [8, 5], [5, 4], [5, 6]], float)
    mesh = islets.triangulate(pts, breaklines=[[4, 5]])
    edges = {frozenset(e) for t in mesh.triangles.tolist() for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0]))}
    assert frozenset((4, 5)) in edges
    free = islets.triangulate(pts)
    free_edges = {frozenset(e) for t in free.triangles.tolist() for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0]))}
    assert frozenset((4, 5)) not in free_edges  # the breakline changed the mesh


def test_readme_example_runs(capsys):
    text = (ROOT / "README.md").read_text()
    m = re.search(r"<!-- python-example -->\s*```python\n(.*?)```\s*<!-- /python-example -->", text, re.S)
    assert m, "README.md has no python-example block"
    exec(compile(m.group(1), "README.md:python-example", "exec"), {})
    out = capsys.readouterr().out
    assert "ISLETS_NON_FINITE_COORDINATE" in out

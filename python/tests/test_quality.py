"""Quality refinement (#13): islets.triangulate(..., quality=, max_area=, max_steiner=,
split_segments=), the summary's new counts, the refinement points, and ValueErrors that
name the argument."""

import math

import numpy as np
import pytest

import islets
from islets import IsletsError

# Land with an 11.4-degree corner at (30, 2) and a lake (2,1)-(6,3); the last four points
# are survey points outside the land (removed), so no ring edge is a hull edge.
LAND = [[0, 0], [10, 0], [30, 2], [10, 4], [0, 4]]
LAKE = [[2, 1], [6, 1], [6, 3], [2, 3]]
AROUND = [[-5, -5], [35, -5], [35, 9], [-5, 9]]
POINTS = np.array(LAND + LAKE + AROUND, dtype=np.float64)
RINGS = [[0, 1, 2, 3, 4], [5, 6, 7, 8]]


def angles(mesh):
    """Per triangle: the three angles in degrees, and the index of the smallest."""
    p = mesh.points[mesh.triangles]  # (m, 3, 2)
    out = np.empty((len(mesh), 3))
    for k in range(3):
        u = p[:, (k + 1) % 3] - p[:, k]
        v = p[:, (k + 2) % 3] - p[:, k]
        cross = np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
        dot = (u * v).sum(axis=1)
        out[:, k] = np.degrees(np.arctan2(cross, dot))
    return out, out.argmin(axis=1)


def ring_segments():
    """The input ring segments, as pairs of point indices."""
    return [(i, j) for ring in RINGS for i, j in zip(ring, ring[1:] + ring[:1])]


def on_segment(seg, *xs):
    """Do the points ``xs`` lie on ring segment ``seg`` (within rounding)?"""
    p, q = POINTS[seg[0]], POINTS[seg[1]]
    d = q - p
    l2 = float(d @ d)
    for x in xs:
        cross = d[0] * (x[1] - p[1]) - d[1] * (x[0] - p[0])
        t = float(d @ (x - p)) / l2
        if not (abs(cross) <= 1e-9 * l2 and -1e-9 <= t <= 1 + 1e-9):
            return False
    return True


def on_ring_segment(a, b):
    """Does a-b lie on an input ring segment (within rounding)?"""
    return any(on_segment(seg, a, b) for seg in ring_segments())


def shells_apart(a, b):
    """The README's rule (b): do a and b lie on two segments with a common end, at the
    same distance from it within 0.1% (the concentric shells put them there)?"""
    for s in ring_segments():
        for t in ring_segments():
            common = set(s) & set(t)
            if s == t or len(common) != 1 or not (on_segment(s, a) and on_segment(t, b)):
                continue
            c = POINTS[common.pop()]
            da, db = np.hypot(*(a - c)), np.hypot(*(b - c))
            if abs(da - db) <= 1e-3 * max(da, db):
                return True
    return False


def test_quality_30_except_between_two_segments():
    plain = islets.triangulate(POINTS, rings=RINGS)
    assert plain.summary["refined"] == 0 and plain.summary["refine_ms"] == 0
    mesh = islets.triangulate(POINTS, rings=RINGS, quality=30)
    s = mesh.summary
    for key in ("refined", "left_input_angle", "left_budget", "left_unsplit", "refine_ms"):
        assert key in s, key
    assert s["refined"] > 0 and s["steiner"] == s["refined"] == len(mesh.steiner)
    assert s["left_budget"] == 0 and s["left_unsplit"] == 0
    assert mesh.points.shape == (len(POINTS) + len(mesh.steiner), 2)
    ang, at = angles(mesh)
    small = ang[np.arange(len(mesh)), at]
    limited = 0
    for t in np.flatnonzero(small < 30 - 1e-9):
        tri = mesh.triangles[t]
        r = mesh.points[tri[at[t]]]
        p = mesh.points[tri[(at[t] + 1) % 3]]
        q = mesh.points[tri[(at[t] + 2) % 3]]
        # Rule (a): the small angle between two edges along segments; or rule (b): the
        # shortest edge (the one across the smallest angle) between two shells' points.
        assert (on_ring_segment(r, p) and on_ring_segment(r, q)) or shells_apart(p, q), (
            t, small[t])
        limited += 1
    assert limited == s["left_input_angle"] >= 1
    assert math.isclose(s["min_angle_deg"], small.min(), abs_tol=1e-9)
    assert 11 < s["min_angle_deg"] < 12  # the input's corner
    # No point in the removed lake.
    pts = mesh.steiner.points
    inside = (pts[:, 0] > 2) & (pts[:, 0] < 6) & (pts[:, 1] > 1) & (pts[:, 1] < 3)
    assert not inside.any()
    # Refinement points: one segment or none; the second is always u32::MAX.
    assert (mesh.steiner.segments[:, 1] == 2**32 - 1).all()
    for first, second in mesh.steiner.sources:
        assert second is None
        assert first is None or first[0] == "ring"


def test_heights_and_area_budget_and_unsplit():
    pts3 = np.column_stack([POINTS, np.arange(len(POINTS), dtype=np.float64)])
    mesh = islets.triangulate(pts3, rings=RINGS, quality=25, max_area=0.5)
    assert mesh.z is not None and len(mesh.z) == len(mesh.points)
    assert not np.isnan(mesh.steiner.z).any()
    p = mesh.points[mesh.triangles]
    area = 0.5 * (
        (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
        - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0])
    )
    assert (area > 0).all()
    assert (area <= 0.5 * (1 + 1e-12)).sum() >= len(mesh) - mesh.summary["left_unsplit"]
    area_only = islets.triangulate(POINTS, rings=RINGS, max_area=0.5)
    assert area_only.summary["refined"] > 0
    budget = islets.triangulate(POINTS, rings=RINGS, quality=30, max_steiner=3)
    assert budget.summary["refined"] <= 3 and budget.summary["left_budget"] > 0
    none = islets.triangulate(POINTS, rings=RINGS, quality=30, max_steiner=0)
    assert none.summary["refined"] == 0 and none.summary["left_budget"] > 0
    whole = islets.triangulate(POINTS, rings=RINGS, quality=30, split_segments=False)
    assert (whole.steiner.segments == 2**32 - 1).all()
    assert whole.summary["left_budget"] == 0


def test_the_petal_placement_meets_the_same_bound():
    # A lake district-like scatter: the petal's points meet 30 degrees as the off-centers
    # do, with another set of points.
    rng = np.random.default_rng(5)
    pts = np.concatenate([POINTS, rng.uniform([0.5, 0.5], [9.5, 3.5], (40, 2))])
    off = islets.triangulate(pts, rings=RINGS, quality=30, placement="off-center")
    petal = islets.triangulate(pts, rings=RINGS, quality=30, placement="petal")
    for mesh in (off, petal):
        ang, _ = angles(mesh)
        assert mesh.summary["left_budget"] == 0
        low = (ang.min(axis=1) < 30 - 1e-9).sum()
        assert low <= mesh.summary["left_input_angle"] + mesh.summary["left_unsplit"]
    # Another mesh: other points (the counts may happen to agree).
    same = petal.points.shape == off.points.shape and np.array_equal(petal.points, off.points)
    assert not same
    assert abs(petal.summary["refined"] - off.summary["refined"]) < off.summary["refined"]


def test_the_farthest_placement_meets_the_same_bound():
    # The same scatter: the farthest points meet 30 degrees as the off-centers do, with
    # another set of points (and another than the petal's).
    rng = np.random.default_rng(5)
    pts = np.concatenate([POINTS, rng.uniform([0.5, 0.5], [9.5, 3.5], (40, 2))])
    off = islets.triangulate(pts, rings=RINGS, quality=30, placement="off-center")
    petal = islets.triangulate(pts, rings=RINGS, quality=30, placement="petal")
    far = islets.triangulate(pts, rings=RINGS, quality=30, placement="farthest")
    # The farthest point is the default: without a placement, the same mesh.
    default = islets.triangulate(pts, rings=RINGS, quality=30)
    assert np.array_equal(default.points, far.points)
    assert np.array_equal(default.triangles, far.triangles)
    ang, _ = angles(far)
    assert far.summary["left_budget"] == 0
    low = (ang.min(axis=1) < 30 - 1e-9).sum()
    assert low <= far.summary["left_input_angle"] + far.summary["left_unsplit"]
    for other in (off, petal):
        same = far.points.shape == other.points.shape and np.array_equal(far.points, other.points)
        assert not same
    assert abs(far.summary["refined"] - off.summary["refined"]) < off.summary["refined"]


def test_keep_mode_refines_the_lake_too():
    # Unrefined, the 4x2 lake is two triangles with 26.6-degree angles; kept, it is
    # refined like the land (its corners are right angles: nothing input-limited).
    plain = islets.triangulate(POINTS, rings=RINGS, keep_islets=True)
    ang, _ = angles(plain)
    assert ang[plain.regions == 2].min() < 27
    kept = islets.triangulate(POINTS, rings=RINGS, quality=30, keep_islets=True)
    lake = kept.regions == 2
    assert lake.any() and (kept.depths[lake] == 1).all()
    ang, _ = angles(kept)
    assert ang[lake].min() >= 30 - 1e-9


def test_from_shapely_passes_quality():
    shapely = pytest.importorskip("shapely")
    land = shapely.geometry.Polygon(LAND, holes=[LAKE])
    mesh = islets.from_shapely([land], quality=30)
    assert mesh.summary["refined"] > 0
    assert abs(sum(t.area for t in mesh.to_shapely()) - land.area) < 1e-9


NAN = float("nan")


@pytest.mark.parametrize(
    "kwargs, option, value",
    [
        # A criterion out of range: its value in the detail too, as the C ABI's
        # ISLETS_INVALID_OPTION gives it (`value`) when it is a number.
        (dict(quality=-1), "quality", -1.0),
        (dict(quality=60), "quality", 60.0),
        (dict(quality=75.0), "quality", 75.0),
        (dict(quality=NAN), "quality", NAN),
        (dict(quality="30"), "quality", None),
        (dict(quality=True), "quality", None),
        (dict(max_area=0), "max_area", 0.0),
        (dict(max_area=-2.5), "max_area", -2.5),
        (dict(max_area=NAN), "max_area", NAN),
        (dict(max_area="1"), "max_area", None),
        (dict(quality=30, max_steiner=-1), "max_steiner", None),
        (dict(quality=30, max_steiner=2.5), "max_steiner", None),
        (dict(quality=30, split_segments="no"), "split_segments", None),
        (dict(max_steiner=5), "max_steiner", None),
        (dict(split_segments=False), "split_segments", None),
        (dict(quality=30, placement="middle"), "placement", None),
        (dict(quality=30, placement="Farthest"), "placement", None),
        (dict(quality=30, placement=2), "placement", None),
        (dict(placement="petal"), "placement", None),
        (dict(placement="farthest"), "placement", None),
        (dict(placement="off-center"), "placement", None),
    ],
)
def test_bad_values_are_value_errors_naming_the_argument(kwargs, option, value):
    with pytest.raises(ValueError, match=option) as info:
        islets.triangulate(POINTS, rings=RINGS, **kwargs)
    e = info.value
    assert isinstance(e, IsletsError)
    # ABI 3: every option out of range is ISLETS_INVALID_OPTION (ISLETS_INVALID_QUALITY
    # is gone).
    assert e.status == "ISLETS_INVALID_OPTION", (e.status, str(e))
    assert e.detail.pop("option") == option
    if value is None:
        assert e.detail == {}
    else:
        got = e.detail.pop("value")
        assert e.detail == {}
        assert type(got) is float
        assert got == value or (math.isnan(got) and math.isnan(value))


def native(options, points=POINTS):
    """``_native.triangulate`` called directly, past the Python checks."""
    from islets import _native

    empty = np.zeros(0, dtype=np.uint32)
    base = dict(domain="nesting", keep_islets=False, fill="even-odd", crossings="resolve")
    return _native.triangulate(
        points, np.zeros(0), (empty, empty), (empty, empty), np.zeros((0, 2)),
        {**base, **options},
    )


def test_the_core_check_names_the_argument_too():
    # Past the Python checks (the native call directly): the core's InvalidOption, with
    # the status, argument and value the C ABI reports for it.
    for options, option, core, value in [
        (dict(min_angle=70.0), "quality", "quality.min_angle", 70.0),
        (dict(max_area=-1.0), "max_area", "quality.max_area", -1.0),
    ]:
        with pytest.raises(IsletsError) as info:
            native(options)
        assert info.value.status == "ISLETS_INVALID_OPTION"
        assert info.value.detail == {"option": option, "value": value}
        assert f"option {core} is out of its range" in str(info.value)
    with pytest.raises(IsletsError) as info:
        native(dict(min_angle=NAN))
    assert info.value.status == "ISLETS_INVALID_OPTION"
    assert info.value.detail["option"] == "quality"
    assert math.isnan(info.value.detail["value"])
    # The native side names a placement it does not know, too.
    with pytest.raises(IsletsError) as info:
        native(dict(min_angle=30.0, placement="middle"))
    assert info.value.status == "ISLETS_INVALID_OPTION"
    assert info.value.detail == {"option": "placement"}
    assert "unknown placement 'middle' (expected off-center, petal or farthest)" in str(info.value)


def test_the_native_options_are_one_dict_of_known_keys():
    # The four required keys alone: the other options take islets.triangulate's
    # defaults (no refinement, split segments, every core).
    triangles, regions, depths, summary, steiner = native({})
    assert len(triangles) == summary["triangles"] > 0 and summary["refined"] == 0
    mesh = islets.triangulate(POINTS)
    assert len(mesh) == len(triangles)
    # A key the native side does not know is an error, never a default silently.
    with pytest.raises(IsletsError, match="min_angel") as info:
        native(dict(min_angel=30.0))
    assert info.value.status == "ISLETS_BAD_ARGUMENT"

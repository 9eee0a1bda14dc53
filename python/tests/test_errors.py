"""Every bad input raises IsletsError (a ValueError) with a status and a message that
names the item at fault; nothing crashes the interpreter."""

import pickle

import numpy as np
import pytest

import islets
from islets import IsletsError

SQ = [[0, 0], [4, 0], [4, 4], [0, 4], [1, 1], [3, 1], [3, 3], [1, 3]]


def raises(status, match, *args, **kwargs):
    with pytest.raises(IsletsError, match=match) as info:
        islets.triangulate(*args, **kwargs)
    e = info.value
    assert isinstance(e, ValueError)
    assert e.status == status, (e.status, str(e))
    assert str(e) == e.message and e.message
    return e


def test_nan_and_inf_name_the_point():
    pts = np.array(SQ, dtype=float)
    pts[5, 1] = np.nan
    e = raises("ISLETS_NON_FINITE_COORDINATE", "point 5 has a NaN or infinite coordinate", pts)
    assert e.detail == {"point": 5}
    pts[5, 1] = np.inf
    raises("ISLETS_NON_FINITE_COORDINATE", "point 5", pts)
    pts[5, 1] = -np.inf
    raises("ISLETS_NON_FINITE_COORDINATE", "point 5", pts)
    # A NaN z is not a coordinate of the triangulation: it rides along.
    ok = islets.triangulate(np.column_stack([np.array(SQ, float), np.full(8, np.nan)]))
    assert np.isnan(ok.z).all()


def test_out_of_range_coordinate():
    pts = np.array(SQ, dtype=float)
    pts[2, 0] = 1e300
    e = raises("ISLETS_COORDINATE_OUT_OF_RANGE", "point 2 has coordinate 1e300", pts)
    assert e.detail["point"] == 2 and e.detail["value"] == 1e300


@pytest.mark.parametrize(
    "points, match",
    [
        (np.zeros((5, 4)), r"shape \(n, 2\) or \(n, 3\), got shape \(5, 4\)"),
        (np.zeros(6), r"got shape \(6,\)"),
        (np.zeros((2, 3, 2)), r"got shape \(2, 3, 2\)"),
        (np.array([["a", "b"], ["c", "d"], ["e", "f"]]), "dtype <U1"),
        (np.array([[1 + 1j, 0], [0, 1], [1, 1]]), "dtype complex128"),
        (np.ones((3, 2), dtype=bool), "dtype bool"),
        ([[0, 0], [1, 0, 3], [1]], "points must"),
        ("not points", "points must"),
        (None, "points must"),
    ],
)
def test_wrong_shape_or_dtype(points, match):
    raises("ISLETS_BAD_ARGUMENT", match, points)


def test_index_out_of_range_is_the_core_error():
    e = raises(
        "ISLETS_POINT_INDEX_OUT_OF_RANGE",
        "ring 1 vertex 2 refers to point 99, which does not exist",
        SQ,
        rings=[[0, 1, 2, 3], [4, 5, 99, 7]],
    )
    assert e.detail == {"ring": 1, "position": 2, "index": 99}
    raises(
        "ISLETS_POINT_INDEX_OUT_OF_RANGE",
        "breakline 0 vertex 1 refers to point 8",
        SQ,
        breaklines=[[0, 8]],
    )


def test_negative_and_huge_indices():
    e = raises(
        "ISLETS_POINT_INDEX_OUT_OF_RANGE",
        "ring 1 vertex 0 refers to point -1, which does not exist",
        SQ,
        rings=[[0, 1, 2, 3], [-1, 5, 6, 7]],
    )
    assert e.detail == {"ring": 1, "position": 0, "index": -1}
    raises("ISLETS_POINT_INDEX_OUT_OF_RANGE", "refers to point 4294967296", SQ, rings=[[0, 1, 2**32]])


def test_bad_index_dtypes_and_shapes():
    raises("ISLETS_BAD_ARGUMENT", "ring 0 must hold integer point indices, got dtype float64", SQ, rings=[[0.0, 1.0, 2.0]])
    raises("ISLETS_BAD_ARGUMENT", "one flat list of indices", SQ, rings=[0, 1, 2, 3])
    raises("ISLETS_BAD_ARGUMENT", "pass its ring_starts", SQ, rings=np.arange(4))
    raises("ISLETS_BAD_ARGUMENT", "ring 0 must be a 1-D array", SQ, rings=[[[0, 1], [2, 3]]])
    raises("ISLETS_BAD_ARGUMENT", "breakline_starts given without breaklines", SQ, breakline_starts=[0, 2])


def test_bad_starts():
    e = raises(
        "ISLETS_BAD_POLYLINE_STARTS",
        "ring starts array is invalid",
        SQ,
        rings=np.arange(8),
        ring_starts=[0, 4, 9],
    )
    assert e.detail["breaklines"] is False
    raises("ISLETS_BAD_POLYLINE_STARTS", "ring starts array is invalid at position 1", SQ, rings=np.arange(8), ring_starts=[0, -4, 8])


def test_crossing_rings_name_both_edges():
    pts = [[0, 0], [10, 0], [10, 10], [0, 10], [5, 5], [15, 5], [15, 15], [5, 15]]
    e = raises(
        "ISLETS_CONSTRAINTS_CROSS",
        r"ring \d edge \d crosses ring \d edge \d",
        pts,
        rings=[[0, 1, 2, 3], [4, 5, 6, 7]],
        crossings="refuse",
    )
    assert {e.detail["first"]["ring"], e.detail["second"]["ring"]} == {0, 1}
    assert set(e.detail["first"]) == {"ring", "edge"}


def test_overlapping_and_short_rings_and_breaklines():
    raises(
        "ISLETS_CONSTRAINTS_OVERLAP",
        "ring 1 edge 0 overlaps ring 0 edge 0",
        SQ,
        rings=[[0, 1, 2, 3], [0, 1, 2, 3]],
        crossings="refuse",
    )
    raises("ISLETS_RING_TOO_SHORT", "ring 0 has 2 distinct vertices", SQ, rings=[[0, 1, 0]])
    raises("ISLETS_BREAKLINE_TOO_SHORT", "breakline 0 has fewer than 2", SQ, breaklines=[[2, 2]])


def test_too_few_and_collinear_points():
    raises("ISLETS_TOO_FEW_POINTS", "2 distinct points given", [[0, 0], [1, 1]])
    raises("ISLETS_TOO_FEW_POINTS", "0 distinct points given", np.zeros((0, 2)))
    raises("ISLETS_TOO_FEW_POINTS", "0 distinct points given", [])
    raises("ISLETS_ALL_COLLINEAR", "collinear", [[0, 0], [1, 1], [2, 2], [3, 3]])


def test_too_many_points_before_any_copy():
    huge = np.broadcast_to(np.zeros(2), (islets._native.MAX_POINTS + 1, 2))  # no memory
    e = raises("ISLETS_TOO_MANY_POINTS", "178956970 points given, at most 178956969", huge)
    assert e.detail == {"count": 178956970, "max": 178956969}


def test_bad_hole_seed():
    raises(
        "ISLETS_BAD_HOLE_SEED",
        "hole seed 1 has a NaN",
        SQ,
        rings=[[0, 1, 2, 3], [4, 5, 6, 7]],
        domain="hole-seeds",
        holes=[[2, 2], [np.nan, 0]],
    )
    raises("ISLETS_BAD_ARGUMENT", r"holes must have shape \(n, 2\), got shape \(3,\)", SQ, domain="hole-seeds", holes=[1, 2, 3])
    raises("ISLETS_BAD_ARGUMENT", r"holes must have shape \(n, 2\), got shape \(1, 3\)", SQ, domain="hole-seeds", holes=[[1, 2, 3]])


def test_bad_options():
    raises("ISLETS_INVALID_OPTION", r"unknown domain 'inside' \(expected nesting, convex-hull or hole-seeds\)", SQ, domain="inside")
    raises("ISLETS_INVALID_OPTION", "domain 3 is not one of", SQ, domain=3)
    e = raises("ISLETS_INVALID_OPTION", r"unknown fill rule 'non-zero' \(expected even-odd or winding\)", SQ, fill="non-zero")
    assert e.detail == {"option": "fill"}
    raises("ISLETS_INVALID_OPTION", "fill 1 is not one of", SQ, fill=1)
    e = raises("ISLETS_INVALID_OPTION", r"unknown crossings 'ignore' \(expected resolve or refuse\)", SQ, crossings="ignore")
    assert e.detail == {"option": "crossings"}
    raises("ISLETS_INVALID_OPTION", "holes are only used with domain='hole-seeds'", SQ, holes=[[1, 1]])
    raises("ISLETS_INVALID_OPTION", "keep_islets must be True or False", SQ, keep_islets="yes")


def test_a_panic_becomes_an_islets_error():
    with pytest.raises(IsletsError, match="a panic was caught") as info:
        islets._native._panic_for_test()
    assert info.value.status == "ISLETS_PANIC"


def test_mesh_tools_check_their_arrays():
    pts = np.column_stack([np.array(SQ, float), np.arange(8.0)])
    mesh = islets.triangulate(pts)
    mesh.triangles = mesh.triangles.copy()
    mesh.triangles[0, 0] = 50
    with pytest.raises(IsletsError, match="triangle 0 refers to a point that does not exist"):
        mesh.interpolate(1.0, 1.0)
    with pytest.raises(IsletsError, match="x and y"):
        islets.triangulate(pts).interpolate([1.0, 2.0], [1.0, 2.0, 3.0])


def test_errors_pickle():
    e = IsletsError("ring 0 has zero area or a spike", "ISLETS_RING_DEGENERATE", {"ring": 0})
    back = pickle.loads(pickle.dumps(e))
    assert (back.message, back.status, back.detail) == (e.message, e.status, e.detail)


def _unaligned(a):
    """A copy of ``a`` (float64) in a buffer one byte off 8-byte alignment, as
    ``np.frombuffer`` at an odd offset (or a dask worker's deserialisation) makes."""
    buf = bytearray(1 + a.nbytes)
    buf[1:] = np.ascontiguousarray(a, dtype=np.float64).tobytes()
    out = np.frombuffer(buf, dtype=np.float64, offset=1).reshape(a.shape)
    assert out.flags["C_CONTIGUOUS"] and not out.flags["ALIGNED"]
    return out


def test_unaligned_and_fortran_arrays_are_accepted():
    rng = np.random.default_rng(7)
    pts = rng.random((300, 2)) * 10
    want = islets.triangulate(pts, rings=[[0, 1, 2]], keep_islets=True)
    for a in (_unaligned(pts), np.asfortranarray(pts)):
        got = islets.triangulate(a, rings=[[0, 1, 2]], keep_islets=True)
        assert np.array_equal(got.triangles, want.triangles)
        assert np.array_equal(got.regions, want.regions)
    xyz = np.column_stack([pts, rng.random(300)])
    got = islets.triangulate(_unaligned(xyz))
    assert np.array_equal(got.z, xyz[:, 2])


def test_the_native_module_names_the_real_cause_of_an_array_it_cannot_read(monkeypatch):
    pts = np.random.default_rng(8).random((50, 2))
    # The arguments the package passes, taken from a call of its own.
    native = islets._native.triangulate
    seen = []
    monkeypatch.setattr(
        islets._native, "triangulate", lambda *a: seen.append(a) or native(*a)
    )
    islets.triangulate(pts)
    args = seen[0][1:]
    with pytest.raises(IsletsError, match="points is not aligned to its element size") as e:
        native(_unaligned(pts), *args)
    assert e.value.status == "ISLETS_BAD_ARGUMENT"
    with pytest.raises(IsletsError, match="points must be C-contiguous .* Fortran-ordered"):
        native(np.asfortranarray(pts), *args)

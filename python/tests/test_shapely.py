"""from_shapely, to_shapely and geopandas: areas against shapely's."""

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, MultiLineString, MultiPoint, MultiPolygon, Point, Polygon

import islets
from islets import IsletsError


def kept_area(mesh):
    return float(shapely.area(mesh.to_shapely()).sum())


def circle(cx, cy, r, n):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([cx + r * np.cos(t), cy + r * np.sin(t)])


def test_polygon_with_holes_and_islands_matches_shapely_area():
    outer = Polygon(circle(0, 0, 100, 64), holes=[circle(-40, 0, 30, 40), circle(45, 0, 25, 33)])
    # An island in the first lake, with a pond in it, and an island in that pond.
    island = Polygon(circle(-40, 0, 20, 31), holes=[circle(-40, 0, 10, 17)])
    islet = Polygon(circle(-40, 0, 5, 11))
    geoms = [outer, island, islet]
    mesh = islets.from_shapely(geoms)
    expected = sum(g.area for g in geoms)
    assert kept_area(mesh) == pytest.approx(expected, rel=1e-12)
    assert shapely.union_all(mesh.to_shapely()).area == pytest.approx(expected, rel=1e-9)
    assert set(mesh.depths.tolist()) == {0, 2, 4}
    # Keeping the islets fills the outer disc.
    full = islets.from_shapely(geoms, keep_islets=True)
    assert kept_area(full) == pytest.approx(Polygon(circle(0, 0, 100, 64)).area, rel=1e-12)
    assert set(full.depths.tolist()) == {0, 1, 2, 3, 4}


def test_random_polygons_with_points_match_shapely_area(rng):
    for trial in range(5):
        outer = Polygon(circle(0, 0, 100, int(rng.integers(8, 80))))
        lakes = []
        for k in range(int(rng.integers(1, 6))):
            cx = -60 + 30 * k
            r = rng.uniform(3, 12)
            lakes.append(circle(cx, rng.uniform(-30, 30), r, int(rng.integers(3, 30))))
        poly = Polygon(outer.exterior.coords, holes=lakes)
        assert poly.is_valid
        pts = rng.uniform(-120, 120, size=(300, 2))
        mesh = islets.from_shapely(MultiPolygon([poly]), points=pts)
        assert kept_area(mesh) == pytest.approx(poly.area, rel=1e-12), trial
        # The scattered points inside the polygon are used.
        inside = shapely.contains_xy(poly, pts[:, 0], pts[:, 1]).sum()
        used = np.unique(mesh.triangles).size
        assert used >= inside + len(outer.exterior.coords) - 1


def test_geodataframe_in_and_out():
    geopandas = pytest.importorskip("geopandas")
    land = Polygon([(0, 0), (10, 0), (10, 10), (0, 10)], holes=[[(2, 2), (8, 2), (8, 8), (2, 8)]])
    island = Polygon([(4, 4), (6, 4), (6, 6), (4, 6)])
    gdf = geopandas.GeoDataFrame({"name": ["land", "island"]}, geometry=[land, island], crs="EPSG:32633")
    mesh = islets.from_shapely(gdf)
    assert mesh.crs == gdf.crs
    out = mesh.to_geopandas()
    assert isinstance(out, geopandas.GeoDataFrame)
    assert out.crs == gdf.crs and len(out) == len(mesh)
    assert list(out.columns) == ["region", "depth", "geometry"]
    assert out.area.sum() == pytest.approx(land.area + island.area, rel=1e-12)
    assert set(out["depth"]) == {0, 2}
    assert mesh.to_geopandas(crs="EPSG:4326").crs == "EPSG:4326"
    # A GeoSeries works the same way.
    again = islets.from_shapely(gdf.geometry)
    np.testing.assert_array_equal(again.triangles, mesh.triangles)


def test_lines_and_points():
    square = Polygon([(0, 0), (10, 0), (10, 10), (0, 10)])
    ridge = LineString([(1, 5), (9, 5)])
    both = MultiLineString([[(2, 1), (2, 3)], [(8, 1), (8, 3)]])
    mesh = islets.from_shapely([square, ridge, both, MultiPoint([(5, 8), (5, 2)]), Point(3, 7)])
    assert mesh.summary["breaklines"] == 3 and mesh.summary["rings"] == 1
    assert mesh.points.shape == (4 + 2 + 4 + 3, 2)
    pts = [tuple(p) for p in mesh.points.tolist()]
    a, b = pts.index((1.0, 5.0)), pts.index((9.0, 5.0))
    edges = {frozenset(e) for t in mesh.triangles.tolist() for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0]))}
    # (5, 8) and (5, 2) would make a Delaunay edge across the ridge without it.
    assert frozenset((a, b)) in edges
    assert kept_area(mesh) == pytest.approx(100.0)


def test_equal_coordinates_are_one_vertex():
    a = Polygon([(0, 0), (4, 0), (4, 4), (0, 4)])
    b = Polygon([(4, 0), (8, 0), (8, 4), (4, 4)])  # shares an edge with a
    with pytest.raises(IsletsError) as info:
        islets.from_shapely([a, b], crossings="refuse")
    assert info.value.status == "ISLETS_CONSTRAINTS_OVERLAP"
    assert "geometry 1" in str(info.value) and "geometry 0" in str(info.value)
    c = Polygon([(4, 4), (8, 4), (8, 8), (4, 8)])  # touches a at one corner: fine
    mesh = islets.from_shapely([a, c, Point(0, 0), Point(-0.0, 0)])
    assert mesh.points.shape == (7, 2)
    assert kept_area(mesh) == pytest.approx(32.0)


def test_z_from_3d_geometries():
    poly = Polygon([(0, 0, 1), (10, 0, 2), (10, 10, 3), (0, 10, 4)])
    mesh = islets.from_shapely([poly, Point(5, 5, 9)])
    np.testing.assert_array_equal(mesh.z, [9, 1, 2, 3, 4])  # points first
    assert mesh.interpolate(5.0, 5.0) == pytest.approx(9.0)
    flat = islets.from_shapely(Polygon([(0, 0), (1, 0), (0, 1)]))
    assert flat.z is None


def test_crossing_polygons_name_the_geometries():
    a = Polygon([(0, 0), (10, 0), (10, 10), (0, 10)])
    b = Polygon([(5, 5), (15, 5), (15, 15), (5, 15)])
    with pytest.raises(IsletsError, match=r"crosses .*geometry 0.*|crosses .*geometry 1") as info:
        islets.from_shapely([Point(50, 50), a, b], crossings="refuse")
    e = info.value
    assert e.status == "ISLETS_CONSTRAINTS_CROSS"
    assert sorted(e.detail["geometries"].values()) == [1, 2]


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")
def test_bad_geometry_input():
    with pytest.raises(IsletsError, match="geometry 1 is a str"):
        islets.from_shapely([Point(0, 0), "POINT (1 1)"])
    with pytest.raises(IsletsError, match="takes no rings"):
        islets.from_shapely([Point(0, 0)], rings=[[0, 1, 2]])
    with pytest.raises(IsletsError) as info:
        islets.from_shapely([Polygon([(0, 0), (1, 0), (np.nan, 1)])])
    assert info.value.status == "ISLETS_NON_FINITE_COORDINATE"

"""The GeoTIFF DEM (`--out dem.tif --cell SIZE`) read by rasterio (GDAL), checked against
`islets interpolate` at the cell centres and against GDAL's own `gdal_grid -a linear`."""

import csv
import json
import math
import random
import subprocess
from pathlib import Path

import numpy as np
import rasterio

from conftest import DATA, HERE, islets

NODATA = float(np.finfo(np.float32).min)


def height(x, y):
    return 400.0 + 0.3 * x - 0.2 * y + 8.0 * math.sin(x / 9.0) * math.cos(y / 13.0)


def africa_with_z(path):
    """cli/data/africa_l.poly with a made-up height as the vertices' attribute (z); and
    the vertices."""
    out, count, seen, xy = [], None, 0, []
    for line in (DATA / "africa_l.poly").read_text().splitlines():
        words = line.split()
        if not words or words[0].startswith("#"):
            out.append(line)
        elif count is None:
            count = int(words[0])
            assert words[1:3] == ["2", "0"], line
            out.append(f"{count} 2 1 {words[3]}")
        elif seen < count:
            seen += 1
            x, y = float(words[1]), float(words[2])
            xy.append((x, y))
            out.append(" ".join(words[:3] + [repr(height(x, y))] + words[3:]))
        else:
            out.append(line)
    path.write_text("\n".join(out) + "\n")
    return path, np.array(xy)


def centres(src):
    """x and y of every cell centre, as the DEM defines them (docs/formats.md)."""
    t = src.transform
    i = np.arange(src.width)
    j = np.arange(src.height)
    x = t.c + (i + 0.5) * t.a
    y = t.f - (j + 0.5) * -t.e
    return np.meshgrid(x, y)


def interpolate(tmp_path, source, xs, ys):
    """`islets interpolate SOURCE --at centres.csv`: z (NaN where none) and status."""
    at = tmp_path / "centres.csv"
    with at.open("w") as f:
        f.write("x,y\n")
        for x, y in zip(xs.ravel(), ys.ravel()):
            f.write(f"{float(x)!r},{float(y)!r}\n")
    out = tmp_path / "z.csv"
    islets("interpolate", source, "--at", at, "--out", out, "--quiet")
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == xs.size
    z = np.array([float(r["z"]) if r["z"] else np.nan for r in rows]).reshape(xs.shape)
    status = np.array([r["status"] for r in rows]).reshape(xs.shape)
    return z, status


def test_africa_dem_against_interpolate(tmp_path):
    poly, pts = africa_with_z(tmp_path / "africa_z.poly")
    dem = tmp_path / "africa.tif"
    cell = 0.5
    islets("triangulate", poly, "--out", dem, "--cell", cell, "--quiet")
    with rasterio.open(dem) as src:
        prof = src.profile
        assert prof["dtype"] == "float32"
        assert prof["tiled"] and prof["blockxsize"] == 256 and prof["blockysize"] == 256
        assert prof["compress"] == "deflate"
        assert src.nodata == NODATA
        # No CRS in a .poly: only GTRasterType, which GDAL reads as an unnamed local system.
        assert src.crs.to_epsg() is None and src.crs.to_wkt().startswith("LOCAL_CS")
        # The grid: aligned to the cell, covering the vertices' bounding box.
        (xmin, ymin), (xmax, ymax) = pts.min(axis=0), pts.max(axis=0)
        t = src.transform
        assert (t.a, t.e, t.b, t.d) == (cell, -cell, 0.0, 0.0)
        assert t.c == math.floor(xmin / cell) * cell
        assert t.f == math.ceil(ymax / cell) * cell
        assert t.c + src.width * cell >= xmax and t.c + (src.width - 1) * cell < xmax
        assert t.f - src.height * cell <= ymin and t.f - (src.height - 1) * cell > ymin
        band = src.read(1)
        xs, ys = centres(src)
    z, status = interpolate(tmp_path, poly, xs, ys)
    ok = status == "ok"
    # Cells in an islet (a lake) or outside the domain are nodata, and only those.
    assert np.all(band[~ok] == NODATA)
    assert np.all(band[ok] != NODATA)
    assert np.all(np.abs(band[ok] - z[ok].astype(np.float32)) <= np.spacing(np.abs(band[ok])))
    print(
        f"africa at {cell}: {band.shape}, {ok.sum()} cells with z, "
        f"{(status == 'islet').sum()} in lakes, {(status == 'outside').sum()} outside"
    )
    assert (status == "islet").sum() > 50 and (status == "outside").sum() > 1000
    # Lake Victoria: the cell at (33.25, -1.25) is inside it.
    i, j = int((33.25 - t.c) / cell), int((t.f + 1.25) / cell)
    assert (xs[j, i], ys[j, i]) == (33.25, -1.25)
    assert status[j, i] == "islet" and band[j, i] == NODATA
    # The Sahara, well inside the land.
    i, j = int((20.25 - t.c) / cell), int((t.f - 20.25) / cell)
    assert status[j, i] == "ok" and band[j, i] != NODATA
    # Outside: the Atlantic west of the Sahel.
    i, j = int((-16.75 - t.c) / cell), int((t.f - 5.25) / cell)
    assert status[j, i] == "outside" and band[j, i] == NODATA


def test_crs_and_georeferencing_of_the_committed_samples():
    """A projected and a geographic CRS, on the writer's own output for a Rust-built
    terrain with `Terrain.crs` set (cli/tests/raster.rs, `committed_crs_samples_are_current`,
    keeps these files current)."""
    for code, x0, y0 in [(25832, 500_000.0, 5_700_000.0), (4326, -50.0, -50.0)]:
        with rasterio.open(HERE / "data" / f"raster-epsg{code}.tif") as src:
            assert src.crs is not None and src.crs.to_epsg() == code
            assert src.crs.is_geographic == (code == 4326)
            t = src.transform
            assert (t.a, t.e) == (4.0, -4.0)
            assert (t.c, t.f) == (math.floor(x0 / 4) * 4, math.ceil((y0 + 100) / 4) * 4)
            assert src.tags().get("AREA_OR_POINT") == "Area"
            assert src.profile["dtype"] == "float32" and src.profile["compress"] == "deflate"
            band = src.read(1, masked=True)
            # The cut-off north-east corner and the lake are nodata; the rest has z.
            assert band.mask[0, -1] and not band.mask[-1, 0]
            assert 370 < band.min() < band.max() < 450


def test_crs_of_a_geojson_input_reaches_the_dem(tmp_path):
    """The real route: a GeoJSON input's named `crs` member, through the command line."""
    ring = [[500000 + x, 5700000 + y, height(x, y)] for x, y in [(0, 0), (60, 0), (60, 40), (0, 40)]]
    doc = {
        "type": "FeatureCollection",
        "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::25832"}},
        "features": [
            {
                "type": "Feature",
                "properties": {},
                "geometry": {"type": "Polygon", "coordinates": [ring + [ring[0]]]},
            }
        ],
    }
    src_path = tmp_path / "site.geojson"
    src_path.write_text(json.dumps(doc))
    islets("triangulate", src_path, "--out", tmp_path / "dem.tif", "--cell", "2")
    with rasterio.open(tmp_path / "dem.tif") as src:
        assert src.crs is not None and src.crs.to_epsg() == 25832
        assert not src.crs.is_geographic
        assert (src.transform.c, src.transform.f) == (500000.0, 5700040.0)
        assert (src.width, src.height) == (30, 20)


def site(tmp_path):
    """A 100 x 100 square of 400 random points and a ridge breakline 20 above the
    surface, as a .poly; and the same points as 3-D GeoJSON for gdal_grid."""
    rnd = random.Random(3)
    pts = [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (0.0, 100.0)]
    ridge = [(15.0, 20.0), (40.0, 45.0), (60.0, 52.0), (85.0, 80.0)]
    pts += ridge
    pts += [(round(rnd.uniform(1, 99), 3), round(rnd.uniform(1, 99), 3)) for _ in range(400)]
    z = [height(x, y) + (20.0 if 4 <= k < 8 else 0.0) for k, (x, y) in enumerate(pts)]
    poly = tmp_path / "site.poly"
    segs = [(1, 2, 1), (2, 3, 1), (3, 4, 1), (4, 1, 1), (5, 6, 2), (6, 7, 2), (7, 8, 2)]
    with poly.open("w") as f:
        f.write(f"{len(pts)} 2 1 0\n")
        for k, ((x, y), h) in enumerate(zip(pts, z)):
            f.write(f"{k + 1} {x!r} {y!r} {h!r}\n")
        f.write(f"{len(segs)} 1\n")
        for k, (a, b, m) in enumerate(segs):
            f.write(f"{k + 1} {a} {b} {m}\n")
        f.write("0\n")
    points = tmp_path / "points.geojson"
    features = [
        {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [x, y, h]}}
        for (x, y), h in zip(pts, z)
    ]
    points.write_text(json.dumps({"type": "FeatureCollection", "features": features}))
    return poly, points, ridge


def distance_to_polyline(xs, ys, line):
    d = np.full(xs.shape, np.inf)
    for (ax, ay), (bx, by) in zip(line, line[1:]):
        dx, dy = bx - ax, by - ay
        t = np.clip(((xs - ax) * dx + (ys - ay) * dy) / (dx * dx + dy * dy), 0, 1)
        d = np.minimum(d, np.hypot(xs - ax - t * dx, ys - ay - t * dy))
    return d


def test_against_gdal_grid_linear(tmp_path):
    poly, points, ridge = site(tmp_path)
    dem = tmp_path / "site.tif"
    islets("triangulate", poly, "--out", dem, "--cell", 1, "--quiet")
    with rasterio.open(dem) as src:
        ours = src.read(1)
        xs, ys = centres(src)
        t = src.transform
        w, h = src.width, src.height
    assert (t.c, t.f, w, h) == (0.0, 100.0, 100, 100)
    theirs_path = tmp_path / "gdal.tif"
    subprocess.run(
        ["gdal_grid", "-q", "-a", "linear", "-txe", "0", "100", "-tye", "100", "0",
         "-outsize", str(w), str(h), "-ot", "Float32", "-l", "points", str(points),
         str(theirs_path)],
        check=True,
    )
    with rasterio.open(theirs_path) as src:
        assert src.transform == t
        theirs = src.read(1)
    assert np.all(ours != NODATA)
    d = distance_to_polyline(xs, ys, ridge)
    diff = np.abs(ours.astype(np.float64) - theirs)
    ulp = np.spacing(np.abs(ours))
    away, near = d > 10, d < 2
    print(
        f"gdal_grid linear: {np.sum(diff <= ulp)} of {diff.size} cells agree to a Float32 ulp; "
        f"{away.sum()} cells over 10 from the breakline, worst {diff[away].max():.2e}; "
        f"{near.sum()} within 2, {np.sum(diff[near] > 0.01)} differ by over 0.01, "
        f"worst {diff[near].max():.2f}"
    )
    # Away from the breakline both are the same Delaunay triangulation of the points.
    assert np.all(diff[away] <= ulp[away])
    # Near it, gdal_grid's unconstrained triangles cut across the ridge.
    assert np.mean(diff[near] > 0.01) > 0.5 and diff[near].max() > 5.0

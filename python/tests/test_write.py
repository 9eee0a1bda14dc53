"""Mesh.write: the command line's writers from Python, the format picked by the
extension, and the CRS carried to the file (read back by geopandas and pyproj)."""

from pathlib import Path

import numpy as np
import pytest

import islets


def lake_mesh(keep_islets=False):
    # A 4x4 square of land with z, a 2x2 lake in it, and a breakline on the land.
    pts = np.array(
        [
            [0, 0, 1.0], [4, 0, 2.0], [4, 4, 3.0], [0, 4, 2.0],
            [1, 1, 0.0], [3, 1, 0.0], [3, 3, 0.0], [1, 3, 0.0],
            [0.5, 0.25, 1.5], [3.5, 0.5, 2.5],
        ]
    )
    return islets.triangulate(
        pts, rings=[[0, 1, 2, 3], [4, 5, 6, 7]], breaklines=[[8, 9]], keep_islets=keep_islets
    )


def read_node(path):
    rows = Path(path).read_text().split("\n")
    n = int(rows[0].split()[0])
    return np.array([[float(v) for v in r.split()[1:4]] for r in rows[1 : n + 1]])


def read_ele(path):
    rows = Path(path).read_text().split("\n")
    m = int(rows[0].split()[0])
    return np.array([[int(v) for v in r.split()[1:4]] for r in rows[1 : m + 1]])


def test_node_and_ele_hold_the_mesh_exactly(tmp_path):
    mesh = lake_mesh()
    mesh.write(tmp_path / "m.node")
    mesh.write(str(tmp_path / "m.ele"))
    node = read_node(tmp_path / "m.node")
    assert np.array_equal(node[:, :2], mesh.points)
    assert np.array_equal(node[:, 2], mesh.z)
    assert np.array_equal(read_ele(tmp_path / "m.ele"), mesh.triangles)
    # No CRS, no .prj.
    assert not (tmp_path / "m.prj").exists()


def test_kept_islets_carry_their_region_in_the_ele(tmp_path):
    mesh = lake_mesh(keep_islets=True)
    assert np.any(mesh.regions != 0)
    mesh.write(tmp_path / "k.ele")
    rows = (tmp_path / "k.ele").read_text().split("\n")
    assert rows[0].split()[2] == "1"
    regions = [int(r.split()[4]) for r in rows[1 : len(mesh) + 1]]
    assert regions == mesh.regions.tolist()


def test_geojson_crs_round_trips_through_geopandas(tmp_path):
    geopandas = pytest.importorskip("geopandas")
    mesh = lake_mesh()
    mesh.crs = "EPSG:25832"
    mesh.write(tmp_path / "m.geojson")
    back = geopandas.read_file(tmp_path / "m.geojson")
    assert back.crs.to_epsg() == 25832
    assert len(back) == len(mesh)
    assert back["region"].tolist() == mesh.regions.tolist()
    # The CRS of a GeoDataFrame input reaches the file too.
    assert mesh.to_geopandas().crs == back.crs


def test_prj_beside_formats_without_a_crs_of_their_own(tmp_path):
    pyproj = pytest.importorskip("pyproj")
    mesh = lake_mesh()
    mesh.crs = pyproj.CRS.from_epsg(32633)
    mesh.write(tmp_path / "m.obj")
    prj = (tmp_path / "m.prj").read_text()
    assert pyproj.CRS.from_user_input(prj).to_epsg() == 32633


@pytest.mark.parametrize(
    "name, magic",
    [
        ("m.xml", b"<?xml"),
        ("m.tif", b"II*\x00"),
        ("m.glb", b"glTF"),
        ("m.html", b"<!DOCTYPE html"),
        ("m.svg", b"<svg"),
        ("m.ply", b"ply"),
    ],
)
def test_every_format_by_its_extension(tmp_path, name, magic):
    mesh = lake_mesh()
    mesh.write(tmp_path / name, cell=0.5 if name.endswith(".tif") else None)
    data = (tmp_path / name).read_bytes()
    assert data[: len(magic)].lower() == magic.lower(), data[:40]


def test_bad_writes_name_their_cause(tmp_path):
    mesh = lake_mesh()
    with pytest.raises(islets.IsletsError, match="unknown output format"):
        mesh.write(tmp_path / "m.docx")
    with pytest.raises(islets.IsletsError, match="cell size"):
        mesh.write(tmp_path / "m.tif")
    with pytest.raises(islets.IsletsError, match="cell must be a positive number"):
        mesh.write(tmp_path / "m.tif", cell=-1)
    with pytest.raises(OSError, match="no_such_dir"):
        mesh.write(tmp_path / "no_such_dir" / "m.ele")

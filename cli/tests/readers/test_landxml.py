"""islets' LandXML read by Python's own XML parser (xml.etree.ElementTree): the elements
and their order, points as "northing easting elevation" of the input's x y, faces whose
ids resolve, invisible islet faces; a hand-written survey controller file whose
breaklines become mesh edges; and the round trip (in, out, in again) giving the same
.ele and .node."""

import json
import xml.etree.ElementTree as ET
from pathlib import Path

from conftest import DATA, HERE

NS = "{http://www.landxml.org/schema/LandXML-1.2}"
AFRICA = DATA / "africa_l.poly"
CONTROLLER = HERE / "data" / "landxml-controller.xml"


def local(el):
    return el.tag.removeprefix(NS)


def kids(el):
    return [local(c) for c in el]


def stats(run, *args):
    p = run("triangulate", *args, "--stats", "--quiet")
    return json.loads(p.stderr.strip().splitlines()[-1])


def poly_points(path: Path):
    """The vertices of a .poly: {number: (x, y)}."""
    lines = [l.split("#")[0].split() for l in path.read_text().splitlines()]
    lines = [l for l in lines if l]
    n = int(lines[0][0])
    return {int(l[0]): (float(l[1]), float(l[2])) for l in lines[1 : n + 1]}


def read_node(path: Path):
    """A .node: {number: (x, y)}."""
    lines = [l.split() for l in path.read_text().splitlines() if l.strip() and not l.startswith("#")]
    n = int(lines[0][0])
    return {int(l[0]): (float(l[1]), float(l[2])) for l in lines[1 : n + 1]}


def read_ele(path: Path):
    lines = [l.split() for l in path.read_text().splitlines() if l.strip() and not l.startswith("#")]
    n = int(lines[0][0])
    return [tuple(int(v) for v in l[1:4]) for l in lines[1 : n + 1]]


def triples(text):
    v = [float(x) for x in text.split()]
    assert len(v) % 3 == 0
    return [tuple(v[i : i + 3]) for i in range(0, len(v), 3)]


def test_elements_order_points_and_faces(run, tmp_path):
    out = tmp_path / "tin.xml"
    s = stats(run, AFRICA, "--keep-islets", "--out", out)
    root = ET.parse(out).getroot()
    assert root.tag == NS + "LandXML"
    assert root.get("version") == "1.2"
    assert root.get("date") and root.get("time")
    assert kids(root) == ["Units", "Application", "Surfaces"]  # no CRS in a .poly
    assert kids(root.find(NS + "Units")) == ["Metric"]
    assert root.find(NS + "Units/" + NS + "Metric").get("linearUnit") == "meter"
    assert root.find(NS + "Application").get("name") == "islets"
    surfaces = root.find(NS + "Surfaces")
    assert kids(surfaces) == ["Surface"]
    surface = surfaces.find(NS + "Surface")
    assert kids(surface) == ["SourceData", "Definition"]
    assert kids(surface.find(NS + "SourceData")) == ["Boundaries"]
    bounds = surface.find(NS + "SourceData/" + NS + "Boundaries")
    assert len(bounds) == s["rings"]
    assert {b.get("bndType") for b in bounds} == {"outer", "void", "island"}
    assert all(kids(b) == ["PntList3D"] for b in bounds)
    definition = surface.find(NS + "Definition")
    assert definition.get("surfType") == "TIN"
    assert kids(definition) == ["Pnts", "Faces"]

    # P: "y x z" of the input's x y; ids 1..n in the input's order.
    given = poly_points(AFRICA)
    pnts = definition.find(NS + "Pnts")
    assert len(pnts) == s["vertices"] + s["steiner"]
    ids = {}
    for k, p in enumerate(pnts):
        assert local(p) == "P"
        n, e, z = (float(v) for v in p.text.split())
        assert int(p.get("id")) == k + 1
        assert given[k + 1] == (e, n), f"P {k + 1} is not northing easting of the input"
        assert z == 0.0
        ids[int(p.get("id"))] = (e, n)
    # Boundary vertices are points of the surface, northing first too.
    for b in bounds:
        ring = triples(b.find(NS + "PntList3D").text)
        assert ring[0] == ring[-1], "a closed ring"
        assert all((e, n) in given.values() for n, e, _ in ring)

    # F: three ids that resolve, counter-clockwise in (easting, northing).
    faces = definition.find(NS + "Faces")
    assert len(faces) == s["triangles"]
    invisible = 0
    for f in faces:
        a, b, c = (ids[int(v)] for v in f.text.split())
        cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        assert cross > 0, f"face {f.text} is not counter-clockwise"
        if f.get("i") == "1":
            invisible += 1
        else:
            assert f.get("i") is None
    assert invisible == s["islet_triangles"] > 0


def test_islet_faces_are_left_out_when_removed(run, tmp_path):
    out = tmp_path / "tin.xml"
    s = stats(run, AFRICA, "--out", out)
    faces = ET.parse(out).getroot().findall(".//" + NS + "F")
    assert len(faces) == s["triangles"]
    assert s["islet_triangles_removed"] > 0
    assert all(f.get("i") is None for f in faces)


def round_trip(run, tmp_path, source):
    """source -> a.{ele,node,xml}; a.xml -> b.*; b.xml -> c.*."""
    run("triangulate", source, "--out", tmp_path / "a.ele", "--out", tmp_path / "a.node",
        "--out", tmp_path / "a.xml", "--quiet")
    run("triangulate", tmp_path / "a.xml", "--out", tmp_path / "b.ele", "--out", tmp_path / "b.node",
        "--out", tmp_path / "b.xml", "--quiet")
    run("triangulate", tmp_path / "b.xml", "--out", tmp_path / "c.ele", "--out", tmp_path / "c.node",
        "--quiet")
    text = lambda name: (tmp_path / name).read_text()
    # Read back, the file gives the mesh it holds: the same triangles of the same points.
    assert text("a.ele") == text("b.ele")
    assert read_node(tmp_path / "a.node") == read_node(tmp_path / "b.node")
    # And from then on the same files.
    assert text("b.ele") == text("c.ele")
    assert text("b.node") == text("c.node")


def test_round_trip_africa(run, tmp_path):
    round_trip(run, tmp_path, AFRICA)


def test_round_trip_controller(run, tmp_path):
    round_trip(run, tmp_path, CONTROLLER)


def on_segment(p, a, b):
    """Where p lies strictly inside the segment a-b (0 < t < 1), or None."""
    if p in (a, b):
        return None
    cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    length = ((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2) ** 0.5
    if abs(cross) > 1e-9 * length * length:
        return None
    t = ((p[0] - a[0]) * (b[0] - a[0]) + (p[1] - a[1]) * (b[1] - a[1])) / (length * length)
    return t if 0 < t < 1 else None


def test_controller_breaklines_become_mesh_edges(run, tmp_path):
    s = stats(run, CONTROLLER, "--out", tmp_path / "s.ele", "--out", tmp_path / "s.node",
              "--out", tmp_path / "s.xml")
    # 19 CgPoints (one a pntRef to another), 5 pond, 3 + 2 breakline vertices.
    assert s["points"] == 29
    assert s["rings"] == 2 and s["breaklines"] == 2
    assert s["islet_triangles_removed"] > 0  # the pond
    nodes = read_node(tmp_path / "s.node")
    at = {xy: k for k, xy in nodes.items()}
    edges = set()
    for a, b, c in read_ele(tmp_path / "s.ele"):
        edges |= {frozenset(e) for e in ((a, b), (b, c), (c, a))}
    src = ET.parse(CONTROLLER).getroot()
    lines = src.findall(".//" + NS + "Breakline/" + NS + "PntList3D")
    assert len(lines) == 2
    checked = 0
    for pl in lines:
        v = [(e, n) for n, e, _ in triples(pl.text)]
        for a, b in zip(v, v[1:]):
            # The edge, or its pieces between the points that the mesh put on it.
            inner = sorted((t, k) for k, p in nodes.items() if (t := on_segment(p, a, b)) is not None)
            path = [at[a]] + [k for _, k in inner] + [at[b]]
            for u, w in zip(path, path[1:]):
                assert frozenset((u, w)) in edges, f"breakline edge {a}-{b} is not in the mesh"
            checked += 1
    assert checked == 3
    # The surface written keeps the CRS and the boundary types.
    out = ET.parse(tmp_path / "s.xml").getroot()
    assert out.find(NS + "CoordinateSystem").get("epsgCode") == "25832"
    types = [b.get("bndType") for b in out.iter(NS + "Boundary")]
    assert types == ["outer", "void"]
    assert len(list(out.iter(NS + "Breakline"))) == 2


def test_bad_file_names_the_line(run, tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text('<LandXML>\n<Surfaces><Surface name="s"><Definition surfType="TIN">\n'
                   '<Pnts><P id="1">0 0 0</P>\n<P id="2">1 1</P></Pnts>\n'
                   '</Definition></Surface></Surfaces>\n</LandXML>\n')
    p = run("triangulate", bad, "--out", tmp_path / "x.ele", ok=False)
    assert p.returncode != 0
    assert p.stderr.strip().splitlines() == [
        f'error: {bad}:4: P id="2" has 2 numbers; a surface point is "northing easting elevation"'
    ]

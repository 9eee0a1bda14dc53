"""The glTF binary (`--out tin.glb`): the Khronos validator, and trimesh reading it back
against the same TIN written as PLY (exact doubles, region and depth per face)."""

import json
import math
import random
import struct
import subprocess

import numpy as np
import pytest
import trimesh

from conftest import HERE, islets

X0, Y0 = 500_000.0, 5_700_000.0


def site(tmp_path):
    """A 200 x 150 site at UTM-sized coordinates: random points with z, a lake (a ring
    with an island ring inside it) and a breakline, as a .poly."""
    rnd = random.Random(11)
    outline = [(0, 0), (200, 0), (200, 150), (0, 150)]
    angles = np.linspace(0, 2 * math.pi, 13)[:-1]
    lake = [(60 + 30 * math.cos(a), 70 + 25 * math.sin(a)) for a in angles]
    island = [(60 + 8 * math.cos(a), 70 + 6 * math.sin(a)) for a in angles[::2]]
    ridge = [(120, 20), (150, 80), (170, 130)]
    pts, rings = [], []
    for ring in (outline, lake, island):
        rings.append(list(range(len(pts), len(pts) + len(ring))))
        pts += ring
    ridge_at = len(pts)
    pts += ridge
    while len(pts) < 600:
        pts.append((round(rnd.uniform(1, 199), 3), round(rnd.uniform(1, 149), 3)))
    segs = []
    for m, ring in enumerate(rings):
        segs += [(a, b, m + 1) for a, b in zip(ring, ring[1:] + ring[:1])]
    segs += [(ridge_at + k, ridge_at + k + 1, 9) for k in range(len(ridge) - 1)]
    poly = tmp_path / "site.poly"
    with poly.open("w") as f:
        f.write(f"{len(pts)} 2 1 0\n")
        for k, (x, y) in enumerate(pts):
            z = 250.0 + 0.1 * x + 6 * math.sin(y / 17) + (4.0 if ridge_at <= k < ridge_at + 3 else 0.0)
            f.write(f"{k} {X0 + x!r} {Y0 + y!r} {z!r}\n")
        f.write(f"{len(segs)} 1\n")
        for k, (a, b, m) in enumerate(segs):
            f.write(f"{k} {a} {b} {m}\n")
        f.write("0\n")
    return poly


def read_ply(path):
    """Vertices (x, y, z) and faces (a, b, c, region, depth) of islets' ASCII PLY."""
    lines = path.read_text().splitlines()
    end = lines.index("end_header")
    nv = next(int(l.split()[2]) for l in lines if l.startswith("element vertex"))
    verts = np.array([[float(v) for v in l.split()] for l in lines[end + 1:end + 1 + nv]])
    faces = np.array([[int(v) for v in l.split()[1:]] for l in lines[end + 1 + nv:]])
    return verts, faces


def glb_json(path):
    data = path.read_bytes()
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    assert (magic, version, length) == (b"glTF", 2, len(data))
    jlen, jtype = struct.unpack_from("<I4s", data, 12)
    assert jtype == b"JSON" and jlen % 4 == 0
    return json.loads(data[20:20 + jlen])


@pytest.mark.parametrize("keep", [False, True])
def test_glb_validates_and_reads_back(tmp_path, keep):
    poly = site(tmp_path)
    glb, ply = tmp_path / "tin.glb", tmp_path / "tin.ply"
    flags = ["--keep-islets"] if keep else []
    islets("triangulate", poly, *flags, "--out", glb, "--out", ply, "--quiet")

    report = subprocess.run(
        ["node", str(HERE / "validate_gltf.js"), str(glb)], capture_output=True, text=True, check=True
    )
    r = json.loads(report.stdout)
    print(
        f"validator (keep={keep}): {r['errors']} errors, {r['warnings']} warnings, "
        f"{r['infos']} infos, {r['hints']} hints; {r['info']['totalVertexCount']} vertices, "
        f"{r['info']['totalTriangleCount']} triangles"
    )
    assert r["errors"] == 0, r["messages"]

    verts, faces = read_ply(ply)
    # One glTF vertex per (point, region, depth) among the triangles.
    copies = {(v, f[3], f[4]) for f in faces for v in f[:3]}
    used = set(faces[:, :3].ravel())
    assert (len(copies) > len(used)) == keep

    doc = glb_json(glb)
    extras = doc["nodes"][0]["extras"]
    ox, oy, oz = extras["origin"]
    assert doc["nodes"][0]["translation"] == [ox, oz, -oy]
    assert (ox, oy) == (X0 + 100, Y0 + 75)

    scene = trimesh.load(glb, process=False)
    meshes = list(scene.geometry.values())
    assert len(meshes) == 1
    mesh = meshes[0]
    assert len(mesh.faces) == len(faces)
    assert len(mesh.vertices) == len(copies)
    assert r["info"]["totalVertexCount"] == len(copies)

    # The positions plus the recorded origin give the input's coordinates back, to
    # Float32 precision of the offsets from the origin (under 128 units: 2^-17).
    world = scene.to_geometry().vertices
    assert len(world) == len(copies)
    back = np.column_stack([world[:, 0], -world[:, 2], world[:, 1]])
    # Each glTF vertex is one of the PLY's; match them by their face corners.
    src = np.empty(len(mesh.vertices), dtype=int)
    src[mesh.faces.ravel()] = faces[:, :3].ravel()
    err = np.abs(back - verts[src])
    print(f"largest error of the positions plus origin: {err.max():.2e}")
    assert err.max() <= 2.0**-17
    # _REGION and _DEPTH are exact on every corner of every triangle.
    for name, column in [("_REGION", 3), ("_DEPTH", 4)]:
        values = np.asarray(mesh.vertex_attributes[name]).reshape(-1)
        assert np.all(values[mesh.faces] == faces[:, column : column + 1])
    assert set(np.asarray(mesh.vertex_attributes["_REGION"]).reshape(-1)) == set(faces[:, 3])
    # Faces keep their corners' order and point up.
    assert np.all(mesh.face_normals[:, 1] > 0)
    n = mesh.vertex_normals
    assert np.allclose(np.linalg.norm(n, axis=1), 1, atol=1e-5)

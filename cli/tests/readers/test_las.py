"""LAS and LAZ input checked against laspy: files laspy writes (every point format of LAS
1.2 and 1.4, LAS and LAZ, with classes, return numbers and a CRS) and two public samples
are triangulated by islets; the .node's coordinates, the filters, the class counts of
--stats, the .prj and the mesh must agree with what laspy and numpy say."""

import json
import shutil

import laspy
import numpy as np
import pyproj
import pytest

from conftest import HERE, islets

SAMPLES = [HERE / "data" / "las-autzen.las", HERE / "data" / "las-32-1-472-150-76.laz"]
# Point formats per version (LAS 1.2 has formats 0-3; 1.4 has 0-10).
CASES = [("1.2", f) for f in range(4)] + [("1.4", f) for f in range(11)]
N = 1500


def write_las(path, version, fmt, seed=0):
    """A file of N points: random classes (12 among them, which the las crate's own
    Classification refuses), return numbers with some 0, and EPSG:25832."""
    rng = np.random.default_rng(seed + 100 * fmt)
    header = laspy.LasHeader(point_format=fmt, version=version)
    header.scales = np.array([0.01, 0.001, 0.0025])
    header.offsets = np.array([512345.678, 6123456.7, -12.3])
    header.add_crs(pyproj.CRS.from_epsg(25832))
    las = laspy.LasData(header)
    las.x = rng.uniform(512000, 513000, N)
    las.y = rng.uniform(6123000, 6124000, N)
    las.z = rng.uniform(-10, 80, N)
    las.classification = rng.choice([1, 2, 6, 9, 12], N)
    top = 7 if fmt < 6 else 15
    nr = rng.integers(0, 4, N)
    nr[:3] = [0, 5, top]
    rn = np.where(nr == 0, rng.integers(0, 2, N), rng.integers(1, 5, N) % (nr + 1))
    rn[:3] = [0, 5, 3]
    las.number_of_returns = nr
    las.return_number = rn
    las.write(str(path))
    return path


def stats(p):
    return json.loads(p.stderr.strip().splitlines()[-1])


def node_xyz(path):
    """The .node's points as floats, in order."""
    lines = path.read_text().splitlines()
    n = int(lines[0].split()[0])
    rows = [ln.split() for ln in lines[1 : 1 + n]]
    return np.array([[float(v) for v in r[1:4]] for r in rows])


def ele(path, base):
    lines = path.read_text().splitlines()
    n = int(lines[0].split()[0])
    return np.array([[int(v) - base for v in ln.split()[1:4]] for ln in lines[1 : 1 + n]])


def triangulate(src, out, *flags):
    node, ele_ = out.with_suffix(".node"), out.with_suffix(".ele")
    p = islets("triangulate", src, "--out", node, "--out", ele_, "--stats", *flags)
    return p, node, ele_


def same_bits(got, want):
    """Equal as doubles, bit for bit."""
    got, want = np.asarray(got, dtype=np.float64), np.asarray(want, dtype=np.float64)
    assert got.shape == want.shape
    assert np.array_equal(got.view(np.uint64), want.view(np.uint64))


def laspy_xyz(las, mask=None):
    xyz = np.column_stack([np.asarray(las.x), np.asarray(las.y), np.asarray(las.z)])
    return xyz if mask is None else xyz[mask]


def check_prj(prj, las):
    want = las.header.parse_crs()
    assert want is not None
    text = prj.read_text()
    got = pyproj.CRS.from_user_input(text)
    if text.startswith("EPSG:"):
        assert got.to_epsg() == want.to_epsg()
    else:
        assert got == want


@pytest.mark.parametrize("version,fmt", CASES)
@pytest.mark.parametrize("ext", ["las", "laz"])
def test_laspy_files(tmp_path, version, fmt, ext):
    src = write_las(tmp_path / f"f.{ext}", version, fmt)
    las = laspy.read(str(src))
    assert las.header.point_format.id == fmt
    p, node, ele_ = triangulate(src, tmp_path / "all")
    same_bits(node_xyz(node), laspy_xyz(las))
    check_prj(node.with_suffix(".prj"), las)
    cls = np.asarray(las.classification)
    want = {str(c): int((cls == c).sum()) for c in np.unique(cls)}
    got = stats(p)["classes"]
    assert {k: v["read"] for k, v in got.items()} == want
    assert {k: v["kept"] for k, v in got.items()} == want
    assert stats(p)["read_ms"] >= 0
    # The same x y z as text, triangulated from .xyz: the same mesh.
    xyz = tmp_path / "same.xyz"
    xyz.write_text("".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in laspy_xyz(las).tolist()))
    _, node2, ele2 = triangulate(xyz, tmp_path / "text")
    same_bits(node_xyz(node2), laspy_xyz(las))
    assert np.array_equal(ele(ele_, 0), ele(ele2, 1))


@pytest.mark.parametrize("version,fmt", [("1.2", 1), ("1.4", 3), ("1.4", 6), ("1.4", 10)])
@pytest.mark.parametrize("ext", ["las", "laz"])
def test_filters_keep_what_laspy_masks_keep(tmp_path, version, fmt, ext):
    src = write_las(tmp_path / f"f.{ext}", version, fmt, seed=1)
    las = laspy.read(str(src))
    cls = np.asarray(las.classification)
    rn = np.asarray(las.return_number)
    nr = np.asarray(las.number_of_returns)
    # Documented: return number 0 or number of returns 0 is the pulse's only return.
    single = (rn == 0) | (nr == 0)
    masks = {
        ("--classes", "2,9"): np.isin(cls, [2, 9]),
        ("--returns", "first"): single | (rn == 1),
        ("--returns", "last"): single | (rn == nr),
        ("--classes", "12"): cls == 12,
    }
    for (flag, value), mask in masks.items():
        assert 0 < mask.sum() < len(mask)
        p, node, _ = triangulate(src, tmp_path / "f", flag, value)
        same_bits(node_xyz(node), laspy_xyz(las, mask))
        counts = stats(p)["classes"]
        for c in np.unique(cls):
            assert counts[str(c)]["read"] == int((cls == c).sum())
            assert counts[str(c)]["kept"] == int((mask & (cls == c)).sum())
    p = islets("triangulate", src, "--classes", "2,9", "--returns", "last", "--out",
               tmp_path / "both.node")
    both = np.isin(cls, [2, 9]) & (single | (rn == nr))
    same_bits(node_xyz(tmp_path / "both.node"), laspy_xyz(las, both))


def test_a_filter_keeping_nothing(tmp_path):
    src = write_las(tmp_path / "f.las", "1.2", 1)
    p = islets("triangulate", src, "--classes", "17", "--out", tmp_path / "x.ele", ok=False)
    assert p.returncode == 1
    assert p.stderr.startswith(f"error: {src}: --classes 17 keeps no point: {N} points read")


def test_class_300_is_refused(tmp_path):
    src = write_las(tmp_path / "f.las", "1.2", 1)
    p = islets("triangulate", src, "--classes", "2,300", "--out", tmp_path / "x.ele", ok=False)
    assert p.returncode != 0
    assert "300" in p.stderr
    assert "panicked" not in p.stderr


@pytest.mark.parametrize("sample", SAMPLES, ids=lambda s: s.name)
def test_public_samples(tmp_path, sample):
    las = laspy.read(str(sample))
    p, node, _ = triangulate(sample, tmp_path / "s")
    same_bits(node_xyz(node), laspy_xyz(las))
    cls = np.asarray(las.classification)
    got = stats(p)["classes"]
    assert {k: v["read"] for k, v in got.items()} == {
        str(c): int((cls == c).sum()) for c in np.unique(cls)
    }
    check_prj(node.with_suffix(".prj"), las)


@pytest.mark.parametrize("sample", SAMPLES, ids=lambda s: s.name)
def test_info_says_what_laspy_reads(sample):
    """`islets info` reads without triangulating: its counts, box, z range, classes and
    CRS against laspy's, with and without a class filter."""
    las = laspy.read(str(sample))
    info = json.loads(islets("info", sample).stdout)
    x, y, z = (np.asarray(a) for a in (las.x, las.y, las.z))
    assert info["points"] == len(x) and info["has_z"]
    assert info["bbox"] == [x.min(), y.min(), x.max(), y.max()]
    assert info["z_range"] == [z.min(), z.max()]
    assert info["crs"]["epsg"] == las.header.parse_crs().to_epsg()
    cls = np.asarray(las.classification)
    assert {k: v["read"] for k, v in info["classes"].items()} == {
        str(c): int((cls == c).sum()) for c in np.unique(cls)
    }
    ground = json.loads(islets("info", sample, "--classes", "2").stdout)
    assert ground["points"] == int((cls == 2).sum())
    assert ground["classes"]["2"]["kept"] == ground["points"]


def one_error_naming(p, path):
    assert p.returncode == 1, p.stderr
    assert "panicked" not in p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert lines[0].startswith(f"error: {path}: "), p.stderr


@pytest.mark.parametrize("ext", ["las", "laz"])
def test_cut_and_garbled_files(tmp_path, ext):
    src = write_las(tmp_path / f"whole.{ext}", "1.4", 6)
    data = src.read_bytes()
    for k, cut in enumerate([3, 100, 300, len(data) // 2, len(data) - 1]):
        bad = tmp_path / f"cut{k}.{ext}"
        bad.write_bytes(data[:cut])
        one_error_naming(islets("triangulate", bad, "--out", tmp_path / "x.ele", ok=False), bad)
    wrong = tmp_path / f"wrong.{ext}"
    wrong.write_bytes(b"LASX" + data[4:])
    p = islets("triangulate", wrong, "--out", tmp_path / "x.ele", ok=False)
    one_error_naming(p, wrong)
    assert "header" in p.stderr
    version = tmp_path / f"version.{ext}"
    version.write_bytes(data[:24] + bytes([7, 9]) + data[26:])
    one_error_naming(islets("triangulate", version, "--out", tmp_path / "x.ele", ok=False),
                     version)
    text = tmp_path / f"text.{ext}"
    shutil.copy(HERE / "conftest.py", text)
    one_error_naming(islets("triangulate", text, "--out", tmp_path / "x.ele", ok=False), text)

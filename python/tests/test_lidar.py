"""The LiDAR route of python/README.md: laspy's arrays into islets.triangulate."""

import pathlib

import laspy
import numpy as np
import pytest
from shapely.geometry import MultiPoint

import islets

SAMPLE = (pathlib.Path(__file__).resolve().parents[2] / "cli" / "tests" / "readers" / "data"
          / "las-32-1-472-150-76.laz")


def test_laspy_arrays_triangulate():
    las = laspy.read(str(SAMPLE))
    keep = np.isin(las.classification, [2, 9])
    assert 0 < keep.sum() < len(keep)
    xyz = np.column_stack([las.x, las.y, las.z])[keep]
    mesh = islets.triangulate(xyz)
    # The input's doubles, bit for bit, and z from the third column.
    assert np.array_equal(mesh.points.view(np.uint64), xyz[:, :2].copy().view(np.uint64))
    assert np.array_equal(mesh.z, xyz[:, 2])
    # The triangles cover the convex hull of the points, counter-clockwise.
    p = mesh.points
    t = mesh.triangles.astype(np.int64)
    a, b, c = p[t[:, 0]], p[t[:, 1]], p[t[:, 2]]
    area = 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
                  - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
    assert (area > 0).all()
    assert area.sum() == pytest.approx(MultiPoint(xyz[:, :2].tolist()).convex_hull.area,
                                       rel=1e-12)

"""The 3-D HTML view in Debian's Chromium (headless, WebGL on SwiftShader), driven by
view_check.mjs through playwright-core: the page loads with no console error and no
request, shows terrain, and its drag, slider and wheel change the picture; above the
level-of-detail threshold a drag draws the coarse mesh and the picture after it is the
full mesh's, pixel for pixel.

ISLETS_UPDATE_SCREENSHOT=1 makes the demo test write its screenshot to
docs/images/view.png."""

import json
import math
import os
import random
import subprocess
from pathlib import Path

import pytest

from conftest import DATA, HERE, ROOT, islets

SCRIPT = HERE / "view_check.mjs"
SCREENSHOT = ROOT / "docs" / "images" / "view.png"


def view(page: Path, *flags) -> dict:
    """What view_check.mjs saw on `page`."""
    p = subprocess.run(
        ["node", str(SCRIPT), str(page), *map(str, flags)],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=HERE,
    )
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def assert_clean(seen: dict):
    assert seen["ready"], seen["failure"]
    assert seen["errors"] == []
    assert seen["failed"] == []
    assert seen["remote"] == []


def assert_controls(seen: dict):
    """A drag and the wheel change the picture; zooming in fills more of the view."""
    assert seen["drag"]["difference"] > 0.02
    wheel = seen["wheel"]
    assert wheel["distAfter"] < wheel["distBefore"]
    assert wheel["difference"] > 0.02
    assert wheel["coverageAfter"] > wheel["coverageBefore"]


def assert_no_lod(seen: dict, triangles: int):
    """Below the threshold there is no coarse mesh: every frame draws all triangles."""
    assert seen["lod"] is None
    d = seen["lodDrag"]
    assert d["coarseFrames"] == 0
    assert d["fullFrames"] >= 1
    assert d["drawnAfter"] == triangles
    assert d["coarse"]["drawn"] == triangles
    assert d["coarse"]["attribute"] == "full"
    assert d["coarse"]["versusFull"]["share"] == 0


def page_meta(page: Path) -> dict:
    return json.loads(page.read_text().split('id="meta">')[1].split("</script>")[0])


def hill_and_lake(path: Path, with_z: bool = True, random_points: int = 0):
    """A 1 km square of survey points on a hill (z 5-125 m) with a round lake at 8 m in
    the low corner, as GeoJSON: the square and the lake (a hole) as a polygon, the
    points as a MultiPoint. The points are on a 41 x 41 grid, or `random_points` of
    them at random (always the same)."""

    def height(x, y):
        return 5 + 20 * x / 1000 + 100 * math.exp(-((x - 650) ** 2 + (y - 600) ** 2) / 50_000)

    lake_c, lake_r = (250.0, 280.0), 130.0
    n = 41
    points = []
    for i in range(n):
        for j in range(n):
            x, y = 1000 * i / (n - 1), 1000 * j / (n - 1)
            if 0 < i < n - 1 and 0 < j < n - 1 and math.dist((x, y), lake_c) > lake_r + 12:
                points.append([x, y, height(x, y)])
    if random_points:
        rng = random.Random(28)
        points = []
        while len(points) < random_points:
            x, y = round(rng.uniform(1, 999), 3), round(rng.uniform(1, 999), 3)
            if math.dist((x, y), lake_c) > lake_r + 2:
                points.append([x, y, round(height(x, y), 3)])
    outer = [[0, 0], [1000, 0], [1000, 1000], [0, 1000], [0, 0]]
    outer = [[x, y, height(x, y)] for x, y in outer]
    lake = []
    for k in range(32):
        a = 2 * math.pi * k / 32
        lake.append([lake_c[0] + lake_r * math.cos(a), lake_c[1] + lake_r * math.sin(a), 8.0])
    lake.append(lake[0])
    strip = (lambda c: c) if with_z else (lambda c: c[:2])
    doc = {
        "type": "FeatureCollection",
        "features": [
            {
                "type": "Feature",
                "properties": {},
                "geometry": {
                    "type": "Polygon",
                    "coordinates": [[strip(c) for c in outer], [strip(c) for c in lake]],
                },
            },
            {
                "type": "Feature",
                "properties": {},
                "geometry": {"type": "MultiPoint", "coordinates": [strip(c) for c in points]},
            },
        ],
    }
    path.write_text(json.dumps(doc))


def test_africa_loads_shows_terrain_and_answers_drag_and_wheel(tmp_path):
    page = tmp_path / "africa.html"
    islets("triangulate", DATA / "africa_l.poly", "--out", page)
    seen = view(page)
    assert_clean(seen)
    assert seen["webgl"] == 2
    assert seen["coverage"] >= 1 / 3
    # The lakes are there as water although their triangles were removed.
    assert seen["colours"]["water"] > 0.002
    assert "319 rings" in seen["legend"]
    assert "africa_l.poly" in seen["legend"]
    assert_controls(seen)
    assert_no_lod(seen, page_meta(page)["triangles"])
    # No z: nothing to exaggerate, and the page says so.
    assert seen["sliderDisabled"]
    assert "no relief" in seen["legend"]


def test_demo_page_and_its_screenshot(tmp_path):
    islets("demo", "--dir", tmp_path, "--quiet")
    page = tmp_path / "demo.html"
    shot = tmp_path / "view.png"
    seen = view(page, "--shot", shot)
    assert_clean(seen)
    assert seen["coverage"] >= 1 / 3
    assert seen["colours"]["water"] > 0.002
    assert_controls(seen)
    assert 10_000 < seen["shotBytes"] <= 150_000
    if os.environ.get("ISLETS_UPDATE_SCREENSHOT") == "1":
        SCREENSHOT.parent.mkdir(parents=True, exist_ok=True)
        SCREENSHOT.write_bytes(shot.read_bytes())


@pytest.mark.parametrize("keep", [False, True])
def test_hill_with_a_lake_in_hypsometric_colours(tmp_path, keep):
    src = tmp_path / "hill.geojson"
    hill_and_lake(src)
    page = tmp_path / "hill.html"
    islets("triangulate", src, "--out", page, *(["--keep-islets"] if keep else []))
    seen = view(page)
    assert_clean(seen)
    assert seen["coverage"] >= 1 / 3
    c = seen["colours"]
    # Low green, high tan/brown, and the lake.
    assert c["green"] > 0.02, c
    assert c["brown"] > 0.02, c
    assert c["water"] > 0.01, c
    assert_controls(seen)
    assert not seen["sliderDisabled"]
    slider = seen["slider"]
    assert slider["after"] > slider["before"]
    assert slider["difference"] > 0.02
    assert "height" in seen["legend"]
    assert_no_lod(seen, page_meta(page)["triangles"])


def test_webgl1_fallback_draws_the_same_kind_of_picture(tmp_path):
    src = tmp_path / "hill.geojson"
    hill_and_lake(src)
    page = tmp_path / "hill.html"
    islets("triangulate", src, "--out", page)
    seen = view(page, "--webgl1")
    assert_clean(seen)
    assert seen["webgl"] == 1
    assert seen["coverage"] >= 1 / 3
    assert seen["colours"]["brown"] > 0.02
    assert_controls(seen)


def test_flat_mesh_without_z_and_islets(tmp_path):
    src = tmp_path / "flat.geojson"
    hill_and_lake(src, with_z=False)
    page = tmp_path / "flat.html"
    islets("triangulate", src, "--out", page)
    seen = view(page)
    assert_clean(seen)
    assert seen["coverage"] >= 1 / 3
    assert seen["colours"]["water"] > 0.01
    assert seen["colours"]["brown"] < 0.001
    assert seen["sliderDisabled"]
    assert_controls(seen)


def test_two_triangles(tmp_path):
    src = tmp_path / "square.xyz"
    src.write_text("0 0 1\n10 0 2\n10 10 3\n0 10 2\n")
    page = tmp_path / "square.html"
    islets("triangulate", src, "--out", page)
    meta = page_meta(page)
    assert meta["triangles"] == 2
    assert meta["vertices"] == 4
    seen = view(page)
    assert_clean(seen)
    assert seen["coverage"] >= 1 / 3
    assert "2 triangles" in seen["legend"]
    assert_controls(seen)
    assert_no_lod(seen, 2)


def test_level_of_detail_above_the_threshold(tmp_path):
    """150,000 random points (300,130 triangles, above the threshold of 150,000): the
    page builds a coarse mesh of about 50,000 triangles, a drag draws it, and once the
    input is idle the full mesh is drawn again, the same picture as a full frame drawn
    afresh from that view, pixel for pixel (the same draw call with the same state on
    the same rasteriser, so no tolerance)."""
    src = tmp_path / "big.geojson"
    hill_and_lake(src, random_points=150_000)
    page = tmp_path / "big.html"
    islets("triangulate", src, "--out", page)
    triangles = page_meta(page)["triangles"]
    assert triangles > 300_000
    seen = view(page)
    assert_clean(seen)
    lod = seen["lod"]
    assert lod["used"]
    assert lod["fullTriangles"] == triangles
    assert lod["threshold"] < triangles
    assert 0.7 * lod["target"] <= lod["coarseTriangles"] <= 1.3 * lod["target"], lod
    assert lod["coarseTriangles"] * 4 < triangles
    # The lake's ring and water vertices keep their own clusters.
    assert lod["pinned"] > 0
    d = seen["lodDrag"]
    assert d["attributeBefore"] == "full"
    assert d["coarseFrames"] >= 1
    assert d["fullFrames"] >= 1
    assert d["drawnAfter"] == triangles
    assert d["attributeAfter"] == "full"
    assert d["versusFull"]["share"] == 0, d["versusFull"]
    # The coarse frame: fewer triangles, another picture, but the same terrain.
    c = d["coarse"]
    assert c["drawn"] == lod["coarseTriangles"]
    assert c["attribute"] == "coarse"
    assert c["versusFull"]["share"] > 0
    assert c["difference"] < 0.02, c
    assert abs(c["coverage"] - d["coverageFull"]) < 0.01
    assert c["colours"]["water"] > 0.01
    assert abs(c["colours"]["water"] - d["coloursFull"]["water"]) < 0.002
    assert_controls(seen)

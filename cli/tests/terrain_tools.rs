//! Part B: interpolation and contours on planar surfaces, and the demo rendered to PNG.

mod common;

use std::fmt::Write as _;
use std::path::Path;
use std::time::Duration;

use common::{data_dir, islets, temp_dir};

const T: Duration = Duration::from_secs(120);

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

const PLANE: (f64, f64, f64) = (0.75, -1.25, 30.0);

fn plane(x: f64, y: f64) -> f64 {
    PLANE.0 * x + PLANE.1 * y + PLANE.2
}

/// A 100 x 100 survey on the plane: corners plus random points, and a square lake
/// (40..60) given as a GeoJSON ring on the plane too.
fn survey(tmp: &Path) -> (String, String) {
    let mut seed = 11;
    let mut xyz = String::from("x y z\n");
    for (x, y) in [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (0.0, 100.0)] {
        let _ = writeln!(xyz, "{x} {y} {}", plane(x, y));
    }
    for _ in 0..400 {
        let (x, y) = (lcg(&mut seed) * 100.0, lcg(&mut seed) * 100.0);
        if (38.0..62.0).contains(&x) && (38.0..62.0).contains(&y) {
            continue;
        }
        let _ = writeln!(xyz, "{x:?} {y:?} {:?}", plane(x, y));
    }
    let lake = [
        [40.0, 40.0],
        [60.0, 40.0],
        [60.0, 60.0],
        [40.0, 60.0],
        [40.0, 40.0],
    ]
    .map(|[x, y]| format!("[{x},{y},{}]", plane(x, y)))
    .join(",");
    let gj = format!(
        r#"{{"type":"Feature","properties":{{}},"geometry":{{"type":"Polygon","coordinates":[[{lake}]]}}}}"#
    );
    let (p, r) = (tmp.join("survey.xyz"), tmp.join("lake.geojson"));
    std::fs::write(&p, xyz).expect("write");
    std::fs::write(&r, gj).expect("write");
    (s(&p).to_string(), s(&r).to_string())
}

#[test]
fn interpolation_is_exact_on_a_plane() {
    let tmp = temp_dir("interp");
    let (pts, lake) = survey(&tmp);
    let mut seed = 5;
    let mut q = String::from("x,y\n");
    let mut want = Vec::new();
    for _ in 0..300 {
        let (x, y) = (lcg(&mut seed) * 100.0, lcg(&mut seed) * 100.0);
        let _ = writeln!(q, "{x:?},{y:?}");
        want.push((x, y));
    }
    // Inside the lake, outside the survey, and on a corner.
    for (x, y) in [(50.0, 50.0), (150.0, 20.0), (-1.0, -1.0), (0.0, 0.0)] {
        let _ = writeln!(q, "{x:?},{y:?}");
        want.push((x, y));
    }
    let at = tmp.join("q.csv");
    std::fs::write(&at, q).expect("write");
    let out = tmp.join("z.csv");
    let r = islets(
        &[
            "interpolate",
            &pts,
            "--rings",
            &lake,
            "--convex-hull",
            "--at",
            s(&at),
            "--out",
            s(&out),
        ],
        None,
        T,
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(
        r.stderr.contains("outside") && r.stderr.contains("islet"),
        "no note: {}",
        r.stderr
    );
    let text = std::fs::read_to_string(&out).expect("out");
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), want.len());
    let (mut ok, mut islet, mut outside) = (0, 0, 0);
    for (row, &(x, y)) in rows.iter().zip(&want) {
        let in_lake = (40.0..=60.0).contains(&x) && (40.0..=60.0).contains(&y);
        let in_box = (0.0..=100.0).contains(&x) && (0.0..=100.0).contains(&y);
        match row[3] {
            "ok" => {
                ok += 1;
                let z: f64 = row[2].parse().expect("z");
                let e = plane(x, y);
                assert!(
                    (z - e).abs() <= 1e-9 * e.abs().max(1.0),
                    "z({x}, {y}) = {z}, plane {e}"
                );
                assert!(
                    in_box && !(in_lake && (41.0..59.0).contains(&x) && (41.0..59.0).contains(&y))
                );
            }
            "islet" => {
                islet += 1;
                assert!(row[2].is_empty() && in_lake, "({x}, {y}) islet");
            }
            "outside" => {
                outside += 1;
                assert!(row[2].is_empty() && !in_box, "({x}, {y}) outside");
            }
            other => panic!("status {other}"),
        }
    }
    assert!(
        ok > 250 && islet >= 1 && outside == 2,
        "ok {ok} islet {islet} outside {outside}"
    );

    // The same through a written .node + .ele.
    let (node, ele) = (tmp.join("tin.node"), tmp.join("tin.ele"));
    let r = islets(
        &[
            "triangulate",
            &pts,
            "--rings",
            &lake,
            "--out",
            s(&node),
            "--out",
            s(&ele),
            "--quiet",
        ],
        None,
        T,
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let r = islets(
        &["interpolate", s(&ele), "--at", s(&at), "--quiet"],
        None,
        T,
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    for (line, &(x, y)) in r.stdout.lines().skip(1).zip(&want) {
        let f: Vec<&str> = line.split(',').collect();
        if f[3] == "ok" {
            let z: f64 = f[2].parse().expect("z");
            assert!((z - plane(x, y)).abs() <= 1e-9 * plane(x, y).abs().max(1.0));
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn contours_of_a_plane_are_straight_lines_at_their_heights() {
    let tmp = temp_dir("contours");
    let (pts, _) = survey(&tmp);
    let out = tmp.join("c.geojson");
    let dz = 7.0;
    let r = islets(
        &[
            "contours",
            "--interval",
            &dz.to_string(),
            &pts,
            "--out",
            s(&out),
        ],
        None,
        T,
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let g: geojson::GeoJson = std::fs::read_to_string(&out)
        .expect("out")
        .parse()
        .expect("GeoJSON");
    let geojson::GeoJson::FeatureCollection(fc) = g else {
        panic!("not a collection")
    };
    let mut levels: Vec<f64> = Vec::new();
    for f in &fc.features {
        let z = f.properties.as_ref().expect("props")["z"]
            .as_f64()
            .expect("z");
        assert!(
            (z / dz - (z / dz).round()).abs() < 1e-9,
            "level {z} not a multiple of {dz}"
        );
        let geojson::GeometryValue::LineString { coordinates } =
            &f.geometry.as_ref().expect("geom").value
        else {
            panic!("not a LineString")
        };
        assert!(coordinates.len() >= 2);
        let p: Vec<[f64; 2]> = coordinates
            .iter()
            .map(|c| [c.as_slice()[0], c.as_slice()[1]])
            .collect();
        for q in &p {
            assert!(
                (plane(q[0], q[1]) - z).abs() < 1e-9 * z.abs().max(1.0),
                "{q:?} is not at {z}"
            );
        }
        let (a, b) = (p[0], p[p.len() - 1]);
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        for q in &p {
            let cross = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]);
            assert!(
                cross.abs() <= 1e-9 * len * 100.0,
                "contour {z} is not straight"
            );
        }
        levels.push(z);
    }
    // One straight line per level that crosses the square (the plane has no lake here); a
    // level met only at a corner is a point, not a line.
    let corners = [
        plane(0.0, 0.0),
        plane(100.0, 0.0),
        plane(100.0, 100.0),
        plane(0.0, 100.0),
    ];
    let (lo, hi) = corners
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    let expected: Vec<f64> = ((lo / dz).ceil() as i64..=(hi / dz).floor() as i64)
        .map(|k| k as f64 * dz)
        .filter(|&z| lo < z && z < hi)
        .collect();
    levels.sort_by(f64::total_cmp);
    assert_eq!(levels, expected);
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn demo_writes_a_picture_that_renders() {
    let tmp = temp_dir("demo");
    let r = islets(&["demo", "--dir", s(&tmp), "--quiet"], None, T);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let svg = std::fs::read_to_string(tmp.join("demo.svg")).expect("demo.svg");
    let obj = std::fs::read_to_string(tmp.join("demo.obj")).expect("demo.obj");
    let faces = obj.lines().filter(|l| l.starts_with("f ")).count();
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let tris = doc
        .descendants()
        .filter(|n| n.has_tag_name("polygon") && n.attribute("class") == Some("land"))
        .count();
    assert_eq!(tris, faces);
    // The bundled file is the data folder's, and gives its expected count.
    let manifest: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(data_dir().join("gshhg_basemap/manifest.json")).expect("m"),
    )
    .expect("json");
    assert_eq!(
        faces as u64,
        manifest["africa_l"]["expected_triangles"]
            .as_u64()
            .expect("count")
    );

    let tree =
        resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default()).expect("usvg parses");
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).expect("pixmap");
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pixmap.as_mut(),
    );
    let px = pixmap.pixels();
    let non_white = px
        .iter()
        .filter(|p| (p.red(), p.green(), p.blue()) != (255, 255, 255))
        .count();
    let blue = px
        .iter()
        .filter(|p| i32::from(p.blue()) > i32::from(p.red()) + 40 && p.blue() > p.green())
        .count();
    assert!(
        non_white * 10 > px.len(),
        "only {non_white} of {} pixels drawn",
        px.len()
    );
    assert!(blue > 100, "no lakes visible ({blue} blue pixels)");
    pixmap.save_png(tmp.join("demo.png")).expect("png");
    if let Ok(dir) = std::env::var("ISLETS_KEEP_DEMO") {
        let _ = std::fs::copy(tmp.join("demo.png"), Path::new(&dir).join("demo.png"));
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

/// A tiny interval asks for more levels than any integer holds: the error counts them
/// (it once subtracted saturated i64 level numbers, which overflowed).
#[test]
fn too_many_contour_levels_is_an_error_that_counts_them() {
    let pts = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    let (z, tris) = ([-1.0, 0.0, 1.0], [[0, 1, 2]]);
    for (interval, at_least) in [(1e-300, 1e300), (1e-5, 1.5e5)] {
        let err = islets_cli::tools::contours(&pts, &z, &tris, interval, 0.0).unwrap_err();
        let count: f64 = err
            .split("gives ")
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("no level count in {err:?}"));
        assert!(count >= at_least, "{err}");
    }
    let ok = islets_cli::tools::contours(&pts, &z, &tris, 2e-5, 0.0).expect("100001 levels");
    assert!(!ok.is_empty());
}

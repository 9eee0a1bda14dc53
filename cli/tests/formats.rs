//! Part B: every input format (corpus files converted here to GeoJSON, WKT and XYZ)
//! gives the same mesh as the original; every output format read back agrees with the
//! triangle count; bad files give one `error: FILE:LINE:` line.

mod common;

use std::fmt::Write as _;
use std::path::Path;
use std::time::Duration;

use common::{data_dir, islets, temp_dir};
use islets_cli::formats;
use islets_cli::Terrain;
use serde_json::Value;

const T: Duration = Duration::from_secs(120);

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// Triangle count of a successful run with `--stats`.
fn count(args: &[&str]) -> u64 {
    let mut a = args.to_vec();
    a.extend(["--stats", "--quiet"]);
    let r = islets(&a, None, T);
    assert_eq!(r.code, Some(0), "islets {args:?}: {}", r.stderr);
    let v: Value = serde_json::from_str(r.stderr.trim()).expect("stats json");
    v["triangles"].as_u64().expect("triangles")
}

/// Points not used by any ring or breakline.
fn free_points(t: &Terrain) -> Vec<usize> {
    let mut used = vec![false; t.points.len()];
    for p in t.rings.iter().chain(&t.breaklines) {
        for &v in p {
            used[v as usize] = true;
        }
    }
    (0..t.points.len()).filter(|&i| !used[i]).collect()
}

fn pos(t: &Terrain, v: u32) -> String {
    let p = t.points[v as usize];
    if t.has_z {
        format!("[{:?},{:?},{:?}]", p[0], p[1], t.z[v as usize])
    } else {
        format!("[{:?},{:?}]", p[0], p[1])
    }
}

/// The terrain as GeoJSON: a Polygon per ring (closed), a LineString per breakline and a
/// MultiPoint of the free points; `with_points` false leaves the points out.
fn to_geojson(t: &Terrain, with_points: bool) -> String {
    let mut f: Vec<String> = Vec::new();
    for r in &t.rings {
        let c: Vec<String> = r.iter().chain(r.first()).map(|&v| pos(t, v)).collect();
        f.push(format!(
            r#"{{"type":"Feature","properties":{{}},"geometry":{{"type":"Polygon","coordinates":[[{}]]}}}}"#,
            c.join(",")
        ));
    }
    for b in &t.breaklines {
        let c: Vec<String> = b.iter().map(|&v| pos(t, v)).collect();
        f.push(format!(
            r#"{{"type":"Feature","properties":{{}},"geometry":{{"type":"LineString","coordinates":[{}]}}}}"#,
            c.join(",")
        ));
    }
    let free = free_points(t);
    if with_points && !free.is_empty() {
        let c: Vec<String> = free.iter().map(|&v| pos(t, v as u32)).collect();
        f.push(format!(
            r#"{{"type":"Feature","properties":{{}},"geometry":{{"type":"MultiPoint","coordinates":[{}]}}}}"#,
            c.join(",")
        ));
    }
    format!(
        r#"{{"type":"FeatureCollection","features":[{}]}}"#,
        f.join(",\n")
    )
}

fn wkt_pos(t: &Terrain, v: u32) -> String {
    let p = t.points[v as usize];
    if t.has_z {
        format!("{:?} {:?} {:?}", p[0], p[1], t.z[v as usize])
    } else {
        format!("{:?} {:?}", p[0], p[1])
    }
}

/// The terrain as WKT, one geometry per line (a polygon over two lines, to test that).
fn to_wkt(t: &Terrain) -> String {
    let z = if t.has_z { " Z" } else { "" };
    let mut out = String::new();
    for r in &t.rings {
        let c: Vec<String> = r.iter().chain(r.first()).map(|&v| wkt_pos(t, v)).collect();
        let _ = writeln!(out, "POLYGON{z} (\n({}))", c.join(", "));
    }
    for b in &t.breaklines {
        let c: Vec<String> = b.iter().map(|&v| wkt_pos(t, v)).collect();
        let _ = writeln!(out, "LINESTRING{z} ({})", c.join(", "));
    }
    for v in free_points(t) {
        let _ = writeln!(out, "POINT{z} ({})", wkt_pos(t, v as u32));
    }
    out
}

fn to_xyz(t: &Terrain, which: &[usize]) -> String {
    let mut out = String::from("# x y z\n");
    for &i in which {
        let p = t.points[i];
        let _ = writeln!(
            out,
            "{:?} {:?} {:?}",
            p[0],
            p[1],
            if t.has_z { t.z[i] } else { 0.0 }
        );
    }
    out
}

#[test]
fn geojson_wkt_and_xyz_inputs_match_the_poly() {
    let dir = data_dir();
    let tmp = temp_dir("inputs");
    for rel in [
        "triangle_pypi/A.poly",
        "earcut/poly/dude.poly",
        "gshhg_basemap/australia_l.poly",
        "triangle_pypi/face.poly",
        "cdt/poly/Constrained_Sweden.poly",
    ] {
        let src = dir.join(rel);
        let t = formats::read(s(&src), None).expect("read");
        let want = count(&["triangulate", s(&src)]);
        assert!(want > 0, "{rel}");
        let stem = rel.replace('/', "_");

        let gj = tmp.join(format!("{stem}.geojson"));
        std::fs::write(&gj, to_geojson(&t, true)).expect("write");
        assert_eq!(count(&["triangulate", s(&gj)]), want, "{rel} as GeoJSON");

        let wkt = tmp.join(format!("{stem}.wkt"));
        std::fs::write(&wkt, to_wkt(&t)).expect("write");
        assert_eq!(count(&["triangulate", s(&wkt)]), want, "{rel} as WKT");

        // --from overrides the extension.
        let odd = tmp.join(format!("{stem}.data"));
        std::fs::write(&odd, to_wkt(&t)).expect("write");
        assert_eq!(
            count(&["triangulate", s(&odd), "--from", "wkt"]),
            want,
            "{rel} --from wkt"
        );

        // Survey points as XYZ, rings from GeoJSON.
        let xyz = tmp.join(format!("{stem}.xyz"));
        std::fs::write(&xyz, to_xyz(&t, &free_points(&t))).expect("write");
        let rings = tmp.join(format!("{stem}_rings.geojson"));
        std::fs::write(&rings, to_geojson(&t, false)).expect("write");
        if !free_points(&t).is_empty() {
            assert_eq!(
                count(&["triangulate", s(&xyz), "--rings", s(&rings)]),
                want,
                "{rel} as XYZ + --rings"
            );
        }
    }
    // Point sets: .node against XYZ and CSV of the same points.
    for rel in [
        "triangle_pypi/dots.node",
        "terrain_matplotlib/topobathy.node",
    ] {
        let src = dir.join(rel);
        let t = formats::read(s(&src), None).expect("read");
        let want = count(&["triangulate", s(&src)]);
        let all: Vec<usize> = (0..t.points.len()).collect();
        let xyz = tmp.join("points.xyz");
        std::fs::write(&xyz, to_xyz(&t, &all)).expect("write");
        assert_eq!(count(&["triangulate", s(&xyz)]), want, "{rel} as XYZ");
        let csv = tmp.join("points.csv");
        let text = to_xyz(&t, &all)
            .replace("# x y z", "easting,northing,elevation")
            .replace(' ', ",");
        std::fs::write(&csv, text).expect("write");
        assert_eq!(count(&["triangulate", s(&csv)]), want, "{rel} as CSV");
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn every_output_reads_back() {
    let dir = data_dir();
    let tmp = temp_dir("outputs");
    for (rel, keep) in [
        ("triangle_pypi/A.poly", false),
        ("gshhg_basemap/africa_l.poly", true),
    ] {
        let src = dir.join(rel);
        let o = |ext: &str| tmp.join(format!("tin.{ext}"));
        let (ele, node, obj, ply, gj, svg) = (
            o("ele"),
            o("node"),
            o("obj"),
            o("ply"),
            o("geojson"),
            o("svg"),
        );
        let mut args = vec![
            "triangulate",
            s(&src),
            "--out",
            s(&ele),
            "--out",
            s(&node),
            "--out",
            s(&obj),
            "--out",
            s(&ply),
            "--out",
            s(&gj),
            "--out",
            s(&svg),
            "--stats",
            "--quiet",
        ];
        if keep {
            args.push("--keep-islets");
        }
        let r = islets(&args, None, T);
        assert_eq!(r.code, Some(0), "{rel}: {}", r.stderr);
        let stats: Value = serde_json::from_str(r.stderr.trim()).expect("stats");
        let n = stats["triangles"].as_u64().expect("n") as usize;
        let points = stats["points"].as_u64().expect("points") as usize;
        for key in [
            "delaunay_ms",
            "constrain_ms",
            "islets_ms",
            "total_ms",
            "workspace_bytes",
            "min_angle_deg",
            "duplicates",
            "islet_triangles",
        ] {
            assert!(stats[key].is_number(), "stats lack {key}: {stats}");
        }
        assert!(stats["min_angle_deg"].as_f64().expect("angle") > 0.0);

        // .node + .ele: read back with the library and check against the input.
        let t = formats::read(s(&src), None).expect("read");
        let nt = islets_cli::formats::poly::read_node(
            s(&node),
            &std::fs::read_to_string(&node).expect("node"),
        )
        .expect("node parses");
        assert_eq!(nt.points, t.points, "{rel}: .node points");
        assert_eq!(nt.ids, t.ids, "{rel}: .node numbers");
        let ele_text = std::fs::read_to_string(&ele).expect("ele");
        let header: Vec<&str> = ele_text
            .lines()
            .next()
            .expect("header")
            .split_whitespace()
            .collect();
        assert_eq!(
            header,
            vec![n.to_string().as_str(), "3", if keep { "1" } else { "0" }]
        );
        let tris =
            islets_cli::formats::poly::read_ele(s(&ele), &ele_text, &nt).expect("ele parses");
        assert_eq!(tris.len(), n);
        let (rings, lines) = t.polyline_sets();
        let options = islets_cli::run::options(false, false, keep);
        islets::check::check(&t.input(&rings, &lines), &options, &tris).expect("checker");
        if keep {
            let islet_rows = ele_text
                .lines()
                .skip(1)
                .filter(|l| !l.ends_with(" 0"))
                .count();
            assert_eq!(
                islet_rows as u64,
                stats["islet_triangles"].as_u64().expect("islets")
            );
            assert!(islet_rows > 0);
        }

        // OBJ.
        let obj_text = std::fs::read_to_string(&obj).expect("obj");
        assert_eq!(
            obj_text.lines().filter(|l| l.starts_with("f ")).count(),
            n,
            "{rel}: OBJ faces"
        );
        assert_eq!(
            obj_text.lines().filter(|l| l.starts_with("v ")).count(),
            points,
            "{rel}: OBJ vertices"
        );
        for l in obj_text.lines().filter(|l| l.starts_with("f ")) {
            for v in l.split_whitespace().skip(1) {
                let v: usize = v.parse().expect("index");
                assert!(v >= 1 && v <= points);
            }
        }
        // PLY.
        let ply_text = std::fs::read_to_string(&ply).expect("ply");
        assert!(ply_text.starts_with("ply\nformat ascii 1.0\n"));
        assert!(ply_text.contains(&format!("element face {n}\n")));
        let body: Vec<&str> = ply_text
            .split("end_header\n")
            .nth(1)
            .expect("body")
            .lines()
            .collect();
        assert_eq!(body.len(), points + n, "{rel}: PLY rows");
        assert!(body[points..].iter().all(|l| l.starts_with("3 ")));
        // GeoJSON.
        let g: geojson::GeoJson = std::fs::read_to_string(&gj)
            .expect("gj")
            .parse()
            .expect("GeoJSON parses");
        let geojson::GeoJson::FeatureCollection(fc) = g else {
            panic!("not a FeatureCollection")
        };
        assert_eq!(fc.features.len(), n);
        let mut islets_seen = 0;
        for f in &fc.features {
            let props = f.properties.as_ref().expect("properties");
            assert!(props["region"].is_u64() && props["depth"].is_u64());
            islets_seen += usize::from(props["depth"].as_u64().expect("depth") % 2 == 1);
            match &f.geometry.as_ref().expect("geometry").value {
                geojson::GeometryValue::Polygon { coordinates } => {
                    assert_eq!(coordinates[0].len(), 4)
                }
                other => panic!("not a polygon: {other:?}"),
            }
        }
        assert_eq!(islets_seen > 0, keep);
        // SVG: well-formed XML, one polygon per triangle.
        let svg_text = std::fs::read_to_string(&svg).expect("svg");
        let doc = roxmltree::Document::parse(&svg_text).expect("SVG is XML");
        let group = doc
            .descendants()
            .find(|n| n.attribute("id") == Some("triangles"))
            .expect("triangles group");
        assert_eq!(
            group
                .children()
                .filter(|c| c.has_tag_name("polygon"))
                .count(),
            n
        );
        let rings_drawn = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("ring"))
            .count();
        assert_eq!(rings_drawn as u64, stats["rings"].as_u64().expect("rings"));
    }
    // --to writes to stdout.
    let r = islets(
        &[
            "triangulate",
            s(&dir.join("triangle_pypi/box.poly")),
            "--to",
            "obj",
            "--quiet",
        ],
        None,
        T,
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(r.stdout.lines().any(|l| l.starts_with("f ")));
    let _ = std::fs::remove_dir_all(&tmp);
}

/// The one error line of a run that must fail.
fn error_of(args: &[&str]) -> String {
    let r = islets(args, None, T);
    match r.error_line() {
        Ok(l) => l.to_string(),
        Err(why) => panic!("islets {args:?}: {why}"),
    }
}

#[test]
fn bad_files_give_one_error_line() {
    let tmp = temp_dir("errors");
    let w = |name: &str, text: &str| {
        let p = tmp.join(name);
        std::fs::write(&p, text).expect("write");
        p.to_string_lossy().into_owned()
    };
    let f = w(
        "bad.poly",
        "# a square\n4 2 0 0\n1 0 0\n2 1 0\n3 1 one\n4 0 1\n0\n0\n",
    );
    assert_eq!(
        error_of(&["triangulate", &f]),
        format!("error: {f}:5: y coordinate `one` is not a valid number")
    );
    let f = w(
        "seg.poly",
        "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n1 0\n1 1 5\n0\n",
    );
    assert!(error_of(&["triangulate", &f]).starts_with(&format!(
        "error: {f}:7: segment 1 endpoint 5 is not a vertex"
    )));
    let f = w("short.node", "5 2 0 0\n1 0 0\n2 1 0\n");
    assert!(error_of(&["triangulate", &f])
        .starts_with(&format!("error: {f}:3: unexpected end of file")));
    // A header claiming half a billion vertices is an error at the end of the file, not
    // a 9 GB allocation (found by the `poly` fuzz target).
    let f = w("huge.poly", "583312558 2 0 0\n1 0 0\n2 1 0\n");
    assert!(error_of(&["triangulate", &f])
        .starts_with(&format!("error: {f}:3: unexpected end of file")));
    // A bow tie, crossings refused: the core names the ring and edges, the CLI the
    // segments and lines.
    let f = w(
        "bowtie.poly",
        "4 2 0 0\n1 0 0\n2 2 2\n3 2 0\n4 0 2\n4 1\n1 1 2 7\n2 2 3 7\n3 3 4 7\n4 4 1 7\n0\n",
    );
    let e = error_of(&["triangulate", &f, "--crossings", "refuse"]);
    assert!(e.starts_with(&format!("error: {f}:")), "{e}");
    assert!(
        e.contains("ring 0 edge")
            && e.contains("crosses")
            && e.contains("segment")
            && e.contains("line"),
        "{e}"
    );
    let f = w(
        "bad.geojson",
        "{\"type\": \"FeatureCollection\",\n \"features\": [\n  {\"type\": oops}\n]}\n",
    );
    assert!(error_of(&["triangulate", &f]).starts_with(&format!("error: {f}:3: invalid JSON")));
    let f = w(
        "cross.geojson",
        r#"{"type":"Polygon","coordinates":[[[0,0],[2,2],[2,0],[0,2],[0,0]]]}"#,
    );
    let e = error_of(&["triangulate", &f, "--crossings", "refuse"]);
    assert!(e.contains("ring 0") && e.contains("geometry ring 0"), "{e}");
    let f = w("bad.wkt", "POINT (1 2)\nPOLYGON ((0 0, 1 0, 1 x, 0 0))\n");
    assert!(error_of(&["triangulate", &f]).starts_with(&format!("error: {f}:2: invalid WKT")));
    let f = w("bad.csv", "x,y,z\n1,2,3\n4,five,6\n");
    assert_eq!(
        error_of(&["triangulate", &f]),
        format!("error: {f}:3: y `five` is not a number")
    );
    let f = w("line.xyz", "0 0 1\n1 1 1\n2 2 1\n");
    assert!(error_of(&["triangulate", &f]).contains("collinear"));
    let f = w("nan.xyz", "0 0 1\n1 0 1\nnan 1 1\n");
    assert!(error_of(&["triangulate", &f]).contains(&format!("{f}:3: point 2")));
    assert!(error_of(&["triangulate", "/nonexistent/x.poly"])
        .starts_with("error: /nonexistent/x.poly: "));
    assert!(error_of(&["triangulate", &f, "--out", "x.unknown"]).contains("unknown output format"));
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn help_explains_every_option_with_examples() {
    for (sub, flags) in [
        (
            "triangulate",
            &[
                "--from",
                "--rings",
                "--convex-hull",
                "--hole-seeds",
                "--keep-islets",
                "--fill",
                "--crossings",
                "--out",
                "--to",
                "--stats",
                "--quiet",
                "--quality",
                "--max-area",
                "--max-steiner",
                "--no-split-segments",
            ][..],
        ),
        ("interpolate", &["--at", "--out", "--rings"][..]),
        ("contours", &["--interval", "--base", "--out"][..]),
        ("demo", &["--dir"][..]),
    ] {
        let r = islets(&[sub, "--help"], None, T);
        assert_eq!(r.code, Some(0));
        assert!(r.stdout.contains("Example"), "{sub} --help has no example");
        for f in flags {
            assert!(r.stdout.contains(f), "{sub} --help does not explain {f}");
        }
    }
}

//! Quality refinement at the command line (#13): `--quality [DEG]`, `--max-area`,
//! `--max-steiner`, `--no-split-segments`, the `--stats` fields they add, the refinement
//! points in every output format, and clear errors for bad values.

mod common;

use std::path::Path;
use std::time::Duration;

use common::{data_dir, islets, temp_dir};
use serde_json::Value;

const T: Duration = Duration::from_secs(300);

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// The `--stats` object of a successful run.
fn stats(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.extend(["--stats", "--quiet"]);
    let r = islets(&a, None, T);
    assert_eq!(r.code, Some(0), "islets {a:?}: {}", r.stderr);
    serde_json::from_str(r.stderr.trim()).expect("stats json")
}

fn n(v: &Value, key: &str) -> u64 {
    v[key]
        .as_u64()
        .unwrap_or_else(|| panic!("stats lack {key}: {v}"))
}

fn f(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("stats lack {key}: {v}"))
}

/// Checks the refinement fields of a `--stats` object and returns (steiner, refined).
fn check_refined_stats(v: &Value, what: &str, bound: f64) -> (u64, u64) {
    let steiner = n(v, "steiner");
    let refined = n(v, "refined");
    let left = n(v, "left_input_angle") + n(v, "left_budget") + n(v, "left_unsplit");
    assert!(refined > 0, "{what}: nothing refined: {v}");
    assert!(steiner >= refined, "{what}: {v}");
    assert_eq!(
        n(v, "vertices"),
        n(v, "points") - n(v, "duplicates") + steiner
    );
    assert!(f(v, "refine_ms") >= 0.0 && f(v, "refine_ms") <= f(v, "total_ms"));
    let angle = f(v, "min_angle_deg");
    assert!(
        angle > 0.0 && angle <= 60.0,
        "{what}: min_angle_deg {angle}"
    );
    if left == 0 {
        // Nothing is left below the bound, so the smallest angle meets it.
        assert!(
            angle >= bound - 1e-9,
            "{what}: {angle} < {bound} with nothing left: {v}"
        );
    }
    (steiner, refined)
}

#[test]
fn quality_on_corpus_files_reports_its_counts() {
    let dir = data_dir();
    for rel in [
        "triangle_pypi/A.poly",
        "triangle_pypi/double_hex2.poly",
        "gshhg_basemap/baltic_islands_l.poly",
        "gshhg_basemap/africa_l.poly",
    ] {
        let src = dir.join(rel);
        let plain = stats(&["triangulate", s(&src)]);
        assert_eq!(n(&plain, "refined"), 0, "{rel}");
        assert_eq!(f(&plain, "refine_ms"), 0.0, "{rel}");
        for key in ["left_input_angle", "left_budget", "left_unsplit"] {
            assert_eq!(n(&plain, key), 0, "{rel}: {key}");
        }
        // --quality without a value is 30 degrees, as `--quality 30`.
        let q = stats(&["triangulate", s(&src), "--quality"]);
        let (_, refined) = check_refined_stats(&q, rel, 30.0);
        let q30 = stats(&["triangulate", s(&src), "--quality", "30"]);
        assert_eq!(n(&q30, "refined"), refined, "{rel}");
        assert_eq!(n(&q30, "triangles"), n(&q, "triangles"), "{rel}");
        assert_eq!(
            n(&q, "crossings"),
            n(&plain, "crossings"),
            "{rel}: refinement changed the crossings"
        );
        assert!(n(&q, "triangles") > n(&plain, "triangles"), "{rel}");
        // A lower bound needs fewer points.
        let q20 = stats(&["triangulate", s(&src), "--quality=20"]);
        check_refined_stats(&q20, rel, 20.0);
        assert!(
            n(&q20, "refined") <= refined,
            "{rel}: 20 degrees added more than 30"
        );
    }
}

#[test]
fn budget_area_and_unsplit_segments() {
    let src = data_dir().join("triangle_pypi/A.poly");
    let full = stats(&["triangulate", s(&src), "--quality"]);
    let all = n(&full, "refined");
    assert!(all > 5);
    let b = stats(&["triangulate", s(&src), "--quality", "--max-steiner", "5"]);
    assert!(n(&b, "refined") <= 5, "{b}");
    assert!(n(&b, "left_budget") > 0, "{b}");
    let a = stats(&["triangulate", s(&src), "--max-area", "0.001"]);
    check_refined_stats(&a, "max-area", 0.0);
    let qa = stats(&["triangulate", s(&src), "--quality", "--max-area", "0.001"]);
    check_refined_stats(&qa, "quality + max-area", 30.0);
    assert!(n(&qa, "refined") > all);
    let y = stats(&["triangulate", s(&src), "--quality", "--no-split-segments"]);
    assert_eq!(n(&y, "left_budget"), 0, "{y}");
    assert!(f(&y, "min_angle_deg") > 0.0);
    // Each placement: the same criteria met; the off-centers' and the petal's meshes are
    // not the default's, which is the farthest point's.
    let placed = |placement: &'static str| {
        [
            "triangulate",
            s(&src),
            "--quality",
            "--placement",
            placement,
        ]
    };
    for placement in ["off-center", "petal", "farthest"] {
        let args = placed(placement);
        check_refined_stats(&stats(&args), &format!("placement {placement}"), 30.0);
    }
    let tmp = temp_dir("quality-placement");
    // The .node file of a run with `args`, written as `name.node`.
    let mesh_of = |name: &str, args: &[&str]| {
        let out = tmp.join(format!("{name}.node"));
        let r = islets(&[args, &["--out", s(&out), "--quiet"]].concat(), None, T);
        assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
        std::fs::read_to_string(&out).unwrap()
    };
    let nodes = |placement: &'static str| mesh_of(placement, &placed(placement));
    let by_default = mesh_of("default", &["triangulate", s(&src), "--quality"]);
    assert_eq!(nodes("farthest"), by_default);
    assert_ne!(nodes("off-center"), by_default);
    assert_ne!(nodes("petal"), by_default);
}

/// Refinement points (some on no input segment, `segments = [u32::MAX, u32::MAX]`) are
/// written after the input's points in every format.
#[test]
fn refinement_points_are_in_every_output() {
    let src = data_dir().join("triangle_pypi/A.poly");
    let tmp = temp_dir("quality-outputs");
    let o = |ext: &str| tmp.join(format!("tin.{ext}"));
    let (ele, node, obj, ply, gj, svg) = (
        o("ele"),
        o("node"),
        o("obj"),
        o("ply"),
        o("geojson"),
        o("svg"),
    );
    let v = stats(&[
        "triangulate",
        s(&src),
        "--quality",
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
    ]);
    let (steiner, _) = check_refined_stats(&v, "A.poly", 30.0);
    let points = n(&v, "points");
    let triangles = n(&v, "triangles") as usize;
    let all = (points + steiner) as usize;

    let node_text = std::fs::read_to_string(&node).expect("node");
    let header: Vec<usize> = node_text
        .lines()
        .next()
        .expect("header")
        .split_whitespace()
        .map(|w| w.parse().expect("number"))
        .collect();
    assert_eq!(header[0], all, ".node counts the added points");
    let nt = islets_cli::formats::poly::read_node(s(&node), &node_text).expect("node parses");
    assert_eq!(nt.points.len(), all);
    let ele_text = std::fs::read_to_string(&ele).expect("ele");
    let tris = islets_cli::formats::poly::read_ele(s(&ele), &ele_text, &nt).expect("ele parses");
    assert_eq!(tris.len(), triangles);
    let mut used = vec![false; all];
    for t in &tris {
        for &k in t {
            used[k as usize] = true;
        }
    }
    assert!(
        used[points as usize..].iter().all(|&u| u),
        "every added point is a vertex of some triangle"
    );
    // Every triangle read back is counter-clockwise and the mesh has no repeated edge.
    let mut edges = std::collections::HashSet::new();
    for t in &tris {
        let p = t.map(|k| nt.points[k as usize]);
        let area =
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
        assert!(area > 0.0, "triangle {t:?} is not counter-clockwise");
        for k in 0..3 {
            assert!(edges.insert((t[k], t[(k + 1) % 3])), "edge used twice");
        }
    }

    let obj_text = std::fs::read_to_string(&obj).expect("obj");
    assert_eq!(
        obj_text.lines().filter(|l| l.starts_with("v ")).count(),
        all
    );
    assert_eq!(
        obj_text.lines().filter(|l| l.starts_with("f ")).count(),
        triangles
    );
    let ply_text = std::fs::read_to_string(&ply).expect("ply");
    assert!(
        ply_text.contains(&format!("element vertex {all}\n")),
        "PLY header"
    );
    assert!(
        ply_text.contains(&format!("element face {triangles}\n")),
        "PLY header"
    );
    let g: Value = serde_json::from_str(&std::fs::read_to_string(&gj).expect("geojson"))
        .expect("geojson parses");
    let features = g["features"].as_array().expect("features");
    assert_eq!(features.len(), triangles);
    let svg_text = std::fs::read_to_string(&svg).expect("svg");
    assert_eq!(
        svg_text.matches("class=\"steiner\"").count() as u64,
        steiner,
        "SVG draws every added point"
    );
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn bad_quality_values_are_clear_errors() {
    let src = data_dir().join("triangle_pypi/A.poly");
    // Values clap rejects: exit 2, the flag and the reason named.
    for (args, want) in [
        (&["--quality", "-1"][..], "at least 0 and below 60"),
        (&["--quality", "60"][..], "at least 0 and below 60"),
        (&["--quality", "75"][..], "at least 0 and below 60"),
        (&["--quality", "nan"][..], "at least 0 and below 60"),
        (&["--quality", "abc"][..], "not a number of degrees"),
        (&["--quality=inf"][..], "at least 0 and below 60"),
        (&["--max-area", "0"][..], "not a positive area"),
        (&["--max-area", "-2"][..], "not a positive area"),
        (&["--max-area", "nan"][..], "not a positive area"),
        (&["--quality", "--max-steiner", "-3"][..], "--max-steiner"),
    ] {
        let mut a = vec!["triangulate", s(&src)];
        a.extend_from_slice(args);
        let r = islets(&a, None, T);
        assert_eq!(r.code, Some(2), "islets {a:?}: {}", r.stderr);
        let first = r.stderr.lines().next().unwrap_or("");
        assert!(first.starts_with("error: "), "{a:?}: {}", r.stderr);
        assert!(r.stderr.contains(want), "{a:?}: {}", r.stderr);
        assert!(
            r.stderr.contains("--quality") || r.stderr.contains("--max-"),
            "{a:?} names no flag: {}",
            r.stderr
        );
    }
    // Limits of refinement without refinement: one error line, exit 1.
    for flag in [
        &["--max-steiner", "5"][..],
        &["--no-split-segments"][..],
        &["--placement", "petal"][..],
        &["--placement", "farthest"][..],
        &["--placement", "off-center"][..],
    ] {
        let mut a = vec!["triangulate", s(&src)];
        a.extend_from_slice(flag);
        let r = islets(&a, None, T);
        let line = r.error_line().unwrap_or_else(|why| panic!("{a:?}: {why}"));
        assert!(
            line.contains(flag[0]) && line.contains("--quality"),
            "{line}"
        );
    }
}

/// The benchmark's refinement inputs (`benches/run.sh`, issue #13's GSHHG rows), refined
/// as the bench refines them (the file's hole seeds, 30 degrees, the default placement):
/// each mesh passes the invariant checker (every input segment covered, every edge
/// constrained Delaunay, the domain of the seeds) and `check_quality` against the same
/// input unrefined (the area, new points inside the domain, the 30 degree bound but where
/// the input forces it, the summary's counts).
#[test]
fn the_benchmarks_refined_coastlines_pass_the_checkers() {
    use islets::check::{check_mesh, check_quality};
    use islets::{triangulate, Domain, Options, Quality};
    let dir = data_dir().join("gshhg_basemap");
    for file in [
        "africa_l",
        "australia_l",
        "north_america_l",
        "baltic_islands_l",
    ] {
        let path = dir.join(format!("{file}.poly"));
        let t = islets_cli::formats::read(s(&path), None).expect("the corpus file reads");
        // One seed per lake, as the bench gives Triangle; the Baltic file has none.
        assert_eq!(
            t.hole_seeds.is_empty(),
            file == "baltic_islands_l",
            "{file}"
        );
        let (rings, breaklines) = t.polyline_sets();
        let input = t.input(&rings, &breaklines);
        let o = Options {
            domain: Domain::HoleSeeds,
            quality: Quality::angle(30.0),
            ..Options::DEFAULT
        };
        let m = triangulate(&input, &o).expect("refines");
        assert!(m.summary.refined > 0, "{file}: {:?}", m.summary);
        assert_eq!(m.summary.left_budget, 0, "{file}");
        check_mesh(&input, &o, &m.triangles, &m.steiner)
            .unwrap_or_else(|v| panic!("{file}: checker: {v:?}"));
        let report =
            check_quality(&input, &o, &m).unwrap_or_else(|v| panic!("{file}: quality: {v:?}"));
        report
            .agrees_with(&m.summary, &o.quality)
            .unwrap_or_else(|v| panic!("{file}: counts: {v:?}"));
    }
}

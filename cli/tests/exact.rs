//! Part C: coordinates are read and written exactly. Random doubles (17 significant
//! digits, the shortest form, very large and very small magnitudes, negative zero, a
//! subnormal z) go in through every input format (.poly, .node, GeoJSON, WKT, XYZ, CSV)
//! and must come out bit for bit in every output that carries coordinates (.node,
//! GeoJSON, OBJ, PLY). A reader that is not correctly rounded (serde_json without
//! `float_roundtrip`) moves some of them by an ulp.

mod common;

use std::fmt::Write as _;
use std::path::Path;
use std::time::Duration;

use common::{islets, temp_dir};

const T: Duration = Duration::from_secs(60);

/// SplitMix64: a fixed, dependency-free stream of test bits.
struct Bits(u64);

impl Bits {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A double with a random 52-bit mantissa and sign, its binary exponent in `exp`.
    fn double(&mut self, exp: std::ops::Range<i32>) -> f64 {
        let b = self.next();
        let span = (exp.end - exp.start) as u64;
        let e = exp.start + (b >> 53 & 0x3ff) as i32 % span as i32;
        let bits = (b >> 63) << 63 | ((e + 1023) as u64) << 52 | (b & ((1 << 52) - 1));
        f64::from_bits(bits)
    }
}

/// Point sets at three scales (exponent ranges well inside the accepted 2^-190..2^250),
/// with z anywhere in the finite doubles: each point `[x, y, z]`.
fn point_sets() -> Vec<(&'static str, Vec<[f64; 3]>)> {
    let mut bits = Bits(0x15_1e75);
    let mut sets = Vec::new();
    for (name, exp) in [("unit", 7..10), ("large", 230..240), ("small", -180..-170)] {
        let mut pts: Vec<[f64; 3]> = (0..60)
            .map(|_| {
                let z = bits.double(-1000..1000);
                [bits.double(exp.clone()), bits.double(exp.clone()), z]
            })
            .collect();
        pts[0][0] = -0.0; // negative zero as a coordinate
        pts[1][2] = -0.0;
        pts[2][2] = f64::from_bits(1); // the smallest subnormal as z
        pts[3][2] = f64::MAX;
        sets.push((name, pts));
    }
    sets
}

/// How a number is written: 17 significant digits, or Rust's shortest round-trip form.
fn num(x: f64, i: usize) -> String {
    if i.is_multiple_of(2) {
        format!("{x:.16e}")
    } else {
        format!("{x}")
    }
}

/// The points in every input format, as `(file name, text)`.
fn inputs(pts: &[[f64; 3]]) -> Vec<(&'static str, String)> {
    let n = |p: &[f64; 3], i: usize| [num(p[0], i), num(p[1], i + 1), num(p[2], i)];
    let mut poly = format!("{} 2 1 0\n", pts.len());
    let mut node = poly.clone();
    let mut xyz = String::from("# x y z\n");
    let mut csv = String::from("x,y,z\n");
    let mut wkt = String::new();
    let mut gj = Vec::new();
    for (i, p) in pts.iter().enumerate() {
        let [x, y, z] = n(p, i);
        let _ = writeln!(poly, "{} {x} {y} {z}", i + 1);
        let _ = writeln!(node, "{} {x} {y} {z}", i + 1);
        let _ = writeln!(xyz, "{x} {y} {z}");
        let _ = writeln!(csv, "{x},{y},{z}");
        let _ = writeln!(wkt, "POINT Z ({x} {y} {z})");
        gj.push(format!("[{x},{y},{z}]"));
    }
    poly.push_str("0 0\n0\n");
    let geojson = format!(
        r#"{{"type":"FeatureCollection","features":[{{"type":"Feature","properties":{{}},"geometry":{{"type":"MultiPoint","coordinates":[{}]}}}}]}}"#,
        gj.join(",")
    );
    vec![
        ("in.poly", poly),
        ("in.node", node),
        ("in.geojson", geojson),
        ("in.wkt", wkt),
        ("in.xyz", xyz),
        ("in.csv", csv),
    ]
}

fn parse(tok: &str, what: &str) -> f64 {
    tok.parse()
        .unwrap_or_else(|_| panic!("{what}: `{tok}` is not a number"))
}

fn triple(toks: &[&str], what: &str) -> [u64; 3] {
    assert_eq!(toks.len(), 3, "{what}: {toks:?}");
    [0, 1, 2].map(|i| parse(toks[i], what).to_bits())
}

/// Vertices of a `.node` output in order.
fn node_vertices(text: &str) -> Vec<[u64; 3]> {
    let mut lines = text.lines().filter(|l| !l.trim_start().starts_with('#'));
    lines.next().expect("node header");
    lines
        .map(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            triple(&t[1..], ".node")
        })
        .collect()
}

fn obj_vertices(text: &str) -> Vec<[u64; 3]> {
    text.lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| triple(&l.split_whitespace().collect::<Vec<_>>(), ".obj"))
        .collect()
}

fn ply_vertices(text: &str, n: usize) -> Vec<[u64; 3]> {
    let body = text.split("end_header\n").nth(1).expect("ply header");
    body.lines()
        .take(n)
        .map(|l| triple(&l.split_whitespace().collect::<Vec<_>>(), ".ply"))
        .collect()
}

/// Every position of every triangle of a GeoJSON output, read as text (so that the check
/// does not depend on a JSON parser's rounding).
fn geojson_positions(text: &str) -> Vec<[u64; 3]> {
    let mut out = Vec::new();
    for part in text.split(r#""coordinates":[["#).skip(1) {
        let ring = part.split("]]").next().expect("ring");
        for pos in ring.split("],[") {
            let t: Vec<&str> = pos.trim_matches(['[', ']']).split(',').collect();
            out.push(triple(&t, ".geojson"));
        }
    }
    out
}

/// `got` equals `want`, or the first vertex that differs, shown as decimals and bits.
fn assert_same(got: &[[u64; 3]], want: &[[u64; 3]], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: vertex count");
    if let Some(i) = (0..got.len()).find(|&i| got[i] != want[i]) {
        let f = |b: [u64; 3]| b.map(f64::from_bits);
        panic!(
            "{what}: vertex {i} is {:?} ({:x?}), the input has {:?} ({:x?})",
            f(got[i]),
            got[i],
            f(want[i]),
            want[i]
        );
    }
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn every_format_keeps_every_coordinate_bit() {
    let tmp = temp_dir("exact");
    let mut checked = 0;
    for (scale, pts) in point_sets() {
        let want: Vec<[u64; 3]> = pts.iter().map(|p| p.map(f64::to_bits)).collect();
        for (file, text) in inputs(&pts) {
            let src = tmp.join(file);
            std::fs::write(&src, text).expect("write input");
            let out = |ext: &str| tmp.join(format!("{scale}-{file}.{ext}"));
            let (node, gj, obj, ply) = (out("node"), out("geojson"), out("obj"), out("ply"));
            let s = |p: &Path| p.to_str().expect("utf-8").to_string();
            let args = [
                "triangulate".to_string(),
                s(&src),
                "--quiet".into(),
                "--out".into(),
                s(&node),
                "--out".into(),
                s(&gj),
                "--out".into(),
                s(&obj),
                "--out".into(),
                s(&ply),
            ];
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let r = islets(&args, None, T);
            assert_eq!(r.code, Some(0), "{scale} {file}: {}", r.stderr);
            let what = format!("{scale} points from {file}");
            assert_same(
                &node_vertices(&read(&node)),
                &want,
                &format!("{what} -> .node"),
            );
            assert_same(
                &obj_vertices(&read(&obj)),
                &want,
                &format!("{what} -> .obj"),
            );
            let ply = ply_vertices(&read(&ply), want.len());
            assert_same(&ply, &want, &format!("{what} -> .ply"));
            let positions = geojson_positions(&read(&gj));
            assert!(!positions.is_empty(), "{what} -> .geojson: no triangles");
            for p in &positions {
                assert!(
                    want.contains(p),
                    "{what} -> .geojson: {p:x?} is no input point"
                );
            }
            let used = want.iter().filter(|w| positions.contains(w)).count();
            assert_eq!(
                used,
                want.len(),
                "{what} -> .geojson: not every point is a vertex"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 18);
}

//! Topology at the command line (issue #10): `--fill`, `--crossings`, rings oriented by
//! their role in GeoJSON and WKT, and the points the core adds where constraints cross,
//! written in every output format and read back here.

mod common;

use std::path::{Path, PathBuf};
use std::time::Duration;

use common::{islets, temp_dir};
use islets::predicates::Orientation;
use islets_cli::formats::{self, geo, poly};
use serde_json::Value;

const T: Duration = Duration::from_secs(60);

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p
}

/// A successful run's `--stats`.
fn stats(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.extend(["--stats", "--quiet"]);
    let r = islets(&a, None, T);
    assert_eq!(r.code, Some(0), "islets {args:?}: {}", r.stderr);
    serde_json::from_str(r.stderr.trim()).expect("stats json")
}

/// The one `error:` line of a run that must fail.
fn error_of(args: &[&str]) -> String {
    let r = islets(args, None, T);
    match r.error_line() {
        Ok(l) => l.to_string(),
        Err(why) => panic!("islets {args:?}: {why}"),
    }
}

/// A GeoJSON polygon feature from rings of `[x, y]` (closed here).
fn polygon(rings: &[&[[f64; 2]]]) -> String {
    let rings: Vec<String> = rings
        .iter()
        .map(|r| {
            let c: Vec<String> = r
                .iter()
                .chain(r.first())
                .map(|p| format!("[{:?},{:?}]", p[0], p[1]))
                .collect();
            format!("[{}]", c.join(","))
        })
        .collect();
    format!(
        r#"{{"type":"Feature","properties":{{}},"geometry":{{"type":"Polygon","coordinates":[{}]}}}}"#,
        rings.join(",")
    )
}

fn collection(features: &[String]) -> String {
    format!(
        r#"{{"type":"FeatureCollection","features":[{}]}}"#,
        features.join(",")
    )
}

/// One triangle of a GeoJSON output: its corners and properties.
struct Tri {
    corners: [[f64; 3]; 3],
    region: u64,
}

impl Tri {
    fn area(&self) -> f64 {
        let [a, b, c] = self.corners;
        0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
    }

    fn centroid(&self) -> [f64; 2] {
        let [a, b, c] = self.corners;
        [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0]
    }
}

/// The triangles of an `islets triangulate --out X.geojson` file.
fn geojson_triangles(path: &Path) -> Vec<Tri> {
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("read")).expect("json");
    v["features"]
        .as_array()
        .expect("features")
        .iter()
        .map(|f| {
            let ring = f["geometry"]["coordinates"][0].as_array().expect("ring");
            assert_eq!(ring.len(), 4, "a closed triangle");
            let c = |k: usize| {
                let p = ring[k].as_array().expect("position");
                let x = |i: usize| p.get(i).and_then(Value::as_f64).unwrap_or(0.0);
                [x(0), x(1), x(2)]
            };
            Tri {
                corners: [c(0), c(1), c(2)],
                region: f["properties"]["region"].as_u64().expect("region"),
            }
        })
        .collect()
}

/// Triangulates `input` with `args` into a GeoJSON file; its triangles and the stats.
fn mesh(input: &Path, args: &[&str], out: &Path) -> (Vec<Tri>, Value) {
    let mut a = vec!["triangulate", s(input), "--out", s(out)];
    a.extend(args);
    let st = stats(&a);
    let tris = geojson_triangles(out);
    assert_eq!(st["triangles"].as_u64(), Some(tris.len() as u64));
    for t in &tris {
        assert!(t.area() > 0.0, "a triangle is not counter-clockwise");
    }
    (tris, st)
}

fn area(tris: &[Tri]) -> f64 {
    tris.iter().map(Tri::area).sum()
}

/// Area of the triangles whose centroid lies in the open box.
fn area_in(tris: &[Tri], x0: f64, y0: f64, x1: f64, y1: f64) -> f64 {
    tris.iter()
        .filter(|t| {
            let c = t.centroid();
            x0 < c[0] && c[0] < x1 && y0 < c[1] && c[1] < y1
        })
        .map(Tri::area)
        .sum()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1.0)
}

const SQUARE_A: [[f64; 2]; 4] = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];
/// Overlaps SQUARE_A in [2, 4]^2; clockwise, as a careless file has it.
const SQUARE_B_CW: [[f64; 2]; 4] = [[2.0, 2.0], [2.0, 6.0], [6.0, 6.0], [6.0, 2.0]];

#[test]
fn overlapping_polygons_unite_with_winding_and_cancel_with_even_odd() {
    let tmp = temp_dir("topo-overlap");
    let f = write(
        &tmp,
        "two.geojson",
        &collection(&[polygon(&[&SQUARE_A]), polygon(&[&SQUARE_B_CW])]),
    );
    let out = tmp.join("out.geojson");

    // Winding: the union, 16 + 16 - 4; the overlap is land.
    let (w, st) = mesh(&f, &["--fill", "winding"], &out);
    assert!(close(area(&w), 28.0), "winding area {}", area(&w));
    assert!(close(area_in(&w, 2.0, 2.0, 4.0, 4.0), 4.0));
    // The two ring crossings, at (4, 2) and (2, 4), are added points.
    assert_eq!(st["steiner"], 2, "{st}");
    assert_eq!(st["crossings"], 2, "{st}");
    // Kept islets: there are none; every triangle is land, region 0.
    let (wk, _) = mesh(&f, &["--fill", "winding", "--keep-islets"], &out);
    assert!(close(area(&wk), 28.0));
    assert!(wk.iter().all(|t| t.region == 0), "winding gives one region");

    // Even-odd (the default): the overlap is inside two rings, so it is a hole.
    let (e, st) = mesh(&f, &[], &out);
    assert!(close(area(&e), 24.0), "even-odd area {}", area(&e));
    assert!(close(area_in(&e, 2.0, 2.0, 4.0, 4.0), 0.0));
    assert_eq!(st["steiner"], 2);
    let (ek, _) = mesh(&f, &["--fill", "even-odd", "--keep-islets"], &out);
    assert!(close(area(&ek), 28.0));
    let islet: Vec<&Tri> = ek.iter().filter(|t| t.region != 0).collect();
    assert!(close(islet.iter().map(|t| t.area()).sum(), 4.0));
    for t in islet {
        let c = t.centroid();
        assert!((2.0..=4.0).contains(&c[0]) && (2.0..=4.0).contains(&c[1]));
    }

    // Refused: islets 0.1's error, naming both rings.
    let e = error_of(&["triangulate", s(&f), "--crossings", "refuse"]);
    assert!(
        e.contains("crosses") && e.contains("ring 0") && e.contains("ring 1"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn a_lake_polygon_inside_the_shore_polygon_is_land_with_winding() {
    // No crossing at all: a GIS layer with the shore and, as its own polygon, a lake.
    let tmp = temp_dir("topo-nested");
    let lake = [[1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0]];
    let layer = write(
        &tmp,
        "layer.geojson",
        &collection(&[polygon(&[&SQUARE_A]), polygon(&[&lake])]),
    );
    let out = tmp.join("out.geojson");
    let (e, _) = mesh(&layer, &[], &out);
    assert!(close(area(&e), 12.0), "even-odd: the lake is a hole");
    let (w, _) = mesh(&layer, &["--fill", "winding"], &out);
    assert!(close(area(&w), 16.0), "winding: two exteriors unite");
    // The same lake as the polygon's interior, given counter-clockwise in the file (the
    // reader turns it clockwise): a hole under both rules.
    let holed = write(&tmp, "holed.geojson", &polygon(&[&SQUARE_A, &lake]));
    for fill in ["even-odd", "winding"] {
        let (t, st) = mesh(&holed, &["--fill", fill], &out);
        assert!(close(area(&t), 12.0), "{fill}: {}", area(&t));
        assert_eq!(st["steiner"], 0);
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn a_lake_sharing_an_edge_with_the_shore() {
    let tmp = temp_dir("topo-shared");
    // The lake runs along the shore's left edge from y = 1 to y = 3.
    let lake = [[0.0, 1.0], [1.0, 1.0], [1.0, 3.0], [0.0, 3.0]];
    let out = tmp.join("out.geojson");
    // As the shore polygon's interior: removed right up to the shared edge, both rules.
    let holed = write(&tmp, "holed.geojson", &polygon(&[&SQUARE_A, &lake]));
    for fill in ["even-odd", "winding"] {
        let (t, st) = mesh(&holed, &["--fill", fill], &out);
        assert!(close(area(&t), 14.0), "{fill}: area {}", area(&t));
        assert!(close(area_in(&t, 0.0, 1.0, 1.0, 3.0), 0.0), "{fill}");
        assert!(st["overlaps"].as_u64().expect("overlaps") >= 1, "{st}");
        assert_eq!(st["steiner"], 0, "no crossing, no added point: {st}");
    }
    // As a polygon of its own: a hole with even-odd, united with the shore by winding.
    let layer = write(
        &tmp,
        "layer.geojson",
        &collection(&[polygon(&[&SQUARE_A]), polygon(&[&lake])]),
    );
    let (e, _) = mesh(&layer, &[], &out);
    assert!(close(area(&e), 14.0), "even-odd area {}", area(&e));
    let (w, _) = mesh(&layer, &["--fill", "winding"], &out);
    assert!(close(area(&w), 16.0), "winding area {}", area(&w));
    // Refused: the overlap is named.
    let e = error_of(&["triangulate", s(&holed), "--crossings", "refuse"]);
    assert!(e.contains("overlaps"), "{e}");
    let _ = std::fs::remove_dir_all(&tmp);
}

/// A 10 x 10 square with two breaklines crossing at (5, 5), with z: the first rises
/// from 0 to 6 (3 at the crossing), the second is level at 10 (a bridge).
const CROSSING: &str = r#"{"type":"FeatureCollection","features":[
{"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[0,0,1],[10,0,1],[10,10,1],[0,10,1],[0,0,1]]]}},
{"type":"Feature","properties":{},"geometry":{"type":"LineString","coordinates":[[2,2,0],[8,8,6]]}},
{"type":"Feature","properties":{},"geometry":{"type":"LineString","coordinates":[[2,8,10],[8,2,10]]}}
]}"#;

/// Numbers on the non-comment lines of a Triangle file.
fn rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .map(|x| x.parse().expect("number"))
                .collect()
        })
        .collect()
}

#[test]
fn crossing_breaklines_add_one_point_written_in_every_format() {
    let tmp = temp_dir("topo-crossing");
    let f = write(&tmp, "cross.geojson", CROSSING);
    let n = formats::read(s(&f), None).expect("read").points.len();
    assert_eq!(n, 8);
    let o = |ext: &str| tmp.join(format!("tin.{ext}"));
    let outs: Vec<PathBuf> = ["ele", "node", "obj", "ply", "geojson", "svg"]
        .iter()
        .map(|e| o(e))
        .collect();
    let mut args = vec!["triangulate", s(&f)];
    for p in &outs {
        args.extend(["--out", s(p)]);
    }
    let st = stats(&args);
    assert_eq!(st["steiner"], 1, "{st}");
    assert_eq!(st["crossings"], 1, "{st}");
    assert_eq!(st["overlaps"], 0, "{st}");
    // The rising breakline was embedded first: its height wins, the bridge conflicts.
    assert_eq!(st["z_conflicts"], 1, "{st}");
    let m = st["triangles"].as_u64().expect("triangles") as usize;
    let read = |p: &PathBuf| std::fs::read_to_string(p).expect("read output");

    // .node: n + 1 vertices, the added one numbered n (GeoJSON numbers from 0), z = 3.
    let node = rows(&read(&o("node")));
    assert_eq!(node[0][..2], [(n + 1) as f64, 2.0]);
    assert_eq!(node.len(), n + 2);
    assert_eq!(node[n + 1][..3], [n as f64, 5.0, 5.0]);
    assert!(
        close(node[n + 1][3], 3.0),
        "z of the added point: {:?}",
        node[n + 1]
    );
    // .ele refers to it, and reads back against that .node.
    let nt = poly::read_node(s(&o("node")), &read(&o("node"))).expect("node parses");
    let tris = poly::read_ele(s(&o("ele")), &read(&o("ele")), &nt).expect("ele parses");
    assert_eq!(tris.len(), m);
    assert!(tris.iter().flatten().any(|&v| v as usize == n));
    // OBJ: n + 1 `v` lines, the last at the crossing.
    let obj = read(&o("obj"));
    let v: Vec<&str> = obj.lines().filter(|l| l.starts_with("v ")).collect();
    assert_eq!(v.len(), n + 1);
    let last = rows(&v[n][2..]);
    assert_eq!(last[0][..2], [5.0, 5.0]);
    assert!(close(last[0][2], 3.0), "{}", v[n]);
    assert!(obj
        .lines()
        .filter(|l| l.starts_with("f "))
        .flat_map(|l| l.split_whitespace().skip(1))
        .any(|x| x == (n + 1).to_string()));
    // PLY: n + 1 vertex rows.
    let ply = read(&o("ply"));
    assert!(
        ply.contains(&format!("element vertex {}\n", n + 1)),
        "{ply}"
    );
    let body: Vec<&str> = ply
        .split("end_header\n")
        .nth(1)
        .expect("body")
        .lines()
        .collect();
    assert_eq!(body.len(), n + 1 + m);
    let last = rows(body[n]);
    assert_eq!(last[0][..2], [5.0, 5.0]);
    assert!(close(last[0][2], 3.0), "{}", body[n]);
    // GeoJSON: the triangles around the crossing have it as a corner.
    let gj = geojson_triangles(&o("geojson"));
    let at = gj
        .iter()
        .flat_map(|t| t.corners)
        .filter(|c| c[..2] == [5.0, 5.0] && close(c[2], 3.0))
        .count();
    assert!(at >= 4, "the crossing is a corner of {at} triangles");
    assert!(close(area(&gj), 100.0));
    // SVG: one added point drawn.
    let svg = read(&o("svg"));
    let doc = roxmltree::Document::parse(&svg).expect("SVG is XML");
    assert_eq!(
        doc.descendants()
            .filter(|e| e.attribute("class") == Some("steiner"))
            .count(),
        1
    );

    // The TIN interpolates through the added point, from the .ele and from the input.
    let wells = write(&tmp, "wells.csv", "x,y\n5,5\n");
    for tin in [o("ele"), f.clone()] {
        let r = islets(&["interpolate", s(&tin), "--at", s(&wells)], None, T);
        assert_eq!(r.code, Some(0), "{}", r.stderr);
        let row: Vec<&str> = r.stdout.lines().nth(1).unwrap_or("").split(',').collect();
        assert_eq!(row.len(), 4, "{}", r.stdout);
        assert_eq!((row[0], row[1], row[3]), ("5", "5", "ok"), "{}", r.stdout);
        assert!(close(row[2].parse().expect("z"), 3.0), "{}", r.stdout);
    }
    let r = islets(
        &[
            "contours",
            "--interval",
            "1",
            s(&f),
            "--out",
            s(&o("c.geojson")),
        ],
        None,
        T,
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);

    // Refused: islets 0.1's named error, with the features it came from.
    let e = error_of(&["triangulate", s(&f), "--crossings", "refuse"]);
    assert!(
        e.contains("breakline 1 edge 0 crosses breakline 0 edge 0"),
        "{e}"
    );
    assert!(e.contains("feature 2"), "{e}");
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn a_bow_tie_ring_is_two_lobes_and_poly_orientation_counts_with_winding() {
    let tmp = temp_dir("topo-bowtie");
    // (0,0) -> (2,2) -> (2,0) -> (0,2): it crosses itself at (1, 1); the left lobe turns
    // counter-clockwise, the right one clockwise.
    let head = "4 2 0 0\n1 0 0\n2 2 2\n3 2 0\n4 0 2\n4 1\n";
    let fwd = write(
        &tmp,
        "bowtie.poly",
        &format!("{head}1 1 2 7\n2 2 3 7\n3 3 4 7\n4 4 1 7\n0\n"),
    );
    let rev = write(
        &tmp,
        "reversed.poly",
        &format!("{head}1 1 4 7\n2 4 3 7\n3 3 2 7\n4 2 1 7\n0\n"),
    );
    let out = tmp.join("out.geojson");
    for f in [&fwd, &rev] {
        let (e, st) = mesh(f, &[], &out);
        assert!(close(area(&e), 2.0), "even-odd: both lobes");
        assert_eq!(st["steiner"], 1);
    }
    // Winding, orientation as given: only the counter-clockwise lobe is land.
    let (w, _) = mesh(&fwd, &["--fill", "winding"], &out);
    assert!(close(area(&w), 1.0) && close(area_in(&w, 0.0, 0.0, 1.0, 2.0), 1.0));
    let (w, _) = mesh(&rev, &["--fill", "winding"], &out);
    assert!(close(area(&w), 1.0) && close(area_in(&w, 1.0, 0.0, 2.0, 2.0), 1.0));
    // Kept, the other lobe is an islet of the ring.
    let (k, _) = mesh(&fwd, &["--fill", "winding", "--keep-islets"], &out);
    assert!(close(area(&k), 2.0));
    assert!(k.iter().all(|t| (t.region != 0) == (t.centroid()[0] > 1.0)));
    let e = error_of(&["triangulate", s(&fwd), "--crossings", "refuse"]);
    assert!(e.contains("ring 0 edge") && e.contains("crosses"), "{e}");
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn geojson_and_wkt_rings_are_oriented_by_role_and_poly_rings_as_given() {
    let tmp = temp_dir("topo-orient");
    let outer_cw = [[0.0, 0.0], [0.0, 4.0], [4.0, 4.0], [4.0, 0.0]];
    let hole_ccw = [[1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0]];
    let wkt_ring = |r: &[[f64; 2]]| {
        let c: Vec<String> = r
            .iter()
            .chain(r.first())
            .map(|p| format!("{} {}", p[0], p[1]))
            .collect();
        format!("({})", c.join(", "))
    };
    let files = [
        write(
            &tmp,
            "p.geojson",
            &collection(&[polygon(&[&outer_cw, &hole_ccw])]),
        ),
        write(
            &tmp,
            "p.wkt",
            &format!(
                "POLYGON ({}, {})\nMULTIPOLYGON (({}, {}))\n",
                wkt_ring(&outer_cw),
                wkt_ring(&hole_ccw),
                wkt_ring(&outer_cw),
                wkt_ring(&hole_ccw)
            ),
        ),
    ];
    for f in &files {
        let t = formats::read(s(f), None).expect("read");
        assert_eq!(t.rings.len() % 2, 0);
        for (k, r) in t.rings.iter().enumerate() {
            let want = if k % 2 == 0 {
                Orientation::Ccw
            } else {
                Orientation::Cw
            };
            assert_eq!(
                geo::ring_orientation(r, &t.points),
                Some(want),
                "{f:?} ring {k}"
            );
            // The first vertex stays first.
            let first = if k % 2 == 0 { outer_cw[0] } else { hole_ccw[0] };
            assert_eq!(t.points[r[0] as usize], first);
        }
    }
    // A ring already the right way round is kept as it is.
    let t = formats::read(s(&files[0]), None).expect("read");
    let again = write(
        &tmp,
        "again.geojson",
        &polygon(&[
            &t.rings[0]
                .iter()
                .map(|&v| t.points[v as usize])
                .collect::<Vec<_>>(),
            &t.rings[1]
                .iter()
                .map(|&v| t.points[v as usize])
                .collect::<Vec<_>>(),
        ]),
    );
    let t2 = formats::read(s(&again), None).expect("read");
    let coords = |t: &islets_cli::Terrain| -> Vec<Vec<[f64; 2]>> {
        t.rings
            .iter()
            .map(|r| r.iter().map(|&v| t.points[v as usize]).collect())
            .collect()
    };
    assert_eq!(coords(&t2), coords(&t));
    // .poly: the clockwise ring stays clockwise.
    let p = write(
        &tmp,
        "cw.poly",
        "4 2 0 0\n1 0 0\n2 0 4\n3 4 4\n4 4 0\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n",
    );
    let t = formats::read(s(&p), None).expect("read");
    assert_eq!(
        geo::ring_orientation(&t.rings[0], &t.points),
        Some(Orientation::Cw)
    );
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn fill_and_crossings_flags_are_checked_and_explained() {
    let tmp = temp_dir("topo-flags");
    let f = write(&tmp, "sq.geojson", &polygon(&[&SQUARE_A]));
    for (flag, bad, good) in [
        ("--fill", "nonzero", ["even-odd", "winding"]),
        ("--crossings", "ignore", ["resolve", "refuse"]),
    ] {
        let r = islets(&["triangulate", s(&f), flag, bad], None, T);
        assert_eq!(r.code, Some(2), "a usage error: {}", r.stderr);
        let first = r.stderr.lines().next().unwrap_or("");
        assert!(
            first.starts_with("error: ") && first.contains(bad) && first.contains(flag),
            "{}",
            r.stderr
        );
        for g in good {
            assert!(r.stderr.contains(g), "the error lists {g}: {}", r.stderr);
            let st = stats(&["triangulate", s(&f), flag, g]);
            assert_eq!(st["triangles"], 2);
        }
    }
    for sub in ["triangulate", "interpolate", "contours"] {
        let r = islets(&[sub, "--help"], None, T);
        for word in [
            "--fill",
            "even-odd",
            "winding",
            "--crossings",
            "resolve",
            "refuse",
        ] {
            assert!(r.stdout.contains(word), "{sub} --help lacks {word}");
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

/// The writers on a hand-made TIN (no core run): a square fanned around one added point.
#[test]
fn every_writer_numbers_added_points_after_the_input() {
    let mut t = islets_cli::Terrain::new("fan", 1);
    for (p, z) in [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]
        .into_iter()
        .zip([1.0, 2.0, 3.0, 4.0])
    {
        t.push_point(p, Some(z), 0);
    }
    t.rings.push(vec![0, 1, 2, 3]);
    let added = |z: f64| islets::Steiner {
        point: [5.0, 5.0],
        z,
        segments: [0, 2],
    };
    let mut tin = islets_cli::run::Tin {
        triangles: vec![[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]],
        regions: vec![0, 0, 1, 0],
        depths: vec![0, 0, 1, 0],
        steiner: vec![added(7.5)],
        ..Default::default()
    };
    let write = |t: &islets_cli::Terrain, tin: &islets_cli::run::Tin, f| {
        let mut buf = Vec::new();
        let o = islets_cli::run::options(false, false, true);
        islets_cli::write::write(&mut buf, f, t, tin, &islets_cli::write::Settings::of(&o))
            .expect("write");
        String::from_utf8(buf).expect("utf-8")
    };
    let out = |tin: &islets_cli::run::Tin, f| write(&t, tin, f);
    use islets_cli::write::OutFormat as F;
    // .node: 5 vertices numbered from 1, the added one is 5; .ele refers to it.
    let node = out(&tin, F::Node);
    assert_eq!(rows(&node)[0], vec![5.0, 2.0, 1.0, 0.0]);
    assert_eq!(rows(&node)[5], vec![5.0, 5.0, 5.0, 7.5]);
    let nt = poly::read_node("fan.node", &node).expect("node parses");
    let ele = out(&tin, F::Ele);
    assert_eq!(rows(&ele)[1], vec![1.0, 1.0, 2.0, 5.0, 0.0]);
    assert_eq!(
        poly::read_ele("fan.ele", &ele, &nt).expect("ele parses"),
        tin.triangles
    );
    // OBJ and PLY: 5 vertices, faces through the fifth.
    let obj = out(&tin, F::Obj);
    let v: Vec<&str> = obj.lines().filter(|l| l.starts_with("v ")).collect();
    assert_eq!(
        v,
        ["v 0 0 1", "v 10 0 2", "v 10 10 3", "v 0 10 4", "v 5 5 7.5"]
    );
    assert!(obj.lines().any(|l| l == "f 1 2 5"));
    let ply = out(&tin, F::Ply);
    assert!(ply.contains("element vertex 5\n"));
    assert!(ply.contains("\n5 5 7.5\n3 0 1 4 0 0\n"), "{ply}");
    // GeoJSON: the added point's position and number.
    let gj = out(&tin, F::Geojson);
    assert!(gj.contains("[5.0,5.0,7.5]"), "{gj}");
    assert!(gj.contains("\"vertices\":[1,2,5]"), "{gj}");
    // SVG: drawn as an added point; the islet triangle (region 1) shaded.
    let svg = out(&tin, F::Svg);
    let doc = roxmltree::Document::parse(&svg).expect("SVG is XML");
    let class = |c: &str| {
        doc.descendants()
            .filter(|e| e.attribute("class") == Some(c))
            .count()
    };
    assert_eq!((class("steiner"), class("islet"), class("land")), (1, 1, 3));
    // An added point without z (NaN) takes its neighbours' mean.
    tin.steiner = vec![added(f64::NAN)];
    let obj = out(&tin, F::Obj);
    assert!(obj.lines().any(|l| l == "v 5 5 2.5"), "{obj}");
    // Without z in the file, every z is 0.
    let mut flat = t.clone();
    flat.has_z = false;
    let obj = write(&flat, &tin, F::Obj);
    assert!(obj.lines().any(|l| l == "v 5 5 0"), "{obj}");
    let node = write(&flat, &tin, F::Node);
    assert_eq!(rows(&node)[5], vec![5.0, 5.0, 5.0]);
}

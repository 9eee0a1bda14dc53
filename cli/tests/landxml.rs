//! LandXML out and in: the writer's document read by an independent parser (roxmltree):
//! element order, northing first, ids that resolve, counter-clockwise faces, invisible
//! islet faces; the round trip through the reader, bit for bit; and the reader's errors,
//! one `FILE:LINE:` line each.

use std::path::PathBuf;

use islets::predicates::{orient, Orientation};
use islets_cli::crs::Crs;
use islets_cli::formats::{landxml, poly};
use islets_cli::run::{self, Tin, Watch};
use islets_cli::write::{self, OutFormat, Settings};
use islets_cli::{CliError, Terrain};

const NS: &str = "http://www.landxml.org/schema/LandXML-1.2";

/// The CLI's folder.
fn cli() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn africa() -> Terrain {
    let path = cli().join("data/africa_l.poly");
    let text = std::fs::read_to_string(&path).expect("africa_l.poly");
    poly::read_poly("africa_l.poly", &text, &mut || {
        Err(CliError::new("lists its vertices"))
    })
    .expect("reads")
}

fn controller() -> Terrain {
    let path = cli().join("tests/readers/data/landxml-controller.xml");
    let text = std::fs::read_to_string(&path).expect("fixture");
    landxml::read("landxml-controller.xml", &text).expect("reads")
}

fn mesh(t: &Terrain, keep: bool) -> Tin {
    let options = run::options(false, false, keep);
    run::triangulate(t, &options, &Watch::new(false)).expect("triangulates")
}

fn xml(t: &Terrain, tin: &Tin, keep: bool) -> String {
    let mut out = Vec::new();
    let settings = Settings {
        keep_islets: keep,
        cell: None,
    };
    write::write(&mut out, OutFormat::Landxml, t, tin, &settings).expect("writes");
    String::from_utf8(out).expect("utf-8")
}

fn children<'a, 'i>(n: roxmltree::Node<'a, 'i>) -> Vec<roxmltree::Node<'a, 'i>> {
    n.children().filter(|c| c.is_element()).collect()
}

fn names<'a>(n: roxmltree::Node<'a, '_>) -> Vec<&'a str> {
    children(n).iter().map(|c| c.tag_name().name()).collect()
}

fn child<'a, 'i>(n: roxmltree::Node<'a, 'i>, name: &str) -> roxmltree::Node<'a, 'i> {
    children(n)
        .into_iter()
        .find(|c| c.tag_name().name() == name)
        .unwrap_or_else(|| panic!("no {name} in {}", n.tag_name().name()))
}

fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace()
        .map(|v| v.parse().expect("number"))
        .collect()
}

#[test]
fn document_order_northing_first_and_ids() {
    let mut t = africa();
    t.crs = Some(Crs::from_wkt(
        r#"GEOGCS["WGS 84",AUTHORITY["EPSG","4326"]]"#,
    ));
    let tin = mesh(&t, true);
    let text = xml(&t, &tin, true);
    let doc = roxmltree::Document::parse(&text).expect("well-formed");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "LandXML");
    assert_eq!(root.tag_name().namespace(), Some(NS));
    assert_eq!(root.attribute("version"), Some("1.2"));
    assert!(root.attribute("date").is_some_and(|d| d.len() == 10));
    assert!(root.attribute("time").is_some_and(|d| d.len() == 8));
    assert_eq!(
        names(root),
        ["Units", "CoordinateSystem", "Application", "Surfaces"]
    );
    let cs = child(root, "CoordinateSystem");
    assert_eq!(cs.attribute("epsgCode"), Some("4326"));
    assert!(cs
        .attribute("ogcWktCode")
        .is_some_and(|w| w.contains("WGS 84")));
    let unit = child(child(root, "Units"), "Metric");
    assert_eq!(unit.attribute("linearUnit"), Some("meter"));
    let app = child(root, "Application");
    assert_eq!(app.attribute("name"), Some("islets"));
    assert_eq!(app.attribute("version"), Some(env!("CARGO_PKG_VERSION")));

    let surface = child(child(root, "Surfaces"), "Surface");
    assert_eq!(surface.attribute("name"), Some("africa_l"));
    assert_eq!(names(surface), ["SourceData", "Definition"]);
    let source = child(surface, "SourceData");
    assert_eq!(names(source), ["Boundaries"]);
    let bounds = children(child(source, "Boundaries"));
    assert_eq!(bounds.len(), t.rings.len());
    for (b, ring) in bounds.iter().zip(&t.rings) {
        assert_eq!(names(*b), ["PntList3D"]);
        assert_eq!(b.attribute("edgeTrim"), Some("true"));
        let v = numbers(child(*b, "PntList3D").text().unwrap_or(""));
        assert_eq!(v.len(), 3 * (ring.len() + 1), "closed ring, y x z");
        for (k, &i) in ring.iter().chain(ring.first()).enumerate() {
            let p = t.points[i as usize];
            assert_eq!((v[3 * k], v[3 * k + 1]), (p[1], p[0]), "northing first");
        }
    }

    let def = child(surface, "Definition");
    assert_eq!(def.attribute("surfType"), Some("TIN"));
    assert_eq!(names(def), ["Pnts", "Faces"]);
    let pnts = children(child(def, "Pnts"));
    let all = tin.points(&t);
    assert_eq!(pnts.len(), all.len());
    let mut at = std::collections::HashMap::new();
    for (k, p) in pnts.iter().enumerate() {
        assert_eq!(p.tag_name().name(), "P");
        let id: usize = p.attribute("id").expect("id").parse().expect("id");
        assert_eq!(id, k + 1, "id = index + 1");
        let v = numbers(p.text().unwrap_or(""));
        assert_eq!(v.len(), 3);
        assert_eq!(v[0].to_bits(), all[k][1].to_bits(), "northing");
        assert_eq!(v[1].to_bits(), all[k][0].to_bits(), "easting");
        assert_eq!(v[2], 0.0, "no z in the input: elevation 0");
        at.insert(id, [v[1], v[0]]);
    }
    let faces = children(child(def, "Faces"));
    assert_eq!(faces.len(), tin.triangles.len());
    let mut invisible = 0;
    for (f, tri) in faces.iter().zip(&tin.triangles) {
        let ids: Vec<usize> = f
            .text()
            .unwrap_or("")
            .split_whitespace()
            .map(|v| v.parse().expect("id"))
            .collect();
        assert_eq!(ids, tri.map(|v| v as usize + 1));
        let p: Vec<[f64; 2]> = ids.iter().map(|i| at[i]).collect();
        assert_eq!(orient(p[0], p[1], p[2]), Orientation::Ccw, "CCW in (x, y)");
        invisible += usize::from(f.attribute("i") == Some("1"));
    }
    assert_eq!(invisible, tin.summary.islet_triangles);
    assert!(invisible > 0);

    // Delete mode: islet faces are left out, none is invisible.
    let tin = mesh(&t, false);
    let text = xml(&t, &tin, false);
    assert!(!text.contains(r#"i="1""#));
    assert_eq!(text.matches("<F>").count(), tin.triangles.len());
}

#[test]
fn boundary_types_follow_the_nesting() {
    let t = africa();
    let text = xml(&t, &mesh(&t, false), false);
    let doc = roxmltree::Document::parse(&text).expect("well-formed");
    let types: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name((NS, "Boundary")))
        .map(|n| n.attribute("bndType").expect("bndType"))
        .collect();
    // Even-odd nesting, counted independently: rings holding a vertex of the ring.
    for (k, ring) in t.rings.iter().enumerate() {
        let p = t.points[ring[0] as usize];
        let depth = t
            .rings
            .iter()
            .enumerate()
            .filter(|&(j, r)| j != k && !r.contains(&ring[0]) && contains(&t, r, p))
            .count();
        let want = match depth {
            0 => "outer",
            d if d % 2 == 1 => "void",
            _ => "island",
        };
        assert_eq!(types[k], want, "ring {k} at depth {depth}");
    }
}

fn contains(t: &Terrain, ring: &[u32], p: [f64; 2]) -> bool {
    let mut inside = false;
    for k in 0..ring.len() {
        let a = t.points[ring[k] as usize];
        let b = t.points[ring[(k + 1) % ring.len()] as usize];
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            inside = !inside;
        }
    }
    inside
}

/// Points, z, rings and breaklines bit for bit, then the same mesh.
fn assert_round_trip(t: &Terrain, keep: bool) {
    let tin = mesh(t, keep);
    assert!(tin.steiner.is_empty(), "a case without added points");
    let back = landxml::read("back.xml", &xml(t, &tin, keep)).expect("reads back");
    let bits = |t: &Terrain| -> Vec<[u64; 2]> {
        t.points
            .iter()
            .map(|p| [p[0].to_bits(), p[1].to_bits()])
            .collect()
    };
    assert_eq!(bits(&back), bits(t));
    let z = write::filled_z(t, &tin);
    let zb: Vec<u64> = back.z.iter().map(|v| v.to_bits()).collect();
    assert_eq!(zb, z.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    assert_eq!(back.rings, t.rings);
    assert_eq!(back.breaklines, t.breaklines);
    assert_eq!(back.crs, t.crs);
    let again = mesh(&back, keep);
    assert_eq!(again.triangles, tin.triangles);
    assert_eq!(again.regions, tin.regions);
    assert_eq!(again.depths, tin.depths);
}

#[test]
fn round_trip_is_bit_for_bit() {
    let africa = africa();
    assert_round_trip(&africa, false);
    assert_round_trip(&africa, true);
    let controller = controller();
    assert_eq!(controller.crs.as_ref().and_then(|c| c.epsg), Some(25832));
    assert_eq!(controller.breaklines.len(), 2);
    assert_eq!(controller.rings.len(), 2);
    assert_round_trip(&controller, true);
}

#[test]
fn controller_file_reads_as_surveyed() {
    let t = controller();
    // 19 CgPoints (one a reference to another), 5 pond vertices, 3 + 2 breakline ones.
    assert_eq!(t.points.len(), 19 + 5 + 3 + 2);
    // CgPoint 1: northing 5800010, easting 500010.
    assert_eq!(t.points[0], [500_010.0, 5_800_010.0]);
    assert_eq!(t.z[0], 101.5);
    // The site boundary's closing repeat is dropped; its corners are the CgPoints.
    assert_eq!(t.rings[0].len(), 4);
    assert!(t.rings[0].iter().all(|&i| i < 19));
    // The pond is 2D: no z of its own.
    assert!(t.rings[1].iter().all(|&i| t.z[i as usize].is_nan()));
    assert_eq!(t.breaklines[0].len(), 3);
    assert!(t.breakline_origin[0].label.contains("ditch"));
}

/// The reader's error for `body` (inside a LandXML root unless it starts with `<?` or
/// is not XML at all), which must name the file and `line`.
fn error(doc: &str, line: usize, words: &str) {
    let e = landxml::read("bad.xml", doc).expect_err(doc);
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!("bad.xml:{line}: ")),
        "{msg:?} should be at line {line}"
    );
    assert!(msg.contains(words), "{msg:?} should say {words:?}");
    assert!(!msg.contains('\n'));
}

fn surface(pnts: &str, faces: &str) -> String {
    format!(
        "<LandXML>\n<Surfaces>\n<Surface name=\"s\">\n<Definition surfType=\"TIN\">\n\
         <Pnts>\n{pnts}</Pnts>\n<Faces>\n{faces}</Faces>\n</Definition>\n</Surface>\n\
         </Surfaces>\n</LandXML>\n"
    )
}

const PNTS: &str = "<P id=\"1\">0 0 1</P>\n<P id=\"2\">0 1 1</P>\n<P id=\"3\">1 0 1</P>\n";

#[test]
fn errors_name_the_item_and_the_line() {
    // The good case reads.
    let good = surface(PNTS, "<F>1 2 3</F>\n");
    assert_eq!(
        landxml::read("ok.xml", &good).expect("reads").points.len(),
        3
    );
    // Line 6 is the first P, line 11 the first F.
    error(&surface("<P>0 0 1</P>\n", ""), 6, "no id");
    error(
        &surface("<P id=\"x\">0 0 1</P>\n", ""),
        6,
        "not a whole number",
    );
    let twice = format!("{PNTS}<P id=\"2\">5 5 5</P>\n");
    error(&surface(&twice, ""), 9, "P id 2 is given twice");
    error(&surface("<P id=\"1\">0 0</P>\n", ""), 6, "has 2 numbers");
    error(
        &surface("<P id=\"1\">0 zero 1</P>\n", ""),
        6,
        "\"zero\" is not a number",
    );
    error(
        &surface("<P id=\"1\">0 NaN 1</P>\n", ""),
        6,
        "not a finite number",
    );
    error(&surface(PNTS, "<F>1 2 9</F>\n"), 11, "point id 9");
    error(&surface(PNTS, "<F>1 2</F>\n"), 11, "2 point ids");
    error(&surface(PNTS, "<F>1 2 a</F>\n"), 11, "not a point id");
    // Malformed XML: a mismatched end tag at line 3.
    error(
        "<LandXML>\n<CgPoints>\n</Pnts>\n</LandXML>\n",
        3,
        "malformed XML",
    );
    error(
        "<LandXML>\n<CgPoints>\n<CgPoint>1 2 3</CgPoint>\n",
        3,
        "ends inside",
    );
    error("<svg/>", 1, "not <LandXML>");
    error("", 1, "no LandXML element");
    error("<LandXML>\n<Units/>\n</LandXML>\n", 1, "no points");
    // A number's own line inside a multi-line list.
    let list = "<LandXML>\n<Surfaces><Surface name=\"s\"><SourceData><Breaklines>\n\
                <Breakline><PntList3D>0 0 0\n1 1 1\n2 x 2</PntList3D></Breakline>\n\
                </Breaklines></SourceData></Surface></Surfaces>\n</LandXML>";
    error(list, 5, "PntList3D: \"x\" is not a number");
    let short = list.replace("2 x 2", "2 2");
    error(&short, 3, "8 numbers, not a multiple of 3");
    // pntRef and Chain names that no CgPoint has.
    let refs = "<LandXML>\n<CgPoints>\n<CgPoint name=\"1\">0 0 0</CgPoint>\n\
                <CgPoint name=\"2\" pntRef=\"7\"/>\n</CgPoints>\n</LandXML>";
    error(refs, 4, "pntRef \"7\"");
    let chain = "<LandXML>\n<CgPoints><CgPoint name=\"a\">0 0</CgPoint></CgPoints>\n\
                 <Surfaces><Surface name=\"s\"><SourceData>\n<Chain>a b</Chain>\n\
                 </SourceData></Surface></Surfaces>\n</LandXML>";
    error(chain, 4, "CgPoint \"b\"");
    error(
        "<LandXML>\n<CgPoints>\n<CgPoint name=\"1\">1 2 3 4</CgPoint>\n</CgPoints>\n</LandXML>",
        3,
        "4 numbers",
    );
    // Two surfaces: refused, naming both.
    let two = "<LandXML>\n<Surfaces>\n<Surface name=\"EG\"/>\n<Surface name=\"FG\"/>\n\
               </Surfaces>\n</LandXML>";
    error(
        two,
        4,
        "a second Surface \"FG\" (the first, \"EG\", starts at line 3)",
    );
    error(
        "<LandXML>\n<CoordinateSystem epsgCode=\"UTM32\"/>\n</LandXML>",
        2,
        "not an EPSG code",
    );
}

#[test]
fn reader_takes_what_surveys_write() {
    // Prefixed names, a pntRef before its target, a Chain of CgPoint names, an EPSG code
    // with its prefix, DataPoints, 2-D points, sparse P ids.
    let doc = r#"<?xml version="1.0"?>
<land:LandXML xmlns:land="http://www.landxml.org/schema/LandXML-1.2">
  <land:CoordinateSystem epsgCode="EPSG:25832"/>
  <land:CgPoints>
    <land:CgPoint name="r" pntRef="b"/>
    <land:CgPoint name="a">10 0 1</land:CgPoint>
    <land:CgPoint name="b">10 10</land:CgPoint>
  </land:CgPoints>
  <land:Surfaces><land:Surface name="s">
    <land:SourceData>
      <land:Chain>a r</land:Chain>
      <land:DataPoints><land:PntList3D>0 10 2 5 5 3</land:PntList3D></land:DataPoints>
    </land:SourceData>
    <land:Definition surfType="TIN">
      <land:Pnts><land:P id="3000">0 0 4</land:P><land:P id="17">10 0 9</land:P></land:Pnts>
      <land:Faces><land:F>3000 17 3000</land:F></land:Faces>
    </land:Definition>
  </land:Surface></land:Surfaces>
</land:LandXML>"#;
    let t = landxml::read("s.xml", doc).expect("reads");
    assert_eq!(t.crs, Some(Crs::epsg(25832)));
    // a, b, two data points, P 3000; P 17 is a again (its z is a's).
    assert_eq!(
        t.points,
        [
            [0.0, 10.0],
            [10.0, 10.0],
            [10.0, 0.0],
            [5.0, 5.0],
            [0.0, 0.0]
        ]
    );
    assert_eq!(t.z[0], 1.0);
    assert!(t.z[1].is_nan());
    assert_eq!(t.breaklines, [vec![0, 1]]);
    assert!(t.rings.is_empty());
}

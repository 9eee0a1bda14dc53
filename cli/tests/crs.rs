//! The CRS is carried from the input to every output that can hold one: GeoJSON's named
//! `crs` member in and out, and a `.prj` beside the outputs that cannot.

mod common;

use std::path::Path;
use std::time::Duration;

use common::{islets, temp_dir};
use islets_cli::crs::Crs;
use islets_cli::formats;

const T: Duration = Duration::from_secs(60);

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// A square of land with a lake, in the CRS `name` (no `crs` member when `None`).
fn square(name: Option<&str>) -> String {
    let crs = name
        .map(|n| format!(r#""crs":{{"type":"name","properties":{{"name":"{n}"}}}},"#))
        .unwrap_or_default();
    format!(
        r#"{{"type":"FeatureCollection",{crs}"features":[{{"type":"Feature","properties":{{}},
        "geometry":{{"type":"Polygon","coordinates":[[[500000,6000000,10],[500100,6000000,12],
        [500100,6000100,15],[500000,6000100,11],[500000,6000000,10]],[[500040,6000040,5],
        [500060,6000040,5],[500060,6000060,5],[500040,6000060,5],[500040,6000040,5]]]}}}}]}}"#
    )
}

#[test]
fn geojson_crs_reaches_geojson_and_prj_outputs() {
    let d = temp_dir("crs-geojson");
    let input = d.join("in.geojson");
    std::fs::write(&input, square(Some("urn:ogc:def:crs:EPSG::25832"))).expect("write");
    assert_eq!(
        formats::read(s(&input), None).expect("read").crs,
        Some(Crs::epsg(25832))
    );
    let (out, ele) = (d.join("out.geojson"), d.join("out.ele"));
    let r = islets(
        &["triangulate", s(&input), "--out", s(&out), "--out", s(&ele)],
        None,
        T,
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    // The GeoJSON output holds the code, and reads back to the same CRS.
    assert_eq!(
        formats::read(s(&out), None).expect("read back").crs,
        Some(Crs::epsg(25832))
    );
    // The .ele cannot hold it: the .prj beside it does, and only there.
    let prj = std::fs::read_to_string(d.join("out.prj")).expect("out.prj");
    assert_eq!(Crs::from_name(&prj), Some(Crs::epsg(25832)));
}

#[test]
fn no_crs_member_means_no_crs_and_no_prj() {
    let d = temp_dir("crs-none");
    let input = d.join("in.geojson");
    std::fs::write(&input, square(None)).expect("write");
    let ele = d.join("out.ele");
    let r = islets(&["triangulate", s(&input), "--out", s(&ele)], None, T);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(!d.join("out.prj").exists());
    assert_eq!(formats::read(s(&input), None).expect("read").crs, None);
}

#[test]
fn a_crs_that_names_no_epsg_code_is_an_error_naming_it() {
    let d = temp_dir("crs-bad");
    let input = d.join("in.geojson");
    std::fs::write(&input, square(Some("my site grid"))).expect("write");
    let r = islets(&["triangulate", s(&input), "--to", "ele"], None, T);
    assert_eq!(r.code, Some(1));
    assert!(
        r.stderr
            .contains("in.geojson: crs: \"my site grid\" names no EPSG code"),
        "{}",
        r.stderr
    );
}

#[test]
fn rings_in_another_crs_are_refused() {
    let d = temp_dir("crs-two");
    let (a, b) = (d.join("a.geojson"), d.join("b.geojson"));
    std::fs::write(&a, square(Some("EPSG:25832"))).expect("write");
    std::fs::write(&b, square(Some("EPSG:25833"))).expect("write");
    let r = islets(
        &["triangulate", s(&a), "--rings", s(&b), "--to", "ele"],
        None,
        T,
    );
    assert_eq!(r.code, Some(1));
    assert!(
        r.stderr.contains("is in EPSG:25832 but") && r.stderr.contains("is in EPSG:25833"),
        "{}",
        r.stderr
    );
}

//! The LAS/LAZ reader on files written with the `las` crate's writer: every point
//! format, scale and offset applied exactly, the filters and class counts, the CRS
//! records, and the named errors of cut, garbled and inconsistent files.

use std::io::Cursor;

use islets_cli::formats::las::{self as reader, Chunks};
use islets_cli::formats::{Filter, Returns};
use islets_cli::Terrain;
use las::point::{Classification, Format};
use las::raw::point::Waveform;
use las::{Builder, Color, Point, Transform, Vector, Version, Vlr, Writer};

/// One point to write: raw integers, class, return number, number of returns.
#[derive(Clone, Copy, Debug)]
struct Rec {
    xyz: [i32; 3],
    class: u8,
    rn: u8,
    nr: u8,
}

/// The transforms of every test file: scales and offsets that do not round-trip through
/// decimal text, so that an inexact formula would show.
fn transforms() -> Vector<Transform> {
    Vector {
        x: Transform {
            scale: 0.01,
            offset: 512_345.678,
        },
        y: Transform {
            scale: 0.001,
            offset: 6_123_456.7,
        },
        z: Transform {
            scale: 0.0025,
            offset: -12.3,
        },
    }
}

/// Deterministic records: a grid with varied classes and returns (some 0).
fn records(n: usize) -> Vec<Rec> {
    let classes = [2u8, 1, 9, 2, 7, 2, 0, 9];
    (0..n)
        .map(|i| {
            let i32_of = |v: usize| i32::try_from(v).unwrap_or(i32::MAX);
            let nr = (i % 4) as u8; // 0 (no return info) to 3
            let rn = if nr == 0 { 0 } else { 1 + (i / 4) as u8 % nr };
            Rec {
                xyz: [
                    i32_of(i % 37) * 1013 - 17_000,
                    i32_of(i / 37) * 977 + 3,
                    i32_of((i * 7919) % 4001) - 2000,
                ],
                class: classes[i % classes.len()],
                rn,
                nr,
            }
        })
        .collect()
}

fn point_of(r: &Rec, format: &Format) -> Point {
    let t = transforms();
    Point {
        x: f64::from(r.xyz[0]) * t.x.scale + t.x.offset,
        y: f64::from(r.xyz[1]) * t.y.scale + t.y.offset,
        z: f64::from(r.xyz[2]) * t.z.scale + t.z.offset,
        return_number: r.rn,
        number_of_returns: r.nr,
        classification: Classification::new(r.class).unwrap_or(Classification::Unclassified),
        gps_time: format.has_gps_time.then_some(1.5),
        color: format.has_color.then_some(Color {
            red: 1,
            green: 2,
            blue: 3,
        }),
        nir: format.has_nir.then_some(4),
        waveform: format.has_waveform.then(Waveform::default),
        ..Point::default()
    }
}

/// A file of `recs` in point format `format` (LAZ when `laz`), with `vlrs` and `evlrs`.
fn file(format: u8, laz: bool, recs: &[Rec], vlrs: Vec<Vlr>, evlrs: Vec<Vlr>) -> Vec<u8> {
    let mut b = Builder::from(if format > 3 || !evlrs.is_empty() {
        Version::new(1, 4)
    } else {
        Version::new(1, 2)
    });
    let mut f = Format::new(format).expect("a point format");
    f.is_compressed = laz;
    b.point_format = f;
    b.transforms = transforms();
    b.vlrs = vlrs;
    b.evlrs = evlrs;
    let header = b.into_header().expect("a header");
    let mut w = Writer::new(Cursor::new(Vec::new()), header).expect("a writer");
    for r in recs {
        w.write_point(point_of(r, &f)).expect("a point");
    }
    w.into_inner().expect("the file").into_inner()
}

fn read(bytes: Vec<u8>, filter: &Filter) -> Result<Terrain, String> {
    reader::read_from("f.las", Cursor::new(bytes), filter).map_err(|e| e.message().to_string())
}

fn all() -> Filter {
    Filter::default()
}

/// `X * scale + offset`, as the specification and laspy compute it.
fn expected(r: &Rec) -> [f64; 3] {
    let t = transforms();
    [
        f64::from(r.xyz[0]) * t.x.scale + t.x.offset,
        f64::from(r.xyz[1]) * t.y.scale + t.y.offset,
        f64::from(r.xyz[2]) * t.z.scale + t.z.offset,
    ]
}

#[test]
fn every_point_format_las_and_laz_exact() {
    let recs = records(300);
    for format in 0..=10u8 {
        for laz in [false, true] {
            let t = read(file(format, laz, &recs, vec![], vec![]), &all())
                .unwrap_or_else(|e| panic!("format {format} laz {laz}: {e}"));
            assert_eq!(t.points.len(), recs.len(), "format {format} laz {laz}");
            assert!(t.has_z);
            for (i, r) in recs.iter().enumerate() {
                let e = expected(r);
                let got = [t.points[i][0], t.points[i][1], t.z[i]];
                assert_eq!(
                    got.map(f64::to_bits),
                    e.map(f64::to_bits),
                    "format {format} laz {laz} point {i}"
                );
            }
        }
    }
}

#[test]
fn chunks_cover_the_file_in_order() {
    let recs = records(1000);
    let bytes = file(6, true, &recs, vec![], vec![]);
    let mut c = Chunks::open("f.laz", Cursor::new(bytes)).expect("open");
    assert_eq!(c.total(), 1000);
    let mut seen = 0usize;
    while let Some(ch) = c.next_chunk(333).expect("a chunk") {
        assert_eq!(ch.first, seen as u64);
        assert!(ch.len() <= 333 && !ch.is_empty());
        for k in 0..ch.len() {
            let r = &recs[seen + k];
            assert_eq!(ch.xyz[k], expected(r));
            assert_eq!(ch.class[k], r.class);
            assert_eq!(ch.return_number[k], r.rn);
            assert_eq!(ch.number_of_returns[k], r.nr);
        }
        seen += ch.len();
    }
    assert_eq!(seen, 1000);
    assert_eq!(c.read(), 1000);
}

#[test]
fn filters_and_class_counts() {
    let recs = records(500);
    for format in [1u8, 6] {
        let bytes = file(format, format == 6, &recs, vec![], vec![]);
        for returns in [Returns::All, Returns::First, Returns::Last] {
            for classes in [None, Some(vec![2u8, 9])] {
                let filter = Filter {
                    classes: classes.clone(),
                    returns,
                };
                let t = read(bytes.clone(), &filter).expect("read");
                let keep: Vec<&Rec> = recs
                    .iter()
                    .filter(|r| {
                        let class_ok = classes.as_ref().is_none_or(|c| c.contains(&r.class));
                        let single = r.rn == 0 || r.nr == 0;
                        class_ok
                            && match returns {
                                Returns::All => true,
                                Returns::First => single || r.rn == 1,
                                Returns::Last => single || r.rn == r.nr,
                            }
                    })
                    .collect();
                let got: Vec<[f64; 3]> = (0..t.points.len())
                    .map(|i| [t.points[i][0], t.points[i][1], t.z[i]])
                    .collect();
                let want: Vec<[f64; 3]> = keep.iter().map(|r| expected(r)).collect();
                assert_eq!(got, want, "format {format} {filter:?}");
                for c in &t.classes {
                    let read = recs.iter().filter(|r| r.class == c.class).count() as u64;
                    let kept = keep.iter().filter(|r| r.class == c.class).count() as u64;
                    assert_eq!((c.read, c.kept), (read, kept), "class {}", c.class);
                }
                let classes_read: u64 = t.classes.iter().map(|c| c.read).sum();
                assert_eq!(classes_read, recs.len() as u64);
            }
        }
    }
}

#[test]
fn a_filter_keeping_nothing_says_what_was_read() {
    let recs = records(40);
    let filter = Filter {
        classes: Some(vec![6]),
        returns: Returns::All,
    };
    let e = read(file(0, false, &recs, vec![], vec![]), &filter).expect_err("nothing kept");
    assert!(
        e.starts_with("f.las: --classes 6 keeps no point: 40 points read"),
        "{e}"
    );
    assert!(e.contains("class 2 (") && e.contains("class 9 ("), "{e}");
}

fn projection_vlr(record_id: u16, data: Vec<u8>) -> Vlr {
    Vlr {
        user_id: "LASF_Projection".into(),
        record_id,
        description: String::new(),
        data,
    }
}

/// A GeoKeyDirectory with the given (key, value) entries, all stored inline.
fn geokeys(keys: &[(u16, u16)]) -> Vlr {
    let n = u16::try_from(keys.len()).expect("few keys");
    let mut words = vec![1u16, 1, 0, n];
    for &(k, v) in keys {
        words.extend([k, 0, 1, v]);
    }
    projection_vlr(34735, words.iter().flat_map(|w| w.to_le_bytes()).collect())
}

/// VLRs, extended VLRs, the EPSG code they name, whether they give a WKT.
type CrsCase = (Vec<Vlr>, Vec<Vlr>, Option<u32>, bool);

#[test]
fn crs_from_wkt_and_geokeys() {
    let recs = records(10);
    let wkt = r#"PROJCS["ETRS89 / UTM zone 32N",GEOGCS["ETRS89",AUTHORITY["EPSG","4258"]],AUTHORITY["EPSG","25832"]]"#;
    let mut wkt_bytes = wkt.as_bytes().to_vec();
    wkt_bytes.push(0);
    let cases: Vec<CrsCase> = vec![
        // WKT wins over GeoKeys.
        (
            vec![
                geokeys(&[(1024, 1), (3072, 32633)]),
                projection_vlr(2112, wkt_bytes.clone()),
            ],
            vec![],
            Some(25832),
            true,
        ),
        (
            vec![geokeys(&[(1024, 1), (3072, 2994)])],
            vec![],
            Some(2994),
            false,
        ),
        // User-defined projected: the geographic key.
        (
            vec![geokeys(&[(1024, 1), (2048, 4326), (3072, 32767)])],
            vec![],
            Some(4326),
            false,
        ),
        (
            vec![geokeys(&[(1024, 1), (3072, 32767)])],
            vec![],
            None,
            false,
        ),
        (vec![], vec![], None, false),
        // In an extended VLR.
        (
            vec![],
            vec![projection_vlr(2112, wkt_bytes)],
            Some(25832),
            true,
        ),
    ];
    for (k, (vlrs, evlrs, epsg, has_wkt)) in cases.into_iter().enumerate() {
        let format = if evlrs.is_empty() { 1 } else { 6 };
        let t = read(file(format, false, &recs, vlrs, evlrs), &all())
            .unwrap_or_else(|e| panic!("case {k}: {e}"));
        assert_eq!(t.crs.as_ref().and_then(|c| c.epsg), epsg, "case {k}");
        assert_eq!(
            t.crs.as_ref().and_then(|c| c.wkt.clone()),
            has_wkt.then(|| wkt.to_string()),
            "case {k}"
        );
    }
}

#[test]
fn a_garbled_geokey_directory_is_named() {
    let bad = projection_vlr(34735, vec![1, 0, 1]);
    let e = read(file(1, false, &records(5), vec![bad], vec![]), &all()).expect_err("bad keys");
    assert!(
        e.starts_with("f.las: header: the GeoKeyDirectory VLR"),
        "{e}"
    );
}

#[test]
fn cut_files_name_the_file_and_what_is_missing() {
    let recs = records(200);
    for laz in [false, true] {
        let bytes = file(3, laz, &recs, vec![], vec![]);
        for cut in (0..bytes.len()).step_by(7) {
            let e = read(bytes[..cut].to_vec(), &all())
                .expect_err(&format!("laz {laz}: {cut} of {} bytes read", bytes.len()));
            assert!(e.starts_with("f.las: "), "{e}");
        }
        let e = read(bytes[..100].to_vec(), &all()).expect_err("cut header");
        assert!(
            e.starts_with("f.las: header: the file ends inside the header"),
            "{e}"
        );
    }
    // A LAS file cut after point 150: that point is named.
    let bytes = file(0, false, &recs, vec![], vec![]);
    let offset = u32::from_le_bytes([bytes[96], bytes[97], bytes[98], bytes[99]]) as usize;
    let e = read(bytes[..offset + 150 * 20 + 5].to_vec(), &all()).expect_err("cut");
    assert!(
        e.starts_with("f.las: point 150: the file ends inside it"),
        "{e}"
    );
}

/// Writes `v` at byte `at` of a copy of `bytes`.
fn patched(bytes: &[u8], at: usize, v: &[u8]) -> Vec<u8> {
    let mut b = bytes.to_vec();
    b[at..at + v.len()].copy_from_slice(v);
    b
}

#[test]
fn bad_headers_are_named() {
    let bytes = file(1, false, &records(20), vec![], vec![]);
    let e = read(patched(&bytes, 0, b"LASX"), &all()).expect_err("signature");
    assert!(
        e.starts_with("f.las: header: the file signature is not 'LASF'"),
        "{e}"
    );
    let e = read(patched(&bytes, 104, &[11]), &all()).expect_err("format");
    assert!(e.starts_with("f.las: header: point format 11"), "{e}");
    // More points than the file holds (the legacy count at byte 107).
    let e = read(patched(&bytes, 107, &25u32.to_le_bytes()), &all()).expect_err("count");
    assert!(e.starts_with("f.las: point 20: "), "{e}");
    let e = read(patched(&bytes, 96, &1_000_000u32.to_le_bytes()), &all()).expect_err("offset");
    assert!(
        e.starts_with("f.las: header: the point data starts at byte 1000000"),
        "{e}"
    );
    // An x scale of infinity: the first point's x is not finite.
    let e = read(patched(&bytes, 131, &f64::INFINITY.to_le_bytes()), &all()).expect_err("inf");
    assert!(e.starts_with("f.las: point 0: x is -inf"), "{e}");
    let e = read(Vec::new(), &all()).expect_err("empty");
    assert!(e.starts_with("f.las: header: "), "{e}");
}

#[test]
fn laz_counts_beyond_the_chunks_are_named() {
    let bytes = file(6, true, &records(20), vec![], vec![]);
    // The legacy count at byte 107 and the 64-bit one of LAS 1.4 at byte 247.
    let count = |n: u32| {
        let b = patched(&bytes, 107, &n.to_le_bytes());
        patched(&b, 247, &u64::from(n).to_le_bytes())
    };
    // One chunk of at most 50 000 points.
    let e = read(count(200_000), &all()).expect_err("count");
    assert!(e.starts_with("f.las: point 50000: not in the file"), "{e}");
    let e = read(count(u32::MAX), &all()).expect_err("count");
    assert!(e.starts_with("f.las: header: 4294967295 points in "), "{e}");
    let e = read(count(21), &all()).expect_err("count");
    assert!(e.starts_with("f.las: points 0-20: "), "{e}");
}

#[test]
fn a_layer_longer_than_its_chunk_is_refused() {
    let bytes = file(6, true, &records(20), vec![], vec![]);
    let offset = u32::from_le_bytes([bytes[96], bytes[97], bytes[98], bytes[99]]) as usize;
    // After the chunk table's offset, the first point (30 bytes) and the point count.
    let at = offset + 8 + 30 + 4;
    let e = read(patched(&bytes, at, &u32::MAX.to_le_bytes()), &all()).expect_err("layer");
    assert!(e.starts_with("f.las: LAZ chunk 0: its layers have "), "{e}");
}

/// A coded stream that starts with `FF FF FF FF` (which no coder writes) had the `laz`
/// crate index past its symbol tables: a named error instead, for a layered chunk's layer
/// (format 6) and for a chunk of format 1.
#[test]
fn a_coded_stream_no_coder_writes_is_refused() {
    let offset = |b: &[u8]| u32::from_le_bytes([b[96], b[97], b[98], b[99]]) as usize;
    let layered = file(6, true, &records(20), vec![], vec![]);
    let first = offset(&layered) + 8 + 30;
    let sizes: Vec<usize> = (0..9)
        .map(|l| {
            let at = first + 4 + 4 * l;
            u32::from_le_bytes(layered[at..at + 4].try_into().expect("4 bytes")) as usize
        })
        .collect();
    // Layer 0 (x, y and returns) has data in any file of more than one point.
    assert!(sizes[0] >= 4, "{sizes:?}");
    let at = first + 4 + 4 * 9;
    let e = read(patched(&layered, at, &[0xff; 4]), &all()).expect_err("layer");
    assert!(
        e.starts_with("f.las: LAZ: the coded stream of chunk 0's layer 0 starts with FF FF FF FF"),
        "{e}"
    );
    let pointwise = file(1, true, &records(20), vec![], vec![]);
    let at = offset(&pointwise) + 8 + 28;
    let e = read(patched(&pointwise, at, &[0xff; 4]), &all()).expect_err("chunk");
    assert!(
        e.starts_with("f.las: LAZ: the coded stream of chunk 0 starts with FF FF FF FF"),
        "{e}"
    );
    // The files as written read.
    assert_eq!(read(layered, &all()).expect("format 6").points.len(), 20);
    assert_eq!(read(pointwise, &all()).expect("format 1").points.len(), 20);
}

/// LAZ items that do not make the point format's record (here a wave packet item of 20
/// bytes for format 0's point) had the `laz` crate panic cutting the record: a named
/// error instead.
#[test]
fn laz_items_that_do_not_make_the_record_are_refused() {
    let bytes = file(0, true, &records(8), vec![], vec![]);
    let user = bytes
        .windows(14)
        .position(|w| w == b"laszip encoded")
        .expect("the LAZ VLR");
    // The VLR's header starts 2 bytes before its user id; its data 54 bytes after that,
    // and the first item (type, size, version) 34 bytes into the data.
    let item = user - 2 + 54 + 34;
    assert_eq!(
        &bytes[item..item + 4],
        &[6, 0, 20, 0],
        "Point10 of 20 bytes"
    );
    let e = read(patched(&bytes, item, &[9, 0]), &all()).expect_err("items");
    assert!(
        e.starts_with(
            "f.las: header: LAZ: point format 0: the LAZ items are [WavePacket13 (20 bytes)], \
             LASzip writes [Point10 (20 bytes)]"
        ),
        "{e}"
    );
    let e = read(patched(&bytes, item + 4, &[9, 0]), &all()).expect_err("version");
    assert!(e.contains("LAZ item Point10 in version 9"), "{e}");
}

#[test]
fn an_extended_vlr_longer_than_the_file_is_refused() {
    let evlr = projection_vlr(2112, b"LOCAL_CS[\"x\"]".to_vec());
    let bytes = file(6, false, &records(5), vec![], vec![evlr]);
    let at = u64::from_le_bytes(bytes[235..243].try_into().expect("8 bytes")) as usize;
    let e = read(patched(&bytes, at + 20, &u64::MAX.to_le_bytes()), &all()).expect_err("evlr");
    assert!(e.starts_with("f.las: header: extended VLR 0"), "{e}");
}

/// Bytes flipped all over small LAS and LAZ files: an answer or a named error, never a
/// panic.
#[test]
fn flipped_bytes_never_panic() {
    let recs = records(60);
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for (format, laz) in [(1u8, false), (3, true), (7, true), (10, false)] {
        let bytes = file(format, laz, &recs, vec![geokeys(&[(3072, 25832)])], vec![]);
        for _ in 0..400 {
            let mut b = bytes.clone();
            for _ in 0..1 + next() % 4 {
                let at = (next() % b.len() as u64) as usize;
                b[at] = (next() & 0xff) as u8;
            }
            if let Err(e) = read(b, &all()) {
                assert!(e.starts_with("f.las: "), "{e}");
            }
        }
    }
}

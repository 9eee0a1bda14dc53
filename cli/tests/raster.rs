//! The GeoTIFF DEM and the glTF binary, read back: the TIFF with the `tiff` crate's
//! decoder (values, tiles, GeoTIFF tags) against linear interpolation at the cell
//! centres, and the glb's chunks, accessors and attributes parsed by hand.

use std::collections::HashSet;
use std::io::Cursor;
use std::path::Path;

use islets_cli::crs::Crs;
use islets_cli::run::{self, Tin, Watch};
use islets_cli::terrain::Origin;
use islets_cli::tools::{self, Sample};
use islets_cli::write::{self, geotiff, glb, OutFormat, Settings};
use islets_cli::Terrain;
use tiff::decoder::{Decoder, DecodingResult};
use tiff::tags::Tag;

fn height(x: f64, y: f64) -> f64 {
    400.0 + 0.3 * x - 0.2 * y + 8.0 * (x / 9.0).sin() * (y / 13.0).cos()
}

/// A 100 x 100 site with its north-east corner cut off: jittered points, a lake (an octagon around (30, 30)) and a ridge
/// breakline 5 units above the surface, in EPSG:25832 at UTM-sized coordinates.
fn site(x0: f64, y0: f64) -> Terrain {
    let mut t = Terrain::new("site", 0);
    let mut seed: u64 = 7;
    let mut rand = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let add = |t: &mut Terrain, x: f64, y: f64, dz: f64| {
        t.push_point([x0 + x, y0 + y], Some(height(x, y) + dz), 0)
    };
    let outline: Vec<u32> = [
        (0.0, 0.0),
        (100.0, 0.0),
        (100.0, 70.0),
        (60.0, 100.0),
        (0.0, 100.0),
    ]
    .iter()
    .map(|&(x, y)| add(&mut t, x, y, 0.0))
    .collect();
    let lake: Vec<u32> = (0..8)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 8.0;
            add(&mut t, 30.0 + 10.0 * a.cos(), 30.0 + 10.0 * a.sin(), 0.0)
        })
        .collect();
    let ridge: Vec<u32> = [(55.0, 20.0), (62.0, 42.0), (68.0, 61.0), (75.0, 80.0)]
        .iter()
        .map(|&(x, y)| add(&mut t, x, y, 5.0))
        .collect();
    for _ in 0..300 {
        let (x, y) = (2.0 + 96.0 * rand(), 2.0 + 96.0 * rand());
        add(&mut t, x, y, 0.0);
    }
    t.rings = vec![outline, lake];
    t.ring_origin = vec![Origin::default(), Origin::default()];
    t.breaklines = vec![ridge];
    t.breakline_origin = vec![Origin::default()];
    t.crs = Some(Crs::epsg(25832));
    t
}

fn tin(t: &Terrain, keep: bool) -> Tin {
    run::triangulate(t, &run::options(false, false, keep), &Watch::new(false)).unwrap()
}

fn output(format: OutFormat, t: &Terrain, tin: &Tin, cell: Option<f64>) -> Vec<u8> {
    let mut out = Vec::new();
    let settings = Settings {
        keep_islets: false,
        cell,
    };
    write::write(&mut out, format, t, tin, &settings).unwrap();
    out
}

fn tag_f64s(d: &mut Decoder<Cursor<&[u8]>>, tag: Tag) -> Vec<f64> {
    d.get_tag_f64_vec(tag).unwrap()
}

#[test]
fn dem_decodes_to_the_interpolation_at_cell_centres() {
    let (x0, y0) = (500_000.0, 5_700_000.0);
    let t = site(x0, y0);
    let tin = tin(&t, false);
    let cell = 0.37;
    let bytes = output(OutFormat::Geotiff, &t, &tin, Some(cell));
    let (grid, values) = geotiff::dem(&t, &tin, cell).unwrap();
    assert_eq!(grid.x0, (x0 / cell).floor() * cell);
    assert!(grid.width > 256 && grid.height > 256, "more than one tile");

    let mut d = Decoder::new(Cursor::new(&bytes[..])).unwrap();
    assert_eq!(
        d.dimensions().unwrap(),
        (grid.width as u32, grid.height as u32)
    );
    assert_eq!(d.get_tag_u32(Tag::TileWidth).unwrap(), 256);
    assert_eq!(d.get_tag_u32(Tag::Compression).unwrap(), 8);
    assert_eq!(d.get_tag_u32(Tag::SampleFormat).unwrap(), 3);
    assert_eq!(
        tag_f64s(&mut d, Tag::ModelPixelScaleTag),
        vec![cell, cell, 0.0]
    );
    assert_eq!(
        tag_f64s(&mut d, Tag::ModelTiepointTag),
        vec![0.0, 0.0, 0.0, grid.x0, grid.y0, 0.0]
    );
    let keys = d.get_tag_u16_vec(Tag::GeoKeyDirectoryTag).unwrap();
    let key = |id: u16| keys[4..].chunks(4).find(|k| k[0] == id).map(|k| k[3]);
    assert_eq!(key(1024), Some(1), "GTModelType projected");
    assert_eq!(key(1025), Some(1), "PixelIsArea");
    assert_eq!(key(3072), Some(25832));
    assert_eq!(key(2048), None);
    let nodata = d.get_tag_ascii_string(Tag::GdalNodata).unwrap();
    assert_eq!(
        nodata.trim_end_matches('\0').parse::<f32>().unwrap(),
        geotiff::NODATA
    );
    let DecodingResult::F32(read) = d.read_image().unwrap() else {
        panic!("not Float32");
    };
    assert_eq!(read.len(), values.len());
    assert!(read
        .iter()
        .zip(&values)
        .all(|(a, b)| a.to_bits() == b.to_bits()));

    // Every cell against `islets interpolate`'s computation at its centre.
    let centres: Vec<[f64; 2]> = (0..grid.height)
        .flat_map(|j| (0..grid.width).map(move |i| (i, j)))
        .map(|(i, j)| grid.centre(i, j))
        .collect();
    let kept = self::tin(&t, true);
    let z = write::filled_z(&t, &kept);
    let samples = tools::interpolate(&kept.points(&t), &z, &kept, &centres);
    let (mut islet, mut outside, mut land) = (0, 0, 0);
    for (k, s) in samples.iter().enumerate() {
        match s {
            Sample::Z(v) => {
                land += 1;
                let got = read[k] as f64;
                assert!((got - v).abs() <= 1e-7 * v.abs(), "cell {k}: {got} vs {v}");
            }
            Sample::Islet => {
                islet += 1;
                assert_eq!(read[k], geotiff::NODATA, "cell {k} in the lake");
            }
            Sample::Outside => {
                outside += 1;
                assert_eq!(read[k], geotiff::NODATA, "cell {k} outside");
            }
        }
    }
    // The lake is about 283 square units, 2 000-odd cells of 0.37.
    assert!(
        islet > 1500 && land > 50_000 && outside > 0,
        "{islet} {land} {outside}"
    );
}

#[test]
fn dem_geokeys_name_geographic_systems_and_none_without_a_crs() {
    let mut t = site(-50.0, -50.0);
    let tin = tin(&t, false);
    t.crs = Some(Crs::epsg(4326));
    let bytes = output(OutFormat::Geotiff, &t, &tin, Some(1.0));
    let mut d = Decoder::new(Cursor::new(&bytes[..])).unwrap();
    let keys = d.get_tag_u16_vec(Tag::GeoKeyDirectoryTag).unwrap();
    assert_eq!(
        &keys[4..],
        &[1024, 0, 1, 2, 1025, 0, 1, 1, 2048, 0, 1, 4326]
    );
    t.crs = None;
    let bytes = output(OutFormat::Geotiff, &t, &tin, Some(1.0));
    let mut d = Decoder::new(Cursor::new(&bytes[..])).unwrap();
    let keys = d.get_tag_u16_vec(Tag::GeoKeyDirectoryTag).unwrap();
    assert_eq!(keys, vec![1, 1, 0, 1, 1025, 0, 1, 1]);
}

#[test]
fn dem_refusals_are_clear() {
    let t = site(0.0, 0.0);
    let tin = tin(&t, false);
    let mut sink = Vec::new();
    let settings = Settings {
        keep_islets: false,
        cell: Some(0.001),
    };
    let e = write::write(&mut sink, OutFormat::Geotiff, &t, &tin, &settings).unwrap_err();
    assert!(e.to_string().contains("more than 268435456"), "{e}");
    let mut flat = t.clone();
    flat.has_z = false;
    let e = geotiff::dem(&flat, &tin, 1.0).unwrap_err();
    assert!(e.contains("no z values"), "{e}");
}

/// The glb's header, its JSON and its binary chunk.
fn chunks(bytes: &[u8]) -> (serde_json::Value, &[u8]) {
    let u32_at = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(u32_at(4), 2);
    assert_eq!(u32_at(8), bytes.len());
    let jlen = u32_at(12);
    assert_eq!(&bytes[16..20], b"JSON");
    assert_eq!(jlen % 4, 0);
    let json = &bytes[20..20 + jlen];
    let blen = u32_at(20 + jlen);
    assert_eq!(&bytes[24 + jlen..28 + jlen], b"BIN\0");
    assert_eq!(blen % 4, 0);
    assert_eq!(28 + jlen + blen, bytes.len());
    let doc: serde_json::Value = serde_json::from_slice(json).unwrap();
    (doc, &bytes[28 + jlen..])
}

fn floats(doc: &serde_json::Value, bin: &[u8], accessor: usize) -> Vec<f32> {
    let a = &doc["accessors"][accessor];
    let v = &doc["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
    let at = v["byteOffset"].as_u64().unwrap() as usize;
    let len = v["byteLength"].as_u64().unwrap() as usize;
    assert_eq!(at % 4, 0);
    bin[at..at + len]
        .chunks(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

#[test]
fn glb_structure_and_attributes_read_back() {
    let (x0, y0) = (500_000.0, 5_700_000.0);
    let t = site(x0, y0);
    let tin = tin(&t, true);
    let bytes = output(OutFormat::Glb, &t, &tin, None);
    let (doc, bin) = chunks(&bytes);
    assert!(doc["buffers"][0]["byteLength"].as_u64().unwrap() as usize <= bin.len());
    let prim = &doc["meshes"][0]["primitives"][0];
    let attr = |name: &str| prim["attributes"][name].as_u64().unwrap() as usize;
    let count = doc["accessors"][attr("POSITION")]["count"]
        .as_u64()
        .unwrap() as usize;
    let index_accessor = &doc["accessors"][prim["indices"].as_u64().unwrap() as usize];
    assert_eq!(index_accessor["componentType"], 5125);
    assert_eq!(
        index_accessor["count"].as_u64().unwrap() as usize,
        3 * tin.triangles.len()
    );
    // One vertex per (point, region, depth) of the triangles.
    let mut pairs = HashSet::new();
    for (i, tri) in tin.triangles.iter().enumerate() {
        for &v in tri {
            pairs.insert((v, tin.regions[i], tin.depths[i]));
        }
    }
    let used: HashSet<u32> = tin.triangles.iter().flatten().copied().collect();
    assert_eq!(count, pairs.len());
    assert!(count > used.len(), "the lake's shore is unwelded");
    for name in ["NORMAL", "_REGION", "_DEPTH"] {
        assert_eq!(
            doc["accessors"][attr(name)]["count"].as_u64().unwrap() as usize,
            count
        );
    }

    let m = glb::model(&t, &tin).unwrap();
    let pos = floats(&doc, bin, attr("POSITION"));
    let normals = floats(&doc, bin, attr("NORMAL"));
    let regions = floats(&doc, bin, attr("_REGION"));
    assert_eq!(pos.len(), 3 * count);
    let origin: Vec<f64> = doc["nodes"][0]["extras"]["origin"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(origin, m.origin.to_vec());
    assert_eq!(doc["nodes"][0]["extras"]["crs"], "EPSG:25832");
    let translation = &doc["nodes"][0]["translation"];
    assert_eq!(translation[0].as_f64(), Some(origin[0]));
    assert_eq!(translation[2].as_f64(), Some(-origin[1]));
    let z = write::filled_z(&t, &tin);
    let pts = tin.points(&t);
    let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
    for (k, &v) in m.source.iter().enumerate() {
        let p = [pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]];
        let back = [
            p[0] as f64 + origin[0],
            -(p[2] as f64) + origin[1],
            p[1] as f64 + origin[2],
        ];
        let want = [pts[v as usize][0], pts[v as usize][1], z[v as usize]];
        for c in 0..3 {
            // Float32 relative to the origin: within half an ulp at 100 units (2^-18).
            assert!(
                (back[c] - want[c]).abs() <= 4e-6,
                "vertex {k}: {back:?} vs {want:?}"
            );
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
        let n = &normals[3 * k..3 * k + 3];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-5 && n[1] > 0.0, "normal {n:?}");
    }
    let acc = &doc["accessors"][attr("POSITION")];
    let json_f32s = |v: &serde_json::Value| -> Vec<f32> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap() as f32)
            .collect()
    };
    assert_eq!(json_f32s(&acc["min"]), lo.to_vec());
    assert_eq!(json_f32s(&acc["max"]), hi.to_vec());

    // Each triangle's three vertices carry its region.
    let idx: Vec<u32> = {
        let v = &doc["bufferViews"][index_accessor["bufferView"].as_u64().unwrap() as usize];
        let at = v["byteOffset"].as_u64().unwrap() as usize;
        bin[at..at + 12 * tin.triangles.len()]
            .chunks(4)
            .map(|c| u32::from_le_bytes(c.try_into().unwrap()))
            .collect()
    };
    for (i, tri) in idx.chunks(3).enumerate() {
        for &k in tri {
            assert!((k as usize) < count);
            assert_eq!(regions[k as usize], tin.regions[i] as f32, "triangle {i}");
        }
    }
}

/// The small GeoTIFFs in `cli/tests/readers/data/` that the rasterio test reads for the
/// CRS, which no input format carries to the CLI yet: they are this writer's output for
/// `site` (ISLETS_BLESS=1 rewrites them).
#[test]
fn committed_crs_samples_are_current() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/readers/data");
    for (code, x0, y0, cell) in [
        (25832, 500_000.0, 5_700_000.0, 4.0),
        (4326, -50.0, -50.0, 4.0),
    ] {
        let mut t = site(x0, y0);
        t.crs = Some(Crs::epsg(code));
        let tin = tin(&t, false);
        let bytes = output(OutFormat::Geotiff, &t, &tin, Some(cell));
        let path = dir.join(format!("raster-epsg{code}.tif"));
        if std::env::var_os("ISLETS_BLESS").is_some() {
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(&path, &bytes).unwrap();
        }
        let committed = std::fs::read(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (ISLETS_BLESS=1 writes it)", path.display()));
        assert!(
            committed == bytes,
            "{} is stale: ISLETS_BLESS=1 rewrites it",
            path.display()
        );
    }
}

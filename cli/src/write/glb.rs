//! glTF 2.0 binary output (`.glb`): the TIN as one indexed triangle mesh, written by
//! hand (a 12-byte header, a JSON chunk padded with spaces, a BIN chunk padded with
//! zeros). docs/formats.md, "glTF out", has the details.
//!
//! - Axes: glTF is +Y up, so terrain `(x, y, z)` is glTF `(x, z, -y)` (a rotation: the
//!   triangles stay counter-clockwise seen from above).
//! - Positions are Float32 relative to a local origin, the centre of the bounding box
//!   rounded to whole units, which is the node's `translation` and, in terrain
//!   coordinates with the CRS, the node's `extras`.
//! - Per vertex: `NORMAL` (unit, area-weighted over every triangle at the point),
//!   `_REGION` and `_DEPTH` (Float32 holding the triangle's region and nesting depth).
//!   A point where triangles of different (region, depth) meet is written once per pair,
//!   so both attributes are exact for every triangle.

use std::collections::HashMap;
use std::io::{self, Write};

use serde_json::{json, Value};

use super::filled_z;
use crate::run::Tin;
use crate::terrain::Terrain;

/// The glTF mesh of a TIN, before packing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Model {
    /// The local origin, in terrain coordinates `(x, y, z)`.
    pub origin: [f64; 3],
    /// glTF positions relative to the origin: `(x - ox, z - oz, -(y - oy))`.
    pub positions: Vec<[f32; 3]>,
    /// Unit normals, in glTF axes.
    pub normals: Vec<[f32; 3]>,
    /// The region of the triangles of each vertex (0 land, `k + 1` inside ring `k`).
    pub regions: Vec<f32>,
    /// The nesting depth of the triangles of each vertex.
    pub depths: Vec<f32>,
    /// The TIN vertex each glTF vertex copies.
    pub source: Vec<u32>,
    /// Three per triangle, counter-clockwise seen from above (+Y).
    pub indices: Vec<u32>,
}

/// Largest region or depth Float32 holds exactly (2^24).
const EXACT_F32: u32 = 1 << 24;

/// The model of `tin`: one vertex per (point, region, depth) among the triangles, in the
/// order the triangles first use them.
pub fn model(t: &Terrain, tin: &Tin) -> Result<Model, String> {
    let pts = tin.points(t);
    let z = filled_z(t, tin);
    let corner = |v: u32| -> Result<[f64; 3], String> {
        match (pts.get(v as usize), z.get(v as usize)) {
            (Some(p), Some(&h)) => Ok([p[0], p[1], h]),
            _ => Err(format!("triangle vertex {v} is not a point of the TIN")),
        }
    };
    if tin.triangles.is_empty() {
        return Err(format!("{}: no triangles to write", t.name));
    }
    let mut lo = [f64::MAX; 3];
    let mut hi = [f64::MIN; 3];
    for &v in tin.triangles.iter().flatten() {
        let p = corner(v)?;
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let origin = [0, 1, 2].map(|k| ((lo[k] + hi[k]) / 2.0).round());
    let gl = |p: [f64; 3]| [p[0] - origin[0], p[2] - origin[2], -(p[1] - origin[1])];
    let mut m = Model {
        origin,
        ..Model::default()
    };
    let mut sums: HashMap<u32, [f64; 3]> = HashMap::new();
    let mut copies: HashMap<(u32, u32, u32), u32> = HashMap::new();
    for (i, tri) in tin.triangles.iter().enumerate() {
        let region = tin.regions.get(i).copied().unwrap_or(0);
        let depth = tin.depths.get(i).copied().unwrap_or(0);
        if region >= EXACT_F32 || depth >= EXACT_F32 {
            return Err(format!(
                "triangle {i}: region {region} or depth {depth} is beyond 2^24, which the \
                 glTF's Float32 attributes cannot hold exactly"
            ));
        }
        let mut tri = *tri;
        let [a, b, c] = [corner(tri[0])?, corner(tri[1])?, corner(tri[2])?];
        if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) < 0.0 {
            tri.swap(1, 2);
        }
        let [a, b, c] = [corner(tri[0])?, corner(tri[1])?, corner(tri[2])?].map(gl);
        let n = cross(sub(b, a), sub(c, a));
        for &v in &tri {
            let s = sums.entry(v).or_insert([0.0; 3]);
            *s = [s[0] + n[0], s[1] + n[1], s[2] + n[2]];
            let next = m.source.len();
            let id = *copies.entry((v, region, depth)).or_insert_with(|| {
                m.source.push(v);
                m.regions.push(region as f32);
                m.depths.push(depth as f32);
                next as u32
            });
            m.indices.push(id);
        }
    }
    if m.source.len() > u32::MAX as usize {
        return Err("more than 2^32 glTF vertices".to_string());
    }
    for &v in &m.source {
        let p = gl(corner(v)?);
        m.positions.push(p.map(|c| c as f32));
        let s = sums.get(&v).copied().unwrap_or([0.0; 3]);
        let len = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
        m.normals.push(if len > 0.0 && len.is_finite() {
            s.map(|c| (c / len) as f32)
        } else {
            [0.0, 1.0, 0.0]
        });
    }
    Ok(m)
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// glTF's component type FLOAT.
const FLOAT: u32 = 5126;
/// glTF's component type UNSIGNED_INT.
const UNSIGNED_INT: u32 = 5125;
/// Buffer view targets.
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// The binary buffer and the glTF JSON that describes it.
fn document(t: &Terrain, m: &Model) -> (Value, Vec<u8>) {
    let mut bin: Vec<u8> = Vec::new();
    let mut views: Vec<Value> = Vec::new();
    let mut accessors: Vec<Value> = Vec::new();
    let mut view = |bin: &mut Vec<u8>, bytes: Vec<u8>, target: u32| {
        let at = bin.len();
        bin.extend_from_slice(&bytes);
        views.push(
            json!({"buffer": 0, "byteOffset": at, "byteLength": bytes.len(), "target": target}),
        );
        views.len() - 1
    };
    let f32s = |v: &mut dyn Iterator<Item = f32>| v.flat_map(f32::to_le_bytes).collect::<Vec<u8>>();
    let count = m.positions.len();
    let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
    for p in &m.positions {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let v = view(
        &mut bin,
        f32s(&mut m.positions.iter().flatten().copied()),
        ARRAY_BUFFER,
    );
    accessors.push(
        json!({"bufferView": v, "componentType": FLOAT, "count": count, "type": "VEC3",
        "min": lo.map(f64::from), "max": hi.map(f64::from)}),
    );
    let v = view(
        &mut bin,
        f32s(&mut m.normals.iter().flatten().copied()),
        ARRAY_BUFFER,
    );
    accessors
        .push(json!({"bufferView": v, "componentType": FLOAT, "count": count, "type": "VEC3"}));
    for values in [&m.regions, &m.depths] {
        let v = view(&mut bin, f32s(&mut values.iter().copied()), ARRAY_BUFFER);
        accessors.push(
            json!({"bufferView": v, "componentType": FLOAT, "count": count, "type": "SCALAR"}),
        );
    }
    let idx: Vec<u8> = m.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
    let v = view(&mut bin, idx, ELEMENT_ARRAY_BUFFER);
    accessors.push(
        json!({"bufferView": v, "componentType": UNSIGNED_INT, "count": m.indices.len(),
        "type": "SCALAR"}),
    );
    let [ox, oy, oz] = m.origin;
    let crs = t.crs.as_ref().map(|c| match (c.epsg, &c.wkt) {
        (Some(code), _) => Value::String(format!("EPSG:{code}")),
        (None, Some(w)) => Value::String(w.clone()),
        (None, None) => Value::Null,
    });
    let doc = json!({
        "asset": {"version": "2.0", "generator": format!("islets {}", env!("CARGO_PKG_VERSION"))},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{
            "name": t.name,
            "mesh": 0,
            "translation": [ox, oz, -oy],
            "extras": {
                "origin": [ox, oy, oz],
                "crs": crs.unwrap_or(Value::Null),
                "axes": "glTF (x, y, z) = terrain (x, z, -y); positions are relative to origin",
                "_REGION": "per triangle: 0 land, k + 1 inside ring k",
                "_DEPTH": "per triangle: nesting depth (rings around it)",
            },
        }],
        "meshes": [{"name": "TIN", "primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1, "_REGION": 2, "_DEPTH": 3},
            "indices": 4, "material": 0, "mode": 4,
        }]}],
        "materials": [{"name": "terrain", "doubleSided": true, "pbrMetallicRoughness": {
            "baseColorFactor": [0.56, 0.62, 0.44, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.9,
        }}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": bin.len()}],
    });
    (doc, bin)
}

/// The `.glb` bytes of a glTF JSON and its binary buffer: the header, the JSON chunk
/// (padded with spaces to 4 bytes) and the BIN chunk (padded with zeros).
pub fn pack(json: &str, bin: &[u8]) -> io::Result<Vec<u8>> {
    let pad = |n: usize| n.div_ceil(4) * 4;
    let (jlen, blen) = (pad(json.len()), pad(bin.len()));
    let total = 12 + 8 + jlen + 8 + blen;
    let total32 = u32::try_from(total)
        .map_err(|_| io::Error::other(format!("the glb would be {total} bytes, over 4 GiB")))?;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&total32.to_le_bytes());
    out.extend_from_slice(&(jlen as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(json.as_bytes());
    out.resize(20 + jlen, b' ');
    out.extend_from_slice(&(blen as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(bin);
    out.resize(total, 0);
    Ok(out)
}

/// The `.glb` of the TIN.
pub fn glb(t: &Terrain, tin: &Tin) -> io::Result<Vec<u8>> {
    let m = model(t, tin).map_err(io::Error::other)?;
    let (doc, bin) = document(t, &m);
    pack(&doc.to_string(), &bin)
}

/// Writes the mesh as glTF 2.0 binary.
pub fn write(w: &mut dyn Write, t: &Terrain, tin: &Tin) -> io::Result<()> {
    w.write_all(&glb(t, tin)?)
}

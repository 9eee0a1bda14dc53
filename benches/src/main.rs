//! `islets-bench`: input generator and the Rust side of the benchmark harness.
//!
//! ```text
//! islets-bench gen random N ISLETS SEED OUT     scattered points + islets in a square
//! islets-bench gen lake N SEED OUT              scattered points, one big lake with an island
//! islets-bench gen lakes N LAKES SEED OUT       a lake district: coast, lakes, islands, points
//! islets-bench gen shore N LAKES SEED OUT       lakes crowding a concave shore, islands, points
//! islets-bench gen crossings N K SEED OUT       scattered points, K crossing breaklines
//! islets-bench gen lattice M OUT                an M x M integer lattice, no rings
//! islets-bench gen poly IN.poly OUT             convert a ring-by-ring .poly file
//! islets-bench run PEER INPUT REPS [MESH]       PEER = islets | islets_threads | islets_into
//!                                               | spade | cdt | islets_refine (Triangle's
//!                                               domain and -q30, Placement::OffCenter;
//!                                               MESH: where to write its last mesh) |
//!                                               islets_refine_petal (the same,
//!                                               Placement::Petal) | islets_refine_farthest
//!                                               (Placement::Farthest, the default);
//!                                               islets_threads is
//!                                               islets with `Options::threads` 2, the others
//!                                               use 1
//! islets-bench table1 INPUT REPS                islet search vs centroid point-in-polygon
//! ```
//! `run` and `table1` print one JSON object on stdout. `run.sh` / `bench.py` drive it.

mod format;
mod gen;
mod mem;
mod peers;
mod table1;

use format::BenchInput;
use std::fmt::Write as _;
use std::process::ExitCode;

fn load(path: &str) -> Result<BenchInput, String> {
    let mut f =
        std::io::BufReader::new(std::fs::File::open(path).map_err(|e| format!("{path}: {e}"))?);
    BenchInput::read(&mut f).map_err(|e| format!("{path}: {e}"))
}

fn save(inp: &BenchInput, path: &str) -> Result<(), String> {
    let tmp = format!("{path}.tmp");
    {
        let mut f = std::io::BufWriter::new(
            std::fs::File::create(&tmp).map_err(|e| format!("{tmp}: {e}"))?,
        );
        inp.write(&mut f).map_err(|e| format!("{tmp}: {e}"))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| format!("{path}: {e}"))?;
    eprintln!(
        "wrote {path}: {} points, {} rings, {} ring vertices, {} breaklines",
        inp.points.len(),
        inp.n_rings(),
        inp.ring_indices.len(),
        inp.n_breaklines()
    );
    Ok(())
}

fn num<T: std::str::FromStr>(s: Option<&String>, what: &str) -> Result<T, String> {
    s.ok_or(format!("missing {what}"))?
        .parse()
        .map_err(|_| format!("bad {what}"))
}

fn json_str(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(o, "\\u{:04x}", c as u32);
            }
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

fn json_f(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        "null".into()
    }
}

/// Writes an output mesh for the refinement rows' measures (`peer_triangle.py measure`):
/// "ISLM0001", u64 vertices, u64 triangles, f64 x y per vertex (the input points, then the
/// added points), u32 a b c per triangle; little-endian.
fn save_mesh(b: &BenchInput, mesh: &islets::Mesh, path: &str) -> Result<(), String> {
    let nv = b.points.len() + mesh.steiner.len();
    let mut buf = Vec::with_capacity(24 + 16 * nv + 12 * mesh.triangles.len());
    buf.extend_from_slice(b"ISLM0001");
    buf.extend_from_slice(&(nv as u64).to_le_bytes());
    buf.extend_from_slice(&(mesh.triangles.len() as u64).to_le_bytes());
    for p in b.points.iter().chain(mesh.steiner.iter().map(|s| &s.point)) {
        buf.extend_from_slice(&p[0].to_le_bytes());
        buf.extend_from_slice(&p[1].to_le_bytes());
    }
    for t in &mesh.triangles {
        for v in t {
            buf.extend_from_slice(&v.to_le_bytes());
        }
    }
    std::fs::write(path, buf).map_err(|e| format!("{path}: {e}"))
}

/// The threads of the `islets_threads` peer's Delaunay phase.
const THREADS: usize = 2;

fn run_peer(peer: &str, path: &str, reps: usize, mesh_out: Option<&str>) -> Result<String, String> {
    let b = load(path)?;
    let islets_inp = peers::IsletsInput::new(&b);
    // The base is taken before the no-alloc buffers, so both islets peers count them.
    let rss_base = mem::rss_kb();
    let mut into_buf = if peer == "islets_into" {
        Some(peers::IntoBuffers::new(&islets_inp)?)
    } else {
        None
    };
    let mut times = Vec::new();
    let mut last = None;
    let mut last_mesh = None;
    let refine = peers::refine_placement(peer);
    for _ in 0..reps.max(1) {
        let r = match (refine, peer) {
            (Some(placement), _) => {
                // The previous run's mesh is dropped before the next timed call.
                last_mesh = None;
                peers::run_islets_refine(&islets_inp, placement).map(|(r, m)| {
                    last_mesh = Some(m);
                    r
                })
            }
            (None, "islets") => peers::run_islets(&islets_inp, 1),
            (None, "islets_threads") => peers::run_islets(&islets_inp, THREADS),
            (None, "islets_into") => {
                peers::run_islets_into(&islets_inp, into_buf.as_mut().unwrap())
            }
            (None, "spade") => peers::run_spade(&b),
            (None, "cdt") => peers::run_cdt(&b),
            (None, _) => return Err(format!("unknown peer {peer}")),
        }?;
        times.push(r.ms);
        last = Some(r);
    }
    let mut r = last.unwrap();
    if let (Some(out), Some(mesh)) = (mesh_out, &last_mesh) {
        save_mesh(&b, mesh, out)?;
    }
    if peer == "islets" && b.n_breaklines() > 0 {
        r.extra
            .push(("attempts", peers::islets_attempts(&islets_inp)? as f64));
    }
    let mut o = format!(
        "{{\"peer\":{},\"input\":{},\"points\":{},\"segments\":{},\"times_ms\":[{}],\"triangles\":{},\"rss_base_kb\":{},\"rss_peak_kb\":{}",
        json_str(peer),
        json_str(path),
        b.points.len(),
        b.ring_indices.len() + b.breakline_indices.len() - b.n_breaklines(),
        times.iter().map(|t| json_f(*t)).collect::<Vec<_>>().join(","),
        r.triangles,
        rss_base,
        mem::peak_kb()
    );
    for (k, v) in &r.extra {
        let _ = write!(o, ",{}:{}", json_str(k), json_f(*v));
    }
    o.push('}');
    Ok(o)
}

fn run_table1(path: &str, reps: usize) -> Result<String, String> {
    let b = load(path)?;
    let mut rows = Vec::new();
    for _ in 0..reps.max(1) {
        rows.push(table1::run(&b)?);
    }
    let med = |f: &dyn Fn(&table1::Table1Row) -> f64| {
        let mut v: Vec<f64> = rows.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let r = &rows[0];
    let islets = (0..b.n_rings())
        .filter(|&k| b.ring_depth[k] % 2 == 1)
        .count();
    Ok(format!(
        "{{\"input\":{},\"points\":{},\"islets\":{},\"triangles\":{},\"islet_triangles\":{},\"full_triangles\":{},\"centroid_islet_triangles\":{},\"total_ms\":{},\"cdt_ms\":{},\"search_ms\":{},\"islets_to_done_ms\":{},\"full_tri_ms\":{},\"centroid_ms\":{},\"reps\":{}}}",
        json_str(path),
        b.points.len(),
        islets,
        r.triangles,
        r.islet_triangles,
        r.full_triangles,
        r.centroid_islet_triangles,
        json_f(med(&|r| r.total_ms)),
        json_f(med(&|r| r.cdt_ms)),
        json_f(med(&|r| r.search_ms)),
        json_f(med(&|r| r.islets_to_done_ms)),
        json_f(med(&|r| r.full_tri_ms)),
        json_f(med(&|r| r.centroid_ms)),
        rows.len()
    ))
}

fn real_main(args: &[String]) -> Result<(), String> {
    match args.first().map(String::as_str) {
        Some("gen") => {
            let inp = match args.get(1).map(String::as_str) {
                Some("random") => gen::random(
                    num(args.get(2), "N")?,
                    num(args.get(3), "ISLETS")?,
                    num(args.get(4), "SEED")?,
                ),
                Some("lattice") => gen::lattice(num(args.get(2), "M")?),
                Some("lake") => gen::lake(num(args.get(2), "N")?, num(args.get(3), "SEED")?),
                Some("lakes") => gen::lakes(
                    num(args.get(2), "N")?,
                    num(args.get(3), "LAKES")?,
                    num(args.get(4), "SEED")?,
                ),
                Some("shore") => gen::shore(
                    num(args.get(2), "N")?,
                    num(args.get(3), "LAKES")?,
                    num(args.get(4), "SEED")?,
                ),
                Some("crossings") => gen::crossings(
                    num(args.get(2), "N")?,
                    num(args.get(3), "K")?,
                    num(args.get(4), "SEED")?,
                ),
                Some("poly") => {
                    let p = args.get(2).ok_or("missing IN.poly")?;
                    gen::from_poly(&std::fs::read_to_string(p).map_err(|e| format!("{p}: {e}"))?)
                        .map_err(|e| format!("{p}: {e}"))?
                }
                _ => return Err("gen random|lake|lakes|shore|crossings|lattice|poly ...".into()),
            };
            let out = args
                .last()
                .filter(|_| args.len() >= 3)
                .ok_or("missing OUT")?;
            save(&inp, out)
        }
        Some("run") => {
            let out = run_peer(
                args.get(1).ok_or("missing PEER")?,
                args.get(2).ok_or("missing INPUT")?,
                num(args.get(3), "REPS")?,
                args.get(4).map(String::as_str),
            )?;
            println!("{out}");
            Ok(())
        }
        Some("table1") => {
            let out = run_table1(
                args.get(1).ok_or("missing INPUT")?,
                num(args.get(2), "REPS")?,
            )?;
            println!("{out}");
            Ok(())
        }
        _ => Err("usage: islets-bench gen|run|table1 ... (see src/main.rs)".into()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match real_main(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

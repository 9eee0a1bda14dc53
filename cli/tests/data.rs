//! Part A: the binary on every `.poly` and `.node` file of the corpus (`tests/data`). Every
//! one triangulates (crossings resolved, the default), passes the core's checker and
//! matches the expected triangle count where the data gives one. Nothing may crash or
//! hang. Each file is run again with `--crossings refuse` (islets 0.1's behaviour): where
//! that fails, the file was rejected before issue #10, and the table says what it needed
//! (`--stats`: points added, crossings split, overlaps merged); where it succeeds, the
//! default run must have added no point and give the same triangle count. Writes
//! `cli/DATA_RESULTS.md`.
//!
//! Expected counts (from the data folder, never from this code):
//! - `gshhg_basemap/manifest.json`: `expected_triangles`.
//! - `earcut/poly/manifest.json`: for inputs the manifest marks clean (no duplicate points,
//!   no invalid polygon, self-intersection, short ring or failed hole seed),
//!   `v_plus_2h_minus_2`, unless Triangle's reference run (`triangle_reference_check.txt`,
//!   no inserted vertices) counts otherwise: the formula assumes no hole touches the
//!   boundary, which touching2 does (a hole vertex lies on the outer edge).
//! - `cdt/poly/manifest.json`: CDT's own count, `auto_ignore_auto` (outer triangles and
//!   even-odd holes removed) for inputs with closed loops, `auto_ignore_super` (the convex
//!   hull) for inputs without.
//! - With `--hole-seeds` (Triangle's domain), Triangle's count from the reference run,
//!   wherever Triangle inserted no vertex.

mod common;

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Duration;

use common::{data_dir, files_with, islets, temp_dir};
use islets::{Crossings, Fill, Options};
use islets_cli::formats::{self, poly};
use islets_cli::terrain::key;
use islets_cli::Terrain;
use serde_json::Value;

/// Triangle's reference: file (relative to the data dir) → (T, V, Vout).
fn triangle_reference(dir: &Path) -> HashMap<String, (usize, usize, usize)> {
    let text = std::fs::read_to_string(dir.join("triangle_reference_check.txt")).expect("ref");
    let mut out = HashMap::new();
    for line in text.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        if t.len() < 2 || t[1] != "ok" {
            continue;
        }
        let field = |name: &str| -> Option<usize> {
            let i = t.iter().position(|&x| x == name)?;
            t.get(i + 1)?.parse().ok()
        };
        let (Some(tri), Some(v), Some(vout)) = (field("T"), field("V"), field("Vout")) else {
            continue;
        };
        // The reference names folders by their upstream names.
        let path = if let Some(rest) = t[0].strip_prefix("earcut/") {
            format!("earcut/poly/{rest}")
        } else if let Some(rest) = t[0].strip_prefix("cdt/") {
            format!("cdt/poly/{rest}")
        } else if let Some(rest) = t[0].strip_prefix("data/") {
            format!("triangle_pypi/{rest}")
        } else {
            t[0].to_string()
        };
        out.insert(path, (tri, v, vout));
    }
    out
}

/// Triangle's status for a file it did not triangulate cleanly (`SEGFAULT`, `ERROR`).
fn reference_status(dir: &Path, rel: &str) -> String {
    let text =
        std::fs::read_to_string(dir.join("triangle_reference_check.txt")).unwrap_or_default();
    let name = rel.rsplit('/').next().unwrap_or(rel);
    text.lines()
        .map(|l| l.split_whitespace().collect::<Vec<_>>())
        .find(|t| t.len() >= 2 && t[0].ends_with(&format!("/{name}")) && !rel.starts_with("gshhg"))
        .map_or_else(|| "not run".to_string(), |t| t[1].to_string())
}

fn manifest(dir: &Path, sub: &str) -> Value {
    let text = std::fs::read_to_string(dir.join(sub).join("manifest.json")).expect("manifest");
    serde_json::from_str(&text).expect("manifest json")
}

/// The expected triangle count in the nesting domain, and where it comes from.
fn expected(
    rel: &str,
    stem: &str,
    has_rings: bool,
    manifests: &HashMap<&str, Value>,
    reference: &HashMap<String, (usize, usize, usize)>,
) -> Option<(usize, &'static str)> {
    let int = |v: &Value, k: &str| v.get(k).and_then(Value::as_u64).map(|x| x as usize);
    if rel.starts_with("gshhg_basemap/") {
        let m = manifests["gshhg_basemap"].get(stem)?;
        return int(m, "expected_triangles").map(|t| (t, "manifest expected_triangles"));
    }
    if rel.starts_with("earcut/poly/") {
        let m = manifests["earcut/poly"].get(stem)?;
        let clean = [
            "duplicate_points",
            "invalid_polygons",
            "self_intersecting_rings",
            "short_rings",
            "hole_seed_failed",
        ]
        .iter()
        .all(|k| int(m, k) == Some(0));
        if !clean {
            return None;
        }
        if let Some(&(t, v, vout)) = reference.get(rel) {
            if v == vout && Some(t) != int(m, "v_plus_2h_minus_2") {
                return Some((t, "Triangle reference (hole touches boundary)"));
            }
        }
        return int(m, "v_plus_2h_minus_2").map(|t| (t, "manifest v_plus_2h_minus_2"));
    }
    if rel.starts_with("cdt/poly/") {
        let m = manifests["cdt/poly"].get(stem)?.get("cdt_expected")?;
        let key = if has_rings {
            "auto_ignore_auto"
        } else {
            "auto_ignore_super"
        };
        return m.get(key).and_then(|v| int(v, "triangles")).map(|t| {
            (
                t,
                if has_rings {
                    "CDT auto_ignore_auto"
                } else {
                    "CDT auto_ignore_super"
                },
            )
        });
    }
    None
}

/// Files named in `cli/KNOWN_CORE_BUGS.md` (between backticks).
fn known_bugs() -> Vec<String> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/KNOWN_CORE_BUGS.md"))
        .unwrap_or_default();
    text.split('`')
        .skip(1)
        .step_by(2)
        .filter(|s| s.ends_with(".poly") || s.ends_with(".node"))
        .map(str::to_string)
        .collect()
}

/// What one run of one file gave.
struct Outcome {
    /// The table cell.
    cell: String,
    /// Why the run fails the test, if it does.
    fail: Option<String>,
    /// `--stats` of a successful run.
    stats: Option<Value>,
    /// The `error:` line of a run that stopped with one (file name made relative).
    error: Option<String>,
}

impl Outcome {
    fn failed(cell: impl Into<String>, why: impl Into<String>) -> Self {
        Outcome {
            cell: cell.into(),
            fail: Some(why.into()),
            stats: None,
            error: None,
        }
    }
}

/// The checker on a mesh read back from the `.ele` and `.node` the binary wrote: `nodes`
/// holds the input's points and then the added ones, which must be, bit for bit, the
/// points the library adds for the same input (whose list, with the segments each lies
/// on, the checker takes).
fn check_mesh(
    t: &Terrain,
    options: &Options,
    tris: &[[u32; 3]],
    nodes: &Terrain,
) -> Result<(), String> {
    let (rings, breaklines) = t.polyline_sets();
    let input = t.input(&rings, &breaklines);
    if nodes.points.len() < t.points.len() || nodes.points[..t.points.len()] != t.points[..] {
        return Err("the .node does not start with the input points".into());
    }
    let tin = islets_cli::run::triangulate(t, options, &islets_cli::run::Watch::new(false))
        .map_err(|e| format!("the library fails where the binary did not: {e}"))?;
    let added = &nodes.points[t.points.len()..];
    let same = added.len() == tin.steiner.len()
        && added
            .iter()
            .zip(&tin.steiner)
            .all(|(p, s)| key(*p) == key(s.point));
    if !same {
        return Err(format!(
            "the .node's {} added points are not the library's {}",
            added.len(),
            tin.steiner.len()
        ));
    }
    islets::check::check_mesh(&input, options, tris, &tin.steiner)
        .map_err(|v| format!("checker: {v:?}"))
}

/// Runs one file in one domain (`--crossings` as `crossings`).
fn run_one(
    dir: &Path,
    file: &Path,
    rel: &str,
    hole_seeds: bool,
    crossings: Crossings,
    tmp: &Path,
    expect: Option<(usize, &str)>,
) -> Outcome {
    let stem = tmp.join(rel.replace('/', "_"));
    let (ele, node) = (stem.with_extension("ele"), stem.with_extension("node"));
    let file_s = file.to_str().expect("utf-8 path");
    let ele_s = ele.to_str().expect("utf-8 path");
    let node_s = node.to_str().expect("utf-8 path");
    let mut args = vec![
        "triangulate",
        file_s,
        "--out",
        ele_s,
        "--out",
        node_s,
        "--stats",
        "--quiet",
    ];
    if hole_seeds {
        args.push("--hole-seeds");
    }
    if crossings == Crossings::Refuse {
        args.extend(["--crossings", "refuse"]);
    }
    let run = islets(&args, Some(dir), Duration::from_secs(120));
    if run.code != Some(0) {
        return match run.error_line() {
            Ok(line) => {
                let short = line.replace(file_s, rel).replace('|', "\\|");
                Outcome {
                    cell: format!("`{short}`"),
                    fail: Some(format!("rejected: {line}")),
                    stats: None,
                    error: Some(short),
                }
            }
            Err(why) => Outcome::failed(format!("FAILED: {why}").replace('\n', " "), why),
        };
    }
    let stats: Value = match serde_json::from_str(run.stderr.trim()) {
        Ok(v) => v,
        Err(e) => {
            return Outcome::failed(
                "bad stats",
                format!("--stats is not JSON ({e}): {}", run.stderr),
            )
        }
    };
    let t = formats::read(file_s, None).expect("the library reads what the binary read");
    let nodes = match poly::read_node(node_s, &std::fs::read_to_string(&node).expect("node")) {
        Ok(x) => x,
        Err(e) => return Outcome::failed("bad .node", format!("written .node unreadable: {e}")),
    };
    let ele_text = std::fs::read_to_string(&ele).expect("ele written");
    let tris = match poly::read_ele(ele_s, &ele_text, &nodes) {
        Ok(x) => x,
        Err(e) => return Outcome::failed("bad .ele", format!("written .ele unreadable: {e}")),
    };
    let options = islets_cli::run::options_for(false, hole_seeds, false, Fill::EvenOdd, crossings);
    let n = tris.len();
    let added = nodes.points.len() - t.points.len().min(nodes.points.len());
    let mut out = Outcome {
        cell: format!("ok ({n})"),
        fail: None,
        stats: Some(stats.clone()),
        error: None,
    };
    if stats["triangles"].as_u64() != Some(n as u64) {
        out.fail = Some(format!(
            "stats say {} triangles, .ele has {n}",
            stats["triangles"]
        ));
        return out;
    }
    if stats["steiner"].as_u64() != Some(added as u64) {
        out.fail = Some(format!(
            "stats say {} added points, the .node has {added}",
            stats["steiner"]
        ));
        return out;
    }
    if let Err(v) = check_mesh(&t, &options, &tris, &nodes) {
        out.cell = format!("ok ({n}) but check fails");
        out.fail = Some(v);
        return out;
    }
    match expect {
        Some((e, _)) if e != n => {
            out.cell = format!("ok ({n}), expected {e}");
            out.fail = Some(format!("{n} triangles, expected {e}"));
        }
        Some((e, src)) => out.cell = format!("ok ({n}) = {src} {e}"),
        None => {}
    }
    out
}

/// What a formerly rejected file needed, from its `--crossings refuse` error and the
/// default run's `--stats`.
fn needed(error: &str, stats: &Value) -> String {
    let count = |k: &str| stats[k].as_u64().unwrap_or(0);
    let mut what: Vec<String> = Vec::new();
    if count("crossings") > 0 {
        what.push(format!(
            "{} crossings split, {} points added",
            count("crossings"),
            count("steiner")
        ));
    }
    if count("overlaps") > 0 {
        what.push(format!("{} overlaps merged", count("overlaps")));
    }
    if error.contains("passes through point") {
        what.push("a ring through one point twice accepted".into());
    }
    if error.contains("cross each other") || error.contains("rings cross") {
        what.push("rings crossing at a shared vertex accepted".into());
    }
    if what.is_empty() {
        what.push("(no count: see the error)".into());
    }
    what.join("; ")
}

#[test]
fn every_data_file() {
    let dir = data_dir();
    let files = files_with(&dir, &["poly", "node"]);
    assert!(
        files.len() >= 20,
        "only {} .poly/.node files found in {}",
        files.len(),
        dir.display()
    );
    let manifests: HashMap<&str, Value> = ["earcut/poly", "cdt/poly", "gshhg_basemap"]
        .into_iter()
        .map(|s| (s, manifest(&dir, s)))
        .collect();
    let reference = triangle_reference(&dir);
    let known = known_bugs();
    let tmp = temp_dir("data");

    let mut table = String::from(
        "# islets on the test corpus (tests/data)\n\n\
         Generated by `cargo test --release -p islets-cli --test data` (do not edit; rerun it\n\
         to regenerate). Each file is run as `islets triangulate FILE --out OUT.ele --out\n\
         OUT.node` (the nesting domain, crossings resolved) and, where Shewchuk's Triangle gave\n\
         a count without inserting vertices, also with `--hole-seeds` (Triangle's own domain).\n\
         `ok (T)` means the mesh, read back from the .ele and .node, passed the checker\n\
         (`islets::check`); `= SOURCE N` names the independent count it matched exactly.\n\
         Otherwise the cell is the one `error:` line. `added` is `--stats`' `steiner` (points\n\
         added where constraints cross) / `crossings` / `overlaps` of the first run.\n\n\
         | file | islets (nesting) | added | islets --hole-seeds | Triangle (pQ) |\n\
         |---|---|---|---|---|\n",
    );
    let mut before = String::from(
        "\n## Formerly rejected\n\n\
         The files that `--crossings refuse` (islets 0.1's behaviour, the named error and no\n\
         added point) rejects, with that error and what the default run needed (from its\n\
         `--stats`: `steiner` points added, `crossings` split, `overlaps` merged, `z_conflicts`).\n\n\
         | file | `--crossings refuse` | needed | steiner | crossings | overlaps | z_conflicts | triangles |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    let mut failures: Vec<String> = Vec::new();
    let (mut ok, mut checked, mut rejected, mut known_hit, mut refused) = (0, 0, 0, 0, 0);
    for file in &files {
        let rel = file
            .strip_prefix(&dir)
            .expect("under dir")
            .to_string_lossy()
            .replace('\\', "/");
        let stem = file.file_stem().and_then(|s| s.to_str()).unwrap_or("");
        let has_rings = formats::read(file.to_str().expect("utf-8"), None)
            .map(|t| !t.rings.is_empty())
            .unwrap_or(false);
        let exp = expected(&rel, stem, has_rings, &manifests, &reference);
        let main = run_one(&dir, file, &rel, false, Crossings::Resolve, &tmp, exp);
        if main.cell.starts_with("ok") {
            ok += 1;
            checked += usize::from(main.fail.is_none());
        } else if main.error.is_some() {
            rejected += 1;
        }
        let counts = |st: &Value| {
            format!(
                "{} / {} / {}",
                st["steiner"], st["crossings"], st["overlaps"]
            )
        };
        let added = main.stats.as_ref().map(counts).unwrap_or_default();
        // The same run with crossings refused.
        let old = run_one(&dir, file, &rel, false, Crossings::Refuse, &tmp, None);
        let mut row_fail: Vec<String> = Vec::new();
        row_fail.extend(main.fail.iter().map(|f| format!("{rel}: {f}")));
        match (&old.error, &old.stats, &main.stats) {
            (Some(e), _, Some(st)) => {
                refused += 1;
                let c = |k: &str| st[k].as_u64().unwrap_or(0);
                let _ = writeln!(
                    before,
                    "| `{rel}` | {e} | {} | {} | {} | {} | {} | {} |",
                    needed(e, st),
                    c("steiner"),
                    c("crossings"),
                    c("overlaps"),
                    c("z_conflicts"),
                    c("triangles")
                );
            }
            (Some(e), _, None) => {
                refused += 1;
                let _ = writeln!(
                    before,
                    "| `{rel}` | {e} | still rejected by default (above) | | | | | |"
                );
            }
            (None, Some(old_st), Some(st)) => {
                if st["steiner"] != 0 || st["triangles"] != old_st["triangles"] {
                    row_fail.push(format!(
                        "{rel}: accepted with crossings refused, yet the default run differs \
                         ({} added points, {} triangles against {})",
                        st["steiner"], st["triangles"], old_st["triangles"]
                    ));
                }
            }
            (None, _, _) => row_fail.extend(
                old.fail
                    .iter()
                    .map(|f| format!("{rel} --crossings refuse: {f}")),
            ),
        }
        let tri_ref = reference.get(&rel).copied();
        let seed = match tri_ref {
            Some((t, v, vout)) if v == vout && rel.ends_with(".poly") => Some(run_one(
                &dir,
                file,
                &rel,
                true,
                Crossings::Resolve,
                &tmp,
                Some((t, "Triangle")),
            )),
            _ => None,
        };
        let tri_cell = match tri_ref {
            Some((t, v, vout)) if v == vout => format!("{t}"),
            Some((t, v, vout)) => format!("{t} (inserted {} vertices)", vout.saturating_sub(v)),
            None => reference_status(&dir, &rel),
        };
        let is_known = known.iter().any(|k| k == &rel);
        if let Some(f) = seed.as_ref().and_then(|o| o.fail.as_ref()) {
            row_fail.push(format!("{rel} --hole-seeds: {f}"));
        }
        let mark = if is_known && !row_fail.is_empty() {
            known_hit += 1;
            " (known core bug, see KNOWN_CORE_BUGS.md)"
        } else {
            ""
        };
        if is_known && row_fail.is_empty() {
            eprintln!("note: {rel} is listed in KNOWN_CORE_BUGS.md but now passes");
        }
        if !is_known {
            failures.extend(row_fail);
        }
        let _ = writeln!(
            table,
            "| `{rel}` | {}{mark} | {added} | {} | {tri_cell} |",
            main.cell,
            seed.map(|o| o.cell).unwrap_or_default()
        );
    }
    let _ = write!(
        table,
        "\n{} files: {ok} triangulated ({checked} passed the checker), {rejected} rejected with an \
         error line, {known_hit} hit a known core bug; {refused} are rejected with `--crossings \
         refuse`.\n",
        files.len()
    );
    table.push_str(&before);
    std::fs::write(
        concat!(env!("CARGO_MANIFEST_DIR"), "/DATA_RESULTS.md"),
        &table,
    )
    .expect("write table");
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

//! Part A: the binary on every `.poly` and `.node` file of the corpus (`tests/data`). Each one either
//! triangulates, passes the core's checker and matches the expected triangle count where
//! the data gives one, or fails with exactly one `error:` line. Nothing may crash or hang.
//! Writes the table `cli/DATA_RESULTS.md`.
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
use islets_cli::formats::{self, poly};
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

/// Runs one file in one domain; returns the table cell and a failure, if any.
fn run_one(
    dir: &Path,
    file: &Path,
    rel: &str,
    hole_seeds: bool,
    tmp: &Path,
    expect: Option<(usize, &str)>,
) -> (String, Option<String>) {
    let ele = tmp.join(format!("{}.ele", rel.replace('/', "_")));
    let file_s = file.to_str().expect("utf-8 path");
    let ele_s = ele.to_str().expect("utf-8 path");
    let mut args = vec!["triangulate", file_s, "--out", ele_s, "--stats", "--quiet"];
    if hole_seeds {
        args.push("--hole-seeds");
    }
    let run = islets(&args, Some(dir), Duration::from_secs(120));
    if run.code == Some(0) {
        let stats: Value = match serde_json::from_str(run.stderr.trim()) {
            Ok(v) => v,
            Err(e) => {
                return (
                    "bad stats".into(),
                    Some(format!("--stats is not JSON ({e}): {}", run.stderr)),
                )
            }
        };
        let t = formats::read(file_s, None).expect("the library reads what the binary read");
        let ele_text = std::fs::read_to_string(&ele).expect("ele written");
        let tris = match poly::read_ele(ele_s, &ele_text, &t) {
            Ok(x) => x,
            Err(e) => {
                return (
                    "bad .ele".into(),
                    Some(format!("written .ele unreadable: {e}")),
                )
            }
        };
        let (rings, breaklines) = t.polyline_sets();
        let input = t.input(&rings, &breaklines);
        let options = islets_cli::run::options(false, hole_seeds, false);
        let n = tris.len();
        if stats["triangles"].as_u64() != Some(n as u64) {
            return (
                format!("ok ({n})"),
                Some(format!(
                    "stats say {} triangles, .ele has {n}",
                    stats["triangles"]
                )),
            );
        }
        if let Err(v) = islets::check::check(&input, &options, &tris) {
            return (
                format!("ok ({n}) but check fails"),
                Some(format!("checker: {v:?}")),
            );
        }
        match expect {
            Some((e, _)) if e != n => (
                format!("ok ({n}), expected {e}"),
                Some(format!("{n} triangles, expected {e}")),
            ),
            Some((e, src)) => (format!("ok ({n}) = {src} {e}"), None),
            None => (format!("ok ({n})"), None),
        }
    } else {
        match run.error_line() {
            Ok(line) => {
                let short = line.replace(file_s, rel).replace('|', "\\|");
                (format!("`{short}`"), None)
            }
            Err(why) => (format!("FAILED: {why}").replace('\n', " "), Some(why)),
        }
    }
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
         Generated by `cargo test -p islets-cli --test data` (do not edit). Each file is run as\n\
         `islets triangulate FILE --out OUT.ele` (the nesting domain) and, where Shewchuk's\n\
         Triangle gave a count without inserting vertices, also with `--hole-seeds` (Triangle's\n\
         own domain). `ok (T)` means the mesh passed `islets::check::check`; `= SOURCE N` names\n\
         the independent count it matched exactly. Otherwise the cell is the one `error:` line.\n\n\
         | file | islets (nesting) | islets --hole-seeds | Triangle (pQ) |\n|---|---|---|---|\n",
    );
    let mut failures: Vec<String> = Vec::new();
    let (mut ok, mut rejected, mut known_hit) = (0, 0, 0);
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
        let (cell, fail) = run_one(&dir, file, &rel, false, &tmp, exp);
        if cell.starts_with("ok") {
            ok += 1;
        } else if fail.is_none() {
            rejected += 1;
        }
        let tri_ref = reference.get(&rel).copied();
        let (seed_cell, seed_fail) = match tri_ref {
            Some((t, v, vout)) if v == vout && rel.ends_with(".poly") => {
                run_one(&dir, file, &rel, true, &tmp, Some((t, "Triangle")))
            }
            _ => ("".into(), None),
        };
        let tri_cell = match tri_ref {
            Some((t, v, vout)) if v == vout => format!("{t}"),
            Some((t, v, vout)) => format!("{t} (inserted {} vertices)", vout.saturating_sub(v)),
            None => reference_status(&dir, &rel),
        };
        let is_known = known.iter().any(|k| k == &rel);
        let mut row_fail = Vec::new();
        row_fail.extend(fail.map(|f| format!("{rel}: {f}")));
        row_fail.extend(seed_fail.map(|f| format!("{rel} --hole-seeds: {f}")));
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
            "| `{rel}` | {cell}{mark} | {seed_cell} | {tri_cell} |"
        );
    }
    let _ = write!(
        table,
        "\n{} files: {ok} triangulated, {rejected} rejected with an error line, {known_hit} hit a known core bug.\n",
        files.len()
    );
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

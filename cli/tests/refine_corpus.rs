//! Quality refinement (#13) of every file of the corpus: refined to 30 degrees (hole seeds
//! where the file has them, else the nesting rule), each mesh passes the invariant checker
//! and `check_quality` against the unrefined mesh, and the summary's counts agree with
//! what the checker measures. A budget of 20,000 added points per file bounds the run
//! (two files need more: `debug2.poly` and `world_c.poly`; they stop at the budget, which
//! is then counted in `left_budget` and checked like the rest).

mod common;

use common::{corpus_domain, data_dir, files_with};
use islets::check::{check_mesh, check_quality};
use islets::{triangulate, Options, Quality};

#[test]
fn every_corpus_file_refines_and_passes_the_checkers() {
    let files = files_with(&data_dir(), &["poly", "node", "geojson", "wkt"]);
    assert!(files.len() >= 100, "{} files", files.len());
    let mut failures = Vec::new();
    for path in &files {
        let name = path.display().to_string();
        let t = match islets_cli::formats::read(&name, None) {
            Ok(t) => t,
            Err(e) => {
                failures.push(format!("{name}: unreadable: {e}"));
                continue;
            }
        };
        let (rings, breaklines) = t.polyline_sets();
        let input = t.input(&rings, &breaklines);
        let options = Options {
            domain: corpus_domain(&t),
            quality: Quality {
                max_steiner: Some(20_000),
                ..Quality::angle(30.0)
            },
            ..Options::DEFAULT
        };
        let mesh = match triangulate(&input, &options) {
            Ok(m) => m,
            Err(e) => {
                // Only an input the unrefined run refuses too may fail.
                let plain = Options {
                    quality: Quality::OFF,
                    ..options
                };
                if triangulate(&input, &plain).is_ok() {
                    failures.push(format!("{name}: refinement failed: {e}"));
                }
                continue;
            }
        };
        if let Err(v) = check_mesh(&input, &options, &mesh.triangles, &mesh.steiner) {
            failures.push(format!("{name}: checker: {v:?}"));
            continue;
        }
        match check_quality(&input, &options, &mesh) {
            Err(v) => failures.push(format!("{name}: check_quality: {v:?}")),
            Ok(report) => {
                if let Err(v) = report.agrees_with(&mesh.summary, &options.quality) {
                    failures.push(format!("{name}: counts: {v:?}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

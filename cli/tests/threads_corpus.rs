//! The parallel Delaunay phase (#14) on every file of the corpus: with 2 and 3 threads,
//! every file that triangulates gives the same triangles, regions and depths as with one
//! (in keep mode, so every region is compared), and the files large enough for two
//! strips do run on several threads (the GSHHG coastlines among them).

mod common;

use std::num::NonZeroUsize;

use common::{corpus_domain, data_dir, files_with};
use islets::{triangulate, Options, MIN_STRIP_POINTS};

/// Triangles with region and depth, each rotated to start at its smallest vertex, sorted.
fn canonical(m: &islets::Mesh) -> Vec<([u32; 3], u32, u32)> {
    let mut t: Vec<_> = m
        .triangles
        .iter()
        .zip(m.regions.iter().zip(&m.depths))
        .map(|(v, (&r, &d))| {
            let k = (0..3).min_by_key(|&k| v[k]).unwrap();
            ([v[k], v[(k + 1) % 3], v[(k + 2) % 3]], r, d)
        })
        .collect();
    t.sort_unstable();
    t
}

#[test]
fn every_corpus_file_gives_the_same_mesh_for_any_thread_count() {
    let files = files_with(&data_dir(), &["poly", "node", "geojson", "wkt"]);
    assert!(files.len() >= 100, "{} files", files.len());
    let mut failures = Vec::new();
    let mut parallel = Vec::new();
    for path in &files {
        let name = path.display().to_string();
        let Ok(t) = islets_cli::formats::read(&name, None) else {
            continue;
        };
        let (rings, breaklines) = t.polyline_sets();
        let input = t.input(&rings, &breaklines);
        let options = Options {
            domain: corpus_domain(&t),
            keep_islets: true,
            threads: NonZeroUsize::new(1),
            ..Options::DEFAULT
        };
        let Ok(one) = triangulate(&input, &options) else {
            continue;
        };
        let want = canonical(&one);
        for threads in [2, 3] {
            let several = Options {
                threads: NonZeroUsize::new(threads),
                ..options
            };
            match triangulate(&input, &several) {
                Ok(m) if canonical(&m) == want => {
                    if m.summary.threads > 1 && threads == 2 {
                        parallel.push(name.clone());
                    }
                }
                Ok(m) => failures.push(format!(
                    "{name}: {threads} threads ({} ran): another mesh ({} triangles, {} with one)",
                    m.summary.threads,
                    m.triangles.len(),
                    one.triangles.len()
                )),
                Err(e) => failures.push(format!("{name}: {threads} threads: {e}")),
            }
        }
        if t.points.len() >= 2 * MIN_STRIP_POINTS && !parallel.contains(&name) {
            failures.push(format!(
                "{name}: large enough for two strips, ran on one thread"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    eprintln!(
        "{} of {} files ran on several threads",
        parallel.len(),
        files.len()
    );
    for coast in ["world_c", "north_america_l", "africa_l"] {
        assert!(
            parallel.iter().any(|f| f.contains(coast)),
            "{coast} ran on one thread"
        );
    }
    assert!(
        parallel.len() >= 10,
        "{} files ran on threads",
        parallel.len()
    );
}

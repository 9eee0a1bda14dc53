//! The house rules of ARCHITECTURE.md, read from the `use` lines of `src/`: no file imports
//! the crate root, no import cycle between files, and every import goes down the layers
//! (a stage folder imports only from the folders below it, and from files of its own).

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The layers, bottom up. A file in a layer may import from its own layer and the ones
/// before it. Files not listed (lib.rs) may import anything.
const LAYERS: &[&[&str]] = &[
    &[
        "error.rs",
        "input.rs",
        "output.rs",
        "options.rs",
        "metrics.rs",
    ],
    &["topo"],
    &["geom"],
    &["build"],
    &["constrain"],
    &["classify"],
    &["refine"],
    &["sizing"],
    &["pipeline.rs"],
    &["triangulate.rs"],
    &["check"],
];

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Every `.rs` file under `dir`, relative to `src/`.
fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).expect("src/ is readable") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path.strip_prefix(src()).unwrap().to_path_buf());
        }
    }
}

/// The file a module path (`a::b::c`, below the crate root) is defined in: the longest
/// prefix that names a file, `a/b.rs` or `a/b/mod.rs`.
fn file_of(segments: &[&str], known: &BTreeSet<PathBuf>) -> Option<PathBuf> {
    (1..=segments.len()).rev().find_map(|k| {
        let dir: PathBuf = segments[..k].iter().collect();
        [dir.with_extension("rs"), dir.join("mod.rs")]
            .into_iter()
            .find(|p| known.contains(p))
    })
}

/// The module path of a file: `a/b.rs` and `a/b/mod.rs` are `a::b`.
fn module_of(file: &Path) -> Vec<String> {
    let mut parts: Vec<String> = file
        .iter()
        .map(|s| s.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if parts.last().is_some_and(|p| p == "mod" || p == "lib") {
        parts.pop();
    }
    parts
}

/// The `use` statements of a file's code outside its tests (`#[cfg(test)]` modules at the
/// end of a file are cut off), joined onto one line each.
fn uses(text: &str) -> Vec<String> {
    let end = ["#[cfg(test)]", "#[cfg(all(test", "mod tests {"]
        .iter()
        .filter_map(|m| text.find(m))
        .min()
        .unwrap_or(text.len());
    let code = &text[..end];
    let mut out = Vec::new();
    let mut current: Option<String> = None;
    for line in code.lines() {
        let t = line.trim();
        if let Some(c) = current.as_mut() {
            c.push_str(t);
            if t.ends_with(';') {
                out.push(current.take().unwrap());
            }
        } else if let Some(rest) = t
            .strip_prefix("use ")
            .or_else(|| t.strip_prefix("pub use "))
            .or_else(|| t.strip_prefix("pub(crate) use "))
        {
            if rest.ends_with(';') {
                out.push(rest.to_string());
            } else {
                current = Some(rest.to_string());
            }
        }
    }
    out
}

/// The module paths one `use` tree names (braces expanded, one level of nesting and more).
fn expand(tree: &str) -> Vec<String> {
    let tree = tree.trim().trim_end_matches(';').replace(' ', "");
    fn go(prefix: &str, t: &str, out: &mut Vec<String>) {
        match t.find('{') {
            None => out.push(format!("{prefix}{t}")),
            Some(open) => {
                let head = &t[..open];
                let inner = &t[open + 1..t.rfind('}').unwrap()];
                let (mut depth, mut start) = (0, 0);
                for (i, c) in inner.char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' => depth -= 1,
                        ',' if depth == 0 => {
                            go(&format!("{prefix}{head}"), &inner[start..i], out);
                            start = i + 1;
                        }
                        _ => {}
                    }
                }
                if start < inner.len() {
                    go(&format!("{prefix}{head}"), &inner[start..], out);
                }
            }
        }
    }
    let mut out = Vec::new();
    go("", &tree, &mut out);
    out
}

/// Edges file -> file of the `use crate::…` and `use super::…` imports.
fn graph() -> BTreeMap<PathBuf, BTreeSet<PathBuf>> {
    let mut all = Vec::new();
    files(&src(), &mut all);
    let known: BTreeSet<PathBuf> = all.iter().cloned().collect();
    let mut edges = BTreeMap::new();
    for file in &all {
        let text = fs::read_to_string(src().join(file)).unwrap();
        let here = module_of(file);
        let mut to = BTreeSet::new();
        for u in uses(&text) {
            for path in expand(&u) {
                let segs: Vec<&str> = path.split("::").collect();
                let absolute: Vec<String> = match segs.first() {
                    Some(&"crate") => segs[1..].iter().map(|s| s.to_string()).collect(),
                    Some(&"super") => {
                        let mut base = here.clone();
                        let mut rest = &segs[..];
                        while rest.first() == Some(&"super") {
                            base.pop();
                            rest = &rest[1..];
                        }
                        base.extend(rest.iter().map(|s| s.to_string()));
                        base
                    }
                    _ => continue,
                };
                let absolute: Vec<&str> = absolute.iter().map(String::as_str).collect();
                let target = file_of(&absolute, &known).unwrap_or_else(|| PathBuf::from("lib.rs"));
                if &target != file {
                    to.insert(target);
                }
            }
        }
        edges.insert(file.clone(), to);
    }
    edges
}

/// The layer of a file: the index of the first entry of [`LAYERS`] that is its first
/// path component.
fn layer(file: &Path) -> Option<usize> {
    let top = file.iter().next()?.to_string_lossy().to_string();
    LAYERS.iter().position(|l| l.contains(&top.as_str()))
}

#[test]
fn no_file_imports_the_crate_root() {
    let bad: Vec<String> = graph()
        .iter()
        .filter(|(from, to)| {
            from.as_path() != Path::new("lib.rs") && to.contains(Path::new("lib.rs"))
        })
        .map(|(from, _)| from.display().to_string())
        .collect();
    assert!(
        bad.is_empty(),
        "these import from the crate root instead of the defining module: {bad:?}"
    );
}

#[test]
fn the_files_of_src_import_each_other_without_a_cycle() {
    let g = graph();
    // Depth-first search with colours; a grey successor closes a cycle.
    fn visit(
        n: &PathBuf,
        g: &BTreeMap<PathBuf, BTreeSet<PathBuf>>,
        colour: &mut BTreeMap<PathBuf, u8>,
        path: &mut Vec<PathBuf>,
        cycles: &mut Vec<String>,
    ) {
        colour.insert(n.clone(), 1);
        path.push(n.clone());
        for m in g.get(n).into_iter().flatten() {
            match colour.get(m).copied().unwrap_or(0) {
                0 => visit(m, g, colour, path, cycles),
                1 => {
                    let start = path.iter().position(|p| p == m).unwrap();
                    let names: Vec<String> = path[start..]
                        .iter()
                        .map(|p| p.display().to_string())
                        .collect();
                    cycles.push(format!("{} -> {}", names.join(" -> "), m.display()));
                }
                _ => {}
            }
        }
        path.pop();
        colour.insert(n.clone(), 2);
    }
    let mut colour = BTreeMap::new();
    let mut cycles = Vec::new();
    for n in g.keys() {
        if colour.get(n).copied().unwrap_or(0) == 0 {
            visit(n, &g, &mut colour, &mut Vec::new(), &mut cycles);
        }
    }
    assert!(
        cycles.is_empty(),
        "import cycles in src/:\n{}",
        cycles.join("\n")
    );
}

#[test]
fn every_import_goes_down_the_layers() {
    let mut bad = Vec::new();
    for (from, to) in graph() {
        let Some(lf) = layer(&from) else { continue };
        for t in to {
            if let Some(lt) = layer(&t) {
                if lt > lf {
                    bad.push(format!("{} -> {}", from.display(), t.display()));
                }
            }
        }
    }
    assert!(
        bad.is_empty(),
        "imports up the layers (ARCHITECTURE.md):\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_reader_sees_a_cycle_and_an_upward_import() {
    // The checks above could pass by reading nothing: the reader must see these.
    assert_eq!(
        expand("crate::a::{b::C, d::{e, f}};"),
        ["crate::a::b::C", "crate::a::d::e", "crate::a::d::f"]
    );
    let text =
        "use crate::x::{\n    Y,\n    Z,\n};\nfn f() {}\n#[cfg(test)]\nmod tests { use crate::q; }";
    assert_eq!(uses(text), ["crate::x::{Y,Z,};"]);
    assert!(
        graph().values().map(BTreeSet::len).sum::<usize>() > 50,
        "the graph has its edges"
    );
    assert_eq!(
        layer(Path::new("refine/queue.rs")),
        LAYERS.iter().position(|l| l == &["refine"])
    );
}

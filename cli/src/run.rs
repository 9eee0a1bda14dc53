//! Running the core on a [`Terrain`]: the phase timer and progress bar (an
//! [`islets::Observer`]), the error message that names file items, and the stats.

use std::sync::{Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use islets::{
    Crossings, Domain, Error, Fill, Observer, Options, Phase, Polyline, Segment, Steiner, Summary,
};

use crate::error::CliError;
use crate::terrain::Terrain;

/// Output of one triangulation.
#[derive(Clone, Debug, Default)]
pub struct Tin {
    /// Triangles, counter-clockwise, by point index.
    pub triangles: Vec<[u32; 3]>,
    /// Region per triangle: 0 land, `k + 1` inside islet ring `k` (hole seed `k`).
    pub regions: Vec<u32>,
    /// Nesting depth per triangle.
    pub depths: Vec<u32>,
    /// Points the core added where constraints cross: vertex `n + k` of the triangles is
    /// `steiner[k]` (`n` input points).
    pub steiner: Vec<Steiner>,
    /// The core's counts.
    pub summary: Summary,
    /// Time in each phase.
    pub timings: Timings,
}

/// Milliseconds per phase, file I/O excluded.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Input checks.
    pub validate_ms: f64,
    /// Sort and Delaunay triangulation.
    pub delaunay_ms: f64,
    /// Constraint insertion.
    pub constrain_ms: f64,
    /// Nesting and islet search.
    pub islets_ms: f64,
    /// Quality refinement (0 without it).
    pub refine_ms: f64,
    /// Writing triangles.
    pub output_ms: f64,
    /// All of it.
    pub total_ms: f64,
    /// Reading the input files (set by the caller that reads them; not in `total_ms`).
    pub read_ms: f64,
}

/// Times the phases and drives an optional progress bar. The core shares it between
/// threads (`Options::observer`), so the marks sit behind a lock.
pub struct Watch {
    start: Instant,
    marks: Mutex<Vec<(Phase, Instant)>>,
    bar: Option<ProgressBar>,
}

impl Watch {
    /// A watch; with `bar`, a progress bar is drawn on stderr.
    pub fn new(bar: bool) -> Self {
        let bar = bar.then(|| {
            let b = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
            if let Ok(style) =
                ProgressStyle::with_template("{spinner} {msg:>10} [{bar:40}] {pos}/{len}")
            {
                b.set_style(style.progress_chars("=> "));
            }
            b
        });
        Watch {
            start: Instant::now(),
            marks: Mutex::new(Vec::new()),
            bar,
        }
    }

    /// The time of each phase, from the marks so far.
    pub fn timings(&self) -> Timings {
        let marks = self.marks();
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        let span = |p: Phase| {
            let i = marks.iter().position(|m| m.0 == p)?;
            let end = marks.get(i + 1).map_or_else(Instant::now, |m| m.1);
            Some(ms(end - marks[i].1))
        };
        let end = marks
            .iter()
            .find(|m| m.0 == Phase::Done)
            .map_or_else(Instant::now, |m| m.1);
        Timings {
            validate_ms: span(Phase::Validate).unwrap_or(0.0),
            delaunay_ms: span(Phase::Delaunay).unwrap_or(0.0),
            constrain_ms: span(Phase::Constrain).unwrap_or(0.0),
            islets_ms: span(Phase::Islets).unwrap_or(0.0),
            refine_ms: span(Phase::Refine).unwrap_or(0.0),
            output_ms: span(Phase::Output).unwrap_or(0.0),
            total_ms: ms(end - self.start),
            read_ms: 0.0,
        }
    }

    /// The marks so far (a panic that poisoned the lock left them whole: each is pushed
    /// in one step).
    fn marks(&self) -> MutexGuard<'_, Vec<(Phase, Instant)>> {
        self.marks.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Removes the progress bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

impl Observer for Watch {
    fn phase(&self, phase: Phase) {
        self.marks().push((phase, Instant::now()));
        if let Some(b) = &self.bar {
            b.set_message(format!("{phase:?}").to_lowercase());
            b.set_position(0);
        }
    }

    fn progress(&self, done: usize, total: usize) {
        if let Some(b) = &self.bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    }
}

impl Tin {
    /// Whether triangle `i` is a kept islet triangle: a region other than land (0); with
    /// no regions (a TIN read from an `.ele`), an odd depth.
    pub fn is_islet(&self, i: usize) -> bool {
        if self.regions.is_empty() {
            self.depths.get(i).is_some_and(|d| d % 2 == 1)
        } else {
            self.regions.get(i).is_some_and(|&r| r != 0)
        }
    }

    /// Every vertex the triangles refer to: `t`'s points, then the added points.
    pub fn points(&self, t: &Terrain) -> Vec<[f64; 2]> {
        let mut p = Vec::with_capacity(t.points.len() + self.steiner.len());
        p.extend_from_slice(&t.points);
        p.extend(self.steiner.iter().map(|s| s.point));
        p
    }
}

/// The domain chosen on the command line, with the default fill rule (even-odd) and
/// crossings resolved.
pub fn options(convex_hull: bool, hole_seeds: bool, keep_islets: bool) -> Options<'static> {
    options_for(
        convex_hull,
        hole_seeds,
        keep_islets,
        Fill::default(),
        Crossings::default(),
    )
}

/// The options of the command line: domain, keep mode, `--fill` and `--crossings`.
pub fn options_for(
    convex_hull: bool,
    hole_seeds: bool,
    keep_islets: bool,
    fill: Fill,
    crossings: Crossings,
) -> Options<'static> {
    Options {
        domain: if hole_seeds {
            Domain::HoleSeeds
        } else if convex_hull {
            Domain::ConvexHull
        } else {
            Domain::Nesting
        },
        keep_islets,
        fill,
        crossings,
        ..Options::DEFAULT
    }
}

/// `--cell SIZE`: a positive, finite cell size.
pub fn parse_cell(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(c) if c.is_finite() && c > 0.0 => Ok(c),
        _ => Err(format!(
            "the cell size must be a positive number, not {text:?}"
        )),
    }
}

/// `--quality DEG`: a smallest angle in degrees, at least 0 and below 60.
pub fn parse_min_angle(text: &str) -> Result<f64, String> {
    let deg: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a number of degrees"))?;
    if !(0.0..60.0).contains(&deg) {
        return Err(format!(
            "{text} degrees is out of range: the smallest angle must be at least 0 and below 60"
        ));
    }
    Ok(deg)
}

/// `--max-area A`: a positive area (infinity: no limit).
pub fn parse_max_area(text: &str) -> Result<f64, String> {
    let a: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a number"))?;
    if a.is_nan() || a <= 0.0 {
        return Err(format!("{text} is not a positive area"));
    }
    Ok(a)
}

/// Triangulates `t`, asking the core for regions and depths in every mode, with `watch`
/// as the observer.
pub fn triangulate(t: &Terrain, options: &Options, watch: &Watch) -> Result<Tin, CliError> {
    let (rings, breaklines) = t.polyline_sets();
    let input = t.input(&rings, &breaklines);
    let options = Options {
        regions: true,
        observer: Some(watch),
        ..*options
    };
    let result = islets::triangulate(&input, &options).map(|m| Tin {
        triangles: m.triangles,
        regions: m.regions,
        depths: m.depths,
        steiner: m.steiner,
        summary: m.summary,
        timings: Timings::default(),
    });
    watch.finish();
    match result {
        Ok(mut tin) => {
            tin.timings = watch.timings();
            Ok(tin)
        }
        Err(e) => Err(explain(t, &e)),
    }
}

/// The core's message for `e`, prefixed by the file (and the line of the first item it
/// names), followed by what the named items are in the file.
pub fn explain(t: &Terrain, e: &Error) -> CliError {
    let mut notes: Vec<String> = Vec::new();
    let mut line = 0;
    let mut note_line = |l: usize| {
        if line == 0 && l > 0 {
            line = l;
        }
    };
    let point = |p: u32, notes: &mut Vec<String>, note_line: &mut dyn FnMut(usize)| {
        let l = t.lines.get(p as usize).copied().unwrap_or(0);
        note_line(l);
        notes.push(if l > 0 {
            format!("point {p} is vertex {} at line {l}", t.id(p))
        } else {
            format!("point {p} is vertex {}", t.id(p))
        });
    };
    let polyline = |pl: Polyline, notes: &mut Vec<String>, note_line: &mut dyn FnMut(usize)| {
        let o = match pl {
            Polyline::Ring(k) => t.ring_origin.get(k as usize),
            Polyline::Breakline(k) => t.breakline_origin.get(k as usize),
        };
        if let Some(o) = o {
            note_line(o.line);
            notes.push(format!("{pl} is {}", o.label));
        }
    };
    let segment = |s: Segment, notes: &mut Vec<String>, note_line: &mut dyn FnMut(usize)| {
        let o = match s.polyline {
            Polyline::Ring(k) => t.ring_origin.get(k as usize),
            Polyline::Breakline(k) => t.breakline_origin.get(k as usize),
        };
        match o.and_then(|o| o.edges.get(s.edge as usize)) {
            Some(edge) => {
                note_line(edge.line);
                notes.push(if edge.line > 0 {
                    format!("{s} is {} at line {}", edge.label, edge.line)
                } else {
                    format!("{s} is {}", edge.label)
                });
            }
            None => {
                if let Some(o) = o {
                    note_line(o.line);
                    notes.push(format!("{} is {}", s.polyline, o.label));
                }
            }
        }
    };
    match *e {
        Error::NonFiniteCoordinate { point: p } | Error::CoordinateOutOfRange { point: p, .. } => {
            point(p, &mut notes, &mut note_line)
        }
        Error::BadHoleSeed { seed } => {
            if let Some(&l) = t.hole_lines.get(seed as usize) {
                note_line(l);
                notes.push(format!("hole seed {seed} is hole {} at line {l}", seed + 1));
            }
        }
        Error::PointIndexOutOfRange { polyline: pl, .. } => {
            polyline(pl, &mut notes, &mut note_line)
        }
        Error::RingTooShort { ring, .. }
        | Error::RingDegenerate { ring }
        | Error::BreaklineTooShort { breakline: ring } => {
            let pl = match *e {
                Error::BreaklineTooShort { .. } => Polyline::Breakline(ring),
                _ => Polyline::Ring(ring),
            };
            polyline(pl, &mut notes, &mut note_line)
        }
        Error::RingSelfTouching { ring, point: p } => {
            polyline(Polyline::Ring(ring), &mut notes, &mut note_line);
            point(p, &mut notes, &mut note_line);
        }
        Error::ConstraintsCross { first, second } | Error::ConstraintsOverlap { first, second } => {
            segment(first, &mut notes, &mut note_line);
            if second != first {
                segment(second, &mut notes, &mut note_line);
            }
        }
        Error::RingsCross {
            first,
            second,
            point: p,
        } => {
            polyline(Polyline::Ring(first), &mut notes, &mut note_line);
            polyline(Polyline::Ring(second), &mut notes, &mut note_line);
            point(p, &mut notes, &mut note_line);
        }
        _ => {}
    }
    let msg = if notes.is_empty() {
        e.to_string()
    } else {
        format!("{e} ({})", notes.join("; "))
    };
    if line > 0 {
        CliError::at(&t.name, line, msg)
    } else {
        CliError::file(&t.name, msg)
    }
}

/// The `--stats` object.
pub fn stats_json(t: &Terrain, options: &Options, tin: &Tin) -> serde_json::Value {
    let s = &tin.summary;
    let t_ms = &tin.timings;
    let round = |x: f64| (x * 1000.0).round() / 1000.0;
    let mut stats = serde_json::json!({
        "file": t.name,
        "points": s.points,
        "vertices": s.vertices,
        "duplicates": s.duplicates,
        "rings": s.rings,
        "breaklines": t.breaklines.len(),
        "hole_seeds": t.hole_seeds.len(),
        "dropped_zero_length_segments": t.dropped_segments,
        "triangles": s.triangles,
        "removed": s.removed,
        "islet_triangles": s.islet_triangles,
        "islet_triangles_removed": if options.keep_islets { 0 } else { s.islet_triangles },
        "constraint_edges": s.constraint_edges,
        "splits": s.splits,
        "steiner": s.steiner,
        "refined": s.refined,
        "left_input_angle": s.left_input_angle,
        "left_budget": s.left_budget,
        "left_unsplit": s.left_unsplit,
        "crossings": s.crossings,
        "overlaps": s.overlaps,
        "z_conflicts": s.z_conflicts,
        "workspace_bytes": s.workspace_bytes,
        "threads": s.threads,
        "validate_ms": round(t_ms.validate_ms),
        "delaunay_ms": round(t_ms.delaunay_ms),
        "constrain_ms": round(t_ms.constrain_ms),
        "islets_ms": round(t_ms.islets_ms),
        "refine_ms": round(t_ms.refine_ms),
        "output_ms": round(t_ms.output_ms),
        "total_ms": round(t_ms.total_ms),
        "read_ms": round(t_ms.read_ms),
        "min_angle_deg": islets::metrics::min_angle_deg(&tin.points(t), &tin.triangles),
    });
    // LAS input: points read and kept per ASPRS class.
    if let Some(classes) = classes_json(t) {
        stats["classes"] = classes;
    }
    stats
}

/// Points read and kept per ASPRS class (`{"2": {"read": n, "kept": m}, ...}`), for LAS
/// input only.
fn classes_json(t: &Terrain) -> Option<serde_json::Value> {
    if t.classes.is_empty() {
        return None;
    }
    let classes: serde_json::Map<String, serde_json::Value> = t
        .classes
        .iter()
        .map(|c| {
            let counts = serde_json::json!({"read": c.read, "kept": c.kept});
            (c.class.to_string(), counts)
        })
        .collect();
    Some(serde_json::Value::Object(classes))
}

/// The `islets info` object: what a file holds, read as `triangulate` reads it, without
/// triangulating: counts, the bounding box, the z range, the CRS, the LAS classes and
/// the time to read it.
pub fn info_json(t: &Terrain, read_ms: f64) -> serde_json::Value {
    let mut bbox = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in &t.points {
        bbox = [
            bbox[0].min(p[0]),
            bbox[1].min(p[1]),
            bbox[2].max(p[0]),
            bbox[3].max(p[1]),
        ];
    }
    let z = t.z.iter().filter(|v| !v.is_nan());
    let (zmin, zmax) = z.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
        (a.min(v), b.max(v))
    });
    let finite = |v: f64| v.is_finite().then_some(v);
    let mut info = serde_json::json!({
        "file": t.name,
        "points": t.points.len(),
        "has_z": t.has_z,
        "rings": t.rings.len(),
        "breaklines": t.breaklines.len(),
        "hole_seeds": t.hole_seeds.len(),
        "bbox": if t.points.is_empty() { serde_json::Value::Null } else { serde_json::json!(bbox) },
        "z_range": if t.has_z { serde_json::json!([finite(zmin), finite(zmax)]) } else { serde_json::Value::Null },
        "crs": t.crs.as_ref().map(|c| serde_json::json!({"epsg": c.epsg, "wkt": c.wkt})),
        "read_ms": (read_ms * 1000.0).round() / 1000.0,
    });
    if let Some(classes) = classes_json(t) {
        info["classes"] = classes;
    }
    info
}

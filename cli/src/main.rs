//! `islets`: constrained Delaunay triangulation of terrain with islets, at the shell.

use std::io::{IsTerminal, Write};
use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use islets::{Crossings, Fill, Placement};
use islets_cli::formats::{self, poly, xyz, Filter, InFormat, Returns};
use islets_cli::names;
use islets_cli::run::{self, Tin, Watch};
use islets_cli::tools::{self, Sample};
use islets_cli::write::{self, OutFormat};
use islets_cli::{CliError, Result, Terrain};

/// The demo input, compiled in: Africa with its lakes and the islands in them (GSHHG).
const DEMO: &str = include_str!("../data/africa_l.poly");

/// What `islets demo` writes.
const DEMO_OUTPUTS: &[(&str, OutFormat)] = &[
    ("demo.svg", OutFormat::Svg),
    ("demo.obj", OutFormat::Obj),
    ("demo.html", OutFormat::Html),
];

#[derive(Parser)]
#[command(
    name = "islets",
    version,
    about = "Constrained Delaunay triangulation of terrain with islets: lakes, islands in lakes, \
             nested to any depth, and breaklines",
    after_help = "Examples:\n  islets demo\n  islets triangulate lake.poly --out lake.ele\n  \
                  islets triangulate survey.xyz --rings lakes.geojson --out tin.obj --out tin.svg --stats\n  \
                  islets interpolate tin.ele --at wells.csv\n  \
                  islets contours --interval 10 survey.xyz --rings lakes.geojson --out contours.geojson"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Triangulate points, rings and breaklines; write the mesh in one or more formats.
    #[command(
        after_help = "Examples:\n  islets triangulate lake.poly --out lake.ele\n  \
        islets triangulate lake.poly --keep-islets --out lake.ele --out lake.node --stats\n  \
        islets triangulate parcels.geojson --fill winding --out parcels.svg\n  \
        islets triangulate roads.poly --crossings refuse --out roads.ele\n  \
        islets triangulate lake.poly --quality --out lake.ele --stats\n  \
        islets triangulate lake.poly --quality 25 --max-area 0.5 --max-steiner 10000 --out lake.ele\n  \
        islets triangulate points.xyz --rings lakes.geojson --out tin.obj --out tin.svg\n  \
        islets triangulate shore.wkt --to geojson > tin.geojson"
    )]
    Triangulate(TriangulateArgs),
    /// Interpolate z linearly on a TIN at the points of a file; writes CSV x,y,z,status.
    #[command(
        after_help = "Points outside the domain get status `outside`, points in an islet \
        `islet`; their z is empty.\n\nExamples:\n  islets interpolate tin.ele --at wells.csv\n  \
        islets interpolate survey.xyz --rings lakes.geojson --at wells.csv --out wells_z.csv"
    )]
    Interpolate(InterpolateArgs),
    /// Contour lines of a TIN every DZ, as GeoJSON LineStrings with property `z`.
    #[command(
        after_help = "Examples:\n  islets contours --interval 10 survey.xyz --out contours.geojson\n  \
        islets contours --interval 0.5 --base 0.25 tin.ele --out c.geojson"
    )]
    Contours(ContoursArgs),
    /// Read an input as `triangulate` would, without triangulating; print what it holds
    /// as JSON (counts, bounding box, z range, CRS, LAS classes, time to read).
    #[command(after_help = "Examples:\n  islets info ground.laz\n  \
        islets info survey.laz --classes 2,9 --returns last\n  islets info site.xml")]
    Info(InfoArgs),
    /// Triangulate the bundled example (Africa's lakes and the islands in them, GSHHG) and
    /// write demo.svg, demo.obj and demo.html (a 3-D view).
    #[command(after_help = "Example:\n  cargo run --release -p islets-cli -- demo --dir /tmp")]
    Demo(DemoArgs),
}

/// The classes of `--classes`, parsed whole by [`formats::parse_classes`] (a `Vec` by
/// another name: clap's derive would take `Option<Vec<u8>>` for a list of `u8` values).
type ClassList = Vec<u8>;

#[derive(Args)]
struct InputArgs {
    /// Input: .poly or .node (Triangle), .geojson/.json, .wkt, .xyz/.txt or .csv points,
    /// .las/.laz LiDAR, .xml LandXML (e.g. `lake.poly`, `survey.xyz`, `ground.laz`).
    input: String,
    /// Input format, when the extension does not tell (e.g. `--from geojson`).
    #[arg(long, value_enum, value_name = "FORMAT")]
    from: Option<InFormat>,
    /// A second file with rings and breaklines (GeoJSON, WKT or .poly) to combine with the
    /// input's points; equal coordinates are one point (e.g. `--rings lakes.geojson`).
    #[arg(long, value_name = "FILE")]
    rings: Option<String>,
    /// Domain: the convex hull is the boundary and every outermost ring is an islet
    /// (e.g. lakes given without a shore line).
    #[arg(long, conflicts_with = "hole_seeds")]
    convex_hull: bool,
    /// Domain: Triangle-style; every ring and breakline is a plain constraint, and the
    /// triangles reachable from each hole seed of the .poly (and from the hull) go.
    #[arg(long)]
    hole_seeds: bool,
    /// Fill rule: `even-odd` (land inside an odd number of rings, orientation ignored) or
    /// `winding` (land where the rings' winding numbers sum to more than 0: overlapping
    /// polygons unite; GeoJSON and WKT rings are oriented by role, exterior
    /// counter-clockwise and holes clockwise; .poly rings count as given)
    /// (e.g. `--fill winding`).
    #[arg(long, value_parser = names::parser::<Fill>(), value_name = "RULE",
          default_value_t = Fill::EvenOdd)]
    fill: Fill,
    /// Crossing or overlapping constraints: `resolve` adds a point where two cross
    /// (written after the input's points in every output) and merges overlaps; `refuse`
    /// stops with an error naming both instead, adding no point (e.g. `--crossings refuse`).
    #[arg(long, value_parser = names::parser::<Crossings>(), value_name = "RULE",
          default_value_t = Crossings::Resolve)]
    crossings: Crossings,
    /// Threads for the Delaunay phase (0: every core; 1: one); the mesh is the same
    /// triangles for any count. One is used below two strips of 1 024 points, and with
    /// --quality (e.g. `--threads 1`).
    #[arg(long, value_name = "N", default_value_t = 0)]
    threads: usize,
    /// LAS/LAZ input: keep only the points of these ASPRS classes, 0 to 255 (e.g.
    /// `--classes 2,9` for ground and water).
    #[arg(long, value_name = "LIST", value_parser = formats::parse_classes)]
    classes: Option<ClassList>,
    /// LAS/LAZ input: keep `all` returns, or only the `first` or `last` of each pulse
    /// (e.g. `--returns last`).
    #[arg(long, value_enum, value_name = "WHICH", default_value_t = Returns::All)]
    returns: Returns,
}

impl InputArgs {
    /// The point filter of `--classes` and `--returns`.
    fn filter(&self) -> Filter {
        Filter {
            classes: self.classes.clone(),
            returns: self.returns,
        }
    }

    /// The core's options for these arguments.
    fn options(&self, keep_islets: bool) -> islets::Options<'static> {
        islets::Options {
            threads: NonZeroUsize::new(self.threads),
            ..run::options_for(
                self.convex_hull,
                self.hole_seeds,
                keep_islets,
                self.fill,
                self.crossings,
            )
        }
    }
}

#[derive(Args)]
struct TriangulateArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Keep islet triangles, with their region id (0 land, k+1 inside ring k) as the
    /// .ele attribute, instead of removing them.
    #[arg(long)]
    keep_islets: bool,
    /// Output file; repeat it, each extension picks its format: .ele .node (Triangle),
    /// .obj .ply (3-D TIN), .geojson, .svg, .xml (LandXML), .tif (GeoTIFF DEM, with
    /// --cell), .glb (glTF), .html (3-D view) (e.g. `--out tin.ele --out tin.node --out tin.svg`).
    /// Beside a .ele, .node, .obj or .ply, a .prj holds the input's CRS when it has one.
    #[arg(long, value_name = "FILE")]
    out: Vec<String>,
    /// Cell size of a GeoTIFF DEM (--out dem.tif), in the input's units (e.g. `--cell 0.5`).
    #[arg(long, value_name = "SIZE", value_parser = run::parse_cell)]
    cell: Option<f64>,
    /// Output format for every --out, whatever its extension; with no --out, the mesh
    /// goes to stdout (e.g. `--to obj`).
    #[arg(long, value_enum, value_name = "FORMAT")]
    to: Option<OutFormat>,
    #[command(flatten)]
    quality: QualityArgs,
    /// Print one JSON object on stderr: counts (with `steiner` points added, `crossings`,
    /// `overlaps` merged and `z_conflicts`; with refinement `refined` and the triangles
    /// left below the criteria, `left_input_angle`, `left_budget`, `left_unsplit`), ms
    /// per phase (`read_ms`: reading the input), `threads` of the Delaunay phase,
    /// workspace bytes, smallest angle (`min_angle_deg`); for LAS input the points read
    /// and kept per class (`classes`).
    #[arg(long)]
    stats: bool,
    /// No progress bar and no notes on stderr.
    #[arg(long, short)]
    quiet: bool,
}

/// Quality refinement (Ruppert-style Delaunay refinement of the domain, as Triangle's
/// `-q`, `-a`, `-S`, `-Y`). Added points follow the input's in every output.
#[derive(Args)]
struct QualityArgs {
    /// Refine until every triangle's smallest angle is at least DEG degrees (0 <= DEG <
    /// 60; without a value 30, Triangle's -q). Angles between two input segments that
    /// meet at a smaller angle stay (counted as `left_input_angle` by --stats). Put it
    /// after the input file, or write `--quality=DEG` (e.g. `--quality`, `--quality 25`).
    #[arg(long, value_name = "DEG", num_args = 0..=1, default_missing_value = "30",
          allow_negative_numbers = true, value_parser = run::parse_min_angle)]
    quality: Option<f64>,
    /// Refine until no triangle is larger than A (a positive number, in the input's
    /// units squared), with or without --quality (e.g. `--max-area 0.5`).
    #[arg(long, value_name = "A", allow_negative_numbers = true,
          value_parser = run::parse_max_area)]
    max_area: Option<f64>,
    /// Add at most N points by refinement; when they run out refinement stops and
    /// --stats counts what is left (`left_budget`) (e.g. `--max-steiner 10000`).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    max_steiner: Option<usize>,
    /// Refine without splitting any ring, breakline or hull segment (Triangle's -Y); the
    /// triangles this leaves below the criteria are counted (`left_unsplit`).
    #[arg(long)]
    no_split_segments: bool,
    /// Where a triangle below the angle bound gets its point: `farthest` (the default: of
    /// its circumcenter or off-center and five points of its shortest edge's petal, the
    /// one farthest from the six vertices around the triangle), `off-center` (its
    /// circumcenter or off-center, as Triangle: 1.02 to 1.3 times farthest's points) or
    /// `petal` (the point of the petal making the fewest new bad triangles: 0.85 to 0.99
    /// times farthest's points, in 1.1 to 1.6 times the time) (e.g. `--placement
    /// off-center`).
    #[arg(long, value_parser = names::parser::<Placement>(), value_name = "HOW")]
    placement: Option<Placement>,
}

impl QualityArgs {
    /// The core's refinement criteria, or an error for options that need --quality or
    /// --max-area.
    fn quality(&self) -> Result<islets::Quality> {
        let on = self.quality.is_some() || self.max_area.is_some();
        if !on {
            let lonely = if self.max_steiner.is_some() {
                Some("--max-steiner")
            } else if self.no_split_segments {
                Some("--no-split-segments")
            } else if self.placement.is_some() {
                Some("--placement")
            } else {
                None
            };
            if let Some(flag) = lonely {
                return Err(CliError::new(format!(
                    "{flag} limits quality refinement: give --quality [DEG] or --max-area A too"
                )));
            }
            return Ok(islets::Quality::OFF);
        }
        // `--quality 0` sets no angle bound, `--max-area inf` no area limit.
        Ok(islets::Quality {
            min_angle: self.quality.filter(|&deg| deg > 0.0),
            max_area: self.max_area.filter(|a| a.is_finite()),
            max_steiner: self.max_steiner,
            split_segments: !self.no_split_segments,
            placement: self.placement.unwrap_or_default(),
        })
    }
}

#[derive(Args)]
struct InterpolateArgs {
    /// The TIN: a Triangle .ele (its .node beside it), or any input to triangulate.
    #[command(flatten)]
    input: InputArgs,
    /// Points to interpolate at: .csv (x,y columns, header optional) or .xyz.
    #[arg(long, value_name = "FILE")]
    at: String,
    /// Output CSV (default: stdout).
    #[arg(long, value_name = "FILE")]
    out: Option<String>,
    /// No notes on stderr.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Args)]
struct ContoursArgs {
    /// Contour interval: lines at base + k * DZ (e.g. `--interval 10`).
    #[arg(long, value_name = "DZ")]
    interval: f64,
    /// Height of one contour line (default 0).
    #[arg(
        long,
        value_name = "Z0",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    base: f64,
    /// The TIN: a Triangle .ele (its .node beside it), or any input to triangulate.
    #[command(flatten)]
    input: InputArgs,
    /// Output GeoJSON (default: stdout).
    #[arg(long, value_name = "FILE")]
    out: Option<String>,
    /// No progress bar and no notes on stderr.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Args)]
struct InfoArgs {
    #[command(flatten)]
    input: InputArgs,
}

#[derive(Args)]
struct DemoArgs {
    /// Where to write demo.svg, demo.obj and demo.html (default: the current directory).
    #[arg(long, value_name = "DIR", default_value = ".")]
    dir: PathBuf,
    /// No progress bar and no summary.
    #[arg(long, short)]
    quiet: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Triangulate(a) => triangulate(a),
        Command::Interpolate(a) => interpolate(a),
        Command::Contours(a) => contours(a),
        Command::Info(a) => info(a),
        Command::Demo(a) => demo(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn bar(quiet: bool) -> Watch {
    Watch::new(!quiet && std::io::stderr().is_terminal())
}

/// Reads the input (and `--rings`), and the milliseconds it took.
fn read_timed(a: &InputArgs) -> Result<(Terrain, f64)> {
    let reading = std::time::Instant::now();
    let t = read_input(a)?;
    Ok((t, reading.elapsed().as_secs_f64() * 1e3))
}

/// Reads the input (and `--rings`).
fn read_input(a: &InputArgs) -> Result<Terrain> {
    let mut t = formats::read_with(&a.input, a.from, &a.filter())?;
    if let Some(r) = &a.rings {
        let rings = formats::read(r, None)?;
        if let (Some(mine), Some(theirs)) = (&t.crs, &rings.crs) {
            if !mine.same(theirs) {
                return Err(CliError::new(format!(
                    "{} is in {mine} but {r} is in {theirs}; give both in one CRS",
                    t.name
                )));
            }
        }
        t.merge(&rings);
    }
    Ok(t)
}

/// A TIN from an .ele (with its .node) or by triangulating the input (islets kept when
/// `keep`, so that interpolation can tell them).
fn read_tin(a: &InputArgs, keep: bool, quiet: bool) -> Result<(Terrain, Tin)> {
    if a.input.to_ascii_lowercase().ends_with(".ele") {
        let node = Path::new(&a.input).with_extension("node");
        let node = node.to_string_lossy().into_owned();
        let t = poly::read_node(&node, &formats::read_text(&node)?)?;
        let tris = poly::read_ele(&a.input, &formats::read_text(&a.input)?, &t)?;
        let tin = Tin {
            triangles: tris,
            ..Tin::default()
        };
        return Ok((t, tin));
    }
    let t = read_input(a)?;
    let options = a.options(keep);
    let tin = run::triangulate(&t, &options, &bar(quiet))?;
    Ok((t, tin))
}

/// Writes the mesh in `format` to `path` (stdout when `None`), streaming; and a `.prj`
/// beside an output that cannot hold the CRS itself.
fn write_mesh(
    path: Option<&str>,
    format: OutFormat,
    t: &Terrain,
    tin: &Tin,
    settings: &write::Settings,
) -> Result<()> {
    match path {
        Some(p) => {
            write::to_file(Path::new(p), format, t, tin, settings).map_err(|e| CliError::io(p, &e))
        }
        None => {
            let failed = |e: std::io::Error| CliError::io("stdout", &e);
            let mut w = std::io::BufWriter::new(std::io::stdout().lock());
            write::write(&mut w, format, t, tin, settings).map_err(failed)?;
            w.flush().map_err(failed)
        }
    }
}

fn write_file(path: Option<&str>, bytes: &[u8]) -> Result<()> {
    match path {
        Some(p) => std::fs::write(p, bytes).map_err(|e| CliError::io(p, &e)),
        None => std::io::stdout()
            .write_all(bytes)
            .map_err(|e| CliError::io("stdout", &e)),
    }
}

fn triangulate(a: TriangulateArgs) -> Result<()> {
    let mut targets: Vec<(Option<&str>, OutFormat)> = Vec::new();
    for path in &a.out {
        let format = match a.to {
            Some(f) => f,
            None => OutFormat::from_path(path).ok_or_else(|| {
                CliError::new(format!(
                    "{path}: unknown output format; use {}, or --to",
                    OutFormat::EXTENSIONS
                ))
            })?,
        };
        targets.push((Some(path.as_str()), format));
    }
    if a.out.is_empty() {
        if let Some(f) = a.to {
            targets.push((None, f));
        }
    }
    let rasters = targets.iter().any(|(_, f)| *f == OutFormat::Geotiff);
    if rasters && a.cell.is_none() {
        return Err(CliError::new(
            "a GeoTIFF DEM needs its cell size: give --cell SIZE (e.g. `--cell 1`)",
        ));
    }
    if !rasters && a.cell.is_some() {
        return Err(CliError::new(
            "--cell sets the cell size of a GeoTIFF DEM: give --out FILE.tif too",
        ));
    }
    let quality = a.quality.quality()?;
    let (t, read_ms) = read_timed(&a.input)?;
    let options = islets::Options {
        quality,
        ..a.input.options(a.keep_islets)
    };
    let mut tin = run::triangulate(&t, &options, &bar(a.quiet))?;
    tin.timings.read_ms = read_ms;
    let settings = write::Settings {
        cell: a.cell,
        ..write::Settings::of(&options)
    };
    for (path, format) in targets {
        write_mesh(path, format, &t, &tin, &settings)?;
    }
    if a.stats {
        eprintln!("{}", run::stats_json(&t, &options, &tin));
    } else if !a.quiet && a.out.is_empty() && a.to.is_none() {
        let s = &tin.summary;
        eprintln!(
            "{}: {} points, {} triangles ({} islet triangles {}); give --out FILE to write them",
            t.name,
            s.points,
            s.triangles,
            s.islet_triangles,
            if options.keep_islets {
                "kept"
            } else {
                "removed"
            }
        );
    }
    Ok(())
}

fn interpolate(a: InterpolateArgs) -> Result<()> {
    let (t, tin) = read_tin(&a.input, true, a.quiet)?;
    if !t.has_z {
        return Err(CliError::file(
            &t.name,
            "the TIN has no z values to interpolate",
        ));
    }
    let z = write::filled_z(&t, &tin);
    let csv = a.at.to_ascii_lowercase().ends_with(".csv");
    let rows = xyz::read_rows(&a.at, &formats::read_text(&a.at)?, csv)?;
    let queries: Vec<[f64; 2]> = rows.iter().map(|r| r.xy).collect();
    let samples = tools::interpolate(&tin.points(&t), &z, &tin, &queries);
    let mut out = String::from("x,y,z,status\n");
    let (mut outside, mut islet) = (0, 0);
    for (q, s) in queries.iter().zip(&samples) {
        match s {
            Sample::Z(v) => out.push_str(&format!("{},{},{v},ok\n", q[0], q[1])),
            Sample::Islet => {
                islet += 1;
                out.push_str(&format!("{},{},,islet\n", q[0], q[1]));
            }
            Sample::Outside => {
                outside += 1;
                out.push_str(&format!("{},{},,outside\n", q[0], q[1]));
            }
        }
    }
    write_file(a.out.as_deref(), out.as_bytes())?;
    if !a.quiet && outside + islet > 0 {
        eprintln!(
            "note: {} of {} points have no z: {outside} outside the domain, {islet} inside an islet",
            outside + islet,
            queries.len()
        );
    }
    Ok(())
}

fn contours(a: ContoursArgs) -> Result<()> {
    let (t, tin) = read_tin(&a.input, false, a.quiet)?;
    if !t.has_z {
        return Err(CliError::file(
            &t.name,
            "the TIN has no z values to contour",
        ));
    }
    let z = write::filled_z(&t, &tin);
    let lines = tools::contours(&tin.points(&t), &z, &tin.triangles, a.interval, a.base)
        .map_err(CliError::new)?;
    write_file(a.out.as_deref(), tools::contours_geojson(&lines).as_bytes())?;
    if !a.quiet {
        eprintln!("{}: {} contour lines", t.name, lines.len());
    }
    Ok(())
}

fn info(a: InfoArgs) -> Result<()> {
    let (t, read_ms) = read_timed(&a.input)?;
    let mut text = run::info_json(&t, read_ms).to_string();
    text.push('\n');
    write_file(None, text.as_bytes())
}

fn demo(a: DemoArgs) -> Result<()> {
    let name = "africa_l.poly (bundled)";
    let t = poly::read_poly(name, DEMO, &mut || {
        Err(CliError::new("the demo lists its vertices"))
    })?;
    let options = run::options(false, false, false);
    let tin = run::triangulate(&t, &options, &bar(a.quiet))?;
    std::fs::create_dir_all(&a.dir).map_err(|e| CliError::io(&a.dir.to_string_lossy(), &e))?;
    let settings = write::Settings::of(&options);
    for (file, format) in DEMO_OUTPUTS {
        let path = a.dir.join(file);
        write_mesh(Some(&path.to_string_lossy()), *format, &t, &tin, &settings)?;
    }
    if !a.quiet {
        let s = &tin.summary;
        eprintln!(
            "Africa (GSHHG, low resolution): {} points, {} rings, {} triangles in lakes removed, {} triangles \
             in {:.1} ms\nwrote {}, {} and {}",
            s.points,
            s.rings,
            s.islet_triangles,
            s.triangles,
            tin.timings.total_ms,
            a.dir.join("demo.svg").display(),
            a.dir.join("demo.obj").display(),
            a.dir.join("demo.html").display()
        );
    }
    Ok(())
}

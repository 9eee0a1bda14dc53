//! `islets`: constrained Delaunay triangulation of terrain with islets, at the shell.

use std::io::{IsTerminal, Write};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use islets_cli::formats::{self, InFormat};
use islets_cli::run::{self, Watch};
use islets_cli::write::OutFormat;
use islets_cli::{CliError, Result};

#[derive(Parser)]
#[command(
    name = "islets",
    version,
    about = "Constrained Delaunay triangulation of terrain with islets (lakes, islands in lakes, ...)",
    after_help = "Examples:\n  islets demo\n  islets triangulate lake.poly --out lake.ele\n  \
                  islets triangulate survey.xyz --rings lakes.geojson --out tin.obj --out tin.svg --stats"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Triangulate points, rings and breaklines; write the mesh.
    #[command(
        after_help = "Examples:\n  islets triangulate lake.poly --out lake.ele\n  \
        islets triangulate lake.poly --keep-islets --out lake.ele --out lake.node --stats\n  \
        islets triangulate points.xyz --rings lakes.geojson --out tin.obj --out tin.svg"
    )]
    Triangulate(TriangulateArgs),
}

#[derive(Args)]
struct InputArgs {
    /// Input file: .poly, .node, .geojson/.json, .wkt, .xyz/.txt, .csv
    /// (e.g. `lake.poly`).
    input: String,
    /// Input format, when the extension does not tell (e.g. `--from geojson`).
    #[arg(long, value_enum, value_name = "FORMAT")]
    from: Option<InFormat>,
    /// Domain: the convex hull is the boundary and every outermost ring is an islet
    /// (e.g. lakes given without a shore).
    #[arg(long, conflicts_with = "hole_seeds")]
    convex_hull: bool,
    /// Domain: Triangle-style; every ring and breakline is a plain constraint and the
    /// triangles reachable from each hole seed of the .poly (and from the hull) go.
    #[arg(long)]
    hole_seeds: bool,
    /// Keep islet triangles, with their region id (0 land, k+1 inside ring k) as the
    /// .ele attribute, instead of removing them.
    #[arg(long)]
    keep_islets: bool,
}

#[derive(Args)]
struct TriangulateArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Output file; may be repeated, each extension picks its format:
    /// .ele, .node (e.g. `--out tin.ele --out tin.node`).
    #[arg(long, value_name = "FILE")]
    out: Vec<String>,
    /// Output format for every --out, whatever its extension; `--to ele` with no --out
    /// writes to stdout.
    #[arg(long, value_enum, value_name = "FORMAT")]
    to: Option<OutFormat>,
    /// Print one JSON object of counts, timings (ms per phase), workspace bytes and the
    /// smallest angle on stderr.
    #[arg(long)]
    stats: bool,
    /// No progress bar and no notes on stderr.
    #[arg(long, short)]
    quiet: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn dispatch(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Triangulate(a) => triangulate(a),
    }
}

fn triangulate(a: TriangulateArgs) -> Result<()> {
    let t = formats::read(&a.input.input, a.input.from)?;
    let options = run::options(a.input.convex_hull, a.input.hole_seeds, a.input.keep_islets);
    let mut watch = Watch::new(!a.quiet && std::io::stderr().is_terminal());
    let tin = run::triangulate(&t, &options, &mut watch)?;
    let mut targets: Vec<(Option<&str>, OutFormat)> = Vec::new();
    for path in &a.out {
        let format = match a.to {
            Some(f) => f,
            None => OutFormat::from_path(path).ok_or_else(|| {
                CliError::new(format!(
                    "{path}: unknown output format; use an extension .ele, .node, or --to"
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
    for (path, format) in targets {
        let mut buf: Vec<u8> = Vec::new();
        islets_cli::write::write(&mut buf, format, &t, &tin, &options).map_err(CliError::new)?;
        match path {
            Some(p) => std::fs::write(p, &buf).map_err(|e| CliError::io(p, &e))?,
            None => std::io::stdout()
                .write_all(&buf)
                .map_err(|e| CliError::io("stdout", &e))?,
        }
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

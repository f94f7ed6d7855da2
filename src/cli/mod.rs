//! The command line: `verify` (the default), `read`, `fix`, `init`, `check`, `eval`,
//! `normals`, `chart`, `gubser`, `surface` (docs/commands.md). Exit codes: 0 success (a report with failing
//! equations is still a success), 1 the errata gate found an unlisted failure or a stale
//! entry (or `surface` found the normals inconsistent), 2 bad input.

mod eval;
mod fix;
mod gubser;
pub mod init;
mod normals;
mod progress;
mod read;
mod surface;
mod verify;
mod watch;

use crate::error::PointError;
use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(name = "derivcheck", version, about = "Checks the SPH freeze-out normal derivation numerically")]
pub struct Cli {
    /// The run's manifest: the documents checked when none is given, their notation, the
    /// records (default: derivcheck.toml, else derivations/derivcheck.toml, in the current
    /// folder, when there).
    #[arg(long, global = true)]
    pub manifest: Option<PathBuf>,
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// The six fields' values and gradients at a point, by each method.
    Eval {
        #[arg(long)]
        scene: PathBuf,
        /// TAU,X,Y
        #[arg(long, allow_hyphen_values = true)]
        at: String,
        #[arg(long)]
        json: bool,
    },
    /// T, its gradient and the covariant unit normal at every particle position at τ0.
    Normals {
        #[arg(long)]
        scene: PathBuf,
        #[arg(long, value_enum, default_value = "dual")]
        method: crate::diff::Method,
        #[arg(long)]
        json: bool,
        /// Print the time of each phase (read, compute, write) on stderr.
        #[arg(long)]
        timings: bool,
    },
    /// SPH particles sampled from Gubser flow against the exact solution: T, its gradient
    /// (analytic, dual, fd) and the normal, as the spacing and h/spacing change.
    Gubser {
        /// Lattice spacings, comma separated.
        #[arg(long, default_value = "0.1,0.05,0.025")]
        spacing: String,
        /// Ratios h/spacing, comma separated.
        #[arg(long, default_value = "1.3,2.0")]
        h_ratio: String,
        /// Times the particles are sampled at (the flow's units, 1/q), comma separated.
        #[arg(long, default_value = "0.6,1,2,5,10")]
        tau0: String,
        /// Gubser's q (1/length).
        #[arg(long, default_value_t = 1.0)]
        q: f64,
        #[arg(long)]
        json: bool,
        /// Also draw the three SVG charts into this folder (the docs' are in benches/charts).
        #[arg(long)]
        chart: Option<PathBuf>,
    },
    /// Audit a freeze-out surface's normals from its geometry alone (CCAKE, or columns).
    Surface {
        file: Option<PathBuf>,
        /// ccake-24, ccake-40, vusphydro-ideal, vusphydro-bulk, vusphydro-shear-bulk or
        /// columns (default: detected from the file).
        #[arg(long)]
        format: Option<String>,
        #[arg(long)]
        json: bool,
        /// Write the exact isotherm T = 1 of Gubser flow (5,000 elements) to this file first.
        #[arg(long)]
        write_gubser: Option<PathBuf>,
        /// Draw the surface coloured by angle and the readings' histograms into this SVG.
        #[arg(long)]
        svg: Option<PathBuf>,
    },
    /// SVG charts: accuracy against cost, the fd V curve, the stability regimes (into
    /// ./charts, or the folder named; the docs' own are in benches/charts).
    Chart {
        #[arg(long, default_value = "charts")]
        out: PathBuf,
    },
    /// The report over built-in random scenes (the default command).
    Verify(VerifyArgs),
    /// Verify again on every save of the documents (or the notation), printing the summary and
    /// what changed since the last run; an equation whose reading is unchanged keeps its result.
    Watch(WatchArgs),
    /// How each equation of a document is read: its tree in canonical form, each symbol's
    /// binding, the rules used, and every error with its line and column.
    Read {
        /// A Markdown or LaTeX file (default: the manifest's documents).
        file: Option<PathBuf>,
        /// The notation file (default: the base notation, built in; for a document the manifest lists, the manifest's).
        #[arg(long)]
        notation: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// Writes the document with each correction that holds on fresh scenes applied, prints
    /// the diff of the source, and verifies the copy again.
    Fix(FixArgs),
    /// Makes a paper's folder ready: writes derivcheck.toml (the documents found there), an
    /// overlay notation skeleton and an empty errata list; never overwrites a file.
    Init {
        /// The paper's folder (default: the current one).
        #[arg(default_value = ".")]
        dir: PathBuf,
        /// The premise of the equations no premise line states.
        #[arg(long, default_value = "general")]
        premise: String,
    },
    /// The same verdicts on one scene, at given points (default: the particles at τ0).
    Check {
        #[arg(long)]
        scene: PathBuf,
        /// The document to check (default: the manifest's documents).
        #[arg(long)]
        equations: Option<PathBuf>,
        #[arg(long)]
        notation: Option<PathBuf>,
        /// TAU,X,Y (repeatable)
        #[arg(long, allow_hyphen_values = true)]
        at: Vec<String>,
        #[arg(long)]
        json: bool,
    },
}

#[derive(clap::Args, Debug, Default)]
pub struct VerifyArgs {
    /// Markdown or LaTeX documents (default: the manifest's).
    pub files: Vec<PathBuf>,
    /// The notation file (default: the base notation, built in; for a document the manifest lists, the manifest's).
    #[arg(long)]
    pub notation: Option<PathBuf>,
    /// Random scenes per case (ideal and bulk each).
    #[arg(long, default_value_t = crate::check::verify::DEFAULT_SCENES)]
    pub scenes: usize,
    #[arg(long, default_value_t = crate::check::verify::DEFAULT_SEED)]
    pub seed: u64,
    #[arg(long)]
    pub json: bool,
    /// Print each failure's shrunk scene (TOML) in the text report; the records always hold it.
    #[arg(long)]
    pub show_scenes: bool,
    /// How the report is printed: text, json, github (GitHub Actions annotations at each
    /// failing row's line), junit (a JUnit XML report), html (one page, each equation rendered).
    #[arg(long, value_enum, default_value = "text")]
    pub format: Format,
    /// Errata file (TOML: errata = ["307", ...]): exit 1 on an unlisted failure or a stale entry.
    /// Bare `--gate`: the errata list the manifest names.
    #[arg(long, num_args = 0..=1)]
    pub gate: Option<Option<PathBuf>>,
    /// Write the records of this run (as the manifest groups them, or one per document) into
    /// the manifest's folder, or `--out DIR`.
    #[arg(long)]
    pub write_derivations: bool,
    /// Where `--write-derivations` writes (a folder), or the file `--format html` writes.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The manifest (set from the global option).
    #[arg(skip)]
    pub manifest: Option<PathBuf>,
}

#[derive(clap::Args, Debug, Clone)]
pub struct WatchArgs {
    /// Markdown or LaTeX documents (default: the manifest's).
    pub files: Vec<PathBuf>,
    /// The notation file (default: the base notation, built in; for a document the manifest lists, the manifest's).
    #[arg(long)]
    pub notation: Option<PathBuf>,
    /// Random scenes per case (ideal and bulk each).
    #[arg(long, default_value_t = crate::check::verify::DEFAULT_SCENES)]
    pub scenes: usize,
    #[arg(long, default_value_t = crate::check::verify::DEFAULT_SEED)]
    pub seed: u64,
    /// Stop after this many reports (the first, then one per save): for scripts and tests.
    #[arg(long)]
    pub runs: Option<usize>,
}

/// The manifest a run reads: the one named, or the default path when it exists (None when
/// there is none: a run on named files needs none).
pub fn manifest(named: Option<&std::path::Path>) -> Result<Option<crate::read::manifest::Manifest>, Failure> {
    use crate::read::manifest::{DEFAULT_PATHS, Manifest};
    match named {
        Some(p) => Ok(Some(Manifest::load(p)?)),
        None => match DEFAULT_PATHS.iter().map(std::path::Path::new).find(|p| p.is_file()) {
            Some(p) => Ok(Some(Manifest::load(p)?)),
            None => Ok(None),
        },
    }
}

/// The forms `verify` prints its report in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    #[default]
    Text,
    Json,
    Github,
    Junit,
    /// One self-contained HTML page: each equation rendered as MathML (to stdout, or `--out FILE`).
    Html,
}

#[derive(clap::Args, Debug)]
pub struct FixArgs {
    /// A Markdown or LaTeX document (read through the base notation unless --notation names one).
    pub file: PathBuf,
    /// Where the corrected copy goes (default: FILE.fixed.tex or .md beside FILE).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Only these equations (numbers or labels, comma separated).
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// Correct FILE itself (and the files it includes).
    #[arg(long)]
    pub in_place: bool,
    /// The notation file (default: the base notation, built in; for a document the manifest lists, the manifest's).
    #[arg(long)]
    pub notation: Option<PathBuf>,
    /// Random scenes per case (ideal and bulk each), as for verify.
    #[arg(long, default_value_t = crate::check::verify::DEFAULT_SCENES)]
    pub scenes: usize,
    #[arg(long, default_value_t = crate::check::verify::DEFAULT_SEED)]
    pub seed: u64,
}

/// Parses `TAU,X,Y` (three finite numbers, TAU > 0).
pub fn parse_point(s: &str) -> Result<[f64; 3], PointError> {
    let err = || PointError { input: s.to_string() };
    let parts: Vec<f64> = s.split(',').map(|p| p.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| err())?;
    match parts[..] {
        [t, x, y] if t.is_finite() && x.is_finite() && y.is_finite() && t > 0.0 => Ok([t, x, y]),
        _ => Err(err()),
    }
}

/// A failure the CLI reports: the message, and the exit code.
pub struct Failure {
    pub message: String,
    pub code: i32,
}

impl<E: std::error::Error> From<E> for Failure {
    fn from(e: E) -> Self {
        Failure { message: e.to_string(), code: 2 }
    }
}

/// Runs the CLI on `args`; returns the exit code.
pub fn run<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    let result = match cli.command {
        Some(Command::Eval { scene, at, json }) => eval::run(&scene, &at, json, cli.manifest.as_deref()),
        Some(Command::Verify(args)) => verify::run(&VerifyArgs { manifest: cli.manifest.clone(), ..args }),
        Some(Command::Fix(args)) => fix::run(&args, cli.manifest.as_deref()),
        Some(Command::Watch(args)) => watch::run(&args, cli.manifest.as_deref()),
        Some(Command::Init { dir, premise }) => init::run(&dir, &premise),
        Some(Command::Normals { scene, method, json, timings }) => normals::run(&scene, method, json, timings),
        Some(Command::Check { scene, equations, notation, at, json }) => {
            verify::check(&scene, equations.as_deref(), notation.as_deref(), &at, json, cli.manifest.as_deref())
        }
        Some(Command::Read { file, notation, json }) => {
            read::run(file.as_deref(), notation.as_deref(), json, cli.manifest.as_deref())
        }
        Some(Command::Gubser { spacing, h_ratio, tau0, q, json, chart }) => gubser::main(&gubser::Args {
            spacing: &spacing,
            h_ratio: &h_ratio,
            tau0: &tau0,
            q,
            as_json: json,
            chart: chart.as_deref(),
            manifest: cli.manifest.as_deref(),
        }),
        Some(Command::Surface { file, format, json, write_gubser, svg }) => {
            surface::run(file.as_deref(), format.as_deref(), json, write_gubser.as_deref(), svg.as_deref())
        }
        Some(Command::Chart { out }) => match crate::study::chart::write_all(&out) {
            Ok((files, table)) => {
                files.iter().for_each(|f| println!("{}", f.display()));
                eprint!("{table}");
                Ok(())
            }
            Err(e) => Err(Failure { message: format!("{}: {e}", out.display()), code: 2 }),
        },
        None => verify::run(&VerifyArgs {
            scenes: crate::check::verify::DEFAULT_SCENES,
            seed: crate::check::verify::DEFAULT_SEED,
            manifest: cli.manifest.clone(),
            ..VerifyArgs::default()
        }),
    };
    match result {
        Ok(()) => 0,
        Err(f) => {
            eprintln!("derivcheck: error: {}", f.message);
            f.code
        }
    }
}

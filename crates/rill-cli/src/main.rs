//! `rill`: run scenes headless, write time series, benchmark.

mod bench;
mod bodies_csv;
mod run;
mod snapshots;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "rill",
    version,
    about = "rill: real-time 2D SPH liquid simulation, headless"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene and write a CSV time series (one row per frame).
    Run(run::RunArgs),
    /// Check a scene file and print what it would simulate.
    Check {
        /// Scene file (JSON).
        scene: std::path::PathBuf,
    },
    /// Benchmark the dam-break scene at several resolutions, solvers and
    /// thread counts; print a table and write CSV.
    Bench(bench::BenchArgs),
    /// Print the JSON Schema of scene files (what `scene.schema.json`
    /// holds), for editors and other tools.
    Schema,
}

/// Exit code for a refused scene or option value.
pub const EXIT_BAD_INPUT: u8 = 2;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let r = match cli.command {
        Command::Run(a) => run::run(a),
        Command::Check { scene } => run::check(&scene),
        Command::Bench(a) => bench::bench(a),
        Command::Schema => schema(),
    };
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.message);
            ExitCode::from(e.code)
        }
    }
}

fn schema() -> Result<(), CliError> {
    let s = rill_scene::schema::scene_schema().map_err(|message| CliError { code: 1, message })?;
    println!(
        "{}",
        serde_json::to_string_pretty(&s).expect("a JSON value serialises")
    );
    Ok(())
}

/// An error for the user, with its exit code.
pub struct CliError {
    pub code: u8,
    pub message: String,
}

impl CliError {
    pub fn bad_input(message: impl Into<String>) -> Self {
        CliError {
            code: EXIT_BAD_INPUT,
            message: message.into(),
        }
    }
    pub fn io(message: impl Into<String>) -> Self {
        CliError {
            code: 1,
            message: message.into(),
        }
    }
}

/// Reads and validates a scene file.
pub fn load_scene(path: &std::path::Path) -> Result<rill::SceneDef, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::io(format!("cannot read {}: {e}", path.display())))?;
    rill_scene::from_json(&text)
        .map_err(|e| CliError::bad_input(format!("{}: {}: {}", path.display(), e.field, e.message)))
}

/// Most worker threads `--threads` takes: more than any machine this runs
/// on has cores; `--threads 20000` was accepted and stalled starting them.
pub const MAX_THREADS: usize = 256;

/// Refuses a thread count over [`MAX_THREADS`] (callers check before they
/// write anything).
pub fn check_threads(threads: usize) -> Result<(), CliError> {
    if threads > MAX_THREADS {
        return Err(CliError::bad_input(format!(
            "--threads: {threads} is out of range [0, {MAX_THREADS}] (0: one per core)"
        )));
    }
    Ok(())
}

/// Runs `f` on a pool of `threads` threads (0 = all cores, at most
/// [`MAX_THREADS`]).
pub fn with_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> Result<T, CliError> {
    check_threads(threads)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::io(format!("cannot start {threads} threads: {e}")))?;
    Ok(pool.install(f))
}

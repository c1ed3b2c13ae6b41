//! `rill bench`: the dam-break benchmark of LiquidFun's testbed.
//!
//! Closed box x ∈ [−2, 2] m, y ∈ [0, 4] m, a water block 1.6 m × 2.0 m
//! against the left wall, g = 9.81 m/s². Each variant (solver × particle
//! count × threads) runs the same simulated time; we report medians over
//! frames, since the machines are shared and noisy. Timing uses the wall
//! clock here, in the runner; the engine has none.

use crate::run::parse_solver;
use crate::{load_scene, with_threads, CliError};
use clap::Args;
use rill::pipeline::Stage;
use rill::{measure, World};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct BenchArgs {
    /// Base scene; its block is re-sampled for each particle count.
    #[arg(long, default_value = "scenes/bench-dam-break.json")]
    pub scene: PathBuf,
    /// Target particle counts, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "10000,50000")]
    pub particles: Vec<u32>,
    /// Solvers, comma-separated (dfsph, wcsph, pbf).
    #[arg(long, value_delimiter = ',', default_value = "dfsph,wcsph")]
    pub solvers: Vec<String>,
    /// Thread counts, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub threads: Vec<usize>,
    /// Simulated seconds per variant.
    #[arg(long, default_value_t = 2.0)]
    pub seconds: f64,
    /// Simulated seconds per WCSPH variant (its substeps are ~20× shorter).
    #[arg(long)]
    pub wcsph_seconds: Option<f64>,
    /// Floating boxes added to the scene, comma-separated counts (each
    /// variant runs with each): see [`crate::bodies_csv::bench_boxes`].
    #[arg(long, value_delimiter = ',', default_value = "0")]
    pub bodies: Vec<usize>,
    /// CSV output.
    #[arg(long, default_value = "bench/dam-break.csv")]
    pub out: PathBuf,
}

struct Row {
    bodies: usize,
    solver: String,
    threads: usize,
    particles: usize,
    sim_seconds: f64,
    ms_median: f64,
    substeps: f64,
    density_iterations: f64,
    divergence_iterations: f64,
    mean_err: f64,
    max_err: f64,
    compression: f64,
    pairs_per_s: f64,
    bytes_per_particle: f64,
    guard: u64,
    /// Mean ms per frame in each stage of the substep.
    stage_ms: [f64; rill::pipeline::STAGES],
    /// ns per neighbour-list entry visited (padding included) in the list
    /// build and in the pressure passes (WCSPH's pressure, DFSPH's solves).
    ns_per_visit_lists: f64,
    ns_per_visit_pressure: f64,
}

/// Seconds since the first call: the stage profile's clock.
fn clock() -> f64 {
    static START: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64()
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

pub fn bench(a: BenchArgs) -> Result<(), CliError> {
    for &t in &a.threads {
        crate::check_threads(t)?;
    }
    let base = load_scene(&a.scene)?;
    if base.blocks.len() != 1 {
        return Err(CliError::bad_input(format!(
            "{}: the benchmark scene needs exactly one block",
            a.scene.display()
        )));
    }
    if !(a.seconds > 0.0 && a.seconds <= 600.0) {
        return Err(CliError::bad_input(format!(
            "--seconds: {} is not in (0, 600]",
            a.seconds
        )));
    }
    let solvers = a
        .solvers
        .iter()
        .map(|s| parse_solver(s))
        .collect::<Result<Vec<_>, _>>()?;
    let b = &base.blocks[0];
    let area = ((b.max[0] - b.min[0]) * (b.max[1] - b.min[1])) as f64;
    let mut rows = Vec::new();
    for &n in &a.particles {
        if n < 100 {
            return Err(CliError::bad_input(format!(
                "--particles: {n} is below 100"
            )));
        }
        for &solver in &solvers {
            for (&threads, &bodies) in a
                .threads
                .iter()
                .flat_map(|t| a.bodies.iter().map(move |b| (t, b)))
            {
                let mut def = base.clone();
                def.fluid.spacing = (area / n as f64).sqrt() as f32;
                def.solver.method = solver;
                def.bodies = crate::bodies_csv::bench_boxes(&def, bodies)?;
                let seconds = match solver {
                    rill::SolverMethod::Wcsph => a.wcsph_seconds.unwrap_or(a.seconds),
                    rill::SolverMethod::Dfsph | rill::SolverMethod::Pbf => a.seconds,
                };
                let row = with_threads(threads, || run_variant(&def, threads, seconds))??;
                print_row(&row);
                rows.push(row);
            }
        }
    }
    write_csv(&a.out, &rows)?;
    println!("wrote {}", a.out.display());
    Ok(())
}

fn run_variant(def: &rill::SceneDef, threads: usize, seconds: f64) -> Result<Row, CliError> {
    let mut w = World::new(def).map_err(|e| CliError::bad_input(e.to_string()))?;
    w.set_clock(Some(clock));
    let mut profile = rill::pipeline::Profile::default();
    let (mut visits_lists, mut visits_pressure) = (0.0f64, 0.0f64);
    let radius = 2.5 * def.fluid.spacing;
    let nb_start = measure::median_neighbour_count(&w, radius);
    let frames = (seconds / def.frame_dt as f64).round().max(1.0) as usize;
    let (mut ms, mut sub, mut dit, mut vit) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut err_sum, mut err_max, mut pairs, mut total_s, mut guard) =
        (0.0, 0.0f64, 0.0f64, 0.0f64, 0u64);
    for _ in 0..frames {
        let t0 = Instant::now();
        let s = w.step_frame();
        let dt = t0.elapsed().as_secs_f64();
        total_s += dt;
        ms.push(dt * 1e3);
        sub.push(s.substeps as f64);
        dit.push(s.density_iterations as f64);
        vit.push(s.divergence_iterations as f64);
        guard += s.guard_corrections as u64;
        let nb = w.neighbourhood();
        pairs += (nb.fluid.pairs() + nb.boundary.pairs()) as f64 * s.substeps as f64;
        // Entries each pass walks; per substep the build walks them once;
        // a DFSPH solve of k iterations makes 2k + 3 passes (a residual and
        // an application for the warm start and each iteration, and the
        // final residual), a WCSPH substep one pressure pass; a PBF one is
        // counted as two per iteration (a density pass and a correction),
        // leaving out the warm start's correction and the final density
        // pass (2k + 2 in all).
        let entries = (nb.fluid.entries() + nb.boundary.entries()) as f64;
        let pbf = def.solver.method == rill::SolverMethod::Pbf;
        profile.add(&s.profile);
        visits_lists += entries * s.substeps as f64;
        visits_pressure += entries
            * if pbf {
                (2 * s.density_iterations) as f64
            } else if s.density_iterations + s.divergence_iterations > 0 {
                (2 * (s.density_iterations + s.divergence_iterations) + 6 * s.substeps) as f64
            } else {
                s.substeps as f64
            };
        let (mean, max) = measure::density_error(&w);
        err_sum += mean as f64;
        err_max = err_max.max(max as f64);
    }
    let nb_end = measure::median_neighbour_count(&w, radius);
    Ok(Row {
        bodies: w.bodies().len(),
        solver: w.solver_name().to_string(),
        threads,
        particles: w.particle_count(),
        sim_seconds: w.time(),
        ms_median: median(&mut ms),
        substeps: median(&mut sub),
        density_iterations: median(&mut dit),
        divergence_iterations: median(&mut vit),
        mean_err: err_sum / frames as f64,
        max_err: err_max,
        compression: nb_end / nb_start,
        pairs_per_s: pairs / total_s,
        bytes_per_particle: w.memory_bytes() as f64 / w.particle_count() as f64,
        guard,
        stage_ms: profile.seconds.map(|t| t * 1e3 / frames as f64),
        ns_per_visit_lists: profile.get(Stage::Lists) * 1e9 / visits_lists,
        ns_per_visit_pressure: (profile.get(Stage::Pressure)
            + profile.get(Stage::DensitySolve)
            + profile.get(Stage::DivergenceSolve))
            * 1e9
            / visits_pressure,
    })
}

const HEADER: &str = "solver,threads,particles,sim_seconds,ms_per_frame_median,substeps_per_frame_median,\
density_iterations_per_frame_median,divergence_iterations_per_frame_median,mean_density_error,max_density_error,\
compression_neighbour_ratio,kernel_pairs_per_second,bytes_per_particle,guard_corrections,bodies,\
ns_per_visit_lists,ns_per_visit_pressure";

fn print_row(r: &Row) {
    println!(
        "{:6} {:>2} thr {:>6} particles {:>3} bodies  {:>8.2} ms/frame  {:>5.0} substeps  {:>5.0}+{:<4.0} iters  \
         density err mean {:.3}% max {:.2}%  compression {:.3}  {:.1} M pairs/s  {:.0} B/particle  guard {}",
        r.solver,
        r.threads,
        r.particles,
        r.bodies,
        r.ms_median,
        r.substeps,
        r.density_iterations,
        r.divergence_iterations,
        100.0 * r.mean_err,
        100.0 * r.max_err,
        r.compression,
        r.pairs_per_s / 1e6,
        r.bytes_per_particle,
        r.guard
    );
    let stages: Vec<String> = Stage::ALL
        .iter()
        .zip(r.stage_ms)
        .filter(|(_, ms)| *ms > 0.0)
        .map(|(s, ms)| format!("{} {ms:.2}", s.name()))
        .collect();
    println!(
        "       ms/frame by stage: {}   ns per list entry: build {:.2}, pressure passes {:.2}",
        stages.join(", "),
        r.ns_per_visit_lists,
        r.ns_per_visit_pressure
    );
}

fn write_csv(path: &PathBuf, rows: &[Row]) -> Result<(), CliError> {
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)
                .map_err(|e| CliError::io(format!("cannot create {}: {e}", dir.display())))?;
        }
    }
    let mut f = std::fs::File::create(path)
        .map_err(|e| CliError::io(format!("cannot write {}: {e}", path.display())))?;
    let mut text = String::from(HEADER);
    for s in Stage::ALL {
        text.push_str(&format!(",ms_{}", s.name()));
    }
    text.push('\n');
    for r in rows {
        text.push_str(&format!(
            "{},{},{},{:.4},{:.3},{},{},{},{:.6e},{:.6e},{:.4},{:.4e},{:.1},{},{},{:.3},{:.3}",
            r.solver,
            r.threads,
            r.particles,
            r.sim_seconds,
            r.ms_median,
            r.substeps,
            r.density_iterations,
            r.divergence_iterations,
            r.mean_err,
            r.max_err,
            r.compression,
            r.pairs_per_s,
            r.bytes_per_particle,
            r.guard,
            r.bodies,
            r.ns_per_visit_lists,
            r.ns_per_visit_pressure
        ));
        for ms in r.stage_ms {
            text.push_str(&format!(",{ms:.3}"));
        }
        text.push('\n');
    }
    f.write_all(text.as_bytes())
        .map_err(|e| CliError::io(format!("writing {}: {e}", path.display())))
}

//! `rill run` and `rill check`.

use crate::{load_scene, with_threads, CliError};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use rill::measure;
use rill::{SolverMethod, World};
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Args)]
pub struct RunArgs {
    /// Scene file (JSON), e.g. scenes/dam-break.json.
    pub scene: PathBuf,
    /// Where to write the CSV time series (one row per frame).
    #[arg(long, short, default_value = "results.csv")]
    pub out: PathBuf,
    /// Simulated seconds to run [default: the scene's `duration`].
    #[arg(long)]
    pub duration: Option<f64>,
    /// Override the scene's pressure solver: dfsph, wcsph or pbf.
    #[arg(long)]
    pub solver: Option<String>,
    /// Worker threads; 0 means one per core.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Write the particles (position, velocity, density, pressure, id) to
    /// this directory as VTK PolyData (.vtp, for ParaView) and CSV, with
    /// snapshots.pvd listing them by time; the first is t = 0.
    #[arg(long, value_name = "DIR")]
    pub snapshots: Option<PathBuf>,
    /// Simulated seconds between snapshots (whole frames, at least one)
    /// [default: 0.1].
    #[arg(
        long,
        value_name = "S",
        requires = "snapshots",
        allow_negative_numbers = true
    )]
    pub every: Option<f64>,
}

/// The CSV header: one column per measured quantity, with units.
pub const CSV_HEADER: &str =
    "time_s,substeps,density_iterations,divergence_iterations,kinetic_energy_j_per_m,\
mean_density_error,max_density_error,surge_front_m,column_height_m,particles,guard_corrections,\
fill_level_m,liquid_volume_m2,inflow_per_s,outflow_per_s,removed,probe_pressure_pa,tilt_deg,max_speed_m_per_s,\
blobs,largest_blob_area_m2,largest_blob_circularity";

pub fn parse_solver(s: &str) -> Result<SolverMethod, CliError> {
    match s {
        "dfsph" => Ok(SolverMethod::Dfsph),
        "wcsph" => Ok(SolverMethod::Wcsph),
        "pbf" => Ok(SolverMethod::Pbf),
        _ => Err(CliError::bad_input(format!(
            "--solver: unknown method `{s}`, expected `dfsph`, `wcsph` or `pbf`"
        ))),
    }
}

/// Reference geometry of the dam-break measurements: the first container's
/// left wall and floor.
pub fn wall_and_floor(def: &rill::SceneDef) -> (f32, f32) {
    let c = def.containers[0].vertices();
    let x = c.iter().map(|p| p.x).fold(f32::MAX, f32::min);
    let y = c.iter().map(|p| p.y).fold(f32::MAX, f32::min);
    (x, y)
}

/// The CSV header for `def`: [`CSV_HEADER`], then `surface_y_m_at_X` for
/// each of the scene's `gauges` (world x, m), then `probe_pa_cC_K` for
/// every probe K of every container C but the first one's first (that is
/// `probe_pressure_pa`).
pub fn csv_header(def: &rill::SceneDef) -> String {
    let gauges = def.gauges.iter().map(|x| format!(",surface_y_m_at_{x}"));
    let probes = def.containers.iter().enumerate().flat_map(|(c, cd)| {
        (0..cd.probes.len())
            .filter(move |&k| (c, k) != (0, 0))
            .map(move |k| format!(",probe_pa_c{c}_{k}"))
    });
    String::from(CSV_HEADER) + &gauges.chain(probes).collect::<String>()
}

/// One row of [`csv_header`]'s columns (empty where a gauge or probe
/// finds no liquid).
pub fn csv_row(w: &World, stats: &rill::FrameStats) -> String {
    let (wall, floor) = wall_and_floor(w.def());
    // The main body is the largest blob (linked within 2 spacings).
    let (blobs, body) = measure::blobs_and_main_body(w);
    let (mean_err, max_err) = measure::density_error(w);
    let flow = w.flow();
    let fill = measure::fill_level(w, 0, &body).unwrap_or(0.0);
    let probes: Vec<Vec<Option<rill::Real>>> = (0..w.containers().len())
        .map(|c| measure::probe_pressures(w, c))
        .collect();
    let probe = probes
        .first()
        .and_then(|p| p.first())
        .copied()
        .flatten()
        .map_or(String::new(), |p| format!("{p:.3}"));
    let mut row = format!(
        "{:.6},{},{},{},{:.6e},{:.6e},{:.6e},{:.6},{:.6},{},{},{:.6},{:.6e},{:.3},{:.3},{},{},{:.3},{:.6e},{},{:.6e},{:.4}",
        w.time(),
        stats.substeps,
        stats.density_iterations,
        stats.divergence_iterations,
        measure::kinetic_energy(w),
        mean_err,
        max_err,
        measure::surge_front(w, &body) - wall,
        measure::column_height(w, &body, wall, floor),
        w.particle_count(),
        stats.guard_corrections,
        fill,
        measure::liquid_volume(w, 0),
        flow.inflow,
        flow.outflow,
        flow.removed,
        probe,
        w.containers()[0].pose.angle.to_degrees(),
        measure::max_speed(w),
        blobs.count,
        blobs.largest_area,
        blobs.largest_circularity
    );
    let empty_or = |v: Option<String>| v.map_or(",".to_string(), |v| format!(",{v}"));
    for &x in &w.def().gauges {
        row += &empty_or(measure::surface_height(w, &body, x).map(|y| format!("{y:.6}")));
    }
    for (c, ps) in probes.iter().enumerate() {
        for (k, p) in ps.iter().enumerate() {
            if (c, k) != (0, 0) {
                row += &empty_or(p.map(|p| format!("{p:.3}")));
            }
        }
    }
    row
}

pub fn run(a: RunArgs) -> Result<(), CliError> {
    crate::check_threads(a.threads)?;
    let mut def = load_scene(&a.scene)?;
    if let Some(s) = &a.solver {
        def.solver.method = parse_solver(s)?;
    }
    let duration = a.duration.unwrap_or(def.duration as f64);
    if !duration.is_finite() || duration <= 0.0 || duration > 3600.0 {
        return Err(CliError::bad_input(format!(
            "--duration: {duration} s is not in (0, 3600] s"
        )));
    }
    let mut world =
        World::new(&def).map_err(|e| CliError::bad_input(format!("{}: {e}", a.scene.display())))?;
    let frames = (duration / def.frame_dt as f64).round().max(1.0) as u64;
    let mut snapshots = match &a.snapshots {
        Some(dir) => Some(crate::snapshots::Snapshots::new(
            dir,
            a.every.unwrap_or(0.1),
            def.frame_dt as f64,
            frames,
        )?),
        None => None,
    };
    if let Some(s) = &mut snapshots {
        s.write(&world)?;
    }
    let file = std::fs::File::create(&a.out)
        .map_err(|e| CliError::io(format!("cannot write {}: {e}", a.out.display())))?;
    // A row per frame, each written whole as it is done (a `LineWriter`
    // writes up to its last newline): a run stopped or killed leaves a
    // file of complete rows, the frames done so far. A buffered writer
    // had written nothing of a long run, or ended the file mid-row.
    let mut out = std::io::LineWriter::new(file);
    let io_err = |e: std::io::Error| CliError::io(format!("writing {}: {e}", a.out.display()));
    let body_header = crate::bodies_csv::header(world.bodies().len());
    writeln!(out, "{}{body_header}", csv_header(&def)).map_err(io_err)?;
    let bar = if a.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(frames)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} frames, {msg} [{elapsed} / ~{duration}]",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    eprintln!(
        "{}: {} particles, {}, dx = {} m, {} frames of {:.4} s",
        a.scene.display(),
        world.particle_count(),
        world.solver_name(),
        def.fluid.spacing,
        frames,
        def.frame_dt
    );
    let total_guard = with_threads(a.threads, || -> Result<u64, CliError> {
        let mut guard = 0u64;
        for frame in 1..=frames {
            let stats = world.step_frame();
            guard += stats.guard_corrections as u64;
            let row = csv_row(&world, &stats) + &crate::bodies_csv::row(&world);
            writeln!(out, "{row}").map_err(io_err)?;
            if let Some(s) = snapshots.as_mut().filter(|s| s.due(frame)) {
                s.write(&world)?;
            }
            bar.set_message(format!(
                "t = {:.3} s, {} substeps",
                world.time(),
                stats.substeps
            ));
            bar.inc(1);
        }
        Ok(guard)
    })??;
    bar.finish_and_clear();
    out.flush().map_err(io_err)?;
    let outside = measure::particles_outside(&world);
    eprintln!(
        "done: t = {:.3} s, {} particles ({} outside containers), {} wall-guard corrections; wrote {}",
        world.time(),
        world.particle_count(),
        outside,
        total_guard,
        a.out.display()
    );
    if let (Some(s), Some(dir)) = (&snapshots, &a.snapshots) {
        eprintln!("{} snapshots in {}", s.count(), dir.display());
    }
    Ok(())
}

pub fn check(path: &Path) -> Result<(), CliError> {
    let def = load_scene(path)?;
    println!(
        "{}: ok: {} particles, spacing {} m, solver {}, {} container(s), {} s",
        path.display(),
        def.initial_particles(),
        def.fluid.spacing,
        def.solver.method.name(),
        def.containers.len(),
        def.duration
    );
    let e = estimate(&def);
    println!(
        "estimated cost: about {:.1} ms per {:.4} s frame on one core ({} particles × {:.0} substeps × {:.2} µs, \
         as measured on the 10k dam break on this project's 2-core machine): {:.2}× real time",
        1e3 * e.seconds_per_frame,
        def.frame_dt,
        e.particles,
        e.substeps,
        1e6 * e.seconds_per_particle_substep,
        e.real_time
    );
    if e.real_time < 0.1 {
        println!(
            "warning: this scene would run about {:.0}× slower than real time on one core",
            1.0 / e.real_time
        );
    }
    Ok(())
}

/// What a scene is expected to cost before it is built.
pub struct Estimate {
    /// The most particles it holds (`max_particles`, or its blocks', fills' and polygon blocks').
    pub particles: u64,
    /// Substeps per frame from the time-step limits at the scene's
    /// reference speed √(2gH) (a splash may be faster: more substeps).
    pub substeps: f64,
    /// Seconds of one particle through one substep on one core.
    pub seconds_per_particle_substep: f64,
    /// Seconds per frame on one core.
    pub seconds_per_frame: f64,
    /// Simulated over wall-clock time (1: real time).
    pub real_time: f64,
}

/// The expected cost of a scene from its particle count, the substeps its
/// limits ask for and the cost per particle-substep that `rill bench`
/// measured (10k dam break, one thread, README's Benchmarks: DFSPH 88 ms
/// at 21 substeps, WCSPH 525 ms at 209.5, PBF with the coarse projection
/// 21 ms at 2, with the depth limit 58 ms at 7, 9,879 particles).
pub fn estimate(def: &rill::SceneDef) -> Estimate {
    let p = rill::params::Params::from_def(def);
    let particles = def
        .max_particles
        .map_or(def.initial_particles(), |m| m as u64);
    let frame = def.frame_dt as f64;
    // The engine's own limits, at the flow's reference speed √(2gH) and
    // under gravity (PBF's depth limit, which depends on the liquid's
    // shape as it moves, is left out).
    let (v, g) = (p.reference_speed, p.gravity.length());
    let (velocity_limit, cost) = match def.solver.method {
        SolverMethod::Pbf => (
            rill::solver::pbf::substep_limit(&p),
            if def.solver.coarse_projection {
                21.0e-3 / (2.0 * 9879.0)
            } else {
                58.1e-3 / (7.0 * 9879.0)
            },
        ),
        SolverMethod::Dfsph => (
            rill::solver::dfsph::cfl_limit(&p, v),
            88.0e-3 / (21.0 * 9879.0),
        ),
        SolverMethod::Wcsph => (
            rill::solver::wcsph::cfl_limit(&p, v),
            525.0e-3 / (209.5 * 9879.0),
        ),
    };
    let dt = p.stability_limit(velocity_limit, g, 0.0) as f64;
    let substeps = (frame / dt).ceil().max(1.0);
    let seconds_per_frame = particles as f64 * substeps * cost;
    Estimate {
        particles,
        substeps,
        seconds_per_particle_substep: cost,
        seconds_per_frame,
        real_time: if seconds_per_frame > 0.0 {
            frame / seconds_per_frame
        } else {
            f64::INFINITY
        },
    }
}

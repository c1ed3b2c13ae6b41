//! The fill level and the waterline read the liquid's level (issue 14,
//! item 5): in a flat tank at rest, within 0.1 spacings of N·dx²/width,
//! for every solver at two resolutions; beside a floating box, the
//! waterline agrees with the fill level, and the box's submerged fraction
//! is Archimedes' ρ_b/ρ_f.
//!
//! N·dx²/width is the depth of liquid at rest density, and the depth
//! hydrostatics gives: the floor carries the weight of all N particles, so
//! p = ρ₀ g h there. Reading the level from the top particle plus half a
//! spacing, as the engine did before, fails this test: SPH liquid at rest
//! packs closer than dx next to walls and at its surface, and that reading
//! was 0.35–0.38 spacings low for DFSPH, 0.38–0.42 for WCSPH and 0.61–0.98
//! for PBF (dx = 10 and 5 mm; the same tank). The readouts now invert the
//! volume each column holds (`measure/level.rs`).
//!
//! Geometry: a tank 0.3 m wide, 0.15 m of water, gravity ramped up over
//! 0.5 s, read at 3 s; the block is displaced 1 µm off the wall lattice
//! (see `validation_hydrostatic.rs` for why).

use rill::measure::{self, bodies};
use rill::{BlockDef, BodyDef, ContainerDef, SceneDef, SolverMethod, World};

const WIDTH: f32 = 0.3;
const DEPTH: f32 = 0.15;

fn tank(method: SolverMethod, dx: f32) -> SceneDef {
    let mut def = SceneDef::default();
    def.fluid.spacing = dx;
    def.solver.method = method;
    def.gravity_ramp = 0.5;
    def.containers
        .push(ContainerDef::rect([0.0, 0.0], [WIDTH, 0.4]));
    def.blocks.push(BlockDef {
        min: [1e-6, 0.0],
        max: [WIDTH + 1e-6, DEPTH],
    });
    def
}

fn run(def: &SceneDef, seconds: f64) -> World {
    let mut w = World::new(def).unwrap();
    while w.time() < seconds - 1e-9 {
        w.step_frame();
    }
    w
}

fn check_flat_tank(method: SolverMethod) {
    for dx in [0.01, 0.005] {
        let w = run(&tank(method, dx), 3.0);
        let body = measure::main_body(&w, 2.0 * dx);
        let level = measure::fill_level(&w, 0, &body).unwrap();
        let expected = w.particle_count() as f32 * dx * dx / WIDTH;
        let off = (level - expected) / dx;
        eprintln!(
            "{}, dx = {dx} m: fill level {level:.5} m against N·dx²/width {expected:.5} m ({off:+.3} spacings)",
            method.name()
        );
        assert!(
            off.abs() <= 0.1,
            "{}, dx = {dx}: fill level {level} m, N·dx²/width {expected} m: {off:+.3} spacings (limit 0.1)",
            method.name()
        );
    }
}

#[test]
fn dfsph_reads_the_level_of_a_flat_tank() {
    check_flat_tank(SolverMethod::Dfsph);
}

#[test]
fn wcsph_reads_the_level_of_a_flat_tank() {
    check_flat_tank(SolverMethod::Wcsph);
}

#[test]
fn pbf_reads_the_level_of_a_flat_tank() {
    check_flat_tank(SolverMethod::Pbf);
}

/// A box of density 500 kg/m³, 0.1 m × 0.05 m, floating in the tank at
/// dx = 5 mm: averaged over the last second, the waterline beside it is
/// the fill level within 0.1 spacings, and its submerged fraction is 0.5
/// within 2 %. WCSPH's liquid is compressed enough for the gap to show
/// it (see [`compression_below_the_box`]); the bound is on the rest.
///
/// Not PBF: its fraction is right (0.506 here, 0.503 in
/// `validation_floating.rs`), but its waterline reads 0.55 spacings below
/// its fill level. The waterline counts the layer beside the box, above its
/// bottom (five spacings here), and PBF packs its top layers closer than the
/// rest: its position solve only pushes particles apart (Λ ≤ 0), so the
/// surface rows, whose kernel sums are short of neighbours, sink into the
/// rows below until they read ρ₀. That is a defect of the liquid, not of the
/// readouts, and it is in the README's list of PBF's known errors.
fn check_floating_box(method: SolverMethod) {
    let dx = 0.005;
    let mut def = tank(method, dx);
    def.bodies
        .push(BodyDef::boxed(0.1, 0.05, 500.0, [0.5 * WIDTH, DEPTH]));
    let mut w = World::new(&def).unwrap();
    while w.time() < 3.0 - 1e-9 {
        w.step_frame();
    }
    let (mut gap, mut fraction, mut frames) = (0.0f64, 0.0f64, 0.0f64);
    let mut expected = 0.0f64;
    while w.time() < 4.0 - 1e-9 {
        w.step_frame();
        let body = measure::main_body(&w, 2.0 * dx);
        let level = measure::fill_level(&w, 0, &body).unwrap();
        let waterline = bodies::waterline(&w, 0).unwrap();
        // The container's floor is at y = 0: both are heights above it.
        gap += ((waterline - level) / dx) as f64;
        fraction += bodies::submerged_fraction(&w, 0) as f64;
        expected -= compression_below_the_box(&w, level) / dx as f64;
        frames += 1.0;
    }
    let (gap, fraction, expected) = (gap / frames, fraction / frames, expected / frames);
    eprintln!(
        "{}: waterline − fill level {gap:+.3} spacings (from compressibility {expected:+.3}), submerged fraction {fraction:.4} (Archimedes 0.5)",
        method.name()
    );
    assert!(
        (gap - expected).abs() <= 0.1,
        "{}: waterline {gap:+.3} spacings off the fill level, {expected:+.3} expected (limit ±0.1)",
        method.name()
    );
    assert!(
        (fraction / 0.5 - 1.0).abs() <= 0.02,
        "{}: submerged fraction {fraction:.4}, expected 0.5 ± 2 %",
        method.name()
    );
}

/// How far the fill level sits above the waterline because the liquid
/// below the box's bottom is compressed, m. The fill level counts the
/// whole column's liquid at rest density; the waterline only the layer
/// beside the box. A weakly compressible liquid at rest is denser by
/// ρ₀ g (H − z)/c₀² at height z, so the column below the box's bottom z_b
/// holds (g/c₀²)(H z_b − z_b²/2) more depth than it takes up. Zero for the
/// incompressible solvers.
fn compression_below_the_box(w: &World, level: f32) -> f64 {
    if w.def().solver.method != SolverMethod::Wcsph {
        return 0.0;
    }
    let c = w.params().sound_speed as f64;
    let g = w.def().gravity_magnitude() as f64;
    let h = level as f64;
    let zb = w.bodies()[0]
        .world_outline()
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min) as f64;
    g / (c * c) * (h * zb - 0.5 * zb * zb)
}

#[test]
fn dfsph_waterline_and_fill_level_agree() {
    check_floating_box(SolverMethod::Dfsph);
}

#[test]
fn wcsph_waterline_and_fill_level_agree() {
    check_floating_box(SolverMethod::Wcsph);
}

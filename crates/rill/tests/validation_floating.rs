//! Floating and sinking bodies against Archimedes (validation.md,
//! "Floating bodies"): a body of density ρ_b in liquid of density ρ_f
//! floats with submerged fraction ρ_b/ρ_f of its area, and a box of height
//! H floats upright with draft (ρ_b/ρ_f)·H; a body denser than the liquid
//! sinks. Buoyancy is not imposed: it is the liquid's pressure on the
//! body's boundary particles, and the body's weight is carried by the
//! liquid's pressure field (two-way coupling).
//!
//! Geometry is scaled down from the reference's 1 m box to a 0.2 m one in
//! a 1.2 m tank (DFSPH, dx = 1 cm: 20 spacings per body height): what
//! Archimedes fixes is the dimensionless draft and fraction. A square
//! prism of relative density s floats upright only for s < 0.21 or
//! s > 0.79 (its metacentric height B²/(12 s H) − H(1 − s)/2 is negative in
//! between; it turns corner-down), so the draft test uses a box twice as
//! wide as it is high (upright and stable for s(1 − s) < 2/3), and the
//! s = 0.5 test a square, whose submerged fraction is ½ in any attitude.
//!
//! Each run ramps gravity up over 1 s (Adami et al. 2012) with the body
//! started at a draft of half its height, lets it settle, and averages the
//! readouts over the last second.
//!
//! The bounds are ±2 % of Archimedes' figure. They were ±5 % (±10 % for
//! the square) while the waterline was read from the top particle beside
//! the body, which sat about a third of a spacing low: draft 0.685 H and
//! fraction 0.488 for DFSPH then. It now reads the volume of the layer
//! beside the body (`measure::bodies::waterline`), and the measured figures
//! are within 0.8 % (each test's comment).

use rill::measure::bodies as measure;
use rill::{BlockDef, BodyDef, ContainerDef, SceneDef, SolverMethod, World};

const DX: f32 = 0.01;
const TANK_W: f32 = 1.2;
const DEPTH: f32 = 0.3;

/// A tank `TANK_W` wide, `DEPTH` of water, and one box `w` × `h` of
/// `density` in the middle, its bottom at the water line minus `h/2`.
fn floating(w: f32, h: f32, density: f32) -> SceneDef {
    let mut def = SceneDef::default();
    def.fluid.spacing = DX;
    def.solver.method = SolverMethod::Dfsph;
    def.gravity_ramp = 1.0;
    def.containers
        .push(ContainerDef::rect([0.0, 0.0], [TANK_W, DEPTH + 2.0 * h]));
    def.blocks.push(BlockDef {
        min: [0.0, 0.0],
        max: [TANK_W, DEPTH],
    });
    def.bodies
        .push(BodyDef::boxed(w, h, density, [0.5 * TANK_W, DEPTH]));
    def
}

struct Settled {
    /// Time-averaged submerged fraction, draft (m: the submerged area over
    /// the box's width, the depth of an upright box's floor below the
    /// waterline, unbiased by rocking) and angle (rad) over the last second.
    fraction: f64,
    draft: f64,
    angle: f64,
    /// Largest |fraction − mean| over the last second.
    spread: f64,
    inside: usize,
}

fn settle(def: &SceneDef, seconds: f64) -> Settled {
    let mut w = World::new(def).unwrap();
    let frames_last = (1.0 / def.frame_dt as f64).round() as usize;
    let mut series = Vec::new();
    let mut inside = 0;
    while w.time() < seconds - 1e-9 {
        w.step_frame();
        let b = &w.bodies()[0];
        inside = inside.max(w.fluid().x.iter().filter(|&&p| b.contains(p)).count());
        if w.time() > seconds - 1.0 {
            let f = measure::submerged_fraction(&w, 0) as f64;
            let width = match b.def.shape {
                rill::BodyShapeDef::Box { width, .. } => width as f64,
                _ => f64::NAN,
            };
            series.push((f, f * b.area as f64 / width, b.state.angle as f64));
        }
    }
    assert!(series.len() >= frames_last - 1);
    let n = series.len() as f64;
    let fraction = series.iter().map(|s| s.0).sum::<f64>() / n;
    Settled {
        fraction,
        draft: series.iter().map(|s| s.1).sum::<f64>() / n,
        angle: series.iter().map(|s| s.2).sum::<f64>() / n,
        spread: series
            .iter()
            .map(|s| (s.0 - fraction).abs())
            .fold(0.0, f64::max),
        inside,
    }
}

/// Measured: draft 0.7029 H, fraction 0.7029.
#[test]
fn box_of_density_700_floats_upright_at_draft_0_7_h() {
    let (w, h) = (0.4, 0.2);
    let t = std::time::Instant::now();
    let s = settle(&floating(w, h, 700.0), 5.0);
    eprintln!(
        "700 kg/m³, {w} m × {h} m: draft {:.4} m = {:.4} H (expected 0.70 H), fraction {:.4}, angle {:.2}°, spread {:.4}; {:.1} s",
        s.draft,
        s.draft / h as f64,
        s.fraction,
        s.angle.to_degrees(),
        s.spread,
        t.elapsed().as_secs_f64()
    );
    assert_eq!(s.inside, 0, "fluid particles inside the body");
    let draft = s.draft / h as f64;
    assert!(
        (draft / 0.70 - 1.0).abs() <= 0.02,
        "draft {draft:.4} H, expected 0.70 H ± 2 %"
    );
    assert!(
        (s.fraction / 0.70 - 1.0).abs() <= 0.02,
        "fraction {:.4}, expected 0.70 ± 2 %",
        s.fraction
    );
    assert!(
        s.angle.abs() < 5f64.to_radians(),
        "the box turned over: {:.1}°",
        s.angle.to_degrees()
    );
}

/// Measured: fraction 0.5040.
#[test]
fn box_of_density_500_floats_half_submerged() {
    let (w, h) = (0.4, 0.2);
    let t = std::time::Instant::now();
    let s = settle(&floating(w, h, 500.0), 5.0);
    eprintln!(
        "500 kg/m³, {w} m × {h} m: fraction {:.4} (expected 0.5), angle {:.2}°, spread {:.4}; {:.1} s",
        s.fraction,
        s.angle.to_degrees(),
        s.spread,
        t.elapsed().as_secs_f64()
    );
    assert_eq!(s.inside, 0, "fluid particles inside the body");
    assert!(
        (s.fraction / 0.5 - 1.0).abs() <= 0.02,
        "fraction {:.4}, expected 0.5 ± 2 %",
        s.fraction
    );
}

#[test]
fn square_of_density_500_turns_corner_down() {
    // Upright, its metacentric height is B/12·(1/s) − H(1 − s)/2 = −B/12 < 0
    // at s = ½: it tips until a diagonal is vertical (45°), and still
    // floats with half its area under water. Measured: 45.25°, fraction
    // 0.4984.
    let h = 0.2;
    let t = std::time::Instant::now();
    let s = settle(&floating(h, h, 500.0), 6.0);
    let tilt = (s.angle.to_degrees().rem_euclid(90.0) - 45.0).abs();
    eprintln!(
        "500 kg/m³, {h} m square: angle {:.2}° (expected ±45°), fraction {:.4} (expected 0.5); {:.1} s",
        s.angle.to_degrees(),
        s.fraction,
        t.elapsed().as_secs_f64()
    );
    assert_eq!(s.inside, 0, "fluid particles inside the body");
    assert!(tilt < 5.0, "{:.1}° from corner-down", tilt);
    assert!(
        (s.fraction / 0.5 - 1.0).abs() <= 0.02,
        "fraction {:.4}, expected 0.5 ± 2 %",
        s.fraction
    );
}

#[test]
fn box_of_density_1500_sinks_to_the_floor_and_stays() {
    let (w, h) = (0.2, 0.2);
    let def = floating(w, h, 1500.0);
    let mut world = World::new(&def).unwrap();
    let mut landed = None;
    let mut worst_gap: f32 = 0.0;
    let mut inside = 0;
    // Where the body is over the last second: it must not drift.
    let (mut x_lo, mut x_hi) = (f32::MAX, f32::MIN);
    while world.time() < 4.0 {
        world.step_frame();
        let b = &world.bodies()[0];
        inside = inside.max(world.fluid().x.iter().filter(|&&p| b.contains(p)).count());
        let bottom = b
            .world_outline()
            .iter()
            .map(|p| p.y)
            .fold(f32::MAX, f32::min);
        if landed.is_none() && bottom < 0.5 * DX {
            landed = Some(world.time());
        }
        if world.time() > 3.0 {
            worst_gap = worst_gap.max(bottom.abs());
            let x = world.bodies()[0].state.position.x;
            x_lo = x_lo.min(x);
            x_hi = x_hi.max(x);
        }
    }
    let b = &world.bodies()[0];
    eprintln!(
        "1500 kg/m³: on the floor at t = {:?} s; over the last second the floor gap stays within {:.2e} m; speed {:.2e} m/s, angle {:.2}°",
        landed,
        worst_gap,
        b.state.velocity.length(),
        b.state.angle.to_degrees()
    );
    assert_eq!(inside, 0, "fluid particles inside the body");
    assert!(
        landed.is_some_and(|t| t < 3.0),
        "did not reach the floor in 3 s"
    );
    // Rests on the floor: within a tenth of a spacing of it, and stays
    // where it landed: over the last second it moves less than half a
    // spacing along the floor. (Its speed is a weaker test: while DFSPH
    // kept a rest noise of about 0.03 m/s in the liquid around it, that
    // jostled it at 1e-2 m/s without moving it anywhere; it now rests at
    // about 1e-3 m/s.)
    assert!(worst_gap < 0.1 * DX, "left the floor by {worst_gap} m");
    assert!(
        x_hi - x_lo < 0.5 * DX,
        "drifted {} m along the floor in the last second",
        x_hi - x_lo
    );
}

/// A concave body: a U-shaped hull 0.8 m wide and 0.4 m high with walls and
/// floor 0.1 m thick (area 0.14 m²), of density 800 (112 kg per metre of
/// depth), its hold dry. Archimedes counts everything under the waterline
/// that is not water, the empty hold included: the hull floats upright
/// with a draft of 112 / (1000 × 0.8) = 0.14 m, 0.04 m up the hold, its
/// rim 0.26 m above the water. (Its own area under water is then 0.088 m²,
/// a submerged fraction of 0.63, not the 0.8 of a solid body.)
#[test]
fn u_shaped_hull_of_density_800_floats_on_its_hold() {
    let hull = vec![
        [-0.4, -0.2],
        [0.4, -0.2],
        [0.4, 0.2],
        [0.3, 0.2],
        [0.3, -0.1],
        [-0.3, -0.1],
        [-0.3, 0.2],
        [-0.4, 0.2],
    ];
    let draft: f32 = 0.14;
    let mut def = floating(0.8, 0.4, 800.0);
    def.bodies[0].shape = rill::BodyShapeDef::Polygon { vertices: hull };
    // The vertices' frame (the body's `position`) is 0.2 m above the
    // bottom; start the bottom at the expected draft, with the water
    // beside and under the hull and none in its hold.
    def.bodies[0].position = [0.5 * TANK_W, DEPTH - draft + 0.2];
    let (x0, x1) = (0.5 * TANK_W - 0.4, 0.5 * TANK_W + 0.4);
    def.blocks = vec![
        BlockDef {
            min: [0.0, 0.0],
            max: [x0, DEPTH],
        },
        BlockDef {
            min: [x1, 0.0],
            max: [TANK_W, DEPTH],
        },
        BlockDef {
            min: [x0, 0.0],
            max: [x1, DEPTH - draft],
        },
    ];
    let mut w = World::new(&def).unwrap();
    let (mut drafts, mut angles, mut hold, mut inside) = (Vec::new(), Vec::new(), 0, 0);
    let seconds = 5.0;
    while w.time() < seconds - 1e-9 {
        w.step_frame();
        let b = &w.bodies()[0];
        let o = b.world_outline();
        // The hold: the outline's vertices 3..=6 (the inner corners).
        let cavity = [o[3], o[4], o[5], o[6]];
        inside = inside.max(w.fluid().x.iter().filter(|&&p| b.contains(p)).count());
        hold = hold.max(
            w.fluid()
                .x
                .iter()
                .filter(|&&p| rill::geometry::point_in_polygon(p, &cavity))
                .count(),
        );
        if w.time() > seconds - 1.0 {
            // The bottom's depth under the waterline beside the hull.
            let bottom = 0.5 * (o[0].y + o[1].y);
            drafts.push((measure::waterline(&w, 0).unwrap() - bottom) as f64);
            angles.push(b.state.angle as f64);
        }
    }
    let n = drafts.len() as f64;
    let d = drafts.iter().sum::<f64>() / n;
    let angle = angles.iter().sum::<f64>() / n;
    eprintln!(
        "U hull, 800 kg/m³: mass {:.2} kg/m (expected 112), draft {d:.4} m (expected {draft}), angle {:.2}°, particles in the hold {hold}, inside {inside}",
        w.bodies()[0].mass.mass,
        angle.to_degrees()
    );
    assert!(
        (w.bodies()[0].mass.mass - 112.0).abs() < 0.01,
        "mass of the triangulated hull"
    );
    assert_eq!(inside, 0, "fluid particles inside the hull");
    assert_eq!(hold, 0, "liquid got into the hold");
    assert!(
        (d / draft as f64 - 1.0).abs() <= 0.02,
        "draft {d:.4} m, expected {draft} m ± 2 %"
    );
    assert!(
        angle.abs() < 5f64.to_radians(),
        "the hull heeled over: {:.1}°",
        angle.to_degrees()
    );
}

/// PBF (its defaults): the box of density 500 floats half submerged, with
/// the other solvers' bound, upright, and no liquid gets inside it. Its
/// impulses are the walls' share of the position corrections and the body
/// guard's on the solve's moves (`solver/pbf.rs`, `Sim::guard_moves`).
/// Measured: fraction 0.5031, within ±0.0057 over the last second (0.493
/// with the top-particle waterline; with
/// Akinci's wall term for the body's particles 0.518 ± 0.108; without the
/// body guard after the solve 45 particles got inside and it floated at
/// 0.556).
#[test]
fn pbf_box_of_density_500_floats_half_submerged() {
    let mut def = floating(0.4, 0.2, 500.0);
    def.solver.method = SolverMethod::Pbf;
    let s = settle(&def, 5.0);
    eprintln!(
        "pbf, 500 kg/m³, 0.4 m × 0.2 m: fraction {:.4} (expected 0.5), angle {:.2}°, spread {:.4}",
        s.fraction,
        s.angle.to_degrees(),
        s.spread
    );
    assert_eq!(s.inside, 0, "fluid particles inside the body");
    assert!(
        (s.fraction / 0.5 - 1.0).abs() <= 0.02,
        "fraction {:.4}, expected 0.5 ± 2 %",
        s.fraction
    );
    assert!(
        s.angle.abs() < 5f64.to_radians(),
        "the box turned over: {:.1}°",
        s.angle.to_degrees()
    );
}

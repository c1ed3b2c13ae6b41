//! Every scene field, described once: its JSON path, unit, default, range
//! and what it does ([`FIELDS`]).
//!
//! The table drives the checks of [`SceneDef::validate`](super::SceneDef)
//! for every range that is a constant (`SPACING.check(v)`), and the
//! `rill-scene` crate generates from it the scene tables of the README and
//! `docs/bodies.md`, the ranges of `scene.schema.json` and the ranges the
//! browser app checks its own against (`web/src/scene-fields.gen.ts`);
//! tests fail when any of them drifts from it. Ranges that depend on other
//! fields (a width of at least one spacing, a level below the container's
//! top) are checked in code and described here in words
//! ([`Range::Described`]).
//!
//! Paths are JSON paths with `[]` for "every entry of the list":
//! `containers[].tilt_deg`.

use super::{check_components, check_range, err, DefError};
use crate::def::shape::{MAX_SCALE, MIN_SCALE};
use crate::def::{MAX_PARTICLES, MAX_SLIDING_SPEED};
use crate::math::Real;

/// The values a field takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// A finite number in [lo, hi].
    Number {
        /// Smallest value.
        lo: Real,
        /// Largest value.
        hi: Real,
    },
    /// A finite number in (0, hi].
    Positive {
        /// Largest value.
        hi: Real,
    },
    /// A pair `[x, y]`, each component a finite number in [lo, hi].
    Pair {
        /// Smallest component.
        lo: Real,
        /// Largest component.
        hi: Real,
    },
    /// An integer in [lo, hi].
    Integer {
        /// Smallest value.
        lo: u32,
        /// Largest value.
        hi: u32,
    },
    /// One of these names.
    Names(&'static [&'static str]),
    /// `true` or `false`.
    Bool,
    /// Bounds that depend on other fields, or a structure: given in the
    /// field's note only, checked in code.
    Described,
}

/// A field's value where the scene leaves it out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DefaultValue {
    /// The field must be given.
    Required,
    /// Left out, the feature is off (no emitter total, no wind).
    Absent,
    /// This JSON value.
    Value(&'static str),
    /// This JSON value, shown in the tables as the text (1/60, not
    /// 0.016666668).
    Shown {
        /// The value, JSON.
        json: &'static str,
        /// How the tables show it.
        text: &'static str,
    },
    /// Computed from other fields, as the text says.
    Computed(&'static str),
}

/// One scene field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Field {
    /// JSON path, `[]` for every entry of a list.
    pub path: &'static str,
    /// SI unit ("" for a pure number, "name", "bool").
    pub unit: &'static str,
    /// Its value where the scene leaves it out.
    pub default: DefaultValue,
    /// The values it takes.
    pub range: Range,
    /// What it does, and what else limits it (Markdown).
    pub note: &'static str,
}

impl Field {
    /// Checks `v` against a [`Range::Number`] or [`Range::Positive`]
    /// range, naming the field by its path (for fields outside lists).
    pub fn check(&self, v: Real) -> Result<(), DefError> {
        self.check_at(self.path, v)
    }

    /// Checks `v` as [`Field::check`], naming the field `path` (the path
    /// with its indices, `containers[2].tilt_deg`).
    pub fn check_at(&self, path: &str, v: Real) -> Result<(), DefError> {
        match self.range {
            Range::Number { lo, hi } => check_range(path, v, lo, hi, self.unit),
            Range::Positive { hi } => {
                if v.is_finite() && v > 0.0 && v <= hi {
                    Ok(())
                } else {
                    let u = if self.unit.is_empty() {
                        String::new()
                    } else {
                        format!(" {}", self.unit)
                    };
                    Err(err(path, format!("{v}{u} is not in (0, {hi}]{u}")))
                }
            }
            _ => Err(self.not_numeric()),
        }
    }

    /// Checks both components of a [`Range::Pair`] field at `path`.
    pub fn check_pair_at(&self, path: &str, v: [Real; 2]) -> Result<(), DefError> {
        match self.range {
            Range::Pair { lo, hi } => check_components(path, v, lo, hi, self.unit),
            _ => Err(self.not_numeric()),
        }
    }

    /// Checks both components of a [`Range::Pair`] field outside lists.
    pub fn check_pair(&self, v: [Real; 2]) -> Result<(), DefError> {
        self.check_pair_at(self.path, v)
    }

    /// Checks an integer against a [`Range::Integer`] range.
    pub fn check_integer(&self, v: u32) -> Result<(), DefError> {
        match self.range {
            Range::Integer { lo, hi } if (lo..=hi).contains(&v) => Ok(()),
            Range::Integer { lo, hi } => {
                Err(err(self.path, format!("{v} is out of range [{lo}, {hi}]")))
            }
            _ => Err(self.not_numeric()),
        }
    }

    /// A table entry checked as the wrong kind: a bug in this crate,
    /// reported as an error rather than a panic.
    fn not_numeric(&self) -> DefError {
        err(
            self.path,
            format!(
                "internal error: this field's range is {:?}, not the kind checked",
                self.range
            ),
        )
    }
}

const fn num(lo: Real, hi: Real) -> Range {
    Range::Number { lo, hi }
}

const fn pair(lo: Real, hi: Real) -> Range {
    Range::Pair { lo, hi }
}

/// Coordinates of points in the world or in a container's frame, m.
const COORD: Real = 1e4;

macro_rules! fields {
    ($($name:ident: $path:literal, $unit:literal, $default:expr, $range:expr, $note:literal;)*) => {
        $(
            #[doc = concat!("`", $path, "`: ", $note)]
            pub const $name: Field = Field {
                path: $path,
                unit: $unit,
                default: $default,
                range: $range,
                note: $note,
            };
        )*
        /// Every scene field, in the order of the README's table.
        pub const FIELDS: &[Field] = &[$($name),*];
    };
}

use DefaultValue::{Absent, Computed, Required, Shown, Value};

fields! {
    NAME: "name", "", Value("\"\""), Range::Described,
        "a title, any text";
    SCHEMA: "$schema", "", Absent, Range::Described,
        "the address of `scene.schema.json`, for editors; ignored";
    SPACING: "fluid.spacing", "m", Value("0.02"), num(1e-4, 1.0),
        "the particle spacing dx: each particle stands for dx² of liquid";
    REST_DENSITY: "fluid.rest_density", "kg/m³", Value("1000"), num(1.0, 20_000.0),
        "ρ₀";
    VISCOSITY: "fluid.viscosity", "Pa·s", Value("0.001"), num(0.0, 100.0),
        "dynamic viscosity μ (water 0.001, honey about 10)";
    KERNEL: "fluid.kernel", "name", Value("\"cubic_spline\""),
        Range::Names(&["cubic_spline", "wendland_c2"]),
        "the smoothing kernel";
    SUPPORT_RATIO: "fluid.support_ratio", "spacings", Value("2.4"), num(1.8, 4.0),
        "the kernel's support; with `dfsph` at most 2.6 (cubic spline) or 3.2 (Wendland C2): beyond, its Jacobi solve overshoots and the liquid swells or collapses";
    ARTIFICIAL_VISCOSITY: "fluid.artificial_viscosity", "", Value("0.1"), num(0.0, 1.0),
        "Monaghan α between liquid particles (damps WCSPH's pressure waves, and liquid settling at rest)";
    WALL_ARTIFICIAL_VISCOSITY: "fluid.wall_artificial_viscosity", "", Value("0.02"), num(0.0, 1.0),
        "the same against walls and bodies, where it acts as a friction, so kept small";
    METHOD: "solver.method", "name", Value("\"dfsph\""), Range::Names(&["dfsph", "wcsph", "pbf"]),
        "the pressure solver (`pbf`: Position Based Fluids)";
    EOS: "solver.eos", "name", Value("\"linear\""), Range::Names(&["linear", "tait"]),
        "WCSPH's equation of state: `linear` P = c₀²(ρ − ρ₀), or `tait`";
    SOUND_SPEED: "solver.sound_speed", "m/s",
        Computed("10·v_ref, v_ref = √(2gH) of the tallest block or nozzle drop (PBF: v_ref, the artificial viscosity's signal speed)"),
        num(0.1, 2000.0),
        "WCSPH's c₀";
    CFL: "solver.cfl", "", Computed("0.25 (WCSPH, on h/(c₀+v)), 0.4 (DFSPH, on dx/v)"), num(0.01, 1.0),
        "the CFL number λ of the substep's limit";
    MAX_DT: "solver.max_dt", "s", Shown { json: "0.008333334", text: "1/120" }, num(1e-6, 0.1),
        "the longest substep of DFSPH and WCSPH";
    DENSITY_TOLERANCE: "solver.density_tolerance", "fraction", Value("0.001"), num(1e-6, 0.1),
        "DFSPH's mean density error at which the density solve stops";
    DIVERGENCE_TOLERANCE: "solver.divergence_tolerance", "fraction per substep", Value("0.001"), num(1e-6, 0.1),
        "DFSPH's mean density change per substep at which the divergence solve stops";
    MAX_ITERATIONS: "solver.max_iterations", "", Value("100"), Range::Integer { lo: 1, hi: 10_000 },
        "DFSPH's most iterations per solve";
    SUBSTEPS: "solver.substeps", "per frame", Value("2"), Range::Integer { lo: 1, hi: 20 },
        "PBF's substep is `frame_dt / substeps`, or shorter where the force limit dt ≤ 0.35 √(h/\\|g\\|) (0.25 for DFSPH and WCSPH) or, without `coarse_projection`, the depth limit dt ≤ 0.3 √iterations · h/√(\\|g\\| D) binds, D the liquid's depth";
    ITERATIONS: "solver.iterations", "per substep", Value("4"), Range::Integer { lo: 1, hi: 100 },
        "PBF's Jacobi iterations";
    CFM: "solver.cfm", "fraction of bulk \\|∇C\\|²", Value("0.1"), num(0.0, 100.0),
        "PBF's constraint-force mixing ε";
    TENSILE_K: "solver.tensile_k", "", Value("0"), num(0.0, 1.0),
        "PBF's artificial pressure s_corr, its strength k (0: off)";
    TENSILE_N: "solver.tensile_n", "", Value("4"), Range::Integer { lo: 1, hi: 8 },
        "s_corr's exponent n";
    TENSILE_DQ: "solver.tensile_dq", "supports", Value("0.2"), num(0.05, 0.9),
        "s_corr's reference distance Δq";
    VORTICITY: "solver.vorticity", "m/s", Value("0"), num(0.0, 10.0),
        "PBF's vorticity confinement ε (0: off)";
    COARSE_PROJECTION: "solver.coarse_projection", "bool", Value("false"), Range::Bool,
        "PBF: project the predicted velocities on a grid of cells two spacings wide before the position solve, instead of the depth limit; skipped in scenes with rigid bodies; the app turns it on; see Benchmarks, \"PBF's coarse projection\"";
    VISCOSITY_SOLVE: "solver.viscosity_solve", "name", Value("\"auto\""),
        Range::Names(&["auto", "explicit", "implicit"]),
        "how the laminar viscosity is integrated: `explicit` under the viscous limit dt ≤ h²/(8ν), `implicit` by a BiCGSTAB solve each substep, free of that limit (thick liquids: honey at 10 Pa·s runs at water's substeps), `auto` implicit where the viscous limit would be shorter than `max_dt` (PBF: `frame_dt / substeps`)";
    GRAVITY: "gravity", "m/s²", Value("[0, -9.81]"), pair(-100.0, 100.0),
        "the acceleration of gravity";
    GRAVITY_RAMP: "gravity_ramp", "s", Value("0"), num(0.0, 60.0),
        "gravity ramps up from zero over this time as g·½(1 + sin(π(t/T − ½))) (Adami et al. 2012), so that liquid starting without its hydrostatic pressure rings less (0: full gravity from the start)";
    FRAME_DT: "frame_dt", "s", Shown { json: "0.016666668", text: "1/60" }, num(1e-4, 0.1),
        "one frame: what a step advances";
    DURATION: "duration", "s", Value("2"), num(1e-6, 3600.0),
        "how long `rill run` runs";
    CONTAINERS: "containers", "", Required, Range::Described,
        "1 to 64 containers";
    CONTAINER_SHAPE: "containers[].shape", "name and sizes, m", Required, Range::Described,
        "`{\"rect\": {width, height}}`, `{\"cylinder\": {width, height, round_bottom}}`, `{\"cone\": {top_width, bottom_width, height, opening}}`, `{\"ramp\": {width, height, length, angle_deg}}`; sizes ≥ 4 dx; ramp angle [5, 80]° and it must fit in the basin";
    CONTAINER_OUTLINE: "containers[].outline", "m", Required, Range::Described,
        "instead of `shape`: 3–1,024 vertices (closed), no self-intersection, coordinates in [−10⁴, 10⁴]";
    CONTAINER_CLOSED: "containers[].closed", "bool", Value("true"), Range::Bool,
        "open outlines keep the fluid on their left; an open preset has no lid";
    CONTAINER_POSITION: "containers[].position", "m", Value("[0, 0]"), pair(-COORD, COORD),
        "where the local origin (a preset's middle) is";
    CONTAINER_TILT: "containers[].tilt_deg", "°", Value("0"), num(-180.0, 180.0),
        "counter-clockwise; change while running with `World::set_container_pose`";
    CONTAINER_SCALE: "containers[].scale", "", Value("1"), num(MIN_SCALE, MAX_SCALE),
        "change while running with `World::set_container_pose`";
    CONTAINER_TILT_RATE: "containers[].tilt_rate_deg", "°/s", Value("90"), num(1.0, 720.0),
        "how fast a tilt is carried out";
    OUTLET_AT: "containers[].outlets[].at", "m (local)", Required, pair(-COORD, COORD),
        "within one spacing of the outline";
    OUTLET_WIDTH: "containers[].outlets[].width", "m", Required, Range::Described,
        "[dx, half the outline]";
    OUTLET_OPEN: "containers[].outlets[].open", "bool", Value("true"), Range::Bool,
        "a closed outlet is a wall; `World::set_outlet` while running";
    PROBES: "containers[].probes[]", "m (local)", Required, pair(-COORD, COORD),
        "pressure probes, inside the container";
    OSCILLATION_AMPLITUDE: "containers[].motion.oscillation.amplitude", "m", Required, pair(-10.0, 10.0),
        "the container moves as x(t) = position + A·sin(2π(t − start)/period) from `start` on, peak speed 2π\\|A\\|/period ≤ 20 m/s; its walls carry the velocity; used by `scenes/forced-sloshing.json`";
    OSCILLATION_PERIOD: "containers[].motion.oscillation.period", "s", Required, num(0.01, 3600.0),
        "the oscillation's period";
    OSCILLATION_START: "containers[].motion.oscillation.start", "s", Value("0"), num(0.0, 3600.0),
        "when the oscillation starts";
    TILT_KEY_TIME: "containers[].motion.tilt[].time", "s", Required, num(0.0, 3600.0),
        "tilt keyframes, interpolated linearly from the container's `tilt_deg` at t = 0 and held after the last: times increasing, at most 720°/s between keyframes, at most 256. A container with a `motion` is not posed by hand (`World::set_container_pose` refuses it)";
    TILT_KEY_TILT: "containers[].motion.tilt[].tilt_deg", "°", Required, num(-180.0, 180.0),
        "the keyframe's tilt";
    SLIDING_EDGE: "containers[].sliding_walls[].edge", "index", Required, Range::Described,
        "a wall that slides along itself without moving (a belt, a cavity's lid, Couette's plate): edge k of the `outline` runs from vertex k to k + 1; outline containers only; each edge once; its wall particles (and a corner's, where equally near) carry the velocity; used by `scenes/shear-cavity.json`";
    SLIDING_SPEED: "containers[].sliding_walls[].speed", "m/s", Required, num(-MAX_SLIDING_SPEED, MAX_SLIDING_SPEED),
        "along the edge's direction (turning with the tilt)";
    BLOCK_MIN: "blocks[].min", "m", Required, pair(-COORD, COORD),
        "a block of liquid's lower-left corner, inside a closed container; blocks may meet edge to edge but not overlap";
    BLOCK_MAX: "blocks[].max", "m", Required, pair(-COORD, COORD),
        "its upper-right corner, above and right of `min`";
    EMITTER_POSITION: "emitters[].position", "m", Required, pair(-COORD, COORD),
        "the middle of a nozzle's exit: the whole exit (position ± width/2 across the direction) inside a closed container";
    EMITTER_DIRECTION: "emitters[].direction", "", Value("[0, -1]"), pair(-COORD, COORD),
        "the direction of the jet, not zero";
    EMITTER_WIDTH: "emitters[].width", "m", Required, Range::Described,
        "[dx, 10]";
    EMITTER_SPEED: "emitters[].speed", "m/s", Required, num(0.01, 50.0),
        "the jet's speed";
    EMITTER_RATE: "emitters[].rate", "particles/s", Required, num(0.0, 100_000.0),
        "and rate ≤ (width/dx)(speed/dx)";
    EMITTER_TOTAL: "emitters[].total", "particles", Absent, Range::Described,
        "stop after pouring this many (volume = total·dx²)";
    MAX_PARTICLES_FIELD: "max_particles", "", Computed("particles of the blocks, fills and polygon blocks"),
        Range::Integer { lo: 1, hi: MAX_PARTICLES },
        "and at least those particles; the blocks, fills and polygon blocks together at most 4,000,000 (a fill that goes over is refused at its `level`, a polygon block at its `vertices`)";
    FILL_CONTAINER: "fills[].container", "index", Required, Range::Described,
        "a closed container";
    FILL_LEVEL: "fills[].level", "m", Required, Range::Described,
        "(0, its height], above its lowest point at its starting pose. The container's area below the level becomes particles on the lattice (the sites farthest from the walls, at least a quarter spacing from them, as many as area ÷ dx²; a rectangle's fill is the block from wall to wall); a fill over a block or another fill is refused; at most 64; used by `scenes/cylinder-fill.json`";
    POLYGON_BLOCK_VERTICES: "polygon_blocks[].vertices", "m", Required, Range::Described,
        "liquid at rest in any outline (a sloped or curved surface at the start, a pool of any shape): 3–1,024 vertices, closed, not self-intersecting; laid out as a fill (lattice sites from its lower-left corner, as many as its area ÷ dx², none nearer its edges than a quarter spacing), every particle inside a closed container; none over a block, a fill or another polygon block (they may meet along an edge); at most 64; used by `scenes/sloshing.json`";
    EVENT_TIME: "events[].time", "s", Required, num(0.0, 3600.0),
        "applied before the substeps of the frame whose [t, t + frame_dt) holds it; at most 1024 events";
    EXPLOSION_POSITION: "events[].explosion.position", "m", Required, pair(-COORD, COORD),
        "an explosion's centre";
    EXPLOSION_IMPULSE: "events[].explosion.impulse", "N·s/m", Required, Range::Positive { hi: 1e4 },
        "the radial momentum J it adds: the particles within the radius get Δv = J·w/(Σ m w) away from the centre, w = 1 − r/radius (`World::explode`, `rill_explode`); refused, with nothing changed and the run stopped with the event named, where a particle would get more than 50 m/s. Below the surface a nearly incompressible liquid takes most of it up as pressure; at the surface it throws up a splash (`scenes/explosion.json`: 5 N·s/m within 8 cm makes a 3.8 cm crater, 0.75 J/m)";
    EXPLOSION_RADIUS: "events[].explosion.radius", "m", Required, Range::Positive { hi: 10.0 },
        "how far it reaches";
    WIND_VELOCITY: "wind.velocity", "m/s", Absent, pair(-100.0, 100.0),
        "air over the liquid: the stress τ = ρ_air C_D \\|U − v\\|(U − v) on the free surface, where the colour field's gradient marks it (walls count as liquid there, so a wetted wall is not a surface); `World::set_wind` while running";
    WIND_DRAG: "wind.drag_coefficient", "", Value("0.0013"), num(0.0, 10.0),
        "C_D; 1.3e-3 is the sea's (Large & Pond 1981), a game may want far more";
    WIND_AIR_DENSITY: "wind.air_density", "kg/m³", Value("1.2"), num(0.0, 100.0),
        "ρ_air";
    PERIODIC_X: "periodic.x", "m (world)", Absent, pair(-COORD, COORD),
        "`[x0, x1]`: liquid leaving at one end comes in at the other, and particles near one end are neighbours of those near the other; a whole number of spacings, at least 4 kernel supports; every container and block within it; containers not moved, tilted or scaled; no bodies, no coarse projection; used by `scenes/poiseuille.json` and `scenes/couette.json`";
    PERIODIC_Y: "periodic.y", "m (world)", Absent, pair(-COORD, COORD),
        "`[y0, y1]`, as `periodic.x`";
    GAUGES: "gauges[]", "m (world x)", Required, num(-COORD, COORD),
        "at most 256; `rill run` writes the free-surface height at each as `surface_y_m_at_X` (the top of the main body's highest particle within a spacing of x, plus half a spacing; empty where no liquid is); used by `scenes/dam-break.json`";
    BODY_BOX_WIDTH: "bodies[].shape.box.width", "m", Required, Range::Described,
        "[4 dx, 100]";
    BODY_BOX_HEIGHT: "bodies[].shape.box.height", "m", Required, Range::Described,
        "[4 dx, 100]";
    BODY_BALL_RADIUS: "bodies[].shape.ball.radius", "m", Required, Range::Described,
        "[2 dx, 50]";
    BODY_POLYGON_VERTICES: "bodies[].shape.polygon.vertices", "m, local frame", Required, Range::Described,
        "3 to 64 vertices, not self-intersecting, convex or not; a convex one at least 4 dx across in every direction, a concave one at least 4 dx thick everywhere (vertex to facing edge, through the polygon); coordinates in [−100, 100]";
    BODY_DENSITY: "bodies[].density", "kg/m³", Required, num(1.0, 20_000.0),
        "mass per metre of depth = density × area";
    BODY_POSITION: "bodies[].position", "m", Required, pair(-COORD, COORD),
        "where the centre of mass (centroid) starts; for a polygon, where its local origin is put";
    BODY_ANGLE: "bodies[].angle_deg", "°", Value("0"), num(-180.0, 180.0),
        "counter-clockwise";
    BODY_VELOCITY: "bodies[].velocity", "m/s", Value("[0, 0]"), pair(-100.0, 100.0),
        "of the centre of mass";
    BODY_SPIN: "bodies[].angular_velocity_deg", "°/s", Value("0"), num(-3600.0, 3600.0),
        "counter-clockwise";
    BODY_FRICTION: "bodies[].friction", "", Value("0.5"), num(0.0, 10.0),
        "Coulomb coefficient against walls and bodies";
    BODY_RESTITUTION: "bodies[].restitution", "", Value("0"), num(0.0, 1.0),
        "against walls and bodies";
    BODY_MOTION: "bodies[].motion", "", Absent, Range::Described,
        "`oscillation` (`amplitude` m, `period` s, `start` s) and `tilt` keyframes (`time` s, `tilt_deg` °), as a container's `motion`; makes the body kinematic (below); `velocity` and `angular_velocity_deg` must be 0; `{}` holds it still";
    BODY_EXTERNAL: "bodies[].external", "bool", Value("false"), Range::Bool,
        "moved by another rigid-body engine (below); not with a `motion`";
}

impl Range {
    /// The range as the tables show it.
    pub fn text(&self) -> String {
        match *self {
            Range::Number { lo, hi } => format!("[{}, {}]", number(lo), number(hi)),
            Range::Positive { hi } => format!("(0, {}]", number(hi)),
            Range::Pair { lo, hi } => format!("each in [{}, {}]", number(lo), number(hi)),
            Range::Integer { lo, hi } => format!("[{}, {}]", integer(lo), integer(hi)),
            Range::Names(names) => names
                .iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", "),
            Range::Bool => "true, false".into(),
            Range::Described => String::new(),
        }
    }
}

impl DefaultValue {
    /// The default as the tables show it.
    pub fn text(&self) -> String {
        match *self {
            DefaultValue::Required => "–".into(),
            DefaultValue::Absent => "none".into(),
            DefaultValue::Value("\"\"") => "empty".into(),
            DefaultValue::Value(json) => match json.strip_prefix('"') {
                Some(name) => format!("`{}`", name.trim_end_matches('"')),
                None => json.replace(',', ", ").replace(",  ", ", "),
            },
            DefaultValue::Shown { text, .. } => text.into(),
            DefaultValue::Computed(text) => text.into(),
        }
    }

    /// The default as a JSON value, where it is one.
    pub fn json(&self) -> Option<&'static str> {
        match *self {
            DefaultValue::Value(json) | DefaultValue::Shown { json, .. } => Some(json),
            _ => None,
        }
    }
}

/// A bound as the tables show it: 1e-6, 0.01, 2000, −10⁴.
fn number(v: Real) -> String {
    let a = v.abs();
    let plain = format!("{a}");
    let zeros = plain.len() - 1;
    let s = if a >= 1e4 && plain.starts_with('1') && plain[1..].bytes().all(|b| b == b'0') {
        format!("10{}", superscript(zeros as i32))
    } else if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{a:e}")
    } else {
        plain
    };
    if v < 0.0 {
        format!("−{s}")
    } else {
        s
    }
}

fn integer(v: u32) -> String {
    let s = v.to_string();
    if v < 10_000 {
        return s;
    }
    // Thousands separated by commas, as the README writes them.
    let mut out = String::new();
    for (k, c) in s.chars().enumerate() {
        if k > 0 && (s.len() - k) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

fn superscript(e: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    e.to_string()
        .chars()
        .map(|c| match c.to_digit(10) {
            Some(d) => DIGITS[d as usize],
            None => '⁻',
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_print_as_the_readme_writes_them() {
        assert_eq!(number(1e-6), "1e-6");
        assert_eq!(number(0.01), "0.01");
        assert_eq!(number(2000.0), "2000");
        assert_eq!(number(-1e4), "−10⁴");
        assert_eq!(number(20_000.0), "20000");
        assert_eq!(number(1e5), "10⁵");
        assert_eq!(integer(4_000_000), "4,000,000");
        assert_eq!(integer(100), "100");
    }

    #[test]
    fn paths_are_unique() {
        for (k, f) in FIELDS.iter().enumerate() {
            assert!(
                FIELDS[..k].iter().all(|g| g.path != f.path),
                "{} twice",
                f.path
            );
        }
    }

    #[test]
    fn a_number_out_of_range_is_refused_with_its_path_and_unit() {
        let e = CONTAINER_TILT
            .check_at("containers[3].tilt_deg", 200.0)
            .unwrap_err();
        assert_eq!(e.field, "containers[3].tilt_deg");
        assert!(e.message.contains("[-180, 180] °"), "{}", e.message);
        let e = EXPLOSION_RADIUS.check_at("r", 0.0).unwrap_err();
        assert_eq!(e.message, "0 m is not in (0, 10] m");
        assert!(EXPLOSION_RADIUS.check_at("r", Real::NAN).is_err());
        let e = ITERATIONS.check_integer(0).unwrap_err();
        assert_eq!(e.field, "solver.iterations");
        assert!(SPACING.check(0.01).is_ok());
    }
}

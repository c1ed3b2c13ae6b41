//! Scene definitions: plain data with documented units, defaults and ranges.
//!
//! These structs are what scene files describe (the `rill-scene` crate reads
//! JSON into them); the engine checks them with [`SceneDef::validate`] before
//! building a world, so bad input is refused with the field's path and the
//! reason, never clamped.

pub mod body;
pub mod fields;
pub mod fill;
pub mod polygon;
pub mod shape;

use crate::geometry::outline_segments;
use crate::kernel::KernelKind;
use crate::math::{Portable, Real, Vec2};
pub use body::{BodyDef, BodyShapeDef};
pub use polygon::PolygonBlockDef;

#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// A refused definition: which field, and what is wrong with it.
#[derive(Clone, Debug, PartialEq)]
pub struct DefError {
    /// Path of the field, e.g. `fluid.spacing` or `containers[0].outline`.
    pub field: String,
    /// What is wrong, and where it can be, for a person to read.
    pub message: String,
}

impl core::fmt::Display for DefError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

impl std::error::Error for DefError {}

pub(crate) fn err(field: impl Into<String>, message: impl Into<String>) -> DefError {
    DefError {
        field: field.into(),
        message: message.into(),
    }
}

/// Radius of a burst, a push or an explosion: (0, 10] m.
pub(crate) fn check_radius(field: &str, radius: Real) -> Result<(), DefError> {
    if radius.is_finite() && radius > 0.0 && radius <= 10.0 {
        Ok(())
    } else {
        Err(DefError {
            field: field.into(),
            message: format!("{radius} m is not in (0, 10] m"),
        })
    }
}

/// Checks `lo ≤ v ≤ hi` and finiteness.
pub(crate) fn check_range(
    field: &str,
    v: Real,
    lo: Real,
    hi: Real,
    unit: &str,
) -> Result<(), DefError> {
    if !v.is_finite() {
        return Err(err(field, format!("must be a finite number, got {v}")));
    }
    if v < lo || v > hi {
        return Err(err(
            field,
            if unit.is_empty() {
                format!("{v} is out of range [{lo}, {hi}]")
            } else {
                format!("{v} {unit} is out of range [{lo}, {hi}] {unit}")
            },
        ));
    }
    Ok(())
}

/// Largest kernel support, in spacings, at which DFSPH holds a block of
/// liquid at rest at ρ₀: measured with a 0.5 × 0.2 m block of 1 cm
/// spacing over 3 s (`regression_dfsph_large_support_swells.rs`). Beyond
/// it, with 30+ neighbours, the Jacobi iteration of the density solve
/// overshoots. With the grow-only iteration the overshoot was never taken
/// back and the liquid swelled: the cubic spline lost 6 % of its density
/// at 2.8, the Wendland kernel 18 % at 3.5. The relaxed, projected
/// iteration that replaced it (`solver/dfsph.rs`) does not lift the limit:
/// the cubic spline loses 1.5 % at 2.8 and 16 % at 3.0, and the Wendland
/// block at 3.5 collapses; at 2.6 and 3.2 both hold at 1001 kg/m³.
pub fn dfsph_max_support_ratio(kernel: KernelKind) -> Real {
    match kernel {
        KernelKind::CubicSpline => 2.6,
        KernelKind::WendlandC2 => 3.2,
    }
}

/// Pressure solver, selected by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum SolverMethod {
    /// Divergence-free SPH (Bender & Koschier 2015, 2017), the default:
    /// 5–10× fewer substeps than WCSPH. Its density solve is a relaxed,
    /// projected Jacobi iteration (see `solver/dfsph.rs`).
    #[default]
    Dfsph,
    /// Weakly compressible SPH with an equation of state (Monaghan 1994).
    Wcsph,
    /// Position Based Fluids (Macklin & Müller 2013): a fixed number of
    /// large substeps per frame, each a fixed number of Jacobi iterations
    /// of the density constraint on the positions (see `solver/pbf.rs`).
    Pbf,
}

impl SolverMethod {
    /// Its name in scene files (`dfsph`, `wcsph`, `pbf`).
    pub fn name(self) -> &'static str {
        match self {
            SolverMethod::Dfsph => "dfsph",
            SolverMethod::Wcsph => "wcsph",
            SolverMethod::Pbf => "pbf",
        }
    }
}

/// How the laminar viscosity is integrated, selected by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum ViscositySolve {
    /// Implicit where the explicit viscous limit dt ≤ h²/(8ν) would be
    /// shorter than the solver's longest substep (`max_dt`; PBF's
    /// `frame_dt / substeps`): thick liquids; explicit otherwise.
    #[default]
    Auto,
    /// Explicit (forward Euler), under the viscous limit dt ≤ h²/(8ν).
    Explicit,
    /// Implicit (backward Euler, a BiCGSTAB solve each substep;
    /// `viscosity::implicit`), free of the viscous limit.
    Implicit,
}

/// Equation of state of the weakly compressible solver, selected by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum EquationOfState {
    /// P = k (ρ − ρ₀) with k = c₀² (the seed guide's form).
    #[default]
    Linear,
    /// Tait: P = (ρ₀ c₀²/7) ((ρ/ρ₀)⁷ − 1) (Monaghan 1994; Becker & Teschner 2007).
    Tait,
}

/// The liquid and its discretisation.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct FluidDef {
    /// Particle spacing dx, m. Default 0.02; range [1e-4, 1].
    pub spacing: Real,
    /// Rest density ρ₀, kg/m³. Default 1000 (water); range [1, 20000].
    pub rest_density: Real,
    /// Dynamic viscosity μ, Pa·s. Default 0.001 (water at 20 °C); range [0, 100].
    pub viscosity: Real,
    /// Smoothing kernel. Default `cubic_spline`.
    pub kernel: KernelKind,
    /// Kernel support radius in particle spacings. Default 2.4 (about 20
    /// neighbours); range [1.8, 4], and with the `dfsph` solver at most
    /// 2.6 (cubic spline) or 3.2 (Wendland C2), see
    /// [`dfsph_max_support_ratio`].
    pub support_ratio: Real,
    /// Monaghan (1992) artificial viscosity α between liquid particles,
    /// dimensionless; default 0.1, range [0, 1]. Its numerical viscosity
    /// α c₀ h/8 acts only between approaching particles. It damps WCSPH's
    /// pressure waves and the particle rearrangements of liquid settling
    /// at rest: at 0.02 a WCSPH tank kept 1.6e-2 m/s of sloshing noise for
    /// 30 s (7e-3·√(gH)), and a DFSPH tank displaced by 3 mm from the wall
    /// lattice 5.6e-3 m/s; at 0.1 they settle to 1.4e-3 and 1.0e-3 m/s at
    /// most (`validation_hydrostatic.rs`).
    pub artificial_viscosity: Real,
    /// The same between liquid and wall (or body) particles. Default 0.02;
    /// range [0, 1]. Against a wall it acts as a friction that water's
    /// viscosity does not have (that is the Morris no-slip term), so it is
    /// kept small: at 0.1 the dam break's residual column stuck to the wall
    /// (H* 0.575 against Martin & Moyce's 0.50 at τ = 2); at 0 the front
    /// ran 15 % ahead of their data.
    pub wall_artificial_viscosity: Real,
}

impl Default for FluidDef {
    fn default() -> Self {
        FluidDef {
            spacing: 0.02,
            rest_density: 1000.0,
            viscosity: 0.001,
            kernel: KernelKind::CubicSpline,
            support_ratio: 2.4,
            artificial_viscosity: 0.1,
            wall_artificial_viscosity: 0.02,
        }
    }
}

/// Pressure solver and time stepping.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct SolverDef {
    /// `dfsph` (default), `wcsph` or `pbf`.
    pub method: SolverMethod,
    /// WCSPH equation of state: `linear` (default) or `tait`.
    pub eos: EquationOfState,
    /// WCSPH numerical sound speed c₀, m/s. Default: 10·√(2 g H) for the
    /// tallest fluid block H (≤ 0.5 % compression); range [0.1, 2000].
    pub sound_speed: Option<Real>,
    /// CFL number. Default 0.25 for WCSPH (dt ≤ 0.25 h/(c₀+v)), 0.4 for DFSPH
    /// (dt ≤ 0.4 dx/v); range [0.01, 1].
    pub cfl: Option<Real>,
    /// Longest substep of DFSPH and WCSPH, s. Default 1/120; range
    /// [1e-6, 0.1]. (PBF's substep is `frame_dt / substeps`.)
    pub max_dt: Real,
    /// DFSPH: tolerated average compression of the constant-density solve,
    /// fraction. Default 0.001 (0.1 %); range [1e-6, 0.1].
    pub density_tolerance: Real,
    /// DFSPH: tolerated average compression rate of the divergence solve,
    /// as a fraction per substep. Default 0.001; range [1e-6, 0.1].
    pub divergence_tolerance: Real,
    /// DFSPH: iteration cap of each solve. Default 100; range [1, 10000].
    pub max_iterations: u32,
    /// PBF: substeps per frame (`frame_dt`); more where the force limit
    /// dt ≤ 0.35 √(h/|g|) binds (fine resolutions). Default 2; range [1, 20].
    pub substeps: u32,
    /// PBF: Jacobi iterations of the density constraint per substep.
    /// Default 4; range [1, 100].
    pub iterations: u32,
    /// PBF: constraint-force mixing ε (Macklin & Müller 2013, eq. 11), as a
    /// fraction of the constraint gradient's squared norm of a particle in
    /// bulk liquid at rest: λᵢ = −Cᵢ / (|∇C|²ᵢ + ε |∇C|²_rest).
    /// Dimensionless; default 0.1; range [0, 100].
    pub cfm: Real,
    /// PBF: strength k of the tensile-instability correction s_corr =
    /// −k (W(r)/W(Δq))ⁿ (Macklin & Müller 2013, eq. 13), as the compression
    /// it stands for at r = Δq: k = 0.1 pushes a pair at Δq apart as a 10 %
    /// compression would. Dimensionless; default 0 (off); range [0, 1].
    pub tensile_k: Real,
    /// PBF: exponent n of s_corr. Default 4; range [1, 8].
    pub tensile_n: u32,
    /// PBF: Δq of s_corr, as a fraction of the kernel support. Default 0.2
    /// (the paper: 0.1–0.3); range [0.05, 0.9].
    pub tensile_dq: Real,
    /// PBF: vorticity confinement ε (Macklin & Müller 2013, eq. 16), m/s:
    /// the acceleration ε N × ω adds back rotation that the large step
    /// damps. Default 0 (off); range [0, 10].
    pub vorticity: Real,
    /// PBF: before each substep's position solve, project the predicted
    /// velocities onto a divergence-free field on a coarse grid (cells two
    /// spacings wide; `solver::coarse`), so that the Jacobi iteration
    /// starts from the liquid's deep, smooth pressure instead of building
    /// it one neighbour layer per iteration, and PBF needs no depth limit
    /// on its substep. Not with rigid bodies (there it is skipped). Default
    /// false, until the dam break's surge front meets PBF's bounds with it
    /// (README, "PBF's coarse projection").
    pub coarse_projection: bool,
    /// How the laminar viscosity is integrated: `auto` (default),
    /// `explicit` or `implicit` (see [`ViscositySolve`]).
    pub viscosity_solve: ViscositySolve,
}

impl Default for SolverDef {
    fn default() -> Self {
        SolverDef {
            method: SolverMethod::Dfsph,
            eos: EquationOfState::Linear,
            sound_speed: None,
            cfl: None,
            max_dt: 1.0 / 120.0,
            density_tolerance: 0.001,
            divergence_tolerance: 0.001,
            max_iterations: 100,
            substeps: 2,
            iterations: 4,
            cfm: 0.1,
            tensile_k: 0.0,
            tensile_n: 4,
            tensile_dq: 0.2,
            vorticity: 0.0,
            coarse_projection: false,
            viscosity_solve: ViscositySolve::Auto,
        }
    }
}

/// A preset container shape, in its local frame: centred on the middle of
/// its bounding box, floor down. Named in scene files, e.g.
/// `"shape": {"rect": {"width": 0.3, "height": 0.4}}`. Lengths in m.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
pub enum ShapeDef {
    /// A rectangular tank: width × height.
    Rect {
        /// Inner width, m; at least 4 spacings, at most 1000.
        width: Real,
        /// Inner height, m; as the width.
        height: Real,
    },
    /// The axial cross-section of an upright cylinder (width = its
    /// diameter), with a round bottom (default) or a flat one.
    Cylinder {
        /// Diameter, m; at least 4 spacings, at most 1000.
        width: Real,
        /// Height, m; as the width.
        height: Real,
        /// A half-round bottom (true, default) or a flat one.
        #[cfg_attr(feature = "serde", serde(default = "default_true"))]
        round_bottom: bool,
    },
    /// A cone frustum standing on its small end (a funnel), with an
    /// optional opening of `opening` m at the bottom (default 0: closed).
    Cone {
        /// Width at the top, m; at least 4 spacings, at most 1000.
        top_width: Real,
        /// Width at the bottom, m; at least 2 spacings.
        bottom_width: Real,
        /// Height, m; at least 4 spacings, at most 1000.
        height: Real,
        /// Width of the hole in the bottom, m: 0 (closed, default), or
        /// from one spacing to `bottom_width`.
        #[cfg_attr(feature = "serde", serde(default))]
        opening: Real,
    },
    /// A basin width × height whose left part is an inclined ramp of
    /// `length` m at `angle_deg` degrees above the floor, running down from
    /// the left wall.
    Ramp {
        /// Width of the basin, m; at least 4 spacings, at most 1000.
        width: Real,
        /// Height of the basin, m; as the width.
        height: Real,
        /// Length of the ramp along its slope, m; it must fit in the basin
        /// with two spacings to spare.
        length: Real,
        /// The ramp's angle above the floor, degrees; [5, 80].
        angle_deg: Real,
    },
}

/// An opening in a container's wall (a drain or a slot): particles pass
/// through it, and the ones that leave the domain are removed and counted
/// as outflow.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct OutletDef {
    /// Centre, in the container's local frame, m: the nearest point of the
    /// outline (within one particle spacing of it).
    pub at: [Real; 2],
    /// Width along the outline, m (local, at scale 1); range [spacing, half
    /// the outline's length].
    pub width: Real,
    /// Default true.
    #[cfg_attr(feature = "serde", serde(default = "default_true"))]
    pub open: bool,
}

/// A wall that slides along itself at a prescribed speed without moving
/// (a conveyor belt, the lid of a driven cavity, the moving plate of
/// Couette flow): its boundary particles carry the velocity, the outline
/// stays where it is.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SlidingWallDef {
    /// Which edge of the container's `outline`: edge k runs from vertex k
    /// to vertex k + 1 (the last of a closed outline back to vertex 0).
    pub edge: usize,
    /// Speed along the edge, m/s, positive from vertex k towards vertex
    /// k + 1 (in the container's frame: it turns with the tilt); range
    /// [−50, 50].
    pub speed: Real,
}

/// Fastest sliding wall, m/s ([`SlidingWallDef::speed`]).
pub const MAX_SLIDING_SPEED: Real = 50.0;

/// A container's motion as a function of time (forced sloshing, a tilt and
/// back): the walls move with it and the liquid follows through their
/// pressure. A container with a motion is not posed by hand
/// (`World::set_container_pose` refuses it).
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct MotionDef {
    /// A translation x(t) = position + A·sin(2π(t − start)/period).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub oscillation: Option<OscillationDef>,
    /// Tilt keyframes, in time order, the tilt interpolated linearly
    /// between them, from the container's `tilt_deg` at t = 0 to the first
    /// and held after the last.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    pub tilt: Vec<TiltKeyDef>,
}

/// A sinusoidal translation (see [`MotionDef::oscillation`]).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct OscillationDef {
    /// A, m; each component in [−10, 10].
    pub amplitude: [Real; 2],
    /// s; range [0.01, 3600]; the peak speed 2π|A|/period at most
    /// [`MAX_MOTION_SPEED`].
    pub period: Real,
    /// When it starts, s; default 0; range [0, 3600]. At rest before.
    #[cfg_attr(feature = "serde", serde(default))]
    pub start: Real,
}

/// One tilt keyframe (see [`MotionDef::tilt`]).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct TiltKeyDef {
    /// s; in (0, 3600], after the keyframe before it.
    pub time: Real,
    /// °, counter-clockwise; range [−180, 180]; reached from the one
    /// before at no more than 720°/s.
    pub tilt_deg: Real,
}

/// Fastest translation of a container's motion, m/s.
pub const MAX_MOTION_SPEED: Real = 20.0;
/// Most tilt keyframes of one container's motion.
pub const MAX_TILT_KEYS: usize = 256;

impl MotionDef {
    /// Checks it for the container at `field` whose tilt at t = 0 is
    /// `tilt_deg`.
    pub fn validate(&self, field: &str, tilt_deg: Real) -> Result<(), DefError> {
        if let Some(o) = &self.oscillation {
            let f = format!("{field}.oscillation");
            fields::OSCILLATION_AMPLITUDE.check_pair_at(&format!("{f}.amplitude"), o.amplitude)?;
            fields::OSCILLATION_PERIOD.check_at(&format!("{f}.period"), o.period)?;
            fields::OSCILLATION_START.check_at(&format!("{f}.start"), o.start)?;
            let a = Vec2::new(o.amplitude[0], o.amplitude[1]).length();
            let speed = core::f64::consts::TAU as Real * a / o.period;
            if speed > MAX_MOTION_SPEED {
                return Err(err(
                    format!("{f}.period"),
                    format!(
                        "{} s with an amplitude of {a} m moves the container at up to {speed:.3} m/s, more than {MAX_MOTION_SPEED} m/s",
                        o.period
                    ),
                ));
            }
        }
        check_count(
            &format!("{field}.tilt"),
            self.tilt.len(),
            MAX_TILT_KEYS,
            "keyframes",
        )?;
        let (mut t0, mut a0) = (0.0, tilt_deg);
        for (k, key) in self.tilt.iter().enumerate() {
            let f = format!("{field}.tilt[{k}]");
            fields::TILT_KEY_TIME.check_at(&format!("{f}.time"), key.time)?;
            fields::TILT_KEY_TILT.check_at(&format!("{f}.tilt_deg"), key.tilt_deg)?;
            if key.time <= t0 {
                return Err(err(
                    format!("{f}.time"),
                    format!(
                        "{} s is not after the keyframe before it ({t0} s)",
                        key.time
                    ),
                ));
            }
            let rate = (key.tilt_deg - a0).abs() / (key.time - t0);
            if rate > 720.0 {
                return Err(err(
                    format!("{f}.tilt_deg"),
                    format!(
                        "{}° at {} s turns the container at {rate:.1}°/s, more than 720°/s",
                        key.tilt_deg, key.time
                    ),
                ));
            }
            (t0, a0) = (key.time, key.tilt_deg);
        }
        Ok(())
    }

    /// The largest displacement of its oscillation, m.
    pub fn reach(&self) -> Real {
        self.oscillation
            .as_ref()
            .map_or(0.0, |o| Vec2::new(o.amplitude[0], o.amplitude[1]).length())
    }
}

/// A container: a preset `shape` or an `outline` polygon, in its local
/// frame, placed at `position`, tilted and scaled. Closed outlines hold the
/// fluid inside; open ones keep it on the left of travel from the first
/// vertex to the last.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ContainerDef {
    /// A preset; exactly one of `shape` and `outline` is given.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub shape: Option<ShapeDef>,
    /// Vertices in the local frame, m (with the default pose, the world).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    pub outline: Vec<[Real; 2]>,
    /// Default true. A preset with `closed: false` has no lid (its top edge).
    #[cfg_attr(feature = "serde", serde(default = "default_true"))]
    pub closed: bool,
    /// Where the local origin is, m. Default [0, 0].
    #[cfg_attr(feature = "serde", serde(default))]
    pub position: [Real; 2],
    /// Tilt, degrees counter-clockwise about the local origin. Default 0;
    /// range [−180, 180].
    #[cfg_attr(feature = "serde", serde(default))]
    pub tilt_deg: Real,
    /// Scale of the local outline. Default 1; range [0.5, 2].
    #[cfg_attr(feature = "serde", serde(default = "default_one"))]
    pub scale: Real,
    /// Fastest tilt while running, degrees/s. Default 90; range [1, 720].
    #[cfg_attr(feature = "serde", serde(default = "default_tilt_rate"))]
    pub tilt_rate_deg: Real,
    /// Openings in the walls.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    pub outlets: Vec<OutletDef>,
    /// Pressure probes in the local frame, m.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    pub probes: Vec<[Real; 2]>,
    /// Edges of the `outline` that slide along themselves (containers given
    /// by an outline only).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    pub sliding_walls: Vec<SlidingWallDef>,
    /// Its motion over time. Default none.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub motion: Option<MotionDef>,
}

#[cfg(feature = "serde")]
fn default_true() -> bool {
    true
}
#[cfg(feature = "serde")]
fn default_one() -> Real {
    1.0
}
#[cfg(feature = "serde")]
fn default_tilt_rate() -> Real {
    90.0
}

impl Default for ContainerDef {
    fn default() -> Self {
        ContainerDef {
            shape: None,
            outline: Vec::new(),
            closed: true,
            position: [0.0, 0.0],
            tilt_deg: 0.0,
            scale: 1.0,
            tilt_rate_deg: 90.0,
            outlets: Vec::new(),
            probes: Vec::new(),
            sliding_walls: Vec::new(),
            motion: None,
        }
    }
}

impl ContainerDef {
    /// Axis-aligned closed box, in world coordinates.
    pub fn rect(min: [Real; 2], max: [Real; 2]) -> Self {
        ContainerDef {
            outline: vec![min, [max[0], min[1]], max, [min[0], max[1]]],
            ..ContainerDef::default()
        }
    }
    /// A preset placed with its middle at `position`.
    pub fn preset(shape: ShapeDef, position: [Real; 2]) -> Self {
        ContainerDef {
            shape: Some(shape),
            position,
            ..ContainerDef::default()
        }
    }
    /// Local vertices, m: the preset's (without its lid if open) or the
    /// outline's.
    pub fn local_outline(&self) -> Vec<Vec2> {
        match &self.shape {
            Some(s) => {
                let mut v = shape::preset_outline(s);
                if !self.closed {
                    // Presets end with the lid's two corners (top right, top
                    // left); without the lid the polyline runs from the top
                    // left corner round to the top right, fluid on its left.
                    let top_left = v.pop().unwrap_or(Vec2::ZERO);
                    v.insert(0, top_left);
                }
                v
            }
            None => self.vertices_local(),
        }
    }
    fn vertices_local(&self) -> Vec<Vec2> {
        self.outline.iter().map(|p| Vec2::new(p[0], p[1])).collect()
    }
    /// The starting pose.
    pub fn pose(&self) -> shape::Pose {
        shape::Pose {
            position: Vec2::new(self.position[0], self.position[1]),
            angle: self.tilt_deg.to_radians(),
            scale: self.scale,
        }
    }
    /// Outlets, the preset's own (the cone's opening) included.
    pub fn all_outlets(&self) -> Vec<OutletDef> {
        let mut o = self
            .shape
            .as_ref()
            .map(shape::preset_outlets)
            .unwrap_or_default();
        o.extend(self.outlets.iter().cloned());
        o
    }
    /// World vertices at the starting pose.
    pub fn vertices(&self) -> Vec<Vec2> {
        let pose = self.pose();
        self.local_outline()
            .into_iter()
            .map(|p| pose.apply(p))
            .collect()
    }

    fn validate_shape(&self, field: &str, dx: Real) -> Result<(), DefError> {
        let pos = |name: &str, v: Real| {
            check_range(&format!("{field}.shape.{name}"), v, 4.0 * dx, 1e3, "m")
        };
        match (&self.shape, self.outline.is_empty()) {
            (Some(_), false) => {
                return Err(err(field, "give either `shape` or `outline`, not both"))
            }
            (None, true) => return Err(err(field, "needs a `shape` or an `outline`")),
            (None, false) => return Ok(()),
            (Some(_), true) => {}
        }
        match *self.shape.as_ref().expect("checked above") {
            ShapeDef::Rect { width, height } | ShapeDef::Cylinder { width, height, .. } => {
                pos("width", width)?;
                pos("height", height)?;
            }
            ShapeDef::Cone {
                top_width,
                bottom_width,
                height,
                opening,
            } => {
                pos("top_width", top_width)?;
                pos("height", height)?;
                check_range(
                    &format!("{field}.shape.bottom_width"),
                    bottom_width,
                    0.0,
                    1e3,
                    "m",
                )?;
                if bottom_width < 2.0 * dx {
                    return Err(err(
                        format!("{field}.shape.bottom_width"),
                        format!(
                            "{bottom_width} m is narrower than two particle spacings ({} m)",
                            2.0 * dx
                        ),
                    ));
                }
                check_range(
                    &format!("{field}.shape.opening"),
                    opening,
                    0.0,
                    bottom_width,
                    "m",
                )?;
                if opening > 0.0 && opening < dx {
                    return Err(err(
                        format!("{field}.shape.opening"),
                        format!("{opening} m is narrower than one particle spacing ({dx} m): use 0 for no opening"),
                    ));
                }
            }
            ShapeDef::Ramp {
                width,
                height,
                length,
                angle_deg,
            } => {
                pos("width", width)?;
                pos("height", height)?;
                pos("length", length)?;
                check_range(
                    &format!("{field}.shape.angle_deg"),
                    angle_deg,
                    5.0,
                    80.0,
                    "°",
                )?;
                let t = angle_deg.to_radians();
                if length * t.cos_p() >= width - 2.0 * dx || length * t.sin_p() >= height - 2.0 * dx
                {
                    return Err(err(
                        format!("{field}.shape.length"),
                        format!(
                            "a {length} m ramp at {angle_deg}° spans {:.3} m × {:.3} m and does not fit in the {width} m × {height} m basin",
                            length * t.cos_p(),
                            length * t.sin_p()
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Checks the container; `field` is its path, e.g. `containers[0]`.
    pub fn validate(&self, field: &str, dx: Real) -> Result<(), DefError> {
        check_count(
            &format!("{field}.outline"),
            self.outline.len(),
            MAX_OUTLINE_VERTICES,
            "vertices",
        )?;
        check_count(
            &format!("{field}.outlets"),
            self.outlets.len(),
            MAX_OUTLETS,
            "outlets",
        )?;
        check_count(
            &format!("{field}.probes"),
            self.probes.len(),
            MAX_PROBES,
            "probes",
        )?;
        self.validate_shape(field, dx)?;
        for (k, p) in self.outline.iter().enumerate() {
            for (a, &v) in p.iter().enumerate() {
                check_range(&format!("{field}.outline[{k}][{a}]"), v, -1e4, 1e4, "m")?;
            }
        }
        fields::CONTAINER_POSITION.check_pair_at(&format!("{field}.position"), self.position)?;
        fields::CONTAINER_TILT.check_at(&format!("{field}.tilt_deg"), self.tilt_deg)?;
        fields::CONTAINER_SCALE.check_at(&format!("{field}.scale"), self.scale)?;
        fields::CONTAINER_TILT_RATE
            .check_at(&format!("{field}.tilt_rate_deg"), self.tilt_rate_deg)?;
        let local = self.local_outline();
        let what = if self.shape.is_some() {
            "shape"
        } else {
            "outline"
        };
        let segs = outline_segments(&local, self.closed)
            .map_err(|e| err(format!("{field}.{what}"), e.to_string()))?;
        if self.closed {
            let area = crate::geometry::signed_area(&local).abs() * self.scale * self.scale;
            if area < 4.0 * dx * dx {
                return Err(err(
                    format!("{field}.{what}"),
                    "is smaller than a few particles",
                ));
            }
        }
        let perimeter: Real = segs.iter().map(|s| s.length()).sum();
        for (k, o) in self.all_outlets().iter().enumerate() {
            let f = format!("{field}.outlets[{k}]");
            fields::OUTLET_AT.check_pair_at(&format!("{f}.at"), o.at)?;
            check_range(&format!("{f}.width"), o.width, dx, 0.5 * perimeter, "m")?;
            let at = Vec2::new(o.at[0], o.at[1]);
            let d = segs
                .iter()
                .map(|s| (at - s.closest_point(at)).length())
                .fold(Real::INFINITY, Real::min);
            if d > dx {
                return Err(err(
                    format!("{f}.at"),
                    format!("({}, {}) m is {d:.4} m from the outline: an outlet must be on a wall (within one spacing, {dx} m)", o.at[0], o.at[1]),
                ));
            }
        }
        for (k, p) in self.probes.iter().enumerate() {
            fields::PROBES.check_pair_at(&format!("{field}.probes[{k}]"), *p)?;
            if self.closed && !crate::geometry::point_in_polygon(Vec2::new(p[0], p[1]), &local) {
                return Err(err(
                    format!("{field}.probes[{k}]"),
                    "is outside the container",
                ));
            }
        }
        self.validate_sliding_walls(field)?;
        if let Some(m) = &self.motion {
            m.validate(&format!("{field}.motion"), self.tilt_deg)?;
        }
        Ok(())
    }

    /// World bounds of everything it can cover: its outline at the starting
    /// pose, or, with a motion, every tilt about every point its
    /// oscillation reaches.
    pub fn swept_bounds(&self) -> (Vec2, Vec2) {
        match &self.motion {
            None => crate::geometry::bounds(self.vertices()),
            Some(m) => {
                let r = self
                    .local_outline()
                    .iter()
                    .fold(0.0 as Real, |r, p| r.max(p.length()))
                    * self.scale
                    + m.reach();
                let p = Vec2::new(self.position[0], self.position[1]);
                (p - Vec2::new(r, r), p + Vec2::new(r, r))
            }
        }
    }

    fn validate_sliding_walls(&self, field: &str) -> Result<(), DefError> {
        if self.sliding_walls.is_empty() {
            return Ok(());
        }
        if self.shape.is_some() {
            return Err(err(
                format!("{field}.sliding_walls"),
                "needs a container given by an `outline` (edge k runs from outline vertex k to k + 1), not a preset `shape`",
            ));
        }
        let n = self.outline.len();
        let edges = if self.closed { n } else { n.saturating_sub(1) };
        let mut seen = vec![false; edges];
        for (k, w) in self.sliding_walls.iter().enumerate() {
            let f = format!("{field}.sliding_walls[{k}]");
            if w.edge >= edges {
                return Err(err(
                    format!("{f}.edge"),
                    format!(
                        "is {}, but the outline has {edges} edges (0 to {})",
                        w.edge,
                        edges.saturating_sub(1)
                    ),
                ));
            }
            if core::mem::replace(&mut seen[w.edge], true) {
                return Err(err(
                    format!("{f}.edge"),
                    format!("edge {} slides twice", w.edge),
                ));
            }
            fields::SLIDING_SPEED.check_at(&format!("{f}.speed"), w.speed)?;
        }
        Ok(())
    }

    /// The sliding walls as local segments (in the outline's own vertex
    /// order) with their velocities along them, m/s.
    pub fn sliding_segments(&self) -> Vec<(crate::geometry::Segment, Vec2)> {
        let v = self.vertices_local();
        self.sliding_walls
            .iter()
            .filter(|w| self.shape.is_none() && w.edge < v.len())
            .map(|w| {
                let (a, b) = (v[w.edge], v[(w.edge + 1) % v.len()]);
                let t = (b - a) / (b - a).length();
                (crate::geometry::Segment { a, b }, t * w.speed)
            })
            .collect()
    }
}

/// A rectangle of fluid at rest, filled on a square lattice of `spacing`
/// with the first particle half a spacing in from `min`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct BlockDef {
    /// Lower-left corner, m.
    pub min: [Real; 2],
    /// Upper-right corner, m.
    pub max: [Real; 2],
}

/// A nozzle that pours a coherent stream: rows of particles across its
/// width, one row each time the previous one has moved a spacing away.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct EmitterDef {
    /// Centre of the nozzle exit, m. Must be inside a closed container.
    pub position: [Real; 2],
    /// Direction of the jet (any length > 0). Default straight down.
    #[cfg_attr(feature = "serde", serde(default = "default_down"))]
    pub direction: [Real; 2],
    /// Nozzle width, m; range [spacing, 10].
    pub width: Real,
    /// Exit speed, m/s; range [0.01, 50].
    pub speed: Real,
    /// Particles per second; range [0, 100000]. Must fit through the nozzle:
    /// rate ≤ (width/dx)·(speed/dx).
    pub rate: Real,
    /// Particles to pour in all, then stop (a measured pour: volume =
    /// total·dx²). Default: no limit but `max_particles`.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub total: Option<u32>,
}

#[cfg(feature = "serde")]
fn default_down() -> [Real; 2] {
    [0.0, -1.0]
}

impl EmitterDef {
    /// The most particles per second this nozzle can emit without placing
    /// particles closer than a spacing: full rows at speed/dx rows per second.
    pub fn max_rate(&self, dx: Real) -> Real {
        (self.width / dx).floor().max(1.0) * self.speed / dx
    }

    /// Checks the nozzle at particle spacing `dx`; `field` is its path,
    /// e.g. `emitters[0]`.
    pub fn validate(&self, field: &str, dx: Real) -> Result<(), DefError> {
        for a in 0..2 {
            check_range(
                &format!("{field}.position[{a}]"),
                self.position[a],
                -1e4,
                1e4,
                "m",
            )?;
            check_range(
                &format!("{field}.direction[{a}]"),
                self.direction[a],
                -1e4,
                1e4,
                "",
            )?;
        }
        if Vec2::new(self.direction[0], self.direction[1]).length() == 0.0 {
            return Err(err(format!("{field}.direction"), "must not be zero"));
        }
        check_range(&format!("{field}.width"), self.width, dx, 10.0, "m")?;
        fields::EMITTER_SPEED.check_at(&format!("{field}.speed"), self.speed)?;
        fields::EMITTER_RATE.check_at(&format!("{field}.rate"), self.rate)?;
        let max = self.max_rate(dx);
        if self.rate > max {
            return Err(err(
                format!("{field}.rate"),
                format!(
                    "{} particles/s do not fit through a {} m nozzle at {} m/s with spacing {} m (at most {:.1}/s): widen it or pour faster",
                    self.rate, self.width, self.speed, dx, max
                ),
            ));
        }
        Ok(())
    }
}

/// A whole scene.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct SceneDef {
    /// The address of the scene files' JSON Schema (`scene.schema.json`
    /// at the repository's root), for editors that check and complete
    /// scene files; not read otherwise.
    #[cfg_attr(
        feature = "serde",
        serde(rename = "$schema", skip_serializing_if = "Option::is_none")
    )]
    pub schema: Option<String>,
    /// Free text.
    pub name: String,
    /// The liquid (see [`FluidDef`]).
    pub fluid: FluidDef,
    /// The pressure solver and its time stepping (see [`SolverDef`]).
    pub solver: SolverDef,
    /// Gravity, m/s². Default [0, −9.81]; each component in [−100, 100].
    pub gravity: [Real; 2],
    /// Gravity is ramped up from zero over this time, s, as
    /// g(t) = g·½(1 + sin(π(t/T − ½))) (Adami et al. 2012, sec. 4.1): a
    /// liquid that starts at rest without its hydrostatic pressure then
    /// rings far less. Default 0 (full gravity from the start); range [0, 60].
    pub gravity_ramp: Real,
    /// Frame length, s: the unit of `World::step`. Default 1/60; range [1e-4, 0.1].
    pub frame_dt: Real,
    /// How long the runner simulates, s. Default 2; range (0, 3600].
    pub duration: Real,
    /// The containers (at least one; at most [`MAX_CONTAINERS`]).
    pub containers: Vec<ContainerDef>,
    /// Rectangles of liquid at rest at the start (particles on the
    /// lattice of the spacing).
    pub blocks: Vec<BlockDef>,
    /// Pouring nozzles.
    pub emitters: Vec<EmitterDef>,
    /// Rigid bodies that float and sink (at most 1000). Default none.
    pub bodies: Vec<BodyDef>,
    /// Particle capacity. Default: the particles of the blocks (emitters and
    /// bursts then add nothing); range [1, 4,000,000].
    pub max_particles: Option<u32>,
    /// Containers filled up to a level (`fill::FillDef`): any shape, where
    /// blocks would need a staircase. Default none; at most 64, none over
    /// a block or another fill.
    pub fills: Vec<fill::FillDef>,
    /// Blocks of any polygonal outline (`polygon::PolygonBlockDef`): a
    /// sloped or curved surface at the start, a pool of any shape. Default
    /// none; at most 64, none over a block, a fill or another polygon
    /// block.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Vec::is_empty"))]
    pub polygon_blocks: Vec<PolygonBlockDef>,
    /// Timed events (`EventDef`): explosions at given times. Default none;
    /// at most 1024.
    pub events: Vec<EventDef>,
    /// Wave gauges: world x positions, m, where the free-surface height is
    /// measured (`measure::surface_height`; `rill run` writes a column for
    /// each). Default none; at most 256, each in [−10⁴, 10⁴] m.
    pub gauges: Vec<Real>,
    /// Wind over the liquid's free surface. Default none.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub wind: Option<WindDef>,
    /// Periodic boundaries (see [`PeriodicDef`]). Default none.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub periodic: Option<PeriodicDef>,
}

/// Periodic axes: liquid that leaves through one end of a period comes in
/// through the other, and particles near one end are neighbours of those
/// near the other (the classic channel flows of Morris, Fox & Zhu 1997,
/// and an infinitely long tank). Walls that run along a periodic axis are
/// sampled once per period; an outline's edges at the period's ends are
/// not walls there, so a channel is two open outlines (floor and lid)
/// from one end to the other (`scenes/poiseuille.json`).
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct PeriodicDef {
    /// The period along x, `[x0, x1]` (world, m). Default none.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub x: Option<[Real; 2]>,
    /// The period along y, `[y0, y1]` (world, m). Default none.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub y: Option<[Real; 2]>,
}

/// Shortest period, in kernel supports: the neighbour search finds each
/// pair once, at its nearest image (`grid::Periodic`).
pub const MIN_PERIOD_SUPPORTS: Real = 4.0;

impl PeriodicDef {
    /// The periodic axes as the grid takes them: the lower ends and the
    /// periods (zero on an open axis), m.
    pub fn axes(&self) -> crate::grid::Periodic {
        let one = |a: Option<[Real; 2]>| a.map_or((0.0, 0.0), |[lo, hi]| (lo, hi - lo));
        let ((x0, lx), (y0, ly)) = (one(self.x), one(self.y));
        crate::grid::Periodic {
            lo: Vec2::new(x0, y0),
            len: Vec2::new(lx, ly),
        }
    }

    /// Checks it against the rest of `scene` (validated before it).
    fn validate(&self, scene: &SceneDef) -> Result<(), DefError> {
        let dx = scene.fluid.spacing;
        let support = scene.fluid.support_ratio * dx;
        if self.x.is_none() && self.y.is_none() {
            return Err(err("periodic", "names neither axis: give x, y or both"));
        }
        let checks = [
            (&fields::PERIODIC_X, self.x, 0),
            (&fields::PERIODIC_Y, self.y, 1),
        ];
        for (field, axis, a) in checks {
            let Some([lo, hi]) = axis else { continue };
            field.check_pair_at(field.path, [lo, hi])?;
            let len = hi - lo;
            if len < MIN_PERIOD_SUPPORTS * support {
                return Err(err(
                    field.path,
                    format!(
                        "a period of {len} m is shorter than {MIN_PERIOD_SUPPORTS} kernel supports ({} m)",
                        MIN_PERIOD_SUPPORTS * support
                    ),
                ));
            }
            let cells = len / dx;
            if (cells - cells.round()).abs() > 1e-3 {
                return Err(err(
                    field.path,
                    format!(
                        "a period of {len} m is {cells:.4} spacings: it must be a whole number of \
                         them, so that the lattice continues across the seam"
                    ),
                ));
            }
            let name = ["x", "y"][a];
            let inside = |v: Real| v >= lo - 1e-6 * len.max(1.0) && v <= hi + 1e-6 * len.max(1.0);
            for (i, c) in scene.containers.iter().enumerate() {
                let f = format!("containers[{i}]");
                if c.motion.is_some() || c.tilt_deg != 0.0 || c.scale != 1.0 {
                    return Err(err(
                        f,
                        "is moved, tilted or scaled: with periodic boundaries the walls must stay \
                         as sampled (tilt 0, scale 1, no motion)",
                    ));
                }
                let (clo, chi) = c.swept_bounds();
                let (clo, chi) = if a == 0 {
                    (clo.x, chi.x)
                } else {
                    (clo.y, chi.y)
                };
                if !inside(clo) || !inside(chi) {
                    return Err(err(
                        f,
                        format!(
                            "reaches {name} = [{clo}, {chi}] m, beyond the period [{lo}, {hi}] m"
                        ),
                    ));
                }
            }
            for (i, b) in scene.blocks.iter().enumerate() {
                if !inside(b.min[a]) || !inside(b.max[a]) {
                    return Err(err(
                        format!("blocks[{i}]"),
                        format!(
                            "spans {name} = [{}, {}] m, beyond the period [{lo}, {hi}] m",
                            b.min[a], b.max[a]
                        ),
                    ));
                }
            }
        }
        if !scene.bodies.is_empty() {
            return Err(err(
                "bodies",
                "rigid bodies are not supported with periodic boundaries (the rigid-body engine \
                 does not wrap them across the seam)",
            ));
        }
        if scene.solver.coarse_projection {
            return Err(err(
                "solver.coarse_projection",
                "the coarse projection's grid is not periodic: turn it off with periodic boundaries",
            ));
        }
        Ok(())
    }
}

/// Air moving over the liquid: a stress τ = ρ_air C_D |U − v|(U − v) on
/// its free surface (the bulk aerodynamic formula for wind stress on
/// water; e.g. Large & Pond 1981, J. Phys. Oceanogr. 11, whose C_D is
/// about 1.2e-3 for 4–11 m/s at 10 m height), U the air's velocity and v
/// the liquid's. See `force::wind`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct WindDef {
    /// The air's velocity U, m/s; each component in [−100, 100].
    pub velocity: [Real; 2],
    /// Drag coefficient C_D; default 1.3e-3 (wind over water); range
    /// [0, 10] (a game may want far more than the sea's).
    #[cfg_attr(feature = "serde", serde(default = "default_wind_drag"))]
    pub drag_coefficient: Real,
    /// Air density ρ_air, kg/m³; default 1.2; range [0, 100].
    #[cfg_attr(feature = "serde", serde(default = "default_air_density"))]
    pub air_density: Real,
}

/// [`WindDef::drag_coefficient`]'s default.
pub const DEFAULT_WIND_DRAG: Real = 1.3e-3;
/// [`WindDef::air_density`]'s default, kg/m³.
pub const DEFAULT_AIR_DENSITY: Real = 1.2;

#[cfg(feature = "serde")]
fn default_wind_drag() -> Real {
    DEFAULT_WIND_DRAG
}
#[cfg(feature = "serde")]
fn default_air_density() -> Real {
    DEFAULT_AIR_DENSITY
}

impl WindDef {
    /// A wind of velocity `velocity` m/s with the default drag and air.
    pub fn new(velocity: [Real; 2]) -> Self {
        WindDef {
            velocity,
            drag_coefficient: DEFAULT_WIND_DRAG,
            air_density: DEFAULT_AIR_DENSITY,
        }
    }

    /// Checks the ranges; `field` is its path (`wind`).
    pub fn validate(&self, field: &str) -> Result<(), DefError> {
        fields::WIND_VELOCITY.check_pair_at(&format!("{field}.velocity"), self.velocity)?;
        fields::WIND_DRAG.check_at(&format!("{field}.drag_coefficient"), self.drag_coefficient)?;
        fields::WIND_AIR_DENSITY.check_at(&format!("{field}.air_density"), self.air_density)
    }
}

impl Default for SceneDef {
    fn default() -> Self {
        SceneDef {
            schema: None,
            name: String::new(),
            fluid: FluidDef::default(),
            solver: SolverDef::default(),
            gravity: [0.0, -9.81],
            gravity_ramp: 0.0,
            frame_dt: 1.0 / 60.0,
            duration: 2.0,
            containers: Vec::new(),
            blocks: Vec::new(),
            emitters: Vec::new(),
            bodies: Vec::new(),
            max_particles: None,
            fills: Vec::new(),
            polygon_blocks: Vec::new(),
            events: Vec::new(),
            gauges: Vec::new(),
            wind: None,
            periodic: None,
        }
    }
}

/// Most vertices of one container's outline. Its validation tests every
/// pair of segments for crossings (O(n²)): at this cap that takes a few
/// milliseconds; a 100,000-vertex outline hung `rill check`.
pub const MAX_OUTLINE_VERTICES: usize = 1024;

/// Most containers, blocks, nozzles in a scene, and outlets and probes in a
/// container: far more than a scene needs, few enough that validating them
/// (each block's particles are checked against the containers) stays
/// bounded. A million blocks took minutes before the particle cap was seen.
pub const MAX_CONTAINERS: usize = 64;
/// See [`MAX_CONTAINERS`].
pub const MAX_BLOCKS: usize = 1024;
/// See [`MAX_CONTAINERS`].
pub const MAX_EMITTERS: usize = 64;
/// See [`MAX_CONTAINERS`].
pub const MAX_OUTLETS: usize = 64;
/// See [`MAX_CONTAINERS`].
pub const MAX_PROBES: usize = 256;
/// See [`MAX_CONTAINERS`].
pub const MAX_GAUGES: usize = 256;
/// See [`MAX_CONTAINERS`].
pub const MAX_FILLS: usize = 64;
/// See [`MAX_CONTAINERS`].
pub const MAX_EVENTS: usize = 1024;
/// See [`MAX_CONTAINERS`].
pub const MAX_POLYGON_BLOCKS: usize = 64;

/// An explosion: a radial impulse `impulse` N·s per metre of depth, shared
/// by the particles within `radius` m of `position` (world m) with weights
/// 1 − r/radius, so that Σ m·Δv·r̂ = impulse (`World::explode`).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ExplosionDef {
    /// Centre, world m; each coordinate in [−10⁴, 10⁴].
    pub position: [Real; 2],
    /// N·s per metre of depth; (0, 10⁴].
    pub impulse: Real,
    /// m; (0, 10].
    pub radius: Real,
}

/// Something that happens at a time of the run: the first frame whose
/// interval [t, t + frame_dt) holds `time` applies it before its substeps.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct EventDef {
    /// Simulated time, s; [0, 3600].
    pub time: Real,
    /// The explosion that happens then.
    pub explosion: ExplosionDef,
}

impl ExplosionDef {
    /// Checks the values (not the liquid they act on), naming `field`.
    pub fn validate(&self, field: &str) -> Result<(), DefError> {
        fields::EXPLOSION_POSITION.check_pair_at(&format!("{field}.position"), self.position)?;
        fields::EXPLOSION_IMPULSE.check_at(&format!("{field}.impulse"), self.impulse)?;
        fields::EXPLOSION_RADIUS.check_at(&format!("{field}.radius"), self.radius)
    }
}

/// Do the boxes [a0, a1] and [b0, b1] overlap by more than `tol` on both
/// axes (boxes that only meet edge to edge do not)?
fn boxes_overlap(a: ([Real; 2], [Real; 2]), b: ([Real; 2], [Real; 2]), tol: Real) -> bool {
    (0..2).all(|k| a.0[k] < b.1[k] - tol && b.0[k] < a.1[k] - tol)
}

/// Checks a closed outline written as `[x, y]` pairs (`field` names the
/// list): 3 to `max` vertices, each coordinate finite and within ±`limit`
/// m, no edge crossing another. Returns it as points. Polygon blocks and
/// polygonal bodies are both checked here.
pub(crate) fn check_polygon(
    field: &str,
    vertices: &[[Real; 2]],
    max: usize,
    limit: Real,
) -> Result<Vec<Vec2>, DefError> {
    if !(3..=max).contains(&vertices.len()) {
        return Err(err(
            field,
            format!("needs 3 to {max} vertices, got {}", vertices.len()),
        ));
    }
    for (k, p) in vertices.iter().enumerate() {
        for (a, &c) in p.iter().enumerate() {
            check_range(&format!("{field}[{k}][{a}]"), c, -limit, limit, "m")?;
        }
    }
    let v: Vec<Vec2> = vertices.iter().map(|p| Vec2::new(p[0], p[1])).collect();
    outline_segments(&v, true).map_err(|e| err(field, e.to_string()))?;
    Ok(v)
}

/// Refuses a list longer than `max`, before anything proportional to it runs.
/// [`check_range`] on each component of a vector: `field[0]`, `field[1]`.
pub(crate) fn check_components(
    field: &str,
    v: [Real; 2],
    lo: Real,
    hi: Real,
    unit: &str,
) -> Result<(), DefError> {
    for (a, &c) in v.iter().enumerate() {
        check_range(&format!("{field}[{a}]"), c, lo, hi, unit)?;
    }
    Ok(())
}

fn check_count(field: &str, n: usize, max: usize, what: &str) -> Result<(), DefError> {
    if n > max {
        return Err(err(field, format!("{n} {what}, at most {max}")));
    }
    Ok(())
}

/// Hard cap on particles: the largest world rill will allocate.
pub const MAX_PARTICLES: u32 = 4_000_000;

/// Hard cap on neighbour-grid cells (4096²).
pub const MAX_GRID_CELLS: u64 = 1 << 24;

/// Cells of the neighbour grid over [lo, hi], with cells of
/// support / `GRID_SPLIT` and its margin of 10 cells on each axis.
pub fn grid_cells(lo: Vec2, hi: Vec2, support: Real) -> f64 {
    let cell = support / crate::grid::GRID_SPLIT as Real;
    ((hi.x - lo.x) / cell + 10.0) as f64 * ((hi.y - lo.y) / cell + 10.0) as f64
}

/// Refuses a neighbour grid over `[lo, hi]` (cells one `support` wide, plus
/// the margins) that would not fit in memory.
pub fn check_grid_size(
    field: &str,
    lo: Vec2,
    hi: Vec2,
    support: Real,
    spacing: Real,
) -> Result<(), DefError> {
    let cells = grid_cells(lo, hi, support);
    if cells > MAX_GRID_CELLS as f64 {
        return Err(err(
            field,
            format!(
                "span {:.3} m × {:.3} m, {:.0} grid cells at spacing {} m (at most {MAX_GRID_CELLS}): use a coarser spacing or smaller containers",
                hi.x - lo.x,
                hi.y - lo.y,
                cells,
                spacing
            ),
        ));
    }
    Ok(())
}

impl BlockDef {
    /// Lattice points of the block at spacing `dx`.
    pub fn lattice(&self, dx: Real) -> impl Iterator<Item = Vec2> + '_ {
        let nx = ((self.max[0] - self.min[0]) / dx + 1e-3).floor().max(0.0) as usize;
        let ny = ((self.max[1] - self.min[1]) / dx + 1e-3).floor().max(0.0) as usize;
        (0..ny).flat_map(move |j| {
            (0..nx).map(move |i| {
                Vec2::new(
                    self.min[0] + (i as Real + 0.5) * dx,
                    self.min[1] + (j as Real + 0.5) * dx,
                )
            })
        })
    }
    /// How many particles the block holds at spacing `dx`.
    pub fn count(&self, dx: Real) -> u64 {
        let nx = ((self.max[0] - self.min[0]) / dx + 1e-3).floor().max(0.0) as u64;
        let ny = ((self.max[1] - self.min[1]) / dx + 1e-3).floor().max(0.0) as u64;
        nx * ny
    }
}

impl SceneDef {
    /// Particles the blocks, fills and polygon blocks create.
    pub fn initial_particles(&self) -> u64 {
        self.block_particles() + self.fill_sites().len() as u64 + self.polygon_sites().len() as u64
    }

    /// The particles of the polygon blocks (at valid ones: call after
    /// [`SceneDef::validate`]), m.
    pub fn polygon_sites(&self) -> Vec<Vec2> {
        let dx = self.fluid.spacing;
        self.polygon_blocks
            .iter()
            .flat_map(|b| b.lattice(dx))
            .collect()
    }

    /// Particles the blocks create (counted, not laid out).
    pub fn block_particles(&self) -> u64 {
        self.blocks
            .iter()
            .map(|b| b.count(self.fluid.spacing))
            .sum()
    }

    /// The particles of the fills (at valid fills: call after
    /// [`SceneDef::validate`]), m.
    pub fn fill_sites(&self) -> Vec<Vec2> {
        self.fills
            .iter()
            .filter_map(|f| {
                let c = self.containers.get(f.container as usize)?;
                Some(f.lattice(&c.vertices(), self.fluid.spacing))
            })
            .flatten()
            .collect()
    }

    /// Gravity magnitude, m/s².
    pub fn gravity_magnitude(&self) -> Real {
        Vec2::new(self.gravity[0], self.gravity[1]).length()
    }

    /// Checks every field; the first problem found is returned.
    pub fn validate(&self) -> Result<(), DefError> {
        let f = &self.fluid;
        fields::SPACING.check(f.spacing)?;
        fields::REST_DENSITY.check(f.rest_density)?;
        fields::VISCOSITY.check(f.viscosity)?;
        fields::SUPPORT_RATIO.check(f.support_ratio)?;
        if self.solver.method == SolverMethod::Dfsph {
            let hi = dfsph_max_support_ratio(f.kernel);
            if f.support_ratio > hi {
                return Err(err(
                    "fluid.support_ratio",
                    format!(
                        "{} spacings is more than {hi} spacings, the largest the dfsph solver \
                         holds with the {} kernel: with more neighbours its Jacobi solve \
                         overshoots and the liquid swells or collapses (use a smaller \
                         support or \"wcsph\")",
                        f.support_ratio,
                        f.kernel.name()
                    ),
                ));
            }
        }
        fields::ARTIFICIAL_VISCOSITY.check(f.artificial_viscosity)?;
        fields::WALL_ARTIFICIAL_VISCOSITY.check(f.wall_artificial_viscosity)?;
        let s = &self.solver;
        if let Some(c) = s.sound_speed {
            fields::SOUND_SPEED.check(c)?;
        }
        if let Some(c) = s.cfl {
            fields::CFL.check(c)?;
        }
        fields::MAX_DT.check(s.max_dt)?;
        fields::DENSITY_TOLERANCE.check(s.density_tolerance)?;
        fields::DIVERGENCE_TOLERANCE.check(s.divergence_tolerance)?;
        fields::MAX_ITERATIONS.check_integer(s.max_iterations)?;
        fields::SUBSTEPS.check_integer(s.substeps)?;
        fields::ITERATIONS.check_integer(s.iterations)?;
        fields::TENSILE_N.check_integer(s.tensile_n)?;
        fields::CFM.check(s.cfm)?;
        fields::TENSILE_K.check(s.tensile_k)?;
        fields::TENSILE_DQ.check(s.tensile_dq)?;
        fields::VORTICITY.check(s.vorticity)?;
        fields::GRAVITY.check_pair(self.gravity)?;
        fields::GRAVITY_RAMP.check(self.gravity_ramp)?;
        fields::FRAME_DT.check(self.frame_dt)?;
        fields::DURATION.check(self.duration)?;
        if self.containers.is_empty() {
            return Err(err("containers", "at least one container is needed"));
        }
        check_count(
            "containers",
            self.containers.len(),
            MAX_CONTAINERS,
            "containers",
        )?;
        check_count("blocks", self.blocks.len(), MAX_BLOCKS, "blocks")?;
        check_count("emitters", self.emitters.len(), MAX_EMITTERS, "emitters")?;
        check_count("gauges", self.gauges.len(), MAX_GAUGES, "gauges")?;
        for (k, &x) in self.gauges.iter().enumerate() {
            fields::GAUGES.check_at(&format!("gauges[{k}]"), x)?;
        }
        if let Some(w) = &self.wind {
            w.validate("wind")?;
        }
        for (i, c) in self.containers.iter().enumerate() {
            c.validate(&format!("containers[{i}]"), f.spacing)?;
        }
        // The neighbour grid covers the containers with cells one kernel
        // support wide; refuse a world whose grid would not fit in memory.
        let (lo, hi) = self.containers_bounds();
        check_grid_size("containers", lo, hi, f.support_ratio * f.spacing, f.spacing)?;
        for (i, b) in self.blocks.iter().enumerate() {
            fields::BLOCK_MIN.check_pair_at(&format!("blocks[{i}].min"), b.min)?;
            fields::BLOCK_MAX.check_pair_at(&format!("blocks[{i}].max"), b.max)?;
            for a in 0..2 {
                if b.max[a] <= b.min[a] {
                    return Err(err(
                        format!("blocks[{i}]"),
                        "max must be greater than min on both axes",
                    ));
                }
            }
            if b.count(f.spacing) == 0 {
                return Err(err(
                    format!("blocks[{i}]"),
                    "is thinner than one particle spacing",
                ));
            }
        }
        check_count("events", self.events.len(), MAX_EVENTS, "events")?;
        for (k, e) in self.events.iter().enumerate() {
            fields::EVENT_TIME.check_at(&format!("events[{k}].time"), e.time)?;
            e.explosion.validate(&format!("events[{k}].explosion"))?;
        }
        // The particle cap before anything that visits the particles: the
        // blocks' count first, then each fill's as it is laid out (once).
        let mut n = self.block_particles();
        if n > MAX_PARTICLES as u64 {
            return Err(err(
                "blocks",
                format!("would create {n} particles, more than {MAX_PARTICLES}"),
            ));
        }
        check_count("fills", self.fills.len(), MAX_FILLS, "fills")?;
        for (k, fl) in self.fills.iter().enumerate() {
            let field = format!("fills[{k}]");
            n += fl.validate(&field, self, MAX_PARTICLES as u64 - n)? as u64;
            // One source of liquid per region: a fill over a block or
            // another fill would stack particles (as overlapping blocks).
            let region = |f: &fill::FillDef| {
                let (lo, hi) = f.extent(self);
                ([lo.x, lo.y], [hi.x, hi.y])
            };
            let here = region(fl);
            let over = |b: ([Real; 2], [Real; 2])| boxes_overlap(here, b, 0.0);
            if let Some(i) = self.blocks.iter().position(|b| over((b.min, b.max))) {
                return Err(err(
                    field,
                    format!("overlaps blocks[{i}]: their particles would sit on the same sites"),
                ));
            }
            if let Some(i) = self.fills[..k].iter().position(|g| over(region(g))) {
                return Err(err(
                    field,
                    format!("overlaps fills[{i}]: their particles would sit on the same sites"),
                ));
            }
        }
        check_count(
            "polygon_blocks",
            self.polygon_blocks.len(),
            MAX_POLYGON_BLOCKS,
            "polygon blocks",
        )?;
        for (k, b) in self.polygon_blocks.iter().enumerate() {
            let field = format!("polygon_blocks[{k}]");
            let sites = b.validate(&field, self, MAX_PARTICLES as u64 - n)?;
            polygon::check_overlaps(self, k, &sites, f.spacing)?;
            n += sites.len() as u64;
        }
        // Overlapping blocks would put particles on the same lattice sites
        // (ten copies of the dam-break block started with 8.4e6 J/m of
        // kinetic energy in the first frame, against 4.9).
        let tol = 1e-3 * f.spacing;
        for (i, a) in self.blocks.iter().enumerate() {
            for (j, b) in self.blocks.iter().enumerate().skip(i + 1) {
                if boxes_overlap((a.min, a.max), (b.min, b.max), tol) {
                    return Err(err(
                        format!("blocks[{j}]"),
                        format!(
                            "overlaps blocks[{i}]: their particles would sit on the same sites; \
                             make them meet edge to edge or use one block"
                        ),
                    ));
                }
            }
        }
        for (i, b) in self.blocks.iter().enumerate() {
            // Every particle must start inside a closed container and on the
            // fluid side of every wall segment near it; with periodic
            // boundaries, between open walls will do (a channel's floor and
            // lid).
            let periodic = self.periodic.is_some();
            if let Some(p) = b.lattice(f.spacing).find(|&p| {
                !(self.inside_some_container(p) || (periodic && self.inside_open_walls(p)))
            }) {
                let what = if periodic {
                    "outside every closed container and not on the liquid's side of every open one"
                } else {
                    "outside every closed container"
                };
                return Err(err(
                    format!("blocks[{i}]"),
                    format!("particle at ({:.4}, {:.4}) m is {what}", p.x, p.y),
                ));
            }
        }
        for (i, e) in self.emitters.iter().enumerate() {
            let field = format!("emitters[{i}]");
            e.validate(&field, f.spacing)?;
            let p = Vec2::new(e.position[0], e.position[1]);
            if !self.inside_some_container(p) {
                return Err(err(
                    format!("{field}.position"),
                    "is outside every closed container",
                ));
            }
            // The whole exit inside: a nozzle wider than its container was
            // accepted and poured nothing (its rows were refused at the wall).
            let across = Vec2::new(e.direction[0], e.direction[1])
                .normalized_or_zero()
                .perp()
                * (0.5 * e.width);
            if let Some(end) = [p - across, p + across]
                .into_iter()
                .find(|&q| !self.inside_some_container(q))
            {
                return Err(err(
                    format!("{field}.width"),
                    format!(
                        "a {} m nozzle at ({}, {}) m reaches ({:.4}, {:.4}) m, outside every closed container",
                        e.width, e.position[0], e.position[1], end.x, end.y
                    ),
                ));
            }
        }
        if let Some(p) = &self.periodic {
            p.validate(self)?;
        }
        body::validate_bodies(self)?;
        if let Some(m) = self.max_particles {
            if !(1..=MAX_PARTICLES).contains(&m) {
                return Err(err(
                    "max_particles",
                    format!("{m} is out of range [1, {MAX_PARTICLES}]"),
                ));
            }
            if (m as u64) < n {
                return Err(err(
                    "max_particles",
                    format!("{m} is less than the {n} particles of the blocks, fills and polygon blocks"),
                ));
            }
        }
        Ok(())
    }

    /// Bounding box of the containers at their starting poses, m.
    pub fn containers_bounds(&self) -> (Vec2, Vec2) {
        crate::geometry::bounds(self.containers.iter().flat_map(|c| {
            let (lo, hi) = c.swept_bounds();
            [lo, hi]
        }))
    }

    /// Is the point `p` (world, m) on the liquid's side (the left of
    /// travel) of every open container, as the walls' sampling decides it
    /// (`geometry::nearest_edge_side`), with at least one open container?
    pub fn inside_open_walls(&self, p: Vec2) -> bool {
        let mut open = self.containers.iter().filter(|c| !c.closed).peekable();
        open.peek().is_some()
            && open.all(|c| {
                let v = c.vertices();
                let edges = v
                    .windows(2)
                    .map(|w| crate::geometry::Segment { a: w[0], b: w[1] });
                crate::geometry::nearest_edge_side(edges, p) > 0.0
            })
    }

    /// Is the point `p` (world, m) inside one of the containers?
    pub fn inside_some_container(&self, p: Vec2) -> bool {
        self.containers
            .iter()
            .filter(|c| c.closed)
            .any(|c| crate::geometry::point_in_polygon(p, &c.vertices()))
    }
}

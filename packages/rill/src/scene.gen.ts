// Generated from scene.schema.json by web/scripts/scene-types.ts (npm run scene-types); do not edit.
// The types of a rill scene file: its fields, units, ranges and defaults are those of
// crates/rill/src/def/fields.rs.

/**
 * A preset container shape, in its local frame: centred on the middle of
 * its bounding box, floor down. Named in scene files, e.g.
 * `"shape": {"rect": {"width": 0.3, "height": 0.4}}`. Lengths in m.
 */
export type ShapeDef =
  | {
      rect: {
        /**
         * Inner height, m; as the width.
         */
        height: number;
        /**
         * Inner width, m; at least 4 spacings, at most 1000.
         */
        width: number;
      };
    }
  | {
      cylinder: {
        /**
         * Height, m; as the width.
         */
        height: number;
        /**
         * A half-round bottom (true, default) or a flat one.
         */
        round_bottom?: boolean;
        /**
         * Diameter, m; at least 4 spacings, at most 1000.
         */
        width: number;
      };
    }
  | {
      cone: {
        /**
         * Width at the bottom, m; at least 2 spacings.
         */
        bottom_width: number;
        /**
         * Height, m; at least 4 spacings, at most 1000.
         */
        height: number;
        /**
         * Width of the hole in the bottom, m: 0 (closed, default), or
         * from one spacing to `bottom_width`.
         */
        opening?: number;
        /**
         * Width at the top, m; at least 4 spacings, at most 1000.
         */
        top_width: number;
      };
    }
  | {
      ramp: {
        /**
         * The ramp's angle above the floor, degrees; [5, 80].
         */
        angle_deg: number;
        /**
         * Height of the basin, m; as the width.
         */
        height: number;
        /**
         * Length of the ramp along its slope, m; it must fit in the basin
         * with two spacings to spare.
         */
        length: number;
        /**
         * Width of the basin, m; at least 4 spacings, at most 1000.
         */
        width: number;
      };
    };

/**
 * A rill scene file: containers, liquid, solver, emitters, bodies and events. Generated from the scene fields' table (crates/rill/src/def/fields.rs).
 */
export interface RillScene {
  /**
   * The address of scene.schema.json, for editors; ignored. Default: none.
   */
  $schema?: string | null;
  /**
   * Rectangles of liquid at rest at the start (particles on the
   * lattice of the spacing).
   */
  blocks?: BlockDef[];
  /**
   * Rigid bodies that float and sink (at most 1000). Default none.
   */
  bodies?: BodyDef[];
  /**
   * 1 to 64 containers.
   */
  containers?: ContainerDef[];
  /**
   * How long rill run runs. Unit: s. Range: [1e-6, 3600]. Default: 2.
   */
  duration?: number;
  /**
   * Pouring nozzles.
   */
  emitters?: EmitterDef[];
  /**
   * Timed events (`EventDef`): explosions at given times. Default none;
   * at most 1024.
   */
  events?: EventDef[];
  /**
   * Containers filled up to a level (`fill::FillDef`): any shape, where
   * blocks would need a staircase. Default none; at most 64, none over
   * a block or another fill.
   */
  fills?: FillDef[];
  fluid?: FluidDef;
  /**
   * One frame: what a step advances. Unit: s. Range: [1e-4, 0.1]. Default: 1/60.
   */
  frame_dt?: number;
  /**
   * Wave gauges: world x positions, m, where the free-surface height is
   * measured (`measure::surface_height`; `rill run` writes a column for
   * each). Default none; at most 256, each in [−10⁴, 10⁴] m.
   */
  gauges?: number[];
  /**
   * The acceleration of gravity. Unit: m/s². Range: each in [−100, 100]. Default: [0, -9.81].
   *
   * @minItems 2
   * @maxItems 2
   */
  gravity?: [number, number];
  /**
   * Gravity ramps up from zero over this time as g·½(1 + sin(π(t/T − ½))) (Adami et al. 2012), so that liquid starting without its hydrostatic pressure rings less (0: full gravity from the start). Unit: s. Range: [0, 60]. Default: 0.
   */
  gravity_ramp?: number;
  /**
   * And at least those particles; the blocks, fills and polygon blocks together at most 4,000,000 (a fill that goes over is refused at its level, a polygon block at its vertices). Range: [1, 4,000,000]. Default: particles of the blocks, fills and polygon blocks.
   */
  max_particles?: number | null;
  /**
   * A title, any text. Default: empty.
   */
  name?: string;
  /**
   * Periodic boundaries (see [`PeriodicDef`]). Default none.
   */
  periodic?: PeriodicDef | null;
  /**
   * Blocks of any polygonal outline (`polygon::PolygonBlockDef`): a
   * sloped or curved surface at the start, a pool of any shape. Default
   * none; at most 64, none over a block, a fill or another polygon
   * block.
   */
  polygon_blocks?: PolygonBlockDef[];
  solver?: SolverDef;
  /**
   * Wind over the liquid's free surface. Default none.
   */
  wind?: WindDef | null;
}
/**
 * A rectangle of fluid at rest, filled on a square lattice of `spacing`
 * with the first particle half a spacing in from `min`.
 */
export interface BlockDef {
  /**
   * Its upper-right corner, above and right of min. Unit: m. Range: each in [−10⁴, 10⁴].
   *
   * @minItems 2
   * @maxItems 2
   */
  max: [number, number];
  /**
   * A block of liquid's lower-left corner, inside a closed container; blocks may meet edge to edge but not overlap. Unit: m. Range: each in [−10⁴, 10⁴].
   *
   * @minItems 2
   * @maxItems 2
   */
  min: [number, number];
}
/**
 * A rigid body: floats, sinks and is pushed by the liquid, and pushes it
 * (two-way coupled), collides with the walls and the other bodies.
 */
export interface BodyDef {
  /**
   * counter-clockwise. Unit: °. Range: [−180, 180]. Default: 0.
   */
  angle_deg?: number;
  /**
   * counter-clockwise. Unit: °/s. Range: [−3600, 3600]. Default: 0.
   */
  angular_velocity_deg?: number;
  /**
   * Mass per metre of depth = density × area. Unit: kg/m³. Range: [1, 20000].
   */
  density: number;
  /**
   * Moved by another rigid-body engine (below); not with a motion. Range: true, false. Default: false.
   */
  external?: boolean;
  /**
   * Coulomb coefficient against walls and bodies. Range: [0, 10]. Default: 0.5.
   */
  friction?: number;
  /**
   * Oscillation (amplitude m, period s, start s) and tilt keyframes (time s, tilt_deg °), as a container's motion; makes the body kinematic (below); velocity and angular_velocity_deg must be 0; {} holds it still. Default: none.
   */
  motion?: MotionDef | null;
  /**
   * Where the centre of mass (centroid) starts; for a polygon, where its local origin is put. Unit: m. Range: each in [−10⁴, 10⁴].
   *
   * @minItems 2
   * @maxItems 2
   */
  position: [number, number];
  /**
   * Against walls and bodies. Range: [0, 1]. Default: 0.
   */
  restitution?: number;
  /**
   * Its outline.
   */
  shape:
    | {
        box: {
          /**
           * [4 dx, 100]. Unit: m.
           */
          height: number;
          /**
           * [4 dx, 100]. Unit: m.
           */
          width: number;
        };
      }
    | {
        ball: {
          /**
           * [2 dx, 50]. Unit: m.
           */
          radius: number;
        };
      }
    | {
        polygon: {
          /**
           * 3 to 64 vertices, not self-intersecting, convex or not; a convex one at least 4 dx across in every direction, a concave one at least 4 dx thick everywhere (vertex to facing edge, through the polygon); coordinates in [−100, 100]. Unit: m, local frame.
           */
          vertices: [number, number][];
        };
      };
  /**
   * Of the centre of mass. Unit: m/s. Range: each in [−100, 100]. Default: [0, 0].
   *
   * @minItems 2
   * @maxItems 2
   */
  velocity?: [number, number];
}
/**
 * A container's motion as a function of time (forced sloshing, a tilt and
 * back): the walls move with it and the liquid follows through their
 * pressure. A container with a motion is not posed by hand
 * (`World::set_container_pose` refuses it).
 */
export interface MotionDef {
  /**
   * A translation x(t) = position + A·sin(2π(t − start)/period).
   */
  oscillation?: OscillationDef | null;
  /**
   * Tilt keyframes, in time order, the tilt interpolated linearly
   * between them, from the container's `tilt_deg` at t = 0 to the first
   * and held after the last.
   */
  tilt?: TiltKeyDef[];
}
/**
 * A sinusoidal translation (see [`MotionDef::oscillation`]).
 */
export interface OscillationDef {
  /**
   * The container moves as x(t) = position + A·sin(2π(t − start)/period) from start on, peak speed 2π|A|/period ≤ 20 m/s; its walls carry the velocity; used by scenes/forced-sloshing.json. Unit: m. Range: each in [−10, 10].
   *
   * @minItems 2
   * @maxItems 2
   */
  amplitude: [number, number];
  /**
   * The oscillation's period. Unit: s. Range: [0.01, 3600].
   */
  period: number;
  /**
   * When the oscillation starts. Unit: s. Range: [0, 3600]. Default: 0.
   */
  start?: number;
}
/**
 * One tilt keyframe (see [`MotionDef::tilt`]).
 */
export interface TiltKeyDef {
  /**
   * The keyframe's tilt. Unit: °. Range: [−180, 180].
   */
  tilt_deg: number;
  /**
   * Tilt keyframes, interpolated linearly from the container's tilt_deg at t = 0 and held after the last: times increasing, at most 720°/s between keyframes, at most 256. A container with a motion is not posed by hand (World::set_container_pose refuses it). Unit: s. Range: [0, 3600].
   */
  time: number;
}
/**
 * A container: a preset `shape` or an `outline` polygon, in its local
 * frame, placed at `position`, tilted and scaled. Closed outlines hold the
 * fluid inside; open ones keep it on the left of travel from the first
 * vertex to the last.
 */
export interface ContainerDef {
  /**
   * Open outlines keep the fluid on their left; an open preset has no lid. Range: true, false. Default: true.
   */
  closed?: boolean;
  /**
   * Its motion over time. Default none.
   */
  motion?: MotionDef | null;
  /**
   * Openings in the walls.
   */
  outlets?: OutletDef[];
  /**
   * Instead of shape: 3–1,024 vertices (closed), no self-intersection, coordinates in [−10⁴, 10⁴]. Unit: m.
   */
  outline?: [number, number][];
  /**
   * Where the local origin (a preset's middle) is. Unit: m. Range: each in [−10⁴, 10⁴]. Default: [0, 0].
   *
   * @minItems 2
   * @maxItems 2
   */
  position?: [number, number];
  /**
   * Pressure probes in the local frame, m.
   */
  probes?: [number, number][];
  /**
   * Change while running with World::set_container_pose. Range: [0.5, 2]. Default: 1.
   */
  scale?: number;
  /**
   * {"rect": {width, height}}, {"cylinder": {width, height, round_bottom}}, {"cone": {top_width, bottom_width, height, opening}}, {"ramp": {width, height, length, angle_deg}}; sizes ≥ 4 dx; ramp angle [5, 80]° and it must fit in the basin. Unit: name and sizes, m.
   */
  shape?: ShapeDef | null;
  /**
   * Edges of the `outline` that slide along themselves (containers given
   * by an outline only).
   */
  sliding_walls?: SlidingWallDef[];
  /**
   * counter-clockwise; change while running with World::set_container_pose. Unit: °. Range: [−180, 180]. Default: 0.
   */
  tilt_deg?: number;
  /**
   * How fast a tilt is carried out. Unit: °/s. Range: [1, 720]. Default: 90.
   */
  tilt_rate_deg?: number;
}
/**
 * An opening in a container's wall (a drain or a slot): particles pass
 * through it, and the ones that leave the domain are removed and counted
 * as outflow.
 */
export interface OutletDef {
  /**
   * Within one spacing of the outline. Unit: m (local). Range: each in [−10⁴, 10⁴].
   *
   * @minItems 2
   * @maxItems 2
   */
  at: [number, number];
  /**
   * A closed outlet is a wall; World::set_outlet while running. Range: true, false. Default: true.
   */
  open?: boolean;
  /**
   * [dx, half the outline]. Unit: m.
   */
  width: number;
}
/**
 * A wall that slides along itself at a prescribed speed without moving
 * (a conveyor belt, the lid of a driven cavity, the moving plate of
 * Couette flow): its boundary particles carry the velocity, the outline
 * stays where it is.
 */
export interface SlidingWallDef {
  /**
   * A wall that slides along itself without moving (a belt, a cavity's lid, Couette's plate): edge k of the outline runs from vertex k to k + 1; outline containers only; each edge once; its wall particles (and a corner's, where equally near) carry the velocity; used by scenes/shear-cavity.json. Unit: index.
   */
  edge: number;
  /**
   * Along the edge's direction (turning with the tilt). Unit: m/s. Range: [−50, 50].
   */
  speed: number;
}
/**
 * A nozzle that pours a coherent stream: rows of particles across its
 * width, one row each time the previous one has moved a spacing away.
 */
export interface EmitterDef {
  /**
   * The direction of the jet, not zero. Range: each in [−10⁴, 10⁴]. Default: [0, -1].
   *
   * @minItems 2
   * @maxItems 2
   */
  direction?: [number, number];
  /**
   * The middle of a nozzle's exit: the whole exit (position ± width/2 across the direction) inside a closed container. Unit: m. Range: each in [−10⁴, 10⁴].
   *
   * @minItems 2
   * @maxItems 2
   */
  position: [number, number];
  /**
   * And rate ≤ (width/dx)(speed/dx). Unit: particles/s. Range: [0, 10⁵].
   */
  rate: number;
  /**
   * The jet's speed. Unit: m/s. Range: [0.01, 50].
   */
  speed: number;
  /**
   * Stop after pouring this many (volume = total·dx²). Unit: particles. Default: none.
   */
  total?: number | null;
  /**
   * [dx, 10]. Unit: m.
   */
  width: number;
}
/**
 * Something that happens at a time of the run: the first frame whose
 * interval [t, t + frame_dt) holds `time` applies it before its substeps.
 */
export interface EventDef {
  explosion: ExplosionDef;
  /**
   * Applied before the substeps of the frame whose [t, t + frame_dt) holds it; at most 1024 events. Unit: s. Range: [0, 3600].
   */
  time: number;
}
/**
 * The explosion that happens then.
 */
export interface ExplosionDef {
  /**
   * The radial momentum J it adds: the particles within the radius get Δv = J·w/(Σ m w) away from the centre, w = 1 − r/radius (World::explode, rill_explode); refused, with nothing changed and the run stopped with the event named, where a particle would get more than 50 m/s. Below the surface a nearly incompressible liquid takes most of it up as pressure; at the surface it throws up a splash (scenes/explosion.json: 5 N·s/m within 8 cm makes a 3.8 cm crater, 0.75 J/m). Unit: N·s/m. Range: (0, 10⁴].
   */
  impulse: number;
  /**
   * An explosion's centre. Unit: m. Range: each in [−10⁴, 10⁴].
   *
   * @minItems 2
   * @maxItems 2
   */
  position: [number, number];
  /**
   * How far it reaches. Unit: m. Range: (0, 10].
   */
  radius: number;
}
/**
 * Fills closed container `container` with liquid up to `level` m above
 * its lowest point (world y, at its starting pose).
 */
export interface FillDef {
  /**
   * A closed container. Unit: index.
   */
  container: number;
  /**
   * (0, its height], above its lowest point at its starting pose. The container's area below the level becomes particles on the lattice (the sites farthest from the walls, at least a quarter spacing from them, as many as area ÷ dx²; a rectangle's fill is the block from wall to wall); a fill over a block or another fill is refused; at most 64; used by scenes/cylinder-fill.json. Unit: m.
   */
  level: number;
}
/**
 * The liquid (see [`FluidDef`]).
 */
export interface FluidDef {
  /**
   * Monaghan α between liquid particles (damps WCSPH's pressure waves, and liquid settling at rest). Range: [0, 1]. Default: 0.1.
   */
  artificial_viscosity?: number;
  /**
   * The smoothing kernel. Range: cubic_spline, wendland_c2. Default: cubic_spline.
   */
  kernel?: 'cubic_spline' | 'wendland_c2';
  /**
   * ρ₀. Unit: kg/m³. Range: [1, 20000]. Default: 1000.
   */
  rest_density?: number;
  /**
   * The particle spacing dx: each particle stands for dx² of liquid. Unit: m. Range: [1e-4, 1]. Default: 0.02.
   */
  spacing?: number;
  /**
   * The kernel's support; with dfsph at most 2.6 (cubic spline) or 3.2 (Wendland C2): beyond, its Jacobi solve overshoots and the liquid swells or collapses. Unit: spacings. Range: [1.8, 4]. Default: 2.4.
   */
  support_ratio?: number;
  /**
   * Dynamic viscosity μ (water 0.001, honey about 10). Unit: Pa·s. Range: [0, 100]. Default: 0.001.
   */
  viscosity?: number;
  /**
   * The same against walls and bodies, where it acts as a friction, so kept small. Range: [0, 1]. Default: 0.02.
   */
  wall_artificial_viscosity?: number;
}
/**
 * Periodic axes: liquid that leaves through one end of a period comes in
 * through the other, and particles near one end are neighbours of those
 * near the other (the classic channel flows of Morris, Fox & Zhu 1997,
 * and an infinitely long tank). Walls that run along a periodic axis are
 * sampled once per period; an outline's edges at the period's ends are
 * not walls there, so a channel is two open outlines (floor and lid)
 * from one end to the other (`scenes/poiseuille.json`).
 */
export interface PeriodicDef {
  /**
   * [x0, x1]: liquid leaving at one end comes in at the other, and particles near one end are neighbours of those near the other; a whole number of spacings, at least 4 kernel supports; every container and block within it; containers not moved, tilted or scaled; no bodies, no coarse projection; used by scenes/poiseuille.json and scenes/couette.json. Unit: m (world). Range: each in [−10⁴, 10⁴]. Default: none.
   *
   * @minItems 2
   * @maxItems 2
   */
  x?: [number, number] | null;
  /**
   * [y0, y1], as periodic.x. Unit: m (world). Range: each in [−10⁴, 10⁴]. Default: none.
   *
   * @minItems 2
   * @maxItems 2
   */
  y?: [number, number] | null;
}
/**
 * A polygon of liquid at rest, laid out as a fill is
 * (`fill::FillDef::lattice`): lattice sites of the spacing from its
 * lowest and leftmost points, half a spacing in; as many as its area ÷
 * dx² (so the liquid has the polygon's volume), the farthest from its
 * edges, none nearer an edge than a quarter spacing.
 */
export interface PolygonBlockDef {
  /**
   * Liquid at rest in any outline (a sloped or curved surface at the start, a pool of any shape): 3–1,024 vertices, closed, not self-intersecting; laid out as a fill (lattice sites from its lower-left corner, as many as its area ÷ dx², none nearer its edges than a quarter spacing), every particle inside a closed container; none over a block, a fill or another polygon block (they may meet along an edge); at most 64; used by scenes/sloshing.json. Unit: m.
   */
  vertices: [number, number][];
}
/**
 * The pressure solver and its time stepping (see [`SolverDef`]).
 */
export interface SolverDef {
  /**
   * The CFL number λ of the substep's limit. Range: [0.01, 1]. Default: 0.25 (WCSPH, on h/(c₀+v)), 0.4 (DFSPH, on dx/v).
   */
  cfl?: number | null;
  /**
   * PBF's constraint-force mixing ε. Unit: fraction of bulk |∇C|². Range: [0, 100]. Default: 0.1.
   */
  cfm?: number;
  /**
   * PBF: project the predicted velocities on a grid of cells two spacings wide before the position solve, instead of the depth limit; skipped in scenes with rigid bodies; the app turns it on; see Benchmarks, "PBF's coarse projection". Range: true, false. Default: false.
   */
  coarse_projection?: boolean;
  /**
   * DFSPH's mean density error at which the density solve stops. Unit: fraction. Range: [1e-6, 0.1]. Default: 0.001.
   */
  density_tolerance?: number;
  /**
   * DFSPH's mean density change per substep at which the divergence solve stops. Unit: fraction per substep. Range: [1e-6, 0.1]. Default: 0.001.
   */
  divergence_tolerance?: number;
  /**
   * WCSPH's equation of state: linear P = c₀²(ρ − ρ₀), or tait. Range: linear, tait. Default: linear.
   */
  eos?: 'linear' | 'tait';
  /**
   * PBF's Jacobi iterations. Unit: per substep. Range: [1, 100]. Default: 4.
   */
  iterations?: number;
  /**
   * The longest substep of DFSPH and WCSPH. Unit: s. Range: [1e-6, 0.1]. Default: 1/120.
   */
  max_dt?: number;
  /**
   * DFSPH's most iterations per solve. Range: [1, 10,000]. Default: 100.
   */
  max_iterations?: number;
  /**
   * The pressure solver (pbf: Position Based Fluids). Range: dfsph, wcsph, pbf. Default: dfsph.
   */
  method?: 'dfsph' | 'wcsph' | 'pbf';
  /**
   * WCSPH's c₀. Unit: m/s. Range: [0.1, 2000]. Default: 10·v_ref, v_ref = √(2gH) of the tallest block or nozzle drop (PBF: v_ref, the artificial viscosity's signal speed).
   */
  sound_speed?: number | null;
  /**
   * PBF's substep is frame_dt / substeps, or shorter where the force limit dt ≤ 0.35 √(h/|g|) (0.25 for DFSPH and WCSPH) or, without coarse_projection, the depth limit dt ≤ 0.3 √iterations · h/√(|g| D) binds, D the liquid's depth. Unit: per frame. Range: [1, 20]. Default: 2.
   */
  substeps?: number;
  /**
   * s_corr's reference distance Δq. Unit: supports. Range: [0.05, 0.9]. Default: 0.2.
   */
  tensile_dq?: number;
  /**
   * PBF's artificial pressure s_corr, its strength k (0: off). Range: [0, 1]. Default: 0.
   */
  tensile_k?: number;
  /**
   * s_corr's exponent n. Range: [1, 8]. Default: 4.
   */
  tensile_n?: number;
  /**
   * How the laminar viscosity is integrated: explicit under the viscous limit dt ≤ h²/(8ν), implicit by a BiCGSTAB solve each substep, free of that limit (thick liquids: honey at 10 Pa·s runs at water's substeps), auto implicit where the viscous limit would be shorter than max_dt (PBF: frame_dt / substeps). Range: auto, explicit, implicit. Default: auto.
   */
  viscosity_solve?: 'auto' | 'explicit' | 'implicit';
  /**
   * PBF's vorticity confinement ε (0: off). Unit: m/s. Range: [0, 10]. Default: 0.
   */
  vorticity?: number;
}
/**
 * Air moving over the liquid: a stress τ = ρ_air C_D |U − v|(U − v) on
 * its free surface (the bulk aerodynamic formula for wind stress on
 * water; e.g. Large & Pond 1981, J. Phys. Oceanogr. 11, whose C_D is
 * about 1.2e-3 for 4–11 m/s at 10 m height), U the air's velocity and v
 * the liquid's. See `force::wind`.
 */
export interface WindDef {
  /**
   * ρ_air. Unit: kg/m³. Range: [0, 100]. Default: 1.2.
   */
  air_density?: number;
  /**
   * C_D; 1.3e-3 is the sea's (Large & Pond 1981), a game may want far more. Range: [0, 10]. Default: 0.0013.
   */
  drag_coefficient?: number;
  /**
   * Air over the liquid: the stress τ = ρ_air C_D |U − v|(U − v) on the free surface, where the colour field's gradient marks it (walls count as liquid there, so a wetted wall is not a surface); World::set_wind while running. Unit: m/s. Range: each in [−100, 100]. Default: none.
   *
   * @minItems 2
   * @maxItems 2
   */
  velocity: [number, number];
}

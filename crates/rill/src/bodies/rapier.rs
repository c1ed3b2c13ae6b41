//! [`RigidEngine`] on rapier2d (<https://rapier.rs>). Nothing of rapier's
//! outside this file.
//!
//! Bodies are dynamic rigid bodies with one collider of their exact shape
//! (cuboid, ball, convex polygon, or a concave polygon as a compound of its
//! triangles) and the body's density per unit area,
//! so rapier computes mass and inertia; they never sleep (the liquid's
//! force changes every substep) and use continuous collision detection
//! against fast impacts. Container walls are kinematic bodies carrying a
//! polyline of their wall segments (outlets left open), moved to the
//! container's pose each step, so bodies rest on floors, slide down ramps
//! and are pushed by tilting walls.

use super::engine::{BodyState, MassProperties, RigidEngine};
use crate::container::Pose;
use crate::def::body::{is_convex, triangulate, BodyDef, BodyShapeDef};
use crate::geometry::Segment;
use crate::math::{Real, Vec2};
use rapier2d::prelude as r;

fn v(p: Vec2) -> r::Vector {
    r::Vector::new(p.x, p.y)
}

/// One container's walls as rapier sees them.
struct Walls {
    body: r::RigidBodyHandle,
    collider: Option<r::ColliderHandle>,
    /// What the collider was built from (local segments and scale).
    segments: Vec<Segment>,
    scale: Real,
}

pub struct Rapier {
    /// Zero: gravity is in the velocities rill gives.
    gravity: r::Vector,
    params: r::IntegrationParameters,
    pipeline: r::PhysicsPipeline,
    islands: r::IslandManager,
    broad_phase: r::BroadPhaseBvh,
    narrow_phase: r::NarrowPhase,
    bodies: r::RigidBodySet,
    colliders: r::ColliderSet,
    impulse_joints: r::ImpulseJointSet,
    multibody_joints: r::MultibodyJointSet,
    soft_bodies: r::SoftBodySet,
    ccd: r::CCDSolver,
    handles: Vec<r::RigidBodyHandle>,
    /// Which bodies are moved by another engine (`BodyDef::external`).
    external: Vec<bool>,
    walls: Vec<Walls>,
}

impl Rapier {
    /// An empty world for particles of `spacing` m: rapier's length unit
    /// (its contact tolerances scale with it) is 50 spacings, 1 m at the
    /// default spacing of 2 cm.
    pub fn new(spacing: Real) -> Rapier {
        let params = r::IntegrationParameters {
            length_unit: 50.0 * spacing,
            ..r::IntegrationParameters::default()
        };
        Rapier {
            gravity: r::Vector::ZERO,
            params,
            pipeline: r::PhysicsPipeline::new(),
            islands: r::IslandManager::new(),
            broad_phase: r::BroadPhaseBvh::new(),
            narrow_phase: r::NarrowPhase::new(),
            bodies: r::RigidBodySet::new(),
            colliders: r::ColliderSet::new(),
            impulse_joints: r::ImpulseJointSet::new(),
            multibody_joints: r::MultibodyJointSet::new(),
            soft_bodies: r::SoftBodySet::new(),
            ccd: r::CCDSolver::new(),
            handles: Vec::new(),
            external: Vec::new(),
            walls: Vec::new(),
        }
    }

    fn wall_collider(&mut self, k: usize) {
        let w = &mut self.walls[k];
        if let Some(c) = w.collider.take() {
            self.colliders.remove(
                c,
                &mut self.islands,
                &mut self.bodies,
                &mut self.soft_bodies,
                false,
            );
        }
        if w.segments.is_empty() {
            return;
        }
        let mut vertices = Vec::with_capacity(2 * w.segments.len());
        let mut indices = Vec::with_capacity(w.segments.len());
        for s in &w.segments {
            let i = vertices.len() as u32;
            vertices.push(v(s.a * w.scale));
            vertices.push(v(s.b * w.scale));
            indices.push([i, i + 1]);
        }
        let c = r::ColliderBuilder::polyline(vertices, Some(indices)).friction(0.5);
        w.collider = Some(
            self.colliders
                .insert_with_parent(c, w.body, &mut self.bodies),
        );
    }
}

fn rapier_pose(p: &Pose) -> r::Pose {
    r::Pose::new(v(p.position), p.angle)
}

impl RigidEngine for Rapier {
    fn add_body(&mut self, def: &BodyDef, outline: &[Vec2], s: BodyState) -> MassProperties {
        // A body with a prescribed motion, or moved by another engine, is
        // kinematic: it moves by the velocities it is given and pushes the
        // dynamic ones.
        let kinematic = def.motion.is_some() || def.external;
        let builder = if kinematic {
            r::RigidBodyBuilder::kinematic_velocity_based()
        } else {
            r::RigidBodyBuilder::dynamic()
        };
        let body = builder
            .translation(v(s.position))
            .rotation(s.angle)
            .linvel(v(s.velocity))
            .angvel(s.omega)
            .can_sleep(false)
            .ccd_enabled(true)
            .build();
        let h = self.bodies.insert(body);
        let builder = match &def.shape {
            BodyShapeDef::Box { width, height } => {
                r::ColliderBuilder::cuboid(0.5 * width, 0.5 * height)
            }
            BodyShapeDef::Ball { radius } => r::ColliderBuilder::ball(*radius),
            BodyShapeDef::Polygon { .. } if is_convex(outline) => {
                let pts: Vec<r::Vector> = outline.iter().map(|p| v(*p)).collect();
                // Validated convex with a positive width: the hull exists.
                r::ColliderBuilder::convex_polyline(pts.clone())
                    .or_else(|| r::ColliderBuilder::convex_hull(&pts))
                    .unwrap_or_else(|| r::ColliderBuilder::ball(1e-3))
            }
            BodyShapeDef::Polygon { .. } => {
                // Concave: a compound of its ear-clipped triangles, exact,
                // so rapier's mass and inertia are the polygon's (an
                // approximate convex decomposition would cover part of a
                // hull's hollow).
                let parts: Vec<(r::Pose, r::SharedShape)> = triangulate(outline)
                    .into_iter()
                    .map(|[a, b, c]| {
                        let t =
                            r::SharedShape::triangle(v(outline[a]), v(outline[b]), v(outline[c]));
                        (r::Pose::IDENTITY, t)
                    })
                    .collect();
                r::ColliderBuilder::compound(parts)
            }
        };
        let c = builder
            .density(def.density)
            .friction(def.friction)
            .restitution(def.restitution);
        self.colliders.insert_with_parent(c, h, &mut self.bodies);
        self.handles.push(h);
        self.external.push(def.external);
        let mp = self.bodies[h].mass_properties().local_mprops;
        MassProperties {
            mass: mp.mass(),
            inertia: mp.principal_inertia(),
        }
    }

    fn set_container(&mut self, index: usize, pose: &Pose, walls: &[Segment]) {
        while self.walls.len() <= index {
            let b = self.bodies.insert(
                r::RigidBodyBuilder::kinematic_position_based()
                    .pose(rapier_pose(pose))
                    .build(),
            );
            self.walls.push(Walls {
                body: b,
                collider: None,
                segments: Vec::new(),
                scale: 0.0,
            });
        }
        let w = &mut self.walls[index];
        if w.segments.as_slice() != walls || w.scale != pose.scale {
            w.segments = walls.to_vec();
            w.scale = pose.scale;
            self.wall_collider(index);
        }
        let b = self.walls[index].body;
        self.bodies[b].set_next_kinematic_position(rapier_pose(pose));
    }

    fn step(&mut self, dt: Real, states: &[BodyState]) {
        self.params.dt = dt;
        for ((h, s), &k) in self.handles.iter().zip(states).zip(&self.external) {
            let b = &mut self.bodies[*h];
            if k {
                // rill sets an external body's pose (it may be placed
                // anywhere): the engine's copy starts from it.
                b.set_position(r::Pose::new(v(s.position), s.angle), true);
            }
            b.set_linvel(v(s.velocity), true);
            b.set_angvel(s.omega, true);
        }
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }

    fn state(&self, k: usize) -> BodyState {
        let b = &self.bodies[self.handles[k]];
        let c = b.center_of_mass();
        let lv = b.linvel();
        BodyState {
            position: Vec2::new(c.x, c.y),
            angle: b.rotation().angle(),
            velocity: Vec2::new(lv.x, lv.y),
            omega: b.angvel(),
        }
    }
}

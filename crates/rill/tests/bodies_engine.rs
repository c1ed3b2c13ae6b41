//! The rigid-body engine is injected: a world built with a factory of the
//! embedder's steps its bodies with that engine, and a factory that has no
//! engine makes a scene with bodies refused, with the field named.

use rill::bodies::engine::{BodyState, MassProperties, RigidEngine};
use rill::container::Pose;
use rill::geometry::Segment;
use rill::{BlockDef, BodyDef, ContainerDef, SceneDef, Vec2, World};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Steps taken by every [`FreeFlight`] engine.
static STEPS: AtomicUsize = AtomicUsize::new(0);

/// An engine with no contacts: bodies move with their velocities.
struct FreeFlight {
    states: Vec<BodyState>,
}

impl RigidEngine for FreeFlight {
    fn add_body(&mut self, def: &BodyDef, outline: &[Vec2], state: BodyState) -> MassProperties {
        let area = rill::geometry::signed_area(outline).abs();
        let mass = def.density * area;
        self.states.push(state);
        // A box's moment of inertia about its centre; enough for this test.
        MassProperties {
            mass,
            inertia: mass * area / 6.0,
        }
    }
    fn set_container(&mut self, _index: usize, _pose: &Pose, _walls: &[Segment]) {}
    fn step(&mut self, dt: f32, states: &[BodyState]) {
        STEPS.fetch_add(1, Ordering::Relaxed);
        for (s, given) in self.states.iter_mut().zip(states) {
            *s = *given;
            s.position += s.velocity * dt;
            s.angle += s.omega * dt;
        }
    }
    fn state(&self, k: usize) -> BodyState {
        self.states[k]
    }
}

fn free_flight(_spacing: f32) -> Option<Box<dyn RigidEngine>> {
    Some(Box::new(FreeFlight { states: Vec::new() }))
}

fn scene() -> SceneDef {
    let mut def = SceneDef::default();
    def.fluid.spacing = 0.01;
    def.gravity_ramp = 0.0;
    def.containers
        .push(ContainerDef::rect([0.0, 0.0], [0.6, 0.4]));
    def.blocks.push(BlockDef {
        min: [0.0, 0.0],
        max: [0.6, 0.1],
    });
    // Bottom 0.25 m: 0.15 m of air below it, free fall for 0.1 s.
    def.bodies.push(BodyDef::boxed(0.1, 0.1, 700.0, [0.3, 0.3]));
    def
}

#[test]
fn an_injected_engine_steps_the_bodies() {
    let def = scene();
    let mut w = World::builder(&def)
        .rigid_engine(free_flight)
        .build()
        .unwrap();
    let before = STEPS.load(Ordering::Relaxed);
    let t = 0.1;
    for _ in 0..6 {
        w.step_frame();
    }
    assert!(
        STEPS.load(Ordering::Relaxed) > before,
        "the injected engine was not stepped"
    );
    // Free fall from rest: ½ g t² = 0.049 m (the air's drag is nil here).
    let drop = 0.3 - w.bodies()[0].state.position.y;
    let expected = 0.5 * 9.81 * t * t;
    assert!(
        (drop - expected).abs() < 0.1 * expected,
        "fell {drop} m in {t} s, free fall gives {expected} m"
    );
}

#[test]
fn a_factory_without_an_engine_refuses_bodies() {
    let def = scene();
    match World::builder(&def).rigid_engine(|_| None).build() {
        Ok(_) => panic!("a scene with bodies was accepted without an engine"),
        Err(e) => assert_eq!(e.field, "bodies"),
    }
    // Without bodies the same factory is fine.
    let mut def = scene();
    def.bodies.clear();
    assert!(World::builder(&def).rigid_engine(|_| None).build().is_ok());
}

//! Same scene, same inputs, same build: bit-identical state, whatever the
//! number of threads.

mod common;
use rill::{SolverMethod, World};

fn hash_after(frames: usize, threads: usize) -> u64 {
    hash_of("dam-break.json", SolverMethod::Wcsph, 0.04, frames, threads)
}

/// State hash after `frames` frames of `scene` with `method`, on a pool of
/// `threads` threads.
fn hash_of(scene: &str, method: SolverMethod, spacing: f32, frames: usize, threads: usize) -> u64 {
    hash_with(scene, method, spacing, frames, threads, |_| {}).0
}

/// As [`hash_of`], with the scene changed by `edit` first; also returns
/// the implicit viscosity solve's iterations over the run.
fn hash_with(
    scene: &str,
    method: SolverMethod,
    spacing: f32,
    frames: usize,
    threads: usize,
    edit: impl Fn(&mut rill::SceneDef),
) -> (u64, u32) {
    let mut def = common::scene(scene);
    edit(&mut def);
    def.fluid.spacing = spacing;
    // A coarser spacing than the scene's: its nozzle must still be at
    // least three spacings wide for its rate to fit (EmitterDef::max_rate).
    for e in &mut def.emitters {
        e.width = e.width.max(3.0 * spacing);
    }
    def.solver.method = method;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut w = World::new(&def).unwrap();
        let mut iterations = 0;
        for _ in 0..frames {
            iterations += w.step_frame().viscosity_iterations;
        }
        (w.state_hash(), iterations)
    })
}

#[test]
fn state_hash_is_reproducible() {
    assert_eq!(hash_after(20, 1), hash_after(20, 1));
}

#[test]
fn one_and_many_threads_give_the_same_state() {
    assert_eq!(hash_after(20, 1), hash_after(20, 2));
    assert_eq!(hash_after(20, 1), hash_after(20, 3));
}

#[test]
fn dfsph_with_a_pour_is_bit_identical_for_any_thread_count() {
    // DFSPH's solves reduce errors across particles, and the nozzle adds
    // particles mid-frame: both must not depend on the thread count.
    let one = hash_of("pour-rect.json", SolverMethod::Dfsph, 0.015, 30, 1);
    assert_eq!(
        one,
        hash_of("pour-rect.json", SolverMethod::Dfsph, 0.015, 30, 2)
    );
    assert_eq!(
        one,
        hash_of("pour-rect.json", SolverMethod::Dfsph, 0.015, 30, 3)
    );
}

#[test]
fn pbf_with_a_pour_is_bit_identical_for_any_thread_count() {
    let one = hash_of("pour-rect.json", SolverMethod::Pbf, 0.015, 30, 1);
    for threads in [2, 3] {
        assert_eq!(
            one,
            hash_of("pour-rect.json", SolverMethod::Pbf, 0.015, 30, threads),
            "{threads} threads"
        );
    }
}

#[test]
fn implicit_viscosity_is_bit_identical_for_any_thread_count() {
    // Honey poured (10 Pa·s): the implicit viscosity solve's BiCGSTAB
    // reduces dot products across particles every iteration.
    for method in [SolverMethod::Dfsph, SolverMethod::Pbf] {
        let run = |threads| {
            hash_with("pour-rect.json", method, 0.015, 30, threads, |d| {
                d.fluid.viscosity = 10.0
            })
        };
        let (one, iterations) = run(1);
        assert!(iterations > 0, "{method:?}: the viscosity was not implicit");
        for threads in [2, 3] {
            assert_eq!(one, run(threads).0, "{method:?}, {threads} threads");
        }
    }
}

#[test]
fn periodic_channel_is_bit_identical_for_any_thread_count() {
    // Poiseuille flow through the periodic channel at 4,096 particles (four
    // work units), the seam crossed by the flow: wrapped positions and
    // lists across the seam, the same for any thread count.
    for method in [SolverMethod::Dfsph, SolverMethod::Wcsph, SolverMethod::Pbf] {
        let run = |threads| hash_with("poiseuille.json", method, 0.000625, 20, threads, |_| {});
        let one = run(1);
        for threads in [2, 3] {
            assert_eq!(one, run(threads), "{method:?}, {threads} threads");
        }
    }
}

#[test]
fn state_changes_when_the_simulation_runs() {
    // Guards against a hash that ignores the state.
    assert_ne!(hash_after(1, 1), hash_after(2, 1));
}

#[test]
fn tilting_and_draining_are_bit_identical_for_any_thread_count() {
    // Moving walls (re-sorted every substep), a scale change that samples
    // the walls anew, and particles removed at an outlet.
    let run = |threads: usize| {
        let def = common::scene("drain.json");
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut w = World::new(&def).unwrap();
            w.set_container_pose(0, 20.0, 1.1).unwrap();
            for _ in 0..15 {
                w.step_frame();
            }
            (w.state_hash(), w.flow().removed)
        })
    };
    let one = run(1);
    assert!(one.1 > 0, "the outlet drained nothing");
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}

#[test]
fn bodies_are_bit_identical_for_any_thread_count() {
    // The bodies' reactions are summed in particle order on one thread and
    // the rigid-body engine runs on one thread: the state of the liquid and
    // of the bodies (in the hash) must not depend on the thread count. 30
    // frames: the boxes fall into the water and the solves move them.
    for (method, frames) in [
        (SolverMethod::Dfsph, 30),
        (SolverMethod::Wcsph, 8),
        (SolverMethod::Pbf, 30),
    ] {
        let one = hash_of("floating-boxes.json", method, 0.015, frames, 1);
        for threads in [2, 3] {
            assert_eq!(
                one,
                hash_of("floating-boxes.json", method, 0.015, frames, threads),
                "{method:?}, {threads} threads"
            );
        }
    }
}

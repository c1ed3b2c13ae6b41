//! Same scene, same inputs, same build: bit-identical state, whatever the
//! number of threads.

mod common;
use rill::World;

fn hash_after(frames: usize, threads: usize) -> u64 {
    let mut def = common::scene("dam-break.json");
    def.fluid.spacing = 0.04;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut w = World::new(&def).unwrap();
        for _ in 0..frames {
            w.step_frame();
        }
        w.state_hash()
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
fn state_changes_when_the_simulation_runs() {
    // Guards against a hash that ignores the state.
    assert_ne!(hash_after(1, 1), hash_after(2, 1));
}

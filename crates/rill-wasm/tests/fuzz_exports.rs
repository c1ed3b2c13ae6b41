//! Property-based fuzz test of the WebAssembly exports (issue 16), called
//! natively as JavaScript calls them: random sequences of calls with live,
//! freed, twice-freed and made-up handles, buffers that were never
//! allocated or were freed, and arguments from NaN and ±∞ to 10³⁰. No call
//! may crash the process; every refusal leaves an error message; after
//! every call every live world holds no more particles than its capacity,
//! all of them at finite positions with finite velocities.
//!
//! 512 sequences (a few seconds) in `./test.sh`; a longer run on demand:
//!
//! ```sh
//! PROPTEST_CASES=5000 cargo test --release -p rill-wasm --test fuzz_exports
//! ```

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

/// Calls made, and steps of a live world that ran.
static CALLS: AtomicUsize = AtomicUsize::new(0);
static STEPPED: AtomicUsize = AtomicUsize::new(0);
use rill_wasm::bodies::*;
use rill_wasm::*;

const SCENES: [&str; 4] = [
    r#"{"fluid": {"spacing": 0.02}, "solver": {"method": "pbf"},
        "containers": [{"shape": {"rect": {"width": 0.3, "height": 0.4}}, "position": [0, 0.2],
            "outlets": [{"at": [0, -0.2], "width": 0.04, "open": false}], "probes": [[0, -0.15]]}],
        "blocks": [{"min": [-0.15, 0], "max": [0.14, 0.1]}],
        "emitters": [{"position": [0, 0.35], "direction": [0, -1], "width": 0.06, "speed": 1.0, "rate": 100}],
        "max_particles": 600}"#,
    r#"{"fluid": {"spacing": 0.04}, "solver": {"method": "dfsph"},
        "containers": [{"outline": [[0, 0], [1.2, 0], [1.2, 0.8], [0, 0.8]]}],
        "blocks": [{"min": [0, 0], "max": [1.2, 0.3]}],
        "bodies": [{"shape": {"box": {"width": 0.24, "height": 0.16}}, "density": 500, "position": [0.3, 0.5]}]}"#,
    r#"{"fluid": {"spacing": 0.05}, "solver": {"method": "wcsph"}, "containers": [{"shape": {"cone": {"top_width": 1, "bottom_width": 0.3, "height": 1}}}]}"#,
    r#"{"fluid": {"spacing": -1}}"#,
];

const BODIES: [&str; 4] = [
    r#"{"shape": {"box": {"width": 0.1, "height": 0.1}}, "density": 600, "position": [0, 0.3]}"#,
    r#"{"shape": {"ball": {"radius": 0.1}}, "density": 2000, "position": [0.6, 0.6]}"#,
    r#"{"shape": {"ball": {"radius": 1e30}}, "density": 1, "position": [0, 0]}"#,
    r#"{"shape": "#,
];

#[derive(Clone, Debug)]
enum Call {
    New(usize),
    /// `rill_world_new` over a pointer the module never handed out.
    NewForeign(usize, usize),
    /// `rill_free` of a pointer the module never handed out, or twice.
    Free(usize, usize),
    FreeWorld(u8),
    Step(u8, f32),
    Gravity(u8, f32, f32),
    Viscosity(u8, f32),
    Wind(u8, [f32; 3]),
    Burst(u8, f32, f32, f32),
    Explode(u8, [f32; 4]),
    Push(u8, [f32; 5]),
    Pose(u8, u32, f32, f32),
    Outlet(u8, u32, u32, i32, f32),
    Emitter(u8, u32, [f32; 7]),
    MaxParticles(u8, u32),
    AddBody(u8, usize),
    Drag(u8, u32, [f32; 4]),
    Release(u8, u32),
    ClearBodies(u8),
    Readouts(u8, u32, f32, f32),
}

fn real() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(f32::NAN),
        Just(f32::INFINITY),
        Just(f32::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(1e30),
        Just(-1e30),
        Just(1e-30),
        Just(1.0 / 60.0),
        -2.0..2.0f32,
        -200.0..200.0f32,
    ]
}

fn index() -> impl Strategy<Value = u32> {
    prop_oneof![Just(0u32), Just(1), Just(2), Just(u32::MAX), any::<u32>()]
}

fn call() -> impl Strategy<Value = Call> {
    let h = any::<u8>();
    prop_oneof![
        2 => (0..SCENES.len()).prop_map(Call::New),
        1 => (any::<usize>(), 0usize..4096).prop_map(|(p, n)| Call::NewForeign(p, n)),
        1 => (any::<usize>(), 0usize..4096).prop_map(|(p, n)| Call::Free(p, n)),
        1 => h.prop_map(Call::FreeWorld),
        6 => (h, prop_oneof![3 => 1e-4..0.05f32, 1 => real()]).prop_map(|(h, dt)| Call::Step(h, dt)),
        1 => (h, real(), real()).prop_map(|(h, x, y)| Call::Gravity(h, x, y)),
        1 => (h, real()).prop_map(|(h, m)| Call::Viscosity(h, m)),
        1 => (h, [real(), real(), real()]).prop_map(|(h, a)| Call::Wind(h, a)),
        1 => (h, real(), real(), real()).prop_map(|(h, x, y, r)| Call::Burst(h, x, y, r)),
        1 => (h, [real(), real(), real(), real(), real()]).prop_map(|(h, a)| Call::Push(h, a)),
        1 => (h, [real(), real(), real(), real()]).prop_map(|(h, a)| Call::Explode(h, a)),
        1 => (h, index(), real(), real()).prop_map(|(h, i, t, s)| Call::Pose(h, i, t, s)),
        1 => (h, index(), index(), -1i32..3, real()).prop_map(|(h, i, o, p, w)| Call::Outlet(h, i, o, p, w)),
        1 => (h, index(), [real(), real(), real(), real(), real(), real(), real()]).prop_map(|(h, i, a)| Call::Emitter(h, i, a)),
        1 => (h, prop_oneof![Just(0u32), Just(1), Just(100), Just(5000), Just(4_000_000), any::<u32>()]).prop_map(|(h, n)| Call::MaxParticles(h, n)),
        1 => (h, 0..BODIES.len()).prop_map(|(h, b)| Call::AddBody(h, b)),
        1 => (h, index(), [real(), real(), real(), real()]).prop_map(|(h, k, a)| Call::Drag(h, k, a)),
        1 => (h, index()).prop_map(|(h, k)| Call::Release(h, k)),
        1 => h.prop_map(Call::ClearBodies),
        2 => (h, index(), real(), real()).prop_map(|(h, i, x, y)| Call::Readouts(h, i, x, y)),
    ]
}

/// A readout export: handle and index in, 1 or 0 out.
type Readout = fn(WorldId, u32) -> i32;

/// Handles a call may use: live ones, freed ones, and made-up ones.
struct Handles {
    live: Vec<WorldId>,
    dead: Vec<WorldId>,
}

impl Handles {
    fn pick(&self, k: u8) -> WorldId {
        let all = self.live.len() + self.dead.len();
        let k = k as usize;
        match k % 8 {
            // A quarter of the calls get a made-up handle.
            0 => (k as u32).wrapping_mul(0x9e37_79b9),
            1 => 0,
            _ if all == 0 => k as u32,
            // Half the calls go to a live world, if there is one.
            2..=5 if !self.live.is_empty() => self.live[k % self.live.len()],
            _ => {
                let i = k % all;
                *self
                    .live
                    .get(i)
                    .unwrap_or_else(|| &self.dead[i - self.live.len()])
            }
        }
    }
}

fn error_len() -> usize {
    rill_last_error_len()
}

/// `ok` is false for a refusal: then the error text must say why.
fn refused_with_reason(ok: bool, what: &str) -> Result<(), TestCaseError> {
    prop_assert!(ok || error_len() > 0, "{} refused without a message", what);
    Ok(())
}

fn run(calls: &[Call]) -> Result<(), TestCaseError> {
    let mut hs = Handles {
        live: Vec::new(),
        dead: Vec::new(),
    };
    for c in calls {
        CALLS.fetch_add(1, Relaxed);
        clear_last_error();
        match *c {
            Call::New(s) => {
                let h = with_text(SCENES[s], |p, n| rill_world_new(p, n));
                refused_with_reason(h != 0, "rill_world_new")?;
                if h != 0 {
                    hs.live.push(h);
                }
            }
            Call::NewForeign(p, n) => {
                // Any address the module did not hand out: never read.
                let h = rill_world_new(p as *const u8, n);
                prop_assert_eq!(h, 0, "a world from a foreign buffer");
                refused_with_reason(false, "rill_world_new(foreign)")?;
            }
            Call::Free(p, n) => {
                prop_assert_eq!(rill_free(p as *mut u8, n), 0, "a foreign buffer freed");
                refused_with_reason(false, "rill_free(foreign)")?;
                let q = rill_alloc(n);
                prop_assert_eq!(rill_free(q, n), 1);
                clear_last_error();
                prop_assert_eq!(rill_free(q, n), 0, "a buffer freed twice");
                refused_with_reason(false, "rill_free(twice)")?;
            }
            Call::FreeWorld(k) => {
                let h = hs.pick(k);
                let live = hs.live.contains(&h);
                prop_assert_eq!(rill_world_free(h), i32::from(live), "freeing {:#x}", h);
                refused_with_reason(live, "rill_world_free")?;
                if live {
                    hs.live.retain(|&x| x != h);
                    hs.dead.push(h);
                }
            }
            Call::Step(k, dt) => {
                let h = hs.pick(k);
                // Steps long enough to take the test's time are refused by
                // range ([0, 1] s); the fuzz keeps to what it can afford.
                let dt = if dt.is_finite() && dt > 0.05 {
                    dt.min(0.05)
                } else {
                    dt
                };
                let ok = rill_step(h, dt) == 1;
                refused_with_reason(ok, "rill_step")?;
                prop_assert!(
                    !ok || hs.live.contains(&h),
                    "stepped {:#x}, not a live world",
                    h
                );
                if ok {
                    STEPPED.fetch_add(1, Relaxed);
                }
            }
            Call::Gravity(k, x, y) => {
                refused_with_reason(rill_set_gravity(hs.pick(k), x, y) == 1, "rill_set_gravity")?
            }
            Call::Viscosity(k, m) => {
                refused_with_reason(rill_set_viscosity(hs.pick(k), m) == 1, "rill_set_viscosity")?
            }
            Call::Wind(k, a) => refused_with_reason(
                rill_set_wind(hs.pick(k), a[0], a[1], a[2]) == 1,
                "rill_set_wind",
            )?,
            Call::Burst(k, x, y, r) => {
                refused_with_reason(rill_burst(hs.pick(k), x, y, r) >= 0, "rill_burst")?
            }
            Call::Explode(k, a) => refused_with_reason(
                rill_explode(hs.pick(k), a[0], a[1], a[2], a[3]) >= 0,
                "rill_explode",
            )?,
            Call::Push(k, a) => refused_with_reason(
                rill_push(hs.pick(k), a[0], a[1], a[2], a[3], a[4]) == 1,
                "rill_push",
            )?,
            Call::Pose(k, i, t, s) => refused_with_reason(
                rill_set_container_pose(hs.pick(k), i, t, s) == 1,
                "rill_set_container_pose",
            )?,
            Call::Outlet(k, i, o, p, w) => refused_with_reason(
                rill_set_outlet(hs.pick(k), i, o, p, w) == 1,
                "rill_set_outlet",
            )?,
            Call::Emitter(k, i, a) => refused_with_reason(
                rill_set_emitter(hs.pick(k), i, a[0], a[1], a[2], a[3], a[4], a[5], a[6]) == 1,
                "rill_set_emitter",
            )?,
            Call::MaxParticles(k, n) => refused_with_reason(
                rill_set_max_particles(hs.pick(k), n) == 1,
                "rill_set_max_particles",
            )?,
            Call::AddBody(k, b) => {
                let h = hs.pick(k);
                let r = with_text(BODIES[b], |p, n| rill_add_body(h, p, n));
                refused_with_reason(r >= 0, "rill_add_body")?;
            }
            Call::Drag(k, b, a) => refused_with_reason(
                rill_drag_body(hs.pick(k), b, a[0], a[1], a[2], a[3]) == 1,
                "rill_drag_body",
            )?,
            Call::Release(k, b) => {
                refused_with_reason(rill_release_body(hs.pick(k), b) == 1, "rill_release_body")?
            }
            Call::ClearBodies(k) => {
                refused_with_reason(rill_clear_bodies(hs.pick(k)) == 1, "rill_clear_bodies")?
            }
            Call::Readouts(k, i, x, y) => {
                let h = hs.pick(k);
                let _ = rill_pressure_at(h, x, y);
                let readouts: [(&str, Readout); 9] = [
                    ("rill_container_pose", |h, i| rill_container_pose(h, i)),
                    ("rill_container_outline", |h, i| {
                        rill_container_outline(h, i)
                    }),
                    ("rill_outlets", |h, i| rill_outlets(h, i)),
                    ("rill_fill_level", |h, i| rill_fill_level(h, i)),
                    ("rill_liquid_volume", |h, i| rill_liquid_volume(h, i)),
                    ("rill_probe_pressures", |h, i| rill_probe_pressures(h, i)),
                    ("rill_flow", |h, _| rill_flow(h)),
                    ("rill_state_hash", |h, _| rill_state_hash(h)),
                    ("rill_domain", |h, _| rill_domain(h)),
                ];
                for (what, f) in readouts {
                    clear_last_error();
                    refused_with_reason(f(h, i) == 1, what)?;
                }
                let n = rill_out_len(h) as usize;
                prop_assert!(n == 0 || !rill_out(h).is_null());
                let _ = (rill_body_outline(h, i), rill_body_outline_len(h, i));
            }
        }
        for &h in &hs.live {
            let (n, cap) = (scalars(h).count as usize, scalars(h).capacity as usize);
            prop_assert!(n <= cap, "{} particles over the capacity {}", n, cap);
            if n > 0 {
                // SAFETY: positions and velocities hold 2·count f32.
                let (x, v) = unsafe {
                    (
                        std::slice::from_raw_parts(rill_positions(h), 2 * n),
                        std::slice::from_raw_parts(rill_velocities(h), 2 * n),
                    )
                };
                prop_assert!(
                    x.iter().chain(v).all(|a| a.is_finite()),
                    "not finite after {:?}",
                    c
                );
            }
        }
    }
    for h in hs.live {
        prop_assert_eq!(rill_world_free(h), 1);
    }
    Ok(())
}

/// Cases: `PROPTEST_CASES` or 512.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(512)
}

#[test]
fn random_calls_are_refused_or_keep_every_world_finite() {
    // A failing case is saved under proptest-regressions/ and replayed first.
    let config = Config {
        source_file: Some(file!()),
        ..Config::with_cases(cases())
    };
    let mut runner = TestRunner::new(config);
    let strategy = prop::collection::vec(call(), 1..40);
    runner
        .run(&strategy, |calls| run(&calls))
        .unwrap_or_else(|e| panic!("{e}"));
    // Sequences that never step a live world would test only the
    // refusals: at least one call in forty must have stepped one (about
    // one in sixteen does).
    let (steps, calls) = (STEPPED.load(Relaxed), CALLS.load(Relaxed));
    eprintln!("{calls} calls, {steps} steps of a live world");
    assert!(
        40 * steps >= calls,
        "only {steps} of {calls} calls stepped a world"
    );
}

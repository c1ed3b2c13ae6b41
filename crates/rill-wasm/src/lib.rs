//! C-ABI export layer of rill for WebAssembly (`wasm32-unknown-unknown`).
//!
//! No wasm-bindgen: every export is a plain `extern "C"` function on numbers
//! and pointers into the module's linear memory, so the JavaScript side is a
//! few typed-array views (see `web/src/worker/engine.ts`).
//!
//! Conventions:
//! - A world is a pointer to a [`Handle`] returned by [`rill_world_new`];
//!   null means failure.
//! - Calls that can fail return `1` for success and `0` for failure (or a
//!   count, with `-1` for failure). The reason is then the UTF-8 text at
//!   [`rill_last_error_ptr`] / [`rill_last_error_len`], e.g.
//!   `gravity[1]: -1000 m/s² is out of range [-100, 100] m/s²`. A failed call
//!   changes nothing.
//! - Per-particle data is never passed call by call: [`rill_positions`],
//!   [`rill_velocities`] and [`rill_densities`] point at the engine's own
//!   arrays (`2·count` interleaved `f32` x, y for the vectors, which works
//!   because `rill::Vec2` is `#[repr(C)]`). The pointers are valid until the
//!   next call that changes the world; the caller must re-take its views
//!   after every call, since memory may have grown (which detaches old
//!   `ArrayBuffer`s in JavaScript).
//!
//! The same functions are ordinary Rust functions in native builds (the
//! crate is also an rlib): the tests below and `examples/step_time.rs` call
//! them exactly as JavaScript does.

pub mod bodies;

use rill::{measure, DefError, Vec2, World};
use std::cell::RefCell;

thread_local! {
    /// Text of the last failure. WebAssembly here is single-threaded, so
    /// this is one buffer.
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

fn set_error(message: impl Into<String>) {
    LAST_ERROR.with(|e| *e.borrow_mut() = message.into());
}

fn fail(e: &DefError) -> i32 {
    set_error(e.to_string());
    0
}

/// A world and the data derived from it once, for the exports.
pub struct Handle {
    world: World,
    /// Wall segments as `f32` quadruples `ax, ay, bx, by`, m.
    walls: Vec<f32>,
}

/// Borrows the handle behind `h`, recording an error for null.
///
/// # Safety
/// `h` must be null or a pointer returned by [`rill_world_new`] and not yet
/// passed to [`rill_world_free`].
unsafe fn handle<'a>(h: *mut Handle) -> Option<&'a mut Handle> {
    if h.is_null() {
        set_error("no world (null handle)");
        None
    } else {
        // SAFETY: the caller guarantees `h` came from `rill_world_new`.
        Some(unsafe { &mut *h })
    }
}

/// Installs a panic hook that keeps the panic message as the last error
/// before the module traps, so JavaScript can show why the engine stopped
/// (on `wasm32-unknown-unknown` a panic aborts with an opaque
/// "unreachable"). Call once after instantiation. Native builds keep the
/// default hook's output too.
#[no_mangle]
pub extern "C" fn rill_init() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        set_error(format!("engine panic: {info}"));
        previous(info);
    }));
}

/// Allocates `len` bytes for the caller to write into (a scene's JSON text).
/// Free with [`rill_free`] and the same `len`.
#[no_mangle]
pub extern "C" fn rill_alloc(len: usize) -> *mut u8 {
    let mut v = Vec::<u8>::with_capacity(len.max(1));
    let p = v.as_mut_ptr();
    std::mem::forget(v);
    p
}

/// Frees memory from [`rill_alloc`].
///
/// # Safety
/// `ptr` must come from `rill_alloc(len)` with the same `len`, once.
#[no_mangle]
pub unsafe extern "C" fn rill_free(ptr: *mut u8, len: usize) {
    if !ptr.is_null() {
        // SAFETY: allocated by `rill_alloc` as a Vec of capacity len.max(1).
        drop(unsafe { Vec::from_raw_parts(ptr, 0, len.max(1)) });
    }
}

/// Builds a world from scene JSON (`len` bytes of UTF-8 at `ptr`), the same
/// format as `scenes/*.json`. Returns null, with the error text set, if the
/// scene is refused.
///
/// # Safety
/// `ptr` must point at `len` readable bytes.
#[no_mangle]
pub unsafe extern "C" fn rill_world_new(ptr: *const u8, len: usize) -> *mut Handle {
    let bytes: &[u8] = if len == 0 {
        &[]
    } else {
        // SAFETY: the caller guarantees `len` readable bytes at `ptr`.
        unsafe { std::slice::from_raw_parts(ptr, len) }
    };
    let Ok(text) = std::str::from_utf8(bytes) else {
        set_error("(scene): is not UTF-8 text");
        return std::ptr::null_mut();
    };
    let built = rill_scene::from_json(text).and_then(|def| World::new(&def));
    match built {
        Ok(world) => {
            let walls = world
                .wall_segments()
                .iter()
                .flat_map(|s| [s.a.x, s.a.y, s.b.x, s.b.y])
                .collect();
            Box::into_raw(Box::new(Handle { world, walls }))
        }
        Err(e) => {
            set_error(e.to_string());
            std::ptr::null_mut()
        }
    }
}

/// Frees a world.
///
/// # Safety
/// `h` must be null or from [`rill_world_new`], freed once.
#[no_mangle]
pub unsafe extern "C" fn rill_world_free(h: *mut Handle) {
    if !h.is_null() {
        // SAFETY: created by Box::into_raw in rill_world_new.
        drop(unsafe { Box::from_raw(h) });
    }
}

/// Advances by `dt` seconds (in as many substeps as stability needs).
///
/// # Safety
/// `h` as for [`rill_world_free`], not yet freed.
#[no_mangle]
pub unsafe extern "C" fn rill_step(h: *mut Handle, dt: f32) -> i32 {
    let Some(h) = (unsafe { handle(h) }) else {
        return 0;
    };
    match h.world.step(dt) {
        Ok(_) => 1,
        Err(e) => fail(&e),
    }
}

/// Substeps of the last step.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_last_substeps(h: *mut Handle) -> u32 {
    unsafe { handle(h) }.map_or(0, |h| h.world.last_frame().substeps)
}

/// Longest substep of the last step, s.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_last_dt_max(h: *mut Handle) -> f32 {
    unsafe { handle(h) }.map_or(0.0, |h| h.world.last_frame().dt_max)
}

/// The substep the engine would take next, s ([`World::stable_dt`]): the
/// worker sizes the pieces it steps from this.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_stable_dt(h: *mut Handle) -> f32 {
    unsafe { handle(h) }.map_or(0.0, |h| h.world.stable_dt())
}

/// Wall-guard corrections of the last step (should stay near zero).
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_last_guard_corrections(h: *mut Handle) -> u32 {
    unsafe { handle(h) }.map_or(0, |h| h.world.last_frame().guard_corrections)
}

/// Simulated time, s.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_time(h: *mut Handle) -> f64 {
    unsafe { handle(h) }.map_or(0.0, |h| h.world.time())
}

/// Fluid particles now.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_count(h: *mut Handle) -> u32 {
    unsafe { handle(h) }.map_or(0, |h| h.world.particle_count() as u32)
}

/// Particle capacity (the scene's `max_particles`).
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_capacity(h: *mut Handle) -> u32 {
    unsafe { handle(h) }.map_or(0, |h| h.world.capacity() as u32)
}

/// Particle spacing dx, m.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_spacing(h: *mut Handle) -> f32 {
    unsafe { handle(h) }.map_or(0.0, |h| h.world.params().spacing)
}

/// Rest density ρ₀, kg/m³.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_rest_density(h: *mut Handle) -> f32 {
    unsafe { handle(h) }.map_or(0.0, |h| h.world.params().rest_density)
}

/// Volume of one particle, m² (per metre of depth): m/ρ₀.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_particle_volume(h: *mut Handle) -> f32 {
    unsafe { handle(h) }.map_or(0.0, |h| {
        h.world.fluid().mass / h.world.params().rest_density
    })
}

/// Positions: `2·count` interleaved f32 (x, y), m.
///
/// # Safety
/// As for [`rill_step`]; see the module notes on pointer validity.
#[no_mangle]
pub unsafe extern "C" fn rill_positions(h: *mut Handle) -> *const f32 {
    unsafe { handle(h) }.map_or(std::ptr::null(), |h| h.world.fluid().x.as_ptr().cast())
}

/// Velocities: `2·count` interleaved f32 (vx, vy), m/s.
///
/// # Safety
/// As for [`rill_positions`].
#[no_mangle]
pub unsafe extern "C" fn rill_velocities(h: *mut Handle) -> *const f32 {
    unsafe { handle(h) }.map_or(std::ptr::null(), |h| h.world.fluid().v.as_ptr().cast())
}

/// Densities: `count` f32, kg/m³.
///
/// # Safety
/// As for [`rill_positions`].
#[no_mangle]
pub unsafe extern "C" fn rill_densities(h: *mut Handle) -> *const f32 {
    unsafe { handle(h) }.map_or(std::ptr::null(), |h| h.world.fluid().rho.as_ptr())
}

/// Wall segments as f32 quadruples (ax, ay, bx, by), m; fixed for the
/// world's life.
///
/// # Safety
/// As for [`rill_positions`].
#[no_mangle]
pub unsafe extern "C" fn rill_walls(h: *mut Handle) -> *const f32 {
    unsafe { handle(h) }.map_or(std::ptr::null(), |h| h.walls.as_ptr())
}

/// Number of f32 at [`rill_walls`] (4 per segment).
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_walls_len(h: *mut Handle) -> u32 {
    unsafe { handle(h) }.map_or(0, |h| h.walls.len() as u32)
}

/// Sets gravity, m/s² (each component in [−100, 100]).
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_set_gravity(h: *mut Handle, gx: f32, gy: f32) -> i32 {
    let Some(h) = (unsafe { handle(h) }) else {
        return 0;
    };
    h.world
        .set_gravity([gx, gy])
        .map_or_else(|e| fail(&e), |()| 1)
}

/// Sets the dynamic viscosity μ, Pa·s.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_set_viscosity(h: *mut Handle, mu: f32) -> i32 {
    let Some(h) = (unsafe { handle(h) }) else {
        return 0;
    };
    h.world.set_viscosity(mu).map_or_else(|e| fail(&e), |()| 1)
}

/// Sets the pour rate of emitter `index`, particles/s.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_set_emitter_rate(h: *mut Handle, index: u32, rate: f32) -> i32 {
    let Some(h) = (unsafe { handle(h) }) else {
        return 0;
    };
    h.world
        .set_emitter_rate(index as usize, rate)
        .map_or_else(|e| fail(&e), |()| 1)
}

/// Adds a disc of liquid of `radius` m at (x, y) m. Returns the particles
/// added (0 where the place is full or the capacity is reached), or −1.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_burst(h: *mut Handle, x: f32, y: f32, radius: f32) -> i32 {
    let Some(h) = (unsafe { handle(h) }) else {
        return -1;
    };
    match h.world.burst(Vec2::new(x, y), radius) {
        Ok(n) => n as i32,
        Err(e) => {
            set_error(e.to_string());
            -1
        }
    }
}

/// User force: adds a velocity change (dvx, dvy) m/s, with smooth falloff,
/// to the liquid within `radius` m of (x, y).
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_push(
    h: *mut Handle,
    x: f32,
    y: f32,
    radius: f32,
    dvx: f32,
    dvy: f32,
) -> i32 {
    let Some(h) = (unsafe { handle(h) }) else {
        return 0;
    };
    h.world
        .push(Vec2::new(x, y), radius, Vec2::new(dvx, dvy))
        .map_or_else(|e| fail(&e), |()| 1)
}

/// SPH estimate of the pressure at (x, y), Pa; NaN where no liquid is near.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_pressure_at(h: *mut Handle, x: f32, y: f32) -> f32 {
    unsafe { handle(h) }.map_or(f32::NAN, |h| {
        measure::pressure_at(&h.world, Vec2::new(x, y)).unwrap_or(f32::NAN)
    })
}

/// Largest particle speed, m/s.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_max_speed(h: *mut Handle) -> f32 {
    unsafe { handle(h) }.map_or(0.0, |h| measure::max_speed(&h.world))
}

/// Largest compression max(ρ − ρ₀, 0)/ρ₀ over particles.
///
/// # Safety
/// As for [`rill_step`].
#[no_mangle]
pub unsafe extern "C" fn rill_max_density_error(h: *mut Handle) -> f32 {
    unsafe { handle(h) }.map_or(0.0, |h| measure::density_error(&h.world).1)
}

/// Pointer to the last error's UTF-8 text.
#[no_mangle]
pub extern "C" fn rill_last_error_ptr() -> *const u8 {
    // The String lives in the thread-local for the program's life; the
    // pointer stays valid until the next failure replaces the text.
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}

/// Length in bytes of the last error's text (0: none yet).
#[no_mangle]
pub extern "C" fn rill_last_error_len() -> usize {
    LAST_ERROR.with(|e| e.borrow().len())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn last_error() -> String {
        let (p, n) = (rill_last_error_ptr(), rill_last_error_len());
        // SAFETY: the pointer and length describe the thread-local String.
        String::from_utf8_lossy(unsafe { std::slice::from_raw_parts(p, n) }).into_owned()
    }

    fn world(json: &str) -> *mut Handle {
        let p = rill_alloc(json.len());
        // SAFETY: `p` has room for json.len() bytes.
        unsafe {
            std::ptr::copy_nonoverlapping(json.as_ptr(), p, json.len());
            let h = rill_world_new(p, json.len());
            rill_free(p, json.len());
            h
        }
    }

    const POUR: &str = r#"{
        "fluid": {"spacing": 0.01},
        "solver": {"sound_speed": 20},
        "containers": [{"outline": [[0,0],[0.3,0],[0.3,0.4],[0,0.4]]}],
        "emitters": [{"position": [0.15, 0.36], "width": 0.04, "speed": 1.0, "rate": 200}],
        "max_particles": 2000
    }"#;

    #[test]
    fn a_refused_scene_returns_null_and_names_the_field() {
        let h = world(&POUR.replace("0.01", "-1"));
        assert!(h.is_null());
        let e = last_error();
        assert!(e.starts_with("fluid.spacing:"), "{e}");
        assert!(e.contains("out of range"), "{e}");
        let h = world("{ not json");
        assert!(h.is_null());
        assert!(!last_error().is_empty());
    }

    #[test]
    fn pouring_adds_particles_at_the_rate_and_views_cover_them() {
        let h = world(POUR);
        assert!(!h.is_null(), "{}", last_error());
        unsafe {
            assert_eq!(rill_count(h), 0);
            assert_eq!(rill_capacity(h), 2000);
            assert!((rill_spacing(h) - 0.01).abs() < 1e-7);
            for _ in 0..30 {
                assert_eq!(rill_step(h, 1.0 / 60.0), 1, "{}", last_error());
            }
            let t = rill_time(h);
            assert!((t - 0.5).abs() < 1e-4, "{t}");
            let n = rill_count(h) as f64;
            // 200 particles/s for 0.5 s.
            assert!((n - 100.0).abs() <= 10.0, "{n} particles after {t} s");
            let x = std::slice::from_raw_parts(rill_positions(h), 2 * n as usize);
            let v = std::slice::from_raw_parts(rill_velocities(h), 2 * n as usize);
            let rho = std::slice::from_raw_parts(rill_densities(h), n as usize);
            // Everything poured is inside the box, and no faster than free
            // fall from the nozzle allows (v₀ = 1 m/s, 0.36 m drop), with
            // room for splashes.
            let v_fall = (1.0f32 + 2.0 * 9.81 * 0.36).sqrt();
            for i in 0..n as usize {
                assert!((0.0..=0.3).contains(&x[2 * i]) && (0.0..=0.4).contains(&x[2 * i + 1]));
                let speed = (v[2 * i] * v[2 * i] + v[2 * i + 1] * v[2 * i + 1]).sqrt();
                assert!(speed < 1.5 * v_fall, "particle {i} at {speed} m/s");
                assert!(rho[i] > 0.0);
            }
            rill_world_free(h);
        }
    }

    #[test]
    fn setters_refuse_bad_values_and_change_nothing() {
        let h = world(POUR);
        unsafe {
            assert_eq!(rill_set_gravity(h, 0.0, -1000.0), 0);
            assert!(last_error().starts_with("gravity[1]:"), "{}", last_error());
            assert_eq!(rill_set_viscosity(h, -1.0), 0);
            assert!(last_error().contains("viscosity"), "{}", last_error());
            assert_eq!(rill_set_viscosity(h, f32::NAN), 0);
            assert_eq!(rill_set_emitter_rate(h, 3, 10.0), 0);
            assert!(last_error().starts_with("emitters[3]"), "{}", last_error());
            assert_eq!(rill_burst(h, 0.15, 0.2, -1.0), -1);
            assert_eq!(rill_push(h, 0.15, 0.2, 0.05, f32::INFINITY, 0.0), 0);
            assert_eq!(rill_step(h, 0.0), 0);
            // Nothing happened: no particles, no time.
            assert_eq!(rill_count(h), 0);
            assert_eq!(rill_time(h), 0.0);
            // Good values are taken.
            assert_eq!(rill_set_gravity(h, 0.0, -2.0), 1);
            assert_eq!(rill_set_viscosity(h, 0.05), 1);
            assert_eq!(rill_set_emitter_rate(h, 0, 50.0), 1);
            rill_world_free(h);
        }
    }

    #[test]
    fn burst_adds_a_disc_where_asked() {
        let h = world(POUR);
        unsafe {
            let n = rill_burst(h, 0.1, 0.2, 0.03);
            // A disc of radius 3 spacings holds about π·3² ≈ 28 lattice points.
            assert!((20..=37).contains(&n), "{n}");
            assert_eq!(rill_count(h), n as u32);
            let x = std::slice::from_raw_parts(rill_positions(h), 2 * n as usize);
            for i in 0..n as usize {
                let (dx, dy) = (x[2 * i] - 0.1, x[2 * i + 1] - 0.2);
                assert!((dx * dx + dy * dy).sqrt() <= 0.0301);
            }
            // The same place again: already full.
            assert_eq!(rill_burst(h, 0.1, 0.2, 0.03), 0);
            rill_world_free(h);
        }
    }

    #[test]
    fn walls_come_back_as_segments() {
        let h = world(POUR);
        unsafe {
            assert_eq!(rill_walls_len(h), 16);
            let w = std::slice::from_raw_parts(rill_walls(h), 16);
            assert!(w.iter().all(|c| (0.0..=0.4).contains(c)));
            rill_world_free(h);
        }
    }

    #[test]
    fn null_handle_is_an_error_not_a_crash() {
        unsafe {
            assert_eq!(rill_step(std::ptr::null_mut(), 0.01), 0);
            assert!(last_error().contains("null"));
            assert!(rill_positions(std::ptr::null_mut()).is_null());
        }
    }

    #[test]
    fn the_pour_scenes_build_and_step() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes");
        let mut seen = 0;
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if !(name.starts_with("pour-") && name.ends_with(".json")) {
                continue;
            }
            seen += 1;
            let h = world(&std::fs::read_to_string(&path).unwrap());
            assert!(!h.is_null(), "{name}: {}", last_error());
            unsafe {
                for _ in 0..6 {
                    assert_eq!(rill_step(h, 1.0 / 60.0), 1, "{name}: {}", last_error());
                }
                assert!(rill_count(h) > 0, "{name}: nothing poured");
                rill_world_free(h);
            }
        }
        assert!(
            seen >= 4,
            "expected the four pour-*.json scenes, found {seen}"
        );
    }
}

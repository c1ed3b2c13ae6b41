//! C-ABI export layer of rill for WebAssembly (`wasm32-unknown-unknown`).
//!
//! No wasm-bindgen: every export is a plain `extern "C"` function on numbers
//! and pointers into the module's linear memory, so the JavaScript side is a
//! few typed-array views (see `packages/rill/src/engine.ts`).
//!
//! Conventions:
//! - A world is a [`WorldId`] returned by [`rill_world_new`], an index into
//!   the module's table of worlds with a generation; 0 means failure. Every
//!   call checks it: a freed or made-up handle is refused with an error.
//! - Buffers the caller writes for the module (scene and body JSON) come
//!   from [`rill_alloc`], which records them; calls that read one check
//!   that it lies inside such a buffer, and [`rill_free`] frees only a
//!   recorded one, once.
//! - The module has a memory budget (1 GiB unless [`rill_set_memory_budget`]
//!   sets another): a world, or a capacity change, whose buffers would take
//!   the live worlds past it is refused with the figures in the message,
//!   before anything of its size is allocated.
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
//! - Readouts that give several numbers (a container's pose, the flow, the
//!   fill level, …) return `1`/`0` like the setters and leave their values
//!   as `f64` at [`rill_out`] ([`rill_out_len`] of them), valid until the
//!   next readout. A failed readout leaves them as they were.
//! - Container indices, outlet indices and emitter indices count from 0, in
//!   the order of the scene's lists (a cone's own opening is outlet 0 of a
//!   cone that has one).
//!
//! The same functions are ordinary Rust functions in native builds (the
//! crate is also an rlib): the tests below and `examples/step_time.rs` call
//! them exactly as JavaScript does.

pub mod bodies;
#[cfg(feature = "threads")]
pub mod threads;

use rill::container::Pose;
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

/// Empties the last error's text. Not an export: native callers (the
/// fuzz test) use it to tell a refusal's own message from an older one.
pub fn clear_last_error() {
    set_error(String::new());
}

/// The last error's text, read through `rill_last_error_ptr` and
/// `rill_last_error_len` as JavaScript reads it. Not an export: for native
/// callers (tests, examples).
pub fn last_error() -> String {
    let (p, n) = (rill_last_error_ptr(), rill_last_error_len());
    // SAFETY: the pointer and length describe the thread-local String.
    String::from_utf8_lossy(unsafe { std::slice::from_raw_parts(p, n) }).into_owned()
}

/// Calls `f` with `text` copied into a buffer from `rill_alloc`, as
/// JavaScript passes text, and frees the buffer. Not an export: for native
/// callers (tests, examples).
pub fn with_text<R>(text: &str, f: impl FnOnce(*const u8, usize) -> R) -> R {
    let p = rill_alloc(text.len());
    // SAFETY: `p` has room for text.len() bytes.
    unsafe { std::ptr::copy_nonoverlapping(text.as_ptr(), p, text.len()) };
    let r = f(p, text.len());
    assert_eq!(rill_free(p, text.len()), 1, "a buffer just allocated");
    r
}

fn fail(e: &DefError) -> i32 {
    set_error(e.to_string());
    0
}

/// A world and the data derived from it, for the exports.
pub struct Handle {
    world: World,
    /// Wall segments as `f32` quadruples `ax, ay, bx, by`, m, at the poses
    /// in `wall_poses`.
    walls: Vec<f32>,
    /// The containers' poses when `walls` was made.
    wall_poses: Vec<Pose>,
    /// Bumped whenever `walls` is made anew.
    walls_version: u32,
    /// Values of the last readout (see [`rill_out`]).
    out: Vec<f64>,
    /// The last [`rill_scalars`].
    scalars: Scalars,
    /// Cells of its neighbour grid, for the memory budget.
    cells: f64,
}

impl Handle {
    fn new(world: World, cells: f64) -> Handle {
        let mut h = Handle {
            world,
            walls: Vec::new(),
            wall_poses: Vec::new(),
            walls_version: 0,
            out: Vec::new(),
            scalars: Scalars::default(),
            cells,
        };
        h.refresh_walls(true);
        h
    }

    /// Makes `walls` anew if a container moved since it was made (or if
    /// `force`, after an outlet changed). Comparing a few poses per step is
    /// all it costs while nothing moves.
    fn refresh_walls(&mut self, force: bool) {
        let poses = self.world.containers().iter().map(|c| c.pose);
        if !force && poses.clone().eq(self.wall_poses.iter().copied()) {
            return;
        }
        self.wall_poses = poses.collect();
        self.walls.clear();
        self.walls.extend(
            self.world
                .wall_segments()
                .iter()
                .flat_map(|s| [s.a.x, s.a.y, s.b.x, s.b.y]),
        );
        self.walls_version = self.walls_version.wrapping_add(1);
    }

    /// `containers[index]`, or an error naming it.
    fn container(&self, index: u32) -> Result<usize, DefError> {
        let n = self.world.containers().len();
        let i = index as usize;
        if i < n {
            Ok(i)
        } else {
            Err(DefError {
                field: format!("containers[{index}]"),
                message: format!("there are only {n} containers"),
            })
        }
    }

    /// Index of closed container `index`, or an error naming it: `what`
    /// (a readout) is measured in closed containers only.
    fn closed_container(&self, index: u32, what: &str) -> Result<usize, DefError> {
        let i = self.container(index)?;
        if self.world.containers()[i].closed {
            Ok(i)
        } else {
            Err(DefError {
                field: format!("containers[{i}]"),
                message: format!("is an open outline: {what} is measured in closed containers"),
            })
        }
    }

    /// Sets the readout values; returns 1.
    fn put(&mut self, values: impl IntoIterator<Item = f64>) -> i32 {
        self.out.clear();
        self.out.extend(values);
        1
    }
}

/// A world as the exports know it: a slot of the module's table of worlds
/// (low 16 bits, counted from 1) and that slot's generation (high 16 bits).
/// 0 is no world. A freed world's slot gets a new generation, so its old
/// handle, a second free or a number that was never a handle is refused
/// with an error instead of being dereferenced.
pub type WorldId = u32;

/// One slot of the table: the world, or none, and its generation.
struct Slot {
    generation: u16,
    world: Option<Box<Handle>>,
}

/// Most worlds alive at once (the slot index has 16 bits).
const MAX_WORLDS: usize = u16::MAX as usize;

thread_local! {
    static WORLDS: RefCell<Vec<Slot>> = const { RefCell::new(Vec::new()) };
    /// Buffers handed out by [`rill_alloc`] and not yet freed: start
    /// address → length. Calls that read a caller's buffer check it here.
    static BUFFERS: RefCell<std::collections::BTreeMap<usize, usize>> =
        const { RefCell::new(std::collections::BTreeMap::new()) };
}

/// Bytes a world is taken to hold per particle of its capacity: above the
/// most measured (1,636 with PBF's coarse projection on the 10k dam break,
/// `rill bench`; DFSPH 733).
pub const BYTES_PER_PARTICLE: f64 = 2048.0;

/// The module's memory budget unless set (`rill_set_memory_budget`), bytes:
/// 1 GiB, which a browser reliably gives a page's module.
pub const DEFAULT_MEMORY_BUDGET: f64 = (1u64 << 30) as f64;

thread_local! {
    static BUDGET: std::cell::Cell<f64> = const { std::cell::Cell::new(DEFAULT_MEMORY_BUDGET) };
}

/// What a world of `capacity` particles over a neighbour grid of `cells`
/// cells is taken to need, bytes (the grid: a start per cell, for the
/// liquid's grid and the walls').
fn world_bytes(capacity: u64, cells: f64) -> f64 {
    capacity as f64 * BYTES_PER_PARTICLE + 8.0 * cells
}

/// The estimate of every live world but `except` (a slot), bytes.
fn live_bytes(except: Option<usize>) -> f64 {
    WORLDS.with(|w| {
        w.borrow()
            .iter()
            .enumerate()
            .filter(|&(k, _)| Some(k) != except)
            .filter_map(|(_, s)| s.world.as_ref())
            .map(|h| world_bytes(h.world.capacity() as u64, h.cells))
            .sum()
    })
}

/// Refuses, naming `field`, a world of `capacity` particles and `cells`
/// grid cells that would take the module past its budget with the other
/// live worlds (all but slot `except`).
fn check_budget(
    field: &str,
    capacity: u64,
    cells: f64,
    except: Option<usize>,
) -> Result<(), DefError> {
    let need = world_bytes(capacity, cells);
    let others = live_bytes(except);
    let budget = BUDGET.with(|b| b.get());
    if need + others > budget {
        let mb = |b: f64| b / 1e6;
        return Err(DefError {
            field: field.into(),
            message: format!(
                "{capacity} particles need about {:.0} MB ({BYTES_PER_PARTICLE} B each{}), over the module's memory budget of {:.0} MB{} (rill_set_memory_budget)",
                mb(need),
                if cells > 0.0 { ", with the grid" } else { "" },
                mb(budget),
                if others > 0.0 { format!(" with {:.0} MB for the other worlds", mb(others)) } else { String::new() }
            ),
        });
    }
    Ok(())
}

/// Sets the module's memory budget, bytes, in [16 MiB, 4 GiB] (WebAssembly's
/// 32-bit memory): worlds and capacity changes whose buffers would exceed
/// it, with the other live worlds, are refused. Returns 1, or 0 with the
/// error set.
#[no_mangle]
pub extern "C" fn rill_set_memory_budget(bytes: f64) -> i32 {
    let (lo, hi) = ((16u64 << 20) as f64, (4u64 << 30) as f64);
    if !(lo..=hi).contains(&bytes) {
        set_error(format!(
            "memory budget: {bytes} bytes is out of range [{lo}, {hi}] bytes"
        ));
        return 0;
    }
    BUDGET.with(|b| b.set(bytes));
    1
}

/// Cells of the neighbour grid over the scene's containers (as its
/// validation counts them, `rill::def::grid_cells`).
fn grid_cells(def: &rill::SceneDef) -> f64 {
    let (lo, hi) = def.containers_bounds();
    let cells = rill::def::grid_cells(lo, hi, def.fluid.support_ratio * def.fluid.spacing);
    if cells.is_finite() {
        cells.max(0.0)
    } else {
        0.0
    }
}

/// (slot, generation) of a handle, if it has the form of one.
fn split(h: WorldId) -> Option<(usize, u16)> {
    let slot = (h & 0xffff) as usize;
    (slot > 0).then(|| (slot - 1, (h >> 16) as u16))
}

/// The world behind `h`, or `None` with the error set: no world (0), a
/// world already freed, or a number that is no handle.
fn handle<'a>(h: WorldId) -> Option<&'a mut Handle> {
    let found = WORLDS.with(|w| {
        let mut w = w.borrow_mut();
        let (slot, generation) = split(h)?;
        let s = w.get_mut(slot)?;
        if s.generation != generation {
            return None;
        }
        // The box's address is stable while it is in the table.
        s.world.as_deref_mut().map(|b| b as *mut Handle)
    });
    match found {
        // SAFETY: the world stays in the table until `rill_world_free`,
        // which no export calls while it holds this borrow (the module is
        // single-threaded and no export calls another's entry point).
        Some(p) => Some(unsafe { &mut *p }),
        None => {
            set_error(if h == 0 {
                "no world (handle 0)".to_string()
            } else {
                format!("no world with handle {h}: freed already, or never one")
            });
            None
        }
    }
}

/// The `len` bytes at `ptr`, if they lie inside one buffer from
/// [`rill_alloc`] that is not freed; otherwise `None` with the error set,
/// naming `what`.
fn registered<'a>(ptr: *const u8, len: usize, what: &str) -> Option<&'a [u8]> {
    let start = ptr as usize;
    let inside = BUFFERS.with(|b| {
        b.borrow()
            .range(..=start)
            .next_back()
            .is_some_and(|(&s, &n)| start.checked_add(len).is_some_and(|end| end <= s + n))
    });
    if !inside {
        set_error(format!(
            "{what}: {len} bytes at {start:#x} are not inside a buffer from rill_alloc"
        ));
        return None;
    }
    if len == 0 {
        return Some(&[]);
    }
    // SAFETY: the range lies inside a live allocation of `rill_alloc`.
    Some(unsafe { std::slice::from_raw_parts(ptr, len) })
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

/// Allocates `len` bytes for the caller to write into (a scene's JSON text),
/// registered so that calls reading it can check it. Free with
/// [`rill_free`] and the same `len`.
#[no_mangle]
pub extern "C" fn rill_alloc(len: usize) -> *mut u8 {
    let mut v = Vec::<u8>::with_capacity(len.max(1));
    let p = v.as_mut_ptr();
    std::mem::forget(v);
    BUFFERS.with(|b| b.borrow_mut().insert(p as usize, len));
    p
}

/// Frees memory from [`rill_alloc`]. Returns 1, or 0 with the error set
/// (and nothing freed) when `ptr` and `len` are not those of a buffer from
/// `rill_alloc` that is not freed yet.
#[no_mangle]
// Safe to call with any pointer: it is looked up among `rill_alloc`'s live
// buffers before it is touched.
#[allow(clippy::not_unsafe_ptr_arg_deref)]
pub extern "C" fn rill_free(ptr: *mut u8, len: usize) -> i32 {
    let known = BUFFERS.with(|b| {
        let mut b = b.borrow_mut();
        if b.get(&(ptr as usize)) == Some(&len) {
            b.remove(&(ptr as usize));
            true
        } else {
            false
        }
    });
    if !known {
        set_error(format!(
            "rill_free: {len} bytes at {:#x} are not a buffer from rill_alloc (freed already, or another length)",
            ptr as usize
        ));
        return 0;
    }
    // SAFETY: allocated by `rill_alloc` as a Vec of capacity len.max(1),
    // and taken out of the registry, so freed once.
    drop(unsafe { Vec::from_raw_parts(ptr, 0, len.max(1)) });
    1
}

/// Builds a world from scene JSON (`len` bytes of UTF-8 at `ptr`, inside a
/// buffer from [`rill_alloc`]), the same format as `scenes/*.json`. Returns
/// its handle, or 0 with the error text set if the scene is refused.
#[no_mangle]
pub extern "C" fn rill_world_new(ptr: *const u8, len: usize) -> WorldId {
    let Some(bytes) = registered(ptr, len, "(scene)") else {
        return 0;
    };
    let Ok(text) = std::str::from_utf8(bytes) else {
        set_error("(scene): is not UTF-8 text");
        return 0;
    };
    // Natively rayon starts its own pool; in WebAssembly it cannot.
    #[cfg(all(feature = "threads", target_arch = "wasm32"))]
    if let Err(e) = threads::ready() {
        set_error(e);
        return 0;
    }
    // The budget before anything of the size of the world is allocated.
    let built = rill_scene::from_json(text).and_then(|def| {
        let capacity = def
            .max_particles
            .map_or(def.initial_particles(), |m| m as u64);
        let cells = grid_cells(&def);
        check_budget("max_particles", capacity, cells, None)?;
        World::new(&def).map(|w| (w, cells))
    });
    let world = match built {
        Ok((world, cells)) => Box::new(Handle::new(world, cells)),
        Err(e) => {
            set_error(e.to_string());
            return 0;
        }
    };
    WORLDS.with(|w| {
        let mut w = w.borrow_mut();
        let slot = match w.iter().position(|s| s.world.is_none()) {
            Some(k) => k,
            None if w.len() < MAX_WORLDS => {
                w.push(Slot {
                    generation: 0,
                    world: None,
                });
                w.len() - 1
            }
            None => {
                set_error(format!("(scene): {MAX_WORLDS} worlds are alive already"));
                return 0;
            }
        };
        w[slot].world = Some(world);
        ((w[slot].generation as u32) << 16) | (slot as u32 + 1)
    })
}

/// Frees a world. Returns 1, or 0 with the error set for a handle that is
/// no live world (0, freed already, or never one).
#[no_mangle]
pub extern "C" fn rill_world_free(h: WorldId) -> i32 {
    if handle(h).is_none() {
        return 0;
    }
    let freed = WORLDS.with(|w| {
        let mut w = w.borrow_mut();
        let (slot, _) = split(h).expect("checked by handle");
        let s = &mut w[slot];
        // The next world in this slot gets a handle the old one is not.
        s.generation = s.generation.wrapping_add(1);
        s.world.take()
    });
    drop(freed);
    1
}

/// Advances by `dt` seconds, in [1e-5, 1] s (`rill::MIN_STEP`), in as many
/// substeps as stability needs.
#[no_mangle]
pub extern "C" fn rill_step(h: WorldId, dt: f32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    match h.world.step(dt) {
        Ok(_) => {
            h.refresh_walls(false);
            1
        }
        Err(e) => fail(&e),
    }
}

/// The substep the engine would take next, s ([`World::stable_dt`]): the
/// worker sizes the pieces it steps from this.
#[no_mangle]
pub extern "C" fn rill_stable_dt(h: WorldId) -> f32 {
    handle(h).map_or(0.0, |h| h.world.stable_dt())
}

/// The world's scalar readouts, filled all at once by [`rill_scalars`]:
/// one block instead of a getter each. Every field is an f64 (exact for the
/// counts), in this order; `packages/rill/src/exports.gen.ts` (`SCALAR`) names
/// them, generated from this declaration by `tests/bindings.rs`. The ones
/// that cost a pass over the particles ([`rill_max_speed`],
/// [`rill_max_density_error`], [`rill_stable_dt`]) have calls of their own.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Scalars {
    /// Simulated time, s.
    pub time: f64,
    /// Fluid particles now.
    pub count: f64,
    /// Particle capacity (the scene's `max_particles`).
    pub capacity: f64,
    /// Particle spacing dx, m.
    pub spacing: f64,
    /// Rest density ρ₀, kg/m³.
    pub rest_density: f64,
    /// Volume of one particle, m² (per metre of depth): m/ρ₀.
    pub particle_volume: f64,
    /// Substeps of the last step.
    pub last_substeps: f64,
    /// Longest substep of the last step, s.
    pub last_dt_max: f64,
    /// Wall-guard corrections of the last step (should stay near zero).
    pub last_guard_corrections: f64,
    /// Changes whenever the walls at [`rill_walls`] are made anew (a
    /// container moved, an outlet opened, closed or changed width).
    pub walls_version: f64,
    /// Containers in the world.
    pub container_count: f64,
    /// Rigid bodies in the world.
    pub body_count: f64,
}

/// Readout: the world's [`Scalars`], a pointer to them (null for a bad
/// handle). Valid until the next call.
#[no_mangle]
pub extern "C" fn rill_scalars(h: WorldId) -> *const f64 {
    let Some(h) = handle(h) else {
        return std::ptr::null();
    };
    let w = &h.world;
    let last = w.last_frame();
    h.scalars = Scalars {
        time: w.time(),
        count: w.particle_count() as f64,
        capacity: w.capacity() as f64,
        spacing: w.params().spacing as f64,
        rest_density: w.params().rest_density as f64,
        particle_volume: (w.fluid().mass / w.params().rest_density) as f64,
        last_substeps: last.substeps as f64,
        last_dt_max: last.dt_max as f64,
        last_guard_corrections: last.guard_corrections as f64,
        walls_version: h.walls_version as f64,
        container_count: w.containers().len() as f64,
        body_count: w.bodies().len() as f64,
    };
    (&h.scalars as *const Scalars).cast()
}

/// The world's [`Scalars`] read through [`rill_scalars`] as JavaScript
/// reads them (zeros for a bad handle). Not an export: for native callers
/// (tests, examples).
pub fn scalars(h: WorldId) -> Scalars {
    let p = rill_scalars(h).cast::<Scalars>();
    if p.is_null() {
        return Scalars::default();
    }
    // SAFETY: the pointer is to the handle's own block, just filled.
    unsafe { *p }
}

/// Positions: `2·count` interleaved f32 (x, y), m.
///
/// See the module notes on pointer validity.
#[no_mangle]
pub extern "C" fn rill_positions(h: WorldId) -> *const f32 {
    handle(h).map_or(std::ptr::null(), |h| h.world.fluid().x.as_ptr().cast())
}

/// Velocities: `2·count` interleaved f32 (vx, vy), m/s.
#[no_mangle]
pub extern "C" fn rill_velocities(h: WorldId) -> *const f32 {
    handle(h).map_or(std::ptr::null(), |h| h.world.fluid().v.as_ptr().cast())
}

/// Densities: `count` f32, kg/m³.
#[no_mangle]
pub extern "C" fn rill_densities(h: WorldId) -> *const f32 {
    handle(h).map_or(std::ptr::null(), |h| h.world.fluid().rho.as_ptr())
}

/// Wall segments as f32 quadruples (ax, ay, bx, by), m, at the containers'
/// current poses, open outlets left out. They are made anew after every
/// step in which a container moved and after an outlet changed:
/// [`Scalars::walls_version`] tells when.
#[no_mangle]
pub extern "C" fn rill_walls(h: WorldId) -> *const f32 {
    handle(h).map_or(std::ptr::null(), |h| h.walls.as_ptr())
}

/// Number of f32 at [`rill_walls`] (4 per segment).
#[no_mangle]
pub extern "C" fn rill_walls_len(h: WorldId) -> u32 {
    handle(h).map_or(0, |h| h.walls.len() as u32)
}

/// Sets gravity, m/s² (each component in [−100, 100]).
#[no_mangle]
pub extern "C" fn rill_set_gravity(h: WorldId, gx: f32, gy: f32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    h.world
        .set_gravity([gx, gy])
        .map_or_else(|e| fail(&e), |()| 1)
}

/// Sets the dynamic viscosity μ, Pa·s.
#[no_mangle]
pub extern "C" fn rill_set_viscosity(h: WorldId, mu: f32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    h.world.set_viscosity(mu).map_or_else(|e| fail(&e), |()| 1)
}

/// Sets the wind over the liquid (`World::set_wind`): the air's velocity
/// (ux, uy) m/s, each in [−100, 100], and the drag coefficient C_D in
/// [0, 10], with air at 1.2 kg/m³; (0, 0) is calm. Returns 1, or 0 with the
/// error set (nothing changed).
#[no_mangle]
pub extern "C" fn rill_set_wind(h: WorldId, ux: f32, uy: f32, drag_coefficient: f32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let wind = rill::WindDef {
        drag_coefficient,
        ..rill::WindDef::new([ux, uy])
    };
    // A calm wind is checked like any other before it is dropped.
    if let Err(e) = wind.validate("wind") {
        return fail(&e);
    }
    let calm = ux == 0.0 && uy == 0.0;
    h.world
        .set_wind((!calm).then_some(wind))
        .map_or_else(|e| fail(&e), |()| 1)
}

/// Sets the pour rate of emitter `index`, particles/s.
#[no_mangle]
pub extern "C" fn rill_set_emitter_rate(h: WorldId, index: u32, rate: f32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    h.world
        .set_emitter_rate(index as usize, rate)
        .map_or_else(|e| fail(&e), |()| 1)
}

/// An explosion at (x, y) m (`World::explode`): `impulse` N·s per metre
/// of depth, radially, over the particles within `radius` m. Returns the
/// particles pushed, or −1 with the error set (nothing changed).
#[no_mangle]
pub extern "C" fn rill_explode(h: WorldId, x: f32, y: f32, impulse: f32, radius: f32) -> i32 {
    let Some(h) = handle(h) else {
        return -1;
    };
    match h.world.explode(Vec2::new(x, y), impulse, radius) {
        Ok(n) => n as i32,
        Err(e) => {
            set_error(e.to_string());
            -1
        }
    }
}

/// Adds a disc of liquid of `radius` m at (x, y) m. Returns the particles
/// added (0 where the place is full or the capacity is reached), or −1.
#[no_mangle]
pub extern "C" fn rill_burst(h: WorldId, x: f32, y: f32, radius: f32) -> i32 {
    let Some(h) = handle(h) else {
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
#[no_mangle]
pub extern "C" fn rill_push(h: WorldId, x: f32, y: f32, radius: f32, dvx: f32, dvy: f32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    h.world
        .push(Vec2::new(x, y), radius, Vec2::new(dvx, dvy))
        .map_or_else(|e| fail(&e), |()| 1)
}

/// SPH estimate of the pressure at (x, y), Pa; NaN where no liquid is near.
#[no_mangle]
pub extern "C" fn rill_pressure_at(h: WorldId, x: f32, y: f32) -> f32 {
    handle(h).map_or(f32::NAN, |h| {
        measure::pressure_at(&h.world, Vec2::new(x, y)).unwrap_or(f32::NAN)
    })
}

/// Largest particle speed, m/s.
#[no_mangle]
pub extern "C" fn rill_max_speed(h: WorldId) -> f32 {
    handle(h).map_or(0.0, |h| measure::max_speed(&h.world))
}

/// Largest compression max(ρ − ρ₀, 0)/ρ₀ over particles.
#[no_mangle]
pub extern "C" fn rill_max_density_error(h: WorldId) -> f32 {
    handle(h).map_or(0.0, |h| measure::density_error(&h.world).1)
}

/// Turns and scales container `index` towards `tilt_deg` (degrees
/// counter-clockwise, [−180, 180]) and `scale` ([0.5, 2]): the walls move
/// there while the world steps, at the container's tilt rate and 0.5/s in
/// scale. Refused if the liquid inside would not fit at the new scale.
#[no_mangle]
pub extern "C" fn rill_set_container_pose(
    h: WorldId,
    index: u32,
    tilt_deg: f32,
    scale: f32,
) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    h.container(index)
        .and_then(|i| h.world.set_container_pose(i, tilt_deg, scale))
        .map_or_else(|e| fail(&e), |()| 1)
}

/// Readout: the pose of container `index`, 7 values: position x, y (m),
/// tilt (degrees), scale, the target tilt (degrees) and scale it is moving
/// towards, and 1 while it moves (else 0).
#[no_mangle]
pub extern "C" fn rill_container_pose(h: WorldId, index: u32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let i = match h.container(index) {
        Ok(i) => i,
        Err(e) => return fail(&e),
    };
    let c = &h.world.containers()[i];
    let (p, t) = (c.pose, c.target);
    let moving = c.is_moving() || p != t;
    h.put([
        p.position.x as f64,
        p.position.y as f64,
        (p.angle as f64).to_degrees(),
        p.scale as f64,
        (t.angle as f64).to_degrees(),
        t.scale as f64,
        if moving { 1.0 } else { 0.0 },
    ])
}

/// Readout: the outline of container `index` at its current pose, world
/// m: x, y per vertex, in the order of its local outline (a closed
/// preset's lid is its last edge, from the last vertex to the first).
#[no_mangle]
pub extern "C" fn rill_container_outline(h: WorldId, index: u32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let i = match h.container(index) {
        Ok(i) => i,
        Err(e) => return fail(&e),
    };
    let v = h.world.containers()[i].world_outline();
    h.put(v.iter().flat_map(|p| [p.x as f64, p.y as f64]))
}

/// Readout: the outlets of container `index`, 4 values each: the centre
/// x, y in the container's local frame (m), the width (m, local) and 1 if
/// open (else 0).
#[no_mangle]
pub extern "C" fn rill_outlets(h: WorldId, index: u32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let i = match h.container(index) {
        Ok(i) => i,
        Err(e) => return fail(&e),
    };
    let o: Vec<f64> = h.world.containers()[i]
        .outlets
        .iter()
        .flat_map(|o| {
            [
                o.at[0] as f64,
                o.at[1] as f64,
                o.width as f64,
                if o.open { 1.0 } else { 0.0 },
            ]
        })
        .collect();
    h.put(o)
}

/// Opens (`open` ≠ 0) or closes outlet `outlet` of container `index` and
/// sets its width, m (local, at least one particle spacing). The walls are
/// made anew (see [`Scalars::walls_version`]).
#[no_mangle]
pub extern "C" fn rill_set_outlet(
    h: WorldId,
    index: u32,
    outlet: u32,
    open: i32,
    width: f32,
) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let i = match h.container(index) {
        Ok(i) => i,
        Err(e) => return fail(&e),
    };
    match h.world.set_outlet(i, outlet as usize, open != 0, width) {
        Ok(()) => {
            h.refresh_walls(true);
            1
        }
        Err(e) => fail(&e),
    }
}

/// Replaces nozzle `index`: exit centre (x, y) m, jet direction (dx, dy)
/// (any length > 0), width m, exit speed m/s and rate particles/s, checked
/// as a scene's emitter is (the centre inside a closed container, the rate
/// no more than the nozzle can pass).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub extern "C" fn rill_set_emitter(
    h: WorldId,
    index: u32,
    x: f32,
    y: f32,
    dx: f32,
    dy: f32,
    width: f32,
    speed: f32,
    rate: f32,
) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    // The nozzle's other settings (such as a total to pour) stay as they are.
    let Some(mut def) = h.world.def().emitters.get(index as usize).cloned() else {
        return fail(&DefError {
            field: format!("emitters[{index}]"),
            message: format!("there are only {} emitters", h.world.def().emitters.len()),
        });
    };
    def.position = [x, y];
    def.direction = [dx, dy];
    def.width = width;
    def.speed = speed;
    def.rate = rate;
    h.world
        .set_emitter(index as usize, def)
        .map_or_else(|e| fail(&e), |()| 1)
}

/// Sets the particle capacity: at least the particles there are, at most
/// 4,000,000, and within the module's memory budget
/// ([`rill_set_memory_budget`]). Raising it allocates once, here.
#[no_mangle]
pub extern "C" fn rill_set_max_particles(id: WorldId, max: u32) -> i32 {
    let Some(h) = handle(id) else {
        return 0;
    };
    let slot = split(id).map(|(s, _)| s);
    if let Err(e) = check_budget("max_particles", max as u64, h.cells, slot) {
        return fail(&e);
    }
    h.world
        .set_max_particles(max)
        .map_or_else(|e| fail(&e), |()| 1)
}

/// Readout: the state hash (`World::state_hash`, FNV-1a over every
/// particle's id, position and velocity in id order and every body's pose
/// and velocity), 2 values: its high and low 32 bits. Equal hashes mean
/// bit-identical states, here and in a native build of the same scene.
#[no_mangle]
pub extern "C" fn rill_state_hash(h: WorldId) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let x = h.world.state_hash();
    h.put([(x >> 32) as f64, (x & 0xffff_ffff) as f64])
}

/// Readout: liquid in and out, 5 values: particles added (by nozzles and
/// bursts) and removed (left the domain) since the start, inflow and
/// outflow in particles/s over the last 0.5 s, and the volume of one
/// particle, m² per metre of depth.
#[no_mangle]
pub extern "C" fn rill_flow(h: WorldId) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let f = h.world.flow();
    h.put([
        f.added as f64,
        f.removed as f64,
        f.inflow as f64,
        f.outflow as f64,
        f.particle_volume as f64,
    ])
}

/// Readout: the blobs of liquid (`measure::blobs`), 5 values: how many
/// separate bodies (particles closer than 2 spacings linked; a lone
/// particle is one), and of the largest its particles, its area N dx²
/// (m² per metre of depth), the length of its outline (m) and its
/// circularity 4πA/P² (1 for a disk; 0 for a blob too small to have an
/// outline). Its cost grows with the particles (a connected-components
/// pass and a grid of half spacings over the largest blob): a readout to
/// take now and then, not every frame at 50,000 particles.
#[no_mangle]
pub extern "C" fn rill_blobs(h: WorldId) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let b = measure::blobs(&h.world);
    h.put([
        b.count as f64,
        b.largest_particles as f64,
        b.largest_area as f64,
        b.largest_perimeter as f64,
        b.largest_circularity as f64,
    ])
}

/// Readout: the fill level of closed container `index`, 1 value: the
/// height of the free surface of the main body of liquid above the
/// container's lowest point, measured against gravity, m; NaN when the
/// container holds no liquid.
#[no_mangle]
pub extern "C" fn rill_fill_level(h: WorldId, index: u32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let i = match h.closed_container(index, "the fill level") {
        Ok(i) => i,
        Err(e) => return fail(&e),
    };
    let body = measure::main_body(&h.world, 2.0 * h.world.params().spacing);
    let level = measure::fill_level(&h.world, i, &body);
    h.put([level.map_or(f64::NAN, |l| l as f64)])
}

/// Readout: the liquid inside closed container `index`, 1 value: m² per
/// metre of depth (particles inside × dx²).
#[no_mangle]
pub extern "C" fn rill_liquid_volume(h: WorldId, index: u32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let i = match h.closed_container(index, "liquid volume") {
        Ok(i) => i,
        Err(e) => return fail(&e),
    };
    let v = measure::liquid_volume(&h.world, i);
    h.put([v as f64])
}

/// Readout: the SPH pressure at each probe of container `index` (the
/// scene's `probes`, at the current pose), Pa, one value per probe; NaN
/// where no liquid is near a probe.
#[no_mangle]
pub extern "C" fn rill_probe_pressures(h: WorldId, index: u32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let i = match h.container(index) {
        Ok(i) => i,
        Err(e) => return fail(&e),
    };
    let p: Vec<f64> = measure::probe_pressures(&h.world, i)
        .into_iter()
        .map(|p| p.map_or(f64::NAN, |v| v as f64))
        .collect();
    h.put(p)
}

/// Readout: the domain, 4 values: min x, min y, max x, max y, m. Liquid
/// that leaves it (through an outlet, and falling) is removed and counted;
/// it grows when a container turns or grows past it.
#[no_mangle]
pub extern "C" fn rill_domain(h: WorldId) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let (lo, hi) = h.world.neighbourhood().grid.bounds();
    h.put([lo.x as f64, lo.y as f64, hi.x as f64, hi.y as f64])
}

/// Values of the last readout (`f64`), valid until the next readout or
/// the world is freed.
#[no_mangle]
pub extern "C" fn rill_out(h: WorldId) -> *const f64 {
    handle(h).map_or(std::ptr::null(), |h| h.out.as_ptr())
}

/// Number of values at [`rill_out`].
#[no_mangle]
pub extern "C" fn rill_out_len(h: WorldId) -> u32 {
    handle(h).map_or(0, |h| h.out.len() as u32)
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
pub(crate) mod tests {
    use super::*;

    pub(crate) fn world(json: &str) -> WorldId {
        with_text(json, |p, n| rill_world_new(p, n))
    }

    const POUR: &str = r#"{
        "fluid": {"spacing": 0.01},
        "solver": {"sound_speed": 20},
        "containers": [{"outline": [[0,0],[0.3,0],[0.3,0.4],[0,0.4]]}],
        "emitters": [{"position": [0.15, 0.36], "width": 0.04, "speed": 1.0, "rate": 200}],
        "max_particles": 2000
    }"#;

    /// The values of the last readout.
    pub(crate) unsafe fn out(h: WorldId) -> Vec<f64> {
        let n = rill_out_len(h) as usize;
        // SAFETY: rill_out points at rill_out_len f64 of the handle.
        unsafe { std::slice::from_raw_parts(rill_out(h), n) }.to_vec()
    }

    unsafe fn walls(h: WorldId) -> Vec<f32> {
        let n = rill_walls_len(h) as usize;
        // SAFETY: rill_walls points at rill_walls_len f32 of the handle.
        unsafe { std::slice::from_raw_parts(rill_walls(h), n) }.to_vec()
    }

    /// A 0.3 m × 0.4 m box standing on y = 0, a quarter full (dx = 1 cm),
    /// with a closed 4 cm drain in the middle of its floor, a probe 3 cm
    /// above it, and a nozzle.
    const TANK: &str = r#"{
        "fluid": {"spacing": 0.01},
        "solver": {"method": "dfsph"},
        "containers": [{
            "shape": {"rect": {"width": 0.3, "height": 0.4}},
            "position": [0, 0.2],
            "outlets": [{"at": [0, -0.2], "width": 0.04, "open": false}],
            "probes": [[0, -0.17]]
        }],
        "blocks": [{"min": [-0.15, 0], "max": [0.15, 0.1]}],
        "emitters": [{"position": [0, 0.36], "width": 0.04, "speed": 1.0, "rate": 0}],
        "max_particles": 3000
    }"#;

    fn assert_refused(status: i32, field: &str) {
        assert_eq!(status, 0, "accepted; expected an error on {field}");
        let e = last_error();
        assert!(e.starts_with(&format!("{field}:")), "{e}");
    }

    #[test]
    fn tilting_turns_the_walls_and_keeps_the_liquid_inside() {
        let h = world(TANK);
        assert!(h != 0, "{}", last_error());
        unsafe {
            assert_eq!(scalars(h).container_count as u32, 1);
            let v0 = scalars(h).walls_version as u32;
            let w0 = walls(h);
            // Nothing moves: the walls stay as they are.
            assert_eq!(rill_step(h, 1.0 / 60.0), 1);
            assert_eq!(scalars(h).walls_version as u32, v0);
            assert_eq!(
                rill_set_container_pose(h, 0, 30.0, 1.0),
                1,
                "{}",
                last_error()
            );
            assert_eq!(rill_container_pose(h, 0), 1);
            let p = out(h);
            assert_eq!(p.len(), 7);
            assert!((p[4] - 30.0).abs() < 1e-4 && p[6] == 1.0, "{p:?}");
            let mut versions = std::collections::BTreeSet::new();
            for _ in 0..40 {
                assert_eq!(rill_step(h, 1.0 / 60.0), 1, "{}", last_error());
                versions.insert(scalars(h).walls_version as u32);
                // Every particle is inside the outline at the pose now.
                assert_eq!(rill_container_outline(h, 0), 1);
                let o = out(h);
                let poly: Vec<Vec2> = o
                    .chunks(2)
                    .map(|c| Vec2::new(c[0] as f32, c[1] as f32))
                    .collect();
                let n = scalars(h).count as usize;
                let x = std::slice::from_raw_parts(rill_positions(h), 2 * n);
                let outside = (0..n)
                    .filter(|&i| {
                        !rill::geometry::point_in_polygon(Vec2::new(x[2 * i], x[2 * i + 1]), &poly)
                    })
                    .count();
                assert_eq!(outside, 0, "{outside} particles outside the tilted box");
            }
            // 30° at 90°/s takes 1/3 s: done within 40 frames, walls made
            // anew on the way (not only once).
            assert!(
                versions.len() >= 10,
                "walls refreshed {} times",
                versions.len()
            );
            assert_eq!(rill_container_pose(h, 0), 1);
            let p = out(h);
            assert!((p[2] - 30.0).abs() < 1e-3 && p[6] == 0.0, "{p:?}");
            // The walls are the first ones turned by 30° about the centre.
            let w = walls(h);
            assert_eq!(w.len(), w0.len());
            let (c, s) = (30f32.to_radians().cos(), 30f32.to_radians().sin());
            for k in 0..w.len() / 2 {
                let (x, y) = (w0[2 * k], w0[2 * k + 1] - 0.2);
                let (tx, ty) = (c * x - s * y, s * x + c * y + 0.2);
                assert!(
                    (w[2 * k] - tx).abs() < 1e-5 && (w[2 * k + 1] - ty).abs() < 1e-5,
                    "wall point {k}: ({}, {}) vs ({tx}, {ty})",
                    w[2 * k],
                    w[2 * k + 1]
                );
            }
            rill_world_free(h);
        }
    }

    #[test]
    fn pose_setter_refuses_bad_values_and_changes_nothing() {
        let h = world(TANK);
        unsafe {
            assert_refused(
                rill_set_container_pose(h, 0, f32::NAN, 1.0),
                "containers[0].tilt_deg",
            );
            assert_refused(
                rill_set_container_pose(h, 0, 200.0, 1.0),
                "containers[0].tilt_deg",
            );
            assert_refused(
                rill_set_container_pose(h, 0, 0.0, f32::INFINITY),
                "containers[0].scale",
            );
            assert_refused(
                rill_set_container_pose(h, 0, 0.0, 3.0),
                "containers[0].scale",
            );
            assert_refused(rill_set_container_pose(h, 1, 10.0, 1.0), "containers[1]");
            assert!(
                last_error().contains("only 1 containers"),
                "{}",
                last_error()
            );
            // A quarter full: at half the size it would not fit.
            assert_refused(
                rill_set_container_pose(h, 0, 0.0, 0.5),
                "containers[0].scale",
            );
            assert!(last_error().contains("would not fit"), "{}", last_error());
            assert_refused(rill_container_pose(h, 4), "containers[4]");
            assert_eq!(rill_container_pose(h, 0), 1);
            assert_eq!(out(h), vec![0.0, 0.2f32 as f64, 0.0, 1.0, 0.0, 1.0, 0.0]);
            // A bigger box is fine.
            assert_eq!(
                rill_set_container_pose(h, 0, 0.0, 1.5),
                1,
                "{}",
                last_error()
            );
            rill_world_free(h);
        }
    }

    #[test]
    fn an_open_drain_lets_the_liquid_out_and_the_readouts_show_it() {
        let h = world(TANK);
        unsafe {
            for _ in 0..30 {
                assert_eq!(rill_step(h, 1.0 / 60.0), 1, "{}", last_error());
            }
            assert_eq!(rill_fill_level(h, 0), 1);
            let h0 = out(h)[0];
            assert!(
                (h0 - 0.1).abs() < 0.015,
                "fill level {h0} m of a 0.1 m pool"
            );
            assert_eq!(rill_liquid_volume(h, 0), 1);
            let v0 = out(h)[0];
            assert!((v0 - 0.03).abs() < 1e-3, "volume {v0} m² of 0.03 m²");
            assert_eq!(rill_probe_pressures(h, 0), 1);
            let p = out(h);
            assert_eq!(p.len(), 1);
            assert!(p[0] > 0.5 * 1000.0 * 9.81 * 0.07, "probe {p:?} Pa");
            assert_eq!(rill_outlets(h, 0), 1);
            assert_eq!(out(h), vec![0.0, -0.2f32 as f64, 0.04f32 as f64, 0.0]);
            let (v, n) = (scalars(h).walls_version as u32, rill_walls_len(h));
            assert_eq!(rill_set_outlet(h, 0, 0, 1, 0.04), 1, "{}", last_error());
            // The floor is cut in two around the opening.
            assert_ne!(scalars(h).walls_version as u32, v);
            assert_eq!(rill_walls_len(h), n + 4);
            let before = scalars(h).count as u32;
            for _ in 0..30 {
                assert_eq!(rill_step(h, 1.0 / 60.0), 1, "{}", last_error());
            }
            assert_eq!(rill_flow(h), 1);
            let f = out(h);
            assert_eq!(f.len(), 5);
            let (added, removed, inflow, outflow) = (f[0], f[1], f[2], f[3]);
            assert_eq!(added, 0.0);
            assert_eq!(inflow, 0.0);
            assert!(removed > 20.0, "{removed} removed");
            assert!(outflow > 20.0, "outflow {outflow} particles/s");
            assert!((f[4] - 1e-4).abs() < 1e-9, "particle volume {}", f[4]);
            assert_eq!(before as f64 - removed, scalars(h).count);
            assert_eq!(rill_fill_level(h, 0), 1);
            assert!(out(h)[0] < h0 - 0.01, "the level did not fall");
            assert_eq!(rill_liquid_volume(h, 0), 1);
            assert!(out(h)[0] < v0 - 20.0 * 1e-4);
            // Closing it again makes the floor whole.
            assert_eq!(rill_set_outlet(h, 0, 0, 0, 0.04), 1);
            assert_eq!(rill_walls_len(h), n);
            rill_world_free(h);
        }
    }

    #[test]
    fn outlet_setter_refuses_bad_values_and_changes_nothing() {
        let h = world(TANK);
        unsafe {
            let (v, n) = (scalars(h).walls_version as u32, rill_walls_len(h));
            assert_refused(
                rill_set_outlet(h, 0, 0, 1, f32::NAN),
                "containers[0].outlets[0].width",
            );
            assert_refused(
                rill_set_outlet(h, 0, 0, 1, 0.001),
                "containers[0].outlets[0].width",
            );
            assert_refused(
                rill_set_outlet(h, 0, 3, 1, 0.04),
                "containers[0].outlets[3]",
            );
            assert_refused(rill_set_outlet(h, 2, 0, 1, 0.04), "containers[2]");
            assert_eq!(scalars(h).walls_version as u32, v);
            assert_eq!(rill_walls_len(h), n);
            assert_eq!(rill_outlets(h, 0), 1);
            assert_eq!(out(h)[3], 0.0, "still closed");
            // Readouts name the container too, and keep the last values.
            assert_eq!(rill_flow(h), 1);
            let f = out(h);
            assert_refused(rill_fill_level(h, 1), "containers[1]");
            assert_refused(rill_liquid_volume(h, 7), "containers[7]");
            assert_refused(rill_probe_pressures(h, 1), "containers[1]");
            assert_refused(rill_container_outline(h, 1), "containers[1]");
            assert_refused(rill_outlets(h, 1), "containers[1]");
            assert_eq!(out(h), f);
            assert_eq!(rill_out(0), std::ptr::null());
            assert_eq!(rill_fill_level(0, 0), 0);
            rill_world_free(h);
        }
    }

    #[test]
    fn a_cones_own_opening_closes_and_opens_again() {
        let h = world(
            r#"{"fluid": {"spacing": 0.01},
                "containers": [{"shape": {"cone": {"top_width": 0.3, "bottom_width": 0.1,
                                                    "height": 0.4, "opening": 0.03}}}]}"#,
        );
        assert!(h != 0, "{}", last_error());
        unsafe {
            assert_eq!(rill_outlets(h, 0), 1);
            assert_eq!(out(h).len(), 4);
            let n = rill_walls_len(h);
            assert_eq!(rill_set_outlet(h, 0, 0, 0, 0.03), 1, "{}", last_error());
            assert_eq!(rill_walls_len(h), n - 4, "closed: the floor is whole");
            // Reopening it used to index past the scene's outlets in
            // World::set_outlet and panic (a trap in the browser).
            assert_eq!(rill_set_outlet(h, 0, 0, 1, 0.05), 1, "{}", last_error());
            assert_eq!(rill_walls_len(h), n);
            assert_eq!(rill_outlets(h, 0), 1);
            assert_eq!(out(h)[2..], [0.05f32 as f64, 1.0]);
            assert_refused(
                rill_set_outlet(h, 0, 1, 1, 0.05),
                "containers[0].outlets[1]",
            );
            assert_eq!(rill_step(h, 1.0 / 60.0), 1);
            rill_world_free(h);
        }
    }

    #[test]
    fn the_nozzle_moves_and_bad_nozzles_are_refused() {
        let h = world(POUR);
        unsafe {
            // Pour near the right wall from now on.
            assert_eq!(
                rill_set_emitter(h, 0, 0.25, 0.36, 0.0, -1.0, 0.03, 1.0, 300.0),
                1,
                "{}",
                last_error()
            );
            for _ in 0..12 {
                assert_eq!(rill_step(h, 1.0 / 60.0), 1);
            }
            let n = scalars(h).count as usize;
            assert!(n > 30, "{n} poured");
            let x = std::slice::from_raw_parts(rill_positions(h), 2 * n);
            // The stream's particles still in flight (the first ones reach
            // the floor at about frame 11 and splash).
            for i in (0..n).filter(|&i| x[2 * i + 1] > 0.1) {
                assert!(
                    (x[2 * i] - 0.25).abs() < 0.03,
                    "particle at x = {}",
                    x[2 * i]
                );
            }
            // (x, y, dx, dy, width, speed, rate) and the field refused.
            let nan = f32::NAN;
            let bad = [
                (
                    [nan, 0.36, 0.0, -1.0, 0.03, 1.0, 10.0],
                    "emitters[0].position[0]",
                ),
                (
                    [0.15, 0.36, 0.0, 0.0, 0.03, 1.0, 10.0],
                    "emitters[0].direction",
                ),
                (
                    [0.15, 0.36, 0.0, -1.0, f32::INFINITY, 1.0, 10.0],
                    "emitters[0].width",
                ),
                (
                    [0.15, 0.36, 0.0, -1.0, 0.03, -1.0, 10.0],
                    "emitters[0].speed",
                ),
                ([0.15, 0.36, 0.0, -1.0, 0.03, 1.0, nan], "emitters[0].rate"),
                ([0.15, 0.36, 0.0, -1.0, 0.03, 1.0, 1e5], "emitters[0].rate"),
                (
                    [0.5, 0.36, 0.0, -1.0, 0.03, 1.0, 10.0],
                    "emitters[0].position",
                ),
            ];
            for ([x, y, dx, dy, w, v, r], field) in bad {
                assert_refused(rill_set_emitter(h, 0, x, y, dx, dy, w, v, r), field);
            }
            assert_refused(
                rill_set_emitter(h, 1, 0.15, 0.36, 0.0, -1.0, 0.03, 1.0, 10.0),
                "emitters[1]",
            );
            // The nozzle kept its last good settings: still at x = 0.25.
            let m = scalars(h).count as usize;
            for _ in 0..6 {
                assert_eq!(rill_step(h, 1.0 / 60.0), 1);
            }
            let k = scalars(h).count as usize;
            assert!(k > m);
            let x = std::slice::from_raw_parts(rill_positions(h), 2 * k);
            // The jet (not what splashed on the floor) still falls there.
            let jet: Vec<usize> = (0..k).filter(|&i| x[2 * i + 1] > 0.3).collect();
            assert!(!jet.is_empty());
            assert!(jet.iter().all(|&i| (x[2 * i] - 0.25).abs() < 0.03));
            rill_world_free(h);
        }
    }

    #[test]
    fn max_particles_can_be_raised_not_set_below_the_count() {
        let h = world(TANK);
        {
            let n = scalars(h).count as u32;
            assert_eq!(n, 300);
            assert_eq!(rill_set_max_particles(h, 5000), 1, "{}", last_error());
            assert_eq!(scalars(h).capacity as u32, 5000);
            assert_refused(rill_set_max_particles(h, 0), "max_particles");
            assert_refused(rill_set_max_particles(h, n - 1), "max_particles");
            assert_refused(rill_set_max_particles(h, 5_000_000), "max_particles");
            assert_eq!(scalars(h).capacity as u32, 5000);
            assert_eq!(rill_set_max_particles(h, n), 1);
            assert_eq!(scalars(h).capacity as u32, n);
            // Full: a burst adds nothing.
            assert_eq!(rill_burst(h, 0.0, 0.3, 0.03), 0);
            rill_world_free(h);
        }
    }

    #[test]
    fn the_domain_holds_the_container_with_a_margin() {
        let h = world(TANK);
        unsafe {
            assert_eq!(rill_domain(h), 1);
            let d = out(h);
            assert_eq!(d.len(), 4);
            // The box is [-0.15, 0.15] × [0, 0.4]; the margin is two
            // supports (2 × 2.4 dx = 4.8 cm) plus the grid's rounding.
            assert!(d[0] < -0.19 && d[0] > -0.3, "{d:?}");
            assert!(d[1] < -0.04 && d[1] > -0.15, "{d:?}");
            assert!(d[2] > 0.19 && d[3] > 0.44, "{d:?}");
            rill_world_free(h);
        }
    }

    #[test]
    fn a_refused_scene_returns_null_and_names_the_field() {
        let h = world(&POUR.replace("0.01", "-1"));
        assert!(h == 0);
        let e = last_error();
        assert!(e.starts_with("fluid.spacing:"), "{e}");
        assert!(e.contains("out of range"), "{e}");
        let h = world("{ not json");
        assert!(h == 0);
        assert!(!last_error().is_empty());
    }

    #[test]
    fn pouring_adds_particles_at_the_rate_and_views_cover_them() {
        let h = world(POUR);
        assert!(h != 0, "{}", last_error());
        unsafe {
            assert_eq!(scalars(h).count as u32, 0);
            assert_eq!(scalars(h).capacity as u32, 2000);
            assert!(((scalars(h).spacing as f32) - 0.01).abs() < 1e-7);
            for _ in 0..30 {
                assert_eq!(rill_step(h, 1.0 / 60.0), 1, "{}", last_error());
            }
            let t = scalars(h).time;
            assert!((t - 0.5).abs() < 1e-4, "{t}");
            let n = scalars(h).count;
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
        {
            assert_eq!(rill_set_gravity(h, 0.0, -1000.0), 0);
            assert!(last_error().starts_with("gravity[1]:"), "{}", last_error());
            assert_eq!(rill_set_viscosity(h, -1.0), 0);
            assert!(last_error().contains("viscosity"), "{}", last_error());
            assert_eq!(rill_set_viscosity(h, f32::NAN), 0);
            assert_eq!(rill_set_emitter_rate(h, 3, 10.0), 0);
            assert!(last_error().starts_with("emitters[3]"), "{}", last_error());
            assert_eq!(rill_burst(h, 0.15, 0.2, -1.0), -1);
            assert_eq!(rill_push(h, 0.15, 0.2, 0.05, f32::INFINITY, 0.0), 0);
            assert_eq!(rill_set_wind(h, f32::NAN, 0.0, 0.01), 0);
            assert!(
                last_error().starts_with("wind.velocity[0]"),
                "{}",
                last_error()
            );
            assert_eq!(rill_set_wind(h, 0.0, 0.0, -1.0), 0);
            assert!(
                last_error().starts_with("wind.drag_coefficient"),
                "{}",
                last_error()
            );
            assert_eq!(rill_step(h, 0.0), 0);
            // Nothing happened: no particles, no time.
            assert_eq!(scalars(h).count as u32, 0);
            assert_eq!(scalars(h).time, 0.0);
            // Good values are taken.
            assert_eq!(rill_set_gravity(h, 0.0, -2.0), 1);
            assert_eq!(rill_set_viscosity(h, 0.05), 1);
            assert_eq!(rill_set_emitter_rate(h, 0, 50.0), 1);
            assert_eq!(rill_set_wind(h, 5.0, 0.0, 0.01), 1);
            assert_eq!(rill_set_wind(h, 0.0, 0.0, 0.01), 1);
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
            assert_eq!(scalars(h).count as u32, n as u32);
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
    fn no_world_is_an_error_not_a_crash() {
        assert_eq!(rill_step(0, 0.01), 0);
        assert!(
            last_error().contains("no world (handle 0)"),
            "{}",
            last_error()
        );
        assert!(rill_positions(0).is_null());
    }

    /// Regression: `handle()` checked only for null, so a freed or made-up
    /// handle was dereferenced (natively a SIGSEGV; in wasm memory corrupted
    /// silently) and a second `rill_world_free` aborted with "double free".
    /// Handles are now table slots with a generation, checked by every call.
    #[test]
    fn stale_garbage_and_twice_freed_handles_are_refused() {
        let h = world(TANK);
        assert_ne!(h, 0, "{}", last_error());
        assert_eq!(rill_step(h, 1.0 / 60.0), 1);
        assert_eq!(rill_world_free(h), 1);
        // Freed: refused, by every kind of call, and freed only once.
        assert_eq!(rill_step(h, 1.0 / 60.0), 0);
        assert!(
            last_error().contains(&format!("no world with handle {h}")),
            "{}",
            last_error()
        );
        assert_eq!(scalars(h).count as u32, 0);
        assert!(rill_positions(h).is_null());
        assert_eq!(rill_world_free(h), 0);
        // Garbage: never a handle.
        for g in [1, 0xdead_beef, u32::MAX, h + 1] {
            assert_eq!(rill_step(g, 1.0 / 60.0), 0, "handle {g}");
            assert_eq!(rill_world_free(g), 0, "handle {g}");
        }
        // A new world may reuse the slot, under a handle the old one is not.
        let h2 = world(TANK);
        assert_ne!(h2, 0);
        assert_ne!(h2, h);
        assert_eq!(rill_step(h, 1.0 / 60.0), 0);
        assert_eq!(rill_step(h2, 1.0 / 60.0), 1);
        assert_eq!(rill_world_free(h2), 1);
    }

    /// Regression: `rill_set_max_particles(4_000_000)` was accepted though
    /// its buffers (about 2.5 GB) exceed what a browser gives a page. The
    /// module now has a memory budget (1 GiB unless set), which worlds and
    /// capacity changes are checked against, with the other live worlds.
    #[test]
    fn worlds_and_capacities_past_the_memory_budget_are_refused() {
        let h = world(TANK);
        assert_ne!(h, 0, "{}", last_error());
        assert_eq!(rill_set_max_particles(h, 4_000_000), 0);
        let e = last_error();
        assert!(
            e.starts_with("max_particles: 4000000 particles need about 8192 MB")
                && e.contains("memory budget of 1074 MB"),
            "{e}"
        );
        assert_eq!(
            (scalars(h).capacity as u32),
            3000,
            "a refused change changes nothing"
        );
        assert_eq!(rill_set_max_particles(h, 100_000), 1);
        // A scene asking for as many: refused before it is built.
        let big = TANK.replace("\"max_particles\": 3000", "\"max_particles\": 4000000");
        assert_eq!(world(&big), 0);
        assert!(last_error().contains("memory budget"), "{}", last_error());
        // Two worlds share the budget.
        let near = TANK.replace("\"max_particles\": 3000", "\"max_particles\": 450000");
        assert_eq!(
            world(&near),
            0,
            "450k beside the 100k world: 922 MB + 205 MB > 1,074 MB"
        );
        assert!(
            last_error().contains("for the other worlds"),
            "{}",
            last_error()
        );
        // A smaller budget refuses what the default allowed; out of range is refused.
        assert_eq!(rill_set_memory_budget(1.0), 0);
        assert_eq!(rill_set_memory_budget(f64::NAN), 0);
        assert_eq!(rill_set_memory_budget((16u64 << 20) as f64), 1);
        assert_eq!(rill_set_max_particles(h, 50_000), 0);
        assert_eq!(rill_set_memory_budget(DEFAULT_MEMORY_BUDGET), 1);
        assert_eq!(rill_world_free(h), 1);
    }

    /// Regression: `rill_free`, `rill_world_new` and `rill_add_body`
    /// trusted the caller's pointer and length. Buffers are now recorded by
    /// `rill_alloc`, and calls are checked against that record.
    #[test]
    fn buffers_not_from_rill_alloc_are_refused() {
        let text = TANK.as_bytes();
        // A buffer of the caller's own, not from rill_alloc.
        assert_eq!(rill_world_new(text.as_ptr(), text.len()), 0);
        assert!(
            last_error().contains("not inside a buffer from rill_alloc"),
            "{}",
            last_error()
        );
        let p = rill_alloc(text.len());
        // SAFETY: `p` has room for text.len() bytes.
        unsafe { std::ptr::copy_nonoverlapping(text.as_ptr(), p, text.len()) };
        // Past the buffer's end.
        assert_eq!(rill_world_new(p, text.len() + 1), 0);
        assert_eq!(rill_world_new(p.wrapping_add(1), text.len()), 0);
        // Inside it: accepted.
        let h = rill_world_new(p, text.len());
        assert_ne!(h, 0, "{}", last_error());
        // Freed with another length, or twice: refused, freed once.
        assert_eq!(rill_free(p, text.len() + 8), 0);
        assert_eq!(rill_free(p, text.len()), 1);
        assert_eq!(rill_free(p, text.len()), 0);
        assert!(
            last_error().contains("not a buffer from rill_alloc"),
            "{}",
            last_error()
        );
        // Freed: no longer readable through the exports.
        assert_eq!(rill_world_new(p, text.len()), 0);
        let body = r#"{"shape": {"ball": {"radius": 0.02}}, "density": 500, "position": [0, 0.3]}"#;
        assert_eq!(
            crate::bodies::rill_add_body(h, body.as_ptr(), body.len()),
            -1
        );
        assert!(last_error().starts_with("body:"), "{}", last_error());
        assert_eq!(rill_world_free(h), 1);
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
            assert!(h != 0, "{name}: {}", last_error());
            {
                for _ in 0..6 {
                    assert_eq!(rill_step(h, 1.0 / 60.0), 1, "{name}: {}", last_error());
                }
                assert!((scalars(h).count as u32) > 0, "{name}: nothing poured");
                rill_world_free(h);
            }
        }
        assert!(
            seen >= 4,
            "expected the four pour-*.json scenes, found {seen}"
        );
    }
}

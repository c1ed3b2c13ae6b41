//! The threaded module's pool (feature `threads`): the engine's data-parallel
//! loops (`rill::par`, rayon) on threads that are Web Workers sharing this
//! module's memory.
//!
//! WebAssembly has no threads of its own: `std::thread::spawn` is not
//! supported on `wasm32-unknown-unknown`. So the pool is rayon's global pool
//! built with a spawn handler that does not start threads but keeps each
//! thread's [`rayon::ThreadBuilder`] to a queue. JavaScript first starts one
//! Web Worker per thread, instantiates this module there over the same
//! shared memory, gives the instance its own stack and thread-local block
//! ([`rill_thread_alloc`], then `__stack_pointer` and `__wasm_init_tls`, which
//! the build exports), and calls [`rill_thread_enter`], which waits for a
//! builder and runs the rayon worker loop, never to return; then it builds
//! the pool ([`rill_threads_start`]), which returns once every thread has
//! started. This is what `wasm-bindgen-rayon` does, without wasm-bindgen
//! (see `packages/rill/src/threads.ts`).
//!
//! The loops cut their work into the same fixed chunks for any thread count
//! (`rill::par`), so a world's state is bit-identical to the single-threaded
//! module's and to the native build's (`web/test/unit/lockstep.test.ts`).
//!
//! The thread that calls into the module (the app's simulation worker) waits
//! for the pool with `memory.atomic.wait32`, which browsers allow in workers
//! only: the threaded module must not be driven from a page's main thread.

use crate::set_error;
use std::alloc::{alloc_zeroed, Layout};
use std::collections::VecDeque;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Condvar, Mutex};

/// Most pool threads (the app offers 1–16).
pub const MAX_THREADS: u32 = 64;

/// Each worker's shadow stack, bytes (the main thread's is the linker's
/// default, 1 MiB).
pub const STACK_BYTES: usize = 1 << 20;

/// The builders the spawn handler hands to the waiting workers.
static QUEUE: Mutex<VecDeque<rayon::ThreadBuilder>> = Mutex::new(VecDeque::new());
/// Signalled when a builder is queued.
static QUEUED: Condvar = Condvar::new();
/// Threads of the built pool (0: not built).
static BUILT: AtomicU32 = AtomicU32::new(0);

/// Builds the pool with `n` threads (1 to [`MAX_THREADS`]). Its `n` workers
/// must already wait in [`rill_thread_enter`]: rayon returns only once every
/// thread of the pool has started. Returns 1, or 0 with the error set: `n`
/// out of range, or a pool already built (its size is fixed for the
/// module's life).
#[no_mangle]
pub extern "C" fn rill_threads_start(n: u32) -> i32 {
    if n == 0 || n > MAX_THREADS {
        set_error(format!("threads: {n} is out of range [1, {MAX_THREADS}]"));
        return 0;
    }
    if BUILT.load(Ordering::Relaxed) > 0 {
        set_error("threads: the pool is built already");
        return 0;
    }
    let built = rayon::ThreadPoolBuilder::new()
        .num_threads(n as usize)
        .thread_name(|k| format!("rill-{k}"))
        .spawn_handler(|thread| {
            let mut q = QUEUE.lock().map_err(|_| std::io::ErrorKind::Other)?;
            q.push_back(thread);
            QUEUED.notify_one();
            Ok(())
        })
        .build_global();
    match built {
        Ok(()) => {
            BUILT.store(n, Ordering::Relaxed);
            1
        }
        Err(e) => {
            set_error(format!("threads: the pool cannot be built ({e})"));
            0
        }
    }
}

/// A pool thread: waits for a builder from [`rill_threads_start`] and runs
/// rayon's worker loop, which never returns while the module lives. Called
/// by a Web Worker after it has set its stack and thread-local block.
#[no_mangle]
pub extern "C" fn rill_thread_enter() {
    let builder = {
        let Ok(mut q) = QUEUE.lock() else { return };
        loop {
            if let Some(b) = q.pop_front() {
                break b;
            }
            q = match QUEUED.wait(q) {
                Ok(q) => q,
                Err(_) => return,
            };
        }
    };
    builder.run();
}

/// Panics on the pool's first thread while the caller waits for it: what
/// an engine bug inside a parallel loop does. Only for the browser test of
/// how the page learns of it (`web/test/e2e`, "a pool thread that fails"):
/// the pool thread's worker reports the panic to the page, since the caller
/// waits for good. Returns only where the pool does not exist yet (0, with
/// the error set).
#[no_mangle]
pub extern "C" fn rill_debug_pool_panic() -> i32 {
    if BUILT.load(Ordering::Relaxed) == 0 {
        set_error("threads: the pool has not started");
        return 0;
    }
    rayon::broadcast(|c| {
        if c.index() == 0 {
            panic!("a test panic on pool thread 0 (rill_debug_pool_panic)");
        }
    });
    1
}

/// A new thread's memory: a shadow stack of [`STACK_BYTES`] and a
/// thread-local block of `tls_size` bytes aligned to `tls_align` (the
/// module's `__tls_size` and `__tls_align`). Returns the address of two
/// `u32`s, the stack's top (16-aligned; the stack grows down) and the block,
/// or 0 with the error set. Called by the thread that starts the worker:
/// the new instance cannot call Rust before it has a stack. Never freed (a
/// pool thread lives as long as the module).
#[no_mangle]
pub extern "C" fn rill_thread_alloc(tls_size: usize, tls_align: usize) -> usize {
    let layout = |size: usize, align: usize| Layout::from_size_align(size.max(16), align.max(16));
    let (Ok(stack), Ok(tls), Ok(out)) = (
        layout(STACK_BYTES, 16),
        layout(tls_size, tls_align),
        Layout::from_size_align(8, 4),
    ) else {
        set_error(format!(
            "threads: no layout for a thread-local block of {tls_size} bytes aligned to {tls_align}"
        ));
        return 0;
    };
    // SAFETY: the layouts have non-zero sizes.
    let (s, t, o) = unsafe { (alloc_zeroed(stack), alloc_zeroed(tls), alloc_zeroed(out)) };
    if s.is_null() || t.is_null() || o.is_null() {
        set_error("threads: out of memory for a new thread");
        return 0;
    }
    let words = o as *mut u32;
    // SAFETY: `o` holds two aligned u32s.
    unsafe {
        words.write((s as usize + STACK_BYTES) as u32);
        words.add(1).write(t as u32);
    }
    o as usize
}

/// Whether the pool is built: the threaded module refuses worlds before
/// that, since rayon would otherwise try to start a pool of its own with
/// `std::thread`, which WebAssembly lacks, and panic.
#[cfg(target_arch = "wasm32")]
pub(crate) fn ready() -> Result<(), String> {
    if BUILT.load(Ordering::Relaxed) > 0 {
        Ok(())
    } else {
        Err(
            "threads: this is the threaded module; call rill_threads_start before making a world"
                .into(),
        )
    }
}

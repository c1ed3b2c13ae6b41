// The threaded engine module's pool (crates/rill-wasm/src/threads.rs): the
// engine's data-parallel loops on Web Workers that share the module's memory.
//
// The module (rill-mt.wasm, built with shared memory and atomics)
// imports its memory. The thread that drives it makes a shared memory and
// instantiates the module over it. For each of n pool threads it allocates a
// stack and a thread-local block in the module and starts a worker, which
// instantiates the same compiled module over the same memory, sets its own
// `__stack_pointer` and `__wasm_init_tls` to them, and enters the pool
// (`rill_thread_enter`: it waits for its rayon thread, then runs it, never
// to return). Once all n wait, the driving thread builds the rayon pool
// (`rill_threads_start`), which hands each waiting worker its thread.
// Works in the app's simulation worker and in Node (worker_threads), never
// on a page's main thread: the driving thread waits for the pool with
// `memory.atomic.wait32`.

import { THREAD_FUNCTIONS } from './exports.gen.js';
import type { ThreadFunctions } from './exports.gen.js';

/** The module's memory: 32 MiB to start (the linker's `--initial-memory`),
 * up to 4 GiB (`--max-memory`), in 64 KiB pages. */
export const MEMORY_PAGES = { initial: 512, maximum: 65536 } as const;

/** Most pool threads the module accepts (threads.rs `MAX_THREADS`). */
export const MAX_THREADS = 64;

/** What a pool thread's worker is sent. */
export interface ThreadStart {
  module: WebAssembly.Module;
  memory: WebAssembly.Memory;
  /** Top of the thread's stack (it grows down). */
  stackTop: number;
  /** The thread's thread-local block. */
  tls: number;
  /** The BroadcastChannel on which the thread says it failed (a
   * PoolFailure), if any: the driving thread then waits on the pool for
   * good and cannot hear its worker, so whoever owns that thread (the page)
   * listens here instead. */
  failures?: string;
}

/** What a failed pool thread broadcasts on its ThreadStart's `failures`. */
export interface PoolFailure {
  type: 'poolFailed';
  message: string;
}

export function isPoolFailure(x: unknown): x is PoolFailure {
  if (typeof x !== 'object' || x === null) return false;
  const m = x as Record<string, unknown>;
  return m.type === 'poolFailed' && typeof m.message === 'string';
}

/** What a pool thread's worker answers once it is about to enter the loop,
 * or when it could not. */
export type ThreadReply = { type: 'running' } | { type: 'failed'; message: string };

/** The engine's last error, as the module keeps it for the calling thread
 * (thread-local: a pool thread reads its own), or null for none. */
export interface LastErrorExports {
  rill_last_error_ptr(): number;
  rill_last_error_len(): number;
}

const decoder = new TextDecoder();

/** The last error's text in `memory`, or null if there is none. */
export function readLastError(x: LastErrorExports, memory: WebAssembly.Memory): string | null {
  const len = x.rill_last_error_len();
  if (len === 0) return null;
  const ptr = x.rill_last_error_ptr() >>> 0;
  // A copy: browsers' TextDecoder refuses a view of shared memory (the
  // threaded module's).
  return decoder.decode(new Uint8Array(memory.buffer, ptr, len).slice());
}

/** The threaded module's exports besides the engine's own: its functions
 * (generated, exports.gen.ts) and what the linker exports for each thread
 * to set itself up (web/scripts/build-wasm.sh's `--export` list). */
export interface ThreadExports extends LastErrorExports, ThreadFunctions {
  __stack_pointer: WebAssembly.Global;
  __tls_size: WebAssembly.Global;
  __tls_align: WebAssembly.Global;
  __wasm_init_tls(tls: number): void;
}

/** The threaded module's exports, checked: every function of
 * `THREAD_FUNCTIONS` and the linker's, or what is missing. */
export function checkThreadExports(e: WebAssembly.Exports): ThreadExports | string {
  const names = [...THREAD_FUNCTIONS, '__wasm_init_tls'];
  const missing = names.filter((n) => typeof e[n] !== 'function');
  for (const g of ['__stack_pointer', '__tls_size', '__tls_align']) {
    if (!(e[g] instanceof WebAssembly.Global)) missing.push(g);
  }
  return missing.length > 0 ? missing.join(', ') : (e as unknown as ThreadExports);
}

/** Is this module the threaded build (it imports its memory)? */
export function isThreaded(module: WebAssembly.Module): boolean {
  return WebAssembly.Module.imports(module).some((i) => i.kind === 'memory');
}

/** Can this context run the threaded module: shared memory that can be
 * posted to workers (a page must be cross-origin isolated for that), and
 * workers to post it to? Otherwise the reason, for the page to show. */
export function threadSupport(): { ok: true } | { ok: false; why: string } {
  if (typeof SharedArrayBuffer === 'undefined') {
    return { ok: false, why: 'SharedArrayBuffer is missing (the page is not cross-origin isolated)' };
  }
  const g = globalThis as { crossOriginIsolated?: boolean };
  if (g.crossOriginIsolated === false) {
    return { ok: false, why: 'the page is not cross-origin isolated (COOP/COEP headers)' };
  }
  try {
    new WebAssembly.Memory({ initial: 1, maximum: 1, shared: true });
  } catch (e) {
    return { ok: false, why: `shared WebAssembly memory is refused (${String(e)})` };
  }
  return { ok: true };
}

/** A fresh memory for one instance of the threaded module. */
export function sharedMemory(): WebAssembly.Memory {
  return new WebAssembly.Memory({ ...MEMORY_PAGES, shared: true });
}

/** In a pool thread's worker (the browser's or Node's): instantiate, set
 * this thread's stack and thread-local block, and enter the pool's loop.
 * `reply` hears `running` just before the loop is entered, and `failed` if
 * the thread fails (a failed instantiation, or a trap: a Rust panic, whose
 * message is this thread's last error); a failure is also posted on
 * `m.failures`, since the thread that started this one then waits on the
 * pool and will not read the reply. Returns only once it failed. */
export function runThread(m: ThreadStart, reply: (r: ThreadReply) => void): void {
  let x: ThreadExports | null = null;
  try {
    const instance = new WebAssembly.Instance(m.module, { env: { memory: m.memory } });
    x = instance.exports as unknown as ThreadExports;
    x.__stack_pointer.value = m.stackTop;
    x.__wasm_init_tls(m.tls);
    reply({ type: 'running' });
    x.rill_thread_enter();
  } catch (e) {
    const panic = e instanceof WebAssembly.RuntimeError && x !== null ? readLastError(x, m.memory) : null;
    const message = panic ?? (e instanceof Error ? e.message : String(e));
    reply({ type: 'failed', message });
    if (m.failures !== undefined) {
      const channel = new BroadcastChannel(m.failures);
      const failure: PoolFailure = { type: 'poolFailed', message };
      channel.postMessage(failure);
      channel.close();
    }
  }
}

/** A started worker of the pool, as the driving thread holds it. */
export interface PoolWorker {
  terminate(): void;
}

/** Starts a pool thread's worker with its ThreadStart; `running` resolves
 * when the worker says it is about to wait for its thread (or rejects with
 * its reason). */
export type SpawnThread = (start: ThreadStart) => { worker: PoolWorker; running: Promise<void> };

/**
 * Builds the module's pool of `n` threads, each started by `spawn`.
 * Resolves with the workers once every thread runs; the driving thread must
 * not call into the engine before that. On failure the workers started so
 * far are terminated.
 */
export async function startPool(
  x: ThreadExports,
  module: WebAssembly.Module,
  memory: WebAssembly.Memory,
  n: number,
  spawn: SpawnThread,
  lastError: () => string,
  failures?: string,
): Promise<PoolWorker[]> {
  if (!Number.isInteger(n) || n < 1 || n > MAX_THREADS) {
    throw new Error(`threads: ${String(n)} is out of range [1, ${String(MAX_THREADS)}]`);
  }
  const tlsSize = Number(x.__tls_size.value);
  const tlsAlign = Number(x.__tls_align.value);
  const workers: PoolWorker[] = [];
  const running: Promise<void>[] = [];
  try {
    for (let k = 0; k < n; k++) {
      const block = x.rill_thread_alloc(tlsSize, tlsAlign) >>> 0;
      if (block === 0) throw new Error(lastError());
      const words = new Uint32Array(memory.buffer, block, 2);
      const start: ThreadStart = { module, memory, stackTop: words[0] ?? 0, tls: words[1] ?? 0 };
      const started = spawn(failures === undefined ? start : { ...start, failures });
      workers.push(started.worker);
      running.push(started.running);
    }
    await Promise.all(running);
    // Every worker waits in rill_thread_enter: this returns once each has
    // taken its thread.
    if (x.rill_threads_start(n) !== 1) throw new Error(lastError());
  } catch (e) {
    for (const w of workers) w.terminate();
    throw e;
  }
  return workers;
}

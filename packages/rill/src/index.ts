// rill: real-time 2D liquid (smoothed particle hydrodynamics) in
// WebAssembly, for browsers and Node. `World.fromScene(scene)` is the
// place to start; see README.md.

export { Engine, EngineError, World } from './engine.js';
export type { Blobs, BodyForce, Flow, Nozzle, Outlet, WasmSource } from './engine.js';
export { BODY_FLOATS } from './types.js';
export type { BodyStateIn, ContainerPose } from './types.js';
export type * from './scene.gen.js';
export type { RillScene as Scene } from './scene.gen.js';
// The threaded module's pool (an app that runs rill-mt.wasm on Web Workers).
export { isPoolFailure, MAX_THREADS, MEMORY_PAGES, runThread, threadSupport } from './threads.js';
export type { PoolWorker, SpawnThread, ThreadReply, ThreadStart } from './threads.js';

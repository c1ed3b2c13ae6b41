import { describe, expect, it } from 'vitest';
import { BODY_FLOATS, isFromWorker, isToWorker } from '../../src/protocol';
import type { BodyDrop, FromWorker, PoseMsg, ToWorker } from '../../src/protocol';

const drop: BodyDrop = {
  shape: { box: { width: 0.08, height: 0.02 } },
  density: 600,
  position: [0.05, 0.3],
  material: 'wood',
};

const nozzle = { x: 0, top: 0.2, depth: 0.04, width: 0.066, speed: 1.1, rate: 100 };

describe('messages to the worker', () => {
  const good: ToWorker[] = [
    { type: 'init', requestId: 1, scene: '{}', nozzle, wasmUrl: 'http://x/rill.wasm', wasmThreadsUrl: 'http://x/rill-mt.wasm', threads: 1, failureChannel: 'c' },
    { type: 'init', requestId: 1, scene: '{}', nozzle, wasmUrl: 'http://x/rill.wasm', wasmThreadsUrl: 'http://x/rill-mt.wasm', threads: 16, failureChannel: 'c' },
    { type: 'setParams', gravity: 3 },
    { type: 'setParams' },
    { type: 'setParams', tilt: 30, size: 1.5, capacity: 2250 },
    { type: 'setParams', drain: true, drainWidth: 0.05 },
    { type: 'setParams', pourRate: 0 },
    { type: 'play' },
    { type: 'pause' },
    { type: 'step' },
    { type: 'burst', x: 0.1, y: 0.2, radius: 0.03 },
    { type: 'explode', x: 0.1, y: 0.2, impulse: 2, radius: 0.05 },
    { type: 'force', x: 0, y: 0, radius: 0.05, dvx: 1, dvy: -1 },
    { type: 'dropBody', requestId: 4, body: drop },
    { type: 'dropBody', requestId: 5, body: { ...drop, shape: { ball: { radius: 0.03 } }, material: 'custom' } },
    { type: 'dragBody', index: 0, gx: 0.01, gy: -0.02, x: 0.1, y: 0.3 },
    { type: 'releaseBody', index: 2 },
    { type: 'clearBodies' },
    { type: 'debugPoolPanic' },
  ];

  it.each(good)('accepts $type', (m) => {
    expect(isToWorker(m)).toBe(true);
  });

  it.each([
    null,
    42,
    { type: 'explode' },
    { type: 'reset' },
    { type: 'init', requestId: 1, scene: 5, nozzle, wasmUrl: '' },
    { type: 'init', requestId: 1, scene: '{}', wasmUrl: '' },
    { type: 'init', requestId: 1, scene: '{}', nozzle: { ...nozzle, depth: Number.NaN }, wasmUrl: '' },
    { type: 'init', requestId: 1, scene: '{}', nozzle, wasmUrl: 'a', threads: 2 },
    { type: 'init', requestId: 1, scene: '{}', nozzle, wasmUrl: 'a', wasmThreadsUrl: 'b', threads: 0, failureChannel: 'c' },
    { type: 'init', requestId: 1, scene: '{}', nozzle, wasmUrl: 'a', wasmThreadsUrl: 'b', threads: 2 },
    { type: 'init', requestId: 1, scene: '{}', nozzle, wasmUrl: 'a', wasmThreadsUrl: 'b', threads: 2.5, failureChannel: 'c' },
    { type: 'init', requestId: 1, scene: '{}', nozzle, wasmUrl: 'a', wasmThreadsUrl: 'b', threads: 65, failureChannel: 'c' },
    { type: 'setParams', gravity: 'high' },
    { type: 'setParams', viscosity: Number.NaN },
    { type: 'setParams', tilt: Number.POSITIVE_INFINITY },
    { type: 'setParams', drain: 1 },
    { type: 'setParams', drainWidth: '0.04' },
    { type: 'burst', x: 0.1, y: 0.2 },
    { type: 'explode', x: 0.1, y: 0.2, radius: 0.05 },
    { type: 'explode', x: 0.1, y: 0.2, impulse: Number.NaN, radius: 0.05 },
    { type: 'force', x: 0, y: 0, radius: 0.05, dvx: Number.POSITIVE_INFINITY, dvy: 0 },
    { type: 'dropBody', body: drop },
    { type: 'dropBody', requestId: 1, body: { ...drop, density: Number.NaN } },
    { type: 'dropBody', requestId: 1, body: { ...drop, material: 'steel' } },
    { type: 'dropBody', requestId: 1, body: { ...drop, position: [0.1] } },
    { type: 'dropBody', requestId: 1, body: { ...drop, shape: { box: { width: 0.1 } } } },
    { type: 'dropBody', requestId: 1, body: { ...drop, shape: { box: { width: 0.1, height: 0.1 }, ball: { radius: 1 } } } },
    { type: 'dropBody', requestId: 1, body: { ...drop, shape: { polygon: { vertices: [] } } } },
    { type: 'dragBody', index: -1, gx: 0, gy: 0, x: 0, y: 0 },
    { type: 'dragBody', index: 1.5, gx: 0, gy: 0, x: 0, y: 0 },
    { type: 'dragBody', index: 0, gx: Number.NaN, gy: 0, x: 0, y: 0 },
    { type: 'dragBody', index: 0, gx: 0, gy: 0, x: 0 },
    { type: 'releaseBody' },
  ])('refuses %j', (m) => {
    expect(isToWorker(m)).toBe(false);
  });
});

describe('messages from the worker', () => {
  const pose: PoseMsg = { x: 0, y: 0.2, tilt: 10, scale: 1, targetTilt: 30, targetScale: 1, moving: true };
  const frame: FromWorker = {
    type: 'frame',
    count: 2,
    time: 0.5,
    positions: new Float32Array(4),
    velocities: new Float32Array(4),
    playing: true,
    pose,
    walls: null,
    domain: null,
    bodies: new Float32Array(BODY_FLOATS),
  };

  it('accepts a frame whose arrays match its count, with or without new walls', () => {
    expect(isFromWorker(frame)).toBe(true);
    expect(isFromWorker({ ...frame, walls: new Float32Array(8), domain: [-1, -1, 1, 1] })).toBe(true);
    expect(isFromWorker({ ...frame, walls: new Float32Array(6) })).toBe(false);
    expect(isFromWorker({ ...frame, domain: [0, 0, 1] })).toBe(false);
    expect(isFromWorker({ ...frame, pose: { ...pose, moving: 'yes' } })).toBe(false);
    expect(isFromWorker({ ...frame, positions: new Float32Array(3) })).toBe(false);
    expect(isFromWorker({ ...frame, positions: [0, 0, 0, 0] })).toBe(false);
  });

  it('accepts a frame whose body states are whole bodies, in one Float32Array', () => {
    expect(isFromWorker({ ...frame, bodies: new Float32Array(0) })).toBe(true);
    expect(isFromWorker({ ...frame, bodies: new Float32Array(3 * BODY_FLOATS) })).toBe(true);
    expect(isFromWorker({ ...frame, bodies: new Float32Array(BODY_FLOATS + 1) })).toBe(false);
    expect(isFromWorker({ ...frame, bodies: Array.from({ length: BODY_FLOATS }, () => 0) })).toBe(false);
    const noBodies: Record<string, unknown> = { ...frame };
    delete noBodies.bodies;
    expect(isFromWorker(noBodies)).toBe(false);
  });

  it('accepts the list of bodies with their outlines, densities and materials', () => {
    const square = new Float32Array([-0.04, -0.04, 0.04, -0.04, 0.04, 0.04, -0.04, 0.04]);
    const m: FromWorker = {
      type: 'bodies',
      shapes: [
        { outline: square, density: 600, material: 'wood' },
        { outline: square, density: null, material: 'custom' },
      ],
      dropped: { requestId: 7, index: 1 },
    };
    expect(isFromWorker(m)).toBe(true);
    expect(isFromWorker({ ...m, shapes: [], dropped: null })).toBe(true);
    expect(isFromWorker({ ...m, shapes: [{ outline: square.subarray(0, 4), density: 600, material: 'wood' }] })).toBe(false);
    expect(isFromWorker({ ...m, shapes: [{ outline: square.subarray(0, 7), density: 600, material: 'wood' }] })).toBe(false);
    expect(isFromWorker({ ...m, shapes: [{ outline: square, density: 600, material: 'gold' }] })).toBe(false);
    expect(isFromWorker({ ...m, shapes: [{ outline: [0, 0, 1, 0, 0, 1], density: 600, material: 'wood' }] })).toBe(false);
    expect(isFromWorker({ ...m, dropped: { requestId: 7, index: -1 } })).toBe(false);
  });

  it('accepts stats with and without a probe reading and a fill level', () => {
    const stats: FromWorker = {
      type: 'stats',
      time: 1,
      count: 10,
      simSpeed: 0.4,
      busyMsPerS: 900,
      stepMs: 12,
      substepsPerFrame: 100,
      stableDt: 0.008,
      probePressure: 1500,
      capacity: 1000,
      fillLevel: 0.1,
      liquidVolume: 0.03,
      flow: { added: 10, removed: 2, inflow: 100, outflow: 5 },
      outlet: { open: true, width: 0.04 },
      maxSpeed: 2,
      maxDensityError: 0.01,
      guardCorrections: 0,
      blobs: { count: 1, largestCircularity: 0.8 },
      playing: true,
    };
    expect(isFromWorker(stats)).toBe(true);
    expect(isFromWorker({ ...stats, blobs: { count: 1 } })).toBe(false);
    expect(isFromWorker({ ...stats, blobs: null })).toBe(false);
    expect(isFromWorker({ ...stats, probePressure: null, fillLevel: null, outlet: null })).toBe(true);
    expect(isFromWorker({ ...stats, simSpeed: 'fast' })).toBe(false);
    expect(isFromWorker({ ...stats, stableDt: Number.NaN })).toBe(false);
    expect(isFromWorker({ ...stats, flow: { added: 1, removed: 0, inflow: 1 } })).toBe(false);
    expect(isFromWorker({ ...stats, outlet: { open: 1, width: 0.04 } })).toBe(false);
  });

  it('accepts errors of known contexts and live keys only', () => {
    const e: FromWorker = { type: 'error', context: 'setParams', message: 'gravity[1]: …', fatal: false };
    expect(isFromWorker(e)).toBe(true);
    expect(isFromWorker({ ...e, key: 'size' })).toBe(true);
    expect(isFromWorker({ ...e, key: 'colour' })).toBe(false);
    expect(isFromWorker({ ...e, context: 'elsewhere' })).toBe(false);
    expect(isFromWorker({ ...e, context: 'dropBody', requestId: 4 })).toBe(true);
    expect(isFromWorker({ ...e, context: 'dragBody' })).toBe(true);
    expect(isFromWorker({ ...e, context: 'clearBodies' })).toBe(true);
    expect(isFromWorker({ ...e, requestId: 'x' })).toBe(false);
  });

  it('accepts ready with walls as a Float32Array', () => {
    const r: FromWorker = {
      type: 'ready',
      requestId: 3,
      walls: new Float32Array(8),
      spacing: 0.01,
      capacity: 1000,
      particleVolume: 1e-4,
      restDensity: 1000,
      pose,
      domain: [-0.3, -0.1, 0.3, 0.5],
      threads: 2,
      threadNote: null,
    };
    expect(isFromWorker(r)).toBe(true);
    expect(isFromWorker({ ...r, threadNote: 'no shared memory' })).toBe(true);
    expect(isFromWorker({ ...r, walls: [] })).toBe(false);
    expect(isFromWorker({ ...r, domain: null })).toBe(false);
    expect(isFromWorker({ ...r, threads: undefined })).toBe(false);
    expect(isFromWorker({ ...r, threadNote: 3 })).toBe(false);
  });
});

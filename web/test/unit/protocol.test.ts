import { describe, expect, it } from 'vitest';
import { isFromWorker, isToWorker } from '../../src/protocol';
import type { FromWorker, ToWorker } from '../../src/protocol';

describe('messages to the worker', () => {
  const good: ToWorker[] = [
    { type: 'init', requestId: 1, scene: '{}', probe: [0, 0.02], wasmUrl: 'http://x/rill.wasm' },
    { type: 'setParams', gravity: 3 },
    { type: 'setParams' },
    { type: 'play' },
    { type: 'pause' },
    { type: 'step' },
    { type: 'reset' },
    { type: 'burst', x: 0.1, y: 0.2, radius: 0.03 },
    { type: 'force', x: 0, y: 0, radius: 0.05, dvx: 1, dvy: -1 },
  ];

  it.each(good)('accepts $type', (m) => {
    expect(isToWorker(m)).toBe(true);
  });

  it.each([
    null,
    42,
    { type: 'explode' },
    { type: 'init', requestId: 1, scene: 5, probe: [0, 0], wasmUrl: '' },
    { type: 'init', requestId: 1, scene: '{}', probe: [0], wasmUrl: '' },
    { type: 'setParams', gravity: 'high' },
    { type: 'setParams', viscosity: Number.NaN },
    { type: 'burst', x: 0.1, y: 0.2 },
    { type: 'force', x: 0, y: 0, radius: 0.05, dvx: Number.POSITIVE_INFINITY, dvy: 0 },
  ])('refuses %j', (m) => {
    expect(isToWorker(m)).toBe(false);
  });
});

describe('messages from the worker', () => {
  const frame: FromWorker = {
    type: 'frame',
    count: 2,
    time: 0.5,
    positions: new Float32Array(4),
    velocities: new Float32Array(4),
    playing: true,
  };

  it('accepts a frame whose arrays match its count', () => {
    expect(isFromWorker(frame)).toBe(true);
    expect(isFromWorker({ ...frame, positions: new Float32Array(3) })).toBe(false);
    expect(isFromWorker({ ...frame, positions: [0, 0, 0, 0] })).toBe(false);
  });

  it('accepts stats with and without a probe reading', () => {
    const stats: FromWorker = {
      type: 'stats',
      time: 1,
      count: 10,
      simSpeed: 0.4,
      busyMsPerS: 900,
      stepMs: 12,
      substepsPerFrame: 100,
      probePressure: 1500,
      maxSpeed: 2,
      maxDensityError: 0.01,
      guardCorrections: 0,
      playing: true,
    };
    expect(isFromWorker(stats)).toBe(true);
    expect(isFromWorker({ ...stats, probePressure: null })).toBe(true);
    expect(isFromWorker({ ...stats, simSpeed: 'fast' })).toBe(false);
  });

  it('accepts errors of known contexts only', () => {
    const e: FromWorker = { type: 'error', context: 'setParams', message: 'gravity[1]: …', fatal: false };
    expect(isFromWorker(e)).toBe(true);
    expect(isFromWorker({ ...e, context: 'elsewhere' })).toBe(false);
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
    };
    expect(isFromWorker(r)).toBe(true);
    expect(isFromWorker({ ...r, walls: [] })).toBe(false);
  });
});

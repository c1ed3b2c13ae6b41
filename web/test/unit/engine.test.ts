// The wasm module as the worker uses it, in Node: public/rill.wasm must be
// built first (npm test builds it).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Engine, EngineError } from '../../src/worker/engine';
import { defaults, PARAMS } from '../../src/params';
import { layout, sceneJson } from '../../src/scene';
import { fillReading } from '../../src/physics/fill';
import { hydrostaticPressure } from '../../src/physics/theory';

let engine: Engine;

beforeAll(async () => {
  const bytes = readFileSync(join(import.meta.dirname, '../../public/rill.wasm'));
  engine = await Engine.instantiate(await Engine.compile(bytes));
});

const small = { ...defaults(), maxParticles: 1000, pourRate: 200 };

describe('engine (rill.wasm)', () => {
  it('pours at the set rate', () => {
    const w = engine.createWorld(JSON.stringify(sceneJson(small)));
    expect(w.count).toBe(0);
    for (let k = 0; k < 30; k++) w.step(1 / 60);
    expect(w.time).toBeCloseTo(0.5, 4);
    expect(w.count).toBeGreaterThanOrEqual(90);
    expect(w.count).toBeLessThanOrEqual(110);
    w.free();
  });

  it('reads positions through views that follow memory growth', () => {
    const w = engine.createWorld(JSON.stringify(sceneJson({ ...small, maxParticles: 20000, fill: 60 })));
    const before = engine.memoryBytes;
    const n = w.count;
    expect(n).toBeGreaterThan(10000);
    w.step(1 / 600);
    const x = w.positionsView();
    expect(x.length).toBe(2 * n);
    expect(x.buffer).toBe(w.velocitiesView().buffer);
    const l = layout({ ...small, maxParticles: 20000, fill: 60 });
    for (let i = 0; i < x.length; i += 2) {
      expect(x[i]).toBeGreaterThanOrEqual(l.bounds.minX);
      expect(x[i]).toBeLessThanOrEqual(l.bounds.maxX);
    }
    // A second large world grows memory: fresh views see the new buffer.
    const w2 = engine.createWorld(JSON.stringify(sceneJson({ ...small, maxParticles: 50000, fill: 80 })));
    expect(engine.memoryBytes).toBeGreaterThan(before);
    expect(x.byteLength).toBe(0); // the old view is detached
    expect(w.positionsView().length).toBe(2 * n);
    w2.free();
    w.free();
  });

  it('refuses a bad scene with the field and the reason', () => {
    const s = sceneJson(small);
    s.fluid.spacing = -1;
    expect(() => engine.createWorld(JSON.stringify(s))).toThrow(/fluid\.spacing: -1 m is out of range/);
    expect(() => engine.createWorld('{"containers": 3}')).toThrow(EngineError);
  });

  it('refuses bad setter values and changes nothing', () => {
    const w = engine.createWorld(JSON.stringify(sceneJson(small)));
    expect(() => {
      w.setGravity(0, -1000);
    }).toThrow(/gravity\[1\]/);
    expect(() => {
      w.setViscosity(-1);
    }).toThrow(/viscosity/);
    expect(() => w.burst(0, 0.2, -1)).toThrow(/radius/);
    expect(w.count).toBe(0);
    w.setGravity(0, -2);
    w.free();
  });

  it('bursts where asked', () => {
    const w = engine.createWorld(JSON.stringify(sceneJson(small)));
    const n = w.burst(0.05, 0.2, 0.03);
    expect(n).toBeGreaterThan(10);
    const x = w.positionsView();
    for (let i = 0; i < x.length; i += 2) {
      expect(Math.hypot((x[i] ?? 0) - 0.05, (x[i + 1] ?? 0) - 0.2)).toBeLessThanOrEqual(0.0301);
    }
    w.free();
  });

  it('reads ρgh at the bottom probe of liquid at rest (the pressure readout)', { timeout: 120_000 }, () => {
    const p = { ...defaults(), fill: 50, maxParticles: 1000, pourRate: 5, solver: PARAMS.solver.default };
    const l = layout(p);
    const w = engine.createWorld(JSON.stringify(sceneJson(p)));
    // Settle for 1.5 s, then average over 1 s as the app does.
    let sum = 0;
    let n = 0;
    for (let k = 0; k < 150; k++) {
      w.step(1 / 60);
      const pr = k >= 90 ? w.pressureAt(l.probe[0], l.probe[1]) : null;
      if (pr !== null) {
        sum += pr;
        n++;
      }
    }
    const f = fillReading(l, w.count, w.particleVolume);
    const predicted = hydrostaticPressure(w.restDensity, 9.81, f.level - l.probe[1]);
    expect(n).toBe(60);
    expect(predicted).toBeGreaterThan(1000);
    expect(Math.abs(sum / n / predicted - 1)).toBeLessThan(0.05);
    w.free();
  });
});

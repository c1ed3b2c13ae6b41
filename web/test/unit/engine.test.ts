// The wasm module as the worker uses it, in Node: public/rill.wasm must be
// built first (npm test builds it).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Engine, EngineError, World } from 'rill-sph';
import type { Scene } from 'rill-sph';
import { defaults } from '../../src/params';
import { contains } from '../../src/geometry/polygon';
import { layout, pourOf, sceneJson } from '../../src/scene';
import { CONTAINER_DEPTH, hydrostaticPressure, DRAIN_CD } from '../../src/physics/theory';
import { DrainRun } from '../../src/physics/torricelli';
import { bodyDrop } from '../../src/bodies';
import { BODY_FLOATS } from '../../src/protocol';

let engine: Engine;

beforeAll(async () => {
  const bytes = readFileSync(join(import.meta.dirname, '../../public/rill.wasm'));
  engine = await Engine.instantiate(await Engine.compile(bytes));
});

// 4.8 L/s: 200 particles/s at 1,000 particles (0.024 L each).
const small = { ...defaults(), maxParticles: 1000, pourFlow: 4.8 };

describe('the package facade', () => {
  const wasm = join(import.meta.dirname, '../../public/rill.wasm');
  const scene: Scene = {
    containers: [{ shape: { rect: { width: 1, height: 1 } }, position: [0, 0.5] }],
    blocks: [{ min: [-0.48, 0.02], max: [0, 0.6] }],
  };

  it('makes a world from a typed scene object, the module found by its path', async () => {
    const w = await World.fromScene(scene, wasm);
    // 0.48 m × 0.58 m at the default 2 cm spacing.
    expect(w.count).toBe(24 * 29);
    w.step(1 / 60);
    expect(w.time).toBeCloseTo(1 / 60, 6);
    w.free();
  });

  it('refuses a scene with the field and the reason, and keeps the engine usable', async () => {
    const bad: Scene = { ...scene, fluid: { spacing: 2 } };
    await expect(World.fromScene(bad, wasm)).rejects.toThrow(/^fluid\.spacing: 2 m is out of range \[0\.0001, 1\] m$/);
    await expect(World.fromScene(bad, wasm)).rejects.toBeInstanceOf(EngineError);
    const w = await World.fromScene(JSON.stringify(scene), await Engine.compile(readFileSync(wasm)));
    expect(w.count).toBe(696);
  });

  it('says where the module is missing', async () => {
    await expect(Engine.load(join(import.meta.dirname, 'no-such.wasm'))).rejects.toThrow(/no-such\.wasm/);
  });
});

describe('bodies through the engine wrapper', () => {
  it('drops, drags, releases and clears bodies, and passes on the refusals', () => {
    const p = { ...small, fill: 40, pour: false, bodyMaterial: 'aluminium' as const };
    const w = engine.createWorld(JSON.stringify(sceneJson(p)));
    const drop = bodyDrop(p, [0, 0.3]);
    expect(w.addBody(JSON.stringify({ shape: drop.shape, density: drop.density, position: drop.position }))).toBe(0);
    expect(w.bodyCount).toBe(1);
    // A 0.08 m square: four corners, ±0.04 m.
    expect(Array.from(w.bodyOutline(0)).map((v) => Math.abs(v))).toEqual(new Array<number>(8).fill(0.04).map(Math.fround));
    // Into the liquid (0.16 m deep): refused with the engine's reason.
    expect(() => w.addBody(JSON.stringify({ shape: drop.shape, density: 600, position: [0, 0.05] }))).toThrow(
      /^bodies\[1\]\.position: the body would cover \d+ particles of liquid$/,
    );
    // Held in the air by its centre for 1 s: it stays up, near the target.
    for (let k = 0; k < 60; k++) {
      w.dragBody(0, 0, 0, -0.05, 0.3);
      w.step(1 / 60);
    }
    const held = w.bodiesView().slice();
    expect(held.length).toBe(BODY_FLOATS);
    expect(Math.hypot((held[0] ?? 0) + 0.05, (held[1] ?? 0) - 0.3)).toBeLessThan(0.02);
    expect(() => {
      w.dragBody(3, 0, 0, 0, 0.3);
    }).toThrow(/^bodies\[3\]: there are only 1 bodies$/);
    expect(() => {
      w.dragBody(0, Number.NaN, 0, 0, 0.3);
    }).toThrow(/bodies\[0\]\.drag\.grab_local\.x/);
    // Let go: aluminium sinks to the floor.
    w.releaseBody(0);
    for (let k = 0; k < 120; k++) w.step(1 / 60);
    expect(w.bodiesView()[1]).toBeLessThan(0.04 + 2 * w.spacing);
    w.clearBodies();
    expect(w.bodyCount).toBe(0);
    expect(w.bodiesView().length).toBe(0);
    w.free();
  });
});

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

  // Issue 18, item 2: the pour rate is a volume flow, so a pour fills the
  // same at any resolution. Q·t against what the engine poured, at three
  // resolutions and after a live change of rate (which also changes the
  // exit speed, as the worker sends it).
  it('pours the litres per second set, at any resolution and after a live change', { timeout: 120_000 }, () => {
    for (const maxParticles of [1000, 10000, 50000]) {
      const p = { ...defaults(), maxParticles, pourFlow: 0.5 };
      const l = layout(p);
      const w = engine.createWorld(JSON.stringify(sceneJson(p)));
      const litresPerParticle = CONTAINER_DEPTH * w.spacing * w.spacing * 1000;
      // One nozzle row is the most the emitter can be ahead or behind.
      const row = (Math.floor(l.nozzle.width / w.spacing) + 1) * litresPerParticle;
      for (let k = 0; k < 60; k++) w.step(1 / 60);
      expect(Math.abs(w.count * litresPerParticle - 0.5), `${String(maxParticles)}: 1 s at 0.5 L/s`).toBeLessThanOrEqual(row);
      const faster = { ...p, pourFlow: 4 };
      const pour = pourOf(l, faster);
      expect(pour.speed).toBeGreaterThan(l.nozzle.speed);
      w.setEmitter(0, { position: [l.nozzle.position[0], l.nozzle.position[1]], direction: [0, -1], width: l.nozzle.width, speed: pour.speed, rate: pour.rate });
      const before = w.count;
      for (let k = 0; k < 30; k++) w.step(1 / 60);
      expect(Math.abs((w.count - before) * litresPerParticle - 2), `${String(maxParticles)}: 0.5 s at 4 L/s`).toBeLessThanOrEqual(row);
      w.free();
    }
  });

  it('reads positions through views that follow memory growth', () => {
    const w = engine.createWorld(JSON.stringify(sceneJson({ ...small, maxParticles: 20000, fill: 60, pour: false })));
    const before = engine.memoryBytes;
    const n = w.count;
    expect(n).toBeGreaterThan(10000);
    w.step(1 / 600);
    const x = w.positionsView();
    expect(x.length).toBe(2 * n);
    expect(x.buffer).toBe(w.velocitiesView().buffer);
    const l = layout({ ...small, maxParticles: 20000, fill: 60, pour: false });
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

  // DFSPH (the app's default) and PBF. PBF's own bound is 7 %: its liquid at
  // rest stays about 2 % compressed (validation_hydrostatic.rs), more at the
  // bottom, where this probe sits; measured 6.0 % here. DFSPH's is 5 %.
  for (const [solver, bound] of [
    ['pbf', 0.07],
    ['dfsph', 0.05],
  ] as const) {
    it(`reads ρgh at the bottom probe of liquid at rest (the pressure readout, ${solver})`, { timeout: 120_000 }, () => {
      const p = { ...defaults(), fill: 50, maxParticles: 1000, pourFlow: 0.12, solver };
      const l = layout(p);
      const w = engine.createWorld(JSON.stringify(sceneJson(p)));
      // Settle for 1.5 s, then average over 1 s as the app does (the probe
      // and the fill level are the engine's, as in the app).
      let sum = 0;
      let predicted = 0;
      let n = 0;
      for (let k = 0; k < 150; k++) {
        w.step(1 / 60);
        const pr = k >= 90 ? (w.probePressures(0)[0] ?? null) : null;
        if (pr !== null) {
          const h = w.fillLevel(0) ?? 0;
          sum += pr;
          // The box stands on y = 0: the level is h above it.
          predicted += hydrostaticPressure(w.restDensity, 9.81, h - l.probe[1]);
          n++;
        }
      }
      expect(n).toBe(60);
      expect(predicted / n).toBeGreaterThan(1000);
      expect(Math.abs(sum / predicted - 1)).toBeLessThan(bound);
      // The volume readout is the particles inside times dx².
      expect(w.liquidVolume(0)).toBeCloseTo(w.count * w.spacing * w.spacing, 6);
      w.free();
    });
  }

  it('turns the walls while running and keeps the liquid inside', { timeout: 120_000 }, () => {
    const p = { ...defaults(), fill: 40, pourFlow: 2.4 };
    const w = engine.createWorld(JSON.stringify(sceneJson(p)));
    const v0 = w.wallsVersion;
    const before = w.walls();
    w.setContainerPose(0, 60, 1);
    expect(w.containerPose(0)).toMatchObject({ tilt: 0, targetTilt: expect.closeTo(60, 4) as number, moving: true });
    let steps = 0;
    while (w.containerPose(0).moving && steps < 120) {
      w.step(1 / 60);
      steps++;
      const poly = w.containerOutline(0);
      const x = w.positionsView();
      let outside = 0;
      for (let i = 0; i < x.length; i += 2) if (!contains(poly, [x[i] ?? 0, x[i + 1] ?? 0])) outside++;
      expect(outside).toBe(0);
    }
    // 60° at 90°/s: 2/3 s, 40 frames (and one to stop).
    expect(steps).toBeGreaterThanOrEqual(40);
    expect(steps).toBeLessThanOrEqual(42);
    expect(w.wallsVersion).not.toBe(v0);
    const after = w.walls();
    // The bottom-left corner (first wall's start) turned 60° about the centre.
    const [cx, cy] = [0, 0.2];
    const t = Math.PI / 3;
    const [x0, y0] = [(before[0] ?? 0) - cx, (before[1] ?? 0) - cy];
    expect(after[0]).toBeCloseTo(cx + Math.cos(t) * x0 - Math.sin(t) * y0, 5);
    expect(after[1]).toBeCloseTo(cy + Math.sin(t) * x0 + Math.cos(t) * y0, 5);
    w.free();
  });

  it('drains through the open outlet, counted as outflow, at about the Torricelli rate', { timeout: 120_000 }, () => {
    const p = { ...defaults(), fill: 60, pour: false };
    const l = layout(p);
    const w = engine.createWorld(JSON.stringify(sceneJson(p)));
    for (let k = 0; k < 30; k++) w.step(1 / 60);
    const h0 = w.fillLevel(0) ?? 0;
    const n0 = w.count;
    expect(h0).toBeGreaterThan(0.2);
    w.setOutlet(0, 0, true, p.drainWidth);
    const run = new DrainRun();
    const sample = (): ReturnType<DrainRun['update']> =>
      run.update({ time: w.time, open: true, applies: true, level: w.fillLevel(0), slot: p.drainWidth, tank: l.floorWidth, g: 9.81 });
    expect(sample()?.h0).toBe(h0);
    for (let k = 0; k < 45; k++) w.step(1 / 60);
    const law = sample();
    const h = w.fillLevel(0) ?? 0;
    const f = w.flow();
    expect(f.removed).toBeGreaterThan(100);
    expect(f.outflow).toBeGreaterThan(100);
    expect(w.count).toBe(n0 - f.removed);
    // 0.75 s after opening the law says 0.22 m → about 0.10 m. Coarse SPH
    // (the slot is under 4 spacings wide) is near it, not on it.
    expect(law).not.toBeNull();
    expect(h).toBeLessThan(h0 - 0.05);
    expect(Math.abs(h - (law?.level ?? 0))).toBeLessThan(0.03);
    expect(DRAIN_CD).toBe(0.61);
    w.free();
  });

  it('reads the blobs of a block of liquid as a 2:1 rectangle', () => {
    // A 0.2 m × 0.1 m block at dx = 0.01 m in a closed box: one blob of
    // every particle, N dx² of area, and the circularity of a 2:1
    // rectangle, 2π/9 = 0.698 with sharp corners and 0.785 with corners
    // rounded to two spacings (the outline's colour field rounds them;
    // the engine's own tests bound it against theory).
    const scene: Scene = {
      fluid: { spacing: 0.01 },
      solver: { method: 'dfsph' },
      containers: [{ outline: [[-0.3, 0], [0.3, 0], [0.3, 0.3], [-0.3, 0.3]] }],
      blocks: [{ min: [-0.1, 0], max: [0.1, 0.1] }],
    };
    const w = engine.createWorld(JSON.stringify(scene));
    const b = w.blobs();
    expect(b.count).toBe(1);
    expect(b.largestParticles).toBe(w.count);
    expect(b.largestArea).toBeCloseTo(w.count * 1e-4, 8);
    expect(b.largestCircularity).toBeGreaterThan((2 * Math.PI) / 9);
    expect(b.largestCircularity).toBeLessThan(0.785);
    expect(b.largestPerimeter).toBeGreaterThan(0.55);
    w.free();
  });

  it('refuses bad live settings with the field and changes nothing', () => {
    const w = engine.createWorld(JSON.stringify(sceneJson(small)));
    const v = w.wallsVersion;
    expect(() => {
      w.setContainerPose(0, Number.NaN, 1);
    }).toThrow(/^containers\[0\]\.tilt_deg: must be a finite number/);
    expect(() => {
      w.setContainerPose(0, 0, 5);
    }).toThrow(/^containers\[0\]\.scale: 5 +is out of range/);
    expect(() => {
      w.setContainerPose(1, 0, 1);
    }).toThrow(/^containers\[1\]: there are only 1 containers/);
    expect(() => {
      w.setOutlet(0, 0, true, Number.NaN);
    }).toThrow(/^containers\[0\]\.outlets\[0\]\.width/);
    expect(() => {
      w.setOutlet(0, 2, true, 0.04);
    }).toThrow(/^containers\[0\]\.outlets\[2\]/);
    expect(() => {
      w.setEmitter(0, { position: [0, 0.5], direction: [0, -1], width: 0.07, speed: 1, rate: 10 });
    }).toThrow(/^emitters\[0\]\.position: is outside every closed container/);
    expect(() => {
      w.setMaxParticles(0);
    }).toThrow(/^max_particles/);
    expect(() => w.fillLevel(3)).toThrow(/^containers\[3\]/);
    expect(w.wallsVersion).toBe(v);
    expect(w.containerPose(0)).toMatchObject({ tilt: 0, targetTilt: 0, targetScale: 1, moving: false });
    expect(w.outlets(0)).toEqual([{ at: [0, expect.closeTo(-0.2, 6) as number], width: expect.closeTo(0.04, 6) as number, open: false }]);
    expect(w.capacity).toBe(1000);
    w.setMaxParticles(4000);
    expect(w.capacity).toBe(4000);
    expect(() => {
      w.setWind(Number.NaN, 0, 0.01);
    }).toThrow(/^wind\.velocity\[0\]/);
    expect(() => {
      w.setWind(5, 0, 20);
    }).toThrow(/^wind\.drag_coefficient/);
    w.free();
  });

  it('blows the top of the liquid along the wind, from the scene and live', { timeout: 120_000 }, () => {
    // The app's tank 40 % full, no pour; 20 m/s to the right at a storm's
    // C_D of 0.3: the liquid within 2 cm of the surface moves right.
    const calm = { ...small, fill: 40, pour: false };
    const windy = { ...calm, windSpeed: 20, windDrag: 0.3 };
    expect(sceneJson(calm)).not.toHaveProperty('wind');
    expect(sceneJson(windy).wind).toEqual({ velocity: [20, 0], drag_coefficient: 0.3 });
    // The mean horizontal velocity of the liquid within BAND m of the fill
    // level: about 90 particles at this resolution. (It was the top 2 cm
    // under the highest particle, a ripple or a drop: 1 to 13 particles,
    // whose mean changed sign when c₀ moved by 0.1 %.)
    const BAND = 0.03;
    const topSpeed = (w: ReturnType<Engine['createWorld']>): number => {
      const x = w.positionsView();
      const v = w.velocitiesView();
      const top = w.fillLevel(0) ?? 0;
      let sum = 0;
      let n = 0;
      for (let i = 0; i < w.count; i++) {
        if ((x[2 * i + 1] ?? -Infinity) > top - BAND) {
          sum += v[2 * i] ?? 0;
          n++;
        }
      }
      expect(n).toBeGreaterThan(50);
      return sum / n;
    };
    // Momentum bound: the wind's stress τ = ρ_air·C_D·U² (1.2 kg/m³) for
    // 0.5 s, all of it kept in the band, would move it at τt/(ρ·BAND).
    const bound = (1.2 * 0.3 * 20 * 20 * 0.5) / (1000 * BAND);
    const run = (p: typeof calm, live: boolean): number => {
      const w = engine.createWorld(JSON.stringify(sceneJson(p)));
      if (live) w.setWind(20, 0, 0.3);
      for (let k = 0; k < 30; k++) w.step(1 / 60);
      const u = topSpeed(w);
      w.free();
      return u;
    };
    expect(Math.abs(run(calm, false))).toBeLessThan(0.01);
    for (const u of [run(windy, false), run(calm, true)]) {
      expect(u).toBeGreaterThan(0.05);
      expect(u).toBeLessThan(bound);
    }
  });
});

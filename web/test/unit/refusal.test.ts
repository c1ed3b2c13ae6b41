import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { defaults } from '../../src/params';
import { sceneJson } from '../../src/scene';
import { actionRefusal, bodyRefusal } from '../../src/ui/refusal';
import { Engine } from 'rill-sph';

describe('bodyRefusal', () => {
  it('says what to do for each refusal of a drop, and keeps the engine text', () => {
    const cases: [string, RegExp][] = [
      ['bodies[0].position: the body would cover 37 particles of liquid', /land inside the liquid \(on 37 particles of it\): click above the liquid/],
      ['bodies[2].position: the body is not wholly inside a closed container', /stick out of the container: click inside it/],
      ['bodies[1].position: the body overlaps bodies[0]', /on another body: click in a clear spot/],
      ['bodies[0].shape.box.width: 0.02 m is out of range [0.0438, 100] m', /too small .*at least 0\.044 m \(four particle spacings\)/],
    ];
    for (const [engine, plain] of cases) {
      const r = bodyRefusal(engine);
      expect(r.text).toMatch(/^Body not dropped: /);
      expect(r.text).toMatch(plain);
      expect(r.text).not.toMatch(/bodies\[/);
      expect(r.details).toBe(engine);
    }
  });

  it('falls back to the engine text as details for a refusal it does not know', () => {
    const r = bodyRefusal('bodies[0].density: 0 kg/m³ is out of range [1, 20000] kg/m³');
    expect(r.text).toBe('Body not dropped: the engine refused it (details below).');
    expect(r.details).toMatch(/density/);
  });
});

// The engine's own words, from rill.wasm (npm test builds it), so that the
// rules follow its messages.
describe('actionRefusal', () => {
  it('says what to do when a size, a capacity or an explosion is refused', async () => {
    const bytes = readFileSync(join(import.meta.dirname, '../../public/rill.wasm'));
    const engine = await Engine.instantiate(await Engine.compile(bytes));
    const w = engine.createWorld(JSON.stringify(sceneJson({ ...defaults(), fill: 60, pour: false })));
    const refused = (f: () => unknown): string => {
      try {
        f();
      } catch (e) {
        return e instanceof Error ? e.message : String(e);
      }
      throw new Error('not refused');
    };
    const cases: [string, RegExp][] = [
      [refused(() => { w.setContainerPose(0, 0, 0.5); }), /^Size not changed: the liquid in the tank would not fit .*Open the drain/],
      [refused(() => { w.setMaxParticles(100); }), /^Size not changed: a container that small holds fewer particles than the \d+ in it now/],
      [refused(() => w.explode(0, 0.1, 10000, 0.05)), /^No explosion: it would throw the liquid here at [\d.]+ m\/s, faster than the engine allows \(50 m\/s\)\. Lower the explosion impulse/],
    ];
    for (const [engineText, plain] of cases) {
      const r = actionRefusal(engineText);
      expect(r, engineText).not.toBeNull();
      expect(r?.text).toMatch(plain);
      expect(r?.text).not.toMatch(/containers\[|max_particles|impulse:/);
      expect(r?.details).toBe(engineText);
    }
    expect(actionRefusal('gravity[1]: -1000 m/s² is out of range')).toBeNull();
    w.free();
  });
});

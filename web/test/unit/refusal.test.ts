import { describe, expect, it } from 'vitest';
import { bodyRefusal } from '../../src/ui/refusal';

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

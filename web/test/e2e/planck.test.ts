// End-to-end: the example page of rill's water in a planck.js world
// (examples/planck.html) in headless Chromium. planck moves a pine box
// (500 kg/m³) and a granite one (2,700 kg/m³); rill's water pushes them.
// Checked against Archimedes, as the Node test of the same loop is
// (test/unit/planck.test.ts): the light box floats, the heavy one sinks.

import assert from 'node:assert/strict';
import { after, before, describe, it } from 'node:test';
import { launch } from '../../scripts/lib/chromium';
import type { Browser } from '../../scripts/lib/chromium';
import { serveDist } from '../../scripts/lib/server';
import type { Served } from '../../scripts/lib/server';
// window.planckDemo is declared in examples/planck-demo.ts (in this project).

let served: Served;
let browser: Browser;

before(async () => {
  served = await serveDist();
  browser = await launch({ width: 1000, height: 800 });
});

after(async () => {
  await browser.close();
  await served.close();
});

void describe('rill water in a planck.js world', () => {
  void it('floats the light box and sinks the heavy one', { timeout: 180_000 }, async () => {
    const page = await browser.context.newPage();
    const errors: string[] = [];
    page.on('console', (m) => {
      if (m.type() === 'error') errors.push(m.text());
    });
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(`${served.url}examples/planck.html`);
    await page.waitForFunction(() => (window.planckDemo?.state().time ?? 0) >= 4 || window.planckDemo?.error, null, {
      timeout: 150_000,
      polling: 500,
    });
    const { state, error } = await page.evaluate(() => ({
      state: window.planckDemo?.state() ?? null,
      error: window.planckDemo?.error ?? null,
    }));
    assert.equal(error, null);
    assert.ok(state !== null);
    assert.deepEqual(errors, []);
    const [pine, granite] = state.boxes;
    assert.ok(pine !== undefined && granite !== undefined);
    // Archimedes: half of the pine box under water (it rides the waves of
    // the drops: 0.44–0.54 over the 4th second in the Node test).
    assert.ok(pine.submerged > 0.35 && pine.submerged < 0.65, `pine ${JSON.stringify(pine)}`);
    // The granite box on the floor (its centre 0.05 m up, plus planck's
    // skins), under water.
    assert.ok(granite.y < 0.075 && granite.submerged > 0.99, `granite ${JSON.stringify(granite)}`);
    assert.ok(Math.abs(granite.vy) < 0.05, `granite ${JSON.stringify(granite)}`);
    await page.close();
  });
});

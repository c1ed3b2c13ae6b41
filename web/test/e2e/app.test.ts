// End-to-end: the built app (web/dist) in Debian's headless Chromium via
// playwright-core, as a person would use it. Small worlds keep these quick
// on two cores with software WebGL.

import assert from 'node:assert/strict';
import { after, before, describe, it } from 'node:test';
import { PNG } from 'pngjs';
import type { Page } from 'playwright-core';
import { launch } from '../../scripts/lib/chromium';
import type { Browser } from '../../scripts/lib/chromium';
import { serveDist } from '../../scripts/lib/server';
import type { Served } from '../../scripts/lib/server';
import type { RillDebug } from '../../src/app';
import { freeFallSpeed } from '../../src/physics/theory';

type State = ReturnType<RillDebug['state']>;

const LONG = { timeout: 180_000 };
let served: Served;
let browser: Browser;

before(async () => {
  served = await serveDist();
  browser = await launch({ width: 1200, height: 800 });
});

after(async () => {
  await browser.close();
  await served.close();
});

interface Opened {
  page: Page;
  errors: string[];
}

async function open(query: string): Promise<Opened> {
  const page = await browser.context.newPage();
  const errors: string[] = [];
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`${served.url}${query}`);
  await page.waitForFunction(() => window.rill?.state().ready === true && window.rill.state().frames > 0, null, {
    timeout: 60_000,
  });
  return { page, errors };
}

function state(page: Page): Promise<State> {
  return page.evaluate(() => {
    const r = window.rill;
    if (r === undefined) throw new Error('no window.rill');
    return r.state();
  });
}

async function positions(page: Page): Promise<number[]> {
  return page.evaluate(() => window.rill?.positions() ?? []);
}

/** Waits until the simulated time reaches t (s). */
async function simUntil(page: Page, t: number): Promise<State> {
  await page.waitForFunction((tt) => (window.rill?.state().time ?? 0) >= tt, t, { timeout: 150_000, polling: 50 });
  return state(page);
}

async function pause(page: Page): Promise<void> {
  await page.locator('#canvas-wrap').hover({ position: { x: 5, y: 5 } });
  await page.keyboard.press('Space');
  await page.waitForFunction(() => window.rill?.state().playing === false, null, { timeout: 30_000 });
  // Frames already in flight when the pause arrived.
  await page.waitForTimeout(200);
}

async function toClient(page: Page, x: number, y: number): Promise<[number, number]> {
  return page.evaluate(([wx, wy]) => window.rill?.worldToClient(wx, wy) ?? [0, 0], [x, y] as [number, number]);
}

// node:test's describe/it return promises the runner itself awaits.
void describe('Liquid Pour Simulator', () => {
  void it('loads with no console errors and starts pouring', LONG, async () => {
    const { page, errors } = await open('');
    const s = await simUntil(page, 0.2);
    assert.ok(s.count > 0, 'nothing poured');
    assert.notEqual(s.renderFormat, 'none', 'no WebGL2 renderer');
    assert.match((await page.locator('#speed-badge').textContent()) ?? '', /sim speed [\d.]+×|paused/);
    await page.waitForTimeout(500);
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('pours at the set rate (within 10 %)', LONG, async () => {
    const { page, errors } = await open('?pourRate=200&maxParticles=1000');
    const a = await simUntil(page, 0.2);
    const b = await simUntil(page, a.time + 1.0);
    const rate = (b.count - a.count) / (b.time - a.time);
    assert.ok(Math.abs(rate - 200) <= 20, `measured ${rate.toFixed(1)} particles/s for 200`);
    // The readout shows the same count a person sees.
    const shown = (await page.locator('[data-readout="particles"]').textContent()) ?? '';
    assert.match(shown, /^[\d,]+ \/ 1,000$/);
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('adds a burst where the canvas is clicked', LONG, async () => {
    const { page } = await open('?pourRate=5&maxParticles=1000');
    await pause(page);
    const before = await state(page);
    const target: [number, number] = [-0.08, 0.25]; // upper left: dry, away from the jet
    const radius = Math.max(0.025, 3 * before.spacing);
    const near = (xs: number[]): number[][] => {
      const out: number[][] = [];
      for (let i = 0; i + 1 < xs.length; i += 2) {
        const x = xs[i] ?? 0;
        const y = xs[i + 1] ?? 0;
        if (Math.hypot(x - target[0], y - target[1]) <= radius + before.spacing) out.push([x, y]);
      }
      return out;
    };
    assert.equal(near(await positions(page)).length, 0, 'the target area should start dry');
    const [cx, cy] = await toClient(page, target[0], target[1]);
    await page.mouse.click(cx, cy);
    await page.waitForFunction((n) => (window.rill?.state().count ?? 0) > n, before.count, { timeout: 30_000 });
    const after = await state(page);
    const added = after.count - before.count;
    const expected = (Math.PI * radius * radius) / (before.spacing * before.spacing);
    assert.ok(added > 0.6 * expected && added < 1.4 * expected, `added ${added}, expected about ${expected.toFixed(0)}`);
    const hit = near(await positions(page));
    assert.equal(hit.length, added, 'every new particle is at the clicked place');
    const mx = hit.reduce((s, p) => s + (p[0] ?? 0), 0) / hit.length;
    const my = hit.reduce((s, p) => s + (p[1] ?? 0), 0) / hit.length;
    assert.ok(Math.hypot(mx - target[0], my - target[1]) < before.spacing, `burst centred at (${mx}, ${my})`);
    await page.close();
  });

  void it('pours faster under higher gravity', LONG, async () => {
    const frames = 8;
    const drop = async (page: Page): Promise<{ drop: number; t: number }> => {
      await page.getByRole('button', { name: 'Reset' }).click();
      await page.waitForFunction(() => window.rill?.state().count === 0, null, { timeout: 30_000 });
      for (let k = 0; k < frames; k++) await page.getByRole('button', { name: 'Step' }).click();
      await page.waitForFunction((f) => (window.rill?.state().time ?? 0) >= f / 60 - 1e-6, frames, {
        timeout: 60_000,
      });
      const xs = await positions(page);
      const nozzleY = await page.evaluate(() => window.rill?.layout().nozzle.position[1] ?? 0);
      let low = Infinity;
      for (let i = 1; i < xs.length; i += 2) low = Math.min(low, xs[i] ?? Infinity);
      return { drop: nozzleY - low, t: (await state(page)).time };
    };
    // g = 2 from the URL; then 15 typed into the control (a live change that
    // Reset must keep).
    const { page, errors } = await open('?gravity=2&pourRate=100&maxParticles=1000');
    await pause(page);
    const v0 = await page.evaluate(() => window.rill?.layout().nozzle.speed ?? 0);
    const slow = await drop(page);
    const box = page.locator('#p-gravity');
    await box.fill('15');
    await box.press('Enter');
    assert.equal((await state(page)).params.gravity, 15);
    const fast = await drop(page);
    const ballistic = (g: number, t: number): number => v0 * t + 0.5 * g * t * t;
    for (const [g, r] of [
      [2, slow],
      [15, fast],
    ] as const) {
      const want = ballistic(g, r.t);
      assert.ok(Math.abs(r.drop - want) < 0.15 * want + 0.01, `g = ${g}: fell ${r.drop} m in ${r.t} s, ballistic ${want} m`);
    }
    assert.ok(fast.drop > slow.drop + 0.05, `g = 15 fell ${fast.drop} m, g = 2 fell ${slow.drop} m`);
    // And the speed of the jet's front tells the same.
    assert.ok(freeFallSpeed(v0, 15, fast.drop) > freeFallSpeed(v0, 2, slow.drop));
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('pushes the liquid along a drag', LONG, async () => {
    const { page, errors } = await open('?fill=50&pourRate=5&maxParticles=1000');
    await pause(page);
    const y = 0.1; // the middle of the pool
    const [ax, ay] = await toClient(page, -0.1, y);
    const [bx, by] = await toClient(page, 0.1, y);
    await page.mouse.move(ax, ay);
    await page.mouse.down();
    await page.mouse.move(bx, by, { steps: 12 });
    await page.mouse.up();
    const t = (await state(page)).time;
    await page.getByRole('button', { name: 'Step' }).click();
    await page.waitForFunction((t0) => (window.rill?.state().time ?? 0) > t0, t, { timeout: 60_000 });
    const [xs, vs] = await page.evaluate(() => [window.rill?.positions() ?? [], window.rill?.velocities() ?? []]);
    let sum = 0;
    let n = 0;
    let elsewhere = 0;
    let m = 0;
    for (let i = 0; i + 1 < xs.length; i += 2) {
      const x = xs[i] ?? 0;
      const py = xs[i + 1] ?? 0;
      const vx = vs[i] ?? 0;
      if (Math.abs(py - y) < 0.02 && Math.abs(x) < 0.08) {
        sum += vx;
        n++;
      } else if (Math.abs(py - y) > 0.08) {
        elsewhere += Math.abs(vx);
        m++;
      }
    }
    assert.ok(n > 20 && m > 20);
    assert.ok(sum / n > 0.1, `mean vx along the drag ${(sum / n).toFixed(3)} m/s`);
    assert.ok(elsewhere / m < 0.5 * (sum / n), 'the push is local');
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('shows liquid below the fill line and none above it', LONG, async () => {
    // A rendering check: WCSPH, whose surface is stiller at rest than
    // DFSPH's (README, Status), so a stray droplet cannot blur the line.
    const { page } = await open('?fill=50&pourRate=5&maxParticles=1000&solver=wcsph');
    await simUntil(page, 0.3);
    await pause(page);
    await page.waitForTimeout(300);
    const s = await state(page);
    assert.ok(s.fill !== null);
    const level = s.fill.level;
    const dx = s.spacing;
    const png = PNG.sync.read(await page.screenshot());
    const isLiquid = (x: number, y: number): boolean => {
      const i = 4 * (Math.round(y) * png.width + Math.round(x));
      const r = png.data[i] ?? 0;
      const b = png.data[i + 2] ?? 0;
      return b > 100 && b - r > 50;
    };
    const share = async (x0: number, x1: number, y0: number, y1: number, skip?: (x: number) => boolean): Promise<number> => {
      let hits = 0;
      let n = 0;
      for (let k = 0; k <= 20; k++) {
        for (let j = 0; j <= 20; j++) {
          const x = x0 + ((x1 - x0) * k) / 20;
          if (skip?.(x) === true) continue;
          const y = y0 + ((y1 - y0) * j) / 20;
          const [px, py] = await toClient(page, x, y);
          n++;
          if (isLiquid(px, py)) hits++;
        }
      }
      return hits / n;
    };
    const below = await share(-0.15 + 2 * dx, 0.15 - 2 * dx, 2 * dx, level - 2 * dx);
    const nozzleY = await page.evaluate(() => window.rill?.layout().nozzle.position[1] ?? 0);
    const above = await share(-0.15 + 2 * dx, 0.15 - 2 * dx, level + 3 * dx, nozzleY - dx, (x) => Math.abs(x) < 0.04);
    assert.ok(below > 0.95, `liquid colour on ${(100 * below).toFixed(0)} % below the fill line`);
    assert.ok(above < 0.01, `liquid colour on ${(100 * above).toFixed(0)} % above the fill line`);
    // The raw-particle toggle draws particles instead: sparse dots.
    await page.locator('#p-view').selectOption('particles');
    await page.waitForTimeout(300);
    const dots = PNG.sync.read(await page.screenshot());
    let differ = 0;
    for (let i = 0; i < dots.data.length; i += 4 * 97) if (dots.data[i + 2] !== png.data[i + 2]) differ++;
    assert.ok(differ > 50, 'the particle view should look different');
    await page.close();
  });

  void it('refuses out-of-range and non-numeric input with a message and keeps running', LONG, async () => {
    const { page, errors } = await open('?maxParticles=1000');
    const box = page.locator('#p-gravity');
    const message = page.locator('#p-gravity-error');
    const t0 = (await simUntil(page, 0.05)).time;
    await box.fill('abc');
    await box.press('Enter');
    await message.waitFor({ state: 'visible' });
    assert.match((await message.textContent()) ?? '', /Gravity: "abc" is not a number \(0\.50–15\.00 m\/s²\)/);
    assert.equal(await box.inputValue(), '9.81', 'the box shows the value in force again');
    await box.fill('99');
    await box.press('Enter');
    assert.match((await message.textContent()) ?? '', /99 m\/s² is out of range 0\.50–15\.00 m\/s²/);
    const s = await state(page);
    assert.equal(s.params.gravity, 9.81);
    assert.ok(!page.url().includes('gravity='), 'the URL keeps the value in force');
    await simUntil(page, t0 + 0.1); // still running
    // A good value clears the message.
    await box.fill('5');
    await box.press('Enter');
    await message.waitFor({ state: 'hidden' });
    assert.ok(page.url().includes('gravity=5.00'));
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('empties the container on Reset (R)', LONG, async () => {
    const { page } = await open('?pourRate=300&maxParticles=1000');
    await page.waitForFunction(() => (window.rill?.state().count ?? 0) > 50, null, { timeout: 120_000 });
    await pause(page);
    await page.keyboard.press('r');
    await page.waitForFunction(() => window.rill?.state().count === 0, null, { timeout: 30_000 });
    const s = await state(page);
    assert.equal(s.time, 0);
    assert.equal(await page.locator('[data-readout="particles"]').textContent(), '0 / 1,000');
    await page.close();
  });

  void it('stays responsive while the simulation runs slower than real time', LONG, async () => {
    const { page, errors } = await open('?fill=80&maxParticles=4000');
    await page.waitForFunction(
      () => document.querySelector('#speed-badge')?.classList.contains('warn') === true,
      null,
      { timeout: 60_000 },
    );
    assert.match((await page.locator('[data-readout="simSpeed"]').textContent()) ?? '', /^0\.\d+× \(slower than real time\)$/);
    // Past start-up (the first draws compile shaders and make the field
    // target, which can hold the page for a few hundred ms in software GL):
    // the running app is what must not freeze.
    const f0 = (await state(page)).frames;
    await page.waitForFunction((f) => (window.rill?.state().frames ?? 0) > f + 30, f0, { timeout: 60_000 });
    // The main thread never waits on the simulation: timers keep firing.
    // (A string, not a function: tsx would wrap a named inner function in a
    // helper that does not exist in the page.)
    const worstGap = Number(
      await page.evaluate(`new Promise((resolve) => {
        let last = performance.now();
        let worst = 0;
        const end = last + 1500;
        const tick = () => {
          const now = performance.now();
          worst = Math.max(worst, now - last);
          last = now;
          if (now < end) setTimeout(tick, 10); else resolve(worst);
        };
        setTimeout(tick, 10);
      })`),
    );
    assert.ok(worstGap < 250, `main thread stalled for ${worstGap.toFixed(0)} ms`);
    assert.deepEqual(errors, []);
    await page.close();
  });
});

// End-to-end: the built app (web/dist) in Debian's headless Chromium via
// playwright-core, as a person would use it. Small worlds keep these quick
// on two cores with software WebGL.

import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import { after, afterEach, before, describe, it } from 'node:test';
import { PNG } from 'pngjs';
import type { Page } from 'playwright-core';
import { launch } from '../../scripts/lib/chromium';
import type { Browser } from '../../scripts/lib/chromium';
import { serveDist } from '../../scripts/lib/server';
import type { Served } from '../../scripts/lib/server';
import type { RillDebug } from '../../src/app';
import { freeFallSpeed } from '../../src/physics/theory';

type State = ReturnType<RillDebug['state']>;

/** axe-core's script, injected into the page for the accessibility check. */
const AXE = createRequire(import.meta.url).resolve('axe-core/axe.min.js');

interface AxeViolation {
  id: string;
  help: string;
  nodes: string[];
}

/** axe-core's violations on the page as it is now (WCAG 2.x A and AA and
 * best practices), each with the first few elements it names. */
async function axeViolations(page: Page): Promise<AxeViolation[]> {
  await page.addScriptTag({ path: AXE });
  return page.evaluate(`window.axe.run(document, { resultTypes: ['violations'] }).then((r) =>
    r.violations.map((v) => ({ id: v.id, help: v.help, nodes: v.nodes.slice(0, 4).map((n) => n.target.join(' ')) })))`);
}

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

/** Pages a test opened: a test that fails before its page.close() must not
 * leave a simulation running that slows every test after it. */
const openPages = new Set<Page>();

interface Opened {
  page: Page;
  errors: string[];
}

/** RILL_E2E_THREADS=1 runs the suite on the single-thread engine (test.sh
 * runs it both ways); unset, the page takes its default ('auto': the
 * threaded engine on every core). */
const E2E_THREADS = process.env.RILL_E2E_THREADS;

/** `query` with the suite's thread setting added, unless it sets its own. */
function withThreads(query: string): string {
  if (E2E_THREADS === undefined || /[?&]threads=/.test(query)) return query;
  return `${query}${query.includes('?') ? '&' : '?'}threads=${E2E_THREADS}`;
}

async function open(query: string, at = served): Promise<Opened> {
  const page = await browser.context.newPage();
  openPages.add(page);
  const errors: string[] = [];
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`${at.url}${withThreads(query)}`);
  await page.waitForFunction(() => window.rill?.state().ready === true && window.rill.state().frames > 0, null, {
    timeout: 60_000,
  });
  // The page opens paused (tested below); the tests start it as a person
  // would.
  await page.locator('#play').click();
  await page.waitForFunction(() => window.rill?.state().playing === true, null, { timeout: 10_000 });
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
  // Space in a focused checkbox or text box is that control's, not the
  // shortcut's.
  await page.evaluate(() => {
    if (document.activeElement instanceof HTMLElement) document.activeElement.blur();
  });
  // At 50,000 particles on a loaded machine the page may take longer than
  // Playwright's default 30 s to take the pointer.
  await page.locator('#canvas-wrap').hover({ position: { x: 5, y: 5 }, timeout: 90_000 });
  await page.keyboard.press('Space');
  await page.waitForFunction(() => window.rill?.state().playing === false, null, { timeout: 30_000 });
  // Frames already in flight when the pause arrived.
  await page.waitForTimeout(200);
}

/** What the page has from one frame: the walls the worker reported, the
 * particle positions and the container's pose. */
interface Snapshot {
  time: number;
  walls: number[];
  positions: number[];
  pose: State['pose'];
  count: number;
}

async function snapshot(page: Page): Promise<Snapshot> {
  return page.evaluate(() => {
    const r = window.rill;
    if (r === undefined) throw new Error('no window.rill');
    const s = r.state();
    return { time: s.time, walls: r.walls(), positions: r.positions(), pose: s.pose, count: s.count };
  });
}

/** The closed outline the walls make when no outlet is open: each wall
 * starts where the one before ends. */
function polygonOf(walls: number[]): [number, number][] {
  const poly: [number, number][] = [];
  for (let i = 0; i + 3 < walls.length; i += 4) poly.push([walls[i] ?? NaN, walls[i + 1] ?? NaN]);
  return poly;
}

function inside(poly: [number, number][], x: number, y: number): boolean {
  let c = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const [xi, yi] = poly[i] ?? [0, 0];
    const [xj, yj] = poly[j] ?? [0, 0];
    if (yi > y !== yj > y && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) c = !c;
  }
  return c;
}

function outsideCount(poly: [number, number][], xs: number[]): number {
  let n = 0;
  for (let i = 0; i + 1 < xs.length; i += 2) if (!inside(poly, xs[i] ?? NaN, xs[i + 1] ?? NaN)) n++;
  return n;
}

/** Clicks Step `n` times (paused: one frame, 1/60 s, each) and waits for
 * the last. Deterministic in simulated time, however loaded the machine. */
async function step(page: Page, n: number): Promise<State> {
  const t0 = (await state(page)).time;
  for (let k = 0; k < n; k++) await page.getByRole('button', { name: 'Step' }).click();
  // The frame and the measurements sent after the last step.
  await page.waitForFunction(
    (t) => (window.rill?.state().time ?? 0) >= t && (window.rill?.state().statsTime ?? 0) >= t,
    t0 + n / 60 - 1e-6,
    { timeout: 120_000 },
  );
  return state(page);
}

/** Sets a parameter as a person does: types into its box and presses Enter. */
async function type(page: Page, id: string, value: string): Promise<void> {
  const box = page.locator(`#p-${id}`);
  await box.fill(value);
  await box.press('Enter');
}

async function readout(page: Page, id: string): Promise<string> {
  return (await page.locator(`[data-readout="${id}"]`).textContent()) ?? '';
}

async function toClient(page: Page, x: number, y: number): Promise<[number, number]> {
  return page.evaluate(([wx, wy]) => window.rill?.worldToClient(wx, wy) ?? [0, 0], [x, y] as [number, number]);
}

/** Client coordinates of the world point (x, y) once the page's layout has
 * settled: the same over two reads 100 ms apart. A message appearing in the
 * status list or under a control moves the canvas, and a click computed
 * before the move lands elsewhere. */
async function settledClient(page: Page, x: number, y: number): Promise<[number, number]> {
  let a = await toClient(page, x, y);
  for (let k = 0; k < 50; k++) {
    await page.waitForTimeout(100);
    const b = await toClient(page, x, y);
    if (b[0] === a[0] && b[1] === a[1]) return b;
    a = b;
  }
  throw new Error(`the canvas kept moving: (${x}, ${y}) maps to (${a[0]}, ${a[1]})`);
}

// node:test's describe/it return promises the runner itself awaits.
void describe('Liquid Pour Simulator', () => {
  afterEach(async () => {
    for (const p of openPages) if (!p.isClosed()) await p.close();
    openPages.clear();
  });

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

  // Issue 19: the threaded engine where the page is cross-origin isolated
  // (vite.config.ts's headers), the single-thread one where asked or
  // where it is not, each saying which.
  void it('runs the engine on every core, or on the threads set, and says how many', LONG, async () => {
    const { page, errors } = await open('?threads=auto');
    const cores = await page.evaluate(() => navigator.hardwareConcurrency);
    const want = Math.min(8, Math.max(1, cores));
    const s = await simUntil(page, 0.3);
    assert.equal(s.threads, want, `auto on ${String(cores)} cores`);
    assert.equal(s.threadNote, null);
    assert.ok(s.count > 0, 'nothing poured');
    assert.equal(await page.locator('#p-threads-note').textContent(), `Engine on ${String(want)} thread${want === 1 ? '' : 's'}`);
    assert.equal(await page.evaluate(() => crossOriginIsolated), true);
    // Another count makes a new engine with a pool of that size.
    await page.locator('#p-threads').selectOption('3');
    await page.waitForFunction(() => window.rill?.state().threads === 3, null, { timeout: 60_000 });
    if (!(await state(page)).playing) await page.locator('#play').click();
    const t0 = (await state(page)).time;
    const t = await simUntil(page, t0 + 0.2);
    assert.ok(t.count > 0, 'nothing poured on 3 threads');
    await page.locator('#p-threads').selectOption('1');
    await page.waitForFunction(() => window.rill?.state().threads === 1, null, { timeout: 60_000 });
    assert.equal(await page.locator('#p-threads-note').textContent(), 'Engine on 1 thread');
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('says so and starts again when a thread of the engine fails', LONG, async () => {
    const { page, errors } = await open('?threads=2&maxParticles=1000');
    const s = await simUntil(page, 0.2);
    assert.equal(s.threads, 2);
    // A panic on pool thread 0: the simulation worker then waits on the
    // pool for good, so only the failed thread can tell the page.
    await page.evaluate(() => {
      window.rill?.poolPanic();
    });
    const lastError = page.locator('#status li.error').last();
    await lastError.waitFor({ state: 'visible', timeout: 30_000 });
    assert.match(
      (await lastError.textContent()) ?? '',
      /^the engine stopped: a thread of its pool failed \(engine panic: .*a test panic on pool thread 0.*\); it was restarted\. Press Reset to start again\./s,
    );
    assert.equal(await page.locator('#play').textContent(), 'Play');
    // Reset makes a world in the new worker, on a new pool, and it runs.
    await page.getByRole('button', { name: 'Reset' }).click();
    await page.waitForFunction(() => window.rill?.state().time === 0, null, { timeout: 60_000 });
    await page.locator('#play').click();
    const t = await simUntil(page, 0.2);
    assert.equal(t.threads, 2);
    assert.ok(t.count > 0, 'nothing poured after the restart');
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('falls back to one thread, and says why, where the page is not cross-origin isolated', LONG, async () => {
    const plain = await serveDist({ isolated: false });
    try {
      const { page, errors } = await open('?threads=2', plain);
      assert.equal(await page.evaluate(() => crossOriginIsolated), false);
      const s = await simUntil(page, 0.3);
      assert.equal(s.threads, 1);
      assert.match(s.threadNote ?? '', /cross-origin isolated/);
      assert.ok(s.count > 0, 'nothing poured on the fallback');
      assert.match((await page.locator('#p-threads-note').textContent()) ?? '', /^Engine on 1 thread: .*cross-origin isolated/);
      assert.deepEqual(errors, []);
      await page.close();
    } finally {
      await plain.close();
    }
  });

  void it('opens paused on a ready scene, and Play (or space) starts the pour', LONG, async () => {
    const page = await browser.context.newPage();
    openPages.add(page);
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(`${served.url}${withThreads('?maxParticles=1000')}`);
    await page.waitForFunction(() => window.rill?.state().ready === true && window.rill.state().frames > 0, null, {
      timeout: 60_000,
    });
    await page.waitForTimeout(1000);
    const s = await state(page);
    assert.equal(s.playing, false);
    assert.equal(s.time, 0, 'time ran before Play');
    assert.equal(s.count, 0, 'it poured before Play');
    assert.equal(await page.locator('#play').textContent(), 'Play');
    assert.ok(await page.locator('#play.ready').isVisible(), 'Play is not marked as the way to start');
    assert.equal(await page.locator('#speed-badge').textContent(), 'paused');
    // Space, with the pointer over the canvas, as the hint says.
    // At 50,000 particles on a loaded machine the page may take longer than
  // Playwright's default 30 s to take the pointer.
  await page.locator('#canvas-wrap').hover({ position: { x: 5, y: 5 }, timeout: 90_000 });
    await page.keyboard.press('Space');
    const t = await simUntil(page, 0.3);
    assert.ok(t.count > 0, 'nothing poured after Play');
    assert.equal(await page.locator('#play').textContent(), 'Pause');
    assert.equal(await page.locator('#play.ready').count(), 0);
    assert.deepEqual(errors, []);
    await page.close();
  });

  // Issue 18, item 7: every control and the canvas named, checked with
  // axe-core; a shortcut for every main action, listed under ?.
  void it('passes axe-core, and has a shortcut for every main action listed under ?', LONG, async () => {
    const { page, errors } = await open('?maxParticles=1000');
    assert.deepEqual(await axeViolations(page), []);
    assert.match((await page.locator('#gl').getAttribute('aria-label')) ?? '', /liquid/);
    // ? opens the list; it names every shortcut; Escape closes it.
    // At 50,000 particles on a loaded machine the page may take longer than
  // Playwright's default 30 s to take the pointer.
  await page.locator('#canvas-wrap').hover({ position: { x: 5, y: 5 }, timeout: 90_000 });
    await page.keyboard.press('?');
    assert.ok(await page.locator('#help').isVisible(), '? did not open the help');
    const keys = await page.locator('#help kbd').allTextContents();
    assert.deepEqual(keys, ['Space', 'S', 'R', 'N', 'D', 'V', 'T', 'L', '?']);
    assert.match((await page.locator('#help').textContent()) ?? '', /Two fingers/);
    assert.deepEqual(await axeViolations(page), []);
    // Keys under the dialog are its own: Space does not pause.
    await page.keyboard.press('Space');
    assert.equal((await state(page)).playing, true);
    await page.keyboard.press('Escape');
    assert.equal(await page.locator('#help').isVisible(), false);
    // The shortcuts change what the controls show.
    await page.keyboard.press('n');
    assert.equal(await page.locator('#p-pour').isChecked(), false);
    await page.keyboard.press('d');
    assert.equal(await page.locator('#p-drain').isChecked(), true);
    await page.keyboard.press('v');
    assert.equal(await page.locator('#p-view').inputValue(), 'particles');
    await page.keyboard.press('t');
    assert.equal(await page.locator('#p-tool').inputValue(), 'explode');
    assert.match(page.url(), /pour=0/);
    assert.match(page.url(), /drain=1/);
    await page.keyboard.press('Space');
    await page.waitForFunction(() => window.rill?.state().playing === false, null, { timeout: 10_000 });
    const t = (await state(page)).time;
    await page.keyboard.press('s');
    await page.waitForFunction((t0) => (window.rill?.state().time ?? 0) > t0, t, { timeout: 10_000 });
    assert.deepEqual(errors, []);
    await page.close();
  });

  // Issue 18, item 7: on a phone-sized screen the canvas comes first, in
  // view and as wide as the screen, and a tap makes a burst.
  void it('keeps the canvas in view on a narrow screen, and a tap adds liquid', LONG, async () => {
    const { page, errors } = await open('?maxParticles=1000&pour=0');
    await page.setViewportSize({ width: 390, height: 844 });
    await page.waitForTimeout(500);
    const box = await page.locator('#gl').boundingBox();
    assert.ok(box !== null);
    assert.ok(box.x >= 0 && box.x + box.width <= 390 + 1, `canvas ${JSON.stringify(box)}`);
    assert.ok(box.y >= 0 && box.y + box.height <= 844, `canvas ${JSON.stringify(box)}`);
    assert.ok(box.width >= 300 && box.height >= 300, `canvas ${JSON.stringify(box)}`);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, `the page is ${String(overflow)} px wider than the screen`);
    // A tap (pointer type touch) in the dry upper part of the tank.
    await pause(page);
    const n0 = (await state(page)).count;
    const [x, y] = await toClient(page, -0.08, 0.3);
    // A real touch through the DevTools protocol (the shared context has
    // no touchscreen of its own): the page sees pointer events of type touch.
    const cdp = await page.context().newCDPSession(page);
    await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 2 });
    const kinds: string[] = [];
    await page.exposeFunction('notePointer', (k: string) => kinds.push(k));
    await page.evaluate(() => {
      document.getElementById('canvas-wrap')?.addEventListener('pointerdown', (e) => {
        void (window as unknown as { notePointer: (k: string) => Promise<void> }).notePointer(e.pointerType);
      });
    });
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x, y }] });
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    await page.waitForFunction((n) => (window.rill?.state().count ?? 0) > n, n0, { timeout: 30_000 });
    assert.deepEqual(kinds, ['touch']);
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('pours at the set rate (within 10 %)', LONG, async () => {
    const { page, errors } = await open('?pourFlow=4.8&maxParticles=1000');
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

  // Issue 18, item 2: the pour rate is litres per second, so a pour fills
  // the same at any max particles; the particle rate it takes is shown.
  void it('pours the litres per second set at any resolution, and shows the particle rate', LONG, async () => {
    for (const n of [1000, 10000]) {
      const { page, errors } = await open(`?pourFlow=0.5&maxParticles=${String(n)}`);
      const s0 = await state(page);
      const litres = 0.2 * s0.spacing * s0.spacing * 1000; // one particle, L
      const note = (await page.locator('#p-pourFlow-note').textContent()) ?? '';
      const m = /^= ([\d,.]+) particles\/s at ([\d,]+) particles \(the seed's 5–500 particles\/s: ([\d.]+)–([\d.,]+) L\/s here\)$/.exec(note);
      assert.ok(m !== null, note);
      const num = (k: number): number => Number((m[k] ?? '').replaceAll(',', ''));
      assert.equal(num(2), n);
      // Three significant digits.
      assert.ok(Math.abs(num(1) * litres - 0.5) <= 0.005 * 0.5, note);
      assert.ok(Math.abs(num(3) / (5 * litres) - 1) <= 0.005, note);
      assert.ok(Math.abs(num(4) / (500 * litres) - 1) <= 0.005, note);
      // What the nozzle pours over 1 s, within one nozzle row.
      const row = (Math.floor(((await page.evaluate(() => window.rill?.layout().nozzle.width)) ?? 0) / s0.spacing) + 1) * litres;
      const a = await simUntil(page, 0.2);
      const b = await simUntil(page, a.time + 1);
      const poured = ((b.count - a.count) * litres) / (b.time - a.time);
      assert.ok(Math.abs(poured - 0.5) <= row / (b.time - a.time) + 0.02, `${String(n)} particles: ${poured.toFixed(3)} L/s poured for 0.5`);
      // Typed in while it runs: the new rate, the new line, no message.
      await page.locator('#p-pourFlow').fill('2');
      await page.locator('#p-pourFlow').press('Enter');
      assert.match((await page.locator('#p-pourFlow-note').textContent()) ?? '', /^= [\d,.]+ particles\/s/);
      const c = await simUntil(page, b.time + 0.1);
      const d = await simUntil(page, c.time + 0.5);
      const faster = ((d.count - c.count) * litres) / (d.time - c.time);
      assert.ok(Math.abs(faster - 2) <= row / (d.time - c.time) + 0.08, `${String(n)} particles: ${faster.toFixed(3)} L/s poured for 2`);
      assert.match(page.url(), /pourFlow=2(&|$)/);
      assert.deepEqual(errors, []);
      await page.close();
    }
  });

  void it('adds a burst where the canvas is clicked', LONG, async () => {
    const { page } = await open('?pourFlow=0.12&maxParticles=1000');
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

  void it('says why a burst clicked inside the liquid adds nothing', LONG, async () => {
    const { page, errors } = await open('?fill=60&pour=0&maxParticles=1000');
    await pause(page);
    const before = await state(page);
    // Deep in the liquid (the tank is 0.4 m tall, 60 % full): no free site.
    const [cx, cy] = await settledClient(page, 0, 0.08);
    await page.mouse.click(cx, cy);
    const warn = page.locator('#status li.warn').last();
    await warn.waitFor({ state: 'visible', timeout: 30_000 });
    assert.match((await warn.textContent()) ?? '', /^No liquid added: that spot is already full of liquid \(or wall\)\. Click in open space, above the liquid\./);
    assert.equal((await state(page)).count, before.count);
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('throws the liquid up where the canvas is clicked with the explosion tool', LONG, async () => {
    const { page, errors } = await open('?fill=40&pour=0&maxParticles=1000&tool=explode&blast=5');
    await simUntil(page, 1.0);
    await pause(page);
    const top = async (): Promise<{ y: number; x: number }> => {
      const xs = await positions(page);
      let best = { y: -Infinity, x: 0 };
      for (let i = 0; i + 1 < xs.length; i += 2) {
        const y = xs[i + 1] ?? -Infinity;
        if (y > best.y) best = { y, x: xs[i] ?? 0 };
      }
      return best;
    };
    const { spacing, count } = await state(page);
    // At rest, three frames leave the surface where it is.
    const rest = (await top()).y;
    await step(page, 3);
    const still = (await top()).y;
    assert.ok(Math.abs(still - rest) < spacing, `the surface moved from ${rest} to ${still} m at rest`);
    // An explosion at the surface's middle: 5 N·s/m lifted the surface by
    // 48 mm in three frames in the engine alone (PBF with the coarse
    // projection, dx 6.6 mm; DFSPH 78 mm); below the surface the liquid's
    // pressure takes up most of it.
    const xs = await positions(page);
    let sx = 0;
    for (let i = 0; i < xs.length; i += 2) sx += xs[i] ?? 0;
    const centre: [number, number] = [sx / (xs.length / 2), still];
    const [cx, cy] = await toClient(page, centre[0], centre[1]);
    await page.mouse.click(cx, cy);
    await step(page, 3);
    const thrown = await top();
    // The liquid was thrown, not added to (as a burst would).
    assert.equal((await state(page)).count, count);
    assert.ok(thrown.y > still + 3 * spacing, `the highest particle at ${thrown.y} m, the surface at ${still} m`);
    assert.ok(Math.abs(thrown.x - centre[0]) < 0.05 + 3 * spacing, `thrown from x = ${thrown.x} m, clicked at ${centre[0]}`);
    assert.deepEqual(errors, []);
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
    const { page, errors } = await open('?gravity=2&pourFlow=2.4&maxParticles=1000');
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
    const { page, errors } = await open('?fill=50&pourFlow=0.12&maxParticles=1000');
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
    // Measured 0.087 m/s since DFSPH's artificial viscosity between liquid
    // particles is 0.1 (it was 0.02; over 0.1 then): it damps the pushed
    // liquid's approach to the liquid ahead within the frame.
    assert.ok(sum / n > 0.05, `mean vx along the drag ${(sum / n).toFixed(3)} m/s`);
    assert.ok(elsewhere / m < 0.5 * (sum / n), 'the push is local');
    assert.deepEqual(errors, []);
    await page.close();
  });

  // Issue 18, item 3: the falling jet is one surface, not beads or dashes,
  // at any resolution: down the jet's axis from the nozzle to the pool,
  // every pixel row has liquid colour within a few pixels of the axis. At
  // the default 1 L/s; a jet thinner than a particle (0.3 L/s at 10,000
  // particles, 0.75 mm thick where it meets the pool) still beads.
  void it('draws the falling jet as one continuous stream at 10,000 and 50,000 particles', LONG, async () => {
    for (const n of [10000, 50000]) {
      const { page, errors } = await open(`?fill=30&maxParticles=${String(n)}`);
      await simUntil(page, 0.8);
      await pause(page);
      await page.waitForTimeout(300);
      const s = await state(page);
      const level = s.fill?.level ?? 0;
      const nozzle = await page.evaluate(() => window.rill?.layout().nozzle.position ?? [0, 0]);
      const png = PNG.sync.read(await page.screenshot());
      const liquid = (x: number, y: number): boolean => {
        const i = 4 * (y * png.width + x);
        const r = png.data[i] ?? 0;
        const b = png.data[i + 2] ?? 0;
        return b > 100 && b - r > 50;
      };
      // From 5 spacings under the exit (where the jet has left the nozzle
      // drawing) to 15 mm over the pool (its splash and the level line).
      const [cx, top] = await toClient(page, nozzle[0], nozzle[1] - 5 * s.spacing);
      const bottom = (await toClient(page, nozzle[0], level + 0.015))[1];
      let dry = 0;
      let gap = 0;
      let longest = 0;
      for (let y = Math.ceil(top); y <= Math.floor(bottom); y++) {
        let wet = false;
        for (let x = Math.round(cx) - 4; x <= Math.round(cx) + 4 && !wet; x++) wet = liquid(x, y);
        gap = wet ? 0 : gap + 1;
        if (!wet) dry++;
        longest = Math.max(longest, gap);
      }
      const rows = Math.floor(bottom) - Math.ceil(top) + 1;
      assert.ok(rows > 50, `${String(rows)} pixel rows`);
      assert.ok(longest <= 2 && dry <= 0.02 * rows, `${String(n)} particles: ${String(dry)} of ${String(rows)} rows dry, longest gap ${String(longest)} px`);
      assert.deepEqual(errors, []);
      await page.close();
    }
  });

  void it('shows liquid below the fill line and none above it', LONG, async () => {
    // A rendering check: WCSPH, whose surface is stiller at rest than
    // DFSPH's (README, Status), so a stray droplet cannot blur the line.
    const { page } = await open('?fill=50&pourFlow=0.12&maxParticles=1000&solver=wcsph');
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
    const { page } = await open('?pourFlow=7.2&maxParticles=1000');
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
    // DFSPH (named: PBF runs 4,000 particles at about real time here).
    const { page, errors } = await open('?fill=80&maxParticles=4000&solver=dfsph');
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
    // A page that waited on each step would stall on most ticks (a step
    // takes longer than a frame here), so the 90th percentile of the gaps
    // is the check; the worst gap only has to stay under a second, since
    // on a loaded 2-core machine the OS alone can hold the page for a few
    // hundred ms (seen: 441 ms once, with a build running beside it).
    // (A string, not a function: tsx would wrap a named inner function in a
    // helper that does not exist in the page.)
    const gaps = await page.evaluate<number[]>(`new Promise((resolve) => {
        let last = performance.now();
        const gaps = [];
        const end = last + 1500;
        const tick = () => {
          const now = performance.now();
          gaps.push(now - last);
          last = now;
          if (now < end) setTimeout(tick, 10); else resolve(gaps);
        };
        setTimeout(tick, 10);
      })`);
    gaps.sort((a, b) => a - b);
    const p90 = gaps[Math.floor(0.9 * (gaps.length - 1))] ?? Infinity;
    const worst = gaps[gaps.length - 1] ?? Infinity;
    console.log(`timer gaps over 1.5 s: ${gaps.length} ticks, 90th percentile ${p90.toFixed(0)} ms, worst ${worst.toFixed(0)} ms`);
    assert.ok(gaps.length >= 10, `only ${gaps.length} timer ticks in 1.5 s`);
    assert.ok(p90 < 100, `main thread stalled: 90th percentile timer gap ${p90.toFixed(0)} ms`);
    assert.ok(worst < 1000, `main thread stalled for ${worst.toFixed(0)} ms`);
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('tilts and grows the container while it runs: the walls turn, the liquid stays inside', LONG, async () => {
    const { page, errors } = await open('?fill=40&maxParticles=1000');
    await simUntil(page, 0.3);
    const first = await snapshot(page);
    const poly0 = polygonOf(first.walls);
    assert.equal(poly0.length, 4, 'a box has four walls');
    await type(page, 'tilt', '40');
    // Sample frames as the container turns: every one has all its liquid
    // inside the walls reported with it, and the world is never rebuilt.
    const samples: Snapshot[] = [];
    const t0 = performance.now();
    const frames0 = (await state(page)).frames;
    for (;;) {
      const s = await snapshot(page);
      samples.push(s);
      if (!s.pose.moving && Math.abs(s.pose.tilt - 40) < 1e-3) break;
      assert.ok(performance.now() - t0 < 60_000, 'the container never reached 40°');
      await page.waitForTimeout(60);
    }
    const wallS = (performance.now() - t0) / 1000;
    const end = await state(page);
    const frameReadout = await readout(page, 'frame');
    // At least one frame mid-turn (on a loaded machine the page may sample
    // only a few of the turn's 27 frames); the stepped turn below sees
    // every one.
    const turning = samples.filter((s) => s.pose.tilt > 1 && s.pose.tilt < 39);
    assert.ok(turning.length >= 1, `no frame seen mid-turn in ${samples.length}`);
    for (const s of samples) {
      const poly = polygonOf(s.walls);
      assert.equal(outsideCount(poly, s.positions), 0, `particles outside the walls at tilt ${s.pose.tilt.toFixed(1)}°`);
      assert.ok(s.count >= first.count, 'particles were lost (a rebuild?)');
    }
    for (let k = 1; k < samples.length; k++) {
      assert.ok((samples[k]?.time ?? 0) >= (samples[k - 1]?.time ?? 0), 'simulated time went back (a rebuild?)');
    }
    // Mid-turn walls are the first ones turned by the tilt they report.
    const turn = ([x, y]: [number, number], deg: number): [number, number] => {
      const t = (deg * Math.PI) / 180;
      const dy = y - 0.2;
      return [Math.cos(t) * x - Math.sin(t) * dy, 0.2 + Math.sin(t) * x + Math.cos(t) * dy];
    };
    for (const s of [...turning, samples[samples.length - 1]]) {
      if (s === undefined) continue;
      polygonOf(s.walls).forEach((p, k) => {
        const want = turn(poly0[k] ?? [0, 0], s.pose.tilt);
        assert.ok(Math.hypot(p[0] - want[0], p[1] - want[1]) < 1e-4, `wall corner ${k} at tilt ${s.pose.tilt}`);
      });
    }
    // Frame by frame (paused, Step): turning back to 30° at 90°/s, 1.5° a
    // frame, every frame's walls are turned by the tilt it reports and hold
    // all the liquid.
    await pause(page);
    await type(page, 'tilt', '30');
    for (let k = 1; k <= 4; k++) {
      await step(page, 1);
      const f = await snapshot(page);
      assert.ok(Math.abs(f.pose.tilt - (40 - 1.5 * k)) < 0.01, `frame ${k}: tilt ${f.pose.tilt}°`);
      polygonOf(f.walls).forEach((p, i) => {
        const want = turn(poly0[i] ?? [0, 0], f.pose.tilt);
        assert.ok(Math.hypot(p[0] - want[0], p[1] - want[1]) < 1e-4, `frame ${k}: wall corner ${i}`);
      });
      assert.equal(outsideCount(polygonOf(f.walls), f.positions), 0, `frame ${k}: particles outside`);
    }
    await page.locator('#play').click();
    console.log(
      `tilt 0→40°: ${wallS.toFixed(1)} s wall clock, ${(end.time - first.time).toFixed(2)} s simulated, ` +
        `${end.frames - frames0} frames from the worker, sim speed ${end.simSpeed.toFixed(2)}×, page frame time ${frameReadout}`,
    );
    // Size: the walls grow about the middle and the capacity with them.
    await type(page, 'size', '1.30');
    await page.waitForFunction(() => {
      const p = window.rill?.state().pose;
      return p !== undefined && !p.moving && Math.abs(p.scale - 1.3) < 1e-4 && Math.abs(p.tilt - 30) < 1e-3;
    }, null, { timeout: 60_000 });
    const grown = await snapshot(page);
    polygonOf(grown.walls).forEach((p, k) => {
      const [x, y] = turn(poly0[k] ?? [0, 0], 30);
      const want: [number, number] = [1.3 * x, 0.2 + 1.3 * (y - 0.2)];
      assert.ok(Math.hypot(p[0] - want[0], p[1] - want[1]) < 1e-4, `grown wall corner ${k}`);
    });
    assert.equal(outsideCount(polygonOf(grown.walls), grown.positions), 0);
    await page.waitForFunction(() => window.rill?.state().capacity === 1690, null, { timeout: 30_000 });
    assert.match(await readout(page, 'particles'), /^[\d,]+ \/ 1,690$/);
    assert.ok(page.url().includes('tilt=30') && page.url().includes('size=1.30'));
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('drains through the open outlet: outflow, a falling level, liquid falling out below', LONG, async () => {
    const { page, errors } = await open('?fill=60&pour=0&maxParticles=1000');
    const before = await simUntil(page, 0.4);
    // Paused and stepped from here: the drain runs for a known simulated
    // time however slow the machine is.
    await pause(page);
    assert.equal(before.flow?.removed, 0);
    assert.ok(before.fillLevel !== null && before.fillLevel > 0.2, `fill level ${String(before.fillLevel)}`);
    const wallsClosed = (await snapshot(page)).walls.length;
    const atRest = await state(page);
    // Issue 18: with the drain closed, Torricelli's series are not in the
    // plot's legend; once it drains, they are.
    const legend = (): Promise<string[]> =>
      page.evaluate(() =>
        [...document.querySelectorAll<HTMLElement>('#plot .u-legend .u-series')]
          .filter((e) => e.style.display !== 'none' && e.offsetParent !== null)
          .map((e) => e.textContent.trim()),
      );
    assert.deepEqual(await legend(), ['fill level (mm)', 'inflow (L/s)', 'outflow (L/s)']);
    await page.locator('#p-drain').check();
    await page.waitForFunction(() => window.rill?.state().outlet?.open === true, null, { timeout: 30_000 });
    // The floor is cut in two around the opening.
    await page.waitForFunction((n) => (window.rill?.walls().length ?? 0) === n + 4, wallsClosed, { timeout: 30_000 });
    // The pool is at rest (the nozzle is off): its level is the level at
    // the opening.
    const h0 = atRest.fillLevel ?? 0;
    assert.ok(Math.abs(h0 - before.fillLevel) < 0.01, 'the pool was not at rest');
    const s = await step(page, 36);
    const why = `flow ${JSON.stringify(s.flow)}, level ${String(s.fillLevel)} m at ${s.time} s; opened at ${atRest.time} s, level ${h0} m`;
    assert.ok((s.flow?.outflow ?? 0) > 50, `outflow: ${why}`);
    assert.ok((s.flow?.removed ?? 0) > 50, `removed: ${why}`);
    assert.ok((s.fillLevel ?? 1) < h0 - 0.04, `level: ${why}`);
    assert.match(await readout(page, 'outflow'), /^[1-9]\d* particles\/s · \d+\.\d{3} L\/s$/);
    // Torricelli's law is running from the level and time of the opening.
    assert.ok(s.law !== null, 'no draining run');
    assert.ok(Math.abs(s.law.h0 - h0) < 0.005, `law from ${s.law.h0} m, level at opening ${h0} m`);
    assert.ok(Math.abs(s.law.t0 - atRest.time) < 1e-6, `law from t0 = ${s.law.t0} s, opened at ${atRest.time} s`);
    assert.ok(Math.abs((s.fillLevel ?? 0) - s.law.level) < 0.03, `measured ${String(s.fillLevel)} m, law ${s.law.level} m`);
    assert.match((await page.locator('[data-theory="drain-predicted"]').textContent()) ?? '', /^h = \d+ mm, Q = /);
    assert.deepEqual(await legend(), [
      'fill level (mm)',
      'Torricelli level (mm)',
      'inflow (L/s)',
      'outflow (L/s)',
      'Torricelli outflow (L/s)',
    ]);
    // Liquid outside the box is only the jet under the drain, falling.
    const xs = await positions(page);
    const vs = await page.evaluate(() => window.rill?.velocities() ?? []);
    const dx = s.spacing;
    let out = 0;
    for (let i = 0; i + 1 < xs.length; i += 2) {
      const x = xs[i] ?? 0;
      const y = xs[i + 1] ?? 0;
      if (x > -0.15 && x < 0.15 && y > 0 && y < 0.4) continue;
      out++;
      assert.ok(y < 0 && Math.abs(x) < 0.02 + 3 * dx, `particle outside at (${x}, ${y})`);
      assert.ok((vs[i + 1] ?? 0) < 0, 'a particle under the drain is not falling');
    }
    assert.ok(out > 3, `only ${out} particles under the drain`);
    // And it is drawn there: liquid colour under the drain, none beside.
    const png = PNG.sync.read(await page.screenshot());
    const isLiquid = async (x: number, y: number): Promise<boolean> => {
      const [px, py] = await toClient(page, x, y);
      const i = 4 * (Math.round(py) * png.width + Math.round(px));
      const r = png.data[i] ?? 0;
      const b = png.data[i + 2] ?? 0;
      return b > 100 && b - r > 50;
    };
    let under = 0;
    for (let k = 1; k <= 8; k++) if (await isLiquid(0, -k * 0.5 * dx)) under++;
    assert.ok(under >= 3, `liquid drawn at ${under} of 8 points under the drain`);
    for (const x of [-0.12, 0.12]) assert.equal(await isLiquid(x, -2 * dx), false, `liquid drawn outside the wall at x = ${x}`);
    console.log(
      `drain: level ${(h0 * 1000).toFixed(0)} → ${((s.fillLevel ?? 0) * 1000).toFixed(0)} mm in ${(s.time - atRest.time).toFixed(2)} s, ` +
        `Torricelli ${(s.law.level * 1000).toFixed(0)} mm; outflow ${(s.flow?.outflow ?? 0).toFixed(0)} particles/s, ` +
        `law ${(s.law.outflow / (dx * dx)).toFixed(0)} particles/s`,
    );
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it("loads the seed's worked example: its settings, 2,083 particles to pour, a 33 mm column to expect", LONG, async () => {
    // From settings far from the example's in everything it sets.
    const { page, errors } = await open(
      '?container=cone&width=0.50&height=0.60&tilt=20&fill=30&drain=1&gravity=3.71&viscosity=0.03&pourFlow=0.8&maxParticles=1000&solver=wcsph',
    );
    await page.locator('#preset-worked-example').click();
    await page.waitForFunction(() => window.rill?.state().capacity === 25000 && window.rill.layout().pourTotal !== null, null, {
      timeout: 60_000,
    });
    await pause(page);
    const s0 = await state(page);
    const want = {
      container: 'rect',
      width: 0.3,
      height: 0.4,
      tilt: 0,
      size: 1,
      fill: 0,
      drain: false,
      gravity: 9.81,
      zeroG: false,
      viscosity: 0.001,
      pour: true,
      pourFlow: 0.144,
      pourVolume: 2,
      maxParticles: 25000,
      solver: 'dfsph',
    };
    for (const [k, v] of Object.entries(want)) assert.equal(s0.params[k as keyof State['params']], v, k);
    // The controls show them.
    const boxes: [string, string][] = [
      ['width', '0.30'],
      ['height', '0.40'],
      ['tilt', '0'],
      ['size', '1.00'],
      ['fill', '0'],
      ['gravity', '9.81'],
      ['viscosity', '0.001'],
      ['pourFlow', '0.144'],
      ['pourVolume', '2.00'],
      ['maxParticles', '25000'],
    ];
    for (const [id, v] of boxes) assert.equal(await page.locator(`#p-${id}`).inputValue(), v, id);
    assert.equal(await page.locator('#p-container').inputValue(), 'rect');
    assert.equal(await page.locator('#p-solver').inputValue(), 'dfsph');
    assert.equal(await page.locator('#p-drain').isChecked(), false);
    assert.equal(await page.locator('#p-zeroG').isChecked(), false);
    // The URL: what differs from the defaults, and nothing of the old settings
    // (the suite's own thread setting, which the example keeps, aside).
    const q = new URL(page.url()).searchParams;
    const keys = [...q.keys()].filter((k) => E2E_THREADS === undefined || k !== 'threads');
    assert.deepEqual(keys.sort(), ['maxParticles', 'pourFlow', 'pourVolume', 'solver']);
    assert.deepEqual(
      [q.get('maxParticles'), q.get('pourFlow'), q.get('pourVolume'), q.get('solver')],
      ['25000', '0.144', '2.00', 'dfsph'],
    );
    // The world: dx = √(0.12 m² / 25,000), 2 L = 0.01 m² = 2,083 particles to pour.
    const l = await page.evaluate(() => window.rill?.layout());
    assert.ok(l !== undefined);
    assert.ok(Math.abs(s0.spacing - 0.002191) < 1e-6, `spacing ${s0.spacing}`);
    assert.equal(l.pourTotal, 2083);
    // Pouring at 150 particles/s: 0.5 s more, frame by frame.
    const s = await step(page, 30);
    const poured = s.flow?.added ?? 0;
    assert.ok(s.count > s0.count, 'nothing poured');
    const rate = (poured - (s0.flow?.added ?? 0)) / (s.time - s0.time);
    assert.ok(Math.abs(rate - 150) < 30, `poured ${rate.toFixed(0)} particles/s for 150`);
    assert.match(await readout(page, 'poured'), /^[\d,]+ particles · \d\.\d{2} L; the nozzle stops at 2,083 \(2\.00 L\)$/);
    // The theory panel: volume ÷ footprint next to the measured level, the
    // worked example recognised, and the recorded native run as a table.
    const text = async (id: string): Promise<string> => (await page.locator(`[data-theory="${id}"]`).textContent()) ?? '';
    const column = /^33\.3 mm for 2\.00 L over 300 × 200 mm; now (\d+\.\d) mm \(\d\.\d\d L inside\)$/.exec(await text('column-predicted'));
    assert.ok(column !== null, await text('column-predicted'));
    // "now" is the liquid inside over the width, from the same measurements.
    const inside = s.fill?.liquidArea ?? NaN;
    assert.ok(Math.abs(Number(column[1]) - (inside / 0.3) * 1000) <= 0.051, `${column[1]} mm for ${inside} m² inside`);
    assert.match(await text('column-measured'), /^(h = \d+\.\d mm|empty)$/);
    const status = await text('worked-status');
    assert.match(status, /^These are its settings \(μ = 0\.001 Pa·s: the first rill column below\)\. Expected column 33\.3 mm/);
    assert.match(status, /[\d,]+ of 2,083 particles poured; the pour takes 13\.9 s of simulated time\.$/);
    const recorded = await text('worked-recorded');
    assert.ok(recorded.includes('cargo run --release -p rill-cli --example worked_example'), recorded);
    for (const v of ['33.3 mm', '95 mm', '69 mm', '13.9 s', '180 mm']) assert.ok(recorded.includes(v), v);
    assert.match(await text('worked-seed'), /180 mm column over 300 × 200 mm would hold 10\.8 L/);
    // The second run: viscosity 0.05 keeps it the worked example; another
    // value does not.
    await type(page, 'viscosity', '0.05');
    await step(page, 1);
    await page.waitForFunction(() => document.querySelector('[data-theory="worked-status"]')?.textContent.includes('the second rill') === true, null, { timeout: 30_000 });
    await type(page, 'viscosity', '0.03');
    await step(page, 1);
    await page.waitForFunction(() => document.querySelector('[data-theory="worked-status"]')?.textContent.startsWith('Press') === true, null, { timeout: 30_000 });
    assert.deepEqual(errors, []);
    await page.close();
  });

  // Issue 18, item 4: the default scene pours a set volume and stops, so
  // the liquid comes to rest at the level that volume makes.
  void it('pours 10 L at 1 L/s by default, stops, and comes to rest at V/(W·D)', LONG, async () => {
    const { page, errors } = await open('');
    const s0 = await state(page);
    assert.equal(s0.params.pourFlow, 1);
    assert.equal(s0.params.pourVolume, 10);
    const litres = 0.2 * s0.spacing * s0.spacing * 1000; // one particle, L
    const total = Math.round(10 / litres);
    assert.equal(await page.evaluate(() => window.rill?.layout().pourTotal), total);
    const mid = await simUntil(page, 5);
    assert.ok(Math.abs((mid.count * litres) / mid.time - 1) < 0.05, `${(mid.count * litres).toFixed(2)} L in ${mid.time.toFixed(2)} s`);
    const end = await simUntil(page, 14);
    assert.equal(end.count, total, 'the nozzle did not stop at 10 L');
    assert.equal(end.flow?.inflow, 0);
    // 10 L in a tank 0.3 m wide and 0.2 m deep: 167 mm. PBF holds its
    // liquid about 2 % compressed (validation_hydrostatic.rs); within that
    // and half a spacing.
    const h = end.fill?.height ?? 0;
    const want = 0.01 / (0.3 * 0.2);
    assert.ok(Math.abs(h - want) <= 0.03 * want + 0.5 * s0.spacing, `level ${(h * 1000).toFixed(1)} mm for ${(want * 1000).toFixed(1)}`);
    assert.match(await readout(page, 'poured'), /; the nozzle stops at 417 \(10\.00 L\)$/);
    // The pool at rest is the largest blob: a 0.3 m × 167 mm rectangle,
    // 4πA/P² = 0.72 with sharp corners, 0.75–0.78 with the outline's
    // corners rounded to one to two spacings (dx = 11 mm here); a rough
    // surface lowers it. Stray drops may count as blobs of their own.
    const blobText = await readout(page, 'blobs');
    console.log(`blobs at rest: ${blobText}`);
    const blobs = /^(\d+) · the largest (\d\.\d\d) round/.exec(blobText);
    assert.ok(blobs !== null, blobText);
    assert.ok(Number(blobs[1]) >= 1, blobs[0]);
    const round = Number(blobs[2]);
    assert.ok(round > 0.7 && round < 0.8, `the pool reads ${round} round`);
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('stops the nozzle once the pour volume is in', LONG, async () => {
    // 0.5 L at dx = √(0.12/1000) m: 0.0025 m² / dx² = 21 particles, at
    // 200/s poured in about 0.1 s.
    const { page, errors } = await open('?pourVolume=0.50&pourFlow=4.8&maxParticles=1000');
    await pause(page);
    const total = await page.evaluate(() => window.rill?.layout().pourTotal);
    const dx = (await state(page)).spacing;
    assert.equal(total, Math.round(0.0025 / (dx * dx)));
    assert.equal(total, 21);
    const s = await step(page, 30);
    assert.equal(s.flow?.added, 21);
    assert.equal(s.count, 21);
    const later = await step(page, 12);
    assert.equal(later.count, 21, 'the nozzle poured past its total');
    assert.match(await readout(page, 'poured'), /^21 particles · 0\.50 L; the nozzle stops at 21 \(0\.50 L\)$/);
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('pours honey (10 Pa·s) into a mound where water runs out to the walls, at the substeps water takes', LONG, async () => {
    // 1 L/s poured into the middle of a tank 1 m wide; at t = 2 s, with the
    // nozzle still on, how far the pool reaches from the nozzle: the
    // furthest particle slower than 0.3 m/s (the falling jet is faster),
    // as a fraction of the half width. Water runs out to the walls within
    // a second; honey spreads by lubrication flow (Huppert 1982; see
    // validation_viscous_spreading.rs), slowly. Measured (one thread):
    // water 1.00, honey 0.38, both at 2 substeps a frame. The substeps are
    // compared as the engine's next substep (World::stable_dt), not as the
    // readout's substeps per frame: that counts the pacer's pieces too,
    // which on a loaded machine split a frame's time unevenly (CI once read
    // 2.5 for honey, shown as 3, beside water's 2).
    const pool = async (mu: number): Promise<{ reach: number; substeps: number; dt: number }> => {
      const { page, errors } = await open(`?viscosity=${String(mu)}&width=1&pourVolume=3&pourFlow=1&maxParticles=5000`);
      await simUntil(page, 2);
      const engine = await readout(page, 'engine');
      await pause(page);
      const s = await state(page);
      const half = s.params.width / 2;
      const x0 = await page.evaluate(() => window.rill?.layout().nozzle.position[0] ?? 0);
      const [xs, vs] = [await positions(page), await page.evaluate(() => window.rill?.velocities() ?? [])];
      let reach = 0;
      for (let i = 0; i + 1 < xs.length; i += 2) {
        if (Math.hypot(vs[i] ?? 0, vs[i + 1] ?? 0) > 0.3) continue;
        reach = Math.max(reach, Math.abs((xs[i] ?? 0) - x0));
      }
      const m = /, (\d+) substeps per/.exec(engine);
      assert.ok(m !== null, engine);
      assert.deepEqual(errors, []);
      await page.close();
      return { reach: reach / half, substeps: Number(m[1]), dt: s.stableDt };
    };
    const water = await pool(0.001);
    const honey = await pool(10);
    console.log(
      `reach at 2 s: water ${water.reach.toFixed(2)}, honey ${honey.reach.toFixed(2)} of the half width; ` +
        `substeps a frame ${String(water.substeps)} and ${String(honey.substeps)}, next substep ` +
        `${(water.dt * 1000).toFixed(2)} and ${(honey.dt * 1000).toFixed(2)} ms`,
    );
    assert.ok(water.reach > 0.9, `water reached ${water.reach.toFixed(2)} of the half width`);
    assert.ok(honey.reach < 0.7, `honey reached ${honey.reach.toFixed(2)} of the half width`);
    // The explicit viscous limit would be 0.11 ms; the frame's own limit
    // (1/60 s over PBF's substeps) binds both.
    assert.ok(water.dt > 0, 'no stats');
    assert.ok(
      honey.dt >= 0.99 * water.dt,
      `honey's next substep ${(honey.dt * 1000).toFixed(3)} ms, water's ${(water.dt * 1000).toFixed(3)} ms`,
    );
  });

  void it('shares its link and exports the series (CSV), the canvas (PNG) and a recording (WebM)', LONG, async () => {
    const { page, errors } = await open('?pourFlow=4.8&maxParticles=1000');
    await browser.context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: served.url });
    await simUntil(page, 1.0);
    // Share: the page's own address, which holds every setting.
    await page.locator('#share').click();
    await page.waitForFunction(() => document.querySelector('#status')?.textContent.includes('Link copied') === true, null, {
      timeout: 10_000,
    });
    assert.equal(await page.evaluate(() => navigator.clipboard.readText()), page.url());
    assert.match(page.url(), /pourFlow=4.8/);
    // CSV: a header with units, then a row per readout, time increasing,
    // the particle count rising while it pours.
    const csvDownload = page.waitForEvent('download');
    await page.locator('#export-csv').click();
    const csv = await csvDownload;
    assert.match(csv.suggestedFilename(), /^rill-series-t[\d.]+s\.csv$/);
    const lines = (await readFile(await csv.path(), 'utf8')).trim().split('\n');
    assert.equal(
      lines[0],
      'time_s,particles,fill_level_mm,volume_l,inflow_l_per_s,outflow_l_per_s,probe_pressure_pa,max_speed_m_per_s',
    );
    const rows = lines.slice(1).map((l) => l.split(','));
    assert.ok(rows.length >= 5, `${rows.length} rows after 1 s`);
    const col = (k: number): number[] => rows.map((r) => Number(r[k] ?? NaN));
    const times = col(0);
    assert.ok(times.every((t, k) => k === 0 || t > (times[k - 1] ?? Infinity)), `times ${times.join(' ')}`);
    const counts = col(1);
    assert.ok((counts.at(-1) ?? 0) > (counts[0] ?? Infinity), `counts ${counts.join(' ')}`);
    assert.ok(col(4).every((v) => Number.isFinite(v) && v >= 0), 'inflow');
    // PNG: the canvas as drawn, liquid and all (not one flat colour).
    const pngDownload = page.waitForEvent('download');
    await page.locator('#export-png').click();
    const png = await pngDownload;
    assert.match(png.suggestedFilename(), /^rill-t[\d.]+s\.png$/);
    const image = PNG.sync.read(await readFile(await png.path()));
    assert.ok(image.width > 100 && image.height > 100, `${image.width} × ${image.height}`);
    const colours = new Set<number>();
    for (let k = 0; k < image.data.length; k += 4 * 97) colours.add(image.data.readUInt32BE(k));
    assert.ok(colours.size > 20, `${colours.size} colours in the PNG`);
    // WebM: about a second of the running canvas.
    await page.locator('#record').click();
    assert.equal(await page.locator('#record').textContent(), 'Stop recording');
    await page.waitForTimeout(1500);
    const webmDownload = page.waitForEvent('download');
    await page.locator('#record').click();
    const webm = await webmDownload;
    assert.match(webm.suggestedFilename(), /^rill-t[\d.]+s\.webm$/);
    const video = await readFile(await webm.path());
    assert.ok(video.length > 1000, `${video.length} bytes of video`);
    assert.equal(video.readUInt32BE(0), 0x1a45dfa3, 'not a WebM (EBML) file');
    assert.equal(await page.locator('#record').textContent(), 'Record');
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('reads the level of the liquid in the tank, not of the falling jet: a pour starting, a drain with the nozzle on, a nearly empty tank', LONG, async () => {
    // The nozzle is 0.36 m above the floor: a level read from the jet shows
    // about 350 mm (issue 18). Each shown level is the readout's, in mm.
    const shown = async (page: Page): Promise<{ mm: number; torricelliMm: number | null }> => {
      // Both in one read: a stats message between two reads changes both.
      const [fill, t] = await page.evaluate(() => [
        document.querySelector('[data-readout="fill"]')?.textContent ?? '',
        document.querySelector('[data-theory="torricelli-predicted"]')?.textContent ?? '',
      ]);
      const mm = fill === 'empty' ? 0 : Number(/^(\d+) mm/.exec(fill)?.[1] ?? NaN);
      const at = /at h = (\d+) mm/.exec(t);
      return { mm, torricelliMm: at === null ? null : Number(at[1]) };
    };
    const levels = async (page: Page, from: number, to: number): Promise<number[]> => {
      const out: number[] = [];
      for (let t = from; t <= to; t += 0.2) {
        await simUntil(page, t);
        const r = await shown(page);
        assert.ok(Number.isFinite(r.mm), `unreadable level at ${t.toFixed(1)} s`);
        // The theory panel uses the same level.
        if (r.torricelliMm !== null) assert.equal(r.torricelliMm, r.mm, `theory at ${r.torricelliMm} mm, readout ${r.mm} mm`);
        out.push(r.mm);
      }
      return out;
    };
    // A pour starting into an empty tank: the jet is all there is at first.
    let { page, errors } = await open('?maxParticles=2000');
    const start = await levels(page, 0.1, 1.0);
    assert.ok(Math.max(...start) <= 40, `levels at the start of the pour: ${start.join(', ')} mm`);
    assert.deepEqual(errors, []);
    await page.close();
    // Draining with the nozzle on: about 30 particles stay in the tank (a
    // pool about 13 mm deep if it were flat) while the jet falls through.
    ({ page, errors } = await open('?fill=5&drain=1&maxParticles=1000'));
    const draining = await levels(page, 1.0, 4.0);
    assert.ok(Math.max(...draining) <= 60, `levels while draining with the nozzle on: ${draining.join(', ')} mm`);
    assert.deepEqual(errors, []);
    await page.close();
    // Nearly empty: a handful of particles on the floor.
    ({ page, errors } = await open('?fill=3&drain=1&pour=0&maxParticles=1000'));
    const s = await simUntil(page, 2.5);
    const last = await shown(page);
    assert.ok(s.count <= 10, `${s.count} particles left`);
    assert.ok(last.mm <= 11, `a nearly empty tank reads ${last.mm} mm`);
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('reads out the fill level, liquid volume, inflow and outflow', LONG, async () => {
    const { page, errors } = await open('?fill=30&pourFlow=4.8&maxParticles=1000');
    await simUntil(page, 0.2);
    await pause(page);
    // 0.6 s more, frame by frame: the inflow window (0.5 s) is all pouring.
    const s = await step(page, 36);
    const dx = s.spacing;
    const fill = /^(\d+) mm \((\d+\.\d{3}) m\) · ([\d.]+) % of 400 mm$/.exec(await readout(page, 'fill'));
    assert.ok(fill !== null, await readout(page, 'fill'));
    const level = s.fillLevel ?? NaN;
    assert.equal(Number(fill[1]), Math.round(level * 1000));
    assert.ok(Math.abs(Number(fill[3]) - (100 * level) / 0.4) < 0.06);
    const volume = /^(\d+\.\d{4}) m² per m of depth · (\d+\.\d{2}) L at 0\.20 m depth$/.exec(await readout(page, 'volume'));
    assert.ok(volume !== null, await readout(page, 'volume'));
    // Everything is inside the box, jet included: volume = count·dx².
    const v = Number(volume[1]);
    assert.ok(Math.abs(v - s.count * dx * dx) < 1e-4 + 0.01 * v, `volume ${v} m² for ${s.count} particles`);
    assert.ok(Math.abs(Number(volume[2]) - v * 200) < 0.02 + 0.001 * v * 200);
    // The level of a box is about volume / width (within a spacing or two:
    // the surface is the pool's, the jet and the ripples are not).
    assert.ok(Math.abs(level - v / 0.3) < 2 * dx, `level ${level} m, volume / width ${v / 0.3} m`);
    const inflow = /^(\d+) particles\/s · (\d+\.\d{3}) L\/s$/.exec(await readout(page, 'inflow'));
    assert.ok(inflow !== null, await readout(page, 'inflow'));
    assert.ok(Math.abs(Number(inflow[1]) - 200) <= 30, `inflow ${inflow[1]} particles/s for 200`);
    const ls = Number(inflow[1]) * dx * dx * 0.2 * 1000;
    assert.ok(Math.abs(Number(inflow[2]) - ls) < 0.01 * ls + 0.002, `inflow ${inflow[2]} L/s for ${ls}`);
    assert.equal(await readout(page, 'outflow'), '0 particles/s · 0.000 L/s');
    assert.match(await readout(page, 'pressure'), /^[\d.]+ k?Pa vs ρgh [\d.]+ k?Pa \(h = \d+ mm over the probe/);
    assert.deepEqual(errors, []);
    await page.close();
  });
  void it('drops a boat (a concave hull) that floats upright on its empty hold', LONG, async () => {
    // 0.24 m boat, walls 0.03 m (5.5 spacings at 4,000 particles), of wood:
    // 6.7 kg/m, so by Archimedes (the empty hold counts) a draft of
    // 6.7 / (1000 × 0.24) = 0.028 m, its centre about 0.16 m up with the
    // water 0.16 m deep.
    const { page, errors } = await open('?fill=40&pour=0&maxParticles=4000&tool=drop&bodyShape=boat&bodySize=0.24');
    await pause(page);
    // Once the canvas has stopped moving (see `settledClient`); a refused
    // drop says why in the failure.
    const [cx, cy] = await settledClient(page, 0, 0.3);
    await page.mouse.click(cx, cy);
    await page.waitForFunction(() => window.rill?.bodies().length === 1, null, { timeout: 30_000 }).catch(async (e: unknown) => {
      const status = await page.locator('#status').textContent();
      throw new Error(`no boat: ${String(e)}; status: ${String(status)}`);
    });
    await page.getByRole('button', { name: 'Play' }).click();
    const t0 = (await state(page)).time;
    await simUntil(page, t0 + 2);
    let low = Infinity;
    let tilt = 0;
    for (let k = 1; k <= 5; k++) {
      await simUntil(page, t0 + 2 + 0.1 * k);
      const [boat] = await page.evaluate(() => window.rill?.bodies() ?? []);
      assert.ok(boat !== undefined);
      low = Math.min(low, boat.y);
      tilt = Math.max(tilt, Math.abs(boat.angle));
    }
    console.log(`boat (wood, 0.24 m): lowest centre ${low.toFixed(4)} m, largest tilt ${((tilt * 180) / Math.PI).toFixed(1)}°`);
    // Afloat (sunk, its centre would be 0.03 m up) and upright.
    assert.ok(low > 0.12, `boat centre down to ${low} m`);
    assert.ok(tilt < (15 * Math.PI) / 180, `boat tilted ${tilt} rad`);
    assert.deepEqual(errors, []);
    await page.close();
  });
  void it('drops bodies: refuses one into the liquid or too small with the reason; wood floats, aluminium sinks', LONG, async () => {
    // Water 0.16 m deep in the 0.3 m × 0.4 m box (floor at y = 0), nozzle
    // off; clicks drop 0.08 m boxes.
    const { page, errors } = await open('?fill=40&pour=0&maxParticles=1000&tool=drop&bodySize=0.08');
    await pause(page);
    const dx = (await state(page)).spacing;
    const bodies = (): Promise<ReturnType<RillDebug['bodies']>> => page.evaluate(() => window.rill?.bodies() ?? []);
    const click = async (x: number, y: number): Promise<void> => {
      const [cx, cy] = await settledClient(page, x, y);
      await page.mouse.click(cx, cy);
    };
    const lastError = page.locator('#status li.error').last();

    // Into the liquid: the engine refuses, and says why.
    await click(0, 0.08);
    await lastError.waitFor({ state: 'visible', timeout: 30_000 });
    // In plain words, what to do; the engine's own words as the details.
    assert.match(
      (await lastError.textContent()) ?? '',
      /^Body not dropped: it would land inside the liquid \(on \d+ particles of it\): click above the liquid to drop it\./,
    );
    assert.match(
      (await lastError.locator('.details').textContent()) ?? '',
      /^bodies\[0\]\.position: the body would cover \d+ particles of liquid/,
    );
    // Too small (under 4 spacings, 0.044 m here): refused with the
    // engine's minimum, shown under the size control too.
    await type(page, 'bodySize', '0.02');
    await click(-0.07, 0.3);
    const sizeError = page.locator('#p-bodySize-error');
    await sizeError.waitFor({ state: 'visible', timeout: 30_000 });
    assert.match((await sizeError.textContent()) ?? '', /bodies\[0\]\.shape\.box\.width: 0\.02 m is out of range \[0\.04\d*, 100\] m/);
    assert.equal((await bodies()).length, 0, 'a refused drop added a body');

    // A wood box on the left, an aluminium one on the right, over the water.
    await type(page, 'bodySize', '0.08');
    await click(-0.07, 0.3);
    await page.waitForFunction(() => window.rill?.bodies().length === 1, null, { timeout: 30_000 });
    await page.locator('#p-bodyMaterial').selectOption('aluminium');
    await click(0.07, 0.3);
    await page.waitForFunction(() => window.rill?.bodies().length === 2, null, { timeout: 30_000 });
    // The last dropped is the one read out.
    assert.equal(await page.evaluate(() => window.rill?.selectedBody()), 1);
    assert.equal(await page.locator('[data-body-readout="density"]').textContent(), '2,700 kg/m³');
    assert.equal(await page.locator('[data-body-readout="count"]').textContent(), '2 bodies');
    const [wood0, alu0] = await bodies();
    assert.ok(wood0 !== undefined && alu0 !== undefined);
    assert.deepEqual([wood0.material, wood0.density, alu0.material, alu0.density], ['wood', 600, 'aluminium', 2700]);
    assert.ok(Math.abs(wood0.x + 0.07) < 1e-3 && Math.abs(wood0.y - 0.3) < 1e-3, `dropped at (${wood0.x}, ${wood0.y})`);

    // Let them fall and settle for 3 s, then sample the wood's submerged
    // fraction over 1 s.
    await page.getByRole('button', { name: 'Play' }).click();
    const t0 = (await state(page)).time;
    await simUntil(page, t0 + 3);
    const fractions: number[] = [];
    let woodLow = Infinity;
    let aluHigh = -Infinity;
    for (let k = 1; k <= 10; k++) {
      await simUntil(page, t0 + 3 + 0.1 * k);
      const [wood, alu] = await bodies();
      assert.ok(wood !== undefined && alu !== undefined);
      fractions.push(wood.submerged);
      woodLow = Math.min(woodLow, wood.y);
      aluHigh = Math.max(aluHigh, alu.y);
    }
    const fraction = fractions.reduce((a, f) => a + f, 0) / fractions.length;
    console.log(
      `wood box (600 kg/m³): submerged fraction ${fraction.toFixed(3)} (0.6 expected), lowest centre ${woodLow.toFixed(4)} m; ` +
        `aluminium box: highest centre ${aluHigh.toFixed(4)} m (0.04 m on the floor), dx ${dx.toFixed(4)} m`,
    );
    assert.ok(fraction > 0.3 && fraction < 0.9, `wood submerged fraction ${fraction}`);
    // Floats: its bottom (0.04 m under the centre) well clear of the floor.
    assert.ok(woodLow - 0.04 > 0.05, `wood centre down to ${woodLow} m`);
    // Sinks: resting on the floor (centre half its height up).
    assert.ok(aluHigh < 0.04 + 2 * dx, `aluminium centre at ${aluHigh} m`);
    // The readouts show the selected (aluminium) body with units.
    assert.equal(await page.locator('[data-body-readout="submerged"]').textContent(), '100 %');
    assert.match((await page.locator('[data-body-readout="buoyancy"]').textContent()) ?? '', /^-?\d+\.\d{2} N\/m$/);
    assert.match((await page.locator('[data-body-readout="speed"]').textContent()) ?? '', /^\d+\.\d{3} m\/s$/);
    assert.deepEqual(errors, []);
    await page.close();
  });

  void it('grabs a body, lifts it out of the water, and lets it go', LONG, async () => {
    const { page, errors } = await open('?fill=40&pour=0&maxParticles=1000&tool=drop&bodySize=0.08');
    const bodies = (): Promise<ReturnType<RillDebug['bodies']>> => page.evaluate(() => window.rill?.bodies() ?? []);
    const [dx0, dy0] = await toClient(page, 0, 0.3);
    await page.mouse.click(dx0, dy0);
    await page.waitForFunction(() => window.rill?.bodies().length === 1, null, { timeout: 30_000 });
    // Floating after 2 s.
    await simUntil(page, (await state(page)).time + 2);
    const [floating] = await bodies();
    assert.ok(floating !== undefined && floating.y < 0.25, `not floating: y = ${floating?.y}`);
    // Press on it (its centre), pull it up and to the left, hold.
    const [gx, gy] = await toClient(page, floating.x, floating.y);
    await page.mouse.move(gx, gy);
    await page.mouse.down();
    const target: [number, number] = [-0.06, 0.3];
    const [tx, ty] = await toClient(page, target[0], target[1]);
    await page.mouse.move(tx, ty, { steps: 8 });
    const t1 = (await state(page)).time;
    await simUntil(page, t1 + 1.5);
    const [held] = await bodies();
    assert.ok(held !== undefined);
    const off = Math.hypot(held.x - target[0], held.y - target[1]);
    console.log(`held body: ${off.toFixed(4)} m from the pointer after 1.5 s`);
    assert.ok(off < 0.03, `held ${off} m from the pointer`);
    assert.equal((await bodies()).length, 1, 'the press dropped another body instead of grabbing');
    // Let go: it falls back and floats again.
    await page.mouse.up();
    await simUntil(page, (await state(page)).time + 2);
    const [after] = await bodies();
    assert.ok(after !== undefined && after.y < 0.25 && after.y > 0.1, `after release y = ${after?.y}`);
    // Clear bodies: none left, none drawn, and the liquid runs on.
    await page.getByRole('button', { name: 'Clear bodies' }).click();
    await page.waitForFunction(() => window.rill?.bodies().length === 0, null, { timeout: 30_000 });
    assert.equal(await page.locator('[data-body-readout="count"]').textContent(), 'no bodies');
    await simUntil(page, (await state(page)).time + 0.2);
    assert.deepEqual(errors, []);
    await page.close();
  });
});

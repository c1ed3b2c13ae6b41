// Makes docs/screenshot.png: the app mid-pour with a wood and an ice box
// floating, in headless Chromium.
//   npm run screenshot                                  (builds and serves web/dist)
//   SHOT_URL=http://127.0.0.1:4173/ npx tsx scripts/screenshot.ts   (a running ./run.sh)
//   SHOT_QUERY= SHOT_PLAY=0 SHOT_DROPS= npx tsx scripts/screenshot.ts ../docs/first-view.png   (the page as it opens)

import { mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { launch } from './lib/chromium';
import { serveDist, WEB_ROOT } from './lib/server';

const OUT = process.argv[2] ?? join(WEB_ROOT, '..', 'docs', 'screenshot.png');
/** A view worth showing: half full and pouring, with the readouts under it. */
const QUERY = process.env.SHOT_QUERY ?? '?fill=40&pourFlow=2.4&maxParticles=3000';
const WAIT_S = Number(process.env.SHOT_SIM_S ?? '1.5');
/** SHOT_PLAY=0: the page as it opens, paused on its ready scene. */
const PLAY = process.env.SHOT_PLAY !== '0';
/** Bodies dropped before the shot, "x,y,material" (world m) separated by ";". */
const DROPS = (process.env.SHOT_DROPS ?? '-0.08,0.3,wood;0.07,0.3,ice').split(';').filter((d) => d !== '');

const served = process.env.SHOT_URL === undefined ? await serveDist() : { url: process.env.SHOT_URL, close: () => Promise.resolve() };
const browser = await launch({ width: 1280, height: 820 });
try {
  const page = await browser.context.newPage();
  const errors: string[] = [];
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`${served.url}${QUERY}`);
  // The page opens paused.
  await page.waitForFunction(() => window.rill?.state().ready === true, null, { timeout: 180_000 });
  if (PLAY) await page.locator('#play').click();
  if (DROPS.length > 0) {
    // Let some liquid in first, then drop the bodies onto it.
    await page.waitForFunction(() => (window.rill?.state().time ?? 0) >= 0.3, null, { timeout: 180_000 });
    await page.locator('#p-tool').selectOption('drop');
    for (const [k, d] of DROPS.entries()) {
      const [x, y, material] = d.split(',');
      await page.locator('#p-bodyMaterial').selectOption(material ?? 'wood');
      const [cx, cy] = await page.evaluate(([wx, wy]) => window.rill?.worldToClient(wx, wy) ?? [0, 0], [Number(x), Number(y)] as [number, number]);
      await page.mouse.click(cx, cy);
      await page.waitForFunction((n) => (window.rill?.bodies().length ?? 0) > n, k, { timeout: 30_000 });
    }
  }
  if (PLAY) await page.waitForFunction((t) => (window.rill?.state().time ?? 0) >= t, WAIT_S, { timeout: 180_000 });
  await page.waitForTimeout(500);
  mkdirSync(dirname(OUT), { recursive: true });
  await page.screenshot({ path: OUT });
  console.log(`wrote ${OUT}`);
  if (errors.length > 0) console.error(`page errors:\n${errors.join('\n')}`);
} finally {
  await browser.close();
  await served.close();
}

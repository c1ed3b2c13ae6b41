// Makes docs/screenshot.png: the app mid-pour, in headless Chromium.
//   npm run screenshot                                  (builds and serves web/dist)
//   SHOT_URL=http://127.0.0.1:4173/ npx tsx scripts/screenshot.ts   (a running ./run.sh)

import { mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { launch } from './lib/chromium';
import { serveDist, WEB_ROOT } from './lib/server';

const OUT = process.argv[2] ?? join(WEB_ROOT, '..', 'docs', 'screenshot.png');
/** A view worth showing: half full and pouring, with the readouts under it. */
const QUERY = process.env.SHOT_QUERY ?? '?fill=40&pourRate=300&maxParticles=3000';
const WAIT_S = Number(process.env.SHOT_SIM_S ?? '1.5');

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
  await page.waitForFunction((t) => (window.rill?.state().time ?? 0) >= t, WAIT_S, { timeout: 180_000 });
  await page.waitForTimeout(500);
  mkdirSync(dirname(OUT), { recursive: true });
  await page.screenshot({ path: OUT });
  console.log(`wrote ${OUT}`);
  if (errors.length > 0) console.error(`page errors:\n${errors.join('\n')}`);
} finally {
  await browser.close();
  await served.close();
}

// End-to-end: the npm package (packages/rill) as a new user gets it. `npm
// pack` makes the tarball (scripts/pack.ts); it is installed into an empty
// project, offline, and the two examples of its README run there as they
// are written: the Node one prints the particle count and the time, the
// browser one, in a page that Vite bundles or serves in development, draws
// the water on a canvas.

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, describe, it } from 'node:test';
import { build, createServer, preview } from 'vite';
import { launch } from '../../scripts/lib/chromium';
import type { Browser } from '../../scripts/lib/chromium';
import { pack, PACKAGE } from '../../scripts/pack';

/** The README's example under `<!-- example:NAME -->`. */
function example(name: string): string {
  const readme = readFileSync(join(PACKAGE, 'README.md'), 'utf8');
  const m = new RegExp(`<!-- example:${name} -->\\n\`\`\`js\\n([\\s\\S]*?)\`\`\``).exec(readme);
  assert.ok(m?.[1] !== undefined, `README.md has no example:${name}`);
  return m[1];
}

let project: string;
let browser: Browser | undefined;

before(() => {
  project = mkdtempSync(join(tmpdir(), 'rill-package-'));
  const tarball = pack(project);
  writeFileSync(join(project, 'package.json'), JSON.stringify({ name: 'empty', private: true, type: 'module' }));
  execFileSync('npm', ['install', '--offline', '--no-audit', '--no-fund', tarball], { cwd: project, stdio: 'pipe' });
});

after(async () => {
  await browser?.close();
  rmSync(project, { recursive: true, force: true });
});

/** The README's browser example on a page of the project. */
function writePage(): void {
  writeFileSync(
    join(project, 'index.html'),
    '<!doctype html><title>rill</title><canvas width="400" height="400"></canvas><script type="module" src="./main.js"></script>\n',
  );
  writeFileSync(join(project, 'main.js'), example('browser'));
}

/** Opens `url` and counts the water's pixels on the canvas (blue, #2a7fff:
 * the 696 particles' 3 × 3 squares) until there are `enough` or 10 s have
 * passed; with the page's errors. */
async function water(url: string | undefined, enough = 2000): Promise<{ pixels: number; errors: string[] }> {
  assert.ok(url !== undefined);
  browser ??= await launch({ width: 500, height: 500 });
  const page = await browser.context.newPage();
  const errors: string[] = [];
  // Failed loads by address (the browser's console line names none); the
  // page has no icon.
  page.on('console', (m) => {
    if (m.type() === 'error' && !m.text().startsWith('Failed to load resource')) errors.push(m.text());
  });
  page.on('response', (r) => {
    if (r.status() >= 400 && !r.url().endsWith('/favicon.ico')) errors.push(`${String(r.status())} ${r.url()}`);
  });
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(url);
  let pixels = 0;
  for (let t = 0; t < 20 && (pixels < enough || enough === 0); t++) {
    await page.waitForTimeout(500);
    pixels = await page.evaluate(() => {
      const d = document.querySelector('canvas')?.getContext('2d')?.getImageData(0, 0, 400, 400).data;
      let n = 0;
      for (let i = 0; d !== undefined && i < d.length; i += 4) {
        if ((d[i + 2] ?? 0) > 200 && (d[i] ?? 255) < 100) n++;
      }
      return n;
    });
    if (enough === 0 && errors.length > 0) break;
  }
  await page.close();
  return { pixels, errors };
}

// The app's thread setting does not reach the package: run once.
const single = process.env.RILL_E2E_THREADS === '1';

void describe('the npm package, installed from its tarball', { skip: single }, () => {
  void it("runs the README's Node example", () => {
    writeFileSync(join(project, 'node.mjs'), example('node'));
    const out = execFileSync('node', ['node.mjs'], { cwd: project, encoding: 'utf8' });
    // The block of 0.48 m × 0.58 m at the default 2 cm spacing: 24 × 29
    // particles, none lost from the closed tank; 60 frames of 1/60 s.
    assert.match(out, /^696 particles at t = 1\.00 s\n$/);
  });

  void it("draws water with the README's browser example, bundled by Vite", { timeout: 120_000 }, async () => {
    writePage();
    await build({ root: project, configFile: false, logLevel: 'warn', build: { outDir: 'dist' } });
    // The module is bundled as an asset beside the code that loads it.
    const assets = readdirSync(join(project, 'dist/assets'));
    assert.ok(
      assets.some((f) => f.endsWith('.wasm')),
      `no .wasm in ${assets.join(', ')}`,
    );
    const server = await preview({
      root: project,
      configFile: false,
      logLevel: 'warn',
      preview: { port: 0, host: '127.0.0.1', strictPort: false, open: false },
    });
    try {
      const { pixels, errors } = await water(server.resolvedUrls?.local[0]);
      assert.deepEqual(errors, []);
      assert.ok(pixels >= 2000, `only ${String(pixels)} blue pixels`);
    } finally {
      await server.close();
    }
  });

  void it("draws water on Vite's development server, set up as the README says", { timeout: 120_000 }, async () => {
    writePage();
    for (const exclude of [true, false]) {
      rmSync(join(project, 'node_modules/.vite'), { recursive: true, force: true });
      const server = await createServer({
        root: project,
        configFile: false,
        logLevel: 'warn',
        ...(exclude ? { optimizeDeps: { exclude: ['rill-sph'] } } : {}),
        server: { port: 0, host: '127.0.0.1', strictPort: false },
      });
      await server.listen();
      try {
        const { pixels, errors } = await water(server.resolvedUrls?.local[0], exclude ? 2000 : 0);
        if (exclude) {
          assert.deepEqual(errors, []);
          assert.ok(pixels >= 2000, `only ${String(pixels)} blue pixels`);
        } else {
          // Pre-bundled, the code looks for the module where it is not: the
          // error says what to do.
          assert.equal(pixels, 0);
          assert.ok(
            errors.some((e) => e.includes("optimizeDeps: { exclude: ['rill-sph'] }")),
            errors.join('\n'),
          );
        }
      } finally {
        await server.close();
      }
    }
  });
});

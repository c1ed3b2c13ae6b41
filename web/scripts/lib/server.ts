// Serves web/dist (the production build) on a free localhost port with
// `vite preview`, for the end-to-end tests, the screenshot and the benchmark.

import { fileURLToPath } from 'node:url';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { preview } from 'vite';

export const WEB_ROOT = fileURLToPath(new URL('../..', import.meta.url));

export interface Served {
  url: string;
  close(): Promise<void>;
}

/** `isolated` false serves without vite.config.ts's cross-origin isolation
 * headers: a host that does not send them, where the app falls back to its
 * single-thread engine. */
export async function serveDist({ isolated = true }: { isolated?: boolean } = {}): Promise<Served> {
  for (const f of ['dist/index.html', 'dist/rill.wasm', 'dist/rill-mt.wasm']) {
    if (!existsSync(join(WEB_ROOT, f))) throw new Error(`${f} is missing: run npm run build first`);
  }
  const server = await preview({
    root: WEB_ROOT,
    logLevel: 'warn',
    ...(isolated ? {} : { configFile: false as const, base: './' }),
    preview: { port: 0, host: '127.0.0.1', strictPort: false, open: false },
  });
  const url = server.resolvedUrls?.local[0];
  if (url === undefined) throw new Error('vite preview did not report a URL');
  return {
    url,
    close: () => server.close(),
  };
}

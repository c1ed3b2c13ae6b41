import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vitest/config';

// public/rill.wasm and public/rill-mt.wasm are built by scripts/build-wasm.sh
// (never committed) and served as static files; the worker fetches them.
//
// The threaded module shares its memory with its pool's workers, which a
// browser allows only on a cross-origin isolated page: these two headers
// (any host of the built site must send them too; README, "Threads").
const ISOLATED = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

export default defineConfig({
  base: './',
  // The app uses the engine's npm package (packages/rill) from its sources,
  // as tsconfig.json's `paths` does.
  resolve: {
    alias: { 'rill-sph': fileURLToPath(new URL('../packages/rill/src/index.ts', import.meta.url)) },
  },
  build: {
    target: 'es2022',
    // Shaders are inlined (?raw); the wasm stays a separate file.
    assetsInlineLimit: 0,
    // The app, and the example of rill's water in a planck.js game.
    rollupOptions: {
      input: {
        app: 'index.html',
        planck: 'examples/planck.html',
      },
    },
  },
  worker: { format: 'es' },
  preview: { host: '127.0.0.1', headers: ISOLATED },
  server: { host: '127.0.0.1', headers: ISOLATED },
  test: {
    include: ['test/unit/**/*.test.ts'],
    environment: 'node',
  },
});

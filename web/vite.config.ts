import { defineConfig } from 'vitest/config';

// public/rill.wasm is built by scripts/build-wasm.sh (never committed) and
// served as a static file; the worker fetches it.
export default defineConfig({
  base: './',
  build: {
    target: 'es2022',
    // Shaders are inlined (?raw); the wasm stays a separate file.
    assetsInlineLimit: 0,
  },
  worker: { format: 'es' },
  preview: { host: '127.0.0.1' },
  server: { host: '127.0.0.1' },
  test: {
    include: ['test/unit/**/*.test.ts'],
    environment: 'node',
  },
});

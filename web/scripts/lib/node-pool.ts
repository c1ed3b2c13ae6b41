// Starts pool threads of the threaded engine module in Node (worker_threads
// running thread-node.ts through tsx): the `spawn` of Engine.threaded.
import { Worker } from 'node:worker_threads';
import type { SpawnThread, ThreadReply } from 'rill-sph';

export const nodeSpawn: SpawnThread = (start) => {
  // The worker loads thread-node.ts through tsx's loader, registered in
  // the worker itself (workers do not inherit the parent's loaders).
  const entry = JSON.stringify(new URL('./thread-node.ts', import.meta.url).href);
  const boot = `import('tsx/esm/api').then((t) => { t.register(); return import(${entry}); });`;
  const w = new Worker(boot, { eval: true, workerData: start });
  const running = new Promise<void>((resolve, reject) => {
    w.once('message', (m: ThreadReply) => {
      if (m.type === 'running') {
        // The pool's threads never end: once running they must not keep
        // Node alive.
        w.unref();
        resolve();
      } else reject(new Error(m.message));
    });
    w.once('error', reject);
  });
  return { worker: { terminate: () => void w.terminate() }, running };
}

// A pool thread of the threaded engine module in Node (worker_threads), as
// web/src/worker/thread.worker.ts is in the browser: started by
// `nodeSpawn` (node-pool.ts: the lockstep test, the threads benchmark) with its ThreadStart.
import { parentPort, workerData } from 'node:worker_threads';
import { runThread } from '../../src/worker/threads';
import type { ThreadReply, ThreadStart } from '../../src/worker/threads';

const reply = (r: ThreadReply) => parentPort?.postMessage(r);
try {
  runThread(workerData as ThreadStart, () => {
    reply({ type: 'running' });
  });
} catch (e) {
  reply({ type: 'failed', message: e instanceof Error ? e.message : String(e) });
}

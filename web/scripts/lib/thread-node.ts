// A pool thread of the threaded engine module in Node (worker_threads), as
// web/src/worker/thread.worker.ts is in the browser: started by
// `nodeSpawn` (node-pool.ts: the lockstep test, the threads benchmark) with its ThreadStart.
import { parentPort, workerData } from 'node:worker_threads';
import { runThread } from 'rill-sph';
import type { ThreadStart } from 'rill-sph';

runThread(workerData as ThreadStart, (r) => parentPort?.postMessage(r));

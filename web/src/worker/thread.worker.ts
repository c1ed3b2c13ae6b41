// A pool thread of the threaded engine module (threads.ts): started by the
// simulation worker with its ThreadStart, it enters the module's pool and
// never returns, unless it fails first: then it says why to its parent and,
// on the ThreadStart's `failures` channel, to the page (`runThread`).
import { runThread } from 'rill-sph';
import type { ThreadReply, ThreadStart } from 'rill-sph';

interface ThreadScope {
  postMessage(message: ThreadReply): void;
  onmessage: ((e: MessageEvent<ThreadStart>) => void) | null;
}
const scope = self as unknown as ThreadScope;

scope.onmessage = (e) => {
  scope.onmessage = null;
  runThread(e.data, (r) => {
    scope.postMessage(r);
  });
};

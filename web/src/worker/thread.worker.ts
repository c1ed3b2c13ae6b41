// A pool thread of the threaded engine module (threads.ts): started by the
// simulation worker with its ThreadStart, it enters the module's pool and
// never returns, unless it fails first: then it says why to its parent and,
// on the ThreadStart's `failures` channel, to the page.
import { runThread } from './threads';
import type { PoolFailure, ThreadReply, ThreadStart } from './threads';

interface ThreadScope {
  postMessage(message: ThreadReply): void;
  onmessage: ((e: MessageEvent<ThreadStart>) => void) | null;
}
const scope = self as unknown as ThreadScope;

scope.onmessage = (e) => {
  scope.onmessage = null;
  try {
    runThread(e.data, () => {
      scope.postMessage({ type: 'running' });
    });
  } catch (err) {
    const message = err instanceof Error ? err.message : String(err);
    scope.postMessage({ type: 'failed', message });
    // Once running, the thread that started this one waits on the pool and
    // will not read the message above: tell the page.
    if (e.data.failures !== undefined) {
      const channel = new BroadcastChannel(e.data.failures);
      const failure: PoolFailure = { type: 'poolFailed', message };
      channel.postMessage(failure);
      channel.close();
    }
  }
};

// A pool thread of the threaded engine module (threads.ts): started by the
// simulation worker with its ThreadStart, it enters the module's pool and
// never returns, unless it fails first.
import { runThread } from './threads';
import type { ThreadReply, ThreadStart } from './threads';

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
    scope.postMessage({ type: 'failed', message: err instanceof Error ? err.message : String(err) });
  }
};

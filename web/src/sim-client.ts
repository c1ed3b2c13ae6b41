// The page's side of the worker protocol: typed send, typed handlers, and
// a check of everything that comes back; and the worker's replacement when
// a pool thread of its threaded engine fails.

import { isFromWorker } from './protocol';
import type { FromWorker, ToWorker } from './protocol';
import { isPoolFailure } from 'rill-sph';

type Handlers = { [K in FromWorker['type']]?: (m: Extract<FromWorker, { type: K }>) => void };

export class SimClient {
  private worker: Worker;
  private handlers: Handlers = {};
  /** The BroadcastChannel name for pool failures (init's `failureChannel`):
   * one per client, so that two pages of the app do not hear each other. */
  readonly failureChannel = `rill-pool-${Date.now().toString(36)}-${Math.random().toString(36).slice(2)}`;

  constructor(private readonly onBadMessage: (why: string) => void) {
    this.worker = this.start();
    // A pool thread that fails leaves the worker waiting on the pool for
    // good: it can answer nothing, not even the next init. Replace it; the
    // page hears a fatal error (Reset then starts a world in the new one).
    new BroadcastChannel(this.failureChannel).addEventListener('message', (e: MessageEvent<unknown>) => {
      if (!isPoolFailure(e.data)) return;
      this.worker.terminate();
      this.worker = this.start();
      this.dispatch({
        type: 'error',
        context: 'step',
        message: `the engine stopped: a thread of its pool failed (${e.data.message}); it was restarted`,
        fatal: true,
      });
    });
  }

  private start(): Worker {
    const worker = new Worker(new URL('./worker/sim.worker.ts', import.meta.url), { type: 'module' });
    worker.addEventListener('message', (e: MessageEvent<unknown>) => {
      const m = e.data;
      if (!isFromWorker(m)) {
        this.onBadMessage('malformed message from the simulation worker');
        return;
      }
      this.dispatch(m);
    });
    worker.addEventListener('error', (e) => {
      this.onBadMessage(`simulation worker failed: ${e.message}`);
    });
    return worker;
  }

  private dispatch(m: FromWorker): void {
    switch (m.type) {
      case 'ready':
        this.handlers.ready?.(m);
        return;
      case 'frame':
        this.handlers.frame?.(m);
        return;
      case 'stats':
        this.handlers.stats?.(m);
        return;
      case 'bodies':
        this.handlers.bodies?.(m);
        return;
      case 'error':
        this.handlers.error?.(m);
        return;
    }
  }

  on(handlers: Handlers): void {
    this.handlers = { ...this.handlers, ...handlers };
  }

  send(m: ToWorker): void {
    this.worker.postMessage(m);
  }
}

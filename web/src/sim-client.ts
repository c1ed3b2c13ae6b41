// The page's side of the worker protocol: typed send, typed handlers, and
// a check of everything that comes back.

import { isFromWorker } from './protocol';
import type { FromWorker, ToWorker } from './protocol';

type Handlers = { [K in FromWorker['type']]?: (m: Extract<FromWorker, { type: K }>) => void };

export class SimClient {
  private readonly worker: Worker;
  private handlers: Handlers = {};

  constructor(onBadMessage: (why: string) => void) {
    this.worker = new Worker(new URL('./worker/sim.worker.ts', import.meta.url), { type: 'module' });
    this.worker.addEventListener('message', (e: MessageEvent<unknown>) => {
      const m = e.data;
      if (!isFromWorker(m)) {
        onBadMessage('malformed message from the simulation worker');
        return;
      }
      this.dispatch(m);
    });
    this.worker.addEventListener('error', (e) => {
      onBadMessage(`simulation worker failed: ${e.message}`);
    });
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

// The live numbers under the canvas. Each has a data-readout name (the
// end-to-end tests read them as a person would).

export const READOUTS = {
  particles: 'Particles',
  fill: 'Fill level',
  volume: 'Liquid volume',
  inflow: 'Inflow',
  outflow: 'Outflow',
  poured: 'Added (nozzle, clicks)',
  pressure: 'Bottom pressure',
  blobs: 'Blobs',
  frame: 'Frame time',
  simTime: 'Simulated time',
  simSpeed: 'Sim speed',
  engine: 'Engine',
} as const;

export type ReadoutId = keyof typeof READOUTS;

export class Readouts {
  private readonly values = new Map<ReadoutId, HTMLElement>();

  constructor(root: HTMLElement) {
    const dl = document.createElement('dl');
    dl.className = 'readouts';
    for (const [id, label] of Object.entries(READOUTS) as [ReadoutId, string][]) {
      const dt = document.createElement('dt');
      dt.textContent = label;
      const dd = document.createElement('dd');
      dd.dataset.readout = id;
      dd.textContent = '–';
      dl.append(dt, dd);
      this.values.set(id, dd);
    }
    root.append(dl);
  }

  set(id: ReadoutId, text: string, warn = false): void {
    const e = this.values.get(id);
    if (e === undefined) return;
    if (e.textContent !== text) e.textContent = text;
    e.classList.toggle('warn', warn);
  }
}

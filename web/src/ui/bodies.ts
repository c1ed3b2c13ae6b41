// The bodies panel: how to use the tool, how many bodies there are (a
// list to pick one from), the readouts of the selected or hovered body,
// and a button that clears them all. Each value has a data-body-readout
// name (the end-to-end tests read them as a person would).

import { BOAT_WALL } from '../params';
import { MATERIAL_COLOUR, speedOf } from '../bodies';
import type { BodyView } from '../bodies';

export const BODY_READOUTS = {
  body: 'Body',
  density: 'Density',
  submerged: 'Submerged',
  buoyancy: 'Buoyant force',
  drag: 'Drag',
  speed: 'Speed',
} as const;

export type BodyReadoutId = keyof typeof BODY_READOUTS;

const MATERIAL_NAME: Readonly<Record<BodyView['material'], string>> = {
  wood: 'wood',
  ice: 'ice',
  aluminium: 'aluminium',
  custom: 'custom',
};

/** The readouts of one body, as shown (units always given). */
export function bodyReadouts(b: BodyView): Record<BodyReadoutId, string> {
  const drag = Math.hypot(b.dragX, b.dragY);
  return {
    body: `#${String(b.index + 1)} ${MATERIAL_NAME[b.material]}`,
    density: b.density === null ? '–' : `${b.density.toLocaleString('en-US', { maximumFractionDigits: 0 })} kg/m³`,
    submerged: `${(100 * b.submerged).toFixed(0)} %`,
    buoyancy: `${b.buoyancy.toFixed(2)} N/m`,
    drag: `${drag.toFixed(2)} N/m (${b.dragX.toFixed(2)}, ${b.dragY.toFixed(2)})`,
    speed: `${speedOf(b).toFixed(3)} m/s`,
  };
}

export class BodyPanel {
  private readonly count: HTMLElement;
  private readonly hint: HTMLElement;
  private readonly list: HTMLUListElement;
  private readonly values = new Map<BodyReadoutId, HTMLElement>();
  private listKey = '';

  constructor(
    root: HTMLElement,
    private readonly onSelect: (index: number) => void,
    onClear: () => void,
  ) {
    const help = document.createElement('p');
    help.className = 'hint';
    help.textContent =
      'Press on a body to grab it, drag to move it, let go to throw it. With "Click does: drop a body", a click on the canvas drops the body set in Bodies there (above the liquid).';
    this.hint = document.createElement('p');
    this.hint.className = 'hint';
    const row = document.createElement('div');
    row.className = 'row';
    this.count = document.createElement('span');
    this.count.dataset.bodyReadout = 'count';
    this.count.textContent = 'no bodies';
    const clear = document.createElement('button');
    clear.type = 'button';
    clear.id = 'clear-bodies';
    clear.textContent = 'Clear bodies';
    clear.addEventListener('click', onClear);
    row.append(this.count, clear);
    this.list = document.createElement('ul');
    this.list.className = 'body-list';
    const dl = document.createElement('dl');
    dl.className = 'readouts';
    for (const [id, label] of Object.entries(BODY_READOUTS) as [BodyReadoutId, string][]) {
      const dt = document.createElement('dt');
      dt.textContent = label;
      const dd = document.createElement('dd');
      dd.dataset.bodyReadout = id;
      dd.textContent = '–';
      dl.append(dt, dd);
      this.values.set(id, dd);
    }
    root.append(help, this.hint, row, this.list, dl);
  }

  /** The smallest body the engine takes at this resolution, m. */
  setMinimum(min: number): void {
    this.hint.textContent =
      `Smallest body: 4 particle spacings = ${(min * 1000).toFixed(0)} mm across (a plank's thickness counts; ` +
      `a boat's walls, ${String(100 * BOAT_WALL)} % of its length, so a boat of ${(min / BOAT_WALL).toFixed(2)} m or more).`;
  }

  /** Shows the bodies and the readouts of `shown` (selected or hovered). */
  update(bodies: readonly BodyView[], shown: number | null): void {
    const n = bodies.length;
    const countText = n === 0 ? 'no bodies' : `${String(n)} bod${n === 1 ? 'y' : 'ies'}`;
    if (this.count.textContent !== countText) this.count.textContent = countText;
    const key = bodies.map((b) => `${String(b.index)}${b.material}`).join() + `|${String(shown)}`;
    if (key !== this.listKey) {
      this.listKey = key;
      this.list.replaceChildren(
        ...bodies.map((b) => {
          const li = document.createElement('li');
          const button = document.createElement('button');
          button.type = 'button';
          button.dataset.body = String(b.index);
          button.classList.toggle('selected', b.index === shown);
          const swatch = document.createElement('span');
          swatch.className = 'swatch';
          swatch.style.background = MATERIAL_COLOUR[b.material];
          button.append(swatch, document.createTextNode(bodyReadouts(b).body));
          button.addEventListener('click', () => {
            this.onSelect(b.index);
          });
          li.append(button);
          return li;
        }),
      );
    }
    const b = shown === null ? undefined : bodies[shown];
    const text = b === undefined ? null : bodyReadouts(b);
    for (const [id, e] of this.values) {
      const t = text === null ? '–' : text[id];
      if (e.textContent !== t) e.textContent = t;
    }
  }
}

// The theory panel: the hydraulics behind a pour and a drain, with the
// engine's measured values beside the predictions.

import {
  columnHeight,
  CONTAINER_DEPTH,
  DRAIN_CD,
  freeFallSpeed,
  hydrostaticPressure,
  litres,
  orificeFlow,
  torricelliSpeed,
} from '../physics/theory';
import type { DrainPrediction } from '../physics/torricelli';
import { RECORDED, RECORDED_NOZZLE, SEED, seedColumn, seedVolume } from '../worked-example';
import { count, pressure } from './format';

export interface TheoryInputs {
  rho: number;
  g: number;
  /** Liquid depth above the probe, m (from the measured fill level). */
  probeDepth: number;
  /** ρgh at the probe averaged like the measured pressure, Pa. */
  predictedPressure: number;
  /** Measured fill level above the lowest point, m (null: empty). */
  height: number | null;
  /** Time-averaged SPH pressure at the probe, Pa. */
  measuredPressure: number | null;
  /** Jet: exit speed, m/s, and the drop from the nozzle to the level, m. */
  nozzleSpeed: number;
  drop: number;
  /** Largest particle speed now, m/s. */
  maxSpeed: number;
  /** The drain as the engine has it: open, and its width (world, m). */
  drainOpen: boolean;
  slot: number;
  /** Measured flows, m²/s per metre of depth. */
  inflow: number;
  outflow: number;
  /** Simulated time, s. */
  time: number;
  /** Which tank: the closed form is for an upright rectangular one. */
  container: string;
  upright: boolean;
  /** Torricelli's law for the run going, or null. */
  law: DrainPrediction | null;
  /** Inner width of the tank now (the floor's, at the size now), m. */
  tankWidth: number;
  /** Liquid inside the container, m² per metre of depth. */
  liquidVolume: number;
  /** Area of one particle, m² (dx²). */
  particleArea: number;
  /** Particles the nozzle pours in all (null: no limit), and particles
   * added so far (nozzle and bursts). */
  pourTotal: number | null;
  added: number;
  pourRate: number;
  /** Are the worked example's settings in force, and at which viscosity? */
  workedExample: boolean;
  viscosity: number;
  /** The nozzle exit below the lid, m, as the app builds it. */
  nozzleBelowLid: number;
}

const ROWS = ['column', 'hydro', 'fall', 'torricelli', 'orifice', 'drain'] as const;
type Row = (typeof ROWS)[number];

const mm = (m: number): string => `${(m * 1000).toFixed(0)} mm`;
const mm1 = (m: number): string => `${(m * 1000).toFixed(1)} mm`;
const ls = (q: number): string => `${litres(q).toFixed(3)} L/s`;
const L = (a: number): string => `${litres(a).toFixed(2)} L`;

function cell(tr: HTMLTableRowElement, text: string, tag: 'td' | 'th' = 'td'): HTMLElement {
  const c = document.createElement(tag);
  c.textContent = text;
  tr.append(c);
  return c;
}

/** The static table of the recorded worked example: the seed page's
 * figures beside what the native engine measured. */
function recordedTable(): HTMLTableElement {
  const [water, oil] = RECORDED;
  const table = document.createElement('table');
  table.className = 'theory';
  table.dataset.theory = 'worked-recorded';
  const caption = table.createCaption();
  caption.append(
    'Recorded result of ',
    Object.assign(document.createElement('code'), {
      textContent: 'cargo run --release -p rill-cli --example worked_example',
    }),
    ' (native engine, docs/worked-example.md): not live values.',
  );
  const head = table.createTHead().insertRow();
  for (const h of ['quantity', 'seed page', 'rill, μ = 0.001', 'rill, μ = 0.05']) cell(head, h, 'th');
  const body = table.createTBody();
  const rows: [string, string, (r: (typeof RECORDED)[number]) => string][] = [
    ['fill time', `${String(SEED.fillTimeS)} s`, (r) => `${r.fillTimeS.toFixed(1)} s`],
    ['splash crown', `about ${String(SEED.crownMm)} mm`, (r) => `${r.crownMm.toFixed(0)} mm`],
    ['settle after the pour', '–', (r) => `${r.settleS.toFixed(1)} s`],
    // Half up, as docs/worked-example.md rounds it (32.55 is 32.549… in
    // binary, which toFixed would round down).
    ['final column', `${String(SEED.columnMm)} mm`, (r) => `${(Math.round(r.columnMm * 10 + 1e-9) / 10).toFixed(1)} mm`],
    [`${String(SEED.volumeL)} L / (W·D)`, mm1(seedColumn(SEED.volumeL)), (r) => `${r.expectedMm.toFixed(1)} mm`],
  ];
  for (const [label, seed, rill] of rows) {
    const tr = body.insertRow();
    cell(tr, label);
    cell(tr, seed);
    cell(tr, water === undefined ? '–' : rill(water));
    cell(tr, oil === undefined ? '–' : rill(oil));
  }
  return table;
}

export class TheoryPanel {
  private readonly cells = new Map<Row, HTMLElement>();
  private readonly note: HTMLElement;
  private readonly worked: HTMLElement;
  private readonly nozzleNote: HTMLElement;

  constructor(root: HTMLElement) {
    const intro = document.createElement('p');
    intro.className = 'note';
    intro.textContent =
      `The engine simulates a 2D section: volumes and flows are per metre of depth, and litres assume a slice ` +
      `${String(CONTAINER_DEPTH)} m deep. Predictions use the measured fill level h. The drain is a slot of width w in ` +
      `the floor, with C_d = ${String(DRAIN_CD)} (sharp-edged slot).`;
    root.append(intro);
    const table = document.createElement('table');
    table.className = 'theory';
    const head = table.createTHead().insertRow();
    for (const h of ['law', 'predicted', 'measured']) {
      const th = document.createElement('th');
      th.textContent = h;
      head.append(th);
    }
    const body = table.createTBody();
    const label: Record<Row, string> = {
      column: 'Poured volume → column (rectangular tank W × D): h = V / (W·D)',
      hydro: 'Hydrostatic: p = ρ g h (at the probe)',
      fall: 'Jet impact: v = √(v₀² + 2 g Δh)',
      torricelli: 'Torricelli: v = √(2 g h)',
      orifice: 'Slot outflow: Q = C_d w √(2 g h)',
      drain: 'Draining (rectangular tank W wide): h(t) = (√h₀ − C_d (w/W) √(g/2)·t)²',
    };
    for (const r of ROWS) {
      const tr = body.insertRow();
      tr.insertCell().textContent = label[r];
      const pred = tr.insertCell();
      const meas = tr.insertCell();
      pred.dataset.theory = `${r}-predicted`;
      meas.dataset.theory = `${r}-measured`;
      this.cells.set(r, tr);
    }
    root.append(table);
    this.note = document.createElement('p');
    this.note.className = 'note';
    this.note.dataset.theory = 'drain-note';
    root.append(this.note);

    // h2: the page's h1 is the only heading above it (axe-core's heading-order).
    const h = document.createElement('h2');
    h.textContent = "The seed's worked example";
    const about = document.createElement('p');
    about.className = 'note';
    about.textContent =
      `${String(SEED.volumeL)} L of water into a ${String(SEED.width * 1000)} × ${String(SEED.depth * 1000)} × ` +
      `${String(SEED.height * 1000)} mm container (simulated as its section ${String(SEED.width * 1000)} mm wide, ` +
      `${String(SEED.height * 1000)} mm high) at ${String(SEED.rate)} particles/s (${String(SEED.flowL)} L/s), at most ` +
      `${count(SEED.maxParticles)} particles; then again at ${String(SEED.viscosities[1])} Pa·s.`;
    this.worked = document.createElement('p');
    this.worked.dataset.theory = 'worked-status';
    const seedNote = document.createElement('p');
    seedNote.className = 'note';
    seedNote.dataset.theory = 'worked-seed';
    seedNote.textContent =
      `The seed page is inconsistent: a ${String(SEED.columnMm)} mm column over ${String(SEED.width * 1000)} × ` +
      `${String(SEED.depth * 1000)} mm would hold ${seedVolume(SEED.columnMm / 1000).toFixed(1)} L, not ` +
      `${String(SEED.volumeL)} L (which make ${mm1(seedColumn(SEED.volumeL))}).`;
    this.nozzleNote = document.createElement('p');
    this.nozzleNote.className = 'note';
    root.append(h, about, this.worked, recordedTable(), seedNote, this.nozzleNote);
  }

  private put(r: Row, predicted: string, measured: string): void {
    const tr = this.cells.get(r);
    if (tr === undefined) return;
    const p = tr.querySelector<HTMLElement>(`[data-theory="${r}-predicted"]`);
    const m = tr.querySelector<HTMLElement>(`[data-theory="${r}-measured"]`);
    if (p !== null && p.textContent !== predicted) p.textContent = predicted;
    if (m !== null && m.textContent !== measured) m.textContent = measured;
  }

  update(x: TheoryInputs): void {
    const h = x.height ?? 0;
    this.column(x);
    const pHydro = x.predictedPressure;
    let measured = '–';
    if (x.measuredPressure !== null && pHydro > 0) {
      const ratio = x.measuredPressure / pHydro;
      measured = `${pressure(x.measuredPressure)} (${(100 * (ratio - 1)).toFixed(0)} %)`;
    } else if (x.measuredPressure !== null) {
      measured = pressure(x.measuredPressure);
    }
    this.put(
      'hydro',
      `${pressure(pHydro)} (now ${pressure(hydrostaticPressure(x.rho, x.g, x.probeDepth))} at ${mm(x.probeDepth)} depth)`,
      measured,
    );
    const vFall = freeFallSpeed(x.nozzleSpeed, x.g, x.drop);
    this.put('fall', `${vFall.toFixed(2)} m/s (Δh = ${mm(x.drop)})`, `max speed ${x.maxSpeed.toFixed(2)} m/s`);
    this.put('torricelli', `${torricelliSpeed(x.g, h).toFixed(2)} m/s at h = ${mm(h)}`, '–');
    const out = ls(x.outflow);
    if (x.drainOpen) {
      this.put('orifice', `${ls(orificeFlow(DRAIN_CD, x.slot, x.g, h))} at h = ${mm(h)}, w = ${mm(x.slot)}`, out);
    } else {
      this.put('orifice', `drain closed (w = ${mm(x.slot)})`, out);
    }
    const law = x.law;
    if (law !== null) {
      const left = law.emptyAt - x.time;
      this.put(
        'drain',
        `h = ${mm(law.level)}, Q = ${ls(law.outflow)}; from h₀ = ${mm(law.h0)} at t₀ = ${law.t0.toFixed(2)} s, ` +
          (left > 0 ? `empty in ${left.toFixed(1)} s` : 'empty'),
        `h = ${x.height === null ? 'empty' : mm(x.height)}, Q = ${out}`,
      );
    } else {
      this.put('drain', '–', x.height === null ? 'empty' : `h = ${mm(x.height)}`);
    }
    let note: string;
    if (x.container !== 'rect') {
      note = `The closed form is for a rectangular tank (this is the ${x.container} preset): its cross-section changes with h.`;
    } else if (!x.upright) {
      note = 'The closed form is for an upright rectangular tank: set the tilt to 0° to compare.';
    } else if (!x.drainOpen) {
      note = 'Open the drain to compare the measured level with the law, from the level at the moment it opens.';
    } else if (x.law === null) {
      note = 'The tank is empty: the law starts from the level at the moment the drain opens.';
    } else {
      note =
        'Measured outflow is what leaves the domain below the tank (over the last 0.5 s), so it lags the slot by the fall. ' +
        'The probe sits over the drain: in the moving liquid it reads below ρgh.' +
        (x.inflow > 0 ? ` The law leaves out the inflow (${ls(x.inflow)} now): turn the nozzle off to compare.` : '');
    }
    if (this.note.textContent !== note) this.note.textContent = note;
  }

  /** Volume ÷ footprint against the measured fill level, and the worked
   * example's status. */
  private column(x: TheoryInputs): void {
    const rect = x.container === 'rect' && x.upright;
    const level = x.height === null ? 'empty' : `h = ${mm1(x.height)}`;
    const target = x.pourTotal === null ? null : x.pourTotal * x.particleArea;
    if (rect && x.tankWidth > 0) {
      const now = `now ${mm1(columnHeight(x.liquidVolume, x.tankWidth))} (${L(x.liquidVolume)} inside)`;
      const footprint = `${(x.tankWidth * 1000).toFixed(0)} × ${(CONTAINER_DEPTH * 1000).toFixed(0)} mm`;
      this.put(
        'column',
        target === null
          ? `${now} over ${footprint}`
          : `${mm1(columnHeight(target, x.tankWidth))} for ${L(target)} over ${footprint}; ${now}`,
        level,
      );
    } else {
      this.put('column', 'for an upright rectangular tank', level);
    }
    let status: string;
    if (x.workedExample) {
      const run = x.viscosity === SEED.viscosities[0] ? 'first' : 'second';
      const poured = x.pourTotal === null ? '' : `; ${count(Math.min(x.added, x.pourTotal))} of ${count(x.pourTotal)} particles poured`;
      status =
        `These are its settings (μ = ${String(x.viscosity)} Pa·s: the ${run} rill column below). Expected column ` +
        `${target === null ? '–' : mm1(columnHeight(target, x.tankWidth))}, fill level ${x.height === null ? 'empty' : mm1(x.height)}` +
        `${poured}; the pour takes ${x.pourTotal === null || x.pourRate <= 0 ? '–' : `${(x.pourTotal / x.pourRate).toFixed(1)} s`} of simulated time.`;
    } else {
      status = 'Press “Worked example” (Container) to load its settings; set the viscosity to 0.05 for the second run.';
    }
    if (this.worked.textContent !== status) this.worked.textContent = status;
    const nozzle =
      `The recorded run pours from ${mm(RECORDED_NOZZLE.belowLid)} under the lid at ${RECORDED_NOZZLE.speed.toFixed(1)} m/s; ` +
      `the app's nozzle is ${mm(x.nozzleBelowLid)} under it at ${x.nozzleSpeed.toFixed(1)} m/s, so its splash crown may differ.`;
    if (this.nozzleNote.textContent !== nozzle) this.nozzleNote.textContent = nozzle;
  }
}

// The theory panel: the hydraulics behind a pour, with live measured
// values beside the predictions where the simulation can measure them.

import {
  circleArea,
  drainTime,
  freeFallSpeed,
  hydrostaticPressure,
  orificeFlow,
  ORIFICE_CD,
  ORIFICE_DIAMETER,
  torricelliSpeed,
  CONTAINER_DEPTH,
} from '../physics/theory';
import { pressure } from './format';

export interface TheoryInputs {
  rho: number;
  g: number;
  /** Liquid depth above the probe, m (from the measured fill level). */
  probeDepth: number;
  /** Liquid depth above the lowest point, m. */
  height: number;
  /** Time-averaged SPH pressure at the probe, Pa. */
  measuredPressure: number | null;
  /** Width of the liquid surface, m (for the draining law's tank area). */
  surfaceWidth: number;
  /** Jet: exit speed, m/s, and the drop from the nozzle to the level, m. */
  nozzleSpeed: number;
  drop: number;
  /** Largest particle speed now, m/s. */
  maxSpeed: number;
}

const ROWS = ['hydro', 'fall', 'torricelli', 'orifice', 'drain'] as const;
type Row = (typeof ROWS)[number];

export class TheoryPanel {
  private readonly cells = new Map<Row, HTMLElement>();

  constructor(root: HTMLElement) {
    const intro = document.createElement('p');
    intro.className = 'note';
    intro.textContent =
      `Predictions use the measured fill level h. Litres and flows assume a container ${String(CONTAINER_DEPTH)} m deep; ` +
      `the outflow laws are for a ${String(ORIFICE_DIAMETER * 1000)} mm round hole in the floor with C_d = ${String(ORIFICE_CD)} ` +
      '(sharp-edged). They cannot be measured yet: the engine has no outlets, so nothing drains.';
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
      hydro: 'Hydrostatic: p = ρ g h (at the probe)',
      fall: 'Jet impact: v = √(v₀² + 2 g Δh)',
      torricelli: 'Torricelli: v = √(2 g h)',
      orifice: 'Orifice flow: Q = C_d A √(2 g h)',
      drain: 'Draining: h(t) = (√h₀ − (C_d A/A_t)√(g/2)·t)², empty after T',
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
  }

  private put(r: Row, predicted: string, measured: string): void {
    const tr = this.cells.get(r);
    if (tr === undefined) return;
    const p = tr.querySelector<HTMLElement>(`[data-theory="${r}-predicted"]`);
    const m = tr.querySelector<HTMLElement>(`[data-theory="${r}-measured"]`);
    if (p !== null) p.textContent = predicted;
    if (m !== null) m.textContent = measured;
  }

  update(x: TheoryInputs): void {
    const hMm = `${(x.height * 1000).toFixed(0)} mm`;
    const pHydro = hydrostaticPressure(x.rho, x.g, x.probeDepth);
    let measured = '–';
    if (x.measuredPressure !== null && x.probeDepth > 0) {
      const ratio = x.measuredPressure / pHydro;
      measured = `${pressure(x.measuredPressure)} (${(100 * (ratio - 1)).toFixed(0)} %)`;
    } else if (x.measuredPressure !== null) {
      measured = pressure(x.measuredPressure);
    }
    this.put('hydro', `${pressure(pHydro)} at ${(x.probeDepth * 1000).toFixed(0)} mm depth`, measured);
    const vFall = freeFallSpeed(x.nozzleSpeed, x.g, x.drop);
    this.put('fall', `${vFall.toFixed(2)} m/s (Δh = ${(x.drop * 1000).toFixed(0)} mm)`, `max speed ${x.maxSpeed.toFixed(2)} m/s`);
    const a = circleArea(ORIFICE_DIAMETER);
    this.put('torricelli', `${torricelliSpeed(x.g, x.height).toFixed(2)} m/s at h = ${hMm}`, 'no outlet');
    const q = orificeFlow(ORIFICE_CD, a, x.g, x.height);
    this.put('orifice', `${(q * 1000).toFixed(3)} L/s`, 'no outlet');
    const tankArea = x.surfaceWidth * CONTAINER_DEPTH;
    const t = x.height > 0 && tankArea > 0 ? drainTime(tankArea, ORIFICE_CD, a, x.g, x.height) : 0;
    this.put('drain', `T = ${t.toFixed(0)} s (A_t = ${(tankArea * 1e4).toFixed(0)} cm²)`, 'no outlet');
  }
}

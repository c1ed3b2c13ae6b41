// Share and export (issue 18, item 6): the page's link (the settings are in
// its query string, `url.ts`), the readouts' time series as CSV, the canvas
// as a PNG, and a WebM recording of the canvas (MediaRecorder).

/** One row of the time series: the readouts at one stats message. */
export interface SeriesRow {
  /** Simulated time, s. */
  time: number;
  /** Fluid particles. */
  particles: number;
  /** Fill level above the container's floor, mm (null: empty). */
  levelMm: number | null;
  /** Liquid in the container, L (at the app's stated depth). */
  volumeL: number;
  /** Inflow and outflow, L/s. */
  inflowLs: number;
  outflowLs: number;
  /** Bottom probe's pressure, Pa (null: dry). */
  probePa: number | null;
  /** Fastest particle, m/s. */
  maxSpeed: number;
}

/** Rows kept: two and a half hours of the worker's readouts (one every
 * 250 ms of wall time, `STATS_MS`); older rows are dropped first. */
export const MAX_ROWS = 36_000;

const COLUMNS: [keyof SeriesRow, string][] = [
  ['time', 'time_s'],
  ['particles', 'particles'],
  ['levelMm', 'fill_level_mm'],
  ['volumeL', 'volume_l'],
  ['inflowLs', 'inflow_l_per_s'],
  ['outflowLs', 'outflow_l_per_s'],
  ['probePa', 'probe_pressure_pa'],
  ['maxSpeed', 'max_speed_m_per_s'],
];

/** The readouts over simulated time since the last reset, for the CSV. */
export class SeriesLog {
  private rows: SeriesRow[] = [];

  /** Adds a row; a time that goes back (a reset) starts a new series, the
   * same time again is ignored. */
  add(r: SeriesRow): void {
    const last = this.rows.at(-1);
    if (last !== undefined && r.time <= last.time) {
      if (r.time < last.time) this.rows = [];
      else return;
    }
    this.rows.push(r);
    if (this.rows.length > MAX_ROWS) this.rows.splice(0, this.rows.length - MAX_ROWS);
  }

  clear(): void {
    this.rows = [];
  }

  get length(): number {
    return this.rows.length;
  }

  /** CSV with a header of column names with their units; empty cells
   * where a reading is missing (an empty tank's level, a dry probe). */
  toCsv(): string {
    const cell = (v: number | null): string => (v === null || !Number.isFinite(v) ? '' : String(v));
    const lines = [COLUMNS.map(([, name]) => name).join(',')];
    for (const r of this.rows) lines.push(COLUMNS.map(([k]) => cell(r[k])).join(','));
    return lines.join('\n') + '\n';
  }
}

/** Offers `blob` as a download named `name`. */
export function download(name: string, blob: Blob): void {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.style.display = 'none';
  document.body.append(a);
  a.click();
  a.remove();
  // The download has its own reference by now; a later revoke keeps
  // slow browsers from losing it.
  setTimeout(() => {
    URL.revokeObjectURL(url);
  }, 10_000);
}

/** Copies `text` to the clipboard; false where the page may not (no
 * permission, or an insecure context). */
export async function copyText(text: string): Promise<boolean> {
  try {
    await navigator.clipboard.writeText(text);
    return true;
  } catch {
    return false;
  }
}

/** A file name stamp: the simulated time, e.g. `t12.3s`. */
export function stamp(time: number): string {
  return `t${time.toFixed(1)}s`;
}

/** The liquid canvas and the overlay drawn into one 2D canvas, at their
 * pixel size. Must run in the same task as the WebGL draw (the drawing
 * buffer is not kept after the frame is shown). */
export function composite(gl: HTMLCanvasElement, overlay: HTMLCanvasElement, into: HTMLCanvasElement): void {
  into.width = gl.width;
  into.height = gl.height;
  const ctx = into.getContext('2d');
  if (ctx === null) return;
  ctx.fillStyle = '#0e1116'; // the page's background (the WebGL canvas is opaque)
  ctx.fillRect(0, 0, into.width, into.height);
  ctx.drawImage(gl, 0, 0);
  ctx.drawImage(overlay, 0, 0, into.width, into.height);
}

/** Picks a WebM codec the browser records. */
function webmType(): string | null {
  if (typeof MediaRecorder === 'undefined') return null;
  for (const t of ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm']) {
    if (MediaRecorder.isTypeSupported(t)) return t;
  }
  return null;
}

/** A recording of a canvas as WebM, 30 frames per second. */
export class CanvasRecorder {
  private recorder: MediaRecorder | null = null;
  private chunks: Blob[] = [];

  /** Can this browser record? */
  static supported(): boolean {
    return webmType() !== null && typeof HTMLCanvasElement.prototype.captureStream === 'function';
  }

  get recording(): boolean {
    return this.recorder !== null;
  }

  start(canvas: HTMLCanvasElement): void {
    const type = webmType();
    if (type === null || this.recorder !== null) return;
    this.chunks = [];
    const r = new MediaRecorder(canvas.captureStream(30), { mimeType: type });
    r.ondataavailable = (e) => {
      if (e.data.size > 0) this.chunks.push(e.data);
    };
    r.start(250);
    this.recorder = r;
  }

  /** Stops, and gives the recording. */
  stop(): Promise<Blob> {
    const r = this.recorder;
    this.recorder = null;
    if (r === null) return Promise.resolve(new Blob([], { type: 'video/webm' }));
    return new Promise((resolve) => {
      r.onstop = () => {
        resolve(new Blob(this.chunks, { type: 'video/webm' }));
        this.chunks = [];
      };
      r.stop();
      for (const t of r.stream.getTracks()) t.stop();
    });
  }
}

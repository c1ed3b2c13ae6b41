// The control panel, built from the parameter description: a slider and a
// number box for each number (values and units always shown), a select for
// each choice, a checkbox for each toggle. What a person types is checked
// with the same rules as URL values; a refused value shows its reason under
// the control and changes nothing.

import {
  applies,
  formatNumber,
  fromSlider,
  PARAM_IDS,
  PARAMS,
  SLIDER_STEPS,
  toSlider,
  valueText,
  withText,
} from '../params';
import type { AnySpec, NumberSpec, ParamId, Params } from '../params';

export type OnChange = (next: Params, id: ParamId) => void;

/** A button that sets several parameters at once (e.g. the worked
 * example), shown at the end of a group. */
export interface Preset {
  /** The button's id (without the `preset-` prefix). */
  id: string;
  group: string;
  label: string;
  help: string;
  apply: (p: Params) => Params;
}

export type OnPreset = (next: Params) => void;

/** A line under a control that follows the settings, e.g. the particle
 * rate a pour rate in litres per second takes at the resolution set. */
export type Notes = Partial<Record<ParamId, (p: Params) => string>>;

interface Widgets {
  root: HTMLElement;
  error: HTMLElement;
  note?: HTMLElement;
  slider?: HTMLInputElement;
  box?: HTMLInputElement;
  select?: HTMLSelectElement;
  check?: HTMLInputElement;
}

function el<K extends keyof HTMLElementTagNameMap>(
  tag: K,
  attrs: Record<string, string> = {},
  text = '',
): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== '') e.textContent = text;
  return e;
}

function rangeText(spec: NumberSpec): string {
  const unit = spec.unit === '' ? '' : ` ${spec.unit}`;
  const scale = spec.scale === 'log' ? ', log scale' : '';
  return `${formatNumber(spec, spec.min)}–${formatNumber(spec, spec.max)}${unit}${scale}`;
}

/** Groups of the panel, in order. */
const GROUPS: readonly { title: string; ids: readonly ParamId[] }[] = [
  { title: 'Container', ids: ['container', 'width', 'height', 'rampLength', 'rampAngle', 'tilt', 'size', 'fill'] },
  { title: 'Drain', ids: ['drain', 'drainWidth'] },
  { title: 'Liquid', ids: ['gravity', 'zeroG', 'viscosity', 'pour', 'pourFlow', 'pourVolume'] },
  { title: 'Wind', ids: ['windSpeed', 'windDirection', 'windDrag'] },
  { title: 'Simulation', ids: ['maxParticles', 'solver', 'threads'] },
  { title: 'Display', ids: ['view', 'colour'] },
  { title: 'Clicks and bodies', ids: ['tool', 'blast', 'bodyShape', 'bodySize', 'bodyMaterial', 'bodyDensity'] },
];

export class Controls {
  private params: Params;
  private readonly widgets = new Map<ParamId, Widgets>();

  constructor(
    root: HTMLElement,
    initial: Params,
    private readonly onChange: OnChange,
    presets: readonly Preset[] = [],
    onPreset: OnPreset = () => undefined,
    private readonly notes: Notes = {},
  ) {
    this.params = initial;
    const covered = new Set(GROUPS.flatMap((g) => g.ids));
    const missing = PARAM_IDS.filter((id) => !covered.has(id));
    if (missing.length > 0) throw new Error(`controls: no group for ${missing.join(', ')}`);
    for (const g of GROUPS) {
      const fs = el('fieldset', { class: 'group' });
      fs.append(el('legend', {}, g.title));
      for (const id of g.ids) fs.append(this.build(PARAMS[id]));
      for (const pr of presets.filter((x) => x.group === g.title)) {
        const b = el('button', { type: 'button', id: `preset-${pr.id}`, class: 'preset', title: pr.help }, pr.label);
        b.addEventListener('click', () => {
          const next = pr.apply(this.params);
          for (const id of PARAM_IDS) this.showError(id, null);
          this.set(next);
          onPreset(next);
        });
        fs.append(b);
      }
      root.append(fs);
    }
    this.set(initial);
  }

  private build(spec: AnySpec): HTMLElement {
    const id = spec.id;
    const root = el('div', { class: `control control-${spec.kind}`, 'data-param': id, title: spec.help });
    const error = el('div', { class: 'error', id: `p-${id}-error`, role: 'alert' });
    error.hidden = true;
    const w: Widgets = { root, error };
    switch (spec.kind) {
      case 'number': {
        root.append(el('label', { for: `p-${id}` }, spec.label));
        const row = el('div', { class: 'row' });
        const slider = el('input', {
          type: 'range',
          min: '0',
          max: String(SLIDER_STEPS),
          step: '1',
          'aria-label': `${spec.label} slider`,
          id: `p-${id}-slider`,
        });
        const box = el('input', {
          type: 'text',
          inputmode: 'decimal',
          id: `p-${id}`,
          class: 'num',
          autocomplete: 'off',
          spellcheck: 'false',
          'aria-describedby': `p-${id}-error p-${id}-range${this.notes[id] === undefined ? '' : ` p-${id}-note`}`,
        });
        row.append(slider, box, el('span', { class: 'unit' }, spec.unit));
        root.append(row, el('div', { class: 'range', id: `p-${id}-range` }, rangeText(spec)));
        if (spec.presets !== undefined) {
          const presets = el('div', { class: 'presets' });
          for (const pr of spec.presets) {
            const b = el('button', { type: 'button', 'data-value': String(pr.value) }, `${pr.label} ${String(pr.value)}`);
            b.addEventListener('click', () => {
              this.commit(id, String(pr.value));
            });
            presets.append(b);
          }
          root.append(presets);
        }
        // Live parameters follow the slider as it moves; ones that rebuild
        // the world wait for the release, so dragging does not rebuild it
        // dozens of times.
        slider.addEventListener('input', () => {
          const v = fromSlider(spec, Number(slider.value));
          box.value = formatNumber(spec, v);
          if (spec.effect !== 'rebuild') this.commit(id, box.value);
        });
        slider.addEventListener('change', () => {
          this.commit(id, formatNumber(spec, fromSlider(spec, Number(slider.value))));
        });
        box.addEventListener('change', () => {
          this.commit(id, box.value);
        });
        box.addEventListener('keydown', (e) => {
          if (e.key === 'Enter') this.commit(id, box.value);
          if (e.key === 'Escape') this.set(this.params);
        });
        w.slider = slider;
        w.box = box;
        break;
      }
      case 'choice': {
        root.append(el('label', { for: `p-${id}` }, spec.label));
        const select = el('select', { id: `p-${id}` });
        for (const o of spec.options) select.append(el('option', { value: o.value }, o.label));
        select.addEventListener('change', () => {
          this.commit(id, select.value);
        });
        root.append(select);
        w.select = select;
        break;
      }
      case 'toggle': {
        const label = el('label', { class: 'toggle' });
        const check = el('input', { type: 'checkbox', id: `p-${id}` });
        label.append(check, document.createTextNode(` ${spec.label}`));
        check.addEventListener('change', () => {
          this.commit(id, check.checked ? '1' : '0');
        });
        root.append(label);
        w.check = check;
        break;
      }
    }
    if (this.notes[id] !== undefined) {
      w.note = el('div', { class: 'note', id: `p-${id}-note`, 'aria-live': 'polite' });
      root.append(w.note);
    }
    root.append(error);
    this.widgets.set(id, w);
    return root;
  }

  /** Validates and applies one value; a refusal shows why and restores
   * the control to the value in force. */
  private commit(id: ParamId, text: string): void {
    const r = withText(this.params, id, text);
    if (!r.ok) {
      this.showError(id, r.message);
      this.reflect(id, this.params);
      return;
    }
    this.showError(id, null);
    if (r.value[id] === this.params[id]) {
      this.reflect(id, r.value);
      return;
    }
    this.params = r.value;
    this.reflect(id, r.value);
    this.showNotes(r.value);
    this.onChange(r.value, id);
  }

  /** Shows (or clears, with null) the message under a control. */
  showError(id: ParamId, message: string | null): void {
    const w = this.widgets.get(id);
    if (w === undefined) return;
    w.error.textContent = message ?? '';
    w.error.hidden = message === null;
    w.root.classList.toggle('invalid', message !== null);
  }

  private reflect(id: ParamId, p: Params): void {
    const w = this.widgets.get(id);
    if (w === undefined) return;
    const spec: AnySpec = PARAMS[id];
    const v = p[id];
    if (spec.kind === 'number' && typeof v === 'number') {
      if (w.slider !== undefined) w.slider.value = String(toSlider(spec, v));
      if (w.box !== undefined) w.box.value = formatNumber(spec, v);
    } else if (w.select !== undefined) {
      w.select.value = valueText(p, id);
    } else if (w.check !== undefined) {
      w.check.checked = v === true;
    }
    if (id === 'gravity' || id === 'zeroG') this.widgets.get('gravity')?.root.classList.toggle('disabled', p.zeroG);
    if (id === 'pourFlow' || id === 'pour') this.widgets.get('pourFlow')?.root.classList.toggle('disabled', !p.pour);
  }

  private showNotes(p: Params): void {
    for (const [id, note] of Object.entries(this.notes) as [ParamId, (p: Params) => string][]) {
      const e = this.widgets.get(id)?.note;
      if (e !== undefined) e.textContent = note(p);
    }
  }

  /** Shows `p` in every control (after a refusal upstream, or the URL). */
  set(p: Params): void {
    this.params = p;
    for (const id of PARAM_IDS) this.reflect(id, p);
    this.showNotes(p);
    this.widgets.get('gravity')?.root.classList.toggle('disabled', p.zeroG);
    this.widgets.get('pourFlow')?.root.classList.toggle('disabled', !p.pour);
    // Settings of one preset only (the ramp's) are hidden for the others.
    for (const id of PARAM_IDS) {
      const w = this.widgets.get(id);
      if (w !== undefined) w.root.hidden = !applies(p, id);
    }
  }
}

// Settings in the URL query string, so a view can be shared: only values
// that differ from the defaults are written, every known key is read, and a
// bad or unknown key is reported (and ignored) rather than guessed at: in a
// few messages however long the query, never echoing a long value.

import { DECIMAL, defaults, formatNumber, PARAM_IDS, PARAMS, valueText, withText } from './params';
import type { ParamId, Params } from './params';
import { litres } from './physics/theory';
import { spacingOf } from './scene';

/** Links made before the pour rate was a volume flow carry `pourRate` in
 * particles/s; it is read as the flow it was at the link's resolution. */
const LEGACY_POUR_RATE = 'pourRate';

export interface FromQuery {
  params: Params;
  /** One message per refused key, for the page to show. */
  errors: string[];
}

function isParamId(key: string): key is ParamId {
  return (PARAM_IDS as readonly string[]).includes(key);
}

export function toQuery(p: Params): string {
  const d = defaults();
  const q = new URLSearchParams();
  for (const id of PARAM_IDS) {
    if (p[id] !== d[id]) q.set(id, valueText(p, id));
  }
  const s = q.toString();
  return s === '' ? '' : `?${s}`;
}

/** Longest value read from the URL, characters: every valid value is far shorter. */
export const MAX_VALUE_LENGTH = 64;

/** Most messages the URL gives the page; the rest are counted in the last. */
export const MAX_URL_MESSAGES = 5;

/** Unknown keys named in their message; the rest are counted. */
const NAMED_UNKNOWN = 3;

/** A key as the page may show it: at most 24 characters. */
function shown(key: string): string {
  return key.length > 24 ? `${key.slice(0, 24)}…` : key;
}

export function fromQuery(search: string): FromQuery {
  let params = defaults();
  const errors: string[] = [];
  const unknown: string[] = [];
  let unknownCount = 0;
  let legacyRate: string | null = null;
  let flowGiven = false;
  for (const [key, value] of new URLSearchParams(search)) {
    const id = key === LEGACY_POUR_RATE ? 'pourFlow' : key;
    if (key === 'pourFlow') flowGiven = true;
    if (!isParamId(id)) {
      unknownCount += 1;
      if (unknown.length < NAMED_UNKNOWN) unknown.push(`"${shown(key)}"`);
      continue;
    }
    // Refused unseen: a long value is never echoed onto the page.
    if (value.length > MAX_VALUE_LENGTH) {
      errors.push(
        `URL: the value of ${key} is ${String(value.length)} characters long (at most ${String(MAX_VALUE_LENGTH)}); using ${valueText(params, id)}`,
      );
      continue;
    }
    if (key === LEGACY_POUR_RATE) {
      legacyRate = value; // read once the resolution is known
      continue;
    }
    const r = withText(params, id, value);
    if (r.ok) {
      params = r.value;
    } else {
      errors.push(`URL: ${r.message}; using ${valueText(params, id)}`);
    }
  }
  if (legacyRate !== null && !flowGiven) {
    const rate = Number(legacyRate);
    if (!DECIMAL.test(legacyRate) || !Number.isFinite(rate) || rate <= 0) {
      errors.push(`URL: pourRate "${legacyRate}" is not a particle rate (particles/s); using pourFlow ${valueText(params, 'pourFlow')}`);
    } else {
      // Particles/s times one particle's volume (dx² of section) at this
      // resolution, L.
      const dx = spacingOf(params);
      const flow = litres(rate * dx * dx);
      const r = withText(params, 'pourFlow', formatNumber(PARAMS.pourFlow, flow));
      if (r.ok) params = r.value;
      else {
        errors.push(
          `URL: pourRate ${legacyRate} particles/s (${flow.toPrecision(3)} L/s at this resolution): ${r.message}; using ${valueText(params, 'pourFlow')}`,
        );
      }
    }
  }
  if (unknownCount > 0) {
    const more = unknownCount > unknown.length ? `, and ${String(unknownCount - unknown.length)} more` : '';
    const what = unknownCount === 1 ? 'unknown setting' : `${String(unknownCount)} unknown settings`;
    errors.push(`URL: ${what} ${unknown.join(', ')}${more} ignored`);
  }
  if (errors.length > MAX_URL_MESSAGES) {
    const rest = errors.length - (MAX_URL_MESSAGES - 1);
    errors.splice(MAX_URL_MESSAGES - 1, rest, `URL: ${String(rest)} more settings refused`);
  }
  return { params, errors };
}

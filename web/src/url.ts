// Settings in the URL query string, so a view can be shared: only values
// that differ from the defaults are written, every known key is read, and a
// bad or unknown key is reported (and ignored) rather than guessed at: in a
// few messages however long the query, never echoing a long value.

import { defaults, PARAM_IDS, valueText, withText } from './params';
import type { ParamId, Params } from './params';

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
  for (const [key, value] of new URLSearchParams(search)) {
    if (!isParamId(key)) {
      unknownCount += 1;
      if (unknown.length < NAMED_UNKNOWN) unknown.push(`"${shown(key)}"`);
      continue;
    }
    // Refused unseen: a long value is never echoed onto the page.
    if (value.length > MAX_VALUE_LENGTH) {
      errors.push(
        `URL: the value of ${key} is ${String(value.length)} characters long (at most ${String(MAX_VALUE_LENGTH)}); using ${valueText(params, key)}`,
      );
      continue;
    }
    const r = withText(params, key, value);
    if (r.ok) {
      params = r.value;
    } else {
      errors.push(`URL: ${r.message}; using ${valueText(params, key)}`);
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

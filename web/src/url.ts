// Settings in the URL query string, so a view can be shared: only values
// that differ from the defaults are written, every known key is read, and a
// bad or unknown key is reported (and ignored) rather than guessed at.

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

export function fromQuery(search: string): FromQuery {
  let params = defaults();
  const errors: string[] = [];
  for (const [key, value] of new URLSearchParams(search)) {
    if (!isParamId(key)) {
      errors.push(`URL: unknown setting "${key}" ignored`);
      continue;
    }
    const r = withText(params, key, value);
    if (r.ok) {
      params = r.value;
    } else {
      errors.push(`URL: ${r.message}; using ${valueText(params, key)}`);
    }
  }
  return { params, errors };
}

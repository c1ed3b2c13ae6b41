// Refusals in plain words (issue 18, item 5): the engine names the field
// and what is wrong with it (`bodies[2].position: the body is not wholly
// inside a closed container`), which is exact but not what a person at the
// canvas needs. These say what to do; the engine's text stays beside them
// as the details.

/** A refusal for a person: what happened and what to do, and the engine's
 * own words. */
export interface Refusal {
  text: string;
  details: string;
}

const RULES: [RegExp, (m: RegExpExecArray) => string][] = [
  [/the body would cover (\d+) particles? of liquid/, (m) => `it would land inside the liquid (on ${m[1] ?? 'some'} particles of it): click above the liquid to drop it`],
  [/the body is not wholly inside a closed container/, () => 'it would stick out of the container: click inside it, further from the walls'],
  [/the body overlaps bodies\[\d+\]/, () => 'it would land on another body: click in a clear spot'],
  [/shape\.(box\.width|box\.height|ball\.radius): ([\d.e+-]+) m is out of range \[([\d.e+-]+), ([\d.e+-]+)\] m/,
    (m) => `it is too small for this resolution: make it at least ${Number(m[3]).toFixed(3)} m (four particle spacings), or raise max particles`],
];

/** `message` (the engine's, for a body the person tried to drop) in plain
 * words; the engine's text as the details. */
export function bodyRefusal(message: string): Refusal {
  for (const [re, say] of RULES) {
    const m = re.exec(message);
    if (m !== null) return { text: `Body not dropped: ${say(m)}.`, details: message };
  }
  return { text: 'Body not dropped: the engine refused it (details below).', details: message };
}

const ACTION_RULES: [RegExp, (m: RegExpExecArray) => string][] = [
  [/\.scale: the [\d.]+ m² of liquid inside would not fit/,
    () => 'Size not changed: the liquid in the tank would not fit in a container that small. Open the drain to let some out first, or choose a larger size'],
  [/^max_particles: \d+ is out of range .*\(there are (\d+) particles\)/,
    (m) => `Size not changed: a container that small holds fewer particles than the ${m[1] ?? ''} in it now. Open the drain to let some out first, or choose a larger size`],
  [/^explosion\.impulse: .* up to ([\d.]+) m\/s, more than (\d+) m\/s/,
    (m) => `No explosion: it would throw the liquid here at ${m[1] ?? '?'} m/s, faster than the engine allows (${m[2] ?? '50'} m/s). Lower the explosion impulse, or click where there is more liquid`],
  [/tilt_deg: bodies\[\d+\] follows a prescribed motion/,
    () => 'Tilt not changed: a body that moves on its own schedule is inside the container, and its walls would run into it'],
];

/** A refused setting or canvas action (`message`, the engine's) in plain
 * words, or null where no rule knows it (the caller shows the engine's
 * text as it is). */
export function actionRefusal(message: string): Refusal | null {
  for (const [re, say] of ACTION_RULES) {
    const m = re.exec(message);
    if (m !== null) return { text: `${say(m)}.`, details: message };
  }
  return null;
}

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

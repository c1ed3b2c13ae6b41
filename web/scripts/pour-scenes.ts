// The pour scenes kept in scenes/ for the native runner and the wasm-vs-
// native benchmark: what the app builds for each container preset with the
// default settings (test/unit/scene.test.ts checks they stay in step).

import { defaults } from '../src/params';
import type { ContainerKind, Params } from '../src/params';
import { sceneJson } from '../src/scene';

export const POUR_SCENES: readonly { file: string; container: ContainerKind }[] = [
  { file: 'pour-rect.json', container: 'rect' },
  { file: 'pour-cylinder.json', container: 'cylinder' },
  { file: 'pour-cone.json', container: 'cone' },
  { file: 'pour-ramp.json', container: 'ramp' },
];

export function pourParams(container: ContainerKind): Params {
  // Half full at the start, so a run has liquid to measure at once.
  return { ...defaults(), container, fill: 40 };
}

/** Pretty JSON with each [x, y] pair on one line, like the other scenes. */
export function pourSceneText(container: ContainerKind): string {
  const text = JSON.stringify(sceneJson(pourParams(container)), null, 2);
  const num = String.raw`-?\d+(?:\.\d+)?(?:e[+-]?\d+)?`;
  const pair = new RegExp(String.raw`\[\s*(${num}),\s*(${num})\s*\]`, 'g');
  return `${text.replace(pair, '[$1, $2]')}\n`;
}

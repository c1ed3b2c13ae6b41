// The app's parameters against the one table of scene fields
// (crates/rill/src/def/fields.rs), through what it generates: the ranges
// in src/scene-fields.gen.ts and the JSON Schema scene.schema.json.
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { Ajv2020 } from 'ajv/dist/2020.js';
import { describe, expect, it } from 'vitest';
import { defaults, PARAMS } from '../../src/params';
import type { AnySpec, ContainerKind } from '../../src/params';
import type { Scene } from 'rill-sph';
import { SCENE_FIELDS } from '../../src/scene-fields.gen';
import { sceneJson } from '../../src/scene';
import { OUT, sceneTypes } from '../../scripts/scene-types';

const ROOT = join(import.meta.dirname, '../../..');
const schema = JSON.parse(readFileSync(join(ROOT, 'scene.schema.json'), 'utf8')) as object;
// `format: float` and the like are schemars' annotations of Rust types,
// not JSON Schema formats to check.
const ajv = new Ajv2020({ strict: false, validateFormats: false, allErrors: true });
const validate = ajv.compile(schema);

function errors(scene: unknown): string {
  return validate(scene) ? '' : ajv.errorsText(validate.errors);
}

const numeric = Object.values(PARAMS).filter((s): s is Extract<AnySpec, { kind: 'number' }> => s.kind === 'number');

describe('the app parameters and the scene fields', () => {
  it('keep each range and default within the scene field it is written to', () => {
    const mapped = numeric.filter((s) => s.scene !== undefined);
    expect(mapped.length).toBeGreaterThanOrEqual(8);
    for (const s of mapped) {
      if (s.scene === undefined) continue;
      const f = SCENE_FIELDS[s.scene];
      if (f.unit !== '') expect(s.unit, s.id).toBe(f.unit);
      for (const [what, v] of [
        ['min', s.min],
        ['max', s.max],
        ['default', s.default],
      ] as const) {
        // A pair's range is each component's; the app writes its value as
        // one component's magnitude.
        const ok = (f.exclusiveMin ? v > f.min : v >= f.min) && v <= f.max;
        expect(ok, `${s.id}.${what} = ${String(v)} against ${s.scene} [${String(f.min)}, ${String(f.max)}]`).toBe(
          true,
        );
      }
    }
  });

  it("make scenes of the package's scene type", () => {
    // A compile-time check as much as a run-time one: the app's scene JSON
    // is assignable to the type generated from the schema.
    const typed: Scene = sceneJson(defaults());
    expect(typed.containers?.length).toBe(1);
  });

  it('make scenes the schema accepts, at the ends of every range', () => {
    const kinds: ContainerKind[] = ['rect', 'cylinder', 'cone', 'ramp'];
    let checked = 0;
    for (const container of kinds) {
      const base = { ...defaults(), container };
      expect(errors(sceneJson(base)), container).toBe('');
      for (const s of numeric) {
        for (const v of [s.min, s.max]) {
          const p = { ...base, [s.id]: v };
          expect(errors(sceneJson(p)), `${container}, ${s.id} = ${String(v)}`).toBe('');
          checked++;
        }
      }
    }
    expect(checked).toBeGreaterThan(100);
  });
});

describe('scene.schema.json', () => {
  it('accepts every scene file of the repository', () => {
    const dir = join(ROOT, 'scenes');
    const files = readdirSync(dir).filter((f) => f.endsWith('.json'));
    expect(files.length).toBeGreaterThan(10);
    for (const f of files) {
      expect(errors(JSON.parse(readFileSync(join(dir, f), 'utf8'))), f).toBe('');
    }
  });

  it('refuses what the engine refuses: a field out of range, an unknown field, a misspelt method', () => {
    const good = sceneJson(defaults());
    const bad: [string, unknown][] = [
      ['fluid.spacing 2 m', { ...good, fluid: { ...good.fluid, spacing: 2 } }],
      ['gravity 200 m/s²', { ...good, gravity: [0, -200] }],
      ['solver.iterations 0', { ...good, solver: { ...good.solver, iterations: 0 } }],
      ['unknown field', { ...good, colour: 'blue' }],
      ['solver.method "sph"', { ...good, solver: { ...good.solver, method: 'sph' } }],
      ['events[].explosion.radius 0', { ...good, events: [{ time: 0, explosion: { position: [0, 0], impulse: 1, radius: 0 } }] }],
    ];
    for (const [what, scene] of bad) expect(errors(scene), what).not.toBe('');
  });
});

describe('the scene types of the npm package', () => {
  it('are what scene.schema.json gives (npm run scene-types writes them)', async () => {
    expect(readFileSync(OUT, 'utf8')).toBe(await sceneTypes());
  });
});

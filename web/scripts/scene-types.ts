// Writes packages/rill/src/scene.gen.ts, the TypeScript types of scene
// files, from scene.schema.json (itself generated from the table of scene
// fields, crates/rill/src/def/fields.rs). `--check` fails instead where the
// file differs (test/unit/scene-fields.test.ts runs the same comparison).
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { compile } from 'json-schema-to-typescript';
import type { JSONSchema } from 'json-schema-to-typescript';

export const ROOT = join(import.meta.dirname, '../..');
export const OUT = join(ROOT, 'packages/rill/src/scene.gen.ts');

export async function sceneTypes(): Promise<string> {
  const schema = JSON.parse(readFileSync(join(ROOT, 'scene.schema.json'), 'utf8')) as JSONSchema;
  return compile(schema, 'Scene', {
    bannerComment:
      '// Generated from scene.schema.json by web/scripts/scene-types.ts (npm run scene-types); do not edit.\n' +
      '// The types of a rill scene file: its fields, units, ranges and defaults are those of\n' +
      '// crates/rill/src/def/fields.rs.',
    additionalProperties: false,
    format: true,
    unreachableDefinitions: false,
    style: { singleQuote: true },
  });
}

if (process.argv[1] === import.meta.filename) {
  const text = await sceneTypes();
  if (process.argv.includes('--check')) {
    if (readFileSync(OUT, 'utf8') !== text) {
      console.error(`${OUT} differs from scene.schema.json: run npm run scene-types`);
      process.exit(1);
    }
  } else {
    writeFileSync(OUT, text);
    console.log(`wrote ${OUT}`);
  }
}

// Writes scenes/pour-*.json (npm run scenes).

import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { POUR_SCENES, pourSceneText } from './pour-scenes';
import { WEB_ROOT } from './lib/server';

for (const s of POUR_SCENES) {
  const path = join(WEB_ROOT, '..', 'scenes', s.file);
  writeFileSync(path, pourSceneText(s.container));
  console.log(`wrote ${path}`);
}

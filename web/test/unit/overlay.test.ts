import { describe, expect, it } from 'vitest';
import { domainLabelAt } from '../../src/renderer/overlay';
import { layout, SUPPORT_RATIO } from '../../src/scene';
import { defaults } from '../../src/params';
import { fitView, worldToCss } from '../../src/renderer/view';

describe("the domain edge's label (issue 18)", () => {
  it('goes above the domain where there is room, else below, inside only as a last resort', () => {
    expect(domainLabelAt(40, 300, 400)).toEqual({ y: 37, baseline: 'bottom' });
    expect(domainLabelAt(5, 300, 400)).toEqual({ y: 303, baseline: 'top' });
    expect(domainLabelAt(5, 395, 400)).toEqual({ y: 8, baseline: 'top' });
  });

  it('never sits on the lid, at any max particles', () => {
    for (const maxParticles of [1000, 10000, 50000]) {
      const l = layout({ ...defaults(), maxParticles });
      const view = fitView(l.viewBounds, 960, 320);
      // The domain reaches two kernel supports over the lid.
      const margin = 2 * SUPPORT_RATIO * l.spacing;
      const lid = worldToCss(view, [0, l.bounds.maxY])[1];
      const top = worldToCss(view, [0, l.bounds.maxY + margin])[1];
      const bottom = worldToCss(view, [0, l.bounds.minY - margin])[1];
      const at = domainLabelAt(top, bottom, view.height);
      // The label's 11 px of text span [y − 11, y] above, [y, y + 11] below.
      const [y0, y1] = at.baseline === 'bottom' ? [at.y - 11, at.y] : [at.y, at.y + 11];
      expect(y1 < lid - 1 || y0 > lid + 1, `${String(maxParticles)}: label ${String(y0)}–${String(y1)} px, lid at ${String(lid)} px`).toBe(true);
    }
  });
});

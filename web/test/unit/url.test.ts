import { describe, expect, it } from 'vitest';
import { defaults } from '../../src/params';
import type { Params } from '../../src/params';
import { fromQuery, toQuery } from '../../src/url';

describe('URL query string', () => {
  it('is empty for the defaults', () => {
    expect(toQuery(defaults())).toBe('');
    expect(fromQuery('')).toEqual({ params: defaults(), errors: [] });
  });

  it('round-trips every kind of parameter', () => {
    const p: Params = {
      ...defaults(),
      container: 'ramp',
      width: 0.55,
      rampLength: 0.3,
      rampAngle: 25,
      tilt: -12,
      size: 1.25,
      drain: true,
      drainWidth: 0.062,
      pour: false,
      gravity: 3.71,
      zeroG: true,
      viscosity: 0.03,
      pourRate: 250,
      maxParticles: 12000,
      view: 'particles',
      colour: 'speed',
    };
    const q = toQuery(p);
    expect(q).toContain('container=ramp');
    expect(q).toContain('zeroG=1');
    expect(q).toContain('drain=1');
    expect(q).toContain('size=1.25');
    expect(q).not.toContain('height='); // defaults are left out
    expect(fromQuery(q)).toEqual({ params: p, errors: [] });
  });

  it('reports bad and unknown keys and keeps the defaults for them', () => {
    const r = fromQuery('?gravity=abc&pourRate=9999&colour=speed&bogus=1');
    expect(r.params).toEqual({ ...defaults(), colour: 'speed' });
    expect(r.errors).toHaveLength(3);
    expect(r.errors[0]).toContain('Gravity: "abc" is not a number');
    expect(r.errors[1]).toContain('Pour rate: 9999 particles/s is out of range');
    expect(r.errors[2]).toContain('unknown setting "bogus"');
  });
});

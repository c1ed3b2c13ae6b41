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
      pourFlow: 2.5,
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
    const r = fromQuery('?gravity=abc&pourFlow=99&colour=speed&bogus=1');
    expect(r.params).toEqual({ ...defaults(), colour: 'speed' });
    expect(r.errors).toHaveLength(3);
    expect(r.errors[0]).toContain('Gravity: "abc" is not a number');
    expect(r.errors[1]).toContain('Pour rate: 99 L/s is out of range');
    expect(r.errors[2]).toContain('unknown setting "bogus"');
  });

  it("reads an old link's pour rate in particles/s as the litres per second it poured", () => {
    // The seed's 150 particles/s at 25,000 particles: 0.96 mL each.
    expect(fromQuery('?pourRate=150&maxParticles=25000')).toEqual({
      params: { ...defaults(), maxParticles: 25000, pourFlow: 0.144 },
      errors: [],
    });
    // The key may come before the resolution it is read at.
    expect(fromQuery('?maxParticles=1000&pourRate=100').params.pourFlow).toBe(2.4);
    // The new key wins over the old one.
    expect(fromQuery('?pourRate=100&pourFlow=0.5').params.pourFlow).toBe(0.5);
    // 9,999 particles/s at 1,000 particles would be 240 L/s.
    const big = fromQuery('?pourRate=9999');
    expect(big.params).toEqual(defaults());
    expect(big.errors).toEqual([expect.stringMatching(/^URL: pourRate 9999 particles\/s \(240 L\/s at this resolution\): Pour rate: 240 L\/s is out of range/)]);
    for (const bad of ['abc', '0', '-5', '0x10', 'Infinity']) {
      const r = fromQuery(`?pourRate=${bad}`);
      expect(r.params, bad).toEqual(defaults());
      expect(r.errors, bad).toEqual([`URL: pourRate "${bad}" is not a particle rate (particles/s); using pourFlow 1`]);
    }
  });
});

describe('URL query string, hostile', () => {
  it('collapses unknown keys into one message', () => {
    const keys = Array.from({ length: 20000 }, (_, k) => `k${String(k)}=1`).join('&');
    const r = fromQuery(`?${keys}&gravity=3`);
    expect(r.params).toEqual({ ...defaults(), gravity: 3 });
    expect(r.errors).toEqual(['URL: 20000 unknown settings "k0", "k1", "k2", and 19997 more ignored']);
  });

  it('refuses a long value without echoing it', () => {
    const long = '1'.repeat(1_000_000);
    const r = fromQuery(`?gravity=${long}&${'x'.repeat(5000)}=1`);
    expect(r.params).toEqual(defaults());
    expect(r.errors).toHaveLength(2);
    expect(r.errors[0]).toContain('1000000 characters long (at most 64)');
    expect(r.errors.join('\n').length).toBeLessThan(300);
  });

  it('gives the page at most five messages', () => {
    const bad = ['gravity', 'pourFlow', 'viscosity', 'tilt', 'size', 'width', 'height'].map((k) => `${k}=abc`);
    const r = fromQuery(`?${bad.join('&')}&zzz=1`);
    expect(r.errors).toHaveLength(5);
    expect(r.errors[4]).toBe('URL: 4 more settings refused');
  });

  it('stores a typed value as it writes it, so a shared URL reproduces the state', () => {
    const r = fromQuery('?gravity=3.14159&viscosity=0.0123456');
    expect(r.errors).toEqual([]);
    expect(r.params.gravity).toBe(3.14);
    expect(fromQuery(toQuery(r.params)).params).toEqual(r.params);
  });
});

// Numbers with units, for readouts.

export function fixed(v: number, decimals: number): string {
  return Number.isFinite(v) ? v.toFixed(decimals) : '–';
}

/** 12345 → "12,345" (thin grouping keeps counts readable). */
export function count(n: number): string {
  return Math.round(n).toLocaleString('en-US');
}

/** Pa with a sensible unit: "850 Pa", "3.92 kPa". */
export function pressure(pa: number | null): string {
  if (pa === null || !Number.isFinite(pa)) return '–';
  return Math.abs(pa) >= 1000 ? `${(pa / 1000).toFixed(2)} kPa` : `${pa.toFixed(0)} Pa`;
}

export function seconds(s: number): string {
  return `${fixed(s, 2)} s`;
}

export function speed(factor: number): string {
  return `${factor >= 0.995 ? factor.toFixed(1) : factor.toFixed(2)}×`;
}

/** A flow in particles/s and L/s (for the slice `depth` m deep): the
 * particle rate times the particle volume (m² per metre of depth). */
export function flow(particlesPerS: number, particleVolume: number, depth: number): string {
  const ls = particlesPerS * particleVolume * depth * 1000;
  return `${fixed(particlesPerS, 0)} particles/s · ${fixed(ls, 3)} L/s`;
}

/** Three significant digits, grouped: 0.0421, 4.21, 421, 4,210. */
export function sig3(v: number): string {
  if (!Number.isFinite(v)) return '–';
  return v.toLocaleString('en-US', { maximumSignificantDigits: 3 });
}


// Textbook hydraulics for the theory panel, SI units throughout, and the
// readings the app derives from particle counts.

/** Depth of the container perpendicular to the simulated plane, m: the 2D
 * engine works per metre of depth, litres need a real depth. */
export const CONTAINER_DEPTH = 0.2;

/** Discharge coefficient of a sharp-edged round orifice. */
export const ORIFICE_CD = 0.61;
/** Diameter of the (hypothetical) drain hole the panel predicts for, m. */
export const ORIFICE_DIAMETER = 0.01;

/** Hydrostatic pressure p = ρ g h, Pa (gauge). */
export function hydrostaticPressure(rho: number, g: number, depth: number): number {
  return rho * g * Math.max(0, depth);
}

/** Torricelli's efflux speed v = √(2 g h), m/s. */
export function torricelliSpeed(g: number, h: number): number {
  return Math.sqrt(2 * g * Math.max(0, h));
}

/** Orifice discharge Q = C_d · A · √(2 g h), m³/s. */
export function orificeFlow(cd: number, orificeArea: number, g: number, h: number): number {
  return cd * orificeArea * torricelliSpeed(g, h);
}

/**
 * Draining law of a prismatic tank of cross-section A_t through an orifice:
 * A_t dh/dt = −C_d A_o √(2 g h), so h(t) = (√h₀ − (C_d A_o / A_t)·√(g/2)·t)²
 * and the tank is empty after T = (A_t / (C_d A_o))·√(2 h₀ / g), s.
 */
export function drainTime(tankArea: number, cd: number, orificeArea: number, g: number, h0: number): number {
  return (tankArea / (cd * orificeArea)) * Math.sqrt((2 * Math.max(0, h0)) / g);
}

export function drainLevel(tankArea: number, cd: number, orificeArea: number, g: number, h0: number, t: number): number {
  const r = Math.sqrt(Math.max(0, h0)) - ((cd * orificeArea) / tankArea) * Math.sqrt(g / 2) * t;
  return r > 0 ? r * r : 0;
}

/** Speed after falling `drop` m from an exit speed v₀: √(v₀² + 2 g Δh). */
export function freeFallSpeed(v0: number, g: number, drop: number): number {
  return Math.sqrt(v0 * v0 + 2 * g * Math.max(0, drop));
}

export function circleArea(diameter: number): number {
  return (Math.PI * diameter * diameter) / 4;
}

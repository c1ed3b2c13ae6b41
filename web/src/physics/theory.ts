// Textbook hydraulics for the theory panel, SI units throughout, and the
// readings the app derives from the engine's measurements.
//
// The engine simulates a 2D section: volumes are m² per metre of depth and
// flows m²/s per metre of depth. Litres need a real depth: the app assumes
// a slice CONTAINER_DEPTH deep throughout (readouts, theory panel, plot).

/** Depth of the container perpendicular to the simulated plane, m. */
export const CONTAINER_DEPTH = 0.2;

/** Discharge coefficient of the drain: a sharp-edged slot (Kirchhoff's
 * free-streamline contraction of a 2D slot is π/(π + 2) = 0.611). */
export const DRAIN_CD = 0.61;

/** Hydrostatic pressure p = ρ g h, Pa (gauge). */
export function hydrostaticPressure(rho: number, g: number, depth: number): number {
  return rho * g * Math.max(0, depth);
}

/** Torricelli's efflux speed v = √(2 g h), m/s. */
export function torricelliSpeed(g: number, h: number): number {
  return Math.sqrt(2 * g * Math.max(0, h));
}

/** Orifice discharge Q = C_d · A · √(2 g h): m³/s for a hole of area A
 * (m²), or m²/s per metre of depth for a slot of width A (m) in 2D. */
export function orificeFlow(cd: number, orificeArea: number, g: number, h: number): number {
  return cd * orificeArea * torricelliSpeed(g, h);
}

/**
 * Draining law of a prismatic tank of cross-section A_t through an orifice
 * A_o: A_t dh/dt = −C_d A_o √(2 g h), so h(t) = (√h₀ − (C_d A_o/A_t)·√(g/2)·t)²
 * and the tank is empty after T = (A_t / (C_d A_o))·√(2 h₀ / g), s. In 2D,
 * A_t is the tank's width W and A_o the slot's width w (both per metre of
 * depth): h(t) = (√h₀ − C_d (w/W) √(g/2) t)².
 */
export function drainTime(tankArea: number, cd: number, orificeArea: number, g: number, h0: number): number {
  return (tankArea / (cd * orificeArea)) * Math.sqrt((2 * Math.max(0, h0)) / g);
}

export function drainLevel(tankArea: number, cd: number, orificeArea: number, g: number, h0: number, t: number): number {
  const r = Math.sqrt(Math.max(0, h0)) - ((cd * orificeArea) / tankArea) * Math.sqrt(g / 2) * Math.max(0, t);
  return r > 0 ? r * r : 0;
}

/** Speed after falling `drop` m from an exit speed v₀: √(v₀² + 2 g Δh). */
export function freeFallSpeed(v0: number, g: number, drop: number): number {
  return Math.sqrt(v0 * v0 + 2 * g * Math.max(0, drop));
}

/** m² per metre of depth → litres in a slice CONTAINER_DEPTH deep (and
 * m²/s → L/s likewise). */
export function litres(areaPerMetre: number): number {
  return areaPerMetre * CONTAINER_DEPTH * 1000;
}

/** Litres in a slice CONTAINER_DEPTH deep → m² per metre of depth (the
 * inverse of `litres`). */
export function sectionArea(l: number): number {
  return l / 1000 / CONTAINER_DEPTH;
}

/**
 * Particles the nozzle pours for `l` litres (the engine's emitter
 * `total`): the section area l / depth over the particle area dx², rounded;
 * null for 0 (no limit), at least 1 otherwise. 2 L at dx = 2.191 mm:
 * 0.01 m² / dx² = 2,083.
 */
export function pourTotal(l: number, spacing: number): number | null {
  if (!(l > 0)) return null;
  return Math.max(1, Math.round(sectionArea(l) / (spacing * spacing)));
}

/** Column of liquid in an upright rectangular tank W wide: h = A / W for
 * a section area A (m² per metre of depth), i.e. V / (W·D) for a volume V
 * in a tank D deep, m. */
export function columnHeight(sectionAreaM2: number, width: number): number {
  return sectionAreaM2 / width;
}

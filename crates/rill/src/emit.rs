//! Adding liquid: pouring nozzles and bursts.
//!
//! New particles are never placed on top of others (closer than
//! [`MIN_GAP`] spacings) or inside a wall (closer than half a spacing to a
//! wall line, or outside every closed container, or inside a rigid body or
//! within half a spacing of it): an overlapping pair would
//! get a huge pressure and explode.

use crate::def::EmitterDef;
use crate::math::{Real, Vec2};
use crate::sim::Sim;

/// Closest allowed distance of a new particle to an existing one, in spacings.
pub const MIN_GAP: Real = 0.75;

/// Runtime state of one nozzle.
#[derive(Clone, Debug)]
pub struct Emitter {
    pub def: EmitterDef,
    /// Seconds since the last row was due (infinite before the first).
    since_row: Real,
    /// Fractional particles carried to the next row.
    carry: Real,
    /// Particles emitted so far.
    pub emitted: u64,
    /// Rows emitted so far (the side a partial row leans to alternates).
    rows: u64,
}

impl Emitter {
    pub fn new(def: EmitterDef) -> Self {
        Emitter {
            def,
            since_row: Real::INFINITY,
            carry: 0.0,
            emitted: 0,
            rows: 0,
        }
    }

    /// Advances by `dt` and adds the rows that are due. Returns particles added.
    ///
    /// A row is due every dx/speed seconds. A substep may be longer than
    /// that (PBF's have no CFL limit: at 1/60 s, a jet of 0.5 m/s at dx =
    /// 3.5 mm is due 2.4 rows per substep), so every due row is added, each
    /// where it has travelled at the nozzle's speed since it was due: rows
    /// dx apart along the jet, as a steady jet would be.
    pub fn advance(&mut self, sim: &mut Sim, dt: Real) -> usize {
        let dx = sim.params.spacing;
        let e = &self.def;
        let mut left = e
            .total
            .map_or(u64::MAX, |t| (t as u64).saturating_sub(self.emitted));
        if e.rate <= 0.0 || left == 0 {
            return 0;
        }
        let row_period = dx / e.speed;
        // The first row is due at the start of the first call.
        self.since_row = if self.since_row.is_finite() {
            self.since_row
        } else {
            row_period
        } + dt;
        let due = (self.since_row / row_period).floor();
        if due < 1.0 {
            return 0;
        }
        // Rows due this call, at most one substep's worth (dt/row_period,
        // rounded up, and the first call's row at its start): a backlog is
        // not poured later.
        let rows = due.min((dt / row_period).ceil() + 1.0) as u32;
        self.since_row -= due * row_period;
        let slots = (e.width / dx).floor().max(1.0) as u32;
        let pitch = e.width / slots as Real;
        let dir = Vec2::new(e.direction[0], e.direction[1]).normalized_or_zero();
        let across = dir.perp();
        let centre = Vec2::new(e.position[0], e.position[1]);
        let v = dir * e.speed;
        let mut added = 0;
        // Oldest row first, so that particle ids grow along the jet towards
        // the nozzle, as with one row per substep.
        for row in (0..rows).rev() {
            let want = e.rate * row_period + self.carry;
            let n = (want.floor() as u32)
                .min(slots)
                .min(left.min(u32::MAX as u64) as u32);
            self.carry = (want - n as Real).min(slots as Real);
            // How far this row has come since it was due (rows dx apart).
            let along = dir * ((row as Real * row_period + self.since_row) * e.speed);
            let mut row_added = 0;
            // The n middle slots, side by side at the slots' pitch (≥ dx):
            // a partial row is a narrower jet, as a low flow from a real
            // nozzle is, not n streaks spread over the width. Where the
            // middle is between two slots, rows alternate sides. Every
            // other slot is half a row further along the jet, so the jet is
            // a staggered (hexagonal) lattice without gaps across it
            // between rows; neighbouring slots' particles are then
            // √(pitch² + dx²/4) ≥ 1.1 dx apart.
            let first = (slots - n + (self.rows % 2) as u32) / 2;
            self.rows += 1;
            for slot in first..first + n {
                let lane = slot as Real + 0.5 - 0.5 * slots as Real;
                let stagger = dir * (0.5 * dx * (slot % 2) as Real);
                let p = centre + across * (lane * pitch) + along + stagger;
                if place_ok(sim, p) && sim.fluid.push(p, v, sim.params.rest_density) {
                    row_added += 1;
                }
            }
            added += row_added;
            left -= row_added as u64;
            if left == 0 {
                break;
            }
        }
        if added > 0 {
            sim.note_appended();
        }
        self.emitted += added as u64;
        added
    }
}

/// Can a new particle go at `p`?
pub fn place_ok(sim: &Sim, p: Vec2) -> bool {
    let dx = sim.params.spacing;
    if !p.is_finite() || !sim.containers.iter().any(|c| c.contains(p)) {
        return false;
    }
    if sim.containers.iter().any(|c| c.wall_distance(p) < 0.5 * dx) {
        return false;
    }
    if sim.bodies.covers(p, 0.5 * dx) {
        return false;
    }
    let gap2 = (MIN_GAP * dx) * (MIN_GAP * dx);
    let x = &sim.fluid.x;
    if sim.neighbours_valid {
        // Particles sorted at the last neighbour search are in the grid;
        // ones added since (this row) are checked one by one.
        let sorted = sim.nb.grid.order.len().min(x.len());
        let mut clear = true;
        sim.nb.grid.for_each_neighbour_range(p, |r| {
            if x[r].iter().any(|q| (*q - p).length_squared() < gap2) {
                clear = false;
            }
        });
        clear
            && x[sorted..]
                .iter()
                .all(|q| (*q - p).length_squared() >= gap2)
    } else {
        x.iter().all(|q| (*q - p).length_squared() >= gap2)
    }
}

/// Adds particles on a lattice of the spacing in a disc; returns how many.
pub fn burst(sim: &mut Sim, centre: Vec2, radius: Real) -> usize {
    let dx = sim.params.spacing;
    let n = (radius / dx).ceil() as i32;
    let mut added = 0;
    for j in -n..=n {
        for i in -n..=n {
            let off = Vec2::new(i as Real * dx, j as Real * dx);
            if off.length() > radius {
                continue;
            }
            let p = centre + off;
            if place_ok(sim, p) {
                if !sim.fluid.push(p, Vec2::ZERO, sim.params.rest_density) {
                    return added;
                }
                added += 1;
            }
        }
    }
    if added > 0 {
        sim.note_appended();
    }
    added
}

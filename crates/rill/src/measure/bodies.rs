//! Readouts of the bodies: how deep each one sits in the liquid. None of
//! these change the simulation.

use crate::math::{Real, Vec2};
use crate::world::World;

/// "Up": against gravity, or +y when there is almost none.
pub fn up(w: &World) -> Vec2 {
    let g = w.gravity_now();
    if g.length() > 1e-3 {
        -g.normalized_or_zero()
    } else {
        Vec2::new(0.0, 1.0)
    }
}

/// Width of the columns the waterline is read in, in particle spacings.
pub const WATERLINE_COLUMN_SPACINGS: Real = 2.0;

/// How far out beside a body the waterline is read, in particle spacings.
pub const WATERLINE_REACH_SPACINGS: Real = 8.0;

/// The free surface beside body `k`, m along [`up`] (a height, the dot
/// product of a point on it with up); `None` when no liquid is beside it.
///
/// On either side of the body, four columns are centred two, four, six
/// and eight spacings out (their tents reach from the body to ten). In
/// each, the level is the height at which the closed
/// container around the body holds the column's liquid, m/ρ₀ per particle
/// (as the fill level is read: [`super::fill_level`]); only the liquid that
/// rises without a gap of more than two spacings from the column's lowest
/// particle counts, so droplets and spray above are not liquid level; and
/// only the liquid above the body's lowest point, the layer the body
/// displaces, so the liquid below, which the solver may pack closer than
/// the rest, does not move the waterline. Outside every closed container, a column's floor is taken flat, half a
/// spacing below its lowest particle. Columns under or over another body
/// are left out (the liquid there ends at that body). The waterline is the
/// median over the rest.
pub fn waterline(w: &World, k: usize) -> Option<Real> {
    let bodies = w.bodies();
    let b = bodies.get(k)?;
    let dx = w.params().spacing;
    let up = up(w);
    let across = up.perp();
    let hull = b.world_outline();
    let (u0, u1) = extent(&hull, across);
    let (bottom, _) = extent(&hull, up);
    let others: Vec<(Real, Real)> = bodies
        .iter()
        .enumerate()
        .filter(|&(j, _)| j != k)
        .map(|(_, o)| extent(&o.world_outline(), across))
        .collect();
    let col = WATERLINE_COLUMN_SPACINGS * dx;
    let n = (WATERLINE_REACH_SPACINGS / WATERLINE_COLUMN_SPACINGS).round() as usize;
    let outline = w
        .containers()
        .iter()
        .find(|c| c.contains(b.state.position))
        .map(|c| c.world_outline());
    let f = w.fluid();
    let area = f.mass / w.params().rest_density;
    // Tents centred one to n steps out from either side: their supports
    // end at the body, not in it.
    let sides = [-1.0, 1.0].map(|dir: Real| {
        let edge = if dir < 0.0 { u0 } else { u1 };
        super::level::Columns {
            up,
            across: across * dir,
            first: edge * dir + col,
            step: col,
            count: n,
        }
    });
    let mut levels: Vec<Real> = Vec::new();
    for columns in &sides {
        let found = columns.levels_above(
            outline.as_deref(),
            Some(bottom),
            f.x.iter().copied(),
            area,
            2.0 * dx,
        );
        for (c, l) in found.into_iter().enumerate() {
            let (a, e) = columns.span(c);
            // The span along `columns.across`, back along `across`.
            let (a, e) = if columns.across.dot(across) < 0.0 {
                (-e, -a)
            } else {
                (a, e)
            };
            if others.iter().any(|&(o0, o1)| o0 < e && o1 > a) {
                continue;
            }
            levels.extend(l);
        }
    }
    super::level::median(&mut levels)
}

/// (least, greatest) of the points `o` along `axis`, m.
pub fn extent(o: &[Vec2], axis: Vec2) -> (Real, Real) {
    o.iter().fold((Real::MAX, Real::MIN), |(a, c), p| {
        (a.min(p.dot(axis)), c.max(p.dot(axis)))
    })
}

/// Area of the part of the polygon `v` below the height `h` along `up`, m².
pub fn area_below(v: &[Vec2], up: Vec2, h: Real) -> Real {
    crate::geometry::signed_area(&crate::geometry::clip_half_plane(v, up, h)).abs()
}

/// Submerged fraction of body `k`'s area: the part of its outline below the
/// [`waterline`] beside it, over its area, in [0, 1] (0 with no liquid
/// beside it).
pub fn submerged_fraction(w: &World, k: usize) -> Real {
    let Some(b) = w.bodies().get(k) else {
        return 0.0;
    };
    let Some(h) = waterline(w, k) else {
        return 0.0;
    };
    let outline = b.world_outline();
    let total = crate::geometry::signed_area(&outline).abs();
    if total <= 0.0 {
        return 0.0;
    }
    (area_below(&outline, up(w), h) / total).clamp(0.0, 1.0)
}

/// Everything the runner reports of body `k`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyReadout {
    /// Centre of mass, m.
    pub position: Vec2,
    /// rad, counter-clockwise.
    pub angle: Real,
    /// m/s.
    pub velocity: Vec2,
    /// rad/s.
    pub omega: Real,
    /// See [`submerged_fraction`].
    pub submerged_fraction: Real,
    /// Buoyant force along up, N/m (see [`crate::bodies::FluidForce`]).
    pub buoyancy: Real,
    /// Drag, N/m (see [`crate::bodies::FluidForce`]).
    pub drag: Vec2,
}

/// Body `k`'s readout (none: no such body).
pub fn readout(w: &World, k: usize) -> Option<BodyReadout> {
    let b = w.bodies().get(k)?;
    let up = up(w);
    Some(BodyReadout {
        position: b.state.position,
        angle: b.state.angle,
        velocity: b.state.velocity,
        omega: b.state.omega,
        submerged_fraction: submerged_fraction(w, k),
        buoyancy: b.fluid_force.buoyancy(up),
        drag: b.fluid_force.drag(up),
    })
}

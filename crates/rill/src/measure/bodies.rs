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
/// On either side of the body, four columns two spacings wide reach out
/// eight spacings. In each, the surface is the top of the liquid that rises
/// without a gap of more than two spacings from the column's lowest
/// particle, plus half a spacing (the top particle's share): droplets and
/// spray above are not liquid level. Columns under or over another body
/// are left out (the liquid there ends at that body), and so are columns
/// with fewer than half the particles of the fullest (a sliver cut by a
/// wall). The waterline is the median over the rest.
pub fn waterline(w: &World, k: usize) -> Option<Real> {
    let bodies = w.bodies();
    let b = bodies.get(k)?;
    let dx = w.params().spacing;
    let up = up(w);
    let across = up.perp();
    let (u0, u1) = extent(&b.world_outline(), across);
    let others: Vec<(Real, Real)> = bodies
        .iter()
        .enumerate()
        .filter(|&(j, _)| j != k)
        .map(|(_, o)| extent(&o.world_outline(), across))
        .collect();
    let col = WATERLINE_COLUMN_SPACINGS * dx;
    let n = (WATERLINE_REACH_SPACINGS / WATERLINE_COLUMN_SPACINGS).round() as usize;
    let reach = n as Real * col;
    // Columns 0..n beyond u0 (outwards), n..2n beyond u1, with their spans.
    let span = |c: usize| {
        if c < n {
            (u0 - (c + 1) as Real * col, u0 - c as Real * col)
        } else {
            (u1 + (c - n) as Real * col, u1 + (c - n + 1) as Real * col)
        }
    };
    let mut columns: Vec<Vec<Real>> = vec![Vec::new(); 2 * n];
    for p in &w.fluid().x {
        let u = p.dot(across);
        let c = if u < u0 && u >= u0 - reach {
            ((u0 - u) / col) as usize
        } else if u > u1 && u <= u1 + reach {
            n + ((u - u1) / col) as usize
        } else {
            continue;
        };
        if let Some(c) = columns.get_mut(c) {
            c.push(p.dot(up));
        }
    }
    let fullest = columns.iter().map(Vec::len).max().unwrap_or(0);
    let mut levels: Vec<Real> = Vec::new();
    for (ci, c) in columns.iter_mut().enumerate() {
        let (a, e) = span(ci);
        if c.is_empty() || 2 * c.len() < fullest || others.iter().any(|&(o0, o1)| o0 < e && o1 > a)
        {
            continue;
        }
        c.sort_by(|a, b| a.total_cmp(b));
        let mut top = c[0];
        for &h in &c[1..] {
            if h - top > 2.0 * dx {
                break;
            }
            top = h;
        }
        levels.push(top + 0.5 * dx);
    }
    if levels.is_empty() {
        return None;
    }
    levels.sort_by(|a, b| a.total_cmp(b));
    let m = levels.len();
    Some(if m % 2 == 1 {
        levels[m / 2]
    } else {
        0.5 * (levels[m / 2 - 1] + levels[m / 2])
    })
}

/// (least, greatest) of the points `o` along `axis`, m.
pub fn extent(o: &[Vec2], axis: Vec2) -> (Real, Real) {
    o.iter().fold((Real::MAX, Real::MIN), |(a, c), p| {
        (a.min(p.dot(axis)), c.max(p.dot(axis)))
    })
}

/// Area of the part of the polygon `v` below the height `h` along `up`, m².
pub fn area_below(v: &[Vec2], up: Vec2, h: Real) -> Real {
    // Sutherland–Hodgman against one half-plane.
    let n = v.len();
    let mut clipped: Vec<Vec2> = Vec::with_capacity(n + 2);
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        let (da, db) = (a.dot(up) - h, b.dot(up) - h);
        if da <= 0.0 {
            clipped.push(a);
        }
        if (da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0) {
            let t = da / (da - db);
            clipped.push(a + (b - a) * t);
        }
    }
    if clipped.len() < 3 {
        return 0.0;
    }
    crate::geometry::signed_area(&clipped).abs()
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
    /// Buoyant force along up, N/m (see [`super::FluidForce`]).
    pub buoyancy: Real,
    /// Drag, N/m (see [`super::FluidForce`]).
    pub drag: Vec2,
}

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

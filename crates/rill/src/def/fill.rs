//! Liquid that fills a container up to a level (`SceneDef::fills`): the
//! container's area below the level as lattice sites, for any shape, where
//! rectangular blocks would need a staircase of them.

use super::{check_range, err, DefError, SceneDef};
use crate::geometry::{area_below, bounds, closed_edges, Segment};
use crate::math::{Real, Vec2};
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Fills closed container `container` with liquid up to `level` m above
/// its lowest point (world y, at its starting pose).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct FillDef {
    /// Index into `containers`.
    pub container: u32,
    /// Height of the liquid's surface above the container's lowest point,
    /// m; (0, the container's height].
    pub level: Real,
}

/// Where a horizontal line at height `y` is inside the polygon `v`: the
/// intervals between successive crossings (even-odd rule, half-open in y).
fn row_intervals(v: &[Vec2], y: Real) -> Vec<(Real, Real)> {
    let n = v.len();
    let mut xs: Vec<Real> = (0..n)
        .filter_map(|i| {
            let (a, b) = (v[i], v[(i + 1) % n]);
            ((a.y > y) != (b.y > y)).then(|| a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y))
        })
        .collect();
    xs.sort_by(Real::total_cmp);
    xs.chunks_exact(2).map(|c| (c[0], c[1])).collect()
}

/// The sites of a fill (see [`FillDef::lattice`]) of the polygon `outline`
/// up to the height `top`, m: on a lattice of spacing `dx` from the
/// outline's lowest and leftmost points, half a spacing in; the ones
/// farthest from its edges, as many as its area below `top` holds, none
/// nearer an edge than a quarter spacing. Polygon blocks
/// (`super::polygon`) are laid out the same way.
pub(super) fn lattice_below(outline: &[Vec2], top: Real, dx: Real) -> Vec<Vec2> {
    let (lo, _) = bounds(outline.iter().copied());
    let rows = ((top - lo.y) / dx + 1e-3).floor().max(0.0) as usize;
    let edges: Vec<Segment> = closed_edges(outline).collect();
    let reach = 0.5 * dx;
    let mut sites: Vec<(Real, Vec2)> = Vec::new();
    for j in 0..rows {
        let y = lo.y + (j as Real + 0.5) * dx;
        // Only edges within half a spacing of the row count: a site
        // farther than that from every wall is as good as any.
        let near: Vec<&Segment> = edges
            .iter()
            .filter(|s| s.a.y.min(s.b.y) < y + reach && s.a.y.max(s.b.y) > y - reach)
            .collect();
        for (x0, x1) in row_intervals(outline, y) {
            let mut i = ((x0 - lo.x) / dx - 0.5).ceil().max(0.0) as usize;
            loop {
                let p = Vec2::new(lo.x + (i as Real + 0.5) * dx, y);
                if p.x > x1 {
                    break;
                }
                let d = near
                    .iter()
                    .map(|s| (p - s.closest_point(p)).length())
                    .fold(reach, Real::min);
                if d >= 0.25 * dx {
                    sites.push((d, p));
                }
                i += 1;
            }
        }
    }
    let want = (area_below(outline, top) / (dx * dx)).round() as usize;
    if want < sites.len() {
        // Stable: equal distances keep lattice order.
        sites.sort_by(|a, b| b.0.total_cmp(&a.0));
        sites.truncate(want);
        sites.sort_by(|a, b| {
            (a.1.y, a.1.x)
                .partial_cmp(&(b.1.y, b.1.x))
                .unwrap_or(core::cmp::Ordering::Equal)
        });
    }
    sites.into_iter().map(|(_, p)| p).collect()
}

/// Refuses, before it is laid out, a lattice of spacing `dx` over a box
/// `width` × `height` m (`field` names what sets it) that could hold more
/// particles than the cap, or whose rows, each crossing the `vertices`
/// edges of its outline, would take unbounded work (over 5e7 crossings, a
/// fraction of a second).
pub(super) fn check_lattice_size(
    field: &str,
    vertices: usize,
    width: Real,
    height: Real,
    dx: Real,
) -> Result<(), DefError> {
    let rows = (height / dx).ceil() as f64;
    let cells = (width / dx).ceil() as f64 * rows;
    if cells > super::MAX_PARTICLES as f64 {
        return Err(err(
            field,
            format!(
                "would make up to {cells:.0} particles, more than {}",
                super::MAX_PARTICLES
            ),
        ));
    }
    if rows * vertices as f64 > 5e7 {
        return Err(err(
            field,
            format!("{rows:.0} rows of particles across a {vertices}-vertex outline: too much to lay out"),
        ));
    }
    Ok(())
}

impl FillDef {
    /// The lattice of the fill: sites on a lattice of spacing `dx` from
    /// the outline's lowest and leftmost points, half a spacing in, inside
    /// the outline and at most half a spacing below the level; of those,
    /// the ones farthest from the walls, as many as the outline's area
    /// below the level holds (area ÷ dx², so the liquid has the volume it
    /// was asked for), and none nearer a wall than a quarter spacing.
    /// Along a wall aligned with the lattice that is the row half a
    /// spacing in, as a block would have. Along a curved or slanted wall
    /// a half-spacing inset would lose half a spacing's width of liquid
    /// (8 % of a round bottom 0.3 m wide at dx = 1 cm); the quarter-spacing
    /// clearance loses about a quarter. `outline` is the container's world
    /// outline; ties go by lattice order.
    pub fn lattice(&self, outline: &[Vec2], dx: Real) -> Vec<Vec2> {
        let (lo, hi) = bounds(outline.iter().copied());
        lattice_below(outline, (lo.y + self.level).min(hi.y), dx)
    }

    /// Checks the fill against the scene (`field` names it): a closed
    /// container, a level within its height, at least one particle and at
    /// most `room` (what the particle cap leaves after the blocks and the
    /// fills before it), and the lattice's size bounded before it is
    /// built. Returns its number of particles.
    pub fn validate(&self, field: &str, scene: &SceneDef, room: u64) -> Result<usize, DefError> {
        let Some(c) = scene.containers.get(self.container as usize) else {
            return Err(err(
                format!("{field}.container"),
                format!(
                    "{} but the scene has {} containers",
                    self.container,
                    scene.containers.len()
                ),
            ));
        };
        if !c.closed {
            return Err(err(
                format!("{field}.container"),
                "is open: only a closed container holds a fill",
            ));
        }
        let outline = c.vertices();
        let (lo, hi) = bounds(outline.iter().copied());
        check_range(
            &format!("{field}.level"),
            self.level,
            1e-9,
            hi.y - lo.y,
            "m (the container's height)",
        )?;
        let dx = scene.fluid.spacing;
        check_lattice_size(
            &format!("{field}.level"),
            outline.len(),
            hi.x - lo.x,
            self.level,
            dx,
        )?;
        let sites = self.lattice(&outline, dx).len();
        if sites == 0 {
            return Err(err(
                format!("{field}.level"),
                format!(
                    "{} m holds no particle of spacing {dx} m in this container",
                    self.level
                ),
            ));
        }
        if sites as u64 > room {
            return Err(err(
                format!("{field}.level"),
                format!(
                    "makes {sites} particles: with the blocks and the fills before it, more than {}",
                    super::MAX_PARTICLES
                ),
            ));
        }
        Ok(sites)
    }

    /// The box the fill can occupy: the container's bounds up to the level.
    pub fn extent(&self, scene: &SceneDef) -> (Vec2, Vec2) {
        let (lo, hi) = scene
            .containers
            .get(self.container as usize)
            .map_or((Vec2::ZERO, Vec2::ZERO), |c| bounds(c.vertices()));
        (lo, Vec2::new(hi.x, (lo.y + self.level).min(hi.y)))
    }
}

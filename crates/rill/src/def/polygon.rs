//! Liquid at rest in any polygon (`SceneDef::polygon_blocks`): a block
//! whose outline is not a rectangle, for a sloped or curved surface at the
//! start (a sloshing tank released from a tilted surface) or a pool of any
//! shape, where rectangular blocks would need a staircase of them.

use super::{check_polygon, err, fill, DefError, SceneDef, MAX_OUTLINE_VERTICES};
use crate::geometry::{bounds, closed_edges, point_in_polygon};
use crate::math::{Real, Vec2};
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// A polygon of liquid at rest, laid out as a fill is
/// (`fill::FillDef::lattice`): lattice sites of the spacing from its
/// lowest and leftmost points, half a spacing in; as many as its area ÷
/// dx² (so the liquid has the polygon's volume), the farthest from its
/// edges, none nearer an edge than a quarter spacing.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct PolygonBlockDef {
    /// The outline, m (world): 3 to 1,024 vertices, closed, either
    /// winding, not self-intersecting, each coordinate in [−10⁴, 10⁴].
    pub vertices: Vec<[Real; 2]>,
}

/// Most point-in-polygon edge tests that checking the polygon blocks for
/// overlaps may take (a fraction of a second); a scene that needs more is
/// refused rather than left to run unbounded.
const MAX_OVERLAP_WORK: f64 = 5e7;

impl PolygonBlockDef {
    /// The outline as points, m.
    pub fn outline(&self) -> Vec<Vec2> {
        self.vertices
            .iter()
            .map(|v| Vec2::new(v[0], v[1]))
            .collect()
    }

    /// The particles' sites at spacing `dx`, m.
    pub fn lattice(&self, dx: Real) -> Vec<Vec2> {
        let v = self.outline();
        let (_, hi) = bounds(v.iter().copied());
        fill::lattice_below(&v, hi.y, dx)
    }

    /// Checks the polygon on its own (`field` names it): its vertices, its
    /// outline, and the size of its lattice bounded before it is laid out;
    /// then lays it out and checks that it holds at least one particle and
    /// at most `room` (what the particle cap leaves), each inside a closed
    /// container. Returns its sites.
    pub fn validate(
        &self,
        field: &str,
        scene: &SceneDef,
        room: u64,
    ) -> Result<Vec<Vec2>, DefError> {
        let v = check_polygon(
            &format!("{field}.vertices"),
            &self.vertices,
            MAX_OUTLINE_VERTICES,
            1e4,
        )?;
        let n = v.len();
        let dx = scene.fluid.spacing;
        let (lo, hi) = bounds(v.iter().copied());
        fill::check_lattice_size(
            &format!("{field}.vertices"),
            n,
            hi.x - lo.x,
            hi.y - lo.y,
            dx,
        )?;
        let sites = self.lattice(dx);
        if sites.is_empty() {
            return Err(err(
                format!("{field}.vertices"),
                format!("holds no particle of spacing {dx} m"),
            ));
        }
        if sites.len() as u64 > room {
            return Err(err(
                format!("{field}.vertices"),
                format!(
                    "makes {} particles: with the blocks and fills, more than {}",
                    sites.len(),
                    super::MAX_PARTICLES
                ),
            ));
        }
        if let Some(p) = sites.iter().find(|&&p| !scene.inside_some_container(p)) {
            return Err(err(
                format!("{field}.vertices"),
                format!(
                    "particle at ({:.4}, {:.4}) m is outside every closed container",
                    p.x, p.y
                ),
            ));
        }
        Ok(sites)
    }
}

/// One source of liquid per region: refuses the polygon block `k` (its
/// `sites`, spacing `dx`) where it overlaps a block, a fill's region or an
/// earlier polygon block, whose particles would then sit on or next to its
/// own: one of its sites inside the other, or (for a shape too small to
/// hold one of its sites) the other's middle or a vertex well inside it.
/// Shapes that only meet along an edge pass. Work is bounded by
/// [`MAX_OVERLAP_WORK`].
pub(super) fn check_overlaps(
    scene: &SceneDef,
    k: usize,
    sites: &[Vec2],
    dx: Real,
) -> Result<(), DefError> {
    let field = format!("polygon_blocks[{k}]");
    let me = scene.polygon_blocks[k].outline();
    let (lo, hi) = bounds(me.iter().copied());
    let boxes_meet = |a: Vec2, b: Vec2| lo.x < b.x && a.x < hi.x && lo.y < b.y && a.y < hi.y;
    let inside_box = |p: Vec2, a: Vec2, b: Vec2| a.x < p.x && p.x < b.x && a.y < p.y && p.y < b.y;
    // Inside the polygon `v` and more than a thousandth of a spacing from
    // its edges (a shared vertex or edge is not an overlap).
    let well_inside = |p: Vec2, v: &[Vec2]| {
        point_in_polygon(p, v)
            && closed_edges(v).all(|s| (p - s.closest_point(p)).length() > 1e-3 * dx)
    };
    let mut work = 0.0;
    let mut charge = |units: f64| {
        work += units;
        if work > MAX_OVERLAP_WORK {
            Err(err(
                field.clone(),
                "meets too many blocks, fills and polygon blocks to check for overlaps: use fewer or smaller ones",
            ))
        } else {
            Ok(())
        }
    };
    let overlap = |what: String| {
        err(
            field.clone(),
            format!("overlaps {what}: their particles would sit on the same sites"),
        )
    };
    for (i, b) in scene.blocks.iter().enumerate() {
        let (a, b) = (Vec2::new(b.min[0], b.min[1]), Vec2::new(b.max[0], b.max[1]));
        if boxes_meet(a, b) {
            charge(sites.len() as f64 + me.len() as f64)?;
            if sites.iter().any(|&p| inside_box(p, a, b)) || well_inside((a + b) * 0.5, &me) {
                return Err(overlap(format!("blocks[{i}]")));
            }
        }
    }
    for (i, f) in scene.fills.iter().enumerate() {
        let (a, b) = f.extent(scene);
        if boxes_meet(a, b) {
            charge(sites.len() as f64)?;
            if sites.iter().any(|&p| inside_box(p, a, b)) {
                return Err(overlap(format!("fills[{i}]")));
            }
        }
    }
    for (i, other) in scene.polygon_blocks[..k].iter().enumerate() {
        let v = other.outline();
        let (a, b) = bounds(v.iter().copied());
        if boxes_meet(a, b) {
            charge((sites.len() as f64 + 2.0 * me.len() as f64) * v.len() as f64)?;
            if sites
                .iter()
                .any(|&p| inside_box(p, a, b) && point_in_polygon(p, &v))
                || v.iter().any(|&p| well_inside(p, &me))
                || me.iter().any(|&p| well_inside(p, &v))
            {
                return Err(overlap(format!("polygon_blocks[{i}]")));
            }
        }
    }
    Ok(())
}

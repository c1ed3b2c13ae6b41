//! Wall outlines: polylines with the fluid on their left.

use crate::math::{Real, Vec2};

/// A wall segment from `a` to `b`; the fluid side is on its left
/// (counter-clockwise normal `(b - a).perp()`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start, m.
    pub a: Vec2,
    /// End, m.
    pub b: Vec2,
}

impl Segment {
    /// Unit normal pointing into the fluid.
    pub fn normal(&self) -> Vec2 {
        (self.b - self.a).perp().normalized_or_zero()
    }
    /// Signed distance of `p` from the segment's line, positive on the fluid side.
    #[inline]
    pub fn side(&self, p: Vec2) -> Real {
        let d = self.b - self.a;
        d.cross(p - self.a) / d.length()
    }
    /// Closest point on the segment to `p`.
    pub fn closest_point(&self, p: Vec2) -> Vec2 {
        let d = self.b - self.a;
        let t = ((p - self.a).dot(d) / d.length_squared()).clamp(0.0, 1.0);
        self.a + d * t
    }
    /// Length, m.
    pub fn length(&self) -> Real {
        (self.b - self.a).length()
    }
}

/// The signed side ([`Segment::side`]) of `p` relative to the nearest of
/// `edges`, positive on the fluid side: which side of an open outline a
/// point is on. Equal distances happen at shared vertices: there the edge
/// that sees the point more squarely decides. 0 for no edges.
pub fn nearest_edge_side(edges: impl IntoIterator<Item = Segment>, p: Vec2) -> Real {
    let mut best = (Real::INFINITY, 0.0 as Real);
    for s in edges {
        let d = (p - s.closest_point(p)).length();
        let side = s.side(p);
        if d < best.0 - 1e-7 || ((d - best.0).abs() <= 1e-7 && side.abs() > best.1.abs()) {
            best = (d, side);
        }
    }
    best.1
}

/// The edges of the closed polygon `v`, in order, the last one back to the
/// first vertex.
pub fn closed_edges(v: &[Vec2]) -> impl Iterator<Item = Segment> + '_ {
    (0..v.len()).map(move |i| Segment {
        a: v[i],
        b: v[(i + 1) % v.len()],
    })
}

/// Parameter `t ∈ [0, 1]` along `p0 → p1` where it meets segment `s`, if it does.
pub fn path_hits_segment(p0: Vec2, p1: Vec2, s: &Segment) -> Option<Real> {
    let r = p1 - p0;
    let q = s.b - s.a;
    let denom = r.cross(q);
    if denom == 0.0 {
        return None; // parallel: a path along the wall does not cross it
    }
    let w = s.a - p0;
    let t = w.cross(q) / denom;
    let u = w.cross(r) / denom;
    if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
        Some(t)
    } else {
        None
    }
}

/// Do two segments cross (properly or touching), ignoring shared endpoints
/// of adjacent edges (handled by the caller)?
fn segments_intersect(a: &Segment, b: &Segment) -> bool {
    fn orient(p: Vec2, q: Vec2, r: Vec2) -> f64 {
        let (px, py, qx, qy, rx, ry) = (
            p.x as f64, p.y as f64, q.x as f64, q.y as f64, r.x as f64, r.y as f64,
        );
        (qx - px) * (ry - py) - (qy - py) * (rx - px)
    }
    fn on_seg(p: Vec2, q: Vec2, r: Vec2) -> bool {
        q.x <= p.x.max(r.x) && q.x >= p.x.min(r.x) && q.y <= p.y.max(r.y) && q.y >= p.y.min(r.y)
    }
    let (o1, o2) = (orient(a.a, a.b, b.a), orient(a.a, a.b, b.b));
    let (o3, o4) = (orient(b.a, b.b, a.a), orient(b.a, b.b, a.b));
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    (o1 == 0.0 && on_seg(a.a, b.a, a.b))
        || (o2 == 0.0 && on_seg(a.a, b.b, a.b))
        || (o3 == 0.0 && on_seg(b.a, a.a, b.b))
        || (o4 == 0.0 && on_seg(b.a, a.b, b.b))
}

/// Why an outline was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum OutlineError {
    /// Fewer vertices than the outline needs.
    TooFewVertices {
        /// The least number.
        needed: usize,
        /// The number given.
        got: usize,
    },
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// Index of the vertex.
        vertex: usize,
    },
    /// Two consecutive vertices coincide.
    ZeroLengthEdge {
        /// Index of the edge (from vertex `edge` to the next).
        edge: usize,
    },
    /// Two edges cross.
    SelfIntersection {
        /// Index of the first edge.
        edge_a: usize,
        /// Index of the second.
        edge_b: usize,
    },
    /// The outline encloses no area.
    ZeroArea,
}

impl core::fmt::Display for OutlineError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            OutlineError::TooFewVertices { needed, got } => {
                write!(f, "needs at least {needed} vertices, got {got}")
            }
            OutlineError::NonFinite { vertex } => {
                write!(f, "vertex {vertex} is not a finite number")
            }
            OutlineError::ZeroLengthEdge { edge } => {
                write!(f, "edge {edge} has zero length (repeated vertex)")
            }
            OutlineError::SelfIntersection { edge_a, edge_b } => {
                write!(f, "self-intersects: edge {edge_a} crosses edge {edge_b}")
            }
            OutlineError::ZeroArea => write!(f, "encloses no area"),
        }
    }
}

/// Bounding box of `points`, (lower-left, upper-right), m; an empty set
/// gives (MAX, MIN).
pub fn bounds(points: impl IntoIterator<Item = Vec2>) -> (Vec2, Vec2) {
    points.into_iter().fold(
        (
            Vec2::new(Real::MAX, Real::MAX),
            Vec2::new(Real::MIN, Real::MIN),
        ),
        |(lo, hi), p| (lo.min(p), hi.max(p)),
    )
}

/// Signed area (positive for counter-clockwise).
pub fn signed_area(v: &[Vec2]) -> Real {
    let mut a = 0.0f64;
    for i in 0..v.len() {
        let (p, q) = (v[i], v[(i + 1) % v.len()]);
        a += (p.x as f64) * (q.y as f64) - (q.x as f64) * (p.y as f64);
    }
    (0.5 * a) as Real
}

/// The part of the polygon `v` where p·n ≤ c (Sutherland–Hodgman against
/// one half-plane). A non-convex polygon cut into pieces comes back as one
/// outline whose pieces are joined by zero-area bridges along the cut, so
/// its area and centroid are still right.
pub fn clip_half_plane(v: &[Vec2], n: Vec2, c: Real) -> Vec<Vec2> {
    let mut clipped = Vec::with_capacity(v.len() + 2);
    for k in 0..v.len() {
        let (a, b) = (v[k], v[(k + 1) % v.len()]);
        let (da, db) = (a.dot(n) - c, b.dot(n) - c);
        if da <= 0.0 {
            clipped.push(a);
        }
        if (da <= 0.0) != (db <= 0.0) {
            clipped.push(a + (b - a) * (da / (da - db)));
        }
    }
    clipped
}

/// Area of the polygon `v` below the height `y`, m².
pub fn area_below(v: &[Vec2], y: Real) -> Real {
    signed_area(&clip_half_plane(v, Vec2::new(0.0, 1.0), y)).abs()
}

/// Centroid of a simple polygon (either winding), m.
pub fn centroid(v: &[Vec2]) -> Vec2 {
    let (mut a, mut cx, mut cy) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..v.len() {
        let (p, q) = (v[i], v[(i + 1) % v.len()]);
        let c = p.x as f64 * q.y as f64 - q.x as f64 * p.y as f64;
        a += c;
        cx += (p.x as f64 + q.x as f64) * c;
        cy += (p.y as f64 + q.y as f64) * c;
    }
    if a == 0.0 {
        return Vec2::ZERO;
    }
    Vec2::new((cx / (3.0 * a)) as Real, (cy / (3.0 * a)) as Real)
}

/// Checks an outline and returns its edges with the fluid on their left.
///
/// A closed outline is a container: the fluid is inside, whatever the
/// winding. An open outline keeps its direction: the fluid is on the left of
/// travel from the first vertex to the last.
pub fn outline_segments(vertices: &[Vec2], closed: bool) -> Result<Vec<Segment>, OutlineError> {
    let needed = if closed { 3 } else { 2 };
    if vertices.len() < needed {
        return Err(OutlineError::TooFewVertices {
            needed,
            got: vertices.len(),
        });
    }
    if let Some(i) = vertices.iter().position(|v| !v.is_finite()) {
        return Err(OutlineError::NonFinite { vertex: i });
    }
    let v = vertices;
    let n_edges = if closed { v.len() } else { v.len() - 1 };
    let mut segs: Vec<Segment> = (0..n_edges)
        .map(|i| Segment {
            a: v[i],
            b: v[(i + 1) % v.len()],
        })
        .collect();
    for (i, s) in segs.iter().enumerate() {
        if s.length() == 0.0 {
            return Err(OutlineError::ZeroLengthEdge { edge: i });
        }
    }
    for i in 0..n_edges {
        for j in (i + 1)..n_edges {
            let adjacent = j == i + 1 || (closed && i == 0 && j == n_edges - 1);
            if adjacent {
                // Adjacent edges share a vertex; they only intersect badly if
                // they fold back onto each other (collinear overlap).
                let (da, db) = (segs[i].b - segs[i].a, segs[j].b - segs[j].a);
                if da.cross(db) == 0.0 && da.dot(db) < 0.0 {
                    return Err(OutlineError::SelfIntersection {
                        edge_a: i,
                        edge_b: j,
                    });
                }
                continue;
            }
            if segments_intersect(&segs[i], &segs[j]) {
                return Err(OutlineError::SelfIntersection {
                    edge_a: i,
                    edge_b: j,
                });
            }
        }
    }
    if closed {
        // "No area" relative to the outline's own size: an absolute
        // threshold (1.2e-4 m²) refused a 1 cm cup at any spacing. The
        // scene's validation refuses outlines smaller than a few particles.
        let area = signed_area(v);
        let (lo, hi) = bounds(v.iter().copied());
        let extent = (hi.x - lo.x).max(hi.y - lo.y);
        if area.abs() <= 1e-6 * extent * extent {
            return Err(OutlineError::ZeroArea);
        }
        if area < 0.0 {
            // Clockwise: reverse every edge so the inside is on the left.
            segs.reverse();
            for s in &mut segs {
                core::mem::swap(&mut s.a, &mut s.b);
            }
        }
    }
    Ok(segs)
}

/// Is `p` inside the closed polygon `v` (even-odd rule)?
pub fn point_in_polygon(p: Vec2, v: &[Vec2]) -> bool {
    let mut inside = false;
    let n = v.len();
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (v[i], v[j]);
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            inside = !inside;
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;
    fn v(x: Real, y: Real) -> Vec2 {
        Vec2::new(x, y)
    }

    /// Against the areas in closed form: a V-shaped funnel (a triangle
    /// with its apex down, width ∝ height, so area ∝ y²) and a square, at
    /// levels below, inside and above them, either winding.
    #[test]
    fn area_below_a_level() {
        let funnel = [v(0.0, 0.0), v(1.0, 2.0), v(-1.0, 2.0)];
        for y in [0.5, 1.0, 2.0] {
            // Width at y is y (from −y/2 to y/2): area y²/2.
            assert!((area_below(&funnel, y) - 0.5 * y * y).abs() < 1e-6, "{y}");
        }
        let square = [v(0.0, 0.0), v(0.0, 1.0), v(1.0, 1.0), v(1.0, 0.0)];
        assert_eq!(area_below(&square, -0.5), 0.0);
        assert!((area_below(&square, 0.25) - 0.25).abs() < 1e-6);
        assert!((area_below(&square, 3.0) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn box_is_accepted_and_oriented_ccw() {
        let cw = [v(0., 0.), v(0., 1.), v(1., 1.), v(1., 0.)];
        let segs = outline_segments(&cw, true).unwrap();
        // The interior point must be on the fluid side of every edge.
        for s in &segs {
            assert!(s.side(v(0.5, 0.5)) > 0.0);
        }
    }

    #[test]
    fn bow_tie_is_refused() {
        let bow = [v(0., 0.), v(1., 1.), v(1., 0.), v(0., 1.)];
        assert!(matches!(
            outline_segments(&bow, true),
            Err(OutlineError::SelfIntersection { .. })
        ));
    }

    #[test]
    fn degenerate_outlines_are_refused() {
        assert!(matches!(
            outline_segments(&[v(0., 0.), v(1., 0.)], true),
            Err(OutlineError::TooFewVertices { .. })
        ));
        // A flat "triangle" folds back onto itself.
        assert!(matches!(
            outline_segments(&[v(0., 0.), v(1., 0.), v(2., 0.)], true),
            Err(OutlineError::SelfIntersection { .. } | OutlineError::ZeroArea)
        ));
        assert!(matches!(
            outline_segments(&[v(0., 0.), v(1., 0.), v(1., 0.), v(0., 1.)], true),
            Err(OutlineError::ZeroLengthEdge { .. })
        ));
        assert!(matches!(
            outline_segments(&[v(0., 0.), v(Real::NAN, 0.)], false),
            Err(OutlineError::NonFinite { vertex: 1 })
        ));
    }

    #[test]
    fn path_crossing() {
        let s = Segment {
            a: v(0., 0.),
            b: v(1., 0.),
        };
        assert!(path_hits_segment(v(0.5, 0.1), v(0.5, -0.1), &s).is_some());
        assert!(path_hits_segment(v(0.5, 0.1), v(0.5, 0.05), &s).is_none());
        assert!(path_hits_segment(v(1.5, 0.1), v(1.5, -0.1), &s).is_none());
        assert!(s.side(v(0.5, 0.1)) > 0.0);
    }
}

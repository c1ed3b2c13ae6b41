//! Fluid particles as a structure of arrays, allocated to a capacity.

use crate::grid::permute;
use crate::math::{Real, Vec2};

/// Per-particle state. All arrays have the same length (the particle count)
/// and are kept in grid-cell order; `id` follows each particle through the
/// reordering.
#[derive(Clone, Debug, Default)]
pub struct Fluid {
    /// Positions, m.
    pub x: Vec<Vec2>,
    /// Velocities, m/s.
    pub v: Vec<Vec2>,
    /// Densities by kernel summation, kg/m² (2D: mass per unit depth per area).
    pub rho: Vec<Real>,
    /// Pressures, Pa (per unit depth: N/m).
    pub p: Vec<Real>,
    /// Stable particle identifiers.
    pub id: Vec<u32>,
    /// Mass of every particle, kg (per metre of depth).
    pub mass: Real,
    /// Most particles allowed (max particles).
    limit: usize,
    next_id: u32,
    scratch_v: Vec<Vec2>,
    scratch_r: Vec<Real>,
    scratch_u: Vec<u32>,
}

impl Fluid {
    pub fn with_capacity(capacity: usize, mass: Real) -> Self {
        Fluid {
            x: Vec::with_capacity(capacity),
            v: Vec::with_capacity(capacity),
            rho: Vec::with_capacity(capacity),
            p: Vec::with_capacity(capacity),
            id: Vec::with_capacity(capacity),
            mass,
            limit: capacity,
            next_id: 0,
            scratch_v: Vec::with_capacity(capacity),
            scratch_r: Vec::with_capacity(capacity),
            scratch_u: Vec::with_capacity(capacity),
        }
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    pub fn capacity(&self) -> usize {
        self.x.capacity()
    }
    /// Most particles allowed.
    pub fn limit(&self) -> usize {
        self.limit
    }

    /// Sets the most particles allowed (not below the count); the arrays
    /// grow once, here, if it exceeds their capacity.
    pub fn set_limit(&mut self, limit: usize) {
        let limit = limit.max(self.len());
        if limit > self.capacity() {
            let more = limit - self.len();
            self.x.reserve_exact(more);
            self.v.reserve_exact(more);
            self.rho.reserve_exact(more);
            self.p.reserve_exact(more);
            self.id.reserve_exact(more);
            self.scratch_v
                .reserve_exact(limit.saturating_sub(self.scratch_v.len()));
            self.scratch_r
                .reserve_exact(limit.saturating_sub(self.scratch_r.len()));
            self.scratch_u
                .reserve_exact(limit.saturating_sub(self.scratch_u.len()));
        }
        self.limit = limit;
    }

    /// Adds a particle; returns false (adding nothing) at the limit.
    pub fn push(&mut self, x: Vec2, v: Vec2, rest_density: Real) -> bool {
        if self.len() >= self.limit {
            return false;
        }
        self.x.push(x);
        self.v.push(v);
        self.rho.push(rest_density);
        self.p.push(0.0);
        self.id.push(self.next_id);
        self.next_id += 1;
        true
    }

    /// Largest particle speed, m/s.
    pub fn max_speed(&self) -> Real {
        crate::math::max_length(&self.v)
    }

    /// Reorders every array by `order` (slot k ← old index `order[k]`).
    pub fn permute(&mut self, order: &[u32]) {
        permute(&mut self.x, &mut self.scratch_v, order);
        permute(&mut self.v, &mut self.scratch_v, order);
        permute(&mut self.rho, &mut self.scratch_r, order);
        permute(&mut self.p, &mut self.scratch_r, order);
        permute(&mut self.id, &mut self.scratch_u, order);
    }

    pub fn bytes(&self) -> usize {
        (self.x.capacity() + self.v.capacity() + self.scratch_v.capacity()) * 8
            + (self.rho.capacity() + self.p.capacity() + self.scratch_r.capacity()) * 4
            + (self.id.capacity() + self.scratch_u.capacity()) * 4
    }
}

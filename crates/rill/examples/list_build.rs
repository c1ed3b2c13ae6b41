//! Micro-benchmark of the neighbour build (`Neighbourhood::build`) on the
//! 10k dam break's block at rest: `cargo run --release -p rill --example
//! list_build [particles] [builds]`. Prints the median over builds of ms
//! per build and ns per list entry (padding included).

use rill::grid::{Grid, GRID_SPLIT};
use rill::kernel::KernelKind;
use rill::neighbourhood::Neighbourhood;
use rill::{Real, Vec2};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(10_000);
    let builds: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(200);
    // The dam break's block, 1.6 m × 2.0 m, on a jittered lattice.
    let dx = (1.6 * 2.0 / n as Real).sqrt();
    let support = 2.4 * dx;
    let (nx, ny) = ((1.6 / dx) as usize, (2.0 / dx) as usize);
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut jitter = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        ((seed >> 40) as Real / (1u64 << 24) as Real - 0.5) * 0.2 * dx
    };
    let mut x = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let p = Vec2::new((i as Real + 0.5) * dx, (j as Real + 0.5) * dx);
            x.push(p + Vec2::new(jitter(), jitter()));
        }
    }
    // Walls: a band three spacings thick below the floor and left of the
    // left wall, as the boundary sampler lays them.
    let mut bx = Vec::new();
    for l in 0..3 {
        let o = -(l as Real + 0.5) * dx;
        for i in 0..(4.0 / dx) as usize {
            bx.push(Vec2::new(-2.0 + (i as Real + 0.5) * dx, o));
        }
        for j in 0..(4.0 / dx) as usize {
            bx.push(Vec2::new(o, (j as Real + 0.5) * dx));
        }
    }
    let (lo, hi) = (Vec2::new(-2.2, -0.2), Vec2::new(2.2, 4.2));
    let mut bgrid = Grid::for_radius(lo, hi, support, GRID_SPLIT);
    bgrid.sort(&bx);
    let bx: Vec<Vec2> = bgrid.order.iter().map(|&k| bx[k as usize]).collect();
    let psi = vec![1000.0 * dx * dx; bx.len()];
    let mut grid = Grid::for_radius(lo, hi, support, GRID_SPLIT);
    grid.sort(&x);
    let x: Vec<Vec2> = grid.order.iter().map(|&k| x[k as usize]).collect();
    let mut nb = Neighbourhood::new(grid);
    let mut rho = vec![0.0; x.len()];
    let (v, bv) = (vec![Vec2::ZERO; x.len()], vec![Vec2::ZERO; bx.len()]);
    let mass = 1000.0 * dx * dx;
    let mut times = Vec::with_capacity(builds);
    for _ in 0..builds {
        let t = Instant::now();
        nb.build(
            KernelKind::CubicSpline,
            support,
            (&x, &v),
            mass,
            (&bx, &bv),
            &bgrid,
            &psi,
            &mut rho,
        );
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(|a, b| a.total_cmp(b));
    let med = times[times.len() / 2];
    let entries = nb.fluid.entries() + nb.boundary.entries();
    println!(
        "{} particles, {} wall particles: {:.3} ms per build (median of {builds}), {} entries ({} fluid pairs), {:.2} ns per entry; rho[0] {}",
        x.len(),
        bx.len(),
        med * 1e3,
        entries,
        nb.fluid.pairs(),
        med * 1e9 / entries as f64,
        rho[x.len() / 2]
    );
}

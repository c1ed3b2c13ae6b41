//! The rigid bodies' columns of `rill run`'s CSV: ten per body, after the
//! scene's own columns.

use rill::measure::bodies as measure;
use rill::World;

/// Column names (each starting with a comma), units in the names:
/// centre of mass, angle, velocity and angular velocity; the submerged
/// fraction of the body's area; the buoyant force (the pressure part of the
/// liquid's force along up) and the drag (the rest of the liquid's force),
/// both averaged over the frame, N per metre of depth.
pub fn header(bodies: usize) -> String {
    let mut s = String::new();
    for k in 0..bodies {
        for c in [
            "x_m",
            "y_m",
            "angle_deg",
            "vx_m_per_s",
            "vy_m_per_s",
            "omega_deg_per_s",
            "submerged_fraction",
            "buoyancy_n_per_m",
            "drag_x_n_per_m",
            "drag_y_n_per_m",
        ] {
            s.push_str(&format!(",body{k}_{c}"));
        }
    }
    s
}

/// The values of [`header`]'s columns now.
pub fn row(w: &World) -> String {
    let mut s = String::new();
    for k in 0..w.bodies().len() {
        let Some(r) = measure::readout(w, k) else {
            continue;
        };
        s.push_str(&format!(
            ",{:.6},{:.6},{:.4},{:.6},{:.6},{:.4},{:.4},{:.4},{:.4},{:.4}",
            r.position.x,
            r.position.y,
            r.angle.to_degrees(),
            r.velocity.x,
            r.velocity.y,
            r.omega.to_degrees(),
            r.submerged_fraction,
            r.buoyancy,
            r.drag.x,
            r.drag.y
        ));
    }
    s
}

/// `n` floating boxes (pine, 500 kg/m³) for the benchmark: a grid of them in
/// the dry part of the first container, to the right of the first block,
/// 4 spacings clear of walls, block and each other, in rows up to 1 m
/// above the floor, the largest that fit
/// (at most 0.2 m × 0.1 m, at least 6 spacings × 4).
pub fn bench_boxes(def: &rill::SceneDef, n: usize) -> Result<Vec<rill::BodyDef>, crate::CliError> {
    if n == 0 {
        return Ok(Vec::new());
    }
    let dx = def.fluid.spacing;
    let c = def.containers[0].vertices();
    let (lo, hi) = c.iter().fold(
        (
            rill::Vec2::new(f32::MAX, f32::MAX),
            rill::Vec2::new(f32::MIN, f32::MIN),
        ),
        |(a, b), p| (a.min(*p), b.max(*p)),
    );
    let x0 = def.blocks.first().map_or(lo.x, |b| b.max[0]) + 4.0 * dx;
    // Rows up to 1 m above the floor: the boxes drop onto it and the wave
    // carries them off.
    let (x1, y0, y1) = (
        hi.x - 4.0 * dx,
        lo.y + 4.0 * dx,
        (hi.y - 4.0 * dx).min(lo.y + 1.0),
    );
    let cols = (n as f32).sqrt().ceil() as usize;
    let rows = n.div_ceil(cols);
    let (cw, rh) = ((x1 - x0) / cols as f32, (y1 - y0) / rows as f32);
    let w = (cw - 4.0 * dx).min(0.2);
    let h = (rh - 4.0 * dx).min(0.1);
    if w < 6.0 * dx || h < 4.0 * dx {
        return Err(crate::CliError::bad_input(format!(
            "--bodies: {n} boxes do not fit beside the block at spacing {dx} m"
        )));
    }
    Ok((0..n)
        .map(|k| {
            let (i, j) = (k % cols, k / cols);
            let p = [x0 + (i as f32 + 0.5) * cw, y0 + (j as f32 + 0.5) * rh];
            rill::BodyDef::boxed(w, h, 500.0, p)
        })
        .collect())
}

//! Regression: the browser worker stepped in pieces sized by the last
//! substep taken (`FrameStats::dt_max`). A piece slightly longer than the
//! next stable substep is split into two half-length ones, so the next
//! piece was half as long, and so on: simulated time collapsed 70× at 10k
//! particles. `World::stable_dt` gives the size of the next substep.

mod common;
use rill::{SolverMethod, World};

fn paced(method: SolverMethod) -> (u32, u32, f64) {
    let mut def = common::scene("dam-break.json");
    def.solver.method = method;
    let mut w = World::new(&def).unwrap();
    for _ in 0..20 {
        w.step_frame();
    }
    let (mut pieces, mut substeps) = (0, 0);
    let t0 = w.time();
    for _ in 0..200 {
        let dt = 0.999 * w.stable_dt().min(def.frame_dt);
        substeps += w.step(dt).unwrap().substeps;
        pieces += 1;
    }
    (pieces, substeps, w.time() - t0)
}

#[test]
fn stepping_by_the_stable_dt_takes_whole_substeps() {
    let (pieces, substeps, t) = paced(SolverMethod::Dfsph);
    // DFSPH's limit depends on velocities only: exactly one substep a piece.
    assert_eq!(substeps, pieces);
    let (pieces_w, substeps_w, t_w) = paced(SolverMethod::Wcsph);
    // WCSPH's force limit uses the accelerations of the step itself, so a
    // piece is occasionally split; never a ratchet.
    assert!(
        substeps_w <= pieces_w + pieces_w / 10,
        "{substeps_w} substeps for {pieces_w} pieces"
    );
    // 200 DFSPH substeps of the dam break at 1,250 particles cover well
    // over a tenth of a second; a ratchet would cover almost nothing.
    assert!(t > 0.1, "200 pieces advanced {t} s");
    assert!(t_w > 0.01, "200 WCSPH pieces advanced {t_w} s");
}

use graspforce::*;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let g = Grasp::load(std::path::Path::new(&path)).unwrap();
    let t = ForceTable::build(&g).unwrap();
    let traj = trajectory::teapot();
    for kind in MethodKind::ALL {
        let mut m = kind.solver(&t);
        let mut sol = Solution::new(&t);
        let (mut maxv, mut sum, mut steps, mut res) = (0.0f64, 0.0, 0, 0.0f64);
        let start = std::time::Instant::now();
        for s in &traj {
            m.solve(&s.w_ext, &mut sol).unwrap();
            sum += sol.sigma;
            steps += sol.steps;
            maxv = maxv.max(sol.cone_violation(&t).0);
            let r = sol.resultant(&t);
            for a in 0..6 {
                res = res.max((r[a] + s.w_ext[a]).abs());
            }
        }
        println!(
            "{kind}: sum sigma {sum:.12} steps {steps} max viol {maxv:e} max resid {res:e} time {:?}",
            start.elapsed()
        );
    }
}

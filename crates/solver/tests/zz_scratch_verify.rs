mod verify_common;
use g3motion_solver::solve_segment;
#[test]
fn dump() {
    let segs = verify_common::dense_curve38(1.0/32.0, 5.0);
    let mut out = Vec::new();
    for l in [57usize, 58, 60, 10, 100] {
        let d = segs[l-1];
        let a = solve_segment(&d).unwrap();
        let v = |x: glam::DVec4| x.to_array().to_vec();
        out.push(serde_json::json!({"l": l, "q": [v(d.q[0]), v(d.q[1])], "u": [v(d.u[0]), v(d.u[1])], "u2": [v(d.u2[0]), v(d.u2[1])], "u3": [v(d.u3[0]), v(d.u3[1])],
          "precision": format!("{:?}", a.precision), "cands": a.candidates.iter().map(|c| serde_json::json!({"u": c.u, "v": c.v, "phi": c.phi, "lambda": c.lambda, "B": c.control_points.iter().map(|b| v(*b)).collect::<Vec<_>>(), "residual": c.residual})).collect::<Vec<_>>()}));
    }
    std::fs::write("/tmp/scr/dump.json", serde_json::to_string(&out).unwrap()).unwrap();
}

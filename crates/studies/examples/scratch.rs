use g3motion_solver::examples::{smooth_motion_project, smooth_motion_raw};
use g3motion_solver::prepare::U3Mode;
use g3motion_solver::quat::from_dquat;
use g3motion_solver::Motion;
use g3motion_studies::rotation_angle;
fn err(m: &Motion, t0: f64, t1: f64, n: usize) -> (f64, f64, f64) {
    let (mut e, mut ea, mut ec) = (0.0f64, 0.0f64, 0.0f64);
    let k = n * 16;
    for j in 0..=k {
        let t = t0 + (t1 - t0) * j as f64 / k as f64;
        let p = m.pose_at_time(t);
        let (q, c) = smooth_motion_raw(t);
        let a = rotation_angle(from_dquat(p.rotation), q[0]);
        e = e.max(a);
        ec = ec.max((p.translation - c[0]).length());
        let s = m.param_at_time(t);
        let l = (s.floor() as usize + 1).min(m.segment_count());
        if m.segments[l - 1].failure.is_none() { ea = ea.max(a); }
    }
    (e, ea, ec)
}
fn main() {
    for &(n, h) in &[(9usize, 0.5), (999, 0.5), (5, 4.0), (10, 2.0), (20, 1.0), (40, 0.5), (80, 0.25), (160, 0.125), (320, 0.0625)] {
        let mut p = smooth_motion_project(n, h, 50.0);
        p.u3_rule = U3Mode::Repair;
        let m = Motion::new(&p).unwrap();
        let adm = m.segments.iter().filter(|s| s.failure.is_none()).count();
        let (e, ea, ec) = err(&m, 0.0, n as f64 * h, n);
        let mut p2 = smooth_motion_project(n, h, 50.0);
        p2.algorithm1 = false;
        for k in &mut p2.keyframes { let s = k.time.unwrap(); k.u3 = Some(smooth_motion_raw(s).0[3].to_array()); }
        let m2 = Motion::new(&p2).unwrap();
        let adm2 = m2.segments.iter().filter(|s| s.failure.is_none()).count();
        let (e2, ea2, ec2) = err(&m2, 0.0, n as f64 * h, n);
        let t0 = std::time::Instant::now(); let _ = Motion::new(&p2).unwrap(); let dt = t0.elapsed();
        println!("n={n} h={h}: repair adm {adm}/{n} err {e:.2e} centre {ec:.2e} | exact adm {adm2} err {e2:.2e} adm-only {ea2:.2e} centre {ec2:.2e} solve {dt:?}");
    }
}

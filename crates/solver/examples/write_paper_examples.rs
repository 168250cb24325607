//! Writes the example projects into `assets/examples/` (run from the repository root:
//! `cargo run -p g3motion-solver --example write_paper_examples`).
//!
//! The paper's Examples 1 and 2 sample curve (38) with its exact derivatives (39) at
//! `s_i = 0..5`; Example 3 is Table 1 and Example 4 is Table 2 of the paper. They use the paper's
//! own estimator and Algorithm 1 settings. Two more are poses and times alone, the first motions
//! anyone keys: a turntable (a constant-speed turn about z, 90° a second) and a door that
//! swings about x while it slides along x (`crate::special`'s planar segments).

use g3motion_solver::examples::curve38;
use g3motion_solver::prepare::U3Mode;
use g3motion_solver::project::{Estimator, Reference};
use g3motion_solver::{Keyframe, Project};
use std::path::Path;

/// The paper's examples are spherical motions: the cuboid sits away from the centre of rotation,
/// so that its centre travels on a sphere (Figs 2–5, right).
const SPHERICAL_OFFSET: [f64; 3] = [2.0, 0.0, 0.0];

fn curve_project(name: &str, gamma: f64, with_u3: bool) -> Project {
    let keyframes = (0..6)
        .map(|i| {
            let d = curve38(i as f64);
            Keyframe {
                time: Some(i as f64),
                q: d[0].to_array(),
                u: Some(d[1].to_array()),
                u2: Some(d[2].to_array()),
                u3: with_u3.then(|| d[3].to_array()),
                c: [0.0; 3],
                f: Some([0.0; 3]),
                f2: Some([0.0; 3]),
                f3: Some([0.0; 3]),
            }
        })
        .collect();
    Project {
        name: name.into(),
        gamma,
        algorithm1: !with_u3,
        u3_rule: U3Mode::Bisector,
        cuboid_offset: SPHERICAL_OFFSET,
        reference: Some(Reference::PaperCurve38),
        estimator: Estimator::PaperLocal,
        keyframes,
        ..Project::default()
    }
}

/// A row of Tables 1 and 2: `Q_i`, `U_i` and, in Table 1, `U_i^[2]`.
type Row = ([f64; 4], [f64; 4], Option<[f64; 4]>);

fn table_project(name: &str, gamma: f64, algorithm1: bool, rows: &[Row]) -> Project {
    let keyframes = rows
        .iter()
        .enumerate()
        .map(|(i, (q, u, u2))| Keyframe {
            time: algorithm1.then_some(i as f64),
            q: *q,
            u: Some(*u),
            u2: *u2,
            u3: None,
            c: [0.0; 3],
            f: Some([0.0; 3]),
            f2: Some([0.0; 3]),
            f3: Some([0.0; 3]),
        })
        .collect();
    Project {
        name: name.into(),
        gamma,
        algorithm1,
        u3_rule: U3Mode::Bisector,
        cuboid_offset: SPHERICAL_OFFSET,
        estimator: Estimator::PaperLocal,
        keyframes,
        ..Project::default()
    }
}

/// Keyframes at `t = 0, 1, .., n - 1` of a turn about the unit `axis` by `deg_per_s` degrees a
/// second, the centre at `centre(t)`: poses and times only.
fn turn_project(name: &str, n: usize, axis: [f64; 3], deg_per_s: f64, centre: impl Fn(f64) -> [f64; 3]) -> Project {
    let keyframes = (0..n)
        .map(|i| {
            let t = i as f64;
            let (s, c) = (0.5 * (deg_per_s * t).to_radians()).sin_cos();
            Keyframe { time: Some(t), ..Keyframe::pose([c, s * axis[0], s * axis[1], s * axis[2]], centre(t)) }
        })
        .collect();
    Project { name: name.into(), cuboid_offset: [1.5, 0.0, 0.0], keyframes, ..Project::default() }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = Path::new("assets/examples");
    std::fs::create_dir_all(dir)?;
    let table1: [Row; 6] = [
        ([0.82045, 0.54697, 0.13674, 0.094782], [-1.5, 2.4, -0.26, -0.18], Some([-1.353, -13.485, 1.500, 0.039])),
        ([0.33602, 0.92828, 0.15154, 0.049157], [-0.45, 0.13, 0.21, -0.023], Some([1.139, -0.787, 0.492, 0.151])),
        ([0.19607, 0.92430, 0.32350, 0.050772], [-0.18, -0.14, 0.51, 0.023], Some([0.174, -0.654, 0.797, 0.065])),
        ([0.10799, 0.72020, 0.68193, 0.068048], [-0.20, -0.80, 0.88, 0.036], Some([-0.180, -2.024, 0.037, -0.059])),
        ([0.0, 0.15760, 0.98498, 0.070594], [-0.19, -1.1, 0.18, -0.029], Some([0.289, 1.450, -1.552, -0.085])),
        ([-0.05841, -0.18604, 0.97933, 0.05368], [-0.06, -0.30, -0.058, -0.03], Some([0.155, 1.255, 0.148, 0.033])),
    ];
    let table2: [Row; 8] = [
        ([0.224851, 0.618311, 0.399232, 0.638551], [0.530909, -0.443629, 0.930039, -0.338856], None),
        ([0.333866, 0.495794, 0.586485, 0.546587], [0.348036, -0.507894, 0.57974, -0.373949], None),
        ([0.464081, 0.227317, 0.776956, 0.359577], [0.13301, -0.370011, 0.140488, -0.241315], None),
        ([0.520945, 0.0580751, 0.812909, 0.253817], [0.0849161, -0.253027, 0.0112832, -0.152529], None),
        ([0.549005, -0.0205116, 0.80963, 0.206571], [0.0769946, -0.197804, -0.0266713, -0.119735], None),
        ([0.6176956, -0.1455922, 0.7632878, 0.1210241], [0.0778027, -0.0841554, -0.0667376, -0.0774288], None),
        ([0.664775, -0.175622, 0.721838, 0.0786243], [0.0781429, -0.0166773, -0.0689334, -0.0650893], None),
        ([0.708952, -0.16732, 0.683796, 0.0425932], [0.0697368, 0.0432317, -0.0581471, -0.05742], None),
    ];
    let projects = [
        ("example1.json", curve_project("Example 1: curve (38), exact data (39)", 1.0, true)),
        ("example2.json", curve_project("Example 2: curve (38), U^[3] by Algorithm 1, gamma = 230", 230.0, false)),
        ("example3.json", table_project("Example 3: Table 1, Algorithm 1, gamma = 1200", 1200.0, true, &table1)),
        ("example4.json", table_project("Example 4: Table 2, U^[2] and U^[3] estimated", 1.0, false, &table2)),
        ("turntable.json", turn_project("Turntable: 90° a second about z", 5, [0.0, 0.0, 1.0], 90.0, |_| [0.0; 3])),
        (
            "door-and-slide.json",
            Project {
                cuboid_offset: [0.0, 0.0, 0.0],
                cuboid_half_extents: [0.05, 0.5, 1.0],
                ..turn_project(
                    "Door and slide: 22.5° a second about x, sliding along x",
                    5,
                    [1.0, 0.0, 0.0],
                    22.5,
                    |t| [0.5 * t, 0.0, 0.0],
                )
            },
        ),
    ];
    for (file, p) in projects {
        let path = dir.join(file);
        std::fs::write(&path, p.to_json()?)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

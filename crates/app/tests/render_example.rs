//! The paper's Example 2 rendered headless (Mesa lavapipe here) to a PNG: the moving cuboid's
//! colour where it projects, the background in the corners, the trajectory's colour on it.
#![allow(clippy::unwrap_used)] // helpers outside #[test] functions unwrap too: this is test code

use g3motion::scene::{SceneOptions, StaticScene};
use g3motion_render::palette;
use g3motion_solver::{Motion, Project};
use std::path::Path;

fn example(n: u32) -> Project {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../assets/examples/example{n}.json"));
    Project::from_json(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn close(a: [u8; 4], b: [f32; 4], tol: f32) -> bool {
    (0..3).all(|i| (a[i] as f32 / 255.0 - b[i]).abs() <= tol)
}

#[test]
fn example2_renders_with_the_cuboid_where_it_projects() {
    let project = example(2);
    let motion = Motion::new(&project).unwrap();
    // Without the keyframe cuboids, which cluster in this example and would hide the moving one.
    let stat = StaticScene::new(&project, &motion, &SceneOptions { keyframes: false, ..SceneOptions::default() });
    let t = 2.5;
    let scene = stat.frame(&motion, t);
    let camera = stat.camera();
    let (w, h) = (640, 400);
    let image = g3motion_render::render_to_image(&scene, &camera, w, h)
        .expect("a wgpu adapter (install mesa-vulkan-drivers and set WGPU_BACKEND=vulkan)");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("example2.png");
    image.save(&out).unwrap();
    // The moving cuboid: its centre in the world, projected.
    let pose = motion.pose_at_time(t);
    let centre = (pose.translation + pose.rotation * glam::DVec3::from_array(project.cuboid_offset)).as_vec3();
    let px = camera.project_to_pixel(centre, w, h).expect("the cuboid is in view");
    let p = image.get_pixel(px.x.round() as u32, px.y.round() as u32).0;
    // Lit orange: red dominates, blue is lowest (the exact value depends on the face's lighting).
    assert!(
        p[0] > p[1] && p[1] > p[2] && p[0] > 120,
        "pixel {p:?} at {px:?} is not the moving cuboid's orange ({out:?})"
    );
    // Background in the corners (the grid does not reach them from this view).
    for (x, y) in [(2, 2), (w - 3, 2)] {
        let c = image.get_pixel(x, y).0;
        assert!(close(c, palette::BACKGROUND, 0.02), "corner ({x}, {y}) {c:?} is not the background");
    }
    // The cuboid centre's trajectory: somewhere along it, its colour.
    let on_curve = (0..=40)
        .filter_map(|i| {
            let pose = motion.pose_at_time(5.0 * i as f64 / 40.0);
            let c = (pose.translation + pose.rotation * glam::DVec3::from_array(project.cuboid_offset)).as_vec3();
            camera.project_to_pixel(c, w, h)
        })
        .filter(|px| {
            let p = image
                .get_pixel(
                    px.x.round().clamp(0.0, (w - 1) as f32) as u32,
                    px.y.round().clamp(0.0, (h - 1) as f32) as u32,
                )
                .0;
            close(p, palette::TRAJECTORY, 0.08)
        })
        .count();
    assert!(on_curve >= 3, "the trajectory's colour found at only {on_curve} of its points");
}

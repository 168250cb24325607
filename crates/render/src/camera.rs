//! A z-up orbit ("turntable") camera.

use glam::{Mat4, Vec2, Vec3, Vec4};

/// Radians of yaw/pitch per pixel of mouse motion in [`OrbitCamera::orbit`].
pub const ORBIT_RADIANS_PER_PX: f32 = 0.008;
/// Pitch is kept this far (radians) away from straight up/down so the view stays well defined.
pub const PITCH_LIMIT: f32 = std::f32::consts::FRAC_PI_2 - 1e-3;
/// Smallest and largest camera distance accepted by [`OrbitCamera::zoom`].
pub const DISTANCE_RANGE: (f32, f32) = (1e-4, 1e7);

/// A camera orbiting a target point in a **right-handed, z-up** world.
///
/// The eye is at `target + distance · (cos pitch cos yaw, cos pitch sin yaw, sin pitch)`:
/// `yaw` is measured in the xy-plane from +x towards +y, `pitch` is the elevation above the
/// xy-plane (positive looks down on the scene). Angles are in radians.
///
/// The projection ([`OrbitCamera::proj`]) is a perspective with **reversed Z and an infinite far
/// plane** in WebGPU clip space: depth is 1 at the near plane ([`OrbitCamera::near`]) and tends
/// to 0 at infinity; clip-space `w` is the view-space distance along the viewing direction. For
/// picking, use [`OrbitCamera::ray_through_pixel`] rather than inverting the matrix at depth 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// Point the camera looks at and orbits around.
    pub target: Vec3,
    /// Distance from the eye to `target` (world units, > 0).
    pub distance: f32,
    /// Azimuth of the eye around `target`, radians from +x towards +y.
    pub yaw: f32,
    /// Elevation of the eye, radians in `-PITCH_LIMIT..=PITCH_LIMIT`.
    pub pitch: f32,
    /// Vertical field of view, radians in `(0, π)`.
    pub fov_y: f32,
}

impl Default for OrbitCamera {
    /// Looks at the origin from 10 units away, from the +x/−y side, 25° above the ground.
    fn default() -> Self {
        Self { target: Vec3::ZERO, distance: 10.0, yaw: -1.0, pitch: 0.45, fov_y: 45f32.to_radians() }
    }
}

impl OrbitCamera {
    /// `true` if all fields are finite, `distance > 0` and `fov_y` is in `(0, π)`.
    pub fn is_valid(&self) -> bool {
        self.target.is_finite()
            && self.distance.is_finite()
            && self.distance > 0.0
            && self.yaw.is_finite()
            && self.pitch.is_finite()
            && self.fov_y.is_finite()
            && self.fov_y > 0.0
            && self.fov_y < std::f32::consts::PI
    }

    /// Unit vector from the target towards the eye.
    pub fn eye_direction(&self) -> Vec3 {
        let pitch = self.pitch.clamp(-PITCH_LIMIT, PITCH_LIMIT);
        let (sp, cp) = pitch.sin_cos();
        let (sy, cy) = self.yaw.sin_cos();
        Vec3::new(cp * cy, cp * sy, sp)
    }

    /// Eye position in world coordinates.
    pub fn eye(&self) -> Vec3 {
        self.target + self.distance * self.eye_direction()
    }

    /// Unit viewing direction (from the eye towards the target).
    pub fn forward(&self) -> Vec3 {
        -self.eye_direction()
    }

    /// Unit vector pointing to the right on screen.
    pub fn right(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        // forward × z, normalised; independent of pitch because pitch is clamped away from ±90°.
        Vec3::new(-sy, cy, 0.0)
    }

    /// Unit vector pointing up on screen.
    pub fn up(&self) -> Vec3 {
        self.right().cross(self.forward())
    }

    /// Near-plane distance: 1/1000 of `distance` (objects closer to the eye are clipped).
    pub fn near(&self) -> f32 {
        (self.distance * 1e-3).max(1e-6)
    }

    /// Orbits by a mouse drag of `(dx_px, dy_px)` pixels (y down): dragging right turns the scene
    /// to the right, dragging down raises the eye. Non-finite input is ignored.
    pub fn orbit(&mut self, dx_px: f32, dy_px: f32) {
        if !(dx_px.is_finite() && dy_px.is_finite()) {
            return;
        }
        self.yaw = (self.yaw - dx_px * ORBIT_RADIANS_PER_PX).rem_euclid(std::f32::consts::TAU);
        self.pitch = (self.pitch + dy_px * ORBIT_RADIANS_PER_PX).clamp(-PITCH_LIMIT, PITCH_LIMIT);
    }

    /// World units covered by one pixel at the target's depth, for a viewport `viewport_height_px`
    /// pixels high.
    pub fn world_per_pixel(&self, viewport_height_px: f32) -> f32 {
        2.0 * self.distance * (0.5 * self.fov_y).tan() / viewport_height_px.max(1.0)
    }

    /// Pans by a mouse drag of `(dx_px, dy_px)` pixels (y down) so that the point under the
    /// cursor at the target's depth follows the cursor. Non-finite input is ignored.
    pub fn pan(&mut self, dx_px: f32, dy_px: f32, viewport_height_px: f32) {
        if !(dx_px.is_finite() && dy_px.is_finite() && viewport_height_px.is_finite()) {
            return;
        }
        let s = self.world_per_pixel(viewport_height_px);
        self.target += (-dx_px * self.right() + dy_px * self.up()) * s;
    }

    /// Zooms by `factor`: the distance is divided by it (`factor > 1` moves closer). The distance
    /// stays within [`DISTANCE_RANGE`]; non-finite or non-positive factors are ignored.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance / factor).clamp(DISTANCE_RANGE.0, DISTANCE_RANGE.1);
        }
    }

    /// Centres the target on the box `min..max` and sets the distance so that the box's bounding
    /// sphere fits the vertical field of view (with 5 % margin; for viewports narrower than they
    /// are tall, zoom out by the inverse aspect ratio). Keeps yaw and pitch. Non-finite or
    /// inverted bounds are ignored.
    pub fn frame_bounds(&mut self, min: Vec3, max: Vec3) {
        if !(min.is_finite() && max.is_finite()) || min.cmpgt(max).any() {
            return;
        }
        let radius = (0.5 * (max - min).length()).max(1e-3);
        self.target = 0.5 * (min + max);
        let half_fov = 0.5 * self.fov_y.clamp(1e-3, std::f32::consts::PI - 1e-3);
        self.distance = (1.05 * radius / half_fov.sin()).clamp(DISTANCE_RANGE.0, DISTANCE_RANGE.1);
    }

    /// View matrix: world → right-handed view space (x right, y up, looking down −z).
    pub fn view(&self) -> Mat4 {
        let eye = self.eye();
        let f = self.forward();
        let r = self.right();
        let u = r.cross(f);
        Mat4::from_cols(
            Vec4::new(r.x, u.x, -f.x, 0.0),
            Vec4::new(r.y, u.y, -f.y, 0.0),
            Vec4::new(r.z, u.z, -f.z, 0.0),
            Vec4::new(-r.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
        )
    }

    /// Projection matrix (reversed Z, infinite far plane, WebGPU depth range 0..1) for the given
    /// width/height aspect ratio.
    pub fn proj(&self, aspect: f32) -> Mat4 {
        let f = 1.0 / (0.5 * self.fov_y).tan();
        let aspect = if aspect.is_finite() && aspect > 0.0 { aspect } else { 1.0 };
        Mat4::from_cols(
            Vec4::new(f / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, f, 0.0, 0.0),
            Vec4::new(0.0, 0.0, 0.0, -1.0),
            Vec4::new(0.0, 0.0, self.near(), 0.0),
        )
    }

    /// `proj(aspect) * view()`: world → clip space.
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        self.proj(aspect) * self.view()
    }

    /// Projects a world point to pixel coordinates of a `width × height` image (origin at the
    /// top-left corner, y down, pixel `(i, j)` covers `i..i+1, j..j+1`), or `None` if the point
    /// is not in front of the near plane.
    pub fn project_to_pixel(&self, point: Vec3, width: u32, height: u32) -> Option<Vec2> {
        let (w, h) = (width.max(1) as f32, height.max(1) as f32);
        let clip = self.view_proj(w / h) * point.extend(1.0);
        if !clip.is_finite() || clip.w < self.near() {
            return None;
        }
        let ndc = clip.truncate().truncate() / clip.w;
        Some(Vec2::new((ndc.x * 0.5 + 0.5) * w, (0.5 - ndc.y * 0.5) * h))
    }

    /// The ray through a pixel position (same convention as [`Self::project_to_pixel`]):
    /// returns `(origin, unit direction)` with the origin at the eye.
    pub fn ray_through_pixel(&self, pixel: Vec2, width: u32, height: u32) -> (Vec3, Vec3) {
        let (w, h) = (width.max(1) as f32, height.max(1) as f32);
        let ndc_x = 2.0 * pixel.x / w - 1.0;
        let ndc_y = 1.0 - 2.0 * pixel.y / h;
        let t = (0.5 * self.fov_y).tan();
        let dir = self.forward() + self.right() * (ndc_x * t * w / h) + self.up() * (ndc_y * t);
        (self.eye(), dir.normalize_or_zero())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_centre() {
        let cam = OrbitCamera { target: Vec3::new(1.0, 2.0, 0.5), ..Default::default() };
        let p = cam.project_to_pixel(cam.target, 640, 480).unwrap();
        assert!((p - Vec2::new(320.0, 240.0)).length() < 1e-3, "{p}");
    }

    #[test]
    fn view_is_right_handed_z_up() {
        let cam = OrbitCamera::default();
        // z axis points up on screen, the eye is above the ground.
        let a = cam.project_to_pixel(Vec3::ZERO, 100, 100).unwrap();
        let b = cam.project_to_pixel(Vec3::Z, 100, 100).unwrap();
        assert!(b.y < a.y);
        assert!(cam.eye().z > 0.0);
        let r = cam.right();
        assert!((r.cross(cam.up()) + cam.forward()).length() < 1e-5);
    }

    #[test]
    fn reversed_depth() {
        let cam = OrbitCamera::default();
        let vp = cam.view_proj(1.0);
        let near = vp * (cam.eye() + cam.forward() * cam.near()).extend(1.0);
        let far = vp * (cam.eye() + cam.forward() * 1e6).extend(1.0);
        assert!((near.z / near.w - 1.0).abs() < 1e-4);
        assert!(far.z / far.w < 1e-6);
    }

    #[test]
    fn ray_matches_projection() {
        let cam = OrbitCamera { yaw: 0.7, pitch: 0.3, ..Default::default() };
        let p = Vec3::new(0.3, -1.2, 0.8);
        let px = cam.project_to_pixel(p, 800, 600).unwrap();
        let (o, d) = cam.ray_through_pixel(px, 800, 600);
        let to_p = (p - o).normalize();
        assert!(to_p.dot(d) > 1.0 - 1e-5);
    }

    #[test]
    fn controls() {
        let mut cam = OrbitCamera::default();
        cam.orbit(0.0, 1e6);
        assert!(cam.pitch <= PITCH_LIMIT);
        cam.zoom(2.0);
        assert!((cam.distance - 5.0).abs() < 1e-5);
        cam.zoom(f32::NAN);
        cam.zoom(-1.0);
        assert!((cam.distance - 5.0).abs() < 1e-5);
        let before = cam.target;
        cam.pan(10.0, 0.0, 100.0);
        assert!((cam.target - before).dot(cam.right()) < 0.0);
        cam.frame_bounds(Vec3::splat(-1.0), Vec3::splat(1.0));
        assert_eq!(cam.target, Vec3::ZERO);
        assert!(cam.is_valid());
        cam.frame_bounds(Vec3::NAN, Vec3::ONE);
        assert!(cam.is_valid());
    }
}

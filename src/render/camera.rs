//! Cameras: an orbit camera for the 3D viewport, a pan-and-zoom view of UV space.

use glam::{Mat4, Vec3};

/// Orbits `target` at `distance`; yaw about the world's y axis, pitch above the horizon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    pub target: Vec3,
    pub distance: f32,
    pub yaw: f32,
    pub pitch: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
}

impl OrbitCamera {
    /// A camera that frames the bounding box `min`–`max` from the front and a little above.
    pub fn framing(min: Vec3, max: Vec3) -> Self {
        let fov_y = 40f32.to_radians();
        let radius = (0.5 * (max - min).length()).max(1e-6);
        Self {
            target: 0.5 * (min + max),
            distance: radius / (0.5 * fov_y).sin() * 1.05,
            yaw: 0.6,
            pitch: 0.35,
            fov_y,
        }
    }

    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cp * sy, sp, cp * cy)
    }

    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye(), self.target, Vec3::Y)
    }

    pub fn projection(&self, aspect: f32) -> Mat4 {
        let near = self.distance * 0.01;
        let far = self.distance * 10.0;
        Mat4::perspective_rh(self.fov_y, aspect.max(1e-3), near, far)
    }

    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// Turns by a drag of (dx, dy) pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * 0.01;
        self.pitch = (self.pitch + dy * 0.01).clamp(-1.55, 1.55);
    }

    /// Moves the target in the view plane by a drag of (dx, dy) pixels in a view `height` tall.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        let view = self.view();
        let right = Vec3::new(view.x_axis.x, view.y_axis.x, view.z_axis.x);
        let up = Vec3::new(view.x_axis.y, view.y_axis.y, view.z_axis.y);
        let per_pixel = 2.0 * self.distance * (0.5 * self.fov_y).tan() / height.max(1.0);
        self.target += (-dx * right + dy * up) * per_pixel;
    }

    /// Zooms by `factor` (> 1 moves closer).
    pub fn zoom(&mut self, factor: f32) {
        self.distance = (self.distance / factor.max(1e-3)).max(1e-6);
    }

    /// The world-space ray through pixel (x, y) of a `width` × `height` view.
    pub fn ray(&self, x: f32, y: f32, width: f32, height: f32) -> (Vec3, Vec3) {
        let ndc_x = 2.0 * x / width - 1.0;
        let ndc_y = 1.0 - 2.0 * y / height;
        let inverse = self.view_proj(width / height).inverse();
        let near = inverse.project_point3(Vec3::new(ndc_x, ndc_y, 0.0));
        let far = inverse.project_point3(Vec3::new(ndc_x, ndc_y, 1.0));
        (near, (far - near).normalize())
    }
}

/// A view of UV space: `center` in the middle, `half_height` UV units from the middle to the
/// top edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvCamera {
    pub center: glam::Vec2,
    pub half_height: f32,
}

impl Default for UvCamera {
    /// The unit square with a small border.
    fn default() -> Self {
        Self {
            center: glam::Vec2::splat(0.5),
            half_height: 0.56,
        }
    }
}

impl UvCamera {
    /// A view that shows the box `min`–`max` (and the unit square) whole in a view of `aspect`.
    pub fn framing(min: glam::Vec2, max: glam::Vec2, aspect: f32) -> Self {
        let (min, max) = (min.min(glam::Vec2::ZERO), max.max(glam::Vec2::ONE));
        let size = max - min;
        let half_height = 0.5 * size.y.max(size.x / aspect.max(1e-3)) * 1.06;
        Self {
            center: 0.5 * (min + max),
            half_height: half_height.max(1e-6),
        }
    }

    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let h = self.half_height;
        let w = h * aspect;
        Mat4::orthographic_rh(
            self.center.x - w,
            self.center.x + w,
            self.center.y - h,
            self.center.y + h,
            -1.0,
            1.0,
        )
    }

    /// The UV point under pixel (x, y) of a `width` × `height` view.
    pub fn uv_at(&self, x: f32, y: f32, width: f32, height: f32) -> glam::Vec2 {
        let per_pixel = 2.0 * self.half_height / height.max(1.0);
        self.center + glam::Vec2::new(x - 0.5 * width, 0.5 * height - y) * per_pixel
    }

    /// Pans by a drag of (dx, dy) pixels in a view `height` tall.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        let per_pixel = 2.0 * self.half_height / height.max(1.0);
        self.center += glam::Vec2::new(-dx, dy) * per_pixel;
    }

    /// Zooms by `factor` (> 1 magnifies) keeping the UV point `anchor` where it is.
    pub fn zoom_at(&mut self, factor: f32, anchor: glam::Vec2) {
        let factor = factor.max(1e-3);
        self.center = anchor + (self.center - anchor) / factor;
        self.half_height = (self.half_height / factor).max(1e-6);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_through_the_centre_hits_the_target() {
        let camera = OrbitCamera::framing(Vec3::splat(-1.0), Vec3::splat(1.0));
        let (origin, direction) = camera.ray(50.0, 40.0, 100.0, 80.0);
        let closest = origin + direction * (camera.target - origin).dot(direction);
        assert!((closest - camera.target).length() < 1e-3);
    }

    #[test]
    fn uv_zoom_keeps_the_anchor() {
        let mut camera = UvCamera::default();
        let before = camera.uv_at(30.0, 20.0, 200.0, 100.0);
        camera.zoom_at(2.0, before);
        let after = camera.uv_at(30.0, 20.0, 200.0, 100.0);
        assert!((before - after).length() < 1e-5);
    }
}

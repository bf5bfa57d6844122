//! Cameras: a free orbit around a point, and following a fish (the paper's two modes).

use glam::{Mat4, Vec3};
use shoal_runtime::World;

/// Where the eye is and what it looks at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub eye: Vec3,
    /// Point looked at.
    pub target: Vec3,
    /// Vertical field of view in radians.
    pub fov_y: f32,
}

impl Camera {
    /// Orbit: `yaw` and `pitch` in radians around `target`, at `distance`.
    #[must_use]
    pub fn orbit(target: Vec3, yaw: f32, pitch: f32, distance: f32) -> Self {
        let dir = Vec3::new(
            yaw.cos() * pitch.cos(),
            pitch.sin(),
            yaw.sin() * pitch.cos(),
        );
        Self {
            eye: target + dir * distance,
            target,
            fov_y: 50_f32.to_radians(),
        }
    }

    /// A three-quarter view of the whole tank.
    #[must_use]
    pub fn overview(world: &World) -> Self {
        let (lo, hi) = (world.tank.min, world.tank.max);
        let centre = (lo + hi) * 0.5;
        let reach = (hi - lo).length();
        Self::orbit(centre, 0.9, 0.32, reach * 0.5)
    }

    /// Behind and a little above fish `fish`, looking where it swims.
    #[must_use]
    pub fn follow(world: &World, fish: usize, distance: f32) -> Self {
        let pos = world.fish.pos(fish);
        let heading = world.fish.vel(fish).try_normalize().unwrap_or(Vec3::X);
        Self {
            eye: pos - heading * distance
                + heading.cross(Vec3::Y).normalize_or(Vec3::Z) * distance * 0.6
                + Vec3::Y * distance * 0.3,
            target: pos + heading * distance * 0.5,
            fov_y: 55_f32.to_radians(),
        }
    }

    /// The view-projection matrix for a viewport of `aspect` = width / height.
    #[must_use]
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let up = if (self.target - self.eye).normalize_or_zero().abs().y > 0.99 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        perspective(self.fov_y, aspect.max(1e-3), 0.1, 1000.0) * look_at(self.eye, self.target, up)
    }

    /// The pixel a world point lands on in a `width` × `height` image, if in front.
    #[must_use]
    pub fn project(&self, p: Vec3, width: u32, height: u32) -> Option<(f32, f32)> {
        #[expect(clippy::cast_precision_loss, reason = "image sizes")]
        let (w, h) = (width as f32, height as f32);
        let clip = self.view_proj(w / h) * p.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(((ndc.x * 0.5 + 0.5) * w, (0.5 - ndc.y * 0.5) * h))
    }
}

/// Right-handed perspective with depth in [0, 1], as wgpu expects (glam 0.34 has none).
fn perspective(fov_y: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let f = 1.0 / (fov_y / 2.0).tan();
    let r = far / (near - far);
    Mat4::from_cols(
        glam::Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        glam::Vec4::new(0.0, f, 0.0, 0.0),
        glam::Vec4::new(0.0, 0.0, r, -1.0),
        glam::Vec4::new(0.0, 0.0, r * near, 0.0),
    )
}

/// Right-handed view matrix looking from `eye` at `target`.
fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Mat4 {
    let f = (target - eye).normalize_or(Vec3::NEG_Z);
    let s = f.cross(up).normalize_or(Vec3::X);
    let u = s.cross(f);
    Mat4::from_cols(
        glam::Vec4::new(s.x, u.x, -f.x, 0.0),
        glam::Vec4::new(s.y, u.y, -f.y, 0.0),
        glam::Vec4::new(s.z, u.z, -f.z, 0.0),
        glam::Vec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_target_projects_to_the_centre_and_things_behind_are_culled() {
        let cam = Camera::orbit(Vec3::new(1.0, 2.0, 3.0), 0.4, 0.3, 10.0);
        let (x, y) = cam.project(cam.target, 200, 100).expect("in front");
        assert!(
            (x - 100.0).abs() < 1e-3 && (y - 50.0).abs() < 1e-3,
            "{x},{y}"
        );
        let behind = cam.eye + (cam.eye - cam.target);
        assert!(cam.project(behind, 200, 100).is_none());
        // Up in the world is up on screen.
        let (_, y_up) = cam
            .project(cam.target + Vec3::Y, 200, 100)
            .expect("in front");
        assert!(y_up < 50.0);
    }
}

//! Camera controls of the viewer, pure (no window): orbit about a target
//! (drag), pan (drag with the other button), zoom (wheel), and fly mode
//! (WASD + mouse look). Starts from, and resets to, the scene's camera.

use crate::scene::{Camera, Scene};
use glam::Vec3;

/// The centre of the scene's bounds: what the orbit starts about.
pub fn scene_centre(scene: &Scene) -> Vec3 {
    let points = scene.objects.iter().flat_map(|o| o.world_positions());
    let (lo, hi) = points.fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| (lo.min(p), hi.max(p)));
    (lo + hi) / 2.0
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Orbit,
    Fly,
}

#[derive(Debug, Clone)]
pub struct Controls {
    start: Camera,
    start_target: Vec3,
    pub mode: Mode,
    pub camera: Camera,
    /// The orbit centre.
    pub target: Vec3,
}

/// Radians per pixel of drag.
const TURN: f32 = 0.005;

impl Controls {
    /// Orbit about the point of the view axis nearest `centre` (the scene's
    /// bounds centre).
    pub fn new(camera: Camera, centre: Vec3) -> Controls {
        let dir = camera.direction.normalize();
        let target = camera.position + dir * (centre - camera.position).dot(dir).max(0.1);
        Controls { start: camera, start_target: target, mode: Mode::Orbit, camera, target }
    }

    pub fn reset(&mut self) {
        self.camera = self.start;
        self.target = self.start_target;
        self.mode = Mode::Orbit;
    }

    pub fn toggle_mode(&mut self) {
        self.mode = match self.mode {
            Mode::Orbit => Mode::Fly,
            Mode::Fly => {
                // Orbit again about the point now in front at the old distance.
                let d = (self.target - self.camera.position).length();
                self.target = self.camera.position + self.camera.direction.normalize() * d;
                Mode::Orbit
            }
        };
    }

    fn basis(&self) -> (Vec3, Vec3, Vec3) {
        let forward = self.camera.direction.normalize();
        let right = forward.cross(self.camera.up).normalize();
        let up = right.cross(forward);
        (forward, right, up)
    }

    /// Turn a direction by yaw about world up and pitch about `right`,
    /// keeping it off the poles.
    fn turned(&self, v: Vec3, dx: f32, dy: f32) -> Vec3 {
        let up = self.camera.up.normalize();
        let (_, right, _) = self.basis();
        let yawed = glam::Quat::from_axis_angle(up, -dx * TURN) * v;
        let pitched = glam::Quat::from_axis_angle(right, -dy * TURN) * yawed;
        if pitched.normalize().dot(up).abs() < 0.99 {
            pitched
        } else {
            yawed
        }
    }

    /// Primary drag: orbit the eye about the target, or look around in fly mode.
    pub fn drag(&mut self, dx: f32, dy: f32) {
        match self.mode {
            Mode::Orbit => {
                let offset = self.turned(self.camera.position - self.target, dx, dy);
                self.camera.position = self.target + offset;
                self.camera.direction = (-offset).normalize();
            }
            Mode::Fly => self.camera.direction = self.turned(self.camera.direction, dx, dy).normalize(),
        }
    }

    /// Secondary drag: move eye and target together in the view plane.
    pub fn pan(&mut self, dx: f32, dy: f32) {
        let (_, right, up) = self.basis();
        let scale = (self.target - self.camera.position).length() * 0.002;
        let shift = (-right * dx + up * dy) * scale;
        self.camera.position += shift;
        self.target += shift;
    }

    /// Wheel: move towards the target by 10% a step (orbit), or forward.
    pub fn zoom(&mut self, steps: f32) {
        let (forward, _, _) = self.basis();
        match self.mode {
            Mode::Orbit => {
                let d = (self.target - self.camera.position).length();
                let nd = (d * 0.9f32.powf(steps)).max(1e-3);
                self.camera.position = self.target - forward * nd;
            }
            Mode::Fly => self.camera.position += forward * steps * 0.05,
        }
    }

    /// Fly: move by (right, up, forward) metres.
    pub fn fly(&mut self, right: f32, up: f32, forward: f32) {
        let (f, r, u) = self.basis();
        self.camera.position += r * right + u * up + f * forward;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::cornell::cornell_box;

    fn controls() -> Controls {
        Controls::new(cornell_box().camera, Vec3::new(0.278, 0.274, 0.279))
    }

    #[test]
    fn orbiting_keeps_the_distance_and_looks_at_the_target() {
        let mut c = controls();
        let d0 = (c.camera.position - c.target).length();
        c.drag(120.0, -40.0);
        let d1 = (c.camera.position - c.target).length();
        assert!((d0 - d1).abs() < 1e-5);
        let towards = (c.target - c.camera.position).normalize();
        assert!(towards.dot(c.camera.direction.normalize()) > 0.99999);
    }

    #[test]
    fn panning_moves_eye_and_target_together_and_zoom_only_the_distance() {
        let mut c = controls();
        let offset = c.camera.position - c.target;
        c.pan(30.0, 10.0);
        assert!((c.camera.position - c.target - offset).length() < 1e-6);
        let dir = c.camera.direction;
        c.zoom(2.0);
        assert!(((c.camera.position - c.target).length() - offset.length() * 0.81).abs() < 1e-5);
        assert_eq!(c.camera.direction, dir);
    }

    #[test]
    fn reset_restores_the_scene_camera() {
        let mut c = controls();
        c.toggle_mode();
        c.fly(0.1, 0.0, 0.2);
        c.drag(10.0, 10.0);
        c.reset();
        assert_eq!(c.camera, cornell_box().camera);
        assert_eq!(c.mode, Mode::Orbit);
    }

    #[test]
    fn fly_mode_looks_around_without_moving() {
        let mut c = controls();
        c.toggle_mode();
        let p = c.camera.position;
        c.drag(50.0, 0.0);
        assert_eq!(c.camera.position, p);
        assert!(c.camera.direction.dot(cornell_box().camera.direction) < 0.99);
    }
}

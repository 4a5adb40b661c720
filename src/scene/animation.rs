//! Node animation (lecture section 34's scene tree, whose local transforms
//! change with time): glTF 2.0 keyframe channels that target a node's
//! translation, rotation or scale, interpolated exactly as the glTF 2.0
//! specification's Appendix C defines it:
//!
//! - `STEP`: the value of the last key at or before t;
//! - `LINEAR`: linear interpolation, and for rotations the spherical one
//!   (slerp along the shorter arc: the second quaternion negated when the
//!   two lie in opposite hemispheres; normalised);
//! - `CUBICSPLINE`: each key holds (in-tangent, value, out-tangent); between
//!   keys k and k+1, with t_d = t_{k+1} - t_k and s = (t - t_k) / t_d, the
//!   cubic Hermite p(s) = (2s³ - 3s² + 1) v_k + t_d (s³ - 2s² + s) b_k +
//!   (-2s³ + 3s²) v_{k+1} + t_d (s³ - s²) a_{k+1}, where b_k is key k's
//!   out-tangent and a_{k+1} key k+1's in-tangent; rotations normalised.
//!
//! Before the first key a channel holds the first key's value, after the
//! last the last's. Morph-target `weights` channels are not played (nor
//! are skins: umbra draws skinned and morphed meshes in their bind pose).
//!
//! A [`SceneAnimation`] poses a scene: the walked node entries (parents
//! before children) with their rest local transforms, the channels over
//! them, and the objects each entry places; [`SceneAnimation::pose`] gives
//! the objects' world transforms at a time. Every channel of every
//! animation in the file plays at once, on one clock; where two target the
//! same property of a node, the later one wins.
//!
//! Oracle: the tests below (each interpolation at and between keys against
//! hand-computed values, the Hermite basis, slerp across hemispheres, a
//! posed hierarchy against the composed matrices), and tests/animation.rs
//! (the project's animated cube loaded and played in the viewer).

use glam::{Mat4, Quat, Vec3, Vec4};
use std::collections::HashMap;

/// What a channel drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Property {
    Translation,
    Rotation,
    Scale,
}

/// How a channel interpolates between keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    Step,
    Linear,
    CubicSpline,
}

/// One keyframe channel: key times (seconds, increasing) and values
/// (xyz for translation and scale, xyzw for rotation), three per key for a
/// cubic spline (in-tangent, value, out-tangent), one otherwise.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// The animated node's id (see [`PoseNode::id`]).
    pub node: usize,
    pub property: Property,
    pub interpolation: Interpolation,
    times: Vec<f32>,
    values: Vec<Vec4>,
}

impl Channel {
    /// A channel, checked: at least one key, times finite and strictly
    /// increasing, as many values as the interpolation needs, all finite.
    /// The error says what is wrong (the caller names the channel).
    pub fn new(
        node: usize,
        property: Property,
        interpolation: Interpolation,
        times: Vec<f32>,
        values: Vec<Vec4>,
    ) -> Result<Channel, String> {
        if times.is_empty() {
            return Err("has no keyframes".into());
        }
        if let Some(t) = times.iter().find(|t| !t.is_finite()) {
            return Err(format!("has a non-finite key time ({t})"));
        }
        if let Some(k) = times.windows(2).position(|w| w[1] <= w[0]) {
            return Err(format!(
                "its key times must increase strictly: key {} at {} s follows {} s",
                k + 1,
                times[k + 1],
                times[k]
            ));
        }
        let per_key = if interpolation == Interpolation::CubicSpline { 3 } else { 1 };
        if values.len() != per_key * times.len() {
            let what = if per_key == 3 { " (in-tangent, value, out-tangent for each)" } else { "" };
            return Err(format!(
                "has {} output values for {} key times; {interpolation:?} needs {}{what}",
                values.len(),
                times.len(),
                per_key * times.len()
            ));
        }
        if !values.iter().all(|v| v.is_finite()) {
            return Err("has non-finite output values".into());
        }
        Ok(Channel { node, property, interpolation, times, values })
    }

    /// The last key's time.
    pub fn end(&self) -> f32 {
        *self.times.last().expect("a channel has a key")
    }

    /// Key k's value (the middle of a cubic spline's triple).
    fn value(&self, k: usize) -> Vec4 {
        match self.interpolation {
            Interpolation::CubicSpline => self.values[3 * k + 1],
            _ => self.values[k],
        }
    }

    /// The channel's value at time `t` (clamped to its keys).
    pub fn sample(&self, t: f32) -> Vec4 {
        let last = self.times.len() - 1;
        // The first key after t.
        let next = self.times.partition_point(|&k| k <= t);
        let v = if next == 0 {
            self.value(0)
        } else if next > last {
            self.value(last)
        } else {
            let k = next - 1;
            let (t0, t1) = (self.times[k], self.times[next]);
            let s = (t - t0) / (t1 - t0);
            match self.interpolation {
                Interpolation::Step => self.value(k),
                Interpolation::Linear if self.property == Property::Rotation => {
                    slerp(self.value(k), self.value(next), s)
                }
                Interpolation::Linear => self.value(k).lerp(self.value(next), s),
                Interpolation::CubicSpline => {
                    let td = t1 - t0;
                    let (s2, s3) = (s * s, s * s * s);
                    let out_tangent = self.values[3 * k + 2];
                    let in_tangent = self.values[3 * next];
                    (2.0 * s3 - 3.0 * s2 + 1.0) * self.value(k)
                        + td * (s3 - 2.0 * s2 + s) * out_tangent
                        + (-2.0 * s3 + 3.0 * s2) * self.value(next)
                        + td * (s3 - s2) * in_tangent
                }
            }
        };
        match self.property {
            Property::Rotation => v.normalize_or(Vec4::W),
            _ => v,
        }
    }
}

/// Appendix C's slerp of unit quaternions (xyzw) along the shorter arc,
/// linear (then normalised) where they nearly coincide.
pub fn slerp(a: Vec4, b: Vec4, s: f32) -> Vec4 {
    let (a, b) = (a.normalize_or(Vec4::W), b.normalize_or(Vec4::W));
    let mut d = a.dot(b);
    let b = if d < 0.0 {
        d = -d;
        -b
    } else {
        b
    };
    if d > 0.9995 {
        return a.lerp(b, s).normalize();
    }
    let theta0 = d.min(1.0).acos();
    let theta = s * theta0;
    let (sin_theta, sin_theta0) = (theta.sin(), theta0.sin());
    let sa = theta.cos() - d * sin_theta / sin_theta0;
    let sb = sin_theta / sin_theta0;
    (sa * a + sb * b).normalize()
}

/// A local transform as translation, rotation and scale (T · R · S).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trs {
    pub translation: Vec3,
    pub rotation: Quat,
    pub scale: Vec3,
}

impl Trs {
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }
}

/// What a posed entry's parent is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Parent {
    /// An earlier entry of [`SceneAnimation::nodes`].
    Entry(usize),
    /// Nothing animated: a fixed world transform (the placement of the
    /// file, identity for a file loaded alone).
    Fixed(Mat4),
}

/// One walked node entry (a glTF node reached along one path).
#[derive(Debug, Clone, PartialEq)]
pub struct PoseNode {
    /// The node's id, which channels target: its glTF index plus the
    /// offset of its file among the scene's animated files.
    pub id: usize,
    pub parent: Parent,
    /// Its rest local transform.
    pub local: Mat4,
    /// Its rest TRS, for the nodes channels target (the glTF
    /// specification forbids a `matrix` on them).
    pub rest: Option<Trs>,
    /// The objects it places directly (indices into `Scene::objects`),
    /// each at the node's world transform. Objects of a mirroring node,
    /// whose mesh the loader baked, are left out: they stay in their rest
    /// pose.
    pub objects: Vec<usize>,
}

/// A scene's node animation: see the module doc.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SceneAnimation {
    pub nodes: Vec<PoseNode>,
    pub channels: Vec<Channel>,
    /// How many node ids are in use (the next file's offset).
    pub ids: usize,
}

impl SceneAnimation {
    /// The longest channel's end: the viewer loops over it.
    pub fn duration(&self) -> f32 {
        self.channels.iter().map(Channel::end).fold(0.0, f32::max)
    }

    /// The same animation under `transform` with its object indices
    /// shifted by `object_offset` (a glTF file placed by a scene file).
    pub fn placed(mut self, transform: Mat4, object_offset: usize) -> SceneAnimation {
        for n in &mut self.nodes {
            if let Parent::Fixed(m) = n.parent {
                n.parent = Parent::Fixed(transform * m);
            }
            for o in &mut n.objects {
                *o += object_offset;
            }
        }
        self
    }

    /// Append `other` (another file's animation, already placed).
    pub fn append(&mut self, other: SceneAnimation) {
        let (entries, ids) = (self.nodes.len(), self.ids);
        self.nodes.extend(other.nodes.into_iter().map(|n| PoseNode {
            id: n.id + ids,
            parent: match n.parent {
                Parent::Entry(e) => Parent::Entry(e + entries),
                fixed => fixed,
            },
            ..n
        }));
        self.channels.extend(other.channels.into_iter().map(|c| Channel { node: c.node + ids, ..c }));
        self.ids += other.ids;
    }

    /// The world transform at time `t` (seconds, clamped to each channel's
    /// keys) of every object an animated node or one of its descendants
    /// places. A pose that scales an object to nothing gives it the zero
    /// matrix (nothing is drawn); one that mirrors it (a negative scale)
    /// keeps its winding, so it is drawn inside out.
    pub fn pose(&self, t: f32) -> Vec<(usize, Mat4)> {
        let rests: HashMap<usize, Trs> = self.nodes.iter().filter_map(|n| Some((n.id, n.rest?))).collect();
        let mut animated: HashMap<usize, Trs> = HashMap::new();
        for c in &self.channels {
            let Some(&rest) = rests.get(&c.node) else { continue };
            let trs = animated.entry(c.node).or_insert(rest);
            let v = c.sample(t);
            match c.property {
                Property::Translation => trs.translation = v.truncate(),
                Property::Rotation => trs.rotation = Quat::from_vec4(v),
                Property::Scale => trs.scale = v.truncate(),
            }
        }
        let mut world = Vec::with_capacity(self.nodes.len());
        let mut moved = Vec::with_capacity(self.nodes.len());
        let mut out = Vec::new();
        for n in &self.nodes {
            let (parent, parent_moved) = match n.parent {
                Parent::Entry(e) => (world[e], moved[e]),
                Parent::Fixed(m) => (m, false),
            };
            let own = animated.get(&n.id);
            let w = parent * own.map_or(n.local, Trs::matrix);
            let m = parent_moved || own.is_some();
            if m {
                let degenerate = !w.is_finite() || w.determinant().abs() < 1e-30;
                out.extend(n.objects.iter().map(|&o| (o, if degenerate { Mat4::ZERO } else { w })));
            }
            world.push(w);
            moved.push(m);
        }
        out
    }
}

impl super::Scene {
    /// Add a placed file's animation (None: nothing) to the scene's.
    pub fn add_animation(&mut self, animation: Option<SceneAnimation>) {
        let Some(animation) = animation else { return };
        let mut all = self.animation.take().map(|a| (*a).clone()).unwrap_or_default();
        all.append(animation);
        self.animation = Some(std::sync::Arc::new(all));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec4, b: Vec4) -> bool {
        (a - b).abs().max_element() < 1e-5
    }

    fn v(x: f32) -> Vec4 {
        Vec4::new(x, 2.0 * x, -x, 0.0)
    }

    fn channel(interpolation: Interpolation, property: Property, times: &[f32], values: &[Vec4]) -> Channel {
        Channel::new(0, property, interpolation, times.to_vec(), values.to_vec()).unwrap()
    }

    #[test]
    fn step_holds_each_key_until_the_next_and_clamps_outside() {
        let c = channel(Interpolation::Step, Property::Translation, &[1.0, 2.0, 4.0], &[v(1.0), v(5.0), v(-3.0)]);
        for (t, want) in [(0.0, 1.0), (1.0, 1.0), (1.99, 1.0), (2.0, 5.0), (3.9, 5.0), (4.0, -3.0), (9.0, -3.0)] {
            assert!(close(c.sample(t), v(want)), "t = {t}: {}", c.sample(t));
        }
    }

    #[test]
    fn linear_interpolates_between_keys_and_clamps_outside() {
        let c = channel(Interpolation::Linear, Property::Scale, &[1.0, 2.0, 4.0], &[v(1.0), v(5.0), v(-3.0)]);
        // At keys, a quarter and half way, and outside.
        for (t, want) in [(-1.0, 1.0), (1.0, 1.0), (1.25, 2.0), (2.0, 5.0), (3.0, 1.0), (3.5, -1.0), (5.0, -3.0)] {
            assert!(close(c.sample(t), v(want)), "t = {t}: {}", c.sample(t));
        }
    }

    #[test]
    fn linear_rotation_is_slerp_with_constant_angular_speed() {
        // 0° to 90° about z: at a third of the interval, 30°.
        let a = Quat::IDENTITY;
        let b = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
        let c = channel(Interpolation::Linear, Property::Rotation, &[0.0, 3.0], &[Vec4::from(a), Vec4::from(b)]);
        let want = Vec4::from(Quat::from_rotation_z(std::f32::consts::FRAC_PI_6));
        assert!(close(c.sample(1.0), want), "{}", c.sample(1.0));
        assert!((c.sample(2.2).length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn slerp_takes_the_short_way_across_hemispheres() {
        // q and -q are the same rotation: from identity to -(90° about z)
        // must turn +45° half way, not the long way round through 135°.
        let a = Vec4::W;
        let b = -Vec4::from(Quat::from_rotation_z(std::f32::consts::FRAC_PI_2));
        assert!(a.dot(b) < 0.0, "opposite hemispheres");
        let half = Quat::from_vec4(slerp(a, b, 0.5));
        let (axis, angle) = half.to_axis_angle();
        assert!((angle - std::f32::consts::FRAC_PI_4).abs() < 1e-5, "turned {angle} rad");
        assert!(axis.abs().abs_diff_eq(Vec3::Z, 1e-5));
        // Nearly equal quaternions: normalised linear interpolation.
        let near = Vec4::from(Quat::from_rotation_x(1e-4));
        assert!((slerp(a, near, 0.5).length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn cubic_spline_is_the_specifications_hermite_with_tangents_scaled_by_the_interval() {
        // Keys at t = 1 and 3 (t_d = 2): v0 = 1, b0 = 0.5; a1 = -1, v1 = 4.
        let (v0, b0, a1, v1) = (1.0, 0.5, -1.0, 4.0);
        let values = [v(9.0), v(v0), v(b0), v(a1), v(v1), v(7.0)];
        let c = channel(Interpolation::CubicSpline, Property::Translation, &[1.0, 3.0], &values);
        // s = 0.25 at t = 1.5: the basis (2s³ - 3s² + 1, s³ - 2s² + s,
        // -2s³ + 3s², s³ - s²) = (0.84375, 0.140625, 0.15625, -0.046875).
        let want = 0.84375 * v0 + 2.0 * 0.140625 * b0 + 0.15625 * v1 + 2.0 * -0.046875 * a1;
        assert!((want - 1.703125f32).abs() < 1e-6, "the hand-computed value");
        assert!(close(c.sample(1.5), v(want)), "{}", c.sample(1.5));
        // At keys and outside: the values, never the tangents.
        for (t, want) in [(0.0, v0), (1.0, v0), (3.0, v1), (8.0, v1)] {
            assert!(close(c.sample(t), v(want)), "t = {t}: {}", c.sample(t));
        }
        // The slope at the start is the out-tangent: (p(s) - v0) / (s t_d) -> b0.
        let slope = (c.sample(1.001) - c.sample(1.0)) / 0.001;
        assert!((slope.x - b0).abs() < 1e-2, "slope {}", slope.x);
    }

    #[test]
    fn cubic_spline_rotations_are_normalised() {
        let q = Vec4::from(Quat::from_rotation_y(1.0));
        let zero = Vec4::ZERO;
        let c =
            channel(Interpolation::CubicSpline, Property::Rotation, &[0.0, 1.0], &[zero, Vec4::W, zero, zero, q, zero]);
        let mid = c.sample(0.5);
        assert!((mid.length() - 1.0).abs() < 1e-6);
        // With zero tangents the path is symmetric: nlerp half way.
        assert!(close(mid, (Vec4::W + q).normalize()));
    }

    #[test]
    fn bad_channels_are_refused_with_what_is_wrong() {
        let new = |times: &[f32], values: usize, i: Interpolation| {
            Channel::new(0, Property::Scale, i, times.to_vec(), vec![Vec4::ONE; values]).unwrap_err()
        };
        assert!(new(&[], 0, Interpolation::Linear).contains("no keyframes"));
        assert!(new(&[0.0, 0.0], 2, Interpolation::Linear).contains("increase strictly"));
        assert!(new(&[0.0, f32::NAN], 2, Interpolation::Step).contains("non-finite key time"));
        assert!(new(&[0.0, 1.0], 2, Interpolation::CubicSpline).contains("needs 6"));
        let nan = Channel::new(0, Property::Scale, Interpolation::Step, vec![0.0], vec![Vec4::NAN]);
        assert!(nan.unwrap_err().contains("non-finite output"));
    }

    /// A parent spinning about y carrying a child offset along x; the
    /// whole placed under a translation, its objects shifted by 10.
    #[test]
    fn a_pose_composes_animated_parents_with_their_children_and_the_placement() {
        let rest = Trs { translation: Vec3::ZERO, rotation: Quat::IDENTITY, scale: Vec3::ONE };
        let child_local = Mat4::from_translation(Vec3::X);
        let spin = Channel::new(
            0,
            Property::Rotation,
            Interpolation::Linear,
            vec![0.0, 1.0],
            vec![Vec4::W, Vec4::from(Quat::from_rotation_y(std::f32::consts::PI * 0.5))],
        )
        .unwrap();
        let anim = SceneAnimation {
            nodes: vec![
                PoseNode {
                    id: 0,
                    parent: Parent::Fixed(Mat4::IDENTITY),
                    local: rest.matrix(),
                    rest: Some(rest),
                    objects: vec![0],
                },
                PoseNode { id: 1, parent: Parent::Entry(0), local: child_local, rest: None, objects: vec![1] },
                PoseNode {
                    id: 2,
                    parent: Parent::Fixed(Mat4::IDENTITY),
                    local: Mat4::IDENTITY,
                    rest: None,
                    objects: vec![2],
                },
            ],
            channels: vec![spin],
            ids: 3,
        };
        let place = Mat4::from_translation(Vec3::new(0.0, 5.0, 0.0));
        let mut scene = SceneAnimation::default();
        scene.append(SceneAnimation { ids: 1, ..Default::default() });
        scene.append(anim.placed(place, 10));
        assert_eq!(scene.duration(), 1.0);
        let pose = scene.pose(1.0);
        // The still root (object 12) is not listed: nothing above it moves.
        assert_eq!(pose.iter().map(|p| p.0).collect::<Vec<_>>(), vec![10, 11]);
        let turned = place * Mat4::from_rotation_y(std::f32::consts::PI * 0.5);
        assert!(pose[0].1.abs_diff_eq(turned, 1e-6));
        assert!(pose[1].1.abs_diff_eq(turned * child_local, 1e-6));
        // The child at (1, 0, 0) turned a quarter about y: (0, 0, -1), raised by 5.
        assert!(pose[1].1.transform_point3(Vec3::ZERO).abs_diff_eq(Vec3::new(0.0, 5.0, -1.0), 1e-6));
        // Clamped before the first key: the rest pose.
        assert!(scene.pose(-2.0)[1].1.abs_diff_eq(place * child_local, 1e-6));
    }
}

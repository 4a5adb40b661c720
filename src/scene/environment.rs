//! The distant light around a scene (lecture sections 48–50: image-based
//! lighting): radiance from every direction, as an equirectangular HDR
//! image, a constant (the white furnace) or a built-in analytic sky and
//! ground; with an intensity and a rotation about y.
//!
//! This module only describes and loads the environment; the GPU turns it
//! into cube maps and tables in `render/environment/`, and
//! `reference/ibl.rs` integrates it in f64.

use glam::Vec3;
use std::sync::Arc;

/// An equirectangular radiance image: linear RGB, rows top (+y) to
/// bottom (−y). A unit direction d (before the rotation) is at
/// u = ½ + atan2(d.x, −d.z)/(2π), v = acos(d.y)/π, so the image's centre
/// is straight ahead of a camera looking along −z.
#[derive(Debug, Clone, PartialEq)]
pub struct EquirectImage {
    /// The file it came from, for messages.
    pub name: String,
    pub width: u32,
    pub height: u32,
    /// width × height texels, row-major, finite and non-negative.
    pub texels: Vec<[f32; 3]>,
}

/// Where the environment's radiance comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Radiance {
    /// The built-in analytic sky and ground.
    Sky,
    /// The same radiance from every direction.
    Uniform(Vec3),
    Image(Arc<EquirectImage>),
}

/// How the diffuse environment term is computed (the lecture's two ways).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DiffuseMethod {
    /// Section 48: the golden-angle quadrature into an irradiance cube.
    #[default]
    Quadrature,
    /// Section 49: the 9-polynomial fit, 27 floats.
    Polynomial,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    pub radiance: Radiance,
    /// Multiplies the radiance.
    pub intensity: f32,
    /// Rotation of the environment about +y, degrees (counter-clockwise
    /// seen from above).
    pub rotation_deg: f32,
    pub diffuse: DiffuseMethod,
    /// What the background shows where no surface is: None, the
    /// environment itself; else this radiance.
    pub background: Option<Vec3>,
}

impl Default for Environment {
    /// The built-in sky, unrotated, at intensity 1.
    fn default() -> Self {
        Environment {
            radiance: Radiance::Sky,
            intensity: 1.0,
            rotation_deg: 0.0,
            diffuse: DiffuseMethod::default(),
            background: None,
        }
    }
}

impl Environment {
    /// The equirectangular image the GPU converts to its cube (rotation
    /// and intensity are applied when shading).
    pub fn equirect(&self) -> Arc<EquirectImage> {
        let constant = |l: Vec3| {
            Arc::new(EquirectImage { name: "uniform".into(), width: 1, height: 1, texels: vec![l.to_array()] })
        };
        match &self.radiance {
            Radiance::Image(image) => image.clone(),
            Radiance::Uniform(l) => constant(*l),
            Radiance::Sky => constant(Vec3::ONE),
        }
    }
}

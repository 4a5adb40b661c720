//! The scalar fields whose level sets marching cubes and tetrahedra
//! polygonise (lecture section 67: "CT/MRI volumes, or explicit f"):
//! metaballs, a fixed set of signed-distance primitives combined by union,
//! intersection, smooth union and subtraction, named algebraic surfaces
//! (the torus quartic and Goursat's surface), and a raw volume
//! interpolated trilinearly.
//!
//! Every field says which side of its iso value is inside ([`Field::inside_above`]):
//! metaballs and volumes are densities (inside above the iso value);
//! distances and the algebraic surfaces are inside below it.
//!
//! Oracle: the unit tests below (values at known points); the sphere
//! distance is the field of every convergence test in `march.rs` and
//! tests/implicit.rs.

use glam::DVec3;

/// One metaball: `strength · (1 − d²/radius²)³` within `radius` of
/// `centre` (Wyvill's soft-object falloff: smooth, of compact support),
/// zero beyond.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball {
    pub centre: DVec3,
    pub radius: f64,
    pub strength: f64,
}

/// A signed-distance primitive (negative inside).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive {
    Sphere {
        centre: DVec3,
        radius: f64,
    },
    /// An axis-aligned box of half extents `half`.
    Box {
        centre: DVec3,
        half: DVec3,
    },
    /// A torus about the y axis through `centre`.
    Torus {
        centre: DVec3,
        major: f64,
        minor: f64,
    },
}

impl Primitive {
    pub fn distance(&self, p: DVec3) -> f64 {
        match *self {
            Primitive::Sphere { centre, radius } => (p - centre).length() - radius,
            Primitive::Box { centre, half } => {
                let q = (p - centre).abs() - half;
                q.max(DVec3::ZERO).length() + q.max_element().min(0.0)
            }
            Primitive::Torus { centre, major, minor } => {
                let q = p - centre;
                let ring = (q.x * q.x + q.z * q.z).sqrt() - major;
                (ring * ring + q.y * q.y).sqrt() - minor
            }
        }
    }
}

/// How an SDF's primitives combine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Combine {
    /// min.
    Union,
    /// max.
    Intersection,
    /// The polynomial smooth minimum with blend width `k` (> 0).
    SmoothUnion { k: f64 },
}

/// Primitives combined, minus the union of `subtract` (max(d, −d_sub)).
#[derive(Debug, Clone, PartialEq)]
pub struct Sdf {
    pub shapes: Vec<Primitive>,
    pub combine: Combine,
    pub subtract: Vec<Primitive>,
}

impl Sdf {
    pub fn distance(&self, p: DVec3) -> f64 {
        let mut ds = self.shapes.iter().map(|s| s.distance(p));
        let first = ds.next().unwrap_or(f64::INFINITY);
        let d = ds.fold(first, |a, b| match self.combine {
            Combine::Union => a.min(b),
            Combine::Intersection => a.max(b),
            Combine::SmoothUnion { k } => {
                let h = (0.5 + 0.5 * (b - a) / k).clamp(0.0, 1.0);
                b + (a - b) * h - k * h * (1.0 - h)
            }
        });
        self.subtract.iter().fold(d, |d, s| d.max(-s.distance(p)))
    }
}

/// Named algebraic surfaces f(x, y, z) = 0, inside where f < 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Algebraic {
    /// (x² + y² + z² + R² − r²)² − 4R²(x² + z²): the torus about the y axis.
    Torus { major: f64, minor: f64 },
    /// Goursat's surface x⁴ + y⁴ + z⁴ + a(x² + y² + z²) + b.
    Goursat { a: f64, b: f64 },
}

impl Algebraic {
    pub fn value(&self, p: DVec3) -> f64 {
        let s = p.length_squared();
        match *self {
            Algebraic::Torus { major, minor } => {
                let u = s + major * major - minor * minor;
                u * u - 4.0 * major * major * (p.x * p.x + p.z * p.z)
            }
            Algebraic::Goursat { a, b } => p.x.powi(4) + p.y.powi(4) + p.z.powi(4) + a * s + b,
        }
    }
}

/// A raw volume of `dims` samples spanning its bounds, x fastest, then y,
/// then z; read between samples by trilinear interpolation.
#[derive(Debug, Clone, PartialEq)]
pub struct Volume {
    pub dims: [usize; 3],
    pub values: Vec<f64>,
}

/// Why raw volume bytes do not make a volume.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum VolumeError {
    #[error("dimensions {0:?} must each be at least 2")]
    Dims([usize; 3]),
    #[error("expected {expected} bytes ({dims:?} samples of {format}), found {actual}")]
    Size { expected: usize, actual: usize, dims: [usize; 3], format: &'static str },
    #[error("sample {0} is not a finite number")]
    NotFinite(usize),
}

/// A raw volume's sample type (little-endian).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    U8,
    U16,
    F32,
}

impl Format {
    pub fn name(self) -> &'static str {
        match self {
            Format::U8 => "u8",
            Format::U16 => "u16",
            Format::F32 => "f32",
        }
    }

    fn bytes(self) -> usize {
        match self {
            Format::U8 => 1,
            Format::U16 => 2,
            Format::F32 => 4,
        }
    }
}

impl Volume {
    /// The volume in `bytes`, which must hold exactly `dims` samples.
    pub fn from_bytes(bytes: &[u8], dims: [usize; 3], format: Format) -> Result<Volume, VolumeError> {
        if dims.iter().any(|&d| d < 2) {
            return Err(VolumeError::Dims(dims));
        }
        let expected = dims.iter().product::<usize>() * format.bytes();
        if bytes.len() != expected {
            return Err(VolumeError::Size { expected, actual: bytes.len(), dims, format: format.name() });
        }
        let values: Vec<f64> = match format {
            Format::U8 => bytes.iter().map(|&b| f64::from(b)).collect(),
            Format::U16 => bytes.chunks_exact(2).map(|c| f64::from(u16::from_le_bytes([c[0], c[1]]))).collect(),
            Format::F32 => {
                bytes.chunks_exact(4).map(|c| f64::from(f32::from_le_bytes([c[0], c[1], c[2], c[3]]))).collect()
            }
        };
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(VolumeError::NotFinite(i));
        }
        Ok(Volume { dims, values })
    }

    /// The trilinear interpolant at `u` in [0, 1]³ (clamped).
    pub fn at(&self, u: DVec3) -> f64 {
        let [nx, ny, nz] = self.dims;
        let scaled = u.clamp(DVec3::ZERO, DVec3::ONE) * DVec3::new((nx - 1) as f64, (ny - 1) as f64, (nz - 1) as f64);
        let cell = |x: f64, n: usize| (x.floor() as usize).min(n - 2);
        let (i, j, k) = (cell(scaled.x, nx), cell(scaled.y, ny), cell(scaled.z, nz));
        let f = scaled - DVec3::new(i as f64, j as f64, k as f64);
        let v = |a: usize, b: usize, c: usize| self.values[(i + a) + nx * ((j + b) + ny * (k + c))];
        let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
        let x00 = lerp(v(0, 0, 0), v(1, 0, 0), f.x);
        let x10 = lerp(v(0, 1, 0), v(1, 1, 0), f.x);
        let x01 = lerp(v(0, 0, 1), v(1, 0, 1), f.x);
        let x11 = lerp(v(0, 1, 1), v(1, 1, 1), f.x);
        lerp(lerp(x00, x10, f.y), lerp(x01, x11, f.y), f.z)
    }
}

/// A scalar field over space.
#[derive(Debug, Clone, PartialEq)]
pub enum Field {
    Metaballs(Vec<Ball>),
    Sdf(Sdf),
    Algebraic(Algebraic),
    /// A volume spanning the box `[min, max]`.
    Volume {
        volume: Volume,
        min: DVec3,
        max: DVec3,
    },
}

impl Field {
    pub fn value(&self, p: DVec3) -> f64 {
        match self {
            Field::Metaballs(balls) => balls
                .iter()
                .map(|b| {
                    let q = 1.0 - (p - b.centre).length_squared() / (b.radius * b.radius);
                    if q > 0.0 {
                        b.strength * q * q * q
                    } else {
                        0.0
                    }
                })
                .sum(),
            Field::Sdf(s) => s.distance(p),
            Field::Algebraic(a) => a.value(p),
            Field::Volume { volume, min, max } => volume.at((p - *min) / (*max - *min)),
        }
    }

    /// Whether values above the iso value are inside (densities), rather
    /// than below it (distances, algebraic surfaces).
    pub fn inside_above(&self) -> bool {
        matches!(self, Field::Metaballs(_) | Field::Volume { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_at_known_points() {
        let ball = Field::Metaballs(vec![Ball { centre: DVec3::ZERO, radius: 2.0, strength: 1.0 }]);
        assert_eq!(ball.value(DVec3::ZERO), 1.0);
        assert!((ball.value(DVec3::X) - 0.75f64.powi(3)).abs() < 1e-15);
        assert_eq!(ball.value(DVec3::splat(2.0)), 0.0);
        let torus = Algebraic::Torus { major: 1.0, minor: 0.25 };
        assert!(torus.value(DVec3::new(1.25, 0.0, 0.0)).abs() < 1e-12);
        assert!(torus.value(DVec3::new(0.0, 0.25, 1.0)).abs() < 1e-12);
        assert!(torus.value(DVec3::new(1.0, 0.0, 0.0)) < 0.0);
        let t = Primitive::Torus { centre: DVec3::ZERO, major: 1.0, minor: 0.25 };
        assert!((t.distance(DVec3::new(0.0, 0.0, 1.5)) - 0.25).abs() < 1e-12);
        let b = Primitive::Box { centre: DVec3::ZERO, half: DVec3::ONE };
        assert_eq!(b.distance(DVec3::new(3.0, 0.0, 0.0)), 2.0);
        assert_eq!(b.distance(DVec3::ZERO), -1.0);
        let cut = Sdf {
            shapes: vec![b],
            combine: Combine::Union,
            subtract: vec![Primitive::Sphere { centre: DVec3::ZERO, radius: 0.5 }],
        };
        assert_eq!(cut.distance(DVec3::ZERO), 0.5, "the subtracted sphere's inside is outside");
        let smooth = Sdf {
            shapes: vec![Primitive::Sphere { centre: DVec3::ZERO, radius: 1.0 }; 2],
            combine: Combine::SmoothUnion { k: 0.2 },
            subtract: vec![],
        };
        assert!((smooth.distance(DVec3::ZERO) - (-1.0 - 0.05)).abs() < 1e-12, "k/4 deeper where they meet");
    }

    #[test]
    fn volumes_interpolate_trilinearly_and_refuse_wrong_sizes() {
        let bytes: Vec<u8> = (0..8).map(|i| if i & 1 == 1 { 100 } else { 0 }).collect();
        let v = Volume::from_bytes(&bytes, [2, 2, 2], Format::U8).unwrap();
        assert_eq!(v.at(DVec3::new(0.25, 0.5, 0.9)), 25.0);
        let err = Volume::from_bytes(&bytes[..7], [2, 2, 2], Format::U8).unwrap_err();
        assert_eq!(err.to_string(), "expected 8 bytes ([2, 2, 2] samples of u8), found 7");
        let words: Vec<u8> = [1u16, 2, 3, 4, 5, 6, 7, 8].iter().flat_map(|w| w.to_le_bytes()).collect();
        assert_eq!(Volume::from_bytes(&words, [2, 2, 2], Format::U16).unwrap().values[7], 8.0);
        let nan: Vec<u8> = [0.0f32, f32::NAN].iter().flat_map(|w| w.to_le_bytes()).cycle().take(32).collect();
        assert_eq!(Volume::from_bytes(&nan, [2, 2, 2], Format::F32), Err(VolumeError::NotFinite(1)));
    }
}

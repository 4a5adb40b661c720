//! Octahedral unit-vector encoding (the G-buffer's normals, lecture section
//! 52): the CPU twin of shaders/common/octahedral.glsl, with the G-buffer's
//! 16-bit SNORM quantisation, for decoding read-back attachments and for
//! the measurement that chose the encoding.
//!
//! Measured by `the_encoding_error_table` (1M random unit vectors, printed
//! with `cargo test --lib octahedral -- --nocapture`): octahedral in two
//! 16-bit SNORM channels errs by at most 0.0037° (mean 0.0013°); the same
//! in 8 bits by 0.95°; x, y, z in RGB10A2 UNORM by 0.096°. A lobe
//! cos^e θ changes by about √e·δθ relative at its half-width θ = 1/√e:
//! 2e-3 for e = 1000 (2.9e-3 for Blinn–Phong's 2m = 2000) under the 16-bit
//! error, 0.5 under the 8-bit one. So
//! two 16-bit channels, leaving two for the scratch direction.

use glam::{DVec2, DVec3};

fn sign_not_zero(v: DVec2) -> DVec2 {
    DVec2::new(if v.x >= 0.0 { 1.0 } else { -1.0 }, if v.y >= 0.0 { 1.0 } else { -1.0 })
}

/// A unit vector to the square [-1, 1]².
pub fn encode(n: DVec3) -> DVec2 {
    let p = DVec2::new(n.x, n.y) / (n.x.abs() + n.y.abs() + n.z.abs());
    if n.z >= 0.0 {
        p
    } else {
        (DVec2::ONE - DVec2::new(p.y, p.x).abs()) * sign_not_zero(p)
    }
}

pub fn decode(e: DVec2) -> DVec3 {
    let mut n = DVec3::new(e.x, e.y, 1.0 - e.x.abs() - e.y.abs());
    let t = (-n.z).max(0.0);
    let s = sign_not_zero(DVec2::new(n.x, n.y));
    n.x -= t * s.x;
    n.y -= t * s.y;
    n.normalize()
}

/// A float in [-1, 1] as a `bits`-bit SNORM value stores it (Vulkan's
/// round to nearest), and back.
pub fn snorm(x: f64, bits: u32) -> f64 {
    let max = ((1u32 << (bits - 1)) - 1) as f64;
    ((x.clamp(-1.0, 1.0) * max).round() / max).max(-1.0)
}

/// The 16-bit SNORM integers of a G-buffer normal channel pair, decoded.
pub fn decode_snorm16(x: i16, y: i16) -> DVec3 {
    let f = |v: i16| (v as f64 / 32767.0).max(-1.0);
    decode(DVec2::new(f(x), f(y)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random_units(count: usize) -> Vec<DVec3> {
        let mut random = crate::test_random::Lcg(12345);
        let mut next = || random.unit();
        (0..count)
            .map(|_| {
                let (z, phi) = (2.0 * next() - 1.0, next() * std::f64::consts::TAU);
                let r = (1.0 - z * z).sqrt();
                DVec3::new(r * phi.cos(), r * phi.sin(), z)
            })
            .collect()
    }

    fn angle(a: DVec3, b: DVec3) -> f64 {
        a.cross(b).length().atan2(a.dot(b)).to_degrees()
    }

    #[test]
    fn encoding_round_trips_exactly_without_quantisation() {
        for n in random_units(10_000) {
            assert!(angle(decode(encode(n)), n) < 1e-9, "{n}");
            let e = encode(n);
            assert!(e.x.abs() <= 1.0 && e.y.abs() <= 1.0);
        }
        for n in [DVec3::Z, -DVec3::Z, DVec3::X, -DVec3::Y] {
            assert!(angle(decode(encode(n)), n) < 1e-12, "{n}");
        }
    }

    #[test]
    fn the_encoding_error_table() {
        let units = random_units(1_000_000);
        let stats = |f: &dyn Fn(DVec3) -> DVec3| {
            let errors: Vec<f64> = units.iter().map(|&n| angle(f(n), n)).collect();
            let max = errors.iter().cloned().fold(0.0, f64::max);
            (max, errors.iter().sum::<f64>() / errors.len() as f64)
        };
        let oct = |bits: u32| {
            move |n: DVec3| {
                let e = encode(n);
                decode(DVec2::new(snorm(e.x, bits), snorm(e.y, bits)))
            }
        };
        let unorm10 = |n: DVec3| {
            let q = |x: f64| ((x * 0.5 + 0.5) * 1023.0).round() / 1023.0 * 2.0 - 1.0;
            DVec3::new(q(n.x), q(n.y), q(n.z)).normalize()
        };
        let rows = [
            ("octahedral, 2 x 16-bit SNORM", stats(&oct(16))),
            ("octahedral, 2 x 8-bit SNORM", stats(&oct(8))),
            ("xyz, RGB10A2 UNORM", stats(&unorm10)),
        ];
        println!("| encoding | max error (deg) | mean error (deg) |\n| --- | --- | --- |");
        for (name, (max, mean)) in rows {
            println!("| {name} | {max:.5} | {mean:.5} |");
        }
        let (max16, _) = rows[0].1;
        assert!(max16 < 0.005, "16-bit octahedral errs by {max16}°");
        assert!(max16 < rows[1].1 .0 / 100.0 && max16 < rows[2].1 .0 / 10.0);
    }
}

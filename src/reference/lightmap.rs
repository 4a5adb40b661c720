//! A baked irradiance lightmap as the oracle reads it (lecture section
//! 51.6, the final image): each vertex's lightmap position (texels)
//! interpolated at a hit, and the texels there filtered bilinearly as the
//! GPU's sampler does (texel centres at half-integers, clamped to the
//! edge: `texture::linear`). Its own input type, a view of the bake's data,
//! so that the oracle shares no code with the renderer's lightmap
//! (`render/lightmap.rs`). Used by `raycast::render_baked`; checked with
//! it against the GPU's lightmapped render in tests/radiosity.rs.

use glam::{DVec3, Vec2};

/// A lightmap's texels (RGB irradiance, A = 1 where defined; w y + x) and,
/// per object of the scene and per vertex of its mesh, the vertex's
/// lightmap position in texels.
#[derive(Debug, Clone, Copy)]
pub struct Lightmap<'a> {
    pub width: u32,
    pub height: u32,
    pub texels: &'a [[f32; 4]],
    pub positions: &'a [Vec<Vec2>],
}

impl Lightmap<'_> {
    /// The filtered irradiance at barycentric weights (u, v) (of its second
    /// and third vertex) of triangle `index` of object `object`.
    pub fn irradiance(&self, object: usize, index: usize, (u, v): (f64, f64)) -> DVec3 {
        let at = &self.positions[object][3 * index..3 * index + 3];
        let p = at[0].as_dvec2() * (1.0 - u - v) + at[1].as_dvec2() * u + at[2].as_dvec2() * v;
        super::texture::linear(p, |x, y| {
            let x = x.clamp(0, self.width as i64 - 1) as usize;
            let y = y.clamp(0, self.height as i64 - 1) as usize;
            let t = self.texels[y * self.width as usize + x];
            DVec3::new(t[0] as f64, t[1] as f64, t[2] as f64)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_texel_centre_reads_its_texel_and_midway_the_mean_of_two() {
        let texels = [[1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0]];
        // One triangle whose three vertices sit at (0.5, 0.5), (1.5, 0.5)
        // and (0.5, 0.5) again: u moves along the row.
        let positions = vec![vec![Vec2::new(0.5, 0.5), Vec2::new(1.5, 0.5), Vec2::new(0.5, 0.5)]];
        let map = Lightmap { width: 2, height: 1, texels: &texels, positions: &positions };
        assert_eq!(map.irradiance(0, 0, (0.0, 0.0)), DVec3::X);
        assert_eq!(map.irradiance(0, 0, (1.0, 0.0)), DVec3::Y);
        assert_eq!(map.irradiance(0, 0, (0.5, 0.0)), DVec3::new(0.5, 0.5, 0.0));
    }
}

//! Screen-space ambient occlusion's settings (lecture section 54; the
//! passes are `render/post/ssao.rs`): the probed hemisphere's radius, the
//! number of directions, how strongly the unoccluded fraction darkens the
//! ambient and environment diffuse light, and the weight of the lecture's
//! optional second use (the occluded fraction times light bounced from the
//! nearby lit surfaces). Each limit is defined once, here; `check` is what
//! `plan.rs` and a scene file's `[render.ssao]` are refused by.
//! Oracle: the tests below and those of `plan.rs`.

use std::ops::RangeInclusive;

/// How SSAO probes and what it does with the result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SsaoSettings {
    /// The hemisphere's radius, metres (world space): rays longer than this
    /// see no occluder.
    pub radius: f32,
    /// Directions probed per pixel (cosine-weighted, golden-angle spiral).
    pub directions: u32,
    /// The ambient factor is 1 − strength (1 − unoccluded fraction).
    pub strength: f32,
    /// Adds bounce × albedo × (the mean over the directions of the
    /// radiance where an occluded direction meets its occluder); 0: off.
    pub bounce: f32,
}

impl SsaoSettings {
    /// Metres: below a millimetre the probe is under the depth's precision.
    pub const RADII: RangeInclusive<f32> = 0.001..=100.0;
    /// The lecture's "hundred-and-some" is the default; the shader's loop
    /// is bounded by `MAX_DIRECTIONS` (shaders/common/ssao.glsl).
    pub const DIRECTIONS: RangeInclusive<u32> = 1..=512;
    pub const STRENGTHS: RangeInclusive<f32> = 0.0..=1.0;
    pub const BOUNCES: RangeInclusive<f32> = 0.0..=4.0;

    /// The first out-of-range value: its key under `[render.ssao]` and
    /// what to write instead.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        fn within(value: f32, range: &RangeInclusive<f32>, unit: &str) -> Result<(), String> {
            match value.is_finite() && range.contains(&value) {
                true => Ok(()),
                false => Err(format!("{value} is out of range {}..={}{unit}", range.start(), range.end())),
            }
        }
        within(self.radius, &Self::RADII, " metres").map_err(|m| ("radius", m))?;
        if !Self::DIRECTIONS.contains(&self.directions) {
            return Err(("directions", format!("{} is out of range {:?}", self.directions, Self::DIRECTIONS)));
        }
        within(self.strength, &Self::STRENGTHS, "").map_err(|m| ("strength", m))?;
        within(self.bounce, &Self::BOUNCES, "").map_err(|m| ("bounce", m))
    }
}

impl Default for SsaoSettings {
    /// A quarter of the Cornell box's width, 128 directions, full strength,
    /// no bounce.
    fn default() -> Self {
        SsaoSettings { radius: 0.15, directions: 128, strength: 1.0, bounce: 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::cornell::cornell_box;
    use crate::settings::plan::Path;
    use crate::settings::{Origin, RenderPath, Settings};

    fn flag(name: &str) -> Origin {
        Origin::Flag(name.into())
    }

    #[test]
    fn ssao_plans_the_deferred_path_and_is_refused_on_the_others_by_name() {
        let mut s = Settings::default();
        s.ssao.set(true, flag("--ssao"));
        let plan = s.plan(&cornell_box()).unwrap();
        let params = SsaoSettings::default();
        assert!(matches!(plan.technique.path, Path::Deferred { ssao: Some(p), .. } if p == params));
        for path in [RenderPath::Forward, RenderPath::Software] {
            s.path.set(path, Origin::Key("4".into()));
            let e = s.plan(&cornell_box()).unwrap_err().to_string();
            assert!(e.starts_with("--ssao: SSAO probes the deferred path's G-buffer"), "{e}");
            assert!(e.contains(&format!("viewer key 4 chooses the {} path", path.name())), "{e}");
        }
        s.ssao.set(false, flag("--ssao"));
        assert!(s.plan(&cornell_box()).is_ok(), "off, any path");
        s.path.code(RenderPath::Deferred);
        assert!(matches!(s.plan(&cornell_box()).unwrap().technique.path, Path::Deferred { ssao: None, .. }));
    }

    #[test]
    fn an_out_of_range_value_is_refused_where_it_was_written() {
        let mut s = Settings::default();
        let file = Origin::File { path: "a.toml".into(), line: 9, key: "render.ssao".into() };
        s.ssao_params.set(SsaoSettings { directions: 0, ..Default::default() }, file);
        let e = s.plan(&cornell_box()).unwrap_err().to_string();
        assert!(e.starts_with("a.toml:9: render.ssao.directions: 0 is out of range"), "{e}");
        s.ssao_params.set(SsaoSettings { radius: -1.0, ..Default::default() }, flag("--ssao-radius"));
        let e = s.plan(&cornell_box()).unwrap_err().to_string();
        assert!(e.starts_with("--ssao-radius: -1 is out of range"), "{e}");
    }

    #[test]
    fn the_default_is_in_range_and_each_limit_names_its_key() {
        assert_eq!(SsaoSettings::default().check(), Ok(()));
        let d = SsaoSettings::default();
        let cases = [
            (SsaoSettings { radius: 0.0, ..d }, "radius"),
            (SsaoSettings { radius: f32::NAN, ..d }, "radius"),
            (SsaoSettings { directions: 0, ..d }, "directions"),
            (SsaoSettings { directions: 513, ..d }, "directions"),
            (SsaoSettings { strength: 1.5, ..d }, "strength"),
            (SsaoSettings { bounce: -1.0, ..d }, "bounce"),
        ];
        for (s, key) in cases {
            assert_eq!(s.check().unwrap_err().0, key, "{s:?}");
        }
    }
}

//! Glow's settings (lecture section 53): on or off, the blur's σ in pixels
//! and the glow's intensity; scene files' `[render.glow]`, `--glow`,
//! `--glow-sigma`, `--glow-intensity`, the viewer's G key. Each limit is
//! defined here, next to what it limits; `plan.rs` checks them (its tests).

/// How sources glow (`render/post/glow.rs`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlowSettings {
    pub on: bool,
    /// The Gaussian's σ in pixels (`SIGMAS`): the blur reaches d = ⌈3σ⌉
    /// pixels each way, and the sources are drawn on a margin of d pixels
    /// around the frame.
    pub sigma: f32,
    /// The glow multiplier at full visibility: a source's glow carries
    /// intensity × its emitted radiance × its visible pixels.
    pub intensity: f32,
}

impl GlowSettings {
    /// σ in pixels: below half a pixel the blur is the source itself; above
    /// 16 the taps (2⌈3σ⌉ + 1 per axis) stop being a frame's small part.
    pub const SIGMAS: std::ops::RangeInclusive<f32> = 0.5..=16.0;
    /// The intensity: not negative, at most this.
    pub const MAX_INTENSITY: f32 = 100.0;

    /// d = ⌈3σ⌉: the taps each way (beyond 3σ the Gaussian is negligible,
    /// the lecture's bound), and the sources' margin around the frame.
    pub fn radius(&self) -> u32 {
        (3.0 * self.sigma).ceil() as u32
    }

    /// The first out-of-range value: its key under `[render.glow]` and what
    /// to write instead.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        if !Self::SIGMAS.contains(&self.sigma) {
            return Err(("sigma", format!("sigma {} is out of range {:?} pixels", self.sigma, Self::SIGMAS)));
        }
        if !(0.0..=Self::MAX_INTENSITY).contains(&self.intensity) {
            return Err((
                "intensity",
                format!("intensity {} must lie in [0, {}]", self.intensity, Self::MAX_INTENSITY),
            ));
        }
        Ok(())
    }
}

impl Default for GlowSettings {
    fn default() -> Self {
        GlowSettings { on: false, sigma: 4.0, intensity: 1.0 }
    }
}

/// The most pixels of the glow's images, the frame and its margin of
/// `GlowSettings::radius` a side: one workgroup of 64 a 64 pixels in one
/// dimension (at most 65535, Vulkan's least `maxComputeWorkGroupCount`),
/// and 16 bytes a pixel within 2²⁷ bytes (its least
/// `maxStorageBufferRange`), so that every device takes them.
pub const MAX_GLOW_PIXELS: u64 = 65535 * 64;

/// The most glow sources (emissive objects and glowing lights) a frame takes.
pub const MAX_GLOW_SOURCES: usize = 64;
/// The most triangles the sources' billboards may have together: they are
/// uploaded each frame by one `vkCmdUpdateBuffer` (at most 64 KiB).
pub const MAX_GLOW_TRIANGLES: usize = 1024;
/// A glowing light's billboard: a disc facing the camera of this world
/// radius (metres: a lamp's bulb), drawn as a fan of this many triangles,
/// with the radiance of a sphere of that radius giving the light's
/// intensity, L = I / (π r²).
pub const LIGHT_BILLBOARD_RADIUS: f32 = 0.05;
pub const LIGHT_BILLBOARD_SEGMENTS: usize = 16;

impl super::Settings {
    /// Glow as the plan takes it: None when off, and on the software path
    /// (it has no post chain) when a scene file asked for it; refused there
    /// when a flag or key did, and past the sources' budget, naming the
    /// scene and what to change.
    pub(super) fn glow_planned(&self, scene: &crate::scene::Scene) -> Result<Option<GlowSettings>, super::PlanError> {
        let glow = &self.glow;
        if !glow.value.on {
            return Ok(None);
        }
        if self.path.value == super::RenderPath::Software {
            // A scene file's glow is for the GPU paths (as its visibility
            // algorithm is for the software one); a flag or key asking for
            // it now would do nothing.
            if matches!(glow.origin, super::Origin::File { .. } | super::Origin::Default) {
                return Ok(None);
            }
            return super::plan::refuse(
                &glow.origin,
                format!("glow is a pass of the GPU paths' post chain, and {} chooses the software path: use path = \"forward\" or \"deferred\"", self.path.origin),
            );
        }
        if let Some(i) =
            scene.lights.iter().position(|l| l.glow && matches!(l.kind, crate::scene::LightKind::Directional { .. }))
        {
            return super::plan::refuse(
                &glow.origin,
                format!("scene `{}`: light {} is directional and has glow = true; a directional light has no place to glow from: glow a point or spot light", scene.name, i + 1),
            );
        }
        let (w, h) = self.size.value;
        let d = 2 * glow.value.radius() as u64;
        let pixels = (w as u64 + d) * (h as u64 + d);
        if pixels > MAX_GLOW_PIXELS {
            return super::plan::refuse(
                &glow.origin,
                format!(
                    "glow at {w}×{h} with its margin of {} pixels a side takes {pixels} pixels, more than \
                     {MAX_GLOW_PIXELS}: render smaller (with {}) or with a smaller sigma, or turn glow off",
                    d / 2,
                    self.size.origin
                ),
            );
        }
        let emitters = scene.objects.iter().filter(|o| o.material.emission.max_element() > 0.0);
        let lights = scene.lights.iter().filter(|l| l.glow).count();
        let sources = emitters.clone().count() + lights;
        let triangles = emitters.map(|o| o.mesh.positions.len() / 3).sum::<usize>() + lights * LIGHT_BILLBOARD_SEGMENTS;
        if sources > MAX_GLOW_SOURCES || triangles > MAX_GLOW_TRIANGLES {
            return super::plan::refuse(
                &glow.origin,
                format!(
                    "scene `{}` has {sources} glow sources (emissive objects and lights with glow = true) of {triangles} \
                     triangles; glow takes at most {MAX_GLOW_SOURCES} sources and {MAX_GLOW_TRIANGLES} triangles: make \
                     fewer objects emissive, or turn glow off",
                    scene.name
                ),
            );
        }
        Ok(Some(glow.value))
    }
}

#[cfg(test)]
mod tests {
    use super::GlowSettings;
    use crate::scene::cornell::cornell_box;
    use crate::scene::{Light, LightKind};
    use crate::settings::{Origin, RenderPath, Settings};

    fn on(sigma: f32, intensity: f32) -> Settings {
        let mut s = Settings::default();
        s.glow.set(GlowSettings { on: true, sigma, intensity }, Origin::Flag("--glow".into()));
        s
    }

    #[test]
    fn glow_is_planned_when_on_and_absent_when_off() {
        let scene = cornell_box();
        assert_eq!(Settings::default().plan(&scene).unwrap().technique.glow, None);
        let glow = on(2.0, 0.5).plan(&scene).unwrap().technique.glow.unwrap();
        assert_eq!((glow.sigma, glow.intensity, glow.radius()), (2.0, 0.5, 6));
    }

    #[test]
    fn out_of_range_values_are_refused_by_their_key() {
        let scene = cornell_box();
        for (s, key) in [(on(0.4, 1.0), "sigma"), (on(16.5, 1.0), "sigma"), (on(4.0, -1.0), "intensity")] {
            let e = s.plan(&scene).expect_err("refused").to_string();
            eprintln!("{e}");
            assert!(e.starts_with("--glow: ") && e.contains(key), "{e}");
        }
        let mut s = Settings::default();
        let origin = Origin::File { path: "a.toml".into(), line: 3, key: "render.glow".into() };
        s.glow.set(GlowSettings { on: false, sigma: f32::NAN, intensity: 1.0 }, origin);
        let e = s.plan(&scene).expect_err("refused even when off").to_string();
        assert!(e.starts_with("a.toml:3: render.glow.sigma: "), "{e}");
    }

    #[test]
    fn a_frame_too_large_for_the_glow_images_is_refused() {
        let scene = cornell_box();
        let mut s = on(4.0, 1.0);
        s.size.set((2000, 2000), Origin::Flag("--size".into()));
        assert!(s.plan(&scene).is_ok(), "2024² pixels with the margin, within {}", super::MAX_GLOW_PIXELS);
        s.size.set((2048, 2048), Origin::Flag("--size".into()));
        let e = s.plan(&scene).expect_err("refused").to_string();
        assert!(e.starts_with("--glow: glow at 2048×2048 with its margin of 12 pixels") && e.contains("--size"), "{e}");
    }

    #[test]
    fn the_software_path_directional_lights_and_too_many_sources_are_refused() {
        let scene = cornell_box();
        let mut s = on(4.0, 1.0);
        s.path.set(RenderPath::Software, Origin::Flag("--path".into()));
        let e = s.plan(&scene).expect_err("refused").to_string();
        assert!(e.contains("software path") && e.contains("--path"), "{e}");
        let file = Origin::File { path: "a.toml".into(), line: 3, key: "render.glow".into() };
        s.glow.set(s.glow.value, file);
        assert_eq!(s.plan(&scene).unwrap().technique.glow, None, "a file's glow is for the GPU paths");

        let mut sun = scene.clone();
        let direction = glam::Vec3::NEG_Y;
        sun.lights.push(Light { kind: LightKind::Directional { direction }, glow: true, ..scene.lights[0] });
        let e = on(4.0, 1.0).plan(&sun).expect_err("refused").to_string();
        assert!(e.contains("directional") && e.contains(&format!("light {}", sun.lights.len())), "{e}");

        let mut many = scene.clone();
        let lamp = many.objects.iter().find(|o| o.material.emission.max_element() > 0.0).unwrap().clone();
        many.objects.extend(std::iter::repeat_n(lamp, super::MAX_GLOW_SOURCES));
        let e = on(4.0, 1.0).plan(&many).expect_err("refused").to_string();
        assert!(e.contains("glow sources") && e.contains("at most"), "{e}");
    }
}

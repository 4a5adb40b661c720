//! The MSAA setting's rules (issue 16 item 4), part of the plan
//! (`plan.rs`): a sample count is a power of two up to Vulkan's largest;
//! the software path takes one sample a pixel; SSAO, the G-buffer's views
//! and AOVs read a single-sample G-buffer, which MSAA's is not; and a device
//! draws only its own counts (`DeviceInfo::msaa_counts`, checked once the
//! device is known, when the renderer builds a technique) and lights the
//! deferred path's samples only with sampleRateShading. Each refusal names
//! where the count was set.
//! Oracle: the tests below, and tests/msaa.rs on lavapipe.

use super::plan::{refuse, PlanError, Technique};
use super::Settings;

/// The most samples a pixel Vulkan names (`VK_SAMPLE_COUNT_64_BIT`); a
/// device offers some of the powers of two up to it (`check_device`).
pub const MAX_MSAA: u32 = 64;

impl Technique {
    /// Refuse what the device cannot draw: an MSAA count outside its
    /// `msaa_counts` (lavapipe: 1 and 4), or the deferred path's per-sample
    /// lighting without sampleRateShading, named with where it was set.
    pub fn check_device(&self, info: &crate::vk::DeviceInfo) -> Result<(), PlanError> {
        let samples = self.msaa.value;
        if samples > 1 && self.deferred().is_some() && !info.sample_rate_shading {
            return refuse(
                &self.msaa.origin,
                format!(
                    "the deferred path lights each sample, and device `{}` has no sampleRateShading: use the \
                     forward path with MSAA",
                    info.name
                ),
            );
        }
        if info.msaa_counts.contains(&samples) {
            return Ok(());
        }
        let counts: Vec<String> = info.msaa_counts.iter().map(u32::to_string).collect();
        refuse(
            &self.msaa.origin,
            format!(
                "{samples} samples a pixel: device `{}` supports MSAA counts {} only; use one of them",
                info.name,
                counts.join(", ")
            ),
        )
    }
}

impl Settings {
    /// The count on its own: a power of two up to `MAX_MSAA`.
    pub(super) fn check_msaa(&self) -> Result<(), PlanError> {
        let msaa = self.msaa.value;
        if !msaa.is_power_of_two() || msaa > MAX_MSAA {
            return refuse(
                &self.msaa.origin,
                format!("{msaa} samples a pixel: MSAA takes a power of two up to {MAX_MSAA} (1: off)"),
            );
        }
        Ok(())
    }

    /// MSAA with the rest of the settings: not on the `software` path, and
    /// not with SSAO, G-buffer views or AOVs.
    pub(super) fn msaa_allowed(&self, software: bool) -> Result<(), PlanError> {
        if self.msaa.value == 1 {
            return Ok(());
        }
        if software {
            return refuse(
                &self.msaa.origin,
                format!(
                    "MSAA is the GPU rasteriser's: the software path ({}) takes one sample a pixel; use msaa = 1 \
                     or path = \"forward\"",
                    self.path.origin
                ),
            );
        }
        if self.ssao.value {
            return refuse(
                &self.ssao.origin,
                format!(
                    "SSAO probes a single-sample G-buffer, which MSAA ({}) multisamples: use msaa = 1 with SSAO, \
                     or turn SSAO off",
                    self.msaa.origin
                ),
            );
        }
        let views = [
            (!self.aovs.value.is_empty()).then_some(&self.aovs.origin),
            self.show.value.is_attachment().then_some(&self.show.origin),
        ];
        match views.into_iter().flatten().next() {
            Some(origin) => refuse(
                origin,
                format!(
                    "shows the G-buffer, which MSAA ({}) multisamples and nothing resolves: use msaa = 1 for \
                     G-buffer views and AOVs",
                    self.msaa.origin
                ),
            ),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::scene::cornell::cornell_box;
    use crate::settings::plan::tests::{flag, refused};
    use crate::settings::{Aov, Origin, RenderPath, Settings};

    #[test]
    fn msaa_counts_are_powers_of_two_and_the_software_path_takes_none() {
        let mut s = Settings::default();
        s.msaa.set(4, flag("--msaa"));
        assert_eq!(s.plan(&cornell_box()).unwrap().technique.msaa.value, 4);
        s.msaa.set(3, Origin::File { path: "a.toml".into(), line: 4, key: "render.msaa".into() });
        assert!(refused(&s).starts_with("a.toml:4: render.msaa: 3 samples a pixel: MSAA takes a power of two"));
        s.msaa.set(128, flag("--msaa"));
        assert!(refused(&s).contains("up to 64"));
        s.msaa.set(4, flag("--msaa"));
        s.path.set(RenderPath::Deferred, flag("--path"));
        assert!(s.plan(&cornell_box()).is_ok(), "the deferred path lights each sample");
        s.aovs.set(vec![Aov::Albedo], flag("--aov"));
        let e = refused(&s);
        assert!(e.starts_with("--aov: shows the G-buffer, which MSAA (--msaa) multisamples"), "{e}");
        s.aovs.code(Vec::new());
        s.ssao.set(true, flag("--ssao"));
        let e = refused(&s);
        assert!(e.starts_with("--ssao: SSAO probes a single-sample G-buffer, which MSAA (--msaa)"), "{e}");
        s.ssao.code(false);
        s.path.set(RenderPath::Software, flag("--path"));
        let e = refused(&s);
        assert!(e.starts_with("--msaa: MSAA is the GPU rasteriser's: the software path (--path)"), "{e}");
    }

    #[test]
    fn a_device_refuses_the_counts_it_lacks_naming_them_and_the_origin() {
        let mut info = crate::vk::DeviceInfo {
            max_uniform_buffer_range: 65536,
            name: "llvmpipe".into(),
            kind: ash::vk::PhysicalDeviceType::CPU,
            api_version: 0,
            timestamp_period_ns: 1.0,
            max_storage_buffer_range: 1 << 27,
            msaa_counts: vec![1, 4],
            max_anisotropy: Some(16.0),
            sample_rate_shading: true,
        };
        let mut s = Settings::default();
        s.msaa.set(8, Origin::Key("M".into()));
        let technique = s.plan(&cornell_box()).unwrap().technique;
        let e = technique.check_device(&info).unwrap_err().to_string();
        assert_eq!(
            e,
            "viewer key M: 8 samples a pixel: device `llvmpipe` supports MSAA counts 1, 4 only; use one of them"
        );
        s.msaa.code(4);
        assert!(s.plan(&cornell_box()).unwrap().technique.check_device(&info).is_ok());
        s.path.code(RenderPath::Deferred);
        info.sample_rate_shading = false;
        let e = s.plan(&cornell_box()).unwrap().technique.check_device(&info).unwrap_err().to_string();
        assert!(e.contains("no sampleRateShading"), "{e}");
    }
}

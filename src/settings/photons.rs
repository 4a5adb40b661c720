//! The photon map's settings (`--photons N`, `--photon-radius R`,
//! `[render] photons`, `[render] photon_radius`; `raytrace::photons`,
//! lecture section 57): N from 0 (off, the default) to MAX_PHOTONS, r
//! finite and positive (by default `photons::default_radius`, a share of
//! the scene's size). Only the Whitted tracer gathers photons: like
//! `ray_depth` and `spp`, the other paths leave the setting unused (so a
//! scene file that turns photons on for the tracer still renders on
//! every path). With photons on, a light with the lecture's (a, b, c)
//! attenuation other than the inverse-square law, which photons cannot
//! follow, is refused by name.
//!
//! Oracle: the tests below.

use super::plan::refuse;
use super::{PlanError, Settings};
use crate::raytrace::photons::{default_radius, PhotonSettings, MAX_PHOTONS};
use crate::scene::{Scene, INVERSE_SQUARE};

impl Settings {
    /// The photon count and radius each in range.
    pub(super) fn check_photons(&self) -> Result<(), PlanError> {
        let n = self.photons.value;
        if n > MAX_PHOTONS {
            return refuse(
                &self.photons.origin,
                format!("{n} is out of range: photons must be 0 (off) to {MAX_PHOTONS}"),
            );
        }
        if let Some(r) = self.photon_radius.value.filter(|r| !r.is_finite() || *r <= 0.0) {
            return refuse(
                &self.photon_radius.origin,
                format!("{r} is out of range: the photon radius must be a positive distance in metres"),
            );
        }
        Ok(())
    }

    /// The photon map for `scene`, None when off.
    pub(super) fn photons_planned(&self, scene: &Scene) -> Result<Option<PhotonSettings>, PlanError> {
        if self.photons.value == 0 {
            return Ok(None);
        }
        let physical = |l: &crate::scene::Light| {
            matches!(l.kind, crate::scene::LightKind::Directional { .. }) || l.attenuation == INVERSE_SQUARE
        };
        if let Some(k) = scene.lights.iter().position(|l| !physical(l)) {
            let a = scene.lights[k].attenuation;
            return refuse(
                &self.photons.origin,
                format!(
                    "photons follow the inverse-square law, and light {} (the scene's [[light]] number {}) has \
                     attenuation [{}, {}, {}]: set its attenuation to [1, 0, 0], or photons = 0",
                    k,
                    k + 1,
                    a.x,
                    a.y,
                    a.z
                ),
            );
        }
        let radius = self.photon_radius.value.unwrap_or_else(|| default_radius(scene));
        Ok(Some(PhotonSettings { count: self.photons.value, radius }))
    }
}

#[cfg(test)]
mod tests {
    use super::super::plan::tests::{flag, refused};
    use super::super::{RenderPath, Settings};
    use crate::scene::cornell::cornell_box;

    #[test]
    fn photons_out_of_range_are_refused_by_name_and_unused_off_the_raytrace_path() {
        let mut s = Settings::default();
        s.photons.set(1000, flag("--photons"));
        assert_eq!(s.plan(&cornell_box()).unwrap().technique.ray_tree(), None);
        s.path.set(RenderPath::Raytrace, flag("--path"));
        let plan = s.plan(&cornell_box()).unwrap();
        let photons = plan.technique.ray_tree().unwrap().photons.unwrap();
        assert_eq!(photons.count, 1000);
        assert!(photons.radius > 0.0);
        s.photons.set(crate::raytrace::photons::MAX_PHOTONS + 1, flag("--photons"));
        assert!(refused(&s).starts_with("--photons: 1048577 is out of range"), "{}", refused(&s));
        s.photons.set(10, flag("--photons"));
        s.photon_radius.set(Some(-1.0), flag("--photon-radius"));
        assert!(refused(&s).starts_with("--photon-radius: -1 is out of range"), "{}", refused(&s));
        s.photon_radius.set(Some(0.05), flag("--photon-radius"));
        let plan = s.plan(&cornell_box()).unwrap();
        assert_eq!(plan.technique.ray_tree().unwrap().photons.unwrap().radius, 0.05);
        let mut scene = cornell_box();
        scene.lights[0].attenuation = glam::Vec3::new(1.0, 0.5, 0.0);
        let e = s.plan(&scene).unwrap_err().to_string();
        assert!(e.starts_with("--photons: photons follow the inverse-square law, and light 0"), "{e}");
    }
}

//! The frame plan: settings validated against a scene, once, here, with
//! every combination rule and limit of the renderer. What the plan's types
//! (`technique.rs`) cannot hold cannot be rendered: the deferred path has no shadow volumes
//! and no Gouraud shading, Gouraud shading has no shadows, a lightmap
//! shades only the forward path, SSAO runs only on the deferred path
//! (`ssao.rs` holds its ranges). The frame assembly (`render/`) matches
//! on the plan and never re-checks it; the CPU reference reads the same
//! plan. A refusal names where each setting involved came from (file and
//! line, flag, viewer key) and what to change.
//!
//! Oracle: the tests below (each rule refused with its origin named, and a
//! plan for every choice the viewer cycles).

pub use super::raytrace::RayTree;
pub use super::technique::{Counting, ForwardLighting, ForwardShadows, Path, PixelShading, Technique};
use super::{Aov, Origin, RenderPath, Settings, Shading, Shadows, Show, Visibility};
use crate::scene::color::Gamut;
use crate::scene::lighting::Model;
use crate::scene::stereo::Stereo;
use crate::scene::{Scene, MAX_LIGHTS};
use crate::vk::adapter::MAX_CLIP_PLANES;
use glam::Vec4;

/// The largest image side the renderer takes.
pub const MAX_IMAGE_SIDE: u32 = 16384;

/// A refused setting: where it came from and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{origin}: {message}")]
pub struct PlanError {
    pub origin: Origin,
    pub message: String,
}

/// What one frame is: the technique (what the renderer builds pipelines
/// for) and the per-frame options (which change without rebuilding).
#[derive(Debug, Clone, PartialEq)]
pub struct FramePlan {
    pub technique: Technique,
    pub frame: RenderOptions,
    /// A stereo pair instead of one view (never with the gamut's
    /// desaturation, which takes one factor for a whole picture).
    pub stereo: Option<Stereo>,
    /// G-buffer attachments to read back (only on the deferred path, one view).
    pub aovs: Vec<Aov>,
    /// Rendered by the software path (`software/`) with this visibility
    /// algorithm instead of on the GPU; `technique` is then the forward
    /// path's, the lighting the software path reproduces (its shadows, when
    /// any technique is named, are exact shadow rays).
    pub software: Option<Visibility>,
}

/// The per-frame options: what the viewer changes from frame to frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    pub width: u32,
    pub height: u32,
    /// Multiplies radiance before the tonemapping operator.
    pub exposure: f32,
    /// A G-buffer attachment only on the deferred path.
    pub show: Show,
    /// Also read back the linear HDR radiance.
    pub read_hdr: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions { width: 512, height: 512, exposure: super::DEFAULT_EXPOSURE, show: Show::Final, read_hdr: false }
    }
}

pub(super) fn refuse<T>(origin: &Origin, message: impl Into<String>) -> Result<T, PlanError> {
    Err(PlanError { origin: origin.clone(), message: message.into() })
}

impl Settings {
    /// Validate these settings for `scene` into the plan of its frames.
    pub fn plan(&self, scene: &Scene) -> Result<FramePlan, PlanError> {
        self.check_values()?;
        let (width, height) = self.size.value;
        let frame = RenderOptions {
            width,
            height,
            exposure: self.exposure.value,
            show: self.show.value,
            read_hdr: self.read_hdr,
        };
        let technique = self.technique(scene)?;
        self.csg_drawn(scene)?;
        let software = (self.path.value == RenderPath::Software).then_some(self.visibility.value);
        if software.is_some() {
            self.software_allowed()?;
        } else if matches!(self.visibility.origin, Origin::Flag(_)) {
            // A scene file may name the algorithm for a later `--path
            // software`, and a viewer key for a later path key; a flag
            // given for this run would do nothing.
            return refuse(
                &self.visibility.origin,
                format!(
                    "chooses the software path's visibility algorithm, and {} chooses the {} path: add --path software",
                    self.path.origin,
                    self.path.value.name()
                ),
            );
        }
        self.msaa_allowed(software.is_some())?;
        let stereo = self.stereo.value;
        if stereo.is_some() {
            if scene.camera.orthographic.is_some() {
                return refuse(
                    &self.stereo.origin,
                    "a stereo pair is two perspective views: the scene's camera is orthographic",
                );
            }
            if technique.gamut == Gamut::Desaturate {
                return refuse(
                    &self.stereo.origin,
                    format!(
                        "a stereo pair is rendered one view at a time, and the lecture's desaturation ({}) takes one \
                         factor for the whole picture: use gamut = \"clip\" with stereo",
                        self.gamut.origin
                    ),
                );
            }
            if !self.aovs.value.is_empty() {
                return refuse(&self.aovs.origin, "AOVs are one view's G-buffer: render the stereo pair without them");
            }
        }
        Ok(FramePlan { technique, frame, stereo, aovs: self.aovs.value.clone(), software })
    }

    /// Check each value on its own (its range or limit), before any
    /// combination: what a scene file is refused for when it loads, and the
    /// first step of `plan`.
    pub fn check_values(&self) -> Result<(), PlanError> {
        let (width, height) = self.size.value;
        let sides = 1..=MAX_IMAGE_SIDE;
        if !sides.contains(&width) || !sides.contains(&height) {
            return refuse(
                &self.size.origin,
                format!("{width}x{height} is out of range: width and height must be 1..={MAX_IMAGE_SIDE}"),
            );
        }
        let exposure = self.exposure.value;
        if !exposure.is_finite() || exposure <= 0.0 {
            return refuse(&self.exposure.origin, format!("{exposure} must be a positive number"));
        }
        // Checked whether or not the frame has shadow maps: a bad table is
        // refused where it was written.
        if let Err((key, message)) = self.shadow_maps.value.check() {
            return refuse(&self.shadow_maps.origin.sub(key), message);
        }
        if let Err((key, message)) = self.glow.value.check() {
            return refuse(&self.glow.origin.sub(key), message);
        }
        if let Err((key, message)) = self.ssao_params.value.check() {
            return refuse(&self.ssao_params.origin.sub(key), message);
        }
        self.check_msaa()?;
        self.check_tracers()?;
        self.check_photons()?;
        let planes = &self.clip_planes.value;
        if planes.len() > MAX_CLIP_PLANES as usize {
            return refuse(&self.clip_planes.origin, format!("{} planes; at most {MAX_CLIP_PLANES}", planes.len()));
        }
        for (i, p) in planes.iter().enumerate() {
            if !p.is_finite() || p.truncate().length() < 1e-9 {
                return refuse(
                    &self.clip_planes.origin,
                    format!("plane {} {:?} needs finite numbers and a non-zero normal (a, b, c)", i + 1, p.to_array()),
                );
            }
        }
        Ok(())
    }

    /// The path the settings ask for: the deferred one when AOVs or a
    /// G-buffer view need it and no path was chosen.
    fn path_asked(&self) -> Result<RenderPath, PlanError> {
        let needs_gbuffer = [
            (!self.aovs.value.is_empty()).then_some(&self.aovs.origin),
            self.show.value.is_attachment().then_some(&self.show.origin),
            self.ssao.value.then_some(&self.ssao.origin),
        ];
        if self.ssao.value && !self.path.is_default() && self.path.value != RenderPath::Deferred {
            return refuse(
                &self.ssao.origin,
                format!(
                    "SSAO probes the deferred path's G-buffer (depth and normals) and darkens its lighting pass's \
                     ambient term, and {} chooses the {} path: use path = \"deferred\", or turn SSAO off",
                    self.path.origin,
                    self.path.value.name()
                ),
            );
        }
        match (self.path.value, needs_gbuffer.into_iter().flatten().next()) {
            (RenderPath::Forward, Some(_)) if self.path.is_default() => Ok(RenderPath::Deferred),
            (RenderPath::Software | RenderPath::Raytrace | RenderPath::Pathtrace, Some(origin)) => refuse(
                origin,
                format!(
                    "shows the deferred path's G-buffer, and {} chooses the {} path, which has none: use path = \
                     \"deferred\"",
                    self.path.origin,
                    self.path.value.name()
                ),
            ),
            (RenderPath::Forward, Some(origin)) => refuse(
                origin,
                format!(
                    "shows the deferred path's G-buffer, and {} chooses the forward path: use path = \"deferred\"",
                    self.path.origin
                ),
            ),
            (path, _) => Ok(path),
        }
    }

    fn technique(&self, scene: &Scene) -> Result<Technique, PlanError> {
        if scene.lights.len() > MAX_LIGHTS {
            let count = scene.lights.len();
            return refuse(
                &Origin::Default,
                format!(
                    "scene `{}` has {count} lights; the renderer takes at most {MAX_LIGHTS}: remove some",
                    scene.name
                ),
            );
        }
        let clip_planes = self.clip_planes.value.clone();
        let lighting = self.lighting.value;
        let maps = (self.shadows.value == Shadows::Maps).then_some(self.shadow_maps.value);
        let shading = self.shading.value;
        let gouraud_refused = |what: &str| {
            refuse(
                &self.shading.origin,
                format!("Gouraud shading lights the vertices, and {what}: use phong or flat shading"),
            )
        };
        let pixel = match shading {
            Shading::Phong => PixelShading::Phong,
            Shading::Flat => PixelShading::Flat,
            Shading::Gouraud => {
                let glossy = scene.objects.iter().find(|o| {
                    let model = lighting.unwrap_or(o.material.lighting.model);
                    !matches!(model, Model::Lambert | Model::Hemispherical)
                });
                if let Some(o) = glossy {
                    let model = lighting.unwrap_or(o.material.lighting.model);
                    return gouraud_refused(&format!(
                        "object `{}` uses the {} model ({}), and Gouraud shading interpolates irradiance, which only \
                         a Lambertian material can use; or use the lambert model",
                        o.name,
                        model.name(),
                        if lighting.is_some() { self.lighting.origin.to_string() } else { "its material".into() }
                    ));
                }
                PixelShading::Phong
            }
        };
        let path = match self.path_asked()? {
            RenderPath::Deferred => {
                if self.shadows.value.volumes() {
                    return refuse(
                        &self.shadows.origin,
                        format!(
                            "the deferred path ({}) takes shadow maps, not shadow volumes: use shadows = \"maps\", or \
                             path = \"forward\" for volumes",
                            self.path.origin
                        ),
                    );
                }
                if shading == Shading::Gouraud {
                    return gouraud_refused(&format!("the deferred path ({}) lights pixels", self.path.origin));
                }
                if self.lightmap.value {
                    return refuse(
                        &self.lightmap.origin,
                        format!(
                            "a lightmap renders through the forward path, and {} chooses the deferred one: use path = \"forward\"",
                            self.path.origin
                        ),
                    );
                }
                let position = self.position.value;
                let ssao = self.ssao.value.then_some(self.ssao_params.value);
                Path::Deferred { shading: pixel, position, maps, ssao }
            }
            // The software path reproduces the forward path's lighting.
            RenderPath::Forward | RenderPath::Software => {
                let lighting = match (shading, self.shadows.value) {
                    (Shading::Gouraud, Shadows::None) => ForwardLighting::Gouraud,
                    (Shading::Gouraud, shadows) => {
                        return gouraud_refused(&format!(
                            "shadows ({} = {}) fall inside triangles",
                            self.shadows.origin,
                            shadows.name()
                        ))
                    }
                    (_, Shadows::None) => ForwardLighting::PerPixel { shading: pixel, shadows: ForwardShadows::None },
                    (_, Shadows::Maps) => ForwardLighting::PerPixel {
                        shading: pixel,
                        shadows: ForwardShadows::Maps(maps.expect("checked above")),
                    },
                    (_, volumes) => {
                        self.volumes_allowed(scene, &clip_planes)?;
                        let counting = if volumes == Shadows::VolumesDepthPass {
                            Counting::DepthPass
                        } else {
                            Counting::DepthFail
                        };
                        let shadows = ForwardShadows::Volumes { counting, open_casters: self.open_casters.value };
                        ForwardLighting::PerPixel { shading: pixel, shadows }
                    }
                };
                Path::Forward { lighting, baked: self.lightmap.value }
            }
            RenderPath::Raytrace => {
                self.raytrace_allowed(scene, &clip_planes)?;
                let shadow_rays = self.shadows.is_default() || self.shadows.value != Shadows::None;
                Path::Raytrace(RayTree {
                    depth: self.ray_depth.value,
                    shadow_rays,
                    photons: self.photons_planned(scene)?,
                    true_surfaces: self.true_surfaces.value,
                })
            }
            RenderPath::Pathtrace => {
                self.raytrace_allowed(scene, &clip_planes)?;
                self.pathtrace_allowed(scene)?;
                Path::Pathtrace { spp: self.spp.value, true_surfaces: self.true_surfaces.value }
            }
        };
        let glow = self.glow_planned(scene)?;
        let (msaa, anisotropy) = (self.msaa.clone(), self.anisotropy.value);
        Ok(Technique {
            path,
            clip_planes,
            lighting,
            gamut: self.gamut.value,
            bump_correction: self.bump_correction.value,
            glow,
            msaa,
            anisotropy,
        })
    }

    /// What the software path does not do: the depth view, lightmaps and
    /// stereo pairs (G-buffer views and AOVs are refused by `path_asked`).
    fn software_allowed(&self) -> Result<(), PlanError> {
        let path = &self.path.origin;
        if self.show.value == Show::Depth {
            return refuse(
                &self.show.origin,
                format!(
                    "the software path ({path}) shows the final image only: use show = \"final\" or path = \"forward\""
                ),
            );
        }
        if self.lightmap.value {
            return refuse(
                &self.lightmap.origin,
                format!("the software path ({path}) does not shade with lightmaps: use path = \"forward\""),
            );
        }
        if self.stereo.value.is_some() {
            return refuse(
                &self.stereo.origin,
                format!("the software path ({path}) renders one view: use path = \"forward\" for a stereo pair"),
            );
        }
        Ok(())
    }

    fn volumes_allowed(&self, scene: &Scene, clip_planes: &[Vec4]) -> Result<(), PlanError> {
        if scene.camera.orthographic.is_some() {
            return refuse(
                &self.shadows.origin,
                format!(
                    "scene `{}`: shadow volumes need a perspective camera (their far caps lie at infinity); use a \
                     perspective camera or shadows \"none\"",
                    scene.name
                ),
            );
        }
        if !clip_planes.is_empty() {
            return refuse(
                &self.shadows.origin,
                format!(
                    "shadow volumes do not take clip planes ({}): a cut caster would still cast its whole volume; use \
                     shadows \"maps\", which draws the cut casters",
                    self.clip_planes.origin
                ),
            );
        }
        Ok(())
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::scene::cornell::cornell_box;
    use crate::settings::ShadowMapSettings;

    pub(crate) fn flag(name: &str) -> Origin {
        Origin::Flag(name.into())
    }

    /// The refusal of `settings` for the Cornell box, as printed.
    pub(crate) fn refused(settings: &Settings) -> String {
        settings.plan(&cornell_box()).expect_err("refused").to_string()
    }

    #[test]
    fn the_default_settings_plan_the_default_technique() {
        let plan = Settings::default().plan(&cornell_box()).unwrap();
        assert_eq!(plan.technique, Technique::default());
        assert_eq!(plan.frame, RenderOptions::default());
    }

    #[test]
    fn gouraud_with_shadows_names_both_settings() {
        let mut s = Settings::default();
        s.shading.set(Shading::Gouraud, Origin::File { path: "a.toml".into(), line: 7, key: "render.shading".into() });
        s.shadows.set(Shadows::Maps, flag("--shadows"));
        let e = refused(&s);
        assert!(e.starts_with("a.toml:7: render.shading: Gouraud"), "{e}");
        assert!(e.contains("--shadows = maps"), "{e}");
    }

    #[test]
    fn the_deferred_path_refuses_volumes_gouraud_and_lightmaps() {
        for change in [
            |s: &mut Settings| s.shadows.set(Shadows::Volumes, Origin::Flag("--shadows".into())),
            |s: &mut Settings| s.shading.set(Shading::Gouraud, Origin::Flag("--shading".into())),
            |s: &mut Settings| s.lightmap.set(true, Origin::Flag("--lightmap".into())),
        ] {
            let mut s = Settings::default();
            s.path.set(RenderPath::Deferred, flag("--path"));
            change(&mut s);
            let e = refused(&s);
            assert!(e.contains("--path"), "{e}");
        }
    }

    #[test]
    fn volumes_refuse_clip_planes_and_orthographic_cameras() {
        let mut s = Settings::default();
        s.shadows.set(Shadows::Volumes, flag("--shadows"));
        s.clip_planes.set(vec![Vec4::new(0.0, 1.0, 0.0, -0.2)], flag("--clip"));
        assert!(refused(&s).starts_with("--shadows: shadow volumes do not take clip planes (--clip)"));
        let mut scene = cornell_box();
        scene.camera.orthographic = Some(1.0);
        s.clip_planes.code(Vec::new());
        assert!(s.plan(&scene).unwrap_err().message.contains("perspective camera"));
    }

    #[test]
    fn limits_are_refused_where_they_were_set() {
        let mut s = Settings::default();
        s.size.set((0, 5), flag("--size"));
        assert!(refused(&s).starts_with("--size: 0x5 is out of range"));
        let mut s = Settings::default();
        s.size.code((MAX_IMAGE_SIDE + 1, 1));
        assert!(refused(&s).contains("out of range"));
        let mut s = Settings::default();
        s.clip_planes.set(vec![Vec4::W; MAX_CLIP_PLANES as usize + 1], flag("--clip"));
        assert!(refused(&s).starts_with("--clip: 9 planes"));
        s.clip_planes.set(vec![Vec4::new(0.0, 0.0, 0.0, 1.0)], flag("--clip"));
        assert!(refused(&s).contains("non-zero normal"));
        let mut s = Settings::default();
        s.shadows.code(Shadows::Maps);
        s.shadow_maps.code(ShadowMapSettings { pcf: 4, ..Default::default() });
        assert!(refused(&s).starts_with("the program: 4 must be odd"));
        s.shadow_maps.origin = Origin::File { path: "m.toml".into(), line: 6, key: "render.shadow_maps".into() };
        assert!(refused(&s).starts_with("m.toml:6: render.shadow_maps.pcf: 4 must be odd"));
        let mut scene = cornell_box();
        let light = scene.lights[0];
        scene.lights.resize(MAX_LIGHTS + 1, light);
        assert!(Settings::default().plan(&scene).unwrap_err().message.contains("at most 64"));
    }

    #[test]
    fn a_gbuffer_view_or_aovs_choose_the_deferred_path_unless_told_otherwise() {
        let mut s = Settings::default();
        s.show.set(Show::Albedo, Origin::Key("Tab".into()));
        assert!(s.plan(&cornell_box()).unwrap().technique.deferred().is_some());
        s.path.set(RenderPath::Forward, flag("--path"));
        assert!(refused(&s).starts_with("viewer key Tab: shows the deferred path's G-buffer, and --path"));
    }

    #[test]
    fn gouraud_refuses_glossy_materials_named_by_object_or_override() {
        let mut s = Settings::default();
        s.shading.set(Shading::Gouraud, flag("--shading"));
        assert!(s.plan(&cornell_box()).is_ok(), "the Cornell box is Lambertian");
        s.lighting.set(Some(Model::CookTorrance), flag("--lighting"));
        let e = refused(&s);
        assert!(e.contains("cook-torrance model (--lighting)"), "{e}");
    }

    #[test]
    fn stereo_refuses_desaturation_and_aovs() {
        let mut s = Settings::default();
        s.stereo.set(
            Some(Stereo { rig: Default::default(), output: crate::scene::stereo::StereoOutput::Anaglyph }),
            flag("--stereo"),
        );
        s.gamut.set(Gamut::Desaturate, flag("--gamut"));
        assert!(refused(&s).contains("(--gamut)"));
        s.gamut.code(Gamut::Clip);
        s.aovs.set(vec![Aov::Albedo], flag("--aov"));
        assert!(refused(&s).starts_with("--aov: AOVs are one view's"));
    }

    #[test]
    fn the_software_path_plans_the_forward_lighting_and_refuses_what_it_does_not_do() {
        let mut s = Settings::default();
        s.path.set(RenderPath::Software, flag("--path"));
        s.visibility.set(Visibility::Bsp, flag("--visibility"));
        let plan = s.plan(&cornell_box()).unwrap();
        assert_eq!((plan.software, plan.technique), (Some(Visibility::Bsp), Technique::default()));
        type Change = (fn(&mut Settings), &'static str);
        let changes: [Change; 5] = [
            (|s: &mut Settings| s.aovs.set(vec![Aov::Id], Origin::Flag("--aov".into())), "--aov: shows the deferred"),
            (|s: &mut Settings| s.show.set(Show::Normal, Origin::Flag("--show".into())), "--show: shows the deferred"),
            (|s: &mut Settings| s.show.set(Show::Depth, Origin::Flag("--show".into())), "--show: the software path"),
            (|s: &mut Settings| s.lightmap.set(true, Origin::Flag("--lightmap".into())), "--lightmap: the software"),
            (
                |s: &mut Settings| {
                    s.stereo.set(
                        Some(Stereo { rig: Default::default(), output: crate::scene::stereo::StereoOutput::Anaglyph }),
                        Origin::Flag("--stereo".into()),
                    )
                },
                "--stereo: the software path",
            ),
        ];
        for (change, origin) in changes {
            let mut refused_settings = s.clone();
            change(&mut refused_settings);
            let e = refused(&refused_settings);
            assert!(e.starts_with(origin) && e.contains("--path"), "{e}");
        }
        let forward = Settings::default().plan(&cornell_box()).unwrap();
        assert_eq!(forward.software, None);
        // A visibility flag on another path would do nothing: refused; a
        // file's or a key's waits for the software path.
        let mut flagged = Settings::default();
        flagged.visibility.set(Visibility::Painter, flag("--visibility"));
        assert!(refused(&flagged).starts_with("--visibility: chooses the software path's"));
        flagged.visibility.set(Visibility::Painter, Origin::Key("7".into()));
        assert_eq!(flagged.plan(&cornell_box()).unwrap().software, None);
    }

    #[test]
    fn every_shadow_and_shading_choice_plans_or_is_refused_by_a_rule() {
        for &shadows in Shadows::ALL {
            for &shading in Shading::ALL {
                for &path in RenderPath::ALL {
                    let mut s = Settings::default();
                    s.shadows.code(shadows);
                    s.shading.code(shading);
                    s.path.code(path);
                    match s.plan(&cornell_box()) {
                        // The ray tracer's shadows are shadow rays.
                        Ok(p) if path == RenderPath::Raytrace => {
                            assert_eq!(p.technique.ray_tree().unwrap().shadow_rays, shadows != Shadows::None);
                            assert_eq!(p.technique.shading(), shading);
                        }
                        Ok(p) if path == RenderPath::Pathtrace => assert_eq!(p.technique.shading(), shading),
                        Ok(p) => {
                            assert_eq!(p.technique.shadows(), shadows);
                            assert_eq!(p.technique.shading(), shading);
                        }
                        Err(e) if matches!(path, RenderPath::Raytrace | RenderPath::Pathtrace) => {
                            assert!(shading != Shading::Phong, "{e}")
                        }
                        Err(e) => assert!(shading == Shading::Gouraud || shadows.volumes(), "{e}"),
                    }
                }
            }
        }
    }
}

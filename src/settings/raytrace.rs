//! What the Whitted ray tracer (`--path raytrace`, `raytrace/whitted`)
//! takes and refuses. Its shadows are shadow rays, always exact, so the
//! raster shadow techniques have nothing to choose there: a file's or
//! flag's `maps` or `volumes` name shadow rays (as on the software path),
//! and only `shadows = "none"` said outright turns them off. It shades
//! every hit with interpolated normals (no Gouraud or flat shading), reads
//! the base-colour texture and vertex colours (`raytrace/trace_scene.rs`)
//! but no other texture slot: a metallic-roughness, normal, bump,
//! occlusion or emissive texture is refused by name, not ignored, since
//! ignoring it would change the image without a word (and the path
//! tracer's oracle reads the metallic-roughness texture). No alpha masks or
//! blending (glass is its transparency), no clip planes, lightmaps or MSAA
//! (one primary ray a pixel), and no animation (its
//! BVH is built at rest); each is refused with the object or setting
//! named. Both tracers light with the scene's environment (the Whitted
//! tracer as the raster paths' IBL does, the path tracer by importance
//! sampling it: `raytrace/whitted`, `raytrace/pathtrace`), so it is not
//! refused. The path tracer (`--path pathtrace`) refuses the same, and what
//! it does not sample: mirrors and glass, a lighting override (it shades
//! every material by its own BRDF, as `reference::pathtrace`, its oracle,
//! does), and frames past `MAX_ACCUMULATED_PIXELS`.
//!
//! Oracle: the tests below.

use super::plan::{refuse, PlanError};
use super::{Settings, Shading};
use crate::scene::{AlphaMode, Optics, Scene};
use glam::Vec4;

/// The most pixels the path tracer accumulates (4096 × 4096: 256 MiB of sums).
pub const MAX_ACCUMULATED_PIXELS: u64 = 4096 * 4096;

/// The Whitted tracer's ray tree (lecture section 57).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayTree {
    /// The deepest ray: 1 is the primary ray alone (`ray_tree::DEPTHS`).
    pub depth: u32,
    /// Shadow rays to every light (off only when `shadows = "none"` was
    /// said outright: maps and volumes name shadow rays here, as on the
    /// software path).
    pub shadow_rays: bool,
    /// The photon map gathered at diffuse hits (`settings/photons.rs`).
    pub photons: Option<crate::raytrace::photons::PhotonSettings>,
    /// Bézier surfaces (the teapot's) hit directly, not their
    /// tessellation (`Settings::true_surfaces`).
    pub true_surfaces: bool,
}

impl Settings {
    /// The tracers' values each in its range (`check_values`' part).
    pub(super) fn check_tracers(&self) -> Result<(), PlanError> {
        let depths = crate::raytrace::ray_tree::DEPTHS;
        if !depths.contains(&self.ray_depth.value) {
            return refuse(
                &self.ray_depth.origin,
                format!("{} is out of range: the ray tree's depth must be {depths:?}", self.ray_depth.value),
            );
        }
        let spps = crate::raytrace::pathtrace::SPP;
        if !spps.contains(&self.spp.value) {
            return refuse(
                &self.spp.origin,
                format!("{} is out of range: samples a pixel a frame must be {spps:?}", self.spp.value),
            );
        }
        Ok(())
    }

    /// Whether this path's tracer meets `o` as its true surface, not its
    /// triangles: the Whitted tracer an analytic sphere, both tracers the
    /// Bézier patches of an object that has them, with `true_surfaces`
    /// (`trace_scene::traced_as_triangles`).
    fn meets_unmapped(&self, o: &crate::scene::Object) -> bool {
        let sphere = self.path.value == super::RenderPath::Raytrace && o.analytic_sphere().is_some();
        sphere || self.true_surfaces.value && o.patches.is_some()
    }

    pub(super) fn raytrace_allowed(&self, scene: &Scene, clip_planes: &[Vec4]) -> Result<(), PlanError> {
        let path = &self.path.origin;
        let tracer = format!("the {} path ({path})", self.path.value.name());
        if self.shading.value != Shading::Phong {
            return refuse(
                &self.shading.origin,
                format!(
                    "{tracer} takes no shading method (the Whitted tracer interpolates normals, the path \
                     tracer takes the face's): leave shading = \"phong\", or use path = \"forward\""
                ),
            );
        }
        if !clip_planes.is_empty() {
            return refuse(
                &self.clip_planes.origin,
                format!("{tracer} does not clip: remove the clip planes or use path = \"forward\""),
            );
        }
        if self.lightmap.value {
            return refuse(
                &self.lightmap.origin,
                format!("{tracer} does not shade with lightmaps: use path = \"forward\""),
            );
        }
        // The depth view would cull the trace, and with it a frame of the
        // path tracer's accumulation.
        if self.show.value == crate::settings::Show::Depth {
            return refuse(&self.show.origin, format!("{tracer} shows the final image only: use show = \"final\""));
        }
        if self.msaa.value > 1 {
            return refuse(
                &self.msaa.origin,
                format!("{tracer} traces one camera ray a pixel, not MSAA's samples: use msaa = 1"),
            );
        }
        if scene.animation.is_some() {
            return refuse(
                path,
                format!(
                    "scene `{}` is animated, and the ray tracers build their BVH once, at rest: use path = \
                     \"forward\"",
                    scene.name
                ),
            );
        }
        for o in &scene.objects {
            let m = &o.material;
            let unread = [
                (m.metallic_roughness_texture.is_some(), "a metallic-roughness texture"),
                (m.normal_texture.is_some(), "a normal map"),
                (m.bump.is_some(), "a bump map"),
                (m.occlusion_texture.is_some(), "an occlusion texture"),
                (m.emissive_texture.is_some(), "an emissive texture"),
            ];
            let what = if let Some((_, slot)) = unread.iter().find(|(has, _)| *has) {
                format!(
                    "has {slot}, which the ray tracers do not read (they read the base-colour texture and vertex \
                     colours only)"
                )
            } else if m.alpha_mode != AlphaMode::Opaque {
                "is alpha-masked or blended, which the ray tracers do not do (glass is its transparency)".into()
            } else if (m.base_color_texture.is_some() || !o.mesh.colors.is_empty()) && self.meets_unmapped(o) {
                "is textured or vertex-coloured, but the tracer meets the object as its true surface (a sphere or \
                 Bézier patches), which has no texture coordinates"
                    .into()
            } else {
                continue;
            };
            return refuse(
                path,
                format!(
                    "scene `{}`: object `{}`'s material {what}: use path = \"forward\", or a material without it",
                    scene.name, o.name
                ),
            );
        }
        if let Some(solid) = scene.csg.iter().find(|s| s.materials.iter().any(|m| m.textures().next().is_some())) {
            return refuse(
                path,
                format!(
                    "scene `{}`: CSG solid `{}` has a textured material, and the ray tracers shade solids by \
                     their base colour alone: remove its textures",
                    scene.name, solid.name
                ),
            );
        }
        let triangles: u64 = scene.objects.iter().map(|o| o.mesh.positions.len() as u64 / 3).sum();
        let most = crate::raytrace::trace_scene::MAX_TRIANGLES;
        if triangles > most {
            return refuse(
                path,
                format!(
                    "scene `{}` has {triangles} triangles, more than the ray tracers' {most} (their per-triangle \
                     records fill one storage buffer): simplify it, or use path = \"forward\"",
                    scene.name
                ),
            );
        }
        let texels = crate::raytrace::trace_scene::base_color_texels(scene);
        let most = crate::raytrace::trace_scene::MAX_TEXELS;
        if texels > most {
            return refuse(
                path,
                format!(
                    "scene `{}`'s base-colour textures hold {texels} texels, more than the ray tracers' texel \
                     buffer's {most}: use smaller textures, or path = \"forward\"",
                    scene.name
                ),
            );
        }
        Ok(())
    }

    /// What the path tracer adds to the Whitted tracer's refusals: it
    /// shades each material by its own BRDF (as `reference::pathtrace`,
    /// its oracle, does), so a lighting override is refused, and it has no
    /// perfect mirrors or glass.
    pub(super) fn pathtrace_allowed(&self, scene: &Scene) -> Result<(), PlanError> {
        let path = &self.path.origin;
        let (w, h) = self.size.value;
        if w as u64 * h as u64 > MAX_ACCUMULATED_PIXELS {
            return refuse(
                &self.size.origin,
                format!(
                    "the path tracer ({path}) keeps a 16-byte sum a pixel across frames: {w}x{h} is more than its \
                     {MAX_ACCUMULATED_PIXELS} pixels; use a smaller size"
                ),
            );
        }
        if let Some(model) = self.lighting.value {
            return refuse(
                &self.lighting.origin,
                format!(
                    "the path tracer ({path}) shades each material by its own model, not one for all ({}): remove \
                     the lighting override",
                    model.name()
                ),
            );
        }
        let solids = scene.csg.iter().flat_map(|s| s.materials.iter().map(move |m| (&s.name, m)));
        let mut materials = scene.objects.iter().map(|o| (&o.name, &o.material)).chain(solids);
        if let Some((name, _)) = materials.find(|(_, m)| m.optics != Optics::Opaque) {
            return refuse(
                path,
                format!(
                    "scene `{}`: object `{}` is a mirror or glass, which the path tracer does not sample: use path \
                     = \"raytrace\"",
                    scene.name, name
                ),
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::plan::tests::{flag, refused};
    use super::super::{RenderPath, Settings, Shading, Shadows};
    use super::RayTree;
    use crate::scene::cornell::cornell_box;

    fn raytrace() -> Settings {
        let mut s = Settings::default();
        s.path.set(RenderPath::Raytrace, flag("--path"));
        s
    }

    #[test]
    fn shadow_rays_are_on_unless_none_is_said_outright() {
        let tree = |s: &Settings| s.plan(&cornell_box()).unwrap().technique.ray_tree().unwrap();
        let mut s = raytrace();
        assert_eq!(
            tree(&s),
            RayTree {
                depth: crate::raytrace::ray_tree::DEFAULT_DEPTH,
                shadow_rays: true,
                photons: None,
                true_surfaces: true,
            }
        );
        s.shadows.set(Shadows::Maps, flag("--shadows"));
        assert!(tree(&s).shadow_rays);
        s.shadows.set(Shadows::None, flag("--shadows"));
        assert!(!tree(&s).shadow_rays);
    }

    #[test]
    fn true_surfaces_are_on_unless_a_file_or_flag_turns_them_off() {
        use crate::settings::plan::Path;
        let plan = |s: &Settings| s.plan(&cornell_box()).unwrap().technique.path;
        let mut s = raytrace();
        assert!(
            plan(&s)
                == Path::Raytrace(RayTree {
                    true_surfaces: true,
                    ..s.plan(&cornell_box()).unwrap().technique.ray_tree().unwrap()
                })
        );
        s.true_surfaces.set(false, flag("--true-surfaces"));
        assert!(!s.plan(&cornell_box()).unwrap().technique.ray_tree().unwrap().true_surfaces);
        s.path.set(RenderPath::Pathtrace, flag("--path"));
        assert_eq!(plan(&s), Path::Pathtrace { spp: 1, true_surfaces: false });
        let text = "[camera]\nposition = [0, 1, 3]\nlook_at = [0, 0, 0]\n[render]\ntrue_surfaces = false\n\
                    [[object]]\nname = \"pot\"\nshape = \"teapot\"\n";
        let (scene, settings) = crate::settings::file::parse("pot.toml", text).unwrap();
        assert!(scene.objects[0].patches.as_ref().is_some_and(|p| p.len() == 32), "the teapot keeps its nets");
        assert!(!settings.true_surfaces.value);
        assert!(format!("{:?}", settings.true_surfaces.origin).contains("render.true_surfaces"));
    }

    #[test]
    fn both_tracers_plan_a_scene_with_an_environment() {
        let mut scene = cornell_box();
        scene.environment = Some(crate::scene::environment::Environment::default());
        for path in [RenderPath::Raytrace, RenderPath::Pathtrace] {
            let mut s = raytrace();
            s.path.set(path, flag("--path"));
            assert!(s.plan(&scene).is_ok(), "{}", path.name());
        }
    }

    #[test]
    fn what_the_ray_tracer_does_not_do_is_refused_by_name() {
        let mut s = raytrace();
        s.shading.set(Shading::Flat, flag("--shading"));
        assert!(refused(&s).starts_with("--shading: the raytrace path (--path)"), "{}", refused(&s));
        let mut s = raytrace();
        s.clip_planes.set(vec![glam::Vec4::Y], flag("--clip"));
        assert!(refused(&s).starts_with("--clip: the raytrace path (--path) does not clip"));
        let mut s = raytrace();
        s.ray_depth.set(0, flag("--ray-depth"));
        assert!(refused(&s).starts_with("--ray-depth: 0 is out of range"), "{}", refused(&s));
        let mut s = raytrace();
        s.aovs.set(vec![crate::settings::Aov::Albedo], flag("--aov"));
        assert!(refused(&s).contains("chooses the raytrace path, which has none"), "{}", refused(&s));
        let mut scene = cornell_box();
        scene.objects[0].material.alpha_mode = crate::scene::AlphaMode::Blend;
        let e = raytrace().plan(&scene).unwrap_err().to_string();
        assert!(e.contains(&format!("object `{}`'s material is alpha-masked", scene.objects[0].name)), "{e}");
    }

    #[test]
    fn both_tracers_take_base_colour_textures_and_vertex_colours_and_refuse_the_other_slots_by_name() {
        use crate::scene::material::{Sampler, Texture};
        let mut scene = cornell_box();
        scene.textures.push(Texture {
            name: "t".into(),
            width: 1,
            height: 1,
            rgba: vec![255; 4],
            sampler: Sampler::default(),
        });
        scene.objects[0].material.base_color_texture = Some(0);
        let colours = vec![glam::Vec4::ONE; scene.objects[1].mesh.positions.len()];
        std::sync::Arc::make_mut(&mut scene.objects[1].mesh).colors = colours;
        for path in [RenderPath::Raytrace, RenderPath::Pathtrace] {
            let mut s = raytrace();
            s.path.set(path, flag("--path"));
            assert!(s.plan(&scene).is_ok(), "{}: {:?}", path.name(), s.plan(&scene).err());
        }
        type Give = fn(&mut crate::scene::Material);
        let slots: [(Give, &str); 4] = [
            (|m| m.normal_texture = Some((0, 1.0)), "has a normal map"),
            (|m| m.metallic_roughness_texture = Some(0), "has a metallic-roughness texture"),
            (|m| m.occlusion_texture = Some((0, 1.0)), "has an occlusion texture"),
            (|m| m.emissive_texture = Some(0), "has an emissive texture"),
        ];
        for (set, what) in slots {
            let mut refused_scene = scene.clone();
            set(&mut refused_scene.objects[2].material);
            let e = raytrace().plan(&refused_scene).unwrap_err().to_string();
            let named =
                format!("object `{}`'s material {what}, which the ray tracers do not read", scene.objects[2].name);
            assert!(e.starts_with("--path: ") && e.contains(&named), "{e}");
        }
        let mut huge = scene.clone();
        let side = 4096;
        huge.textures[0] = Texture { width: side, height: side, rgba: Vec::new(), ..huge.textures[0].clone() };
        let e = raytrace().plan(&huge).unwrap_err().to_string();
        assert!(e.contains("more than the ray tracers' texel buffer's"), "{e}");
        // A textured true sphere: the Whitted tracer meets the sphere
        // itself, which has no UVs; the path tracer its tessellation.
        let mut ball = scene.clone();
        let mesh = crate::scene::primitives::sphere(1.0, 8);
        let mut object = crate::scene::Object::new("ball", mesh, scene.objects[0].material);
        object.sphere = Some(1.0);
        ball.objects.push(object);
        let e = raytrace().plan(&ball).unwrap_err().to_string();
        assert!(e.contains("object `ball`'s material is textured or vertex-coloured, but the tracer meets"), "{e}");
        let mut s = raytrace();
        s.path.set(RenderPath::Pathtrace, flag("--path"));
        assert!(s.plan(&ball).is_ok(), "{:?}", s.plan(&ball).err());
        // Past the triangle records' buffer.
        let mut dense = cornell_box();
        let triangles = crate::raytrace::trace_scene::MAX_TRIANGLES as usize + 1;
        let mesh = crate::scene::Mesh { positions: vec![glam::Vec3::ZERO; 3 * triangles], ..Default::default() };
        dense.objects.push(crate::scene::Object::new("dense", mesh, scene.objects[1].material));
        let e = raytrace().plan(&dense).unwrap_err().to_string();
        assert!(e.contains("triangles, more than the ray tracers'"), "{e}");
    }
}

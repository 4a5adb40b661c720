//! CSG solids (`shape = "csg"`, scene::csg) against the render paths: the
//! ray tracers (`raytrace`, `pathtrace`) intersect them by interval lists
//! (raytrace::csg, csg.glsl) alongside the triangles; every other path
//! draws triangles (forward, deferred, software), and a CSG solid has
//! none, so a scene with one is refused there by the plan, naming the
//! solid, where it was given, the path's origin and the ray-tracing paths
//! as the fix, rather than drawn without it.
//!
//! Oracle: the test below.

use super::plan::refuse;
use super::{PlanError, RenderPath, Settings};
use crate::scene::Scene;

impl Settings {
    pub(super) fn csg_drawn(&self, scene: &Scene) -> Result<(), PlanError> {
        let Some(solid) = scene.csg.first() else { return Ok(()) };
        if matches!(self.path.value, RenderPath::Raytrace | RenderPath::Pathtrace) {
            return Ok(());
        }
        refuse(
            &self.path.origin,
            format!(
                "chooses the {} path, which draws triangles, and object `{}` ({}) is a CSG solid, which only ray tracing draws: remove it, or render it with path = \"raytrace\" or \"pathtrace\"",
                self.path.value.name(),
                solid.name,
                solid.source
            ),
        )
    }
}

#[cfg(test)]
mod tests {
    use crate::settings::{file, RenderPath};

    #[test]
    fn a_raster_path_refuses_a_csg_solid_by_name_and_the_tracers_take_it() {
        let text = "[camera]\nposition = [0, 1, 3]\nlook_at = [0, 0, 0]\n[[object]]\nname = \"drilled\"\nshape = \"csg\"\n\
                    csg = { op = \"difference\", a = { shape = \"sphere\" }, b = { shape = \"cylinder\", radius = 0.2 } }\n\
                    [[light]]\nkind = \"point\"\nposition = [1, 2, 2]\nintensity = [1, 1, 1]\n";
        let (scene, mut settings) = file::parse("drill.toml", text).unwrap();
        assert_eq!(scene.csg.len(), 1);
        assert_eq!(scene.csg[0].tree.leaves(), 2);
        let e = settings.plan(&scene).unwrap_err().to_string();
        assert!(e.contains("object `drilled` (drill.toml:4) is a CSG solid") && e.contains("forward path"), "{e}");
        assert!(e.contains("path = \"raytrace\" or \"pathtrace\""), "{e}");
        for path in [RenderPath::Raytrace, RenderPath::Pathtrace] {
            settings.path.set(path, crate::settings::plan::tests::flag("--path"));
            assert!(settings.plan(&scene).is_ok(), "{:?}", settings.plan(&scene).err());
        }
        // A glass solid: the Whitted tracer takes it, the path tracer refuses it by name.
        let mut glass = scene.clone();
        glass.csg[0].materials[0].optics = crate::scene::Optics::Glass { ior: 1.5, tint: glam::Vec3::ONE };
        let e = settings.plan(&glass).unwrap_err().to_string();
        assert!(e.contains("object `drilled` is a mirror or glass"), "{e}");
        settings.path.set(RenderPath::Raytrace, crate::settings::plan::tests::flag("--path"));
        assert!(settings.plan(&glass).is_ok());
    }
}

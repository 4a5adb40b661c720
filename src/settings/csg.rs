//! CSG solids (`shape = "csg"`, scene::csg) against the render paths:
//! every path so far draws triangles (forward, deferred, software), and a
//! CSG solid has none (it is ray traced by interval lists, raytrace::csg),
//! so a scene with one is refused by the plan, naming the solid, where it
//! was given and the path's origin, rather than drawn without it. The
//! ray-tracing paths of issue 18 take them when they land.
//!
//! Oracle: the test below.

use super::plan::refuse;
use super::{PlanError, Settings};
use crate::scene::Scene;

impl Settings {
    pub(super) fn csg_drawn(&self, scene: &Scene) -> Result<(), PlanError> {
        let Some(solid) = scene.csg.first() else { return Ok(()) };
        refuse(
            &self.path.origin,
            format!(
                "chooses the {} path, which draws triangles, and object `{}` ({}) is a CSG solid, which only ray tracing draws: remove it, or render it with a ray-tracing path",
                self.path.value.name(),
                solid.name,
                solid.source
            ),
        )
    }
}

#[cfg(test)]
mod tests {
    use crate::settings::file;

    #[test]
    fn a_raster_path_refuses_a_csg_solid_by_name() {
        let text = "[camera]\nposition = [0, 1, 3]\nlook_at = [0, 0, 0]\n[[object]]\nname = \"drilled\"\nshape = \"csg\"\n\
                    csg = { op = \"difference\", a = { shape = \"sphere\" }, b = { shape = \"cylinder\", radius = 0.2 } }\n";
        let (scene, settings) = file::parse("drill.toml", text).unwrap();
        assert_eq!(scene.csg.len(), 1);
        assert_eq!(scene.csg[0].tree.leaves(), 2);
        let e = settings.plan(&scene).unwrap_err().to_string();
        assert!(e.contains("object `drilled` (drill.toml:4) is a CSG solid") && e.contains("forward path"), "{e}");
    }
}

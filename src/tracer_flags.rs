//! The command line's ray-tracing flags (`--ray-depth`, `--spp`,
//! `--photons`, `--photon-radius`, `--true-surfaces`; lecture sections
//! 57–63, `src/raytrace/`), shared by `render` and `view`: each value set
//! over the scene file's `[render]`, with its flag as its origin, so the
//! plan's refusals name it. Oracle: tests/cli.rs and the tracers' settings
//! tests (`settings/raytrace.rs`, `settings/photons.rs`).

use crate::cli::{flag, parse_on_off};
use clap::Args;
use umbra::settings::Settings;

#[derive(Args, Clone, Default)]
pub struct TracerFlags {
    /// The ray tracer's deepest ray tree (`--path raytrace`), 1 to 8: 1 is
    /// the primary ray alone [default: the scene file's, else 5].
    #[arg(long, value_name = "N")]
    ray_depth: Option<u32>,
    /// The path tracer's samples a pixel a frame (`--path pathtrace`), 1
    /// to 4096: a still render is one frame of them, the viewer
    /// accumulates frames until the camera moves [default: the scene
    /// file's, else 1].
    #[arg(long, value_name = "N")]
    spp: Option<u32>,
    /// Photons the ray tracer shoots for its caustic map (`--path
    /// raytrace`), 0 (off) to 1048576 [default: the scene file's, else 0].
    #[arg(long, value_name = "N")]
    photons: Option<u32>,
    /// The photon map's search radius in metres [default: the scene
    /// file's, else 1/200 of the scene's bounding box diagonal].
    #[arg(long, value_name = "R")]
    photon_radius: Option<f32>,
    /// The ray tracers hit the teapot's Bézier patches directly (on) or
    /// its tessellation (off) [default: the scene file's, else on].
    #[arg(long, value_name = "on|off", value_parser = parse_on_off)]
    true_surfaces: Option<bool>,
}

impl TracerFlags {
    /// The flags given, over `s`.
    pub fn apply(&self, s: &mut Settings) {
        if let Some(v) = self.ray_depth {
            s.ray_depth.set(v, flag("--ray-depth"));
        }
        if let Some(v) = self.spp {
            s.spp.set(v, flag("--spp"));
        }
        if let Some(v) = self.photons {
            s.photons.set(v, flag("--photons"));
        }
        if let Some(v) = self.photon_radius {
            s.photon_radius.set(Some(v), flag("--photon-radius"));
        }
        if let Some(v) = self.true_surfaces {
            s.true_surfaces.set(v, flag("--true-surfaces"));
        }
    }
}

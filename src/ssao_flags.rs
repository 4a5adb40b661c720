//! The command line's SSAO flags (`--ssao`, `--ssao-*`; lecture section
//! 54, `render/post/ssao.rs`), shared by `render` and `view`: each value
//! set over the scene file's `[render.ssao]`, with its flag as its origin,
//! so the plan's refusals name it. Oracle: tests/ssao.rs and
//! `settings/ssao.rs`'s tests (the ranges, the refusals).

use crate::cli::{flag, parse_on_off};
use clap::Args;
use umbra::settings::{Settings, SsaoSettings};

#[derive(Args, Clone, Default)]
pub struct SsaoFlags {
    /// Screen-space ambient occlusion on the deferred path: on (the flag
    /// alone) or off [default: the scene file's `[render.ssao]`, else off].
    #[arg(long = "ssao", value_name = "on|off", num_args = 0..=1, default_missing_value = "on", value_parser = parse_on_off)]
    on: Option<bool>,
    /// SSAO's hemisphere radius, metres [default: the scene file's, else 0.15].
    #[arg(long = "ssao-radius", value_name = "M", allow_hyphen_values = true)]
    radius: Option<f32>,
    /// SSAO's directions per pixel [default: the scene file's, else 128].
    #[arg(long = "ssao-directions", value_name = "N")]
    directions: Option<u32>,
    /// SSAO's strength, 0 to 1 [default: the scene file's, else 1].
    #[arg(long = "ssao-strength", value_name = "S", allow_hyphen_values = true)]
    strength: Option<f32>,
    /// SSAO's bounced light weight, 0 (off) to 4 [default: the scene file's, else 0].
    #[arg(long = "ssao-bounce", value_name = "B", allow_hyphen_values = true)]
    bounce: Option<f32>,
}

impl SsaoFlags {
    /// The flags given, over `s`.
    pub fn apply(&self, s: &mut Settings) {
        if let Some(v) = self.on {
            s.ssao.set(v, flag("--ssao"));
        }
        let mut ssao = |name: &str, change: &dyn Fn(&mut SsaoSettings)| {
            let mut params = s.ssao_params.value;
            change(&mut params);
            s.ssao_params.set(params, flag(name));
        };
        if let Some(v) = self.radius {
            ssao("--ssao-radius", &|p| p.radius = v);
        }
        if let Some(v) = self.directions {
            ssao("--ssao-directions", &|p| p.directions = v);
        }
        if let Some(v) = self.strength {
            ssao("--ssao-strength", &|p| p.strength = v);
        }
        if let Some(v) = self.bounce {
            ssao("--ssao-bounce", &|p| p.bounce = v);
        }
    }

    /// Whether any of them was given.
    pub fn given(&self) -> bool {
        self.on.is_some()
            || self.radius.is_some()
            || self.directions.is_some()
            || self.strength.is_some()
            || self.bounce.is_some()
    }
}

//! The viewer's live techniques (issue 14's "every technique live"): a
//! key's new settings planned again (`Settings::plan`, the command line's
//! rules and messages), the plan switched to before the next frame,
//! rebuilding only what it changed (`Renderer::set_technique`, or
//! `Renderer::set_scene` for the lightmap); and `--watch`'s shader hot
//! reload (`vk/hot_reload.rs`). A refusal keeps the last good plan.
//! Oracle: tests/view.rs (every setting through every value, the refusals,
//! a lightmap switched, a watched shader edited and broken, zero
//! validation messages).

use super::{render, App, Error, Instant};
use crate::scene::lightmap::Baked;
use crate::scene::Scene;
use crate::settings::FramePlan;

/// The scene and lightmap a plan draws: the scene lit by the bake with the
/// lightmap, or the scene as loaded.
pub(super) fn scene_for<'s>(
    scene: &Scene,
    lightmap: &'s Option<(Baked, Scene)>,
    plan: &FramePlan,
) -> (Scene, Option<&'s Baked>) {
    match (lightmap, plan.technique.baked()) {
        (Some((baked, lit)), true) => (lit.clone(), Some(baked)),
        _ => (scene.clone(), None),
    }
}

impl App {
    /// Plan the settings again: the plan to switch to, or the refusal.
    pub(super) fn replan(&mut self) {
        match self.options.settings.plan(&self.scene) {
            Ok(plan) => self.pending = Some(plan),
            Err(e) => {
                println!("refused: {e}");
                self.refusal = Some(e.to_string());
            }
        }
    }

    /// Switch to the pending plan, rebuilding what it changed; a plan the
    /// renderer cannot build is refused like one the settings refuse.
    pub(super) fn switch_plan(&mut self) -> Result<(), Error> {
        let Some(plan) = self.pending.take() else { return Ok(()) };
        self.changed_at = self.frame;
        let running = self.running.as_mut().expect("switching after start");
        let gpu = &mut running.gpu;
        let built = if plan.technique.baked() != gpu.renderer.technique().baked() {
            let (scene, baked) = scene_for(&self.scene, &self.options.lightmap, &plan);
            gpu.renderer.set_scene(scene, &plan.technique, baked)
        } else {
            gpu.renderer.set_technique(&plan.technique)
        };
        match built {
            Ok(()) => {
                if self.refusal.take().is_some() {
                    println!("settings accepted again");
                }
                self.plan = plan;
                gpu.cpu.invalidate();
            }
            Err(render::Error::Vulkan(e)) => return Err(e.into()),
            Err(e) => {
                println!("refused: {e}");
                self.refusal = Some(e.to_string());
            }
        }
        Ok(())
    }

    /// With `--watch`, at most every 100 ms: compile the edited shaders
    /// again and rebuild the pipelines; print each error (file:line and
    /// glslang's message, or the reflection that changed), keeping the old
    /// pipelines.
    pub(super) fn hot_reload(&mut self) -> Result<(), Error> {
        let Some((watcher, polled)) = self.watcher.as_mut() else { return Ok(()) };
        if polled.elapsed().as_millis() < 100 {
            return Ok(());
        }
        *polled = Instant::now();
        let gpu = &mut self.running.as_mut().expect("polling after start").gpu;
        let reload = watcher.reload(&gpu.ctx.shader_overrides);
        for e in &reload.errors {
            println!("shader error: {e}");
        }
        if reload.reloaded.is_empty() {
            return Ok(());
        }
        let names: Vec<&str> = reload.reloaded.iter().map(|s| s.name).collect();
        match gpu.renderer.rebuild_pipelines() {
            Ok(()) => {
                println!("reloaded: {}", names.join(", "));
                self.changed_at = self.frame;
            }
            Err(render::Error::Vulkan(e)) => return Err(e.into()),
            Err(e) => {
                // Later pipelines must not pick up what this rebuild refused.
                for shader in &reload.reloaded {
                    gpu.ctx.shader_overrides.remove(shader);
                }
                println!("shader error: {e} (the old pipelines stay)");
            }
        }
        Ok(())
    }
}

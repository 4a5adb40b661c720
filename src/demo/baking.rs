//! `umbra view SCENE --bake`: the radiosity bake (lecture section 51) run
//! beside the viewer on its own thread and Vulkan context, its lightmap
//! shown as the solve refines it: the partial sums L_k of the Neumann
//! series after 1, 2, 4, … steps and finally K (`bake::bake_refining`),
//! each switched in as `--lightmap` would have it (the lightmap setting on,
//! the scene lit by the bake). Each stage's progress is printed at every
//! tenth. `--frames` does not end the run before the bake has finished.
//! Oracle: tests/view.rs (every refinement shown in order, the last the
//! bake's K, zero validation messages on both contexts).

use super::{live, App};
use crate::radiosity::bake::{self, BakeOptions, Lightmap};
use crate::radiosity::BakeError;
use crate::scene::Scene;
use crate::settings::Origin;
use crate::vk::{Context, ContextOptions};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::thread::JoinHandle;

/// What the bake's thread tells the viewer.
enum Update {
    Stage(String, f64),
    Shown(usize, Lightmap),
    Finished(Result<(), String>),
}

/// A bake running beside the viewer.
pub(super) struct Baking {
    updates: Receiver<Update>,
    thread: Option<JoinHandle<()>>,
    /// The last tenth of each stage printed.
    printed: Option<(String, u32)>,
    pub(super) finished: bool,
}

impl Baking {
    /// Start baking `scene` on a headless context of its own, with the
    /// viewer's validation and device choice.
    pub(super) fn start(scene: Scene, options: BakeOptions, validation: bool, device: Option<String>) -> Baking {
        let (send, updates) = channel();
        let thread = std::thread::Builder::new()
            .name("bake".into())
            .spawn(move || {
                let context = ContextOptions { validation, device, ..ContextOptions::from_env() };
                let result = run(&scene, &options, &context, &send).map_err(|e| e.to_string());
                let _ = send.send(Update::Finished(result));
            })
            .expect("a thread for the bake");
        Baking { updates, thread: Some(thread), printed: None, finished: false }
    }
}

impl Drop for Baking {
    fn drop(&mut self) {
        // The bake's context must go before the process does.
        if let Some(thread) = self.thread.take() {
            if !self.finished {
                println!("bake: waiting for the bake to finish before closing");
            }
            let _ = thread.join();
        }
    }
}

fn run(scene: &Scene, options: &BakeOptions, context: &ContextOptions, send: &Sender<Update>) -> Result<(), BakeError> {
    let ctx = Context::new(context)?;
    let mut progress = |stage: &str, fraction: f64| {
        let _ = send.send(Update::Stage(stage.to_string(), fraction));
    };
    let mut shown = |k: usize, lightmap: &Lightmap| {
        let _ = send.send(Update::Shown(k, lightmap.clone()));
    };
    bake::bake_refining(&ctx, scene, options, &mut progress, Some(&mut shown))?;
    Ok(())
}

impl App {
    /// Take the bake's news: print its progress, and switch to each
    /// lightmap it shows.
    pub(super) fn poll_bake(&mut self) {
        let Some(baking) = self.baking.as_mut() else { return };
        while let Ok(update) = baking.updates.try_recv() {
            match update {
                Update::Stage(stage, fraction) => {
                    let tenth = (fraction * 10.0).floor() as u32;
                    if baking.printed.as_ref().is_none_or(|(s, t)| *s != stage || *t != tenth) {
                        println!("bake: {stage} {}%", 10 * tenth);
                        baking.printed = Some((stage, tenth));
                    }
                }
                Update::Shown(k, lightmap) => {
                    // One a frame, so that each refinement is seen.
                    return self.show_lightmap(k, &lightmap);
                }
                Update::Finished(result) => {
                    baking.finished = true;
                    match result {
                        Ok(()) => println!("bake: finished"),
                        Err(e) => println!("bake failed: {e}"),
                    }
                }
            }
        }
    }

    fn show_lightmap(&mut self, k: usize, lightmap: &Lightmap) {
        let baked = match bake::baked_input(&self.scene, lightmap) {
            Ok(b) => b,
            Err(e) => return println!("bake: its lightmap does not fit the scene: {e}"),
        };
        println!("bake: the lightmap after {k} {} of the solve", if k == 1 { "step" } else { "steps" });
        let first = self.options.lightmap.is_none();
        self.options.lightmap = Some((baked, bake::lit_by_bake(self.scene.clone())));
        if first {
            // On, as --lightmap starts; the switch builds the lit scene.
            self.options.settings.lightmap.set(true, Origin::Flag("--bake".into()));
            self.replan();
        } else if self.plan.technique.baked() {
            let Some(running) = self.running.as_mut() else { return };
            let (scene, baked) = live::scene_for(&self.scene, &self.options.lightmap, &self.plan);
            if let Err(e) = running.gpu.renderer.set_scene(scene, &self.plan.technique, baked) {
                self.error = Some(e.into());
            }
        }
    }
}

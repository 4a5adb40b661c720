//! The windowed viewer, `umbra view`: a winit window with a Vulkan
//! swapchain, the same frame as `umbra render` (declared by the renderer
//! from the same plan) plus a blit into the acquired swapchain image, with
//! two frames in flight.
//!
//! Every technique is live (`settings.rs` lists the keys): a key changes
//! the `Settings`, which are planned again; a refused combination is
//! printed (`refused: ...`, the command line's message) and shown in the
//! title while the last good plan keeps drawing (`live.rs`). A new plan
//! rebuilds what it changed: nothing for the view, the exposure, the
//! lighting model or stereo; the clip planes' buffer for the clip planes;
//! the technique's pipelines for shadows, shading, path and position
//! source (`Renderer::set_technique`); the scene's uploads only for the
//! lightmap, whose scene and vertex streams differ.
//! A scene's node animations play, Space pausing them (`playback.rs`):
//! each frame's pose rewrites only the instance blocks and bounds
//! (`Renderer::set_object_transforms`). With `--bake` the radiosity bake
//! runs beside it and its lightmap is switched in as the solve refines it
//! (`baking.rs`).
//!
//! Each frame slot (`frame.rs`) has its command pool, timestamp pool, acquire semaphore
//! and the recording that holds its transients, leased from one transient
//! cache; before a slot is reused, the viewer waits for that slot's
//! timeline value, reads its timestamps and drops the recording, which
//! gives the transients back to the cache (a steady frame creates no
//! Vulkan object and allocates nothing; the exit report counts them). Submissions are chained on the timeline semaphore,
//! so the CPU records frame N+1 while the GPU runs frame N. Resize,
//! minimise (zero size: nothing is rendered), out-of-date and suboptimal
//! swapchains recreate the swapchain.
//!
//! Oracle: `tests/view.rs` runs it under Xvfb with validation on, the script
//! cycling every setting and resizing the window, and requires zero
//! validation messages and a clean exit.

mod baking;
pub mod controls;
mod cpu_frames;
mod frame;
mod live;
pub mod playback;
pub mod settings;
pub mod stats;

use crate::graph::TransientCache;
use crate::render::{self, Renderer};
use crate::scene::lightmap::Baked;
use crate::scene::stereo::StereoOutput;
use crate::scene::Scene;
use crate::settings::{FramePlan, Settings};
use crate::vk::commands::{Commands, Semaphore};
use crate::vk::context::WindowHandles;
use crate::vk::hot_reload::Watcher;
use crate::vk::swapchain::PresentMode;
use crate::vk::{Context, ContextOptions};
use ash::vk;
use controls::{Controls, Mode};
use frame::{Gpu, Slot};
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use settings::Action;
use stats::Stats;
use std::collections::HashSet;
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

/// Frames the CPU may record ahead of the GPU.
pub const FRAMES_IN_FLIGHT: usize = 2;

/// Where a frame waits for its swapchain image: only the blit into it
/// needs the image, so the scene's passes may start before it is free.
const ACQUIRE_WAIT_STAGE: vk::PipelineStageFlags2 = vk::PipelineStageFlags2::ALL_TRANSFER;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("cannot open a window: {0}. `umbra view` needs an X11 display (DISPLAY); without one, run it under `xvfb-run` (apt-get install xvfb)")]
    NoDisplay(String),
    #[error(transparent)]
    Render(#[from] render::Error),
    #[error(transparent)]
    Vulkan(#[from] crate::vk::Error),
    #[error("--watch: {0}")]
    Watch(String),
}

pub struct ViewOptions {
    /// The settings to start from (the command line's over the scene file's).
    pub settings: Settings,
    /// A lightmap the viewer may shade with: what the renderer reads, and
    /// the scene lit by the bake.
    pub lightmap: Option<(Baked, Scene)>,
    /// Bake the scene beside the viewer, showing its lightmap as the solve
    /// refines it (`baking.rs`).
    pub bake: Option<crate::radiosity::bake::BakeOptions>,
    pub present_mode: PresentMode,
    /// Exit after this many presented frames.
    pub frames: Option<u64>,
    /// Press every setting key and resize the window while running.
    pub script: bool,
    pub device: Option<String>,
    pub validation: bool,
    /// A shaders/ tree to watch: an edited shader is compiled again and the
    /// pipelines rebuilt (`vk/hot_reload.rs`); an error keeps the old ones.
    pub watch: Option<std::path::PathBuf>,
    /// Take a screenshot every this many frames.
    pub screenshot_every: Option<u64>,
}

/// What a run did, printed at exit.
#[derive(Debug, Default)]
pub struct ViewReport {
    pub frames: u64,
    pub swapchain_recreations: u64,
    pub skipped_minimised: u64,
    pub rss_start_kib: Option<u64>,
    /// At half of `--frames`, when given: the second half shows growth
    /// per frame without the warm-up.
    pub rss_half_kib: Option<u64>,
    pub rss_end_kib: Option<u64>,
    pub frame_stats: String,
}

struct Running {
    gpu: Gpu,
    /// Dropped after the GPU objects, so the surface outlives no window.
    window: Window,
}

struct App {
    /// The scene as loaded (lit by its own lights).
    scene: Scene,
    options: ViewOptions,
    /// The plan being drawn (the last good one).
    plan: FramePlan,
    /// A plan to switch to before the next frame.
    pending: Option<FramePlan>,
    /// Why the settings are refused, while they are.
    refusal: Option<String>,
    /// Shift or Ctrl held: the wheel moves the clip plane.
    modifiers: bool,
    /// `--watch`: the shaders being watched, and when they were last polled.
    watcher: Option<(Watcher, Instant)>,
    /// The last frame something changed what a frame creates (a resize, a
    /// setting, a reload, a screenshot's readback buffers).
    changed_at: u64,
    running: Option<Running>,
    controls: Controls,
    error: Option<Error>,
    report: ViewReport,
    stats: Stats,
    frame: u64,
    recreate: bool,
    held: HashSet<KeyCode>,
    buttons: HashSet<MouseButton>,
    cursor: Option<(f64, f64)>,
    last_frame: Option<Instant>,
    last_title: Option<Instant>,
    screenshot: bool,
    /// The animation clock (`playback.rs`).
    playback: playback::Playback,
    /// `--bake`: the bake running beside the viewer.
    baking: Option<baking::Baking>,
}

/// Run the viewer until the window closes or `frames` are presented.
pub fn run(scene: Scene, mut options: ViewOptions) -> Result<ViewReport, Error> {
    // The window shows one image: a stereo pair as its anaglyph.
    let stereo = &mut options.settings.stereo.value;
    if let Some(pair) = stereo.as_mut().filter(|s| s.output != StereoOutput::Anaglyph) {
        println!("umbra view shows a stereo pair as a red-cyan anaglyph (not {})", pair.output.name());
        pair.output = StereoOutput::Anaglyph;
    }
    let plan = options.settings.plan(&scene).map_err(render::Error::from)?;
    let watcher = match &options.watch {
        Some(root) => {
            let w = Watcher::new(root).map_err(|e| Error::Watch(e.to_string()))?;
            println!("watching {} for shader edits", w.root().display());
            Some((w, Instant::now()))
        }
        None => None,
    };
    let event_loop = EventLoop::new().map_err(|e| Error::NoDisplay(e.to_string()))?;
    let controls = Controls::new(scene.camera, controls::scene_centre(&scene));
    let mut app = App {
        scene,
        options,
        plan,
        pending: None,
        refusal: None,
        modifiers: false,
        watcher,
        changed_at: 0,
        running: None,
        controls,
        error: None,
        report: ViewReport::default(),
        stats: Stats::default(),
        frame: 0,
        recreate: false,
        held: HashSet::new(),
        buttons: HashSet::new(),
        cursor: None,
        last_frame: None,
        last_title: None,
        screenshot: false,
        playback: Default::default(),
        baking: None,
    };
    app.baking = (app.options.bake).map(|options| {
        baking::Baking::start(app.scene.clone(), options, app.options.validation, app.options.device.clone())
    });
    event_loop.run_app(&mut app).map_err(|e| Error::NoDisplay(e.to_string()))?;
    app.report.rss_end_kib = stats::resident_kib();
    app.report.frame_stats = app.stats.summary();
    // Tear down (and print the validation summary) before returning.
    drop(app.running.take());
    match app.error {
        Some(e) => Err(e),
        None => Ok(app.report),
    }
}

impl App {
    fn start(&mut self, event_loop: &ActiveEventLoop) -> Result<(), Error> {
        let (w, h) = (self.plan.frame.width, self.plan.frame.height);
        let attributes = Window::default_attributes().with_title("umbra view").with_inner_size(PhysicalSize::new(w, h));
        let window = event_loop.create_window(attributes).map_err(|e| Error::NoDisplay(e.to_string()))?;
        let display = window.display_handle().map_err(|e| Error::NoDisplay(e.to_string()))?.as_raw();
        let handle = window.window_handle().map_err(|e| Error::NoDisplay(e.to_string()))?.as_raw();
        let ctx = Context::new(&ContextOptions {
            validation: self.options.validation,
            device: self.options.device.clone(),
            window: Some(WindowHandles { display, window: handle }),
            ..ContextOptions::from_env()
        })?;
        let (scene, baked) = live::scene_for(&self.scene, &self.options.lightmap, &self.plan);
        let renderer = Renderer::new(&ctx, scene, &self.plan.technique, baked)?;
        let slots = (0..FRAMES_IN_FLIGHT)
            .map(|i| {
                Ok(Slot {
                    commands: Commands::new(&ctx, &format!("frame slot {i}"))?,
                    timestamps: None,
                    acquire: Semaphore::new(&ctx, &format!("acquire {i}"))?,
                    submitted: 0,
                    recorded: 0,
                    recording: None,
                })
            })
            .collect::<Result<Vec<_>, crate::vk::Error>>()?;
        println!(
            "umbra view: {} on {} ({:?} present mode requested)",
            renderer.scene.name, ctx.info.name, self.options.present_mode
        );
        self.running = Some(Running {
            gpu: Gpu {
                slots,
                retired: Vec::new(),
                swapchain: None,
                cpu: cpu_frames::CpuFrames::new(&ctx, FRAMES_IN_FLIGHT)?,
                renderer,
                cache: TransientCache::new(&ctx),
                ctx,
            },
            window,
        });
        self.recreate = true;
        Ok(())
    }

    fn act(&mut self, action: Action, event_loop: &ActiveEventLoop) {
        let at = settings::Context {
            centre: controls::scene_centre(&self.scene),
            camera: self.controls.camera,
            has_lightmap: self.options.lightmap.is_some(),
            msaa_counts: self.running.as_ref().map_or(vec![1], |r| r.gpu.ctx.info.msaa_counts.clone()),
        };
        if let Some(line) = settings::apply(&mut self.options.settings, action, &at) {
            println!("{line}");
            self.replan();
            return;
        }
        let Some(running) = self.running.as_mut() else { return };
        match action {
            Action::TogglePause => match &self.scene.animation {
                Some(a) => println!("{}", self.playback.toggle(a.duration())),
                None => println!("setting: animation: the scene has none"),
            },
            Action::CycleDiffuse => {
                use crate::scene::environment::DiffuseMethod;
                let Some(e) = self.scene.environment.as_mut() else {
                    println!("setting: environment diffuse: the scene has no environment");
                    return;
                };
                e.diffuse = match e.diffuse {
                    DiffuseMethod::Quadrature => DiffuseMethod::Polynomial,
                    DiffuseMethod::Polynomial => DiffuseMethod::Quadrature,
                };
                if let Err(err) = running.gpu.renderer.set_environment_diffuse(e.diffuse) {
                    self.error = Some(err.into());
                    event_loop.exit();
                    return;
                }
                println!("setting: environment diffuse = {:?}", e.diffuse);
            }
            Action::CycleOverlay => {
                let cpu = &mut running.gpu.cpu;
                cpu.mode = cpu.mode.next();
                println!("setting: hidden-line overlay = {}", cpu.mode.name());
            }
            Action::ToggleFly => {
                self.controls.toggle_mode();
                println!("setting: camera = {:?}", self.controls.mode);
            }
            Action::ResetCamera => {
                self.controls.reset();
                println!("setting: camera reset");
            }
            Action::PrintTimings => self.print_timings(),
            Action::Screenshot => self.screenshot = true,
            Action::Quit => event_loop.exit(),
            Action::Drag(dx, dy) => self.controls.drag(dx, dy),
            Action::Pan(dx, dy) => self.controls.pan(dx, dy),
            Action::Zoom(steps) => self.controls.zoom(steps),
            Action::Resize(w, h) => {
                println!("script: resize to {w}x{h}");
                let _ = running.window.request_inner_size(PhysicalSize::new(w, h));
            }
            Action::Minimise(on) => {
                println!("script: {}", if on { "minimise" } else { "restore" });
                running.window.set_minimized(on);
            }
            _ => {}
        }
    }

    fn print_timings(&self) {
        println!("pass averages over the last frames (GPU ms):");
        for (name, ms) in self.stats.pass_means() {
            println!("  {name:<20} {ms:>8.3}");
        }
        println!("  frame time {:.2} ms", self.stats.mean_frame_ms(60));
    }

    fn update_title(&mut self) {
        let now = Instant::now();
        if self.last_title.is_some_and(|t| now.duration_since(t).as_secs_f64() < 0.5) {
            return;
        }
        self.last_title = Some(now);
        let Some(running) = self.running.as_ref() else { return };
        let passes: Vec<String> = self.stats.pass_means().iter().map(|(n, ms)| format!("{n} {ms:.1}")).collect();
        let mode = match self.controls.mode {
            Mode::Orbit => "orbit",
            Mode::Fly => "fly",
        };
        let t = &self.plan.technique;
        let refused = self.refusal.as_ref().map(|r| format!("REFUSED: {r} | ")).unwrap_or_default();
        running.window.set_title(&format!(
            "umbra view | {refused}{} | {} {} {} shadows | exposure {:.2} | {mode} | {:.1} ms/frame | GPU ms: {}",
            self.plan.frame.show.name(),
            match (self.plan.software, t.deferred(), t.ray_tree()) {
                (Some(visibility), ..) => format!("software ({})", visibility.name()),
                (None, Some(_), _) => "deferred".into(),
                (None, None, Some(tree)) => format!("raytrace (depth {})", tree.depth),
                (None, None, None) => match running.gpu.renderer.path_tracer() {
                    Some(tracer) => format!("pathtrace ({} frames accumulated)", tracer.frames()),
                    None => "forward".into(),
                },
            },
            t.shading().name(),
            t.shadows().name(),
            self.plan.frame.exposure,
            self.stats.mean_frame_ms(30),
            passes.join(", ")
        ));
    }

    fn fly(&mut self, dt: f32) {
        if self.controls.mode != Mode::Fly {
            return;
        }
        let speed = 0.5 * dt;
        let axis = |plus: KeyCode, minus: KeyCode| {
            (self.held.contains(&plus) as i32 - self.held.contains(&minus) as i32) as f32 * speed
        };
        let (r, u, f) = (
            axis(KeyCode::KeyD, KeyCode::KeyA),
            axis(KeyCode::KeyE, KeyCode::KeyQ),
            axis(KeyCode::KeyW, KeyCode::KeyS),
        );
        self.controls.fly(r, u, f);
    }

    /// `--frames` presented, and any bake finished.
    fn counted_out(&self) -> bool {
        self.options.frames.is_some_and(|n| self.frame >= n) && self.baking.as_ref().is_none_or(|b| b.finished)
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        if self.options.screenshot_every.is_some_and(|n| self.frame > 0 && self.frame.is_multiple_of(n)) {
            self.screenshot = true;
        }
        if self.options.script {
            for action in settings::scripted(self.frame) {
                self.act(action, event_loop);
            }
        }
        let now = Instant::now();
        let dt = self.last_frame.map_or(0.0, |t| now.duration_since(t).as_secs_f64());
        self.fly(dt as f32);
        self.playback.advance(if self.options.script { playback::SCRIPT_STEP } else { dt as f32 });
        self.poll_bake();
        if self.error.is_some() {
            return event_loop.exit();
        }
        match self.draw() {
            Ok(true) => {
                if self.frame > 0 {
                    self.stats.frame_ms.push(dt * 1e3);
                }
                self.last_frame = Some(now);
                self.frame += 1;
                self.report.frames = self.frame;
                if self.frame == 1 {
                    self.report.rss_start_kib = stats::resident_kib();
                }
                if self.options.frames.is_some_and(|n| self.frame == n / 2) {
                    self.report.rss_half_kib = stats::resident_kib();
                }
                self.update_title();
                if self.counted_out() {
                    event_loop.exit();
                }
            }
            Ok(false) => {
                // Minimised or out of date: count the frame for --frames so a
                // run never waits forever on a window that stays minimised.
                self.last_frame = Some(now);
                if self.options.script {
                    self.frame += 1;
                    if self.counted_out() {
                        event_loop.exit();
                    }
                }
            }
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_none() && self.error.is_none() {
            if let Err(e) = self.start(event_loop) {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                self.recreate = true;
                if self.options.script {
                    println!("window: resized to {}x{}", size.width, size.height);
                }
            }
            WindowEvent::KeyboardInput { event, .. } => {
                let PhysicalKey::Code(code) = event.physical_key else { return };
                match event.state {
                    ElementState::Pressed => {
                        self.held.insert(code);
                        if !event.repeat {
                            if let Some(a) = settings::action_for(code) {
                                self.act(a, event_loop);
                            }
                        }
                    }
                    ElementState::Released => {
                        self.held.remove(&code);
                    }
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                match state {
                    ElementState::Pressed => self.buttons.insert(button),
                    ElementState::Released => self.buttons.remove(&button),
                };
            }
            WindowEvent::CursorMoved { position, .. } => {
                if let Some((x, y)) = self.cursor {
                    let (dx, dy) = ((position.x - x) as f32, (position.y - y) as f32);
                    if self.buttons.contains(&MouseButton::Left) {
                        self.controls.drag(dx, dy);
                    } else if self.buttons.contains(&MouseButton::Right) || self.buttons.contains(&MouseButton::Middle)
                    {
                        self.controls.pan(dx, dy);
                    }
                }
                self.cursor = Some((position.x, position.y));
            }
            WindowEvent::ModifiersChanged(m) => {
                self.modifiers = m.state().shift_key() || m.state().control_key();
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                if self.modifiers {
                    self.act(Action::MoveClipPlane(steps), event_loop);
                } else {
                    self.controls.zoom(steps);
                }
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(r) = &self.running {
            r.window.request_redraw();
        }
    }
}

//! The lecture's CPU pipeline as a render path (DESIGN.md, Layout:
//! `src/software/`, `--path software`): what a GPU hides, written out so it
//! can be held against Vulkan's output pixel by pixel. Transform and
//! clipping in homogeneous coordinates (`pipeline.rs`, `clip.rs`: sections
//! 5–7, 19, 21), back-face culling (section 37), triangle rasterisation
//! with the top-left rule (`raster.rs`: sections 16, 17), the visibility
//! algorithms (`visibility/`: section 39 and the BSP tree of section 36),
//! shading with the forward path's lighting through the f64 BRDFs
//! (`shade.rs`; with the geometry's own normals: bump maps, section 56,
//! and glow are the GPU paths'), and the tonemap of the GPU's tonemap pass
//! (`ReferenceImage::display`). No Vulkan: it renders wherever the CPU
//! does. Hidden-line drawings by Appel's quantitative invisibility
//! (section 38) live in `hidden_lines/`, on `geom`'s 2D algorithms.
//!
//! Oracle: tests/software.rs (coverage and radiance against the Vulkan
//! forward path on every asset; painter, BSP and scanline against the
//! z-buffer), and the unit tests of each module.

pub mod clip;
pub mod hidden_lines;
pub mod pipeline;
pub mod raster;
pub mod shade;
pub mod visibility;

use crate::reference::environment_integral::EnvironmentIntegral;
use crate::reference::raycast::{world_triangles, ReferenceImage, WorldTriangle};
use crate::reference::shadow::{occluders, Occluders};
use crate::scene::bounds::Bounds;
use crate::scene::{AlphaMode, Camera, Scene};
use crate::settings::{RenderOptions, Shadows, Technique, Visibility};
use glam::{DMat4, DVec3, DVec4};
use pipeline::Piece;
use raster::Viewport;
use rayon::prelude::*;
use std::time::{Duration, Instant};
use visibility::Fragment;

/// A scene made ready for the software path: its world triangles (the
/// materials' lighting under the technique's override), the shadow
/// occluders when the technique has shadows, and the BSP tree and the
/// environment's integral, each built the first time a frame asks for it
/// and kept for every later view.
pub struct Software {
    scene: Scene,
    technique: Technique,
    triangles: Vec<WorldTriangle>,
    occluders: Option<Occluders>,
    bsp: std::sync::OnceLock<visibility::bsp::Bsp>,
    /// None inside: the scene has no environment.
    environment: std::sync::OnceLock<Option<EnvironmentIntegral<'static>>>,
}

/// Wall time of each stage of a frame.
#[derive(Debug, Clone, Default)]
pub struct Timings {
    pub stages: Vec<(&'static str, Duration)>,
}

impl Timings {
    fn time<T>(&mut self, stage: &'static str, f: impl FnOnce() -> T) -> T {
        let start = Instant::now();
        let out = f();
        self.stages.push((stage, start.elapsed()));
        out
    }

    pub fn total(&self) -> Duration {
        self.stages.iter().map(|(_, d)| *d).sum()
    }
}

impl std::fmt::Display for Timings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "| stage | ms |")?;
        writeln!(f, "| --- | --- |")?;
        for (name, d) in &self.stages {
            writeln!(f, "| {name} | {:.3} |", d.as_secs_f64() * 1e3)?;
        }
        write!(f, "| total | {:.3} |", self.total().as_secs_f64() * 1e3)
    }
}

/// What a visibility algorithm did beyond the pixels: painter's splits
/// (those made to break a cyclic overlap counted apart) and the BSP tree.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct VisibilityReport {
    pub pieces: usize,
    pub splits: usize,
    pub cyclic_splits: usize,
    pub bsp_nodes: usize,
}

/// A frame of the software path.
pub struct SoftwareFrame {
    /// Radiance, the object seen (the nearest blended layer's where there
    /// is one, as the reference's) and the tonemap's input.
    pub image: ReferenceImage,
    /// The opaque (or masked) fragment each pixel sees, rows top to bottom.
    pub visible: Vec<Option<Fragment>>,
    /// Display sRGB, RGBA8, as the GPU's tonemap pass writes it.
    pub ldr: Vec<u8>,
    pub timings: Timings,
    pub report: VisibilityReport,
}

impl SoftwareFrame {
    /// Linear radiance as RGBA32F (alpha 1), the GPU path's HDR readback.
    pub fn hdr(&self) -> Vec<f32> {
        self.image.radiance.iter().flat_map(|l| [l.x as f32, l.y as f32, l.z as f32, 1.0]).collect()
    }
}

impl Software {
    pub fn new(scene: &Scene, technique: &Technique) -> Software {
        let mut scene = scene.clone();
        for o in &mut scene.objects {
            o.material.lighting = technique.lighting_of(&o.material.lighting);
        }
        let triangles = world_triangles(&scene);
        let occluders = (technique.shadows() != Shadows::None).then(|| occluders(&scene, &technique.clip_planes));
        Software {
            scene,
            technique: technique.clone(),
            triangles,
            occluders,
            bsp: Default::default(),
            environment: Default::default(),
        }
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    fn blended(&self, t: &WorldTriangle) -> bool {
        self.scene.objects[t.object].material.alpha_mode == AlphaMode::Blend
    }

    /// Render one frame seen by the scene's camera.
    pub fn render(&self, options: &RenderOptions, visibility: Visibility) -> SoftwareFrame {
        self.render_from(&self.scene.camera, options, visibility)
    }

    /// Render one frame seen by `camera`.
    pub fn render_from(&self, camera: &Camera, options: &RenderOptions, visibility: Visibility) -> SoftwareFrame {
        let viewport = Viewport { width: options.width, height: options.height };
        let view_proj = camera.view_proj_f64(options.width, options.height);
        let eye = Camera::centre_of_projection(view_proj, camera.direction.as_dvec3());
        let planes: Vec<DVec4> = self.technique.clip_planes.iter().map(|p| p.as_dvec4()).collect();
        let mut timings = Timings::default();
        let clip = timings.time("transform", || pipeline::transform(&self.triangles, view_proj));
        let opaque = |t: &WorldTriangle| !self.blended(t);
        let (pieces, blended) = timings.time("clip and cull", || {
            let blended = |t: &WorldTriangle| self.blended(t);
            (
                pipeline::pieces(&self.triangles, &clip, &planes, &opaque),
                pipeline::pieces(&self.triangles, &clip, &planes, &blended),
            )
        });
        let integral = timings.time("environment integral (first frame)", || {
            self.environment.get_or_init(|| {
                let environment = self.scene.environment.clone()?;
                Some(EnvironmentIntegral::new(move |d: DVec3| environment.radiance_f64(d)))
            })
        });
        let lighting = shade::Lighting {
            scene: &self.scene,
            triangles: &self.triangles,
            shading: self.technique.shading(),
            eye,
            viewer: camera.position.as_dvec3(),
            occluders: self.occluders.as_ref(),
            environment: integral.as_ref(),
        };
        let keep = |t: usize, bary: DVec3| lighting.keep(t, bary);
        let (visible, report) = timings.time("raster and visibility", || {
            let mut report = VisibilityReport { pieces: pieces.len(), ..Default::default() };
            let visible = match visibility {
                Visibility::Zbuffer => visibility::zbuffer(&pieces, viewport, &keep),
                Visibility::Painter => {
                    let (sorted, splits) = visibility::painter::sort(pieces);
                    (report.pieces, report.splits, report.cyclic_splits) = (sorted.len(), splits.splits, splits.cyclic);
                    let order: Vec<usize> = (0..sorted.len()).collect();
                    visibility::draw(&sorted, &order, viewport, visibility::Test::Over, &keep)
                }
                Visibility::Bsp => {
                    let bsp = self.bsp.get_or_init(|| visibility::bsp::Bsp::new(&self.triangles, &opaque));
                    let ordered = bsp.back_to_front(eye, &clip_of(view_proj), &planes);
                    (report.pieces, report.bsp_nodes) = (ordered.len(), bsp.nodes());
                    let order: Vec<usize> = (0..ordered.len()).collect();
                    visibility::draw(&ordered, &order, viewport, visibility::Test::Over, &keep)
                }
                Visibility::Scanline => visibility::scanline::scanline(&pieces, viewport, &keep),
            };
            (visible, report)
        });
        let layers = timings.time("blended layers", || self.layers(&blended, &visible, viewport, camera));
        let inverse = view_proj.inverse();
        let background = |i: usize| {
            let (x, y) = (viewport.ndc_x(i as u32 % options.width), viewport.ndc_y(i as u32 / options.width));
            let at = |z: f64| {
                let h = inverse * DVec4::new(x, y, z, 1.0);
                h.truncate() / h.w
            };
            let d = (at(1.0) - at(0.0)).normalize();
            self.scene.environment.as_ref().map_or(DVec3::ZERO, |e| e.background_f64(d))
        };
        let radiance: Vec<DVec3> = timings.time("shade", || {
            (0..visible.len())
                .into_par_iter()
                .map(|i| lighting.radiance(visible[i].as_ref(), &layers[i], background(i)))
                .collect()
        });
        let object = (0..visible.len())
            .map(|i| layers[i].last().or(visible[i].as_ref()).map(|f| self.triangles[f.triangle].object))
            .collect();
        let image = ReferenceImage {
            width: options.width,
            height: options.height,
            radiance,
            object,
            mixed: Vec::new(),
            gamut: self.technique.gamut,
        };
        let ldr = timings.time("tonemap", || image.display(options.exposure as f64));
        SoftwareFrame { image, visible, ldr, timings, report }
    }

    /// Per pixel, the blended samples in front of (or at) the opaque
    /// depth, in the GPU's drawing order: objects farthest first by the
    /// distance of their bounding spheres' centres from the position of
    /// the camera the frame is seen by (not the scene's own, as the GPU's
    /// `frame_runs` is given the viewer's), each object's triangles in
    /// order (`render/draw/mod.rs`).
    fn layers(
        &self,
        blended: &[Piece],
        opaque: &[Option<Fragment>],
        viewport: Viewport,
        camera: &Camera,
    ) -> Vec<Vec<Fragment>> {
        if blended.is_empty() {
            return vec![Vec::new(); opaque.len()];
        }
        let eye = camera.position;
        let distance: Vec<f32> = (self.scene.objects.iter())
            .map(|o| Bounds::of(&o.world_positions().collect::<Vec<_>>()).centre.distance_squared(eye))
            .collect();
        let object = |p: usize| self.triangles[blended[p].triangle].object;
        let mut order: Vec<usize> = (0..blended.len()).collect();
        order.sort_by(|&a, &b| distance[object(b)].total_cmp(&distance[object(a)]));
        let setups: Vec<_> = blended.par_iter().map(|p| visibility::setup(p, viewport)).collect();
        visibility::per_tile(viewport, &setups, &order, |tile, reaching| {
            let w = tile.x1 - tile.x0;
            let mut pixels: Vec<Vec<Fragment>> = vec![Vec::new(); (w * (tile.y1 - tile.y0)) as usize];
            for &(p, triangle) in reaching {
                let piece = &blended[p];
                triangle.samples(tile, viewport, |s| {
                    let depth = opaque[(s.y * viewport.width + s.x) as usize].map_or(1.0, |f| f.z);
                    if s.z <= depth {
                        let f = Fragment { triangle: piece.triangle, front: piece.front, z: s.z, bary: s.attributes };
                        pixels[((s.y - tile.y0) * w + s.x - tile.x0) as usize].push(f);
                    }
                });
            }
            pixels
        })
    }
}

/// World to clip space, for the BSP's pieces.
fn clip_of(view_proj: DMat4) -> impl Fn(DVec3) -> DVec4 + Sync {
    move |p| view_proj * p.extend(1.0)
}

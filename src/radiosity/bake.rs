//! The bake (lecture section 51, end to end): charts and the lightmap on
//! the CPU; on the GPU the elements (`coverage.rs`), the macroelements
//! (`macroelements.rs`), G assembled block by block (`form_factors.rs`),
//! the emission L_e, K steps of the solve, and the irradiance lightmap
//! G A L_K with its unused texels next to used ones dilated from their
//! used neighbours (one ring, which the gutter leaves room for), so that
//! bilinear filtering never reads an undefined texel (`solve.rs`). G stays
//! on the GPU from its assembly to the solve. Each stage reports its
//! progress and time, for `umbra bake`'s table.
//!
//! L_e per element: the material's emission, plus, unless the scene's
//! point lights stand for its emissive surfaces (the Cornell box), c/π
//! times the lights' irradiance averaged over 4 × 4 samples of the texel,
//! rendered in the lightmap domain as the lecture does, shadowed by shadow
//! rays unless `BakeOptions::shadowed` is off (the lecture's L_0 is
//! unshadowed; `emission.rs`); `emission` is its f64 oracle at the
//! collocation points.
//!
//! The lightmap file is an RGBA f32 EXR of the irradiance (W/m², in the
//! units of the emitted radiance × sr) with the bake's settings in a
//! sidecar `FILE.exr.bake` (the texel size and macroelement size), from
//! which a render rebuilds the same atlas and checks its size.
//!
//! Oracle: tests/radiosity.rs (form factors, macroelements, solve, the
//! lightmap against `lightmap` here) and the render of a bake against the
//! CPU reference through the same lightmap.

use super::atlas::{self, Atlas};
use super::elements::Elements;
use super::form_factors::{FormFactors, MAX_BLOCK, MAX_RESOLUTION};
use super::hemicube::Hemicube;
use super::matrix::Matrix;
use super::solve::{averaging_rows, Solution, Solver, Texels};
use super::BakeError;
use crate::scene::Scene;
use crate::vk::Context;
use glam::DVec3;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

/// How to bake.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BakeOptions {
    /// Metres per lightmap texel.
    pub texel: f64,
    /// Macroelement cells, texels a side (2 by default: at 4 the averages
    /// over larger cells left the Cornell box's tall block 3.6% darker
    /// than its path-traced truth, at 2 it is 2%; tests/radiosity_truth.rs).
    pub macro_size: u32,
    /// Hemicube pixels a side (at most `MAX_RESOLUTION`).
    pub resolution: u32,
    /// Elements per hemicube block.
    pub block: usize,
    /// Steps of the solve, K.
    pub iterations: usize,
    /// Whether L_e's direct light honours occlusion (the lecture's L_0
    /// does not; `emission.rs`).
    pub shadowed: bool,
    /// Whether each element's hemicube is turned about its normal by its
    /// own pseudo-random angle (`Hemicube::turned`; on by default: without
    /// it the hemicube's aliasing shows as bands along texel rows).
    pub turned: bool,
    /// Whether the lightmap is stitched along the seams where charts meet
    /// on smooth surfaces (`stitch.rs`; on by default: without it the
    /// charts' borders show as lines across curved surfaces).
    pub stitched: bool,
}

impl BakeOptions {
    /// Whether the options can bake; the message says what to change.
    pub fn check(&self) -> Result<(), BakeError> {
        let r = self.resolution;
        let bad = |m: String| Err(BakeError::Options(m));
        if !(2..=MAX_RESOLUTION).contains(&r) || !r.is_multiple_of(2) {
            return bad(format!(
                "a hemicube of {r} pixels a side: use an even size from 2 to {MAX_RESOLUTION} (a block's id image bounds it)"
            ));
        }
        if !(1..=MAX_BLOCK).contains(&self.block) {
            return bad(format!("a block of {} elements: use 1 to {MAX_BLOCK}", self.block));
        }
        if self.macro_size == 0 {
            return bad("macroelements of 0 texels: use at least 1".into());
        }
        Ok(())
    }

    /// The hemicube these options bake with.
    pub fn hemicube(&self) -> Hemicube {
        Hemicube { turned: self.turned, ..Hemicube::new(self.resolution) }
    }
}

impl Default for BakeOptions {
    fn default() -> Self {
        let resolution = super::hemicube::DEFAULT_RESOLUTION;
        BakeOptions {
            texel: 0.02,
            macro_size: 2,
            resolution,
            block: 64,
            iterations: 32,
            shadowed: true,
            turned: true,
            stitched: true,
        }
    }
}

/// Seconds per stage, as the lecture's table has them.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BakeTimes {
    /// Charts and packing (CPU), elements and macroelements (GPU).
    pub prep: f64,
    /// The rows of G, wall time.
    pub g: f64,
    /// Of which the hemicube raster passes, GPU time.
    pub draw: f64,
    /// The solve, wall time, and its parts (G repacked for the step, in
    /// blocks or packets; the iterations' wall time less the lightmap
    /// passes' GPU time, which is `texture`).
    pub solve: f64,
    pub emission: f64,
    pub repack: f64,
    pub iterations: f64,
    pub texture: f64,
    /// GPU milliseconds of a step of the solve, and of a copy of G's
    /// entries (the memory floor a step compares with): the CSR's columns
    /// and values, and G as the step reads it (row blocks, `blocks.rs`, or
    /// packets, `packets.rs`; 0 where the solve reads the CSR).
    pub step_ms: f64,
    pub copy_ms: f64,
    pub repacked_copy_ms: f64,
    /// The share of the row blocks' slots that hold an entry, where the
    /// solve reads blocks.
    pub block_fill: Option<f64>,
}

/// An irradiance lightmap: RGBA f32 per texel (w y + x), A = 1 where
/// defined (an element's texel or a dilated neighbour).
#[derive(Debug, Clone, PartialEq)]
pub struct Lightmap {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<[f32; 4]>,
    /// The texel size the atlas was built with.
    pub texel: f64,
    /// The scene's fingerprint: its bake triangles and their total area.
    pub triangles: usize,
    pub area: f64,
}

pub struct Bake {
    pub atlas: Atlas,
    pub elements: Elements,
    /// The entries of G (it stays on the GPU, and goes with the bake).
    pub nonzeros: u64,
    pub solution: Solution,
    pub lightmap: Lightmap,
    pub times: BakeTimes,
}

/// The emitted radiance L_e per element at the collocation points, in f64:
/// the oracle of `emission::emission_on_gpu`, which the bake uses. Shadowed,
/// a light counts where the ray from the point moved
/// `emission::shadow_offset` along its normal reaches it past the same
/// occluders (`emission::occludes`), by `reference::shadow`'s ray caster.
pub fn emission(scene: &Scene, elements: &Elements, shadowed: bool) -> Vec<DVec3> {
    let mut casters = scene.clone();
    casters.objects.retain(super::emission::occludes);
    let occluders = crate::reference::shadow::occluders(&casters, &[]);
    let offset = super::emission::shadow_offset(scene);
    elements
        .elements
        .iter()
        .map(|e| {
            let lit = |l: &crate::scene::Light| {
                let irradiance = crate::reference::raycast::irradiance(l, e.point, e.normal);
                let blocked = shadowed
                    && l.casts_shadows
                    && irradiance.max_element() > 0.0
                    && !crate::reference::shadow::reaches(&occluders, l, e.point + e.normal * offset);
                if blocked {
                    DVec3::ZERO
                } else {
                    irradiance
                }
            };
            let direct: DVec3 =
                if scene.lights_stand_for_emitters { DVec3::ZERO } else { scene.lights.iter().map(lit).sum() };
            e.emission + e.reflectance / std::f64::consts::PI * direct
        })
        .collect()
}

/// The irradiance per element into the texels, then one ring of dilation,
/// on the CPU: the oracle of the solve's lightmap passes. A ring texel
/// takes the mean over its used 8-neighbours b of the field extrapolated
/// linearly to it, 2 b − i with i the used texel beyond b (b where there is
/// none), each channel at least 0 (shaders/radiosity/lightmap_dilate.comp
/// says why).
pub fn lightmap(atlas: &Atlas, elements: &Elements, irradiance: &[DVec3], options: &BakeOptions) -> Lightmap {
    let (w, h) = (atlas.width as usize, atlas.height as usize);
    let mut texels = vec![[0.0f32; 4]; w * h];
    for (e, irr) in elements.elements.iter().zip(irradiance) {
        texels[e.y as usize * w + e.x as usize] = [irr.x as f32, irr.y as f32, irr.z as f32, 1.0];
    }
    let used = texels.clone();
    for y in 0..h {
        for x in 0..w {
            if used[y * w + x][3] == 1.0 {
                continue;
            }
            let (mut sum, mut count) = ([0.0f32; 3], 0);
            for (dx, dy) in [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)] {
                // The used texel k steps along (dx, dy), if any.
                let at = |k: i64| -> Option<[f32; 4]> {
                    let (nx, ny) = (x as i64 + k * dx, y as i64 + k * dy);
                    let inside = nx >= 0 && ny >= 0 && nx < w as i64 && ny < h as i64;
                    inside.then(|| used[ny as usize * w + nx as usize]).filter(|t| t[3] == 1.0)
                };
                let Some(b) = at(1) else { continue };
                let beyond = at(2);
                for c in 0..3 {
                    sum[c] += beyond.map_or(b[c], |i| (2.0 * b[c] - i[c]).max(0.0));
                }
                count += 1;
            }
            if count > 0 {
                let c = count as f32;
                texels[y * w + x] = [sum[0] / c, sum[1] / c, sum[2] / c, 1.0];
            }
        }
    }
    with_texels(atlas, options, texels)
}

/// A lightmap of `texels` for `atlas`, with the bake's settings.
fn with_texels(atlas: &Atlas, options: &BakeOptions, texels: Vec<[f32; 4]>) -> Lightmap {
    Lightmap {
        width: atlas.width,
        height: atlas.height,
        texels,
        texel: options.texel,
        triangles: atlas.triangles.len(),
        area: atlas.area(),
    }
}

/// Bake `scene`; `progress(stage, fraction)` hears of each stage.
pub fn bake(
    ctx: &Arc<Context>,
    scene: &Scene,
    options: &BakeOptions,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<Bake, BakeError> {
    bake_refining(ctx, scene, options, progress, None)
}

/// Hears each lightmap a refining bake shows, after its number of steps.
pub type Shown<'a> = dyn FnMut(usize, &Lightmap) + 'a;

/// The solve's step counts at which a refining bake shows its lightmap:
/// 1, 2, 4, … and K itself.
pub fn refinement_steps(iterations: usize) -> Vec<usize> {
    let doubling = std::iter::successors(Some(1usize), |k| k.checked_mul(2)).take_while(|&k| k < iterations);
    doubling.chain(std::iter::once(iterations)).collect()
}

/// `bake`, and with `shown`, the lightmap of L_k after k steps of the solve
/// for each k of `refinement_steps` (the last is the bake's own), so that
/// a viewer can show the solution converge bounce by bounce. Each shown
/// lightmap is the solve run again from L_e to k steps: the series' partial
/// sums, not an estimate.
pub fn bake_refining(
    ctx: &Arc<Context>,
    scene: &Scene,
    options: &BakeOptions,
    progress: &mut dyn FnMut(&str, f64),
    mut shown: Option<&mut Shown>,
) -> Result<Bake, BakeError> {
    options.check()?;
    if scene.lights.len() > crate::scene::MAX_LIGHTS {
        return Err(BakeError::Scene {
            scene: scene.name.clone(),
            message: format!(
                "{} lights; the bake's emission pass takes at most {}: remove some",
                scene.lights.len(),
                crate::scene::MAX_LIGHTS
            ),
        });
    }
    let start = Instant::now();
    progress("charts and elements", 0.0);
    let atlas = atlas::build(scene, options.texel)?;
    lightmap_fits(ctx, scene, &atlas)?;
    let mut elements = super::coverage::elements_on_gpu(ctx, scene, &atlas)?;
    if elements.elements.is_empty() {
        return Err(BakeError::Scene {
            scene: scene.name.clone(),
            message: "no surface to bake: it has no triangles".into(),
        });
    }
    super::macroelements::on_gpu(ctx, &atlas, &mut elements, options.macro_size)?;
    progress("charts and elements", 1.0);
    let prep = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let form_factors = FormFactors::new(ctx, &atlas, &elements, options.hemicube())?;
    let block = options.block;
    let (mut g, draw) = form_factors.matrix(block, Matrix::page_entries(ctx), &mut |f| progress("form factors", f))?;
    let draw = draw / 1000.0;
    let g_time = start.elapsed().as_secs_f64();
    let start = Instant::now();
    progress("solve", 0.0);
    let le = super::emission::emission_on_gpu(ctx, scene, &atlas, &elements, options.shadowed)?;
    let emission_time = start.elapsed().as_secs_f64();
    let reflectance: Vec<DVec3> = elements.elements.iter().map(|e| e.reflectance).collect();
    let iterations_start = Instant::now();
    let texels = Texels { width: atlas.width, height: atlas.height, element: &elements.texel_element };
    let solver = Solver::new(ctx)?;
    let repack_start = Instant::now();
    solver.repack(ctx, &g, elements.macroelements)?.store(&mut g);
    let repack = repack_start.elapsed().as_secs_f64();
    let (matrices, vectors) = ((&g, &averaging_rows(&elements)), (&le[..], &reflectance[..]));
    let seams = if options.stitched { super::stitch::seam_points(scene, &atlas) } else { Vec::new() };
    let finished = |mut texels: Vec<[f32; 4]>| {
        super::stitch::stitch(&mut texels, &seams);
        with_texels(&atlas, options, texels)
    };
    if let Some(shown) = shown.as_mut() {
        for &k in refinement_steps(options.iterations).iter().take_while(|&&k| k < options.iterations) {
            let partial = solver.solve(ctx, matrices, vectors, k, Some(texels))?;
            shown(k, &finished(partial.texels.expect("the solve's lightmap")));
            progress("solve", k as f64 / options.iterations as f64);
        }
    }
    let mut solution = solver.solve(ctx, matrices, vectors, options.iterations, Some(texels))?;
    let texture = solution.texture_ms / 1000.0;
    let iterations = iterations_start.elapsed().as_secs_f64() - texture - repack;
    progress("solve", 1.0);
    let solve = start.elapsed().as_secs_f64();
    let copy_ms = g.copy_ms(ctx)?;
    let repacked_copy_ms = match (&g.blocks, &g.packets) {
        (Some(blocks), _) => blocks.copy_ms(ctx)?,
        (_, Some(packets)) => packets.copy_ms(ctx)?,
        _ => 0.0,
    };
    let lightmap = finished(solution.texels.take().expect("the solve's lightmap"));
    if let Some(shown) = shown {
        shown(options.iterations, &lightmap);
    }
    let times = BakeTimes {
        prep,
        g: g_time,
        draw,
        solve,
        emission: emission_time,
        repack,
        iterations,
        texture,
        step_ms: solution.step_ms,
        copy_ms,
        repacked_copy_ms,
        block_fill: g.blocks.as_ref().map(|b| b.fill(g.nonzeros())),
    };
    Ok(Bake { atlas, elements, nonzeros: g.nonzeros(), solution, lightmap, times })
}

impl Bake {
    /// Packing efficiency: the texels used (the elements) over the
    /// lightmap's area.
    pub fn packing(&self) -> f64 {
        self.elements.elements.len() as f64 / (f64::from(self.atlas.width) * f64::from(self.atlas.height)).max(1.0)
    }
}

/// Whether a lightmap of RGBA f32 texels fits one storage buffer's range.
fn lightmap_fits(ctx: &Context, scene: &Scene, atlas: &Atlas) -> Result<(), BakeError> {
    let bytes = 16 * u64::from(atlas.width) * u64::from(atlas.height);
    let range = u64::from(ctx.info.max_storage_buffer_range);
    if bytes > range {
        return Err(BakeError::Scene {
            scene: scene.name.clone(),
            message: format!(
                "a {}×{} lightmap ({bytes} bytes of RGBA f32) exceeds this device's storage-buffer range of {range}: bake with a larger --texel",
                atlas.width, atlas.height
            ),
        });
    }
    Ok(())
}

fn sidecar(path: &Path) -> std::path::PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(".bake");
    name.into()
}

/// Write the lightmap as an EXR with its sidecar (each atomically).
///
/// The sidecar goes first: a failure between the two leaves an old EXR
/// that the new sidecar's fingerprint or size refuses, never a new EXR read
/// with old settings.
pub fn write_lightmap(lightmap: &Lightmap, path: &Path) -> Result<(), BakeError> {
    // The atomic writes name the file (the sidecar or the EXR) they failed on.
    let written = |r: Result<(), crate::files::FileError>| {
        r.map_err(|e| BakeError::File { path: e.path, message: format!("cannot write it: {}", e.message) })
    };
    let text = format!("texel = {}\ntriangles = {}\narea = {}\n", lightmap.texel, lightmap.triangles, lightmap.area);
    written(crate::files::write_atomically(&sidecar(path), |tmp| {
        std::fs::write(tmp, &text).map_err(|e| e.to_string())
    }))?;
    let w = lightmap.width as usize;
    written(crate::files::write_rgba_exr(path, (lightmap.width, lightmap.height), |x, y| lightmap.texels[y * w + x]))
}

/// Read a lightmap and its sidecar; errors name the file and the fix.
pub fn read_lightmap(path: &Path) -> Result<Lightmap, BakeError> {
    let fail = |message: String| BakeError::File { path: path.display().to_string(), message };
    let settings = std::fs::read_to_string(sidecar(path)).map_err(|e| {
        fail(format!("cannot read its settings {} ({e}): bake it again with `umbra bake`", sidecar(path).display()))
    })?;
    let value = |key: &str| -> Result<f64, BakeError> {
        (settings.lines())
            .find_map(|l| l.strip_prefix(key).and_then(|r| r.trim().strip_prefix('=')).map(|v| v.trim().parse::<f64>()))
            .and_then(Result::ok)
            .ok_or_else(|| fail(format!("its settings lack a number for `{key}`: bake it again")))
    };
    let (texel, triangles, area) = (value("texel")?, value("triangles")?, value("area")?);
    if !(texel.is_finite() && texel > 0.0 && triangles >= 0.0 && triangles.fract() == 0.0 && area.is_finite()) {
        return Err(fail("its settings are not a bake's: bake it again".into()));
    }
    let image = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |resolution, _| (resolution.width(), vec![[0.0f32; 4]; resolution.width() * resolution.height()]),
        |(w, texels), pos, (r, g, b, a): (f32, f32, f32, f32)| texels[pos.y() * *w + pos.x()] = [r, g, b, a],
    )
    .map_err(|e| fail(format!("not a readable EXR: {e}")))?;
    let size = image.layer_data.size;
    let (_, texels) = image.layer_data.channel_data.pixels;
    Ok(Lightmap {
        width: size.width() as u32,
        height: size.height() as u32,
        texels,
        texel,
        triangles: triangles as usize,
        area,
    })
}

/// What a render needs of `lightmap` for `scene`: the atlas rebuilt with
/// the bake's settings and checked against the file's size, and each
/// object's vertices' lightmap positions.
pub fn baked_input(scene: &Scene, lightmap: &Lightmap) -> Result<crate::scene::lightmap::Baked, BakeError> {
    let atlas = atlas::build(scene, lightmap.texel)?;
    let area = atlas.area();
    if atlas.triangles.len() != lightmap.triangles || (area - lightmap.area).abs() > 1e-9 * area.max(1.0) {
        return Err(BakeError::Scene {
            scene: scene.name.clone(),
            message: format!(
                "the lightmap was baked for {} triangles of {:.6} m², and the scene has {} of {area:.6} m²: bake this scene",
                lightmap.triangles,
                lightmap.area,
                atlas.triangles.len()
            ),
        });
    }
    if (atlas.width, atlas.height) != (lightmap.width, lightmap.height) {
        return Err(BakeError::Scene {
            scene: scene.name.clone(),
            message: format!(
                "its lightmap at {} m per texel is {}x{}, and the file is {}x{}: it was baked for another scene; bake this one",
                lightmap.texel, atlas.width, atlas.height, lightmap.width, lightmap.height
            ),
        });
    }
    let mut positions: Vec<Vec<glam::Vec2>> =
        scene.objects.iter().map(|o| vec![glam::Vec2::ZERO; o.mesh.positions.len()]).collect();
    for t in &atlas.triangles {
        for k in 0..3 {
            positions[t.object][3 * t.index + k] = t.lightmap[k].as_vec2();
        }
    }
    Ok(crate::scene::lightmap::Baked {
        width: lightmap.width,
        height: lightmap.height,
        texels: lightmap.texels.clone(),
        positions,
    })
}

/// The texel size that gives about `elements` elements over the scene's
/// surface area.
pub fn texel_for(scene: &Scene, elements: usize) -> f64 {
    let area: f64 = scene
        .objects
        .iter()
        .map(|o| {
            let p: Vec<DVec3> = o.world_positions().map(|p| p.as_dvec3()).collect();
            p.chunks_exact(3).map(|t| (t[1] - t[0]).cross(t[2] - t[0]).length() / 2.0).sum::<f64>()
        })
        .sum();
    (area / elements.max(1) as f64).sqrt()
}

/// `scene` as it renders with its own lightmap: without the point lights
/// that stand for its emitters (the bake holds their light).
pub fn lit_by_bake(mut scene: Scene) -> Scene {
    if scene.lights_stand_for_emitters {
        scene.lights.clear();
    }
    scene
}

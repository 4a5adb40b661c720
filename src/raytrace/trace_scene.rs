//! The scene as the ray tracers read it (std430 storage buffers, laid out
//! as `shaders/raytrace/trace_scene.glsl` and `whitted.comp` declare them):
//! - the two-level BVH (`scene_bvh::of_scene`: a BLAS per distinct mesh,
//!   a TLAS over the objects' instances; uploaded by `upload_bvh` alone)
//!   over every object traced as triangles: all but the analytic spheres
//!   (when `analytic`; the path tracer traces the spheres' tessellations,
//!   as its oracle does) and the objects traced as Bézier patches (with
//!   `true_surfaces`). `traced_as_triangles` decides both the BVH's
//!   objects and the records' below, so that the BVH's numbering (kept
//!   objects in order, each mesh's triangles in order) is the records';
//! - per triangle, in that order (so `BvhHit.triangle` indexes it): its
//!   three unit vertex normals and its unit geometric normal (v₁ × v₂, the
//!   counter-clockwise front), w the material's index, all in world space
//!   from `Object::world_mesh`: vertex normals by the inverse transpose of
//!   the object's transform (right under non-uniform scale), and a
//!   mirroring transform's triangles listed with vertices 2 and 3 swapped,
//!   as the BVH reports a mirrored instance's hits (its weights swapped,
//!   its front the mesh's front: bvh.rs);
//! - the distinct materials: base colour and the BRDF's ior; roughness,
//!   exponent, metallic, k_s; emission and the model code; the optics
//!   (mirror reflectance or glass tint, its kind) with the glass's ior,
//!   the anisotropy and its angle, and whether it is double-sided; the
//!   base-colour slot's UV map (`UvMap::rows`, its UV set) and texture
//!   (its first texel, size, wrap modes and magnification filter);
//! - per triangle, in the records' order, its vertices' TEXCOORD_0 and
//!   TEXCOORD_1 and COLOR_0 (white where the mesh has none: the
//!   `surfaces` buffer, after the patches in set 0);
//! - the base-colour textures' texels, linear RGBA in f32 (sRGB-decoded as
//!   the raster path decodes them, `render::materials::linear_texels`),
//!   each texture whole at its own offset (`texels`, after the surfaces).
//!   A storage buffer, not a `texture2DArray` of one common size as first
//!   planned: lavapipe has no descriptor arrays, and an array would have
//!   resampled every texture not of that size, where this keeps each
//!   texture's own texels; the shader filters by hand (trace_scene.glsl:
//!   level 0, the texture's magnification filter and wrap modes, no ray
//!   cones), as `reference::texture::sample` does, which is its oracle.
//!   The texels' total is bounded by `MAX_TEXELS` (the plan refuses more);
//! - the analytic spheres (`Object::analytic_sphere`): centre and r², the
//!   radius and the material;
//! - the CSG solids (`Scene::csg`) as `Solids::gpu_buffers` lays them out
//!   (csg.glsl), each leaf's material (an index into its object's
//!   `materials`) renumbered into the materials above;
//! - with `true_surfaces`, the Bézier patches of objects that have them
//!   (`Object::patches`: the teapot) as `Patches::gpu_buffers` lays them
//!   out (bezier.glsl), in place of their tessellation. The nets are
//!   carried into world space here by the object's transform (a Bézier
//!   surface is affinely invariant: the image of the net is the net of the
//!   image, exactly), so the shader needs no per-object transform.
//!
//! Empty lists still bind: a dummy record with an empty box (lo > hi),
//! which `ray_box` (box.glsl) never meets.
//!
//! Lights are the scene's light block (`scene::light_block`), shared with
//! the raster paths.
//!
//! Oracle: the tracers' images against their CPU references
//! (tests/raytrace.rs, tests/pathtrace.rs), which read the scene itself;
//! tests/raytrace_levels.rs for instanced, mirrored and squashed meshes
//! (what the shader meets on the uploaded buffers against each object's
//! object-space mesh carried in f64, and the Whitted image); for the
//! textures and vertex colours, the textured Cornell box
//! (tests/common/textured.rs) against both references, which sample by
//! `reference::texture::sample` (`raycast::base_color`).

use crate::raytrace::bezier::Patches;
use crate::raytrace::bvh::Bvh;
use crate::raytrace::csg::{Csg, Solids};
use crate::raytrace::scene_bvh;
use crate::scene::material::{Filter, Wrap};
use crate::scene::{Material, Object, Optics, Scene, Slot, Texture};
use crate::vk::bytes::of_f32;
use crate::vk::{Buffer, Context, Error};
use ash::vk;
use glam::{Vec3, Vec4};
use std::sync::Arc;

/// The scene's buffers, uploaded once.
pub struct TraceScene {
    /// The BVH's buffers, in binding order from BVH_BINDING.
    pub bvh: Vec<Buffer>,
    pub triangles: Buffer,
    pub materials: Buffer,
    pub spheres: Buffer,
    pub sphere_count: u32,
    /// The CSG solids' buffers, in binding order from CSG_BINDING.
    pub csg: Vec<Buffer>,
    /// The Bézier patches' buffer (BEZIER_BINDING).
    pub patches: Vec<Buffer>,
    /// Each triangle's UVs and vertex colours (SURFACE_BINDING), then the
    /// base-colour textures' texels (TEXELS_BINDING).
    pub surfaces: Vec<Buffer>,
    /// How far off a surface secondary and shadow rays start: 10⁻⁴ of the
    /// scene's diagonal.
    pub offset: f32,
}

/// Upload `bvh`: the one place that knows its buffers.
fn upload_bvh(ctx: &Arc<Context>, bvh: &Bvh) -> Result<Vec<Buffer>, Error> {
    upload(ctx, "BVH ", bvh.gpu_buffers(), &[])
}

/// Whether the tracers meet `o` through the BVH, as triangles: not when it
/// is an analytic sphere met as such (`analytic`), nor when its Bézier
/// patches are (`true_surfaces`).
fn traced_as_triangles(o: &Object, analytic: bool, true_surfaces: bool) -> bool {
    !(analytic && o.analytic_sphere().is_some() || true_surfaces && o.patches.is_some())
}

/// Upload (name, bytes) buffers, names after `what`; an empty one as one
/// dummy record of `records[k]` bytes (`dummy`; none past `records`).
fn upload(
    ctx: &Arc<Context>,
    what: &str,
    buffers: Vec<(&str, Vec<u8>)>,
    records: &[usize],
) -> Result<Vec<Buffer>, Error> {
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    (buffers.into_iter().enumerate())
        .map(|(k, (name, bytes))| {
            let bytes = if bytes.is_empty() { dummy(records.get(k).copied().unwrap_or(0)) } else { bytes };
            Buffer::with_data(ctx, &format!("ray tracer: {what}{name}"), storage, &bytes)
        })
        .collect()
}

/// A record of `size` bytes: zeros, and when it has a box (lo, hi in its
/// first two vec4s) an empty one, lo = 1 > hi = −1.
fn dummy(size: usize) -> Vec<u8> {
    let mut words = vec![0u32; size / 4];
    if words.len() >= 8 {
        words[..3].fill(1f32.to_bits());
        words[4..7].fill((-1f32).to_bits());
    }
    words.into_iter().flat_map(u32::to_le_bytes).collect()
}

/// `tree` with leaf material k renumbered to `ids[k]`.
fn renumbered(tree: &Csg, ids: &[u32]) -> Csg {
    match tree {
        Csg::Leaf(p) => Csg::Leaf(crate::raytrace::csg::Primitive { material: ids[p.material as usize], ..*p }),
        Csg::Node(op, a, b) => Csg::Node(*op, Box::new(renumbered(a, ids)), Box::new(renumbered(b, ids))),
    }
}

impl TraceScene {
    /// The buffers of set 0 after the lights, in binding order: the BVH's
    /// (BVH_BINDING on), the CSG solids' (CSG_BINDING on), the patches'
    /// (BEZIER_BINDING), the surfaces' and texels' (SURFACE_BINDING on), as
    /// trace_scene.glsl numbers them.
    pub fn set0(&self) -> impl Iterator<Item = &Buffer> {
        self.bvh.iter().chain(&self.csg).chain(&self.patches).chain(&self.surfaces)
    }
}

/// The most texels of base-colour textures the tracers hold: a vec4 each
/// in one storage buffer, within lavapipe's 128 MiB `maxStorageBufferRange`.
pub const MAX_TEXELS: u64 = (128 << 20) / 16;

/// The most triangles the tracers hold: each one's surface record (UVs of
/// both sets and colours at its corners, 96 bytes, the largest of its
/// records) in one storage buffer within the same 128 MiB.
pub const MAX_TRIANGLES: u64 = (128 << 20) / 96;

/// The distinct base-colour textures of `scene`'s objects, in first-use order.
fn base_color_textures(scene: &Scene) -> Vec<usize> {
    let mut seen = Vec::new();
    for t in scene.objects.iter().filter_map(|o| o.material.base_color_texture) {
        if !seen.contains(&t) {
            seen.push(t);
        }
    }
    seen
}

/// How many texels the tracers' texel buffer holds for `scene`.
pub fn base_color_texels(scene: &Scene) -> u64 {
    base_color_textures(scene).iter().map(|&t| scene.textures[t].width as u64 * scene.textures[t].height as u64).sum()
}

/// The texture word `texture.w` (trace_scene.glsl's WRAP_* and TEXTURE_LINEAR).
fn texture_mode(t: &Texture) -> u32 {
    let wrap = |w: Wrap| match w {
        Wrap::Repeat => 0,
        Wrap::MirroredRepeat => 1,
        Wrap::ClampToEdge => 2,
    };
    let linear = if t.sampler.mag == Filter::Linear { 16 } else { 0 };
    wrap(t.sampler.wrap_u) | wrap(t.sampler.wrap_v) << 2 | linear
}

/// A material's record (8 × vec4), its base-colour texture's
/// (first texel, width, height, mode) in `texture` (first texel u32::MAX: none).
fn material_record(m: &Material, texture: [u32; 4]) -> [Vec4; 8] {
    let l = &m.lighting;
    let map = m.uv_map(Slot::BaseColor);
    let [r0, r1] = map.rows();
    let (optics, kind, glass_ior) = match m.optics {
        Optics::Opaque => (Vec3::ZERO, 0.0, 1.0),
        Optics::Mirror { reflectance } => (reflectance, 1.0, 1.0),
        Optics::Glass { ior, tint } => (tint, 2.0, ior),
    };
    [
        m.albedo.extend(l.ior),
        Vec4::new(m.roughness, l.exponent, m.metallic, l.specular),
        m.emission.extend(f32::from_bits(l.code())),
        optics.extend(kind),
        Vec4::new(glass_ior, l.anisotropy, l.anisotropy_angle, if m.double_sided { 1.0 } else { 0.0 }),
        Vec3::from(r0).extend(map.set as f32),
        Vec3::from(r1).extend(0.0),
        Vec4::from_array(texture.map(f32::from_bits)),
    ]
}

/// The texel buffer of `scene`'s base-colour textures (`textures`, in
/// order) and each one's texture word quadruple.
fn texel_buffer(scene: &Scene, textures: &[usize]) -> (Vec<Vec4>, Vec<[u32; 4]>) {
    let (mut texels, mut words) = (Vec::new(), Vec::new());
    for &k in textures {
        let t = &scene.textures[k];
        words.push([texels.len() as u32, t.width, t.height, texture_mode(t)]);
        texels.extend(crate::render::materials::linear_texels(t, true).into_iter().map(Vec4::from_array));
    }
    (texels, words)
}

impl TraceScene {
    /// `scene`'s buffers, its spheres intersected as such when `analytic`,
    /// its Bézier surfaces when `true_surfaces`.
    pub fn new(ctx: &Arc<Context>, scene: &Scene, analytic: bool, true_surfaces: bool) -> Result<TraceScene, Error> {
        let mut materials: Vec<Material> = Vec::new();
        let mut index = |m: &Material| match materials.iter().position(|k| k == m) {
            Some(i) => i,
            None => {
                materials.push(*m);
                materials.len() - 1
            }
        };
        let (mut records, mut surfaces, mut spheres) = (Vec::new(), Vec::new(), Vec::new());
        let mut patches = Patches::default();
        let as_triangles = |o: &Object| traced_as_triangles(o, analytic, true_surfaces);
        for o in &scene.objects {
            let id = index(&o.material) as u32;
            let material = f32::from_bits(id);
            if as_triangles(o) {
                let world = o.world_mesh();
                for t in 0..world.triangle_count() {
                    let p: [Vec3; 3] = std::array::from_fn(|k| world.positions[3 * t + k]);
                    let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
                    records.extend((0..3).map(|k| world.normals[3 * t + k].normalize_or_zero().extend(0.0)));
                    records.push(face.extend(material));
                    let at = |k: usize| 3 * t + k;
                    let uv = |uvs: &[glam::Vec2], k: usize| uvs.get(at(k)).copied().unwrap_or_default();
                    surfaces.extend((0..3).map(|k| {
                        let (uv0, uv1) = (uv(&world.uvs, k), uv(&world.uvs1, k));
                        Vec4::new(uv0.x, uv0.y, uv1.x, uv1.y)
                    }));
                    surfaces.extend((0..3).map(|k| world.colors.get(at(k)).copied().unwrap_or(Vec4::ONE)));
                }
            } else if let Some((c, r)) = o.analytic_sphere().filter(|_| analytic) {
                let (c, r) = (c.as_vec3(), r as f32);
                spheres.extend([c.extend(r * r), Vec4::new(r, material, 0.0, 0.0)]);
            } else if let Some(nets) = &o.patches {
                patches.patches.extend(Patches::new(nets, o.transform.as_dmat4(), id).patches);
            }
        }
        let trees: Vec<Csg> = (scene.csg.iter())
            .map(|s| renumbered(&s.tree, &s.materials.iter().map(|m| index(m) as u32).collect::<Vec<_>>()))
            .collect();
        // The scene file refuses what Solids::new would (settings/file/csg.rs).
        let solids = Solids::new(&trees).map_err(|e| Error::Unsupported(format!("scene `{}`: {e}", scene.name)))?;
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let flat = |v: &[Vec4]| of_f32(&v.iter().flat_map(|x| x.to_array()).collect::<Vec<_>>());
        let textures = base_color_textures(scene);
        let (texels, words) = texel_buffer(scene, &textures);
        let texture_of = |m: &Material| {
            let k = m.base_color_texture.and_then(|t| textures.iter().position(|&u| u == t));
            k.map_or([u32::MAX, 0, 0, 0], |k| words[k])
        };
        let material_records: Vec<Vec4> = materials.iter().flat_map(|m| material_record(m, texture_of(m))).collect();
        let attributes = vec![("surfaces", flat(&surfaces)), ("texels", flat(&texels))];
        let offset = crate::scene::framing::scene_bounds(scene).map_or(0.0, |b| 1e-4 * b.aabb.lo.distance(b.aabb.hi));
        Ok(TraceScene {
            bvh: upload_bvh(ctx, &scene_bvh::of_scene(scene, as_triangles))?,
            triangles: Buffer::with_data(ctx, "ray tracer: triangles", storage, &flat(&records))?,
            materials: Buffer::with_data(ctx, "ray tracer: materials", storage, &flat(&material_records))?,
            spheres: Buffer::with_data(ctx, "ray tracer: spheres", storage, &flat(&spheres))?,
            sphere_count: (spheres.len() / 2) as u32,
            // Record sizes: a solid, a node, a primitive (csg.glsl); a patch.
            csg: upload(ctx, "", solids.gpu_buffers(), &[48, 4, 64])?,
            patches: upload(ctx, "", patches.gpu_buffers(), &[304])?,
            // Record sizes: a triangle's surface (6 vec4), a texel.
            surfaces: upload(ctx, "", attributes, &[96, 16])?,
            offset,
        })
    }
}

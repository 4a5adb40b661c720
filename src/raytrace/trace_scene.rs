//! The scene as the ray tracers read it (std430 storage buffers, laid out
//! as `shaders/raytrace/trace_scene.glsl` and `whitted.comp` declare them):
//! - the BVH over the world triangles of every object but the analytic
//!   spheres (`raytrace::bvh`, uploaded by `upload_bvh` alone; the path
//!   tracer traces the spheres' tessellations, as its oracle does);
//! - per triangle, in the order given to `Bvh::build` (so `BvhHit.triangle`
//!   indexes it): its three unit vertex normals and its unit geometric
//!   normal (v₁ × v₂, the counter-clockwise front), w the material's index;
//! - the distinct materials: base colour and the BRDF's ior; roughness,
//!   exponent, metallic, k_s; emission and the model code; the optics
//!   (mirror reflectance or glass tint, its kind) with the glass's ior,
//!   the anisotropy and its angle, and whether it is double-sided;
//! - the analytic spheres (`Object::analytic_sphere`): centre and r², the
//!   radius and the material.
//!
//! Lights are the scene's light block (`scene::light_block`), shared with
//! the raster paths.
//!
//! Oracle: the tracers' images against their CPU references
//! (tests/raytrace.rs, tests/pathtrace.rs), which read the scene itself.

use crate::raytrace::bvh::Bvh;
use crate::scene::{Material, Optics, Scene};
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
    /// How far off a surface secondary and shadow rays start: 10⁻⁴ of the
    /// scene's diagonal.
    pub offset: f32,
}

/// Upload the BVH over `triangles`: the one place that knows its buffers.
fn upload_bvh(ctx: &Arc<Context>, triangles: &[[Vec3; 3]]) -> Result<Vec<Buffer>, Error> {
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    (Bvh::build(triangles).gpu_buffers().into_iter())
        .map(|(name, bytes)| Buffer::with_data(ctx, &format!("ray tracer: BVH {name}"), storage, &bytes))
        .collect()
}

/// A material's record (5 × vec4).
fn material_record(m: &Material) -> [Vec4; 5] {
    let l = &m.lighting;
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
    ]
}

impl TraceScene {
    /// `scene`'s buffers, its spheres intersected as such when `analytic`.
    pub fn new(ctx: &Arc<Context>, scene: &Scene, analytic: bool) -> Result<TraceScene, Error> {
        let mut materials: Vec<Material> = Vec::new();
        let mut index = |m: &Material| match materials.iter().position(|k| k == m) {
            Some(i) => i,
            None => {
                materials.push(*m);
                materials.len() - 1
            }
        };
        let (mut corners, mut records, mut spheres) = (Vec::new(), Vec::new(), Vec::new());
        for o in &scene.objects {
            let material = f32::from_bits(index(&o.material) as u32);
            if let Some((c, r)) = o.analytic_sphere().filter(|_| analytic) {
                let (c, r) = (c.as_vec3(), r as f32);
                spheres.extend([c.extend(r * r), Vec4::new(r, material, 0.0, 0.0)]);
                continue;
            }
            let world = o.world_mesh();
            for t in 0..world.triangle_count() {
                let p: [Vec3; 3] = std::array::from_fn(|k| world.positions[3 * t + k]);
                let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
                records.extend((0..3).map(|k| world.normals[3 * t + k].normalize_or_zero().extend(0.0)));
                records.push(face.extend(material));
                corners.push(p);
            }
        }
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let flat = |v: &[Vec4]| of_f32(&v.iter().flat_map(|x| x.to_array()).collect::<Vec<_>>());
        let material_records: Vec<Vec4> = materials.iter().flat_map(material_record).collect();
        let offset = crate::scene::framing::scene_bounds(scene).map_or(0.0, |b| 1e-4 * b.aabb.lo.distance(b.aabb.hi));
        Ok(TraceScene {
            bvh: upload_bvh(ctx, &corners)?,
            triangles: Buffer::with_data(ctx, "ray tracer: triangles", storage, &flat(&records))?,
            materials: Buffer::with_data(ctx, "ray tracer: materials", storage, &flat(&material_records))?,
            spheres: Buffer::with_data(ctx, "ray tracer: spheres", storage, &flat(&spheres))?,
            sphere_count: (spheres.len() / 2) as u32,
            offset,
        })
    }
}

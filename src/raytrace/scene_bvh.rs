//! The two-level BVH of a scene (lecture section 63's BLAS/TLAS): one
//! BLAS per distinct mesh (objects sharing an `Arc<Mesh>`, as glTF nodes
//! sharing a mesh do, share it), one instance per object with the object's
//! transform. A hit's triangle is its index in the kept objects'
//! triangle order, objects in order and each mesh's triangles in order: the
//! order of `reference::raycast::world_triangles` over the objects `keep`
//! keeps (over all of them when it keeps every one), so a tracer looks up
//! per-triangle normals and materials by it (`trace_scene.rs` pushes its
//! records for the same objects in the same order). Objects left out by
//! `keep` (analytic spheres, surfaces traced as Bézier patches) place
//! nothing and take no indices.
//!
//! Oracle: tests/raytrace_bvh.rs (every asset's hits, and four placed
//! teapots', against brute force over `world_triangles`).

use super::bvh::{Bvh, Placement};
use crate::scene::{Object, Scene};
use glam::Vec3;
use std::collections::HashMap;
use std::sync::Arc;

/// Each object's mesh as triangles in object space.
fn triangles(o: &Object) -> Vec<[Vec3; 3]> {
    o.mesh.positions.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect()
}

/// The BVH of the objects of `scene` that `keep` keeps.
pub fn of_scene(scene: &Scene, keep: impl Fn(&Object) -> bool) -> Bvh {
    let mut meshes: Vec<Vec<[Vec3; 3]>> = Vec::new();
    let mut index: HashMap<*const crate::scene::Mesh, usize> = HashMap::new();
    let mut placements = Vec::new();
    let mut base = 0u32;
    for o in &scene.objects {
        if !keep(o) {
            continue;
        }
        let mesh = *index.entry(Arc::as_ptr(&o.mesh)).or_insert_with(|| {
            meshes.push(triangles(o));
            meshes.len() - 1
        });
        placements.push(Placement { mesh, to_world: o.transform, base });
        base += o.mesh.positions.len() as u32 / 3;
    }
    let slices: Vec<&[[Vec3; 3]]> = meshes.iter().map(Vec::as_slice).collect();
    Bvh::instanced(&slices, &placements)
}

/// The one-level BVH of the same objects' world triangles (every
/// instance flattened into one BLAS): the baseline the two levels are
/// measured against (benches/raytrace.rs), numbering triangles as
/// `of_scene` does.
pub fn flattened(scene: &Scene, keep: impl Fn(&Object) -> bool) -> Bvh {
    let world: Vec<[Vec3; 3]> = (scene.objects.iter().filter(|o| keep(o)))
        .flat_map(|o| o.world_mesh().positions.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect::<Vec<_>>())
        .collect();
    Bvh::build(&world)
}

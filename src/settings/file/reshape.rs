//! An object's mesh reshaped in its local space: `subdivide` first
//! (`subdivide.rs`), then `deform` (`deform.rs`); the lattice drawn, when
//! asked, as an object of its own under the same transform.
//!
//! Oracle: the tests of `subdivide.rs` and `deform.rs`.

use super::deform::{self, DeformSpec};
use super::subdivide::{self, SubdivideSpec};
use super::{SceneFileError, Source};
use crate::scene::{Material, Mesh, Object};
use glam::{Mat4, Vec3};
use std::sync::Arc;
use toml::Spanned;

/// An object's optional `subdivide` and `deform` keys.
pub(super) struct Reshape<'a> {
    pub subdivide: Option<&'a Spanned<SubdivideSpec>>,
    pub deform: Option<&'a Spanned<DeformSpec>>,
}

impl Reshape<'_> {
    pub fn is_none(&self) -> bool {
        self.subdivide.is_none() && self.deform.is_none()
    }

    /// `mesh` subdivided, then deformed, and the lattice's mesh if shown.
    pub fn apply(
        &self,
        src: &Source,
        label: &str,
        mesh: Mesh,
        budget: &mut usize,
    ) -> Result<(Mesh, Option<Mesh>), SceneFileError> {
        let mesh = match self.subdivide {
            Some(s) => subdivide::apply(src, label, s, &mesh, budget)?,
            None => mesh,
        };
        match self.deform {
            Some(d) => deform::apply(src, label, d, &mesh, budget),
            None => Ok((mesh, None)),
        }
    }

    /// Reshape each distinct mesh of `objects` once (instances keep
    /// sharing it); returns their lattices, one per instance.
    pub fn apply_all(
        &self,
        src: &Source,
        label: &str,
        objects: &mut [Object],
        budget: &mut usize,
    ) -> Result<Vec<Object>, SceneFileError> {
        if self.is_none() {
            return Ok(Vec::new());
        }
        // (input mesh, reshaped mesh, its lattice), each built once.
        type Done = (Arc<Mesh>, Arc<Mesh>, Option<Arc<Mesh>>);
        let mut done: Vec<Done> = Vec::new();
        let mut lattices = Vec::new();
        for o in objects.iter_mut() {
            let (mesh, lattice) = match done.iter().find(|(from, ..)| Arc::ptr_eq(from, &o.mesh)) {
                Some((_, to, lattice)) => (to.clone(), lattice.clone()),
                None => {
                    let (to, lattice) =
                        self.apply(src, &format!("{label}: mesh of `{}`", o.name), (*o.mesh).clone(), budget)?;
                    let (to, lattice) = (Arc::new(to), lattice.map(Arc::new));
                    done.push((o.mesh.clone(), to.clone(), lattice.clone()));
                    (to, lattice)
                }
            };
            o.mesh = mesh;
            lattices.extend(lattice.map(|m| lattice_object(&o.name, m, o.transform)));
        }
        Ok(lattices)
    }
}

/// The lattice of object `name` under its transform: dark, casting no
/// shadows (a mirroring transform is baked into the mesh).
pub(super) fn lattice_object(name: &str, mesh: Arc<Mesh>, transform: Mat4) -> Object {
    let material = Material::lambert(Vec3::splat(0.05), Vec3::ZERO);
    let name = format!("{name} lattice");
    if transform.determinant() < 0.0 {
        return Object { casts_shadows: false, ..Object::new(&name, mesh.transformed(transform), material) };
    }
    Object { name, mesh, transform, material, casts_shadows: false, sphere: None, patches: None }
}

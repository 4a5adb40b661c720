//! A scene's CSG solids (`shape = "csg"` objects of scene files, lecture
//! sections 34 and 61): trees of spheres, boxes and capped cylinders in
//! world space (`raytrace::csg`, pure data), whose leaves' material ids
//! index the solid's own `materials`. Only ray tracing draws them: the
//! raster paths refuse a scene that has any (`settings::csg`).
//!
//! Oracle: tests/scene_files.rs (the corpus refuses malformed trees by
//! name); tests/raytrace_prims.rs (the hits of such trees).

use super::Material;
use crate::raytrace::csg::Csg;

#[derive(Debug, Clone, PartialEq)]
pub struct CsgObject {
    pub name: String,
    /// Where it was given (`file:line`), for messages.
    pub source: String,
    pub tree: Csg,
    /// Material 0 is the object's; a leaf that gives its own albedo has
    /// one after it.
    pub materials: Vec<Material>,
}

//! Surfaces of the lecture (sections 26, 27, 31, 32): tensor-product
//! Bézier patches by de Casteljau (`bezier_patch`), tensor-product
//! B-spline patches and NURBS surfaces by de Boor on rows, then columns
//! (`tensor`), the exact NURBS sphere and torus as spherical products of
//! rational arcs (`presets`), and adaptive tessellation to a chord
//! tolerance, crack-free, with normals from the partials (`tessellate`).
//!
//! Oracle: each module's tests; tests/curves.rs for scene files.

pub mod bezier_patch;
pub mod presets;
pub mod tensor;
pub mod tessellate;

use glam::DVec3;

/// A parametric surface with its first partial derivatives.
pub trait Surface {
    /// ([u_min, u_max], [v_min, v_max]).
    fn domain(&self) -> [(f64, f64); 2];
    /// The distinct knots (patch boundaries) of each direction, from the
    /// domain's start to its end.
    fn breakpoints(&self) -> [Vec<f64>; 2];
    /// [p, p_u, p_v] at (u, v).
    fn eval(&self, u: f64, v: f64) -> [DVec3; 3];
}

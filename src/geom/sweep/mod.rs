//! Surfaces from curves (lecture sections 29-31): translational sweeps
//! (`translation`), the spherical product and with it surfaces of
//! revolution (`spherical_product`), and skinned (lofted) surfaces through
//! section curves made compatible by degree elevation and knot insertion
//! (`compatible`, `loft`). Each is an exact NURBS surface
//! (`patches::tensor::NurbsSurface`), tessellated like any other.
//!
//! Oracle: each module's tests; the area convergence of a surface of
//! revolution in `spherical_product`.

pub mod compatible;
pub mod loft;
pub mod spherical_product;
pub mod translation;

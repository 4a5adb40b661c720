//! Curves of the lecture (sections 22-25, 27, 32): B-splines by de Boor
//! (`bspline`), Boehm knot insertion, clamping and degree elevation
//! (`knots`), Lane-Riesenfeld subdivision (`lane_riesenfeld`), rational
//! curves / NURBS (`nurbs`), rational circular arcs (`arcs`), and tubes
//! along curves with rotation-minimising frames (`flatten`, `frames`, `tube`). Bézier
//! curves are `geom::bezier`.
//!
//! Oracle: each module's tests; tests/curves.rs for scene files.

pub mod arcs;
pub mod bspline;
pub mod flatten;
pub mod frames;
pub mod knots;
pub mod lane_riesenfeld;
pub mod nurbs;
pub mod tube;

/// A control net or knot vector that defines no curve.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CurveError {
    #[error("degree {0} is out of range 1..=10")]
    Degree(usize),
    #[error("{points} control points are too few for degree {degree}: give at least {}", degree + 1)]
    TooFewPoints { points: usize, degree: usize },
    #[error("{knots} knots for {points} points of degree {degree}: give points + degree + 1 = {}", points + degree + 1)]
    KnotCount { knots: usize, points: usize, degree: usize },
    #[error("knots must be finite and non-decreasing (knot {0} is smaller than the one before or not finite)")]
    Decreasing(usize),
    #[error("knot {value} has multiplicity {multiplicity}, more than the degree {degree} inside the domain")]
    Multiplicity { value: f64, multiplicity: usize, degree: usize },
    #[error("the domain [u_n, u_(N-n)] = [{0}, {1}] is empty: spread the knots")]
    EmptyDomain(f64, f64),
    #[error("weight {index} is {value}: weights must be positive")]
    Weight { index: usize, value: f64 },
    #[error("{weights} weights for {points} points: give one per point")]
    WeightCount { weights: usize, points: usize },
    #[error("cannot insert knot {0}: it must lie in [u_n, u_(N-n)) with multiplicity below the degree")]
    Insert(f64),
    #[error("a coordinate is not finite")]
    NotFinite,
}

/// The highest degree accepted from a scene file.
pub const MAX_DEGREE: usize = 10;

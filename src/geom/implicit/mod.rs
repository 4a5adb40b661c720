//! Implicit surfaces (lecture sections 67–68): a scalar field
//! (`field.rs`) sampled at the corners of a grid of cells over a box
//! ([`Grid`]), polygonised by marching cubes or marching tetrahedra
//! (`march.rs`) through one 256-case table per method (`table.rs`). The
//! GPU twin (src/render/implicit.rs) runs the same tables on the same
//! samples and gives the same mesh.
//!
//! The samples are stored oriented and shifted, `s = f − c` or `c − f`
//! whichever makes the inside negative, as f32: both twins classify the
//! same numbers, so they agree on every corner's side; a sample exactly at
//! the iso value counts as outside (the lecture's "0 as positive").
//!
//! A surface that leaves the box is cut open at the box's faces.
//!
//! Oracle: `march.rs`'s tests (closed meshes on a sphere and on random
//! fields with every ambiguous face, area and volume converging at second
//! order) and tests/implicit.rs (the GPU twin against this one).

pub mod field;
mod march;
pub mod table;

pub use march::{polygonise, Surface};

use glam::DVec3;
use rayon::prelude::*;

/// Which cells the grid is cut into before triangulating.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The cube's 256 sign cases (section 67).
    Cubes,
    /// Six tetrahedra per cube (section 68, the Kuhn split).
    Tetrahedra,
}

impl Method {
    /// Edge kinds per grid point: the three axes, and for tetrahedra the
    /// three face diagonals and the body diagonal (`table::KIND_STEPS`).
    pub fn kinds(self) -> usize {
        match self {
            Method::Cubes => 3,
            Method::Tetrahedra => 7,
        }
    }
}

/// A field's oriented samples at the `(cells + 1)` corners per axis of a
/// box's grid, x fastest, then y, then z.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub cells: [usize; 3],
    pub min: DVec3,
    pub spacing: DVec3,
    /// Negative inside.
    pub values: Vec<f32>,
    /// The field's own values' range over the samples.
    pub range: (f64, f64),
}

impl Grid {
    /// Sample `field` at the corners of `cells` cells over `[min, max]`
    /// (which must be non-empty and cells at least 1 per axis).
    pub fn sample(field: &field::Field, iso: f64, min: DVec3, max: DVec3, cells: [usize; 3]) -> Grid {
        let spacing = (max - min) / DVec3::new(cells[0] as f64, cells[1] as f64, cells[2] as f64);
        let [px, py, _] = cells.map(|c| c + 1);
        let sign = if field.inside_above() { -1.0 } else { 1.0 };
        let raw: Vec<f64> = (0..px * py * (cells[2] + 1))
            .into_par_iter()
            .map(|n| {
                let (i, j, k) = (n % px, (n / px) % py, n / (px * py));
                field.value(min + spacing * DVec3::new(i as f64, j as f64, k as f64))
            })
            .collect();
        let range = raw.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        let values = raw.iter().map(|&v| (sign * (v - iso)) as f32).collect();
        Grid { cells, min, spacing, values, range }
    }

    /// Corners per axis.
    pub fn points(&self) -> [usize; 3] {
        self.cells.map(|c| c + 1)
    }

    pub fn index(&self, [i, j, k]: [usize; 3]) -> usize {
        let [px, py, _] = self.points();
        i + px * (j + py * k)
    }

    /// Whether some sample is inside and some outside: otherwise there is
    /// no surface to find.
    pub fn crosses(&self) -> bool {
        self.values.iter().any(|&v| v < 0.0) && self.values.iter().any(|&v| v >= 0.0)
    }

    /// The samples' gradient at a corner by central differences (one-sided
    /// on the grid's faces): outward, since the samples grow outward.
    pub fn gradient(&self, at: [usize; 3]) -> DVec3 {
        let points = self.points();
        let axis = |a: usize| {
            let (mut lo, mut hi) = (at, at);
            lo[a] = at[a].saturating_sub(1);
            hi[a] = (at[a] + 1).min(points[a] - 1);
            let d = f64::from(self.values[self.index(hi)]) - f64::from(self.values[self.index(lo)]);
            d / ((hi[a] - lo[a]) as f64 * self.spacing[a])
        };
        DVec3::new(axis(0), axis(1), axis(2))
    }
}

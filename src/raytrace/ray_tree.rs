//! The ray tree's limits (lecture section 57), shared by the settings
//! (`--ray-depth`), the GPU tracer (`shaders/raytrace/whitted.comp`, whose
//! stack holds `MAX_DEPTH + 1` rays: a depth-first search that pushes both
//! children of a ray leaves at most one pending sibling a level) and the
//! CPU reference (`reference::whitted`).
//!
//! Oracle: tests/raytrace.rs (a depth-1 trace is told apart from the
//! default's; the GPU's tree against the reference's) and the malformed
//! scene-file corpus (tests/corpus/scenes/raytrace-05-ray-depth.toml).

/// The deepest ray tree a frame may ask for (1: the primary ray alone).
pub const MAX_DEPTH: u32 = 8;
/// The depths `--ray-depth` takes.
pub const DEPTHS: std::ops::RangeInclusive<u32> = 1..=MAX_DEPTH;
/// The depth when none is asked for: a primary ray, a glass sphere's two
/// surfaces and what lies behind them, and a mirror's view of that.
pub const DEFAULT_DEPTH: u32 = 5;
/// The lecture's pruning threshold: a child ray whose weight (the product
/// of the reflectances and transmittances above it) is below this in
/// every channel is not traced. 1/256 is the display's least step for a
/// radiance of 1.
pub const PRUNE_WEIGHT: f64 = 1.0 / 256.0;

#[cfg(test)]
mod tests {
    #[test]
    fn the_gpu_tracer_prunes_where_the_reference_does() {
        assert_eq!(super::PRUNE_WEIGHT, crate::reference::whitted::PRUNE);
    }
}

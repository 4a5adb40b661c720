//! Visibility (lecture section 39, and section 36's BSP tree): which
//! source triangle each pixel sees, and its barycentric weights there, by
//! one of four algorithms (`settings::Visibility`): the z-buffer (here),
//! painter's depth sort (`painter.rs`), a BSP tree traversed back to front
//! (`bsp.rs`) and the scanline algorithm (`scanline.rs`). Each drawing
//! algorithm rasterises with `raster.rs`, multithreaded over tiles of the
//! framebuffer (each tile draws the pieces that reach it, in the
//! algorithm's order). Masked materials drop the samples their alpha cuts
//! (`keep`), whichever algorithm draws them, as the GPU's discard does.
//!
//! Oracle: tests/software.rs (every algorithm against the z-buffer on every
//! asset; the z-buffer against the Vulkan forward path).

pub mod bsp;
pub mod painter;
pub mod scanline;

use super::clip::fan;
use super::pipeline::Piece;
use super::raster::{Rect, Sample, Triangle, Viewport};
use glam::DVec3;
use rayon::prelude::*;

/// What a pixel sees: a source triangle, its depth (Vulkan's z = Z/W) and
/// the barycentric weights of the triangle's vertices there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fragment {
    pub triangle: usize,
    /// Whether the triangle's front face is seen.
    pub front: bool,
    pub z: f64,
    pub bary: DVec3,
}

/// Whether a sample of a source triangle survives its alpha mask.
pub type Keep<'a> = &'a (dyn Fn(usize, DVec3) -> bool + Sync);

/// Side of a tile, pixels.
const TILE: u32 = 32;

/// A piece's triangles set up for rasterisation (its fan).
pub fn setup(piece: &Piece, viewport: Viewport) -> Vec<Triangle> {
    fan(&piece.polygon).filter_map(|t| Triangle::new(t.map(|v| v.clip), t.map(|v| v.bary), viewport)).collect()
}

/// The framebuffer's tiles, row-major.
fn tiles(viewport: Viewport) -> Vec<Rect> {
    let mut out = Vec::new();
    for y0 in (0..viewport.height).step_by(TILE as usize) {
        for x0 in (0..viewport.width).step_by(TILE as usize) {
            out.push(Rect { x0, y0, x1: (x0 + TILE).min(viewport.width), y1: (y0 + TILE).min(viewport.height) });
        }
    }
    out
}

fn overlaps(a: &Rect, b: &Rect) -> bool {
    a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1
}

/// Run `draw` on every tile in parallel, with the triangles (piece index,
/// triangle) that reach it in `order`, and assemble the per-pixel results
/// each returns (its pixels row-major) into the framebuffer's.
pub fn per_tile<T: Send + Clone + Default>(
    viewport: Viewport,
    setups: &[Vec<Triangle>],
    order: &[usize],
    draw: impl Fn(Rect, &[(usize, &Triangle)]) -> Vec<T> + Sync,
) -> Vec<T> {
    let tiles = tiles(viewport);
    let results: Vec<(Rect, Vec<T>)> = tiles
        .par_iter()
        .map(|tile| {
            let reaching: Vec<(usize, &Triangle)> = order
                .iter()
                .flat_map(|&p| setups[p].iter().map(move |t| (p, t)))
                .filter(|(_, t)| overlaps(&t.bounds, tile))
                .collect();
            (*tile, draw(*tile, &reaching))
        })
        .collect();
    let mut out = vec![T::default(); (viewport.width * viewport.height) as usize];
    for (tile, pixels) in results {
        let w = tile.x1 - tile.x0;
        for (k, v) in pixels.into_iter().enumerate() {
            let (x, y) = (tile.x0 + k as u32 % w, tile.y0 + k as u32 / w);
            out[(y * viewport.width + x) as usize] = v;
        }
    }
    out
}

/// How a drawn sample meets what the pixel holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Test {
    /// The z-buffer's: kept where nearer (Vulkan's LESS).
    Nearer,
    /// Painter's: every sample paints over.
    Over,
}

/// Draw `pieces` in `order` into a fresh frame.
pub fn draw(pieces: &[Piece], order: &[usize], viewport: Viewport, test: Test, keep: Keep) -> Vec<Option<Fragment>> {
    let setups: Vec<Vec<Triangle>> = pieces.par_iter().map(|p| setup(p, viewport)).collect();
    per_tile(viewport, &setups, order, |tile, reaching| {
        let w = tile.x1 - tile.x0;
        let mut pixels: Vec<Option<Fragment>> = vec![None; (w * (tile.y1 - tile.y0)) as usize];
        for &(p, triangle) in reaching {
            let (source, front) = (pieces[p].triangle, pieces[p].front);
            triangle.samples(tile, viewport, |s: Sample| {
                let at = &mut pixels[((s.y - tile.y0) * w + s.x - tile.x0) as usize];
                let wins = test == Test::Over || at.is_none_or(|f| s.z < f.z);
                if wins && keep(source, s.attributes) {
                    *at = Some(Fragment { triangle: source, front, z: s.z, bary: s.attributes });
                }
            });
        }
        pixels
    })
}

/// The z-buffer: every piece, the nearest sample kept per pixel.
pub fn zbuffer(pieces: &[Piece], viewport: Viewport, keep: Keep) -> Vec<Option<Fragment>> {
    let order: Vec<usize> = (0..pieces.len()).collect();
    draw(pieces, &order, viewport, Test::Nearer, keep)
}

//! The scanline algorithm (lecture section 39): all polygons together, a
//! scan line at a time, with a one-line depth buffer. An edge table holds
//! each triangle under the first line it may cover; the active list gains
//! them as the line reaches them and drops them past their last; every
//! active triangle's span on the line (`raster::Triangle::span`) is
//! resolved against the line's depths. Bands of lines run in parallel, each
//! with its own tables.
//!
//! Oracle: tests/software.rs (the same visible triangle per pixel as the
//! z-buffer on every asset).

use super::{setup, Fragment, Keep};
use crate::software::pipeline::Piece;
use crate::software::raster::{Triangle, Viewport};
use rayon::prelude::*;

/// Lines per band.
const BAND: u32 = 8;

pub fn scanline(pieces: &[Piece], viewport: Viewport, keep: Keep) -> Vec<Option<Fragment>> {
    let setups: Vec<Vec<Triangle>> = pieces.par_iter().map(|p| setup(p, viewport)).collect();
    let mut triangles: Vec<(usize, &Triangle)> =
        setups.iter().enumerate().flat_map(|(p, ts)| ts.iter().map(move |t| (p, t))).collect();
    // The edge table: by first line.
    triangles.sort_by_key(|(_, t)| t.bounds.y0);
    let bands: Vec<u32> = (0..viewport.height).step_by(BAND as usize).collect();
    let lines: Vec<Vec<Option<Fragment>>> = bands
        .par_iter()
        .flat_map_iter(|&y0| {
            let y1 = (y0 + BAND).min(viewport.height);
            let mut next = triangles.partition_point(|(_, t)| t.bounds.y0 < y0);
            // Those that started above the band and reach into it.
            let mut active: Vec<(usize, &Triangle)> =
                triangles[..next].iter().filter(|(_, t)| t.bounds.y1 > y0).copied().collect();
            let mut out = Vec::new();
            for row in y0..y1 {
                while next < triangles.len() && triangles[next].1.bounds.y0 <= row {
                    active.push(triangles[next]);
                    next += 1;
                }
                active.retain(|(_, t)| t.bounds.y1 > row);
                let mut line: Vec<Option<Fragment>> = vec![None; viewport.width as usize];
                for &(p, t) in &active {
                    let Some(span) = t.span(row, viewport) else { continue };
                    let (source, front) = (pieces[p].triangle, pieces[p].front);
                    let (x0, x1) = (t.bounds.x0, t.bounds.x1);
                    span.samples(row, x0, x1, viewport, &mut |s| {
                        let at = &mut line[s.x as usize];
                        if at.is_none_or(|f| s.z < f.z) && keep(source, s.attributes) {
                            *at = Some(Fragment { triangle: source, front, z: s.z, bary: s.attributes });
                        }
                    });
                }
                out.push(line);
            }
            out
        })
        .collect();
    lines.concat()
}

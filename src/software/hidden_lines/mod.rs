//! Hidden-line drawings (lecture sections 37 and 38): a scene's visible
//! silhouettes, creases and boundaries as vector lines, by Appel's
//! quantitative invisibility, written as SVG or rasterised to PNG with
//! Bresenham's lines (section 11). `umbra render SCENE --style lines
//! --out drawing.svg` (`--hidden dashed` adds the hidden lines dashed,
//! `--crease-angle DEG` sets the creases).
//!
//! - `view.rs`: the camera's projection, facing (edge-on faces included);
//! - `edges.rs`: clipping (near and far planes, user clip planes), welding,
//!   adjacency, and the classes of edges for a view;
//! - `grid.rs`: image-space bins of faces and contour edges;
//! - `occluders.rs`: a fresh count of the faces in front of a point;
//! - `appel.rs`: splitting at contour crossings and propagating the QI;
//! - `svg.rs`, `raster.rs`: the two outputs.
//!
//! Materials are taken as opaque (alpha is not looked at); double-sided
//! ones hide with their backs too.
//!
//! Oracle: the tests below (a cube from a general view has exactly its nine
//! visible edges, perspective and orthographic), and tests/hidden_lines.rs
//! (every segment's visibility against ray casts through
//! `reference::bvh`, and the SVG read back by rsvg-convert).

mod appel;
mod edges;
mod grid;
mod occluders;
mod raster;
mod svg;
mod view;

pub use appel::Stats;
pub use edges::{Class, COPLANAR_DEG};
pub use view::{Facing, View, EDGE_ON};

use crate::files::FileError;
use crate::scene::Scene;
use crate::settings::Hidden;
use glam::{DVec2, DVec3, Vec4};
use std::path::Path;

/// A hidden-line drawing that cannot be made or written.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("--crease-angle {0}: must be a number of degrees from 0 to 180")]
    CreaseAngle(f64),
    #[error("object `{object}`: vertex {vertex} is not a finite number; fix or remove it in the scene")]
    NonFinite { object: String, vertex: usize },
    #[error("{path}: a hidden-line drawing is written as .svg (vector) or .png (rasterised); use one of those")]
    Format { path: String },
    #[error(transparent)]
    File(#[from] FileError),
}

/// How a drawing is made.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Edges between faces whose normals differ by more than this
    /// (degrees) are creases.
    pub crease_angle_deg: f64,
    /// World-space planes (a, b, c, d) keeping a x + b y + c z + d >= 0,
    /// as the renderer's.
    pub clip_planes: Vec<Vec4>,
}

impl Default for Options {
    fn default() -> Self {
        Options { crease_angle_deg: 30.0, clip_planes: Vec::new() }
    }
}

/// A line of the drawing: a run of one edge with one visibility.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub class: Class,
    /// Quantitative invisibility: 0 is visible, otherwise how many faces hide it.
    pub qi: u32,
    /// End points in pixels (x right, y down, the frame's corner at 0, 0).
    pub image: [DVec2; 2],
    /// The same in world space.
    pub world: [DVec3; 2],
}

impl Segment {
    pub fn visible(&self) -> bool {
        self.qi == 0
    }
}

/// A hidden-line drawing.
#[derive(Debug, Clone)]
pub struct Drawing {
    /// The scene's name.
    pub title: String,
    pub view: View,
    pub segments: Vec<Segment>,
    pub stats: Stats,
}

impl Drawing {
    pub fn size(&self) -> (u32, u32) {
        (self.view.width, self.view.height)
    }

    pub fn visible(&self) -> impl Iterator<Item = &Segment> {
        self.segments.iter().filter(|s| s.visible())
    }
}

/// The output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
}

impl Format {
    /// The format a path's extension names.
    pub fn of(path: &Path) -> Result<Format, Error> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            _ => Err(Error::Format { path: path.display().to_string() }),
        }
    }
}

/// The hidden-line drawing of `scene` seen by its camera in a `size` frame.
pub fn draw(scene: &Scene, size: (u32, u32), options: &Options) -> Result<Drawing, Error> {
    let crease = options.crease_angle_deg;
    if !(0.0..=180.0).contains(&crease) {
        return Err(Error::CreaseAngle(crease));
    }
    let view = View::new(&scene.camera, size);
    let mut planes = view.depth_planes().to_vec();
    planes.extend(options.clip_planes.iter().map(|p| p.as_dvec4()));
    let surface = edges::Surface::new(scene, &planes)?;
    let facings = surface.facings(&view);
    let projected: Vec<DVec3> = surface.positions.iter().map(|&p| view.project(p)).collect();
    let (drawn, classes): (Vec<usize>, Vec<Class>) =
        (0..surface.edges.len()).filter_map(|e| surface.class(e, &facings, crease).map(|c| (e, c))).unzip();
    let hiding = surface.faces.iter().zip(&facings).enumerate();
    let hiding = hiding.filter(|(_, (f, &x))| appel::hiding_side(x, f.double_sided) != 0);
    let triangles = hiding.map(|(i, (f, _))| (i as u32, f.v.map(|v| projected[v as usize]))).collect();
    let occluders = occluders::Occluders::new(triangles, size);
    let input = appel::Input {
        surface: &surface,
        projected: &projected,
        facings: &facings,
        drawn: &drawn,
        occluders: &occluders,
        size,
    };
    let (pieces, stats) = appel::quantitative_invisibility(&input);
    let mut segments = Vec::new();
    for ((&e, &class), pieces) in drawn.iter().zip(&classes).zip(&pieces) {
        let [a, b] = surface.edges[e].v.map(|v| surface.positions[v as usize]);
        let [pa, pb] = [a, b].map(|p| view.project(p).truncate());
        // Runs of pieces that are all visible or all hidden make one segment.
        let mut runs: Vec<([f64; 2], u32)> = Vec::new();
        for piece in pieces {
            match runs.last_mut() {
                Some((s, qi)) if (*qi == 0) == (piece.qi == 0) => {
                    s[1] = piece.s[1];
                    *qi = (*qi).min(piece.qi);
                }
                _ => runs.push((piece.s, piece.qi)),
            }
        }
        for ([s0, s1], qi) in runs {
            segments.push(Segment {
                class,
                qi,
                image: [pa.lerp(pb, s0), pa.lerp(pb, s1)],
                world: [view.world_at(a, b, s0), view.world_at(a, b, s1)],
            });
        }
    }
    Ok(Drawing { title: scene.name.clone(), view, segments, stats })
}

/// Write `drawing` to `path` as its extension says (.svg or .png), with
/// the hidden lines as `hidden` says, atomically.
pub fn write(drawing: &Drawing, hidden: Hidden, path: &Path) -> Result<(), Error> {
    match Format::of(path)? {
        Format::Svg => svg::write(drawing, hidden, path),
        Format::Png => raster::write(drawing, hidden, path),
    }
}

#[cfg(test)]
mod tests {
    use super::edges::tests::{cube_scene, general_camera};
    use super::*;

    fn cube_drawing(orthographic: bool) -> Drawing {
        let mut scene = cube_scene();
        scene.camera = general_camera(&scene);
        if orthographic {
            scene.camera.orthographic = Some(1.2);
        }
        draw(&scene, (200, 150), &Options::default()).unwrap()
    }

    #[test]
    fn a_cube_from_a_general_view_has_exactly_its_nine_visible_edges() {
        for orthographic in [false, true] {
            let d = cube_drawing(orthographic);
            let visible: Vec<_> = d.visible().collect();
            assert_eq!(visible.len(), 9, "orthographic {orthographic}: {visible:#?}");
            let count = |c: Class| visible.iter().filter(|s| s.class == c).count();
            assert_eq!((count(Class::Silhouette), count(Class::Crease)), (6, 3));
            // The three hidden edges meet at the far corner, one face deep.
            let hidden: Vec<_> = d.segments.iter().filter(|s| !s.visible()).collect();
            assert_eq!(hidden.len(), 3, "{hidden:#?}");
            assert!(hidden.iter().all(|s| s.qi == 1));
            assert_eq!(
                (d.stats.components, d.stats.disagreements, d.stats.reseeds, d.stats.loop_mismatches),
                (1, 0, 0, 0),
                "{:?}",
                d.stats
            );
        }
    }

    #[test]
    fn a_bad_crease_angle_and_output_are_refused_by_name() {
        let e = draw(&cube_scene(), (8, 8), &Options { crease_angle_deg: -1.0, ..Options::default() });
        assert!(e.unwrap_err().to_string().starts_with("--crease-angle -1"));
        let e = Format::of(Path::new("out/drawing.exr")).unwrap_err().to_string();
        assert!(e.contains("out/drawing.exr") && e.contains(".svg"), "{e}");
    }
}

//! `shape = "patch"`: a tensor-product Bézier, B-spline or NURBS patch
//! from its control net, or the exact NURBS sphere or torus
//! (`preset`), tessellated adaptively to a chord tolerance in metres
//! (geom::patches::tessellate) with normals from the partials. The syntax
//! is in docs/scene-files.md, "Curves, patches and sweeps".
//!
//! Oracle: tests/curves.rs (the sphere and torus are closed 2-manifolds
//! after welding, bad nets are refused by line and key).

use super::curve::positive;
use super::{SceneFileError, Source};
use crate::geom::curves::bspline::clamped_uniform_knots;
use crate::geom::curves::{CurveError, MAX_DEGREE};
use crate::geom::patches::bezier_patch::BezierPatch;
use crate::geom::patches::tensor::NurbsSurface;
use crate::geom::patches::tessellate::tessellate;
use crate::geom::patches::{presets, Surface};
use crate::geom::trimesh::TriMesh;
use crate::scene::Mesh;
use glam::DVec3;
use serde::Deserialize;
use toml::Spanned;

#[derive(Debug, Deserialize, Clone, Copy, PartialEq)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum PatchKind {
    Bezier,
    Bspline,
    Nurbs,
}

#[derive(Debug, Deserialize, Clone, Copy, PartialEq)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum Preset {
    Sphere,
    Torus,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PatchSpec {
    kind: Option<PatchKind>,
    preset: Option<Preset>,
    degree: Option<[usize; 2]>,
    /// points[i][j] = [x, y, z], i along u.
    points: Option<Vec<Vec<Vec<f64>>>>,
    weights: Option<Vec<Vec<f64>>>,
    knots_u: Option<Vec<f64>>,
    knots_v: Option<Vec<f64>>,
    radius: Option<f64>,
    major_radius: Option<f64>,
    minor_radius: Option<f64>,
    tolerance: Option<f64>,
}

/// The tessellated patch, within the file's triangle budget.
pub(super) fn mesh(
    src: &Source,
    label: &str,
    spec: &Spanned<PatchSpec>,
    budget: &mut usize,
) -> Result<Mesh, SceneFileError> {
    let what = format!("{label}: patch");
    let err = |key: &str, message: String| src.error(spec, format!("{what}.{key}"), message);
    let s = spec.get_ref();
    let tolerance = positive(src, spec, &format!("{what}.tolerance"), s.tolerance, 1e-3)?;
    let surface: Box<dyn Surface> = match (s.kind, s.preset) {
        (Some(_), Some(_)) | (None, None) => {
            return Err(err(
                "kind",
                "give exactly one of kind (bezier, bspline, nurbs) and preset (sphere, torus)".into(),
            ))
        }
        (None, Some(preset)) => {
            if s.points.is_some()
                || s.weights.is_some()
                || s.knots_u.is_some()
                || s.knots_v.is_some()
                || s.degree.is_some()
            {
                return Err(err(
                    "preset",
                    "a preset takes no control net: drop points, weights, knots and degree".into(),
                ));
            }
            match preset {
                Preset::Sphere => {
                    Box::new(presets::sphere(positive(src, spec, &format!("{what}.radius"), s.radius, 0.5)?))
                }
                Preset::Torus => {
                    let major = positive(src, spec, &format!("{what}.major_radius"), s.major_radius, 0.5)?;
                    let minor = positive(src, spec, &format!("{what}.minor_radius"), s.minor_radius, 0.15)?;
                    if minor >= major {
                        return Err(err("minor_radius", "must be less than major_radius".into()));
                    }
                    Box::new(presets::torus(major, minor))
                }
            }
        }
        (Some(kind), None) => net_surface(&err, kind, s)?,
    };
    let m = tessellate(surface.as_ref(), tolerance, *budget).map_err(|e| {
        err(
            "tolerance",
            format!("{e}: the file's objects may make at most {} triangles", super::objects::TRIANGLE_BUDGET),
        )
    })?;
    finish(&err, m, budget)
}

/// The built mesh, refused if empty, counted against the budget.
pub(super) fn finish(
    err: &dyn Fn(&str, String) -> SceneFileError,
    m: TriMesh,
    budget: &mut usize,
) -> Result<Mesh, SceneFileError> {
    if m.triangle_count() == 0 {
        return Err(err("points", "the control net is degenerate: its surface has no area".into()));
    }
    *budget -= m.triangle_count().min(*budget);
    Ok(Mesh::from_indexed(&m))
}

fn net_surface(
    err: &dyn Fn(&str, String) -> SceneFileError,
    kind: PatchKind,
    s: &PatchSpec,
) -> Result<Box<dyn Surface>, SceneFileError> {
    if s.radius.is_some() || s.major_radius.is_some() || s.minor_radius.is_some() {
        return Err(err(
            "radius",
            "radius, major_radius and minor_radius belong to preset = \"sphere\" or \"torus\"".into(),
        ));
    }
    let rows =
        s.points.as_ref().ok_or_else(|| err("points", "give the control net as rows of [x, y, z] points".into()))?;
    let cols = rows.first().map_or(0, Vec::len);
    if rows.len() < 2 || cols < 2 {
        return Err(err("points", "the net needs at least 2 rows of at least 2 points".into()));
    }
    let mut net = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        if row.len() != cols {
            return Err(err(
                "points",
                format!("row {i} has {} points, row 0 has {cols}: every row needs as many", row.len()),
            ));
        }
        let mut r = Vec::new();
        for (j, p) in row.iter().enumerate() {
            if p.len() != 3 || !p.iter().all(|x| x.is_finite()) {
                return Err(err("points", format!("point [{i}][{j}] must be three finite numbers")));
            }
            r.push(DVec3::new(p[0], p[1], p[2]));
        }
        net.push(r);
    }
    let size = [rows.len(), cols];
    if kind == PatchKind::Bezier {
        if s.knots_u.is_some() || s.knots_v.is_some() || s.weights.is_some() {
            return Err(err(
                "knots_u",
                "a Bézier patch has no knots or weights: use kind = \"bspline\" or \"nurbs\"".into(),
            ));
        }
        if s.degree.is_some_and(|d| d != [size[0] - 1, size[1] - 1]) {
            return Err(err(
                "degree",
                format!(
                    "a Bézier net of {} x {} points has degree [{}, {}]",
                    size[0],
                    size[1],
                    size[0] - 1,
                    size[1] - 1
                ),
            ));
        }
        return Ok(Box::new(BezierPatch::new(net).expect("a checked rectangle")));
    }
    let degree = s.degree.unwrap_or([3.min(size[0] - 1), 3.min(size[1] - 1)]);
    if let Some(d) = degree.iter().find(|d| !(1..=MAX_DEGREE).contains(*d)) {
        return Err(err("degree", CurveError::Degree(*d).to_string()));
    }
    let knots_u = s.knots_u.clone().unwrap_or_else(|| clamped_uniform_knots(degree[0], size[0]));
    let knots_v = s.knots_v.clone().unwrap_or_else(|| clamped_uniform_knots(degree[1], size[1]));
    let weights = match (kind, &s.weights) {
        (PatchKind::Bspline, Some(_)) => {
            return Err(err("weights", "a B-spline patch has no weights: use kind = \"nurbs\"".into()))
        }
        (PatchKind::Nurbs, None) => {
            return Err(err(
                "weights",
                "a NURBS patch needs weights, rows of one per point: give weights or use kind = \"bspline\"".into(),
            ))
        }
        (_, Some(w)) => w.clone(),
        (_, None) => vec![vec![1.0; size[1]]; size[0]],
    };
    NurbsSurface::new(degree, knots_u, knots_v, &net, &weights).map(|n| Box::new(n) as Box<dyn Surface>).map_err(
        |(axis, e)| {
            let key = match e {
                CurveError::Weight { .. } | CurveError::WeightCount { .. } => "weights",
                CurveError::TooFewPoints { .. } => "points",
                CurveError::Degree(_) => "degree",
                _ if axis == 0 => "knots_u",
                _ => "knots_v",
            };
            err(key, e.to_string())
        },
    )
}

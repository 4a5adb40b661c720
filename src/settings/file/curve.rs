//! `shape = "curve"`: a Bézier, B-spline or NURBS curve drawn as a tube
//! (geom::curves::tube), with its control polygon as thinner tubes when
//! `control_polygon = true`; and the curve table that the sweeps reuse for
//! their profiles and sections (`sweep.rs`). The syntax is in
//! docs/scene-files.md, "Curves, patches and sweeps".
//!
//! Oracle: tests/curves.rs (the assets load, tubes are closed, every bad
//! net is refused by line and key).

use super::{SceneFileError, Source};
use crate::geom::curves::bspline::clamped_uniform_knots;
use crate::geom::curves::nurbs::Nurbs;
use crate::geom::curves::tube::{curve_tube, polygon_tubes};
use crate::geom::curves::{CurveError, MAX_DEGREE};
use crate::geom::trimesh::TessellationError;
use crate::scene::Mesh;
use glam::DVec3;
use serde::Deserialize;
use toml::Spanned;

#[derive(Debug, Deserialize, Clone, Copy, PartialEq)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
pub(super) enum CurveKind {
    Bezier,
    Bspline,
    Nurbs,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CurveSpec {
    kind: CurveKind,
    points: Vec<Vec<f64>>,
    weights: Option<Vec<f64>>,
    knots: Option<Vec<f64>>,
    degree: Option<usize>,
    /// For shape = "curve" only.
    tube_radius: Option<f64>,
    tolerance: Option<f64>,
    control_polygon: Option<bool>,
}

/// Which key of the curve table a geometry error is about.
fn key_of(e: &CurveError) -> &'static str {
    match e {
        CurveError::Degree(_) => "degree",
        CurveError::TooFewPoints { .. } | CurveError::NotFinite => "points",
        CurveError::Weight { .. } | CurveError::WeightCount { .. } => "weights",
        _ => "knots",
    }
}

/// A positive, finite number, or the default.
pub(super) fn positive<T>(
    src: &Source,
    span: &Spanned<T>,
    what: &str,
    v: Option<f64>,
    default: f64,
) -> Result<f64, SceneFileError> {
    match v.unwrap_or(default) {
        x if x.is_finite() && x > 0.0 => Ok(x),
        x => Err(src.error(span, what, format!("{x} must be a positive number"))),
    }
}

/// The curve of a table `what` (its label for errors), with points of
/// `dims` coordinates (2: the xy plane); `drawn` for shape = "curve",
/// whose table alone may say how to draw it.
pub(super) fn nurbs(
    src: &Source,
    span: &Spanned<CurveSpec>,
    what: &str,
    dims: usize,
    drawn: bool,
) -> Result<Nurbs, SceneFileError> {
    let s = span.get_ref();
    let err = |key: &str, message: String| src.error(span, format!("{what}.{key}"), message);
    if !drawn && (s.tube_radius.is_some() || s.tolerance.is_some() || s.control_polygon.is_some()) {
        return Err(err("tube_radius", "tube_radius, tolerance and control_polygon belong to shape = \"curve\", not to a sweep's curves: give the sweep's tolerance instead".into()));
    }
    let mut points = Vec::with_capacity(s.points.len());
    for (i, p) in s.points.iter().enumerate() {
        if p.len() != dims || !p.iter().all(|x| x.is_finite()) {
            return Err(err("points", format!("point {i} must be {dims} finite numbers")));
        }
        points.push(DVec3::new(p[0], p[1], if dims == 3 { p[2] } else { 0.0 }));
    }
    if points.len() < 2 {
        return Err(err("points", "give at least two control points".into()));
    }
    let degree = match (s.kind, s.degree) {
        (CurveKind::Bezier, Some(d)) if d + 1 != points.len() => {
            return Err(err(
                "degree",
                format!(
                    "a Bézier curve of {} points has degree {}: drop degree or fix it",
                    points.len(),
                    points.len() - 1
                ),
            ))
        }
        (CurveKind::Bezier, _) => points.len() - 1,
        (_, d) => d.unwrap_or(3.min(points.len() - 1)),
    };
    if !(1..=MAX_DEGREE).contains(&degree) {
        return Err(err("degree", CurveError::Degree(degree).to_string()));
    }
    let knots = match (s.kind, &s.knots) {
        (CurveKind::Bezier, Some(_)) => {
            return Err(err("knots", "a Bézier curve has no knots: use kind = \"bspline\" or drop knots".into()))
        }
        (_, Some(k)) => k.clone(),
        (_, None) => clamped_uniform_knots(degree, points.len()),
    };
    let weights = match (s.kind, &s.weights) {
        (CurveKind::Bspline, Some(_)) => {
            return Err(err("weights", "a B-spline has no weights: use kind = \"nurbs\" for a rational curve".into()))
        }
        (CurveKind::Nurbs, None) => {
            return Err(err(
                "weights",
                "a NURBS curve needs one weight per point: give weights, or use kind = \"bspline\"".into(),
            ))
        }
        (_, w) => w.as_deref(),
    };
    Nurbs::new(degree, knots, &points, weights).map_err(|e| err(key_of(&e), e.to_string()))
}

/// The tube mesh of shape = "curve", within the file's triangle budget.
pub(super) fn mesh(
    src: &Source,
    label: &str,
    spec: &Spanned<CurveSpec>,
    budget: &mut usize,
) -> Result<Mesh, SceneFileError> {
    let what = format!("{label}: curve");
    let c = nurbs(src, spec, &what, 3, true)?;
    let s = spec.get_ref();
    let radius = positive(src, spec, &format!("{what}.tube_radius"), s.tube_radius, f64::NAN).map_err(|_| {
        src.error(spec, format!("{what}.tube_radius"), "give the tube's radius in metres, a positive number")
    })?;
    let tolerance = positive(src, spec, &format!("{what}.tolerance"), s.tolerance, radius / 10.0)?;
    let over = |e: TessellationError| {
        src.error(
            spec,
            format!("{what}.tolerance"),
            format!("{e}: the file's objects may make at most {} triangles", super::objects::TRIANGLE_BUDGET),
        )
    };
    let mut m = curve_tube(&c, radius, tolerance, *budget).map_err(over)?;
    if s.control_polygon.unwrap_or(false) {
        m.append(&polygon_tubes(&c.control_points(), radius * 0.35, tolerance));
    }
    if m.triangle_count() > *budget {
        return Err(over(TessellationError::Budget(*budget)));
    }
    *budget -= m.triangle_count();
    Ok(Mesh::from_indexed(&m))
}

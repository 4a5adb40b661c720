//! `shape = "sweep"`: surfaces from curves (geom::sweep), each given by
//! curve tables as in shape = "curve": a surface of revolution of a
//! `profile` about the y axis, a translational sweep of a `section` along
//! a `guide`, a loft through `sections`, or the spherical product of an
//! `equator` and a `meridian`; tessellated to `tolerance` like patches.
//! The syntax is in docs/scene-files.md, "Curves, patches and sweeps".
//!
//! Oracle: tests/curves.rs (closed sweeps are closed after welding; every
//! kind's missing or misplaced curve is refused by line and key).

use super::curve::{nurbs, positive, CurveSpec};
use super::patch::finish;
use super::{SceneFileError, Source};
use crate::geom::curves::nurbs::Nurbs;
use crate::geom::patches::tensor::NurbsSurface;
use crate::geom::patches::tessellate::tessellate;
use crate::geom::sweep::{loft::loft, spherical_product, translation::translation};
use crate::scene::Mesh;
use serde::Deserialize;
use toml::Spanned;

#[derive(Debug, Deserialize, Clone, Copy, PartialEq)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
enum SweepKind {
    Revolution,
    Translation,
    Loft,
    SphericalProduct,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SweepSpec {
    kind: SweepKind,
    /// revolution: [distance from the axis, height] points.
    profile: Option<Spanned<CurveSpec>>,
    /// translation: [x, y, z] points.
    guide: Option<Spanned<CurveSpec>>,
    section: Option<Spanned<CurveSpec>>,
    /// loft: [x, y, z] points, at least two curves.
    sections: Option<Vec<Spanned<CurveSpec>>>,
    /// spherical-product: [x, y] points.
    equator: Option<Spanned<CurveSpec>>,
    meridian: Option<Spanned<CurveSpec>>,
    tolerance: Option<f64>,
}

/// The tessellated sweep, within the file's triangle budget.
pub(super) fn mesh(
    src: &Source,
    label: &str,
    spec: &Spanned<SweepSpec>,
    budget: &mut usize,
) -> Result<Mesh, SceneFileError> {
    let what = format!("{label}: sweep");
    let err = |key: &str, message: String| src.error(spec, format!("{what}.{key}"), message);
    let s = spec.get_ref();
    let tolerance = positive(src, spec, &format!("{what}.tolerance"), s.tolerance, 1e-3)?;
    let given = [
        ("profile", s.profile.is_some()),
        ("guide", s.guide.is_some()),
        ("section", s.section.is_some()),
        ("sections", s.sections.is_some()),
        ("equator", s.equator.is_some()),
        ("meridian", s.meridian.is_some()),
    ];
    let (needs, name): (&[&str], &str) = match s.kind {
        SweepKind::Revolution => (&["profile"], "revolution"),
        SweepKind::Translation => (&["guide", "section"], "translation"),
        SweepKind::Loft => (&["sections"], "loft"),
        SweepKind::SphericalProduct => (&["equator", "meridian"], "spherical-product"),
    };
    for (key, is) in given {
        match (needs.contains(&key), is) {
            (true, false) => return Err(err(key, format!("kind = \"{name}\" needs {}", needs.join(" and ")))),
            (false, true) => {
                return Err(err(key, format!("kind = \"{name}\" takes {}, not {key}", needs.join(" and "))))
            }
            _ => {}
        }
    }
    let curve = |key: &str, c: &Option<Spanned<CurveSpec>>, dims| {
        nurbs(src, c.as_ref().expect("checked above"), &format!("{what}.{key}"), dims, false)
    };
    let surface: NurbsSurface = match s.kind {
        SweepKind::Revolution => {
            let profile = curve("profile", &s.profile, 2)?;
            if profile.control_points().iter().any(|p| p.x < 0.0) {
                return Err(err(
                    "profile",
                    "points are [distance from the axis, height]: the distance must not be negative".into(),
                ));
            }
            spherical_product::revolution(&profile)
        }
        SweepKind::Translation => translation(&curve("guide", &s.guide, 3)?, &curve("section", &s.section, 3)?),
        SweepKind::Loft => {
            let specs = s.sections.as_ref().expect("checked above");
            if specs.len() < 2 {
                return Err(err("sections", "a loft needs at least two section curves".into()));
            }
            let sections = specs
                .iter()
                .enumerate()
                .map(|(i, c)| nurbs(src, c, &format!("{what}.sections[{i}]"), 3, false))
                .collect::<Result<Vec<Nurbs>, _>>()?;
            loft(&sections)
        }
        SweepKind::SphericalProduct => {
            spherical_product::spherical_product(&curve("equator", &s.equator, 2)?, &curve("meridian", &s.meridian, 2)?)
        }
    };
    let m = tessellate(&surface, tolerance, *budget).map_err(|e| {
        err(
            "tolerance",
            format!("{e}: the file's objects may make at most {} triangles", super::objects::TRIANGLE_BUDGET),
        )
    })?;
    finish(&err, m, budget)
}

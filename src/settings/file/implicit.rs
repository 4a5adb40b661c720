//! A scene file's implicit surfaces (`shape = "implicit"` with one
//! `implicit = { field, iso, bounds, grid, method }` table; the syntax is
//! in docs/scene-files.md): the field (metaballs, signed-distance
//! primitives, a named algebraic surface, or a raw volume file) sampled
//! on the grid over the bounds and polygonised by marching cubes or
//! tetrahedra on the CPU (geom/implicit) when the file loads, so every
//! render path (raster, `--path software`, the CPU reference) draws the
//! same mesh; the GPU twin (render/implicit.rs) gives the identical mesh
//! and is checked against it in tests/implicit.rs.
//!
//! Oracle: the malformed files of tests/scene_files.rs's corpus
//! (tests/corpus/implicit_*.toml), each refused by line and key, and
//! assets/implicit.toml loading.

use super::objects::ObjectSpec;
use super::{SceneFileError, Source};
use crate::geom::implicit::field::{Algebraic, Ball, Combine, Field, Format, Primitive, Sdf, Volume};
use crate::geom::implicit::{polygonise, Grid, Method};
use crate::scene::Mesh;
use glam::DVec3;
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

/// The most cells one implicit object may sample (128³), and per axis.
pub const MAX_CELLS: usize = 1 << 21;
pub const MAX_CELLS_PER_AXIS: usize = 256;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ImplicitSpec {
    field: FieldSpec,
    #[serde(default)]
    iso: f64,
    bounds: [[f64; 3]; 2],
    #[serde(default = "default_grid")]
    grid: [usize; 3],
    #[serde(default)]
    method: MethodSpec,
}

fn default_grid() -> [usize; 3] {
    [32; 3]
}

#[derive(Debug, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
enum MethodSpec {
    #[default]
    Cubes,
    Tetrahedra,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
enum FieldSpec {
    Metaballs {
        balls: Vec<BallSpec>,
    },
    Sdf {
        shapes: Vec<PrimitiveSpec>,
        #[serde(default)]
        combine: CombineSpec,
        /// The smooth union's blend width.
        blend: Option<f64>,
        #[serde(default)]
        subtract: Vec<PrimitiveSpec>,
    },
    Algebraic {
        name: String,
        major_radius: Option<f64>,
        minor_radius: Option<f64>,
        a: Option<f64>,
        b: Option<f64>,
    },
    Volume {
        path: String,
        dims: [usize; 3],
        format: String,
    },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BallSpec {
    centre: [f64; 3],
    radius: f64,
    #[serde(default = "one")]
    strength: f64,
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
enum CombineSpec {
    #[default]
    Union,
    Intersection,
    SmoothUnion,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "primitive", rename_all = "lowercase", deny_unknown_fields)]
enum PrimitiveSpec {
    Sphere { centre: [f64; 3], radius: f64 },
    Box { centre: [f64; 3], size: [f64; 3] },
    Torus { centre: [f64; 3], major_radius: f64, minor_radius: f64 },
}

/// The mesh of object `label`'s implicit surface, its triangles taken from
/// `budget`.
pub(super) fn mesh(
    src: &Source,
    o: &Spanned<ObjectSpec>,
    label: &str,
    spec: Option<&ImplicitSpec>,
    budget: &mut usize,
) -> Result<(Mesh, Grid, Method), SceneFileError> {
    let err = |key: &str, message: String| src.error(o, format!("{label}: implicit.{key}"), message);
    let Some(s) = spec else {
        return Err(src.error(
            o,
            label.to_string(),
            "shape \"implicit\" needs an `implicit = { field, bounds, ... }` table",
        ));
    };
    let [lo, hi] = s.bounds.map(DVec3::from_array);
    if !(lo.is_finite() && hi.is_finite() && lo.cmplt(hi).all()) {
        return Err(err("bounds", format!("[{lo}, {hi}] must be finite with min < max on every axis")));
    }
    let cells: usize = s.grid.iter().product();
    if s.grid.iter().any(|&n| !(1..=MAX_CELLS_PER_AXIS).contains(&n)) || cells > MAX_CELLS {
        return Err(err(
            "grid",
            format!(
                "{:?} is out of range: 1 to {MAX_CELLS_PER_AXIS} cells per axis and at most {MAX_CELLS} in all",
                s.grid
            ),
        ));
    }
    if !s.iso.is_finite() {
        return Err(err("iso", "must be a finite number".into()));
    }
    let base = Path::new(src.path).parent().unwrap_or(Path::new(""));
    let field = field(&s.field, base, (lo, hi)).map_err(|(key, m)| err(&format!("field.{key}"), m))?;
    let grid = Grid::sample(&field, s.iso, lo, hi, s.grid);
    if !grid.crosses() {
        let (a, b) = grid.range;
        return Err(err(
            "iso",
            format!("the field ranges over [{a}, {b}] on the grid and never crosses iso = {}: nothing to draw; change iso or bounds", s.iso),
        ));
    }
    let method = match s.method {
        MethodSpec::Cubes => Method::Cubes,
        MethodSpec::Tetrahedra => Method::Tetrahedra,
    };
    let surface = polygonise(&grid, method);
    if surface.triangle_count() > *budget {
        return Err(err(
            "grid",
            format!(
                "the surface has {} triangles, past the file's remaining budget of {} (of {}): use a coarser grid",
                surface.triangle_count(),
                *budget,
                super::objects::TRIANGLE_BUDGET
            ),
        ));
    }
    *budget -= surface.triangle_count();
    Ok((Mesh::from(&surface), grid, method))
}

type FieldError = (&'static str, String);

/// The field `spec` describes; a volume spans `bounds`.
fn field(spec: &FieldSpec, base: &Path, (min, max): (DVec3, DVec3)) -> Result<Field, FieldError> {
    let finite = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
    Ok(match spec {
        FieldSpec::Metaballs { balls } => {
            if balls.is_empty() {
                return Err(("balls", "give at least one ball: { centre = [x, y, z], radius = r }".into()));
            }
            let ok =
                |b: &BallSpec| finite(&b.centre) && b.radius.is_finite() && b.radius > 0.0 && b.strength.is_finite();
            if let Some(i) = balls.iter().position(|b| !ok(b)) {
                return Err(("balls", format!("ball {}: centre and strength must be finite, radius positive", i + 1)));
            }
            Field::Metaballs(
                balls
                    .iter()
                    .map(|b| Ball { centre: DVec3::from_array(b.centre), radius: b.radius, strength: b.strength })
                    .collect(),
            )
        }
        FieldSpec::Sdf { shapes, combine, blend, subtract } => {
            if shapes.is_empty() {
                return Err(("shapes", "give at least one primitive (sphere, box or torus)".into()));
            }
            let combine = match (combine, blend) {
                (CombineSpec::Union, None) => Combine::Union,
                (CombineSpec::Intersection, None) => Combine::Intersection,
                (CombineSpec::SmoothUnion, Some(k)) if k.is_finite() && *k > 0.0 => Combine::SmoothUnion { k: *k },
                (CombineSpec::SmoothUnion, _) => {
                    return Err(("blend", "smooth-union needs a positive blend width".into()))
                }
                (_, Some(_)) => return Err(("blend", "only combine = \"smooth-union\" takes a blend".into())),
            };
            let list = |key, l: &[PrimitiveSpec]| {
                l.iter()
                    .enumerate()
                    .map(|(i, p)| primitive(p).map_err(|m| (key, format!("{} {}: {m}", key, i + 1))))
                    .collect::<Result<Vec<_>, _>>()
            };
            Field::Sdf(Sdf { shapes: list("shapes", shapes)?, combine, subtract: list("subtract", subtract)? })
        }
        FieldSpec::Algebraic { name, major_radius, minor_radius, a, b } => match name.as_str() {
            "torus" => {
                let (major, minor) = (major_radius.unwrap_or(0.5), minor_radius.unwrap_or(0.2));
                if !(major.is_finite() && minor > 0.0 && minor < major) {
                    return Err(("minor_radius", "the torus needs 0 < minor_radius < major_radius".into()));
                }
                Field::Algebraic(Algebraic::Torus { major, minor })
            }
            "goursat" => {
                let (a, b) = (a.unwrap_or(-5.0), b.unwrap_or(11.8));
                if !(a.is_finite() && b.is_finite()) {
                    return Err(("a", "a and b must be finite".into()));
                }
                Field::Algebraic(Algebraic::Goursat { a, b })
            }
            other => return Err(("name", format!("`{other}` is not one of: torus, goursat"))),
        },
        FieldSpec::Volume { path, dims, format } => {
            let format = match format.as_str() {
                "u8" => Format::U8,
                "u16" => Format::U16,
                "f32" => Format::F32,
                other => return Err(("format", format!("`{other}` is not one of: u8, u16, f32"))),
            };
            let full = base.join(path);
            let bytes = std::fs::read(&full)
                .map_err(|e| ("path", format!("cannot read the volume {}: {e}", full.display())))?;
            let volume =
                Volume::from_bytes(&bytes, *dims, format).map_err(|e| ("dims", format!("{}: {e}", full.display())))?;
            Field::Volume { volume, min, max }
        }
    })
}

fn primitive(p: &PrimitiveSpec) -> Result<Primitive, &'static str> {
    let v = DVec3::from_array;
    let ok = |c: &[f64; 3], xs: &[f64]| c.iter().all(|x| x.is_finite()) && xs.iter().all(|&x| x.is_finite() && x > 0.0);
    match p {
        PrimitiveSpec::Sphere { centre, radius } if ok(centre, &[*radius]) => {
            Ok(Primitive::Sphere { centre: v(*centre), radius: *radius })
        }
        PrimitiveSpec::Box { centre, size } if ok(centre, size) => {
            Ok(Primitive::Box { centre: v(*centre), half: v(*size) / 2.0 })
        }
        PrimitiveSpec::Torus { centre, major_radius, minor_radius }
            if ok(centre, &[*major_radius, *minor_radius]) && minor_radius < major_radius =>
        {
            Ok(Primitive::Torus { centre: v(*centre), major: *major_radius, minor: *minor_radius })
        }
        _ => Err("needs a finite centre and positive sizes (a torus's minor_radius below its major_radius)"),
    }
}

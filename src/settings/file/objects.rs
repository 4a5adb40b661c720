//! A scene file's built-in objects (`[[object]]`: boxes, spheres, cylinders,
//! cones, tori, the teapot) with transforms and materials, and its lights
//! (`[[light]]`).

use super::implicit::{self, ImplicitSpec};
use super::{finite, lighting, transform_of, LightingSpec, SceneFileError, Source};
use crate::scene::{primitives, teapot, ImplicitSurface, Light, LightKind, Material, Mesh, Object};
use glam::Vec3;
use serde::Deserialize;
use std::sync::Arc;
use toml::Spanned;

#[derive(Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum Shape {
    Box,
    Sphere,
    Cylinder,
    Cone,
    Torus,
    Teapot,
    Implicit,
    Curve,
    Patch,
    Sweep,
    Csg,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ObjectSpec {
    name: Option<String>,
    shape: Shape,
    /// Box: full extents.
    size: Option<[f32; 3]>,
    radius: Option<f32>,
    height: Option<f32>,
    major_radius: Option<f32>,
    minor_radius: Option<f32>,
    segments: Option<u32>,
    /// Teapot: quads per patch side.
    density: Option<u32>,
    /// Implicit: the field and its sampling (`implicit.rs`).
    implicit: Option<ImplicitSpec>,
    /// Curve, patch, sweep: their tables (curve.rs, patch.rs, sweep.rs).
    curve: Option<Spanned<super::curve::CurveSpec>>,
    patch: Option<Spanned<super::patch::PatchSpec>>,
    sweep: Option<Spanned<super::sweep::SweepSpec>>,
    /// Csg: the tree of operations (csg.rs).
    csg: Option<Spanned<super::csg::CsgSpec>>,
    #[serde(default)]
    translate: [f32; 3],
    #[serde(default)]
    rotate_deg: [f32; 3],
    #[serde(default = "unit_scale")]
    scale: [f32; 3],
    #[serde(default = "default_albedo")]
    albedo: [f32; 3],
    #[serde(default)]
    emission: [f32; 3],
    #[serde(default)]
    metallic: f32,
    #[serde(default = "one")]
    roughness: f32,
    lighting: Option<LightingSpec>,
    #[serde(default = "yes")]
    casts_shadows: bool,
    subdivide: Option<Spanned<super::subdivide::SubdivideSpec>>,
    deform: Option<Spanned<super::deform::DeformSpec>>,
    /// Teapot: a bump map (`bump.rs`).
    bump: Option<Spanned<super::bump::BumpSpec>>,
    /// The ray tracer's mirror or glass (`optics.rs`).
    mirror: Option<Spanned<super::optics::MirrorSpec>>,
    glass: Option<Spanned<super::optics::GlassSpec>>,
}

fn one() -> f32 {
    1.0
}

fn yes() -> bool {
    true
}

pub(super) fn unit_scale() -> [f32; 3] {
    [1.0; 3]
}
fn default_albedo() -> [f32; 3] {
    [0.8; 3]
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum LightKindSpec {
    Point,
    Spot,
    Directional,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LightSpec {
    kind: LightKindSpec,
    position: Option<[f32; 3]>,
    direction: Option<[f32; 3]>,
    intensity: Option<[f32; 3]>,
    /// The intensity as CIE XYZ instead (converted to linear sRGB; a
    /// colour outside its gamut keeps a negative channel).
    intensity_xyz: Option<[f32; 3]>,
    inner_deg: Option<f32>,
    outer_deg: Option<f32>,
    #[serde(default = "yes")]
    casts_shadows: bool,
    /// [a, b, c]: intensity / (a d² + b d + c); [1, 0, 0] by default.
    attenuation: Option<[f32; 3]>,
    /// Whether it glows when glow is on (its billboard, settings/glow.rs).
    #[serde(default)]
    glow: bool,
}

fn positive(
    src: &Source,
    o: &Spanned<ObjectSpec>,
    what: &str,
    v: Option<f32>,
    default: f32,
) -> Result<f32, SceneFileError> {
    let v = v.unwrap_or(default);
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(src.error(o, what.to_string(), format!("{v} must be a positive number")))
    }
}

/// The most triangles one scene file may make, over all its objects.
pub const TRIANGLE_BUDGET: usize = 4_000_000;

/// How many triangles an object's shape will make.
fn triangle_estimate(s: &ObjectSpec, segments: u32) -> usize {
    let n = segments as usize;
    match s.shape {
        Shape::Box => 12,
        Shape::Sphere => n * (n / 2).max(2) * 2,
        Shape::Cylinder => 4 * n,
        Shape::Cone => 2 * n,
        Shape::Torus => 2 * n * n,
        Shape::Teapot => 64 * (s.density.unwrap_or(8) as usize).pow(2),
        // Counted once built, against what is left (`implicit::mesh` and the
        // curve, patch and sweep modules).
        Shape::Implicit | Shape::Curve | Shape::Patch | Shape::Sweep => 0,
        // Not tessellated: `solid` takes it.
        Shape::Csg => 0,
    }
}

/// The shape's one nested table, required.
fn table<'a, T>(
    src: &Source,
    o: &Spanned<ObjectSpec>,
    label: &str,
    key: &str,
    t: &'a Option<Spanned<T>>,
) -> Result<&'a Spanned<T>, SceneFileError> {
    t.as_ref().ok_or_else(|| {
        src.error(o, format!("{label}: {key}"), format!("shape = \"{key}\" needs its table: {key} = {{ ... }}"))
    })
}

/// Meshes made so far, by shape and parameters: objects with the same shape
/// and parameters share one mesh (uploaded once, drawn instanced).
pub(super) type MeshCache = Vec<(String, Arc<Mesh>)>;

pub(super) fn object(
    src: &Source,
    index: usize,
    o: &Spanned<ObjectSpec>,
    budget: &mut usize,
    (cache, implicit): (&mut MeshCache, &mut Vec<ImplicitSurface>),
) -> Result<(Object, Option<Object>), SceneFileError> {
    let s = o.get_ref();
    let name = s.name.clone().unwrap_or_else(|| format!("object {}", index + 1));
    let label = format!("object `{name}`");
    let pos = |what: &str, v, d| positive(src, o, &format!("{label}: {what}"), v, d);
    // A family's table describes only its own shape: given with another,
    // it would be ignored without a word.
    let tables = [
        ("implicit", s.implicit.is_some(), Shape::Implicit),
        ("curve", s.curve.is_some(), Shape::Curve),
        ("patch", s.patch.is_some(), Shape::Patch),
        ("sweep", s.sweep.is_some(), Shape::Sweep),
        ("csg", s.csg.is_some(), Shape::Csg),
    ];
    if let Some((key, ..)) = tables.iter().find(|(_, given, shape)| *given && *shape != s.shape) {
        return Err(src.error(
            o,
            format!("{label}: {key}"),
            format!("describes a shape = \"{key}\" object, and this one's shape is {:?}: remove the table or set shape = \"{key}\"", s.shape).to_lowercase(),
        ));
    }
    let segments = s.segments.unwrap_or(32);
    if !(3..=1024).contains(&segments) {
        return Err(src.error(o, format!("{label}: segments"), format!("{segments} is out of range 3..=1024")));
    }
    let triangles = triangle_estimate(s, segments);
    if triangles > *budget {
        return Err(src.error(
            o,
            label,
            format!("the file's objects would make more than {TRIANGLE_BUDGET} triangles: lower segments or density, or use fewer objects"),
        ));
    }
    *budget -= triangles;
    let key = format!(
        "{:?} {:?} {:?} {:?} {:?} {:?} {segments} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
        s.shape,
        s.size,
        s.radius,
        s.height,
        s.major_radius,
        s.minor_radius,
        s.density,
        s.implicit,
        s.curve,
        s.patch,
        s.sweep,
        s.subdivide,
        s.deform
    );
    // An implicit surface's samples, for the renderer to polygonise again in compute.
    let mut level_set = None;
    let made = match s.shape {
        Shape::Box => {
            let size = s.size.unwrap_or([1.0; 3]);
            if !finite(&size) || size.iter().any(|&x| x <= 0.0) {
                return Err(src.error(o, format!("{label}: size"), "must be three positive numbers"));
            }
            primitives::cuboid(Vec3::from_array(size) / 2.0)
        }
        Shape::Sphere => primitives::sphere(pos("radius", s.radius, 0.5)?, segments),
        Shape::Cylinder => primitives::cylinder(pos("radius", s.radius, 0.5)?, pos("height", s.height, 1.0)?, segments),
        Shape::Cone => primitives::cone(pos("radius", s.radius, 0.5)?, pos("height", s.height, 1.0)?, segments),
        Shape::Torus => {
            let (major, minor) =
                (pos("major_radius", s.major_radius, 0.5)?, pos("minor_radius", s.minor_radius, 0.15)?);
            if minor >= major {
                return Err(src.error(o, format!("{label}: minor_radius"), "must be less than major_radius"));
            }
            primitives::torus(major, minor, segments)
        }
        Shape::Teapot => {
            let density = s.density.unwrap_or(8);
            if !(1..=64).contains(&density) {
                return Err(src.error(o, format!("{label}: density"), format!("{density} is out of range 1..=64")));
            }
            teapot::teapot(density, 1.0)
        }
        Shape::Implicit => {
            let (mesh, grid, method) = implicit::mesh(src, o, &label, s.implicit.as_ref(), budget)?;
            level_set = Some((grid, method));
            mesh
        }
        Shape::Curve => super::curve::mesh(src, &label, table(src, o, &label, "curve", &s.curve)?, budget)?,
        Shape::Patch => super::patch::mesh(src, &label, table(src, o, &label, "patch", &s.patch)?, budget)?,
        Shape::Sweep => super::sweep::mesh(src, &label, table(src, o, &label, "sweep", &s.sweep)?, budget)?,
        Shape::Csg => return Err(src.error(o, label, "a CSG solid has no mesh: it is ray traced (`solid`)")),
    };
    let reshape = super::reshape::Reshape { subdivide: s.subdivide.as_ref(), deform: s.deform.as_ref() };
    if s.subdivide.is_some() || s.deform.is_some() {
        // The mesh drawn is no longer the level set's: nothing to polygonise again.
        level_set = None;
    }
    let (made, lattice) = reshape.apply(src, &label, made, budget)?;
    let all = [s.translate, s.rotate_deg, s.scale, s.albedo, s.emission];
    if !all.iter().all(|v| finite(v)) {
        return Err(src.error(o, label, "translate, rotate_deg, scale, albedo and emission must be finite"));
    }
    if s.scale.contains(&0.0) {
        return Err(src.error(o, format!("{label}: scale"), "no component may be zero"));
    }
    let transform = transform_of(s.translate, s.rotate_deg, s.scale);
    let normal_matrix = glam::Mat3::from_mat4(transform).inverse().transpose();
    let finite_mesh =
        normal_matrix.is_finite() && made.positions.iter().all(|p| transform.transform_point3(*p).is_finite());
    if !finite_mesh {
        return Err(src.error(
            o,
            label,
            "its size and transform make non-finite geometry: use a moderate scale and translate",
        ));
    }
    let material = material(src, o, &label)?;
    let lattice = lattice.map(|m| super::reshape::lattice_object(&name, Arc::new(m), transform));
    if transform.determinant() < 0.0 {
        // A mirror flips the winding: bake it into a mesh of its own.
        let object =
            Object { casts_shadows: s.casts_shadows, ..Object::new(&name, made.transformed(transform), material) };
        return Ok((object, lattice));
    }
    let mesh = match cache.iter().find(|(k, _)| *k == key) {
        Some((_, m)) => m.clone(),
        None => {
            let m = Arc::new(made);
            cache.push((key, m.clone()));
            if let Some((grid, method)) = level_set {
                implicit.push(ImplicitSurface { mesh: m.clone(), grid: Arc::new(grid), method });
            }
            m
        }
    };
    // A sphere stays one for the ray tracer unless reshaped.
    let reshaped = s.subdivide.is_some() || s.deform.is_some();
    let sphere = (s.shape == Shape::Sphere && !reshaped).then(|| s.radius.unwrap_or(0.5));
    // So does the teapot's Bézier surface (its nets in the mesh's y-up frame).
    let patches = (s.shape == Shape::Teapot && !reshaped).then(|| Arc::new(teapot::mesh_patches()));
    Ok((Object { name, mesh, transform, material, casts_shadows: s.casts_shadows, sphere, patches }, lattice))
}

/// The object's material from its albedo, emission, metallic, roughness
/// and lighting.
fn material(src: &Source, o: &Spanned<ObjectSpec>, label: &str) -> Result<Material, SceneFileError> {
    let s = o.get_ref();
    if s.albedo.iter().any(|&x| !(0.0..=1.0).contains(&x)) || s.emission.iter().any(|&x| x < 0.0) {
        return Err(src.error(o, label, "albedo must lie in [0, 1] and emission must not be negative"));
    }
    if !(0.0..=1.0).contains(&s.metallic) || !(0.0..=1.0).contains(&s.roughness) {
        return Err(src.error(o, label, "metallic and roughness must lie in [0, 1]"));
    }
    let lighting = lighting(src, o, label, s.lighting.as_ref(), Default::default())?;
    let optics = super::optics::optics(src, label, s.mirror.as_ref(), s.glass.as_ref())?;
    Ok(Material {
        metallic: s.metallic,
        roughness: s.roughness,
        lighting,
        optics,
        ..Material::lambert(Vec3::from_array(s.albedo), Vec3::from_array(s.emission))
    })
}

/// A `shape = "csg"` object as a CSG solid (csg.rs), or None for any other
/// shape. The keys of tessellated shapes are refused on it.
pub(super) fn solid(
    src: &Source,
    index: usize,
    o: &Spanned<ObjectSpec>,
) -> Result<Option<crate::scene::csg::CsgObject>, SceneFileError> {
    let s = o.get_ref();
    if s.shape != Shape::Csg {
        return Ok(None);
    }
    let name = s.name.clone().unwrap_or_else(|| format!("object {}", index + 1));
    let label = format!("object `{name}`");
    let meshy = [
        ("size", s.size.is_some()),
        ("radius", s.radius.is_some() || s.major_radius.is_some() || s.minor_radius.is_some()),
        ("height", s.height.is_some()),
        ("segments", s.segments.is_some() || s.density.is_some()),
        ("subdivide", s.subdivide.is_some() || s.deform.is_some()),
        ("bump", s.bump.is_some()),
        ("implicit", s.implicit.is_some()),
        ("curve", s.curve.is_some()),
        ("patch", s.patch.is_some()),
        ("sweep", s.sweep.is_some()),
    ];
    if let Some((key, _)) = meshy.iter().find(|(_, given)| *given) {
        return Err(src.error(
            o,
            format!("{label}: {key}"),
            "a CSG solid's sizes belong to its primitives in the csg table, and it has no mesh to subdivide, deform or bump: move or remove the key",
        ));
    }
    let all = [s.translate, s.rotate_deg, s.scale, s.albedo, s.emission];
    if !all.iter().all(|v| finite(v)) || s.scale.contains(&0.0) {
        return Err(src.error(
            o,
            label,
            "translate, rotate_deg, scale, albedo and emission must be finite, no scale component zero",
        ));
    }
    let spec = table(src, o, &label, "csg", &s.csg)?;
    let transform = transform_of(s.translate, s.rotate_deg, s.scale);
    let source = format!("{}:{}", src.path, src.line(o.span().start));
    super::csg::solid(src, (&name, &label, source), spec, transform, material(src, o, &label)?).map(Some)
}

/// The bump map of `o` (made as `object`) into its material, its texture
/// appended to `textures`; `base`: the scene file's folder.
pub(super) fn bump(
    src: &Source,
    base: &std::path::Path,
    o: &Spanned<ObjectSpec>,
    object: &mut Object,
    textures: &mut Vec<crate::scene::Texture>,
) -> Result<(), SceneFileError> {
    let Some(b) = &o.get_ref().bump else { return Ok(()) };
    let label = format!("object `{}`", object.name);
    let s = o.get_ref();
    if s.shape != Shape::Teapot || s.subdivide.is_some() || s.deform.is_some() {
        return Err(src.error(
            b,
            format!("{label}: bump"),
            "bump maps need a parametric surface's (u, v): only an unreshaped shape = \"teapot\" has them",
        ));
    }
    let (bump, map) = super::bump::bump(src, base, &label, b, textures)?;
    object.material.bump = Some(bump);
    object.material.uv_maps[crate::scene::Slot::Normal as usize] = map;
    Ok(())
}

pub(super) fn light(src: &Source, index: usize, l: &Spanned<LightSpec>) -> Result<Light, SceneFileError> {
    let s = l.get_ref();
    let label = format!("light {}", index + 1);
    let intensity = match (s.intensity, s.intensity_xyz) {
        (Some(rgb), None) if finite(&rgb) && rgb.iter().all(|&x| x >= 0.0) => Vec3::from_array(rgb),
        (None, Some(xyz)) if finite(&xyz) && xyz.iter().all(|&x| x >= 0.0) => {
            crate::scene::color::xyz_to_linear_srgb(Vec3::from_array(xyz))
        }
        (Some(_), None) | (None, Some(_)) => {
            return Err(src.error(l, format!("{label}: intensity"), "must be three finite, non-negative numbers"))
        }
        _ => {
            return Err(src.error(
                l,
                format!("{label}: intensity"),
                "give exactly one of intensity (linear sRGB) and intensity_xyz",
            ))
        }
    };
    let position = |need: bool| match s.position {
        Some(p) if finite(&p) => Ok(Vec3::from_array(p)),
        Some(_) => Err(src.error(l, format!("{label}: position"), "must be finite")),
        None if need => Err(src.error(l, format!("{label}: position"), "is required for point and spot lights")),
        None => Ok(Vec3::ZERO),
    };
    let direction = || match s.direction {
        Some(d) if finite(&d) && Vec3::from_array(d).length() > 1e-9 => Ok(Vec3::from_array(d).normalize()),
        _ => Err(src.error(
            l,
            format!("{label}: direction"),
            "spot and directional lights need a finite, non-zero direction",
        )),
    };
    let kind = match s.kind {
        LightKindSpec::Point => LightKind::Point { lobe_axis: None },
        LightKindSpec::Spot => {
            let inner = s.inner_deg.unwrap_or(25.0);
            let outer = s.outer_deg.unwrap_or(30.0);
            if !(0.0 <= inner && inner < outer && outer < 90.0) {
                return Err(src.error(
                    l,
                    format!("{label}: inner_deg, outer_deg"),
                    "need 0 <= inner_deg < outer_deg < 90",
                ));
            }
            LightKind::Spot { direction: direction()?, inner: inner.to_radians(), outer: outer.to_radians() }
        }
        LightKindSpec::Directional => LightKind::Directional { direction: direction()? },
    };
    let position = position(!matches!(s.kind, LightKindSpec::Directional))?;
    let attenuation = match s.attenuation {
        None => crate::scene::INVERSE_SQUARE,
        Some(a @ [qa, qb, qc]) if finite(&a) && qa >= 0.0 && qb >= 0.0 && qc >= 0.0 && qa + qb + qc > 0.0 => {
            Vec3::from_array(a)
        }
        Some(_) => {
            return Err(src.error(
                l,
                format!("{label}: attenuation"),
                "[a, b, c] must be finite and non-negative, not all zero (intensity / (a d² + b d + c))",
            ))
        }
    };
    Ok(Light { position, intensity, kind, casts_shadows: s.casts_shadows, attenuation, glow: s.glow })
}

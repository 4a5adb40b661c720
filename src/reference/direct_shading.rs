//! Direct shading of a ray's hit in f64 (lecture sections 40–46: the
//! lights' irradiance with the raster paths' falloffs, the material's
//! slots read through `texture.rs`, normal maps, and `brdf.rs`'s models),
//! for `raycast.rs`'s images and the other references that shade a hit.
//!
//! Oracle of the forward pass's shading (tests/render.rs, materials and
//! textures against the GPU), with `raycast.rs`.

use super::environment_integral::EnvironmentIntegral;
use super::lightmap::Lightmap;
use super::raycast::{shading_normal, Hit};
use crate::scene::{AlphaMode, Light, LightKind, Scene, Slot};
use crate::settings::Shading;
use glam::{DVec3, DVec4, Vec4};
use std::f64::consts::PI;

fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Irradiance at `p` with normal `n` from one light (no visibility term).
pub fn irradiance(light: &Light, p: DVec3, n: DVec3) -> DVec3 {
    let intensity = light.intensity.as_dvec3();
    if let LightKind::Directional { direction } = light.kind {
        return intensity * n.dot(-direction.as_dvec3().normalize()).max(0.0);
    }
    let d = light.position.as_dvec3() - p;
    let r2 = d.length_squared();
    let dir = d / r2.sqrt();
    let cos_surface = n.dot(dir).max(0.0);
    let lobe = match light.kind {
        LightKind::Point { lobe_axis: None } => 1.0,
        LightKind::Point { lobe_axis: Some(a) } => (-dir).dot(a.as_dvec3().normalize()).max(0.0),
        LightKind::Spot { direction, inner, outer } => {
            let along = (-dir).dot(direction.as_dvec3().normalize());
            smoothstep((outer as f64).cos(), (inner as f64).cos(), along)
        }
        LightKind::Directional { .. } => unreachable!("handled above"),
    };
    let a = light.attenuation.as_dvec3();
    intensity * lobe * cos_surface / (a.x * r2 + a.y * r2.sqrt() + a.z)
}

/// Slot `s` of the hit's material (white where it has no texture).
fn slot(scene: &Scene, hit: &Hit, texture: Option<usize>, s: Slot, srgb: bool) -> DVec4 {
    let m = &scene.objects[hit.object].material;
    texture.map_or(DVec4::ONE, |t| super::texture::sample(&scene.textures[t], hit.uv(&m.uv_map(s)), srgb))
}

/// Base colour × texture × vertex colour at a hit, linear RGBA.
pub fn base_color(scene: &Scene, hit: &Hit) -> DVec4 {
    let m = &scene.objects[hit.object].material;
    m.base_color().as_dvec4() * slot(scene, hit, m.base_color_texture, Slot::BaseColor, true) * hit.color()
}

/// Whether the rasteriser keeps this hit: masked materials drop alpha
/// below their cutoff, and the clip planes cut what lies on their
/// negative side.
pub fn kept(scene: &Scene, clip_planes: &[Vec4], hit: &Hit) -> bool {
    let masked_in = match scene.objects[hit.object].material.alpha_mode {
        AlphaMode::Mask { cutoff } => base_color(scene, hit).w >= cutoff as f64,
        _ => true,
    };
    masked_in && crate::scene::unclipped(clip_planes, hit.lerp(hit.triangle.v))
}

/// The normal-mapped shading normal (as shaders/common/varyings.glsl).
pub fn mapped_normal(scene: &Scene, hit: &Hit) -> DVec3 {
    let m = &scene.objects[hit.object].material;
    let n = shading_normal(hit.triangle.n, hit.u, hit.v);
    let tangent = hit.lerp(hit.triangle.tangent);
    let mut mapped = n;
    if let Some((texture, scale)) = m.normal_texture {
        let t = tangent.truncate();
        if t.length_squared() > 0.0 {
            let t = (t - n * n.dot(t)).normalize();
            let b = n.cross(t) * tangent.w;
            let uv = hit.uv(&m.uv_map(Slot::Normal));
            let s = super::texture::sample(&scene.textures[texture], uv, false).truncate() * 2.0 - 1.0;
            mapped = (t * s.x * scale as f64 + b * s.y * scale as f64 + n * s.z).normalize();
        }
    }
    if hit.front {
        mapped
    } else {
        -mapped
    }
}

/// Outgoing radiance at a hit: L = Le + ambient + the sum over the lights
/// that reach the point (`reaches`) of ρ(l, v) E, with ρ the material's
/// lighting model (`reference/brdf.rs`), v back along the ray, and the
/// ambient term c_d La ao (hemispherical: from the sky and the ground),
/// c_d = base colour × (1 − metallic); and its alpha. E is taken per pixel
/// at the interpolated (normal-mapped) normal, or at the face's own normal
/// (flat shading), or at the vertices and interpolated (Gouraud, which only
/// Lambertian materials take); the last two use no normal maps. With a
/// baked lightmap, c_d/π times its filtered irradiance takes the ambient
/// term's place (`lightmap.rs`). With an environment, its reflected
/// radiance is added (`ibl.rs`: the exact integral, unshadowed, as the
/// distant light the GPU's IBL is), the ambient occlusion darkening only
/// its diffuse part.
pub fn shade(
    (scene, shading): (&Scene, Shading),
    hit: &Hit,
    reaches: &dyn Fn(&Light, DVec3) -> bool,
    (baked, environment): (Option<&Lightmap>, Option<&EnvironmentIntegral>),
) -> (DVec3, f64) {
    let m = &scene.objects[hit.object].material;
    let base = base_color(scene, hit);
    let metal_rough = slot(scene, hit, m.metallic_roughness_texture, Slot::MetallicRoughness, false);
    let ao = m.occlusion_texture.map_or(1.0, |(t, strength)| {
        1.0 + strength as f64 * (slot(scene, hit, Some(t), Slot::Occlusion, false).x - 1.0)
    });
    let emission = m.emission.as_dvec3() * slot(scene, hit, m.emissive_texture, Slot::Emissive, true).truncate();
    let point = hit.lerp(hit.triangle.v);
    let tri = &hit.triangle;
    let n = match shading {
        // The face's own normal, on the side the ray sees.
        Shading::Flat => {
            let face = (tri.v[1] - tri.v[0]).cross(tri.v[2] - tri.v[0]).normalize();
            if hit.front {
                face
            } else {
                -face
            }
        }
        _ => mapped_normal(scene, hit),
    };
    let surface = surface(m, base.truncate(), metal_rough, n, hit.lerp(tri.tangent).truncate());
    let v = -hit.dir;
    let direct: DVec3 = match shading {
        // Lit at the vertices (their unit normals, every light of the
        // scene: Gouraud takes no shadows), then interpolated.
        Shading::Gouraud => {
            // A back face (double-sided) is lit on its own side.
            let side = if hit.front { 1.0 } else { -1.0 };
            let at_vertex = |k: usize| -> DVec3 {
                scene.lights.iter().map(|l| irradiance(l, tri.v[k], tri.n[k].normalize() * side)).sum()
            };
            surface.diffuse_color() / PI * hit.lerp([at_vertex(0), at_vertex(1), at_vertex(2)])
        }
        _ => (scene.lights.iter())
            .filter(|l| reaches(l, point))
            .map(|l| super::brdf::brdf(&surface, toward(l, point), v) * irradiance(l, point, n))
            .sum(),
    };
    let ambient = match baked {
        Some(b) => surface.diffuse_color() / PI * b.irradiance(hit.object, tri.index, (hit.u, hit.v)),
        None => super::brdf::ambient(&surface, v, scene.ambient.as_dvec3(), &scene.sky_and_ground(), ao),
    };
    let environment = environment.map_or(DVec3::ZERO, |e| {
        let r = e.reflect(&surface, v);
        r.diffuse * ao + r.specular
    });
    let alpha = if m.alpha_mode == AlphaMode::Blend { base.w } else { 1.0 };
    (emission + ambient + direct + environment, alpha)
}

/// The unit direction from `p` toward a light.
pub fn toward(light: &Light, p: DVec3) -> DVec3 {
    match light.kind {
        LightKind::Directional { direction } => -direction.as_dvec3().normalize(),
        _ => (light.position.as_dvec3() - p).normalize(),
    }
}

/// The lighting models' view of a material at a point: base colour, the
/// metallic-roughness texel (blue: metallic, green: roughness), shading
/// normal n and the interpolated tangent (zero for none).
pub fn surface(
    m: &crate::scene::Material,
    base: DVec3,
    metal_rough: DVec4,
    n: DVec3,
    tangent: DVec3,
) -> super::brdf::Surface {
    let l = &m.lighting;
    let roughness = m.roughness as f64 * metal_rough.y;
    super::brdf::Surface {
        n,
        t: super::brdf::scratch_direction(
            n,
            (tangent.length_squared() > 0.0).then_some(tangent),
            l.anisotropy_angle as f64,
        ),
        base,
        metallic: m.metallic as f64 * metal_rough.z,
        model: l.model,
        distribution: l.distribution,
        fresnel: l.fresnel,
        specular: l.specular as f64,
        exponent: l.exponent as f64,
        roughness,
        anisotropy: l.anisotropy as f64,
        ior: l.ior as f64,
    }
}

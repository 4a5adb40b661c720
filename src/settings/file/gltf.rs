//! glTF files placed by a scene file (`[[gltf]]`), under a transform, with
//! overrides of their materials by name.

use super::{finite, lighting, transform_of, LightingSpec, SceneFileError, Source};
use crate::scene::{Camera, LightKind, Node, Scene};
use glam::Vec3;
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

/// A glTF file placed in the scene, with overrides of its materials.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct GltfSpec {
    /// Relative to the scene file.
    path: String,
    #[serde(default)]
    translate: [f32; 3],
    #[serde(default)]
    rotate_deg: [f32; 3],
    #[serde(default = "super::objects::unit_scale")]
    scale: [f32; 3],
    /// Crease angle for generated normals.
    crease_deg: Option<f32>,
    #[serde(default)]
    material: Vec<Spanned<MaterialOverride>>,
    subdivide: Option<Spanned<super::subdivide::SubdivideSpec>>,
    deform: Option<Spanned<super::deform::DeformSpec>>,
}

/// Replaces factors of the glTF material called `name`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialOverride {
    name: String,
    albedo: Option<[f32; 3]>,
    alpha: Option<f32>,
    emission: Option<[f32; 3]>,
    metallic: Option<f32>,
    roughness: Option<f32>,
    double_sided: Option<bool>,
    lighting: Option<LightingSpec>,
}

/// Load a glTF file into `scene` under its transform, with its material
/// overrides; returns its camera (placed too), if it has one.
pub(super) fn place_gltf(
    src: &Source,
    base: &Path,
    g: &Spanned<GltfSpec>,
    scene: &mut Scene,
    budget: &mut usize,
) -> Result<Option<Camera>, SceneFileError> {
    let s = g.get_ref();
    let label = format!("gltf `{}`", s.path);
    if !(finite(&s.translate) && finite(&s.rotate_deg) && finite(&s.scale)) || s.scale.iter().any(|&x| x <= 0.0) {
        return Err(src.error(g, label, "translate, rotate_deg and scale must be finite, and scale positive"));
    }
    let crease_deg = s.crease_deg.unwrap_or(crate::scene::gltf::LoadOptions::default().crease_deg);
    if !(0.0..=180.0).contains(&crease_deg) {
        return Err(src.error(g, format!("{label}: crease_deg"), "must lie in [0, 180] degrees"));
    }
    let loaded = crate::scene::gltf::load(&base.join(&s.path), &crate::scene::gltf::LoadOptions { crease_deg })
        .map_err(|e| if src.direct { e.into() } else { src.error(g, label.clone(), e.to_string()) })?;
    for e in &loaded.ignored_extensions {
        eprintln!(
            "{}: ignoring the optional glTF extension {e}, which umbra does not support",
            base.join(&s.path).display()
        );
    }
    for o in &s.material {
        let m = o.get_ref();
        if !loaded.material_names.iter().any(|n| n.as_deref() == Some(m.name.as_str())) {
            let names: Vec<&str> = loaded.material_names.iter().flatten().map(String::as_str).collect();
            return Err(src.error(
                o,
                format!("{label}: material `{}`", m.name),
                format!("the file has no such material (it has: {})", names.join(", ")),
            ));
        }
        let unit = |v: Option<f32>| v.is_none_or(|x| (0.0..=1.0).contains(&x));
        let colour_ok = m.albedo.is_none_or(|a| a.iter().all(|&x| (0.0..=1.0).contains(&x)));
        let emission_ok = m.emission.is_none_or(|e| finite(&e) && e.iter().all(|&x| x >= 0.0));
        if !(colour_ok && emission_ok && unit(m.alpha) && unit(m.metallic) && unit(m.roughness)) {
            return Err(src.error(
                o,
                format!("{label}: material `{}`", m.name),
                "albedo, alpha, metallic and roughness must lie in [0, 1] and emission must not be negative",
            ));
        }
    }
    let transform = transform_of(s.translate, s.rotate_deg, s.scale);
    // The placed file is one node over its own tree.
    let (node_offset, object_offset) = (scene.nodes.len() + 1, scene.objects.len());
    let end = object_offset + loaded.objects.len();
    scene.add_animation(loaded.animation.map(|a| a.placed(transform, object_offset)));
    scene.nodes.push(Node {
        name: label.clone(),
        subtree_end: node_offset + loaded.nodes.len(),
        objects: object_offset..end,
    });
    scene.nodes.extend(loaded.nodes.into_iter().map(|n| Node {
        subtree_end: n.subtree_end + node_offset,
        objects: n.objects.start + object_offset..n.objects.end + object_offset,
        ..n
    }));
    let offset = scene.textures.len();
    scene.textures.extend(loaded.textures);
    for (mut object, material) in loaded.objects.into_iter().zip(loaded.object_materials) {
        let m = &mut object.material;
        for t in [&mut m.base_color_texture, &mut m.metallic_roughness_texture, &mut m.emissive_texture] {
            *t = t.map(|i| i + offset);
        }
        for t in [&mut m.normal_texture, &mut m.occlusion_texture] {
            *t = t.map(|(i, k)| (i + offset, k));
        }
        let name = material.and_then(|i| loaded.material_names[i].as_deref());
        for ov in s.material.iter().filter(|o| Some(o.get_ref().name.as_str()) == name) {
            let o = ov.get_ref();
            m.albedo = o.albedo.map_or(m.albedo, Vec3::from_array);
            m.emission = o.emission.map_or(m.emission, Vec3::from_array);
            m.alpha = o.alpha.unwrap_or(m.alpha);
            m.metallic = o.metallic.unwrap_or(m.metallic);
            m.roughness = o.roughness.unwrap_or(m.roughness);
            m.lighting = lighting(src, ov, &format!("material `{}`", o.name), o.lighting.as_ref(), m.lighting)?;
            m.double_sided = o.double_sided.unwrap_or(m.double_sided);
        }
        object.transform = transform * object.transform;
        scene.objects.push(object);
    }
    let reshape = super::reshape::Reshape { subdivide: s.subdivide.as_ref(), deform: s.deform.as_ref() };
    let lattices = reshape.apply_all(src, &label, &mut scene.objects[object_offset..end], budget)?;
    scene.objects.extend(lattices);
    if scene.objects.len() > crate::scene::gltf::MAX_INSTANCES {
        return Err(src.error(
            g,
            label,
            format!("the scene would have more than {} objects", crate::scene::gltf::MAX_INSTANCES),
        ));
    }
    for mut l in loaded.lights {
        l.position = transform.transform_point3(l.position);
        l.kind = match l.kind {
            LightKind::Spot { direction, inner, outer } => {
                LightKind::Spot { direction: transform.transform_vector3(direction).normalize(), inner, outer }
            }
            LightKind::Directional { direction } => {
                LightKind::Directional { direction: transform.transform_vector3(direction).normalize() }
            }
            point => point,
        };
        super::push_light(src, g, &label, scene, l)?;
    }
    Ok(loaded.camera.map(|mut c| {
        c.position = transform.transform_point3(c.position);
        c.direction = transform.transform_vector3(c.direction).normalize();
        c.up = transform.transform_vector3(c.up).normalize();
        c
    }))
}

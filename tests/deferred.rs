//! Deferred shading (issue: deferred shading; lecture sections 41-46, 52).
//!
//! - The lighting pass against the CPU: the G-buffer is read back (every
//!   attachment, decoded by `render::aov`), each covered pixel's radiance
//!   is evaluated again in f64 by `reference::brdf` from those values, and
//!   the GPU's radiance must equal it within 1e-3 relative, for every
//!   model and Cook–Torrance variant.
//! - The whole path against the CPU ray caster: a golden image per lighting
//!   model (the reference's own image), matched under FLIP.
//! - The position reconstructed from depth against the stored one, printed
//!   (the figures of the closing note) and bounded.
//! - What the deferred path refuses, and the blended objects it draws
//!   forward.

mod common;

use common::with;
use glam::{DVec3, DVec4};
use umbra::reference::brdf::{self, Surface};
use umbra::reference::raycast::{irradiance, toward};
use umbra::render::aov::AovImage;
use umbra::scene::lighting::{Distribution, Fresnel, Lighting, Model};
use umbra::scene::{Camera, Scene};
use umbra::settings::{Aov, PositionSource, RenderPath, Settings, Shading, Shadows};

fn materials(width: u32, height: u32) -> (Scene, Settings) {
    let (scene, settings) = common::asset("materials.toml");
    (scene, with(settings, |s| s.size.code((width, height))))
}

/// The scene's materials with every model `model` (the settings' lighting
/// override); Cook–Torrance also as Beckmann with Schlick's F and
/// anisotropic (a = 0.3); the settings at `width` × `height`.
fn variants(width: u32, height: u32) -> Vec<(String, Scene, Settings)> {
    let (base, settings) = materials(width, height);
    let mut out = vec![("as-the-file-gives-them".to_string(), base.clone(), settings.clone())];
    for model in Model::ALL {
        let overridden = with(settings.clone(), |s| s.lighting.code(Some(model)));
        out.push((model.name().to_string(), base.clone(), overridden));
    }
    let mut s = base.clone();
    for o in &mut s.objects {
        let l = &mut o.material.lighting;
        *l = Lighting {
            model: Model::CookTorrance,
            distribution: Distribution::Beckmann,
            fresnel: Fresnel::Schlick,
            anisotropy: 0.3,
            ..*l
        };
    }
    out.push(("cook-torrance-beckmann-schlick-anisotropic".into(), s, settings));
    out
}

fn pixel(image: &AovImage, i: usize) -> DVec4 {
    DVec4::from_array([0, 1, 2, 3].map(|c| image.rgba[4 * i + c] as f64))
}

/// The radiance the lighting pass should give pixel `i`, in f64 from the
/// decoded G-buffer (`aovs` in `Aov::ALL` order).
fn cpu_radiance(scene: &Scene, aovs: &[AovImage], eye: DVec4, i: usize) -> DVec3 {
    let [albedo, normal, scratch, material, emissive, model, _, _, position] =
        [0, 1, 2, 3, 4, 5, 6, 7, 8].map(|k| pixel(&aovs[k], i));
    let (model, distribution, fresnel) = Lighting::from_code(model.x as u32).expect("a valid model code");
    let n = normal.truncate();
    let t = scratch.truncate();
    let surface = Surface {
        n,
        t: (t - n * n.dot(t)).normalize(),
        base: albedo.truncate(),
        metallic: material.y,
        model,
        distribution,
        fresnel,
        specular: material.z,
        exponent: material.x,
        roughness: material.x,
        anisotropy: material.w,
        ior: emissive.w,
    };
    let p = position.truncate();
    let v = (eye.truncate() - p * eye.w).normalize();
    let ambient = brdf::ambient(&surface, v, scene.ambient.as_dvec3(), &scene.sky_and_ground(), albedo.w);
    let direct: DVec3 =
        scene.lights.iter().map(|l| brdf::brdf(&surface, toward(l, p), v) * irradiance(l, p, surface.n)).sum();
    emissive.truncate() + ambient + direct
}

#[test]
fn the_lighting_pass_equals_the_cpu_evaluation_of_its_g_buffer_for_every_model() {
    common::with_gpu(|ctx| {
        for (label, scene, settings) in variants(160, 80) {
            let settings = with(settings, |s| {
                s.position.code(PositionSource::Stored);
                s.read_hdr = true;
            });
            let (renderer, plan) = common::renderer(ctx, scene.clone(), &settings);
            let options = plan.frame;
            let (frame, aovs) = renderer.render_with_aovs(&options, Aov::ALL).unwrap();
            let hdr = frame.hdr.unwrap();
            let vp = scene.camera.view_proj(options.width, options.height).as_dmat4();
            let eye = Camera::centre_of_projection(vp, scene.camera.direction.as_dvec3());
            let (mut worst, mut compared) = (0.0f64, 0);
            for i in 0..(options.width * options.height) as usize {
                if aovs[6].rgba[4 * i] == 0.0 {
                    continue;
                }
                let cpu = cpu_radiance(&scene, &aovs, eye, i);
                assert!(cpu.is_finite(), "the CPU's radiance at pixel {i} is {cpu}");
                for c in 0..3 {
                    let gpu = hdr[4 * i + c] as f64;
                    let e = if gpu.is_finite() { (gpu - cpu[c]).abs() / cpu[c].abs().max(1e-3) } else { f64::INFINITY };
                    worst = worst.max(e);
                }
                compared += 1;
            }
            println!("{label}: worst relative error {worst:.2e} over {compared} pixels");
            assert!(compared > 3000, "{label}: only {compared} pixels covered");
            assert!(worst < 1e-3, "{label}: the GPU's radiance departs from the CPU's by {worst:.2e}");
        }
    });
}

/// One golden image per lighting model: the CPU reference's image of the
/// materials scene with every material in that model, at 240 × 120.
fn golden_cases() -> Vec<(String, Scene, Settings)> {
    variants(240, 120)
        .into_iter()
        .skip(1)
        .map(|(label, s, settings)| (format!("model-{label}.png"), s, settings))
        .collect()
}

#[test]
fn the_lighting_model_golden_images_are_the_cpu_reference() {
    for (name, scene, settings) in golden_cases() {
        common::golden_is_reference(&name, &scene, &settings);
    }
}

#[test]
fn every_lighting_model_matches_its_golden_image_under_flip_deferred_and_forward() {
    for (name, scene, settings) in golden_cases() {
        common::assert_matches_golden(&name, &common::render(scene.clone(), &settings));
        // The forward pass shades with the same BRDFs.
        let forward = with(settings, |s| s.path.code(RenderPath::Forward));
        common::assert_matches_golden(&name, &common::render(scene, &forward));
    }
}

/// The lecture warns that a position reconstructed from depth loses
/// precision; measured here on the Cornell box at 1280×720 against the
/// stored position, in f64 (the depth buffer's own rounding) and as the
/// shader does it in f32, and as the radiance it changes.
#[test]
fn the_position_reconstructed_from_depth_is_measured_against_the_stored_one() {
    let scene = Scene::builtin("cornell").unwrap();
    let settings = with(common::sized(1280, 720), |s| {
        s.path.code(RenderPath::Deferred);
        s.position.code(PositionSource::Stored);
        s.read_hdr = true;
    });
    let (stored_frame, aovs) = common::with_gpu(|ctx| {
        let (renderer, plan) = common::renderer(ctx, scene.clone(), &settings);
        renderer.render_with_aovs(&plan.frame, &[Aov::Position, Aov::Depth]).unwrap()
    });
    let depth_frame =
        common::render(scene.clone(), &with(settings.clone(), |s| s.position.code(PositionSource::Depth)));
    let (w, h) = settings.size.value;
    let vp = scene.camera.view_proj(w, h);
    let (inverse64, inverse32) = (vp.as_dmat4().inverse(), vp.inverse());
    let eye = scene.camera.position.as_dvec3();
    let (mut max64, mut max32, mut sum32, mut rel32, mut n) = (0.0f64, 0.0f64, 0.0, 0.0f64, 0);
    let (mut radiance, stored_hdr, depth_hdr) = (0.0f64, stored_frame.hdr.unwrap(), depth_frame.hdr.unwrap());
    for i in 0..(w * h) as usize {
        let d = aovs[1].rgba[4 * i];
        if d >= 1.0 {
            continue;
        }
        let stored = pixel(&aovs[0], i).truncate();
        let (x, y) = ((i as u32 % w) as f64, (i as u32 / w) as f64);
        let e64 = (umbra::render::aov::reconstruct(inverse64, (w, h), (x, y), d as f64) - stored).length();
        // As shaders/common/deferred_lighting.glsl does it, in f32.
        let ndc =
            glam::Vec4::new((x as f32 + 0.5) / w as f32 * 2.0 - 1.0, (y as f32 + 0.5) / h as f32 * 2.0 - 1.0, d, 1.0);
        let p = inverse32 * ndc;
        let e32 = ((p.truncate() / p.w).as_dvec3() - stored).length();
        max64 = max64.max(e64);
        max32 = max32.max(e32);
        sum32 += e32;
        rel32 = rel32.max(e32 / (stored - eye).length());
        for c in 0..3 {
            let (a, b) = (stored_hdr[4 * i + c] as f64, depth_hdr[4 * i + c] as f64);
            radiance = radiance.max((a - b).abs() / a.abs().max(1e-3));
        }
        n += 1;
    }
    println!(
        "position from depth vs stored, Cornell box {w}x{h}, {n} pixels: f64 max {:.4} mm; \
         f32 (the shader's arithmetic) max {:.4} mm, mean {:.4} mm, max {:.2e} of the distance; \
         radiance max relative difference {radiance:.2e}",
        max64 * 1e3,
        max32 * 1e3,
        sum32 / n as f64 * 1e3,
        rel32
    );
    // The lecture's worry is shadow tests: with shadow maps, the pixels
    // whose radiance the two positions change by more than 1%.
    let maps = |position| {
        let s = with(settings.clone(), |s| {
            s.position.code(position);
            s.shadows.code(Shadows::Maps);
        });
        common::render(scene.clone(), &s).hdr.unwrap()
    };
    let (a, b) = (maps(PositionSource::Stored), maps(PositionSource::Depth));
    let changed = (0..(w * h) as usize)
        .filter(|&i| (0..3).any(|c| (a[4 * i + c] - b[4 * i + c]).abs() > 0.01 * a[4 * i + c].abs().max(1e-3)))
        .count();
    println!("with shadow maps, {changed} of {n} pixels change by more than 1%");
    assert!(n > 400_000, "{n} pixels");
    // Shadow-edge pixels only: a wrong reconstruction moves whole shadows.
    assert!(changed < n / 500, "{changed} pixels change");
    // The box is 0.55 m deep: a tenth of a millimetre would be a visible
    // shift (0.038 mm measured, f32's depth and matrix).
    assert!(max32 < 1e-4 && max64 < 1e-4, "reconstruction errs by {max32} m");
    // 9.3e-4 measured.
    assert!(radiance < 2e-3, "the radiance changes by {radiance}");
}

#[test]
fn the_deferred_path_refuses_shadow_volumes_and_gouraud_and_aovs_need_it() {
    let (scene, settings) = materials(32, 16);
    let refused =
        |change: fn(&mut Settings)| with(settings.clone(), change).plan(&scene).expect_err("refused").to_string();
    let volumes = refused(|s| s.shadows.code(Shadows::Volumes));
    assert!(volumes.contains("shadow maps, not shadow volumes"), "{volumes}");
    let gouraud = refused(|s| s.shading.code(Shading::Gouraud));
    assert!(gouraud.contains("Gouraud"), "{gouraud}");
    // Forward, Gouraud takes only Lambertian materials: the file's Phong
    // sphere is named.
    let glossy = refused(|s| {
        s.shading.code(Shading::Gouraud);
        s.path.code(RenderPath::Forward);
    });
    assert!(glossy.contains("object `phong` uses the phong model"), "{glossy}");
    let forward = with(settings, |s| s.path.code(RenderPath::Forward));
    let err = common::with_gpu(|ctx| {
        let (renderer, plan) = common::renderer(ctx, scene, &forward);
        renderer.render_with_aovs(&plan.frame, &[Aov::Albedo]).err().unwrap().to_string()
    });
    assert!(err.contains("path = \"deferred\""), "{err}");
}

/// Blended objects are drawn forward over the lit G-buffer, opaque ones
/// from the G-buffer: the whole frame still matches the CPU reference; and
/// the id AOV names each object (+1) where the reference sees it.
#[test]
fn blended_objects_are_drawn_forward_over_the_deferred_frame() {
    let (mut scene, settings) = materials(160, 80);
    let glass = scene.objects.iter_mut().find(|o| o.name == "hemispherical").unwrap();
    glass.material.alpha_mode = umbra::scene::AlphaMode::Blend;
    glass.material.alpha = 0.4;
    common::assert_matches_reference(&scene, &settings, "materials, one blended sphere, deferred");
    let reference = common::reference(&scene, &settings);
    let (_, aovs) = common::with_gpu(|ctx| {
        let (renderer, plan) = common::renderer(ctx, scene.clone(), &settings);
        renderer.render_with_aovs(&plan.frame, &[Aov::Id]).unwrap()
    });
    let opaque_hits = (0..reference.object.len())
        .filter(|&i| {
            reference.object[i].is_some_and(|o| scene.objects[o].material.alpha_mode != umbra::scene::AlphaMode::Blend)
        })
        .filter(|&i| aovs[0].rgba[4 * i] as usize == reference.object[i].unwrap() + 1)
        .count();
    let opaque = reference.object.iter().flatten().filter(|&&o| scene.objects[o].name != "hemispherical").count();
    println!("id AOV equals the reference's object at {opaque_hits} of {opaque} opaque pixels");
    assert!(opaque_hits as f64 > 0.99 * opaque as f64);
}

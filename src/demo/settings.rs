//! The viewer's keys and live settings, and its scripted mode (`--script`)
//! that presses every setting key, cycling every value, and resizes the
//! window while it runs, for tests and soak runs. A key changes the same
//! `Settings` the command line and scene files fill; the viewer then plans
//! them (`settings::plan`) and rebuilds only what the plan changed.

use crate::scene::lighting::Model;
use crate::scene::stereo::{Stereo, StereoOutput};
use crate::scene::Camera;
use crate::settings::{
    Choice, GlowSettings, Origin, PositionSource, RenderPath, Settings, Shading, Shadows, Visibility,
};
use glam::{Vec3, Vec4};
use winit::keyboard::KeyCode;

/// Something a key (or the script) does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    CycleShow,
    ExposureUp,
    ExposureDown,
    CycleShadows,
    /// Each material's own model, then each of the models for all.
    CycleLighting,
    CycleShading,
    CyclePath,
    CyclePosition,
    /// The software path's visibility algorithm.
    CycleVisibility,
    ToggleLightmap,
    /// Bump maps' Newton-step texture-coordinate correction on / off.
    ToggleBumpCorrection,
    /// Screen-space ambient occlusion on / off (the deferred path's).
    ToggleSsao,
    /// A clip plane through the scene's centre, facing along the view.
    AddClipPlane,
    ClearClipPlanes,
    /// Move the last clip plane along its normal by this many steps
    /// (the wheel with Shift or Ctrl held).
    MoveClipPlane(f32),
    ToggleStereo,
    /// MSAA: the next of the device's sample counts.
    CycleMsaa,
    /// Anisotropic texture filtering on / off.
    ToggleAnisotropy,
    /// Pause or resume the scene's animations.
    TogglePause,
    /// The environment's diffuse method: quadrature, polynomial.
    CycleDiffuse,
    /// The hidden-line overlay: off, visible lines, visible and hidden.
    CycleOverlay,
    /// Glow around emitters on / off (lecture section 53).
    ToggleGlow,
    /// The ray tracer's photon map off / VIEWER_PHOTONS photons (section 57).
    TogglePhotons,
    ToggleFly,
    ResetCamera,
    PrintTimings,
    Screenshot,
    Quit,
    /// Script only: a mouse drag (orbit or look), a pan, a wheel zoom.
    Drag(f32, f32),
    Pan(f32, f32),
    Zoom(f32),
    /// Script only: ask the window for a new inner size.
    Resize(u32, u32),
    /// Script only: minimise, then restore.
    Minimise(bool),
}

/// The key bindings, as the README lists them: key, its name, what it does.
pub const KEYS: &[(KeyCode, &str, Action, &str)] = &[
    (KeyCode::Tab, "Tab", Action::CycleShow, "view: final, depth, albedo, normal, material, emissive, id"),
    (KeyCode::Equal, "+ / =", Action::ExposureUp, "exposure × 1.25"),
    (KeyCode::Minus, "-", Action::ExposureDown, "exposure × 0.8"),
    (KeyCode::Digit1, "1", Action::CycleShadows, "shadows: none, volumes, volumes-depth-pass, maps"),
    (KeyCode::Digit2, "2", Action::CycleLighting, "lighting model: each material's own, then each of the eight"),
    (KeyCode::Digit3, "3", Action::CycleShading, "shading: phong, gouraud, flat"),
    (
        KeyCode::Digit4,
        "4",
        Action::CyclePath,
        "path: forward, deferred, software (the CPU pipeline), raytrace (Whitted), pathtrace",
    ),
    (KeyCode::Digit5, "5", Action::CyclePosition, "deferred position source: depth, stored"),
    (KeyCode::Digit6, "6", Action::CycleDiffuse, "environment diffuse light: quadrature, polynomial"),
    (KeyCode::Digit7, "7", Action::CycleVisibility, "software path visibility: zbuffer, painter, bsp, scanline"),
    (KeyCode::KeyL, "L", Action::ToggleLightmap, "lightmap on / off (with `--lightmap FILE`)"),
    (KeyCode::KeyB, "B", Action::ToggleBumpCorrection, "bump maps' Newton-step texture-coordinate correction on / off"),
    (KeyCode::KeyO, "O", Action::ToggleSsao, "SSAO on / off (the deferred path; with the path unset, chooses it)"),
    (
        KeyCode::KeyC,
        "C",
        Action::AddClipPlane,
        "add a clip plane through the scene centre (Shift/Ctrl + wheel moves it)",
    ),
    (KeyCode::KeyX, "X", Action::ClearClipPlanes, "remove the clip planes"),
    (KeyCode::KeyV, "V", Action::ToggleStereo, "stereo anaglyph on / off"),
    (KeyCode::KeyM, "M", Action::CycleMsaa, "MSAA: the device's sample counts in turn (lavapipe: 1, 4)"),
    (KeyCode::KeyN, "N", Action::ToggleAnisotropy, "anisotropic texture filtering on / off"),
    (KeyCode::KeyH, "H", Action::CycleOverlay, "hidden-line overlay: off, visible lines, visible and hidden (dashed)"),
    (KeyCode::KeyG, "G", Action::ToggleGlow, "glow around emitters and glowing lights on / off"),
    (KeyCode::KeyK, "K", Action::TogglePhotons, "the ray tracer's caustic photon map: off / 65536 photons"),
    (KeyCode::Space, "Space", Action::TogglePause, "pause / resume the scene's animations"),
    (KeyCode::KeyF, "F", Action::ToggleFly, "orbit / fly (WASD, Q/E down/up)"),
    (KeyCode::KeyR, "R", Action::ResetCamera, "reset the camera"),
    (KeyCode::KeyT, "T", Action::PrintTimings, "print the pass timings"),
    (KeyCode::KeyP, "P", Action::Screenshot, "screenshot (PNG and EXR)"),
    (KeyCode::Escape, "Esc", Action::Quit, "quit"),
];

pub fn action_for(key: KeyCode) -> Option<Action> {
    KEYS.iter().find(|(k, _, _, _)| *k == key).map(|(_, _, a, _)| *a)
}

/// The name of the key bound to `action`, as the origin of what it set.
fn key_of(action: Action) -> Origin {
    let name = KEYS.iter().find(|(_, _, a, _)| *a == action).map_or("script", |(_, n, _, _)| n);
    Origin::Key(name.into())
}

/// The next value of `all` after `value`.
fn next<T: Choice + PartialEq>(value: T) -> T {
    let all = T::all();
    let i = all.iter().position(|v| *v == value).unwrap_or(0);
    all[(i + 1) % all.len()]
}

/// What a key changes in the scene: where its centre is and the camera
/// looking at it (for the clip planes), whether a lightmap was given, and
/// the device's MSAA counts (`DeviceInfo::msaa_counts`).
pub struct Context {
    pub centre: Vec3,
    pub camera: Camera,
    pub has_lightmap: bool,
    pub msaa_counts: Vec<u32>,
}

/// How far one wheel step moves a clip plane (metres).
const CLIP_STEP: f32 = 0.02;

/// Apply a setting action to `s`; returns the line to print when it is one
/// (`setting: NAME = VALUE`).
pub fn apply(s: &mut Settings, action: Action, at: &Context) -> Option<String> {
    let origin = key_of(action);
    let line = |name: &str, value: String| Some(format!("setting: {name} = {value}"));
    match action {
        Action::CycleShow => {
            s.show.set(next(s.show.value), origin);
            line("view", s.show.value.name().into())
        }
        Action::ExposureUp | Action::ExposureDown => {
            let factor = if action == Action::ExposureUp { 1.25 } else { 0.8 };
            s.exposure.set((s.exposure.value * factor).clamp(1e-3, 1e3), origin);
            line("exposure", format!("{:.3}", s.exposure.value))
        }
        Action::CycleShadows => {
            s.shadows.set(next::<Shadows>(s.shadows.value), origin);
            line("shadows", s.shadows.value.name().into())
        }
        Action::CycleLighting => {
            let models = &Model::ALL;
            let now = s.lighting.value.and_then(|m| models.iter().position(|x| *x == m));
            let following = match now {
                None => Some(models[0]),
                Some(i) => models.get(i + 1).copied(),
            };
            s.lighting.set(following, origin);
            line("lighting", following.map_or("each material's own".into(), |m| m.name().into()))
        }
        Action::CycleShading => {
            s.shading.set(next::<Shading>(s.shading.value), origin);
            line("shading", s.shading.value.name().into())
        }
        Action::CyclePath => {
            s.path.set(next::<RenderPath>(s.path.value), origin);
            line("path", s.path.value.name().into())
        }
        Action::CyclePosition => {
            s.position.set(next::<PositionSource>(s.position.value), origin);
            line("position", s.position.value.name().into())
        }
        Action::CycleVisibility => {
            s.visibility.set(next::<Visibility>(s.visibility.value), origin);
            line("visibility", s.visibility.value.name().into())
        }
        Action::ToggleLightmap => {
            if !at.has_lightmap {
                return Some("setting: lightmap: none given (umbra view SCENE --lightmap FILE)".into());
            }
            s.lightmap.set(!s.lightmap.value, origin);
            line("lightmap", if s.lightmap.value { "on" } else { "off" }.into())
        }
        Action::ToggleBumpCorrection => {
            s.bump_correction.set(!s.bump_correction.value, origin);
            line("bump correction", if s.bump_correction.value { "on" } else { "off" }.into())
        }
        Action::ToggleSsao => {
            s.ssao.set(!s.ssao.value, origin);
            line("ssao", if s.ssao.value { "on" } else { "off" }.into())
        }
        Action::AddClipPlane => {
            let n = at.camera.direction.normalize();
            let mut planes = s.clip_planes.value.clone();
            planes.push(n.extend(-n.dot(at.centre)));
            s.clip_planes.set(planes, origin);
            line("clip planes", planes_text(&s.clip_planes.value))
        }
        Action::ClearClipPlanes => {
            s.clip_planes.set(Vec::new(), origin);
            line("clip planes", planes_text(&s.clip_planes.value))
        }
        Action::MoveClipPlane(steps) => {
            let mut planes = s.clip_planes.value.clone();
            let last = planes.last_mut()?;
            last.w -= steps * CLIP_STEP;
            s.clip_planes.set(planes, Origin::Key("Shift + wheel".into()));
            line("clip planes", planes_text(&s.clip_planes.value))
        }
        Action::ToggleStereo => {
            let stereo = match s.stereo.value {
                Some(_) => None,
                None => Some(Stereo { rig: Default::default(), output: StereoOutput::Anaglyph }),
            };
            s.stereo.set(stereo, origin);
            line("stereo", if stereo.is_some() { "anaglyph" } else { "off" }.into())
        }
        Action::ToggleGlow => {
            let glow = GlowSettings { on: !s.glow.value.on, ..s.glow.value };
            s.glow.set(glow, origin);
            line("glow", if glow.on { format!("on (sigma {} px)", glow.sigma) } else { "off".into() })
        }
        Action::CycleMsaa => {
            let counts = &at.msaa_counts;
            let i = counts.iter().position(|n| *n == s.msaa.value).map_or(0, |i| (i + 1) % counts.len());
            s.msaa.set(counts.get(i).copied().unwrap_or(1), origin);
            line("msaa", format!("{}x", s.msaa.value))
        }
        Action::TogglePhotons => {
            s.photons.set(if s.photons.value == 0 { VIEWER_PHOTONS } else { 0 }, origin);
            line("photons", if s.photons.value == 0 { "off".into() } else { s.photons.value.to_string() })
        }
        Action::ToggleAnisotropy => {
            s.anisotropy.set(!s.anisotropy.value, origin);
            line("anisotropy", if s.anisotropy.value { "on" } else { "off" }.into())
        }
        _ => None,
    }
}

fn planes_text(planes: &[Vec4]) -> String {
    if planes.is_empty() {
        return "none".into();
    }
    let each: Vec<String> =
        planes.iter().map(|p| format!("[{:.3}, {:.3}, {:.3}, {:.3}]", p.x, p.y, p.z, p.w)).collect();
    each.join(", ")
}

/// The photons key K turns on.
pub const VIEWER_PHOTONS: u32 = 1 << 16;

/// The script's steps, in order.
const STEPS: &[Action] = {
    use Action::*;
    &[
        // Off (on at the start with --lightmap): the rest runs on the scene's own lights.
        ToggleLightmap,
        TogglePause,
        TogglePause, // paused from frame 7 to 12 (tests/view.rs)
        CycleDiffuse,
        CycleDiffuse,
        CycleShow,
        CycleShow,
        CycleShow,
        CycleShow,
        CycleShow,
        CycleShow,
        CycleShow, // every view, back to final
        CycleLighting,
        CycleLighting,
        CycleLighting,
        CycleLighting,
        CycleLighting,
        CycleLighting,
        CycleLighting,
        CycleLighting,
        CycleLighting, // every model, back to each material's own
        CycleShadows,
        CycleShadows,
        CycleShadows,
        CycleShadows, // none, volumes, depth pass, maps, none
        CycleShading,
        CycleShadows,
        CycleShadows,
        CycleShadows,
        CycleShadows, // Gouraud refuses shadows
        CycleShading,
        CycleShading, // flat, phong
        CyclePath,
        CyclePosition,
        CyclePosition,
        ToggleSsao,
        ToggleSsao, // SSAO on the deferred path, off
        CyclePath,  // deferred: stored, depth; software
        CycleVisibility,
        CycleVisibility,
        CycleVisibility,
        Screenshot,      // the software path's frame
        CycleVisibility, // painter, bsp, scanline, zbuffer
        CyclePath,       // raytrace (Whitted)
        TogglePhotons,
        TogglePhotons, // its caustic map on, off
        CyclePath,     // pathtrace (accumulating)
        CyclePath,     // forward
        ToggleSsao,
        ToggleSsao, // refused on the forward path the key chose, off
        AddClipPlane,
        MoveClipPlane(2.0),
        MoveClipPlane(-1.0),
        CycleShadows, // volumes refuse the plane
        CycleShadows,
        CycleShadows,
        CycleShadows,
        ClearClipPlanes,
        CycleMsaa,
        CycleMsaa, // the device's counts: 4x, then 1x on lavapipe
        ToggleAnisotropy,
        ToggleAnisotropy,
        ToggleStereo,
        ToggleStereo,
        CycleOverlay,
        Drag(25.0, 10.0), // the drawing made again for the new view
        CycleOverlay,
        Screenshot,   // the GPU's frame under the visible and hidden lines
        CycleOverlay, // visible, with hidden, off
        ExposureUp,
        Drag(40.0, -15.0),
        Pan(12.0, 6.0),
        Zoom(1.5),
        ToggleFly,
        Drag(-30.0, 5.0),
        ToggleFly,
        ExposureDown,
        ResetCamera,
        PrintTimings,
        ToggleBumpCorrection,
        ToggleBumpCorrection, // off, on
        ToggleGlow,           // on: forward, deferred, refused by software, raytrace, pathtrace, forward, off
        CyclePath,
        CyclePath,
        CyclePath,
        CyclePath,
        CyclePath,
        ToggleGlow,
        // On again.
        ToggleLightmap,
    ]
};

/// What the script does, and when: one step every 5 frames, cycling every
/// setting through every value (a refused combination among them: Gouraud
/// shading with shadows, shadow volumes with a clip plane), a screenshot at
/// frame 150, and a resize (once a minimise) every 23 frames.
pub fn scripted(frame: u64) -> Vec<Action> {
    use Action::*;
    const SIZES: [(u32, u32); 5] = [(400, 300), (160, 120), (333, 222), (97, 61), (320, 240)];
    let mut actions = Vec::new();
    if frame % 5 == 2 {
        actions.push(STEPS[(frame / 5) as usize % STEPS.len()]);
    }
    if frame == 150 {
        actions.push(Screenshot);
    }
    if frame % 23 == 11 {
        let k = (frame / 23) as usize;
        if k % 6 == 4 {
            actions.push(Minimise(true));
        } else if k % 6 == 5 {
            actions.push(Minimise(false));
        } else {
            let (w, h) = SIZES[k % SIZES.len()];
            actions.push(Resize(w, h));
        }
    }
    actions
}

/// Frames the script takes to press every step once.
pub const SCRIPT_FRAMES: u64 = 5 * STEPS.len() as u64;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::cornell::cornell_box;
    use crate::settings::Show;

    fn context() -> Context {
        Context {
            centre: Vec3::new(0.278, 0.274, 0.279),
            camera: cornell_box().camera,
            has_lightmap: true,
            msaa_counts: vec![1, 4],
        }
    }

    #[test]
    fn every_setting_cycles_back() {
        let at = context();
        let mut s = Settings::default();
        let start = s.clone();
        let presses = [
            (Action::CycleShow, Show::ALL.len()),
            (Action::CycleShadows, Shadows::ALL.len()),
            (Action::CycleLighting, Model::ALL.len() + 1),
            (Action::CycleShading, Shading::ALL.len()),
            (Action::CyclePath, RenderPath::ALL.len()),
            (Action::CyclePosition, PositionSource::ALL.len()),
            (Action::ToggleLightmap, 2),
            (Action::ToggleStereo, 2),
            (Action::ToggleBumpCorrection, 2),
            (Action::ToggleGlow, 2),
            (Action::ToggleSsao, 2),
            (Action::CycleMsaa, 2),
            (Action::ToggleAnisotropy, 2),
            (Action::TogglePhotons, 2),
        ];
        for (action, n) in presses {
            for _ in 0..n {
                assert!(apply(&mut s, action, &at).unwrap().starts_with("setting: "));
            }
        }
        apply(&mut s, Action::ExposureUp, &at);
        apply(&mut s, Action::ExposureDown, &at);
        assert!((s.exposure.value - start.exposure.value).abs() < 1e-6);
        let values = |s: &Settings| {
            (s.show.value, s.shadows.value, s.lighting.value, s.shading.value, s.path.value, s.position.value)
        };
        assert_eq!(values(&s), values(&start));
        assert_eq!((s.lightmap.value, s.stereo.value), (start.lightmap.value, start.stereo.value));
        assert_eq!(s.bump_correction.value, start.bump_correction.value);
        assert_eq!(s.glow.value, start.glow.value);
        assert_eq!(s.ssao.value, start.ssao.value);
        assert_eq!((s.msaa.value, s.anisotropy.value), (start.msaa.value, start.anisotropy.value));
        assert_eq!(s.photons.value, start.photons.value);
    }

    #[test]
    fn a_clip_plane_passes_through_the_centre_and_the_wheel_moves_it() {
        let at = context();
        let mut s = Settings::default();
        assert_eq!(apply(&mut s, Action::MoveClipPlane(1.0), &at), None, "no plane to move");
        apply(&mut s, Action::AddClipPlane, &at);
        let p = s.clip_planes.value[0];
        assert!(p.dot(at.centre.extend(1.0)).abs() < 1e-6);
        apply(&mut s, Action::MoveClipPlane(2.0), &at);
        let q = s.clip_planes.value[0];
        assert!((q.dot(at.centre.extend(1.0)) + 2.0 * CLIP_STEP).abs() < 1e-6);
        apply(&mut s, Action::ClearClipPlanes, &at);
        assert!(s.clip_planes.value.is_empty());
    }

    #[test]
    fn the_script_presses_every_key_action_and_every_value() {
        let all: Vec<Action> = (0..SCRIPT_FRAMES).flat_map(scripted).collect();
        for (_, name, action, _) in KEYS {
            if *action != Action::Quit {
                assert!(all.contains(action), "the script never presses {name}");
            }
        }
        let count = |a: Action| all.iter().filter(|x| **x == a).count();
        assert!(count(Action::CycleShow) >= Show::ALL.len());
        assert!(count(Action::CycleLighting) > Model::ALL.len());
        assert!(all.iter().any(|a| matches!(a, Action::MoveClipPlane(_))));
        assert!(all.iter().filter(|a| matches!(a, Action::Resize(..))).count() >= 5);
        assert!(all.contains(&Action::Minimise(true)) && all.contains(&Action::Minimise(false)));
    }
}

//! The viewer's keys and live settings, and its scripted mode (`--script`)
//! that presses every setting key and resizes the window while it runs, for
//! tests and soak runs.

use crate::render::{RenderOptions, Show};
use winit::keyboard::KeyCode;

/// Something a key (or the script) does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    CycleShow,
    ExposureUp,
    ExposureDown,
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

/// The key bindings, as the README lists them.
pub const KEYS: &[(KeyCode, &str, Action)] = &[
    (KeyCode::Tab, "Tab", Action::CycleShow),
    (KeyCode::Equal, "+ / =", Action::ExposureUp),
    (KeyCode::Minus, "-", Action::ExposureDown),
    (KeyCode::KeyF, "F", Action::ToggleFly),
    (KeyCode::KeyR, "R", Action::ResetCamera),
    (KeyCode::KeyT, "T", Action::PrintTimings),
    (KeyCode::KeyP, "P", Action::Screenshot),
    (KeyCode::Escape, "Esc", Action::Quit),
];

pub fn action_for(key: KeyCode) -> Option<Action> {
    KEYS.iter().find(|(k, _, _)| *k == key).map(|(_, _, a)| *a)
}

/// Apply a setting action to the render options; returns the line to print
/// when it changed one.
pub fn apply(options: &mut RenderOptions, action: Action) -> Option<String> {
    match action {
        Action::CycleShow => {
            let i = Show::ALL.iter().position(|s| *s == options.show).unwrap_or(0);
            options.show = Show::ALL[(i + 1) % Show::ALL.len()];
            Some(format!("setting: view = {}", options.show.name()))
        }
        Action::ExposureUp | Action::ExposureDown => {
            let factor = if action == Action::ExposureUp { 1.25 } else { 0.8 };
            options.exposure = (options.exposure * factor).clamp(1e-3, 1e3);
            Some(format!("setting: exposure = {:.3}", options.exposure))
        }
        _ => None,
    }
}

/// What the script does, and when: each setting key in turn every 10
/// frames, and a resize (once a minimise) every 23 frames.
pub fn scripted(frame: u64) -> Vec<Action> {
    const STEPS: [Action; 12] = [
        Action::CycleShow,
        Action::ExposureUp,
        Action::Drag(40.0, -15.0),
        Action::Pan(12.0, 6.0),
        Action::Zoom(1.5),
        Action::ToggleFly,
        Action::Drag(-30.0, 5.0),
        Action::ToggleFly,
        Action::ExposureDown,
        Action::CycleShow,
        Action::ResetCamera,
        Action::PrintTimings,
    ];
    const SIZES: [(u32, u32); 5] = [(400, 300), (160, 120), (333, 222), (97, 61), (320, 240)];
    let mut actions = Vec::new();
    if frame % 10 == 5 {
        actions.push(STEPS[(frame / 10) as usize % STEPS.len()]);
    }
    if frame == 150 {
        actions.push(Action::Screenshot);
    }
    if frame % 23 == 11 {
        let k = (frame / 23) as usize;
        if k % 6 == 4 {
            actions.push(Action::Minimise(true));
        } else if k % 6 == 5 {
            actions.push(Action::Minimise(false));
        } else {
            let (w, h) = SIZES[k % SIZES.len()];
            actions.push(Action::Resize(w, h));
        }
    }
    actions
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_setting_cycles_back() {
        let mut o = RenderOptions::default();
        for _ in Show::ALL {
            apply(&mut o, Action::CycleShow);
        }
        assert_eq!(o.show, RenderOptions::default().show);
        apply(&mut o, Action::ExposureUp);
        apply(&mut o, Action::ExposureDown);
        assert!((o.exposure - RenderOptions::default().exposure).abs() < 1e-6);
    }

    #[test]
    fn the_script_presses_every_key_action_within_300_frames() {
        let all: Vec<Action> = (0..300).flat_map(scripted).collect();
        for (_, name, action) in KEYS {
            if *action != Action::Quit {
                assert!(all.contains(action), "the script never presses {name}");
            }
        }
        assert!(all.iter().filter(|a| matches!(a, Action::Resize(..))).count() >= 5);
        assert!(all.contains(&Action::Minimise(true)) && all.contains(&Action::Minimise(false)));
    }
}

//! The viewer's animation clock: a scene with node animations
//! (`scene::animation`) plays from the start, looping over its longest
//! channel; Space pauses and resumes. Each frame, after waiting for its
//! frame slot (so no frame in flight reads the instance blocks written),
//! the pose at the clock's time is given to the renderer
//! (`Renderer::set_object_transforms`). The scripted run (`--script`)
//! advances the clock by a fixed step a frame, so its frames repeat.
//! Oracle: tests/view.rs (the animated cube's frames move while it plays
//! and stand still while paused, with zero validation messages).

/// How far the script's clock moves each frame (seconds).
pub const SCRIPT_STEP: f32 = 1.0 / 30.0;

#[derive(Debug, Clone, Copy, Default)]
pub struct Playback {
    /// Seconds played since the start.
    pub time: f32,
    pub paused: bool,
}

impl Playback {
    /// Move the clock on by `dt` seconds unless paused.
    pub fn advance(&mut self, dt: f32) {
        if !self.paused {
            self.time += dt;
        }
    }

    /// The time within an animation of `duration` seconds, looping.
    pub fn at(&self, duration: f32) -> f32 {
        if duration > 0.0 {
            self.time % duration
        } else {
            0.0
        }
    }

    /// Pause or resume; the line to print.
    pub fn toggle(&mut self, duration: f32) -> String {
        self.paused = !self.paused;
        let state = if self.paused { "paused" } else { "playing" };
        format!("setting: animation = {state} at {:.2} s of {duration:.2} s", self.at(duration))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clock_loops_over_the_duration_and_stops_while_paused() {
        let mut p = Playback::default();
        p.advance(5.5);
        assert!((p.at(4.0) - 1.5).abs() < 1e-6);
        assert!(p.toggle(4.0).contains("paused at 1.50 s"));
        p.advance(1.0);
        assert!((p.at(4.0) - 1.5).abs() < 1e-6);
        assert!(p.toggle(4.0).contains("playing"));
        p.advance(1.0);
        assert!((p.at(4.0) - 2.5).abs() < 1e-6);
        assert_eq!(p.at(0.0), 0.0, "a single key: always its time");
    }
}

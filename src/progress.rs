//! Progress bars for long stages (`umbra bake`): one `indicatif` bar per
//! stage on stderr, with its elapsed time and the time left at its pace;
//! hidden when stderr is not a terminal (indicatif's own check), so logs and
//! tests stay quiet.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Steps a bar counts: a fraction is shown to a tenth of a percent.
const STEPS: u64 = 1000;

/// A bar for the stage being reported; a new stage finishes the last bar.
#[derive(Default)]
pub struct StageBars {
    current: Option<(String, ProgressBar)>,
}

impl StageBars {
    pub fn new() -> StageBars {
        StageBars::default()
    }

    /// `stage` is `fraction` (0 to 1) done.
    pub fn update(&mut self, stage: &str, fraction: f64) {
        if self.current.as_ref().is_none_or(|(name, _)| name != stage) {
            self.finish();
            self.current = Some((stage.to_string(), bar(stage)));
        }
        let (_, bar) = self.current.as_ref().expect("a bar was made above");
        bar.set_position((fraction.clamp(0.0, 1.0) * STEPS as f64).round() as u64);
        if fraction >= 1.0 {
            self.finish();
        }
    }

    fn finish(&mut self) {
        if let Some((_, bar)) = self.current.take() {
            bar.finish();
        }
    }
}

impl Drop for StageBars {
    fn drop(&mut self) {
        self.finish();
    }
}

fn bar(stage: &str) -> ProgressBar {
    let style = ProgressStyle::with_template("{prefix:<20} [{bar:30}] {percent:>3}%  {elapsed_precise}, {eta} left")
        .expect("the template is valid")
        .progress_chars("#>.");
    ProgressBar::with_draw_target(Some(STEPS), ProgressDrawTarget::stderr())
        .with_style(style)
        .with_prefix(stage.to_string())
}

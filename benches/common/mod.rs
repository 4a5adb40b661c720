//! What the wall-clock benches share.

use std::time::Instant;

/// The median of `frames` timed runs of `frame`, ms, after a warm-up one.
pub fn median_ms(frames: usize, mut frame: impl FnMut()) -> f64 {
    frame();
    let mut ms: Vec<f64> = (0..frames)
        .map(|_| {
            let start = Instant::now();
            frame();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    ms[frames / 2]
}

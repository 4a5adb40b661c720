//! What the benches share (each uses some of it).
#![allow(dead_code)]

use std::time::Instant;

/// The median of `frames` timed runs of `frame`, ms, after a warm-up one.
pub fn median_ms(frames: usize, mut frame: impl FnMut()) -> f64 {
    frame();
    let ms: Vec<f64> = (0..frames)
        .map(|_| {
            let start = Instant::now();
            frame();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    median(ms)
}

/// The median of `v` (the upper one of an even count).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

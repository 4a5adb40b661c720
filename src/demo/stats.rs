//! Frame statistics of the viewer: per-pass GPU times averaged over the last
//! frames, frame-time percentiles, the Vulkan objects and memory
//! allocations steady frames made (none, with the transient cache), and the
//! process's resident memory.

use crate::graph::Timings;
use std::collections::VecDeque;

/// Frames the per-pass averages cover.
const WINDOW: usize = 60;

#[derive(Debug, Default)]
pub struct Stats {
    recent: VecDeque<Timings>,
    /// Every frame's wall time, ms.
    pub frame_ms: Vec<f64>,
    /// Frames recorded with nothing changed for a while (no resize, setting,
    /// reload or screenshot), and the most Vulkan objects and allocations
    /// one of them made.
    steady: (u64, u64, u64),
}

impl Stats {
    /// A completed frame's timings; `steady` when nothing changed shortly
    /// before it was recorded.
    pub fn add_timings(&mut self, t: Timings, steady: bool) {
        if steady {
            let (frames, objects, allocations) = self.steady;
            self.steady = (frames + 1, objects.max(t.objects_created), allocations.max(t.allocations));
        }
        if self.recent.len() == WINDOW {
            self.recent.pop_front();
        }
        self.recent.push_back(t);
    }

    /// (pass, mean GPU ms) over the recent frames, in the latest frame's order.
    pub fn pass_means(&self) -> Vec<(String, f64)> {
        let Some(last) = self.recent.back() else { return Vec::new() };
        last.passes
            .iter()
            .map(|p| {
                let times: Vec<f64> = self
                    .recent
                    .iter()
                    .filter_map(|t| t.passes.iter().find(|q| q.name == p.name).map(|q| q.gpu_ms))
                    .collect();
                (p.name.clone(), times.iter().sum::<f64>() / times.len() as f64)
            })
            .collect()
    }

    pub fn mean_frame_ms(&self, last: usize) -> f64 {
        let n = self.frame_ms.len().min(last);
        if n == 0 {
            return 0.0;
        }
        self.frame_ms[self.frame_ms.len() - n..].iter().sum::<f64>() / n as f64
    }

    /// "mean, p50, p95, max" of all frame times.
    pub fn summary(&self) -> String {
        if self.frame_ms.is_empty() {
            return "no frames".into();
        }
        let mut sorted = self.frame_ms.clone();
        sorted.sort_by(f64::total_cmp);
        let pct = |p: f64| sorted[((sorted.len() - 1) as f64 * p).round() as usize];
        let (steady, objects, allocations) = self.steady;
        format!(
            "frame time ms: mean {:.2}, p50 {:.2}, p95 {:.2}, max {:.2} over {} frames\n\
             steady frames: {steady}, each creating at most {objects} Vulkan objects and {allocations} memory allocations",
            self.mean_frame_ms(usize::MAX),
            pct(0.5),
            pct(0.95),
            sorted[sorted.len() - 1],
            sorted.len()
        )
    }
}

/// Resident set size of this process in KiB (Linux), if readable.
pub fn resident_kib() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::PassTiming;

    #[test]
    fn averages_cover_the_recent_window_and_percentiles_sort() {
        let mut s = Stats::default();
        for i in 0..100 {
            let t = Timings {
                passes: vec![PassTiming { name: "a".into(), gpu_ms: i as f64, cpu_record_ms: 0.0 }],
                ..Default::default()
            };
            s.add_timings(t, true);
            s.frame_ms.push(i as f64);
        }
        let means = s.pass_means();
        assert_eq!(means[0].0, "a");
        assert!((means[0].1 - (40..100).sum::<i32>() as f64 / 60.0).abs() < 1e-9);
        assert!(s.summary().contains("p50 50.00") || s.summary().contains("p50 49.00"), "{}", s.summary());
    }
}

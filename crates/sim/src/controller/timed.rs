//! A wrapper that measures the wall-clock time of every controller step, so the compute cost of
//! a controller is measured inside the closed-loop run it serves.

use crate::controller::{EcuOutput, EcuSensors, EpsController};
use std::time::Instant;

/// Summary of measured step times, µs.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StepTimes {
    /// Number of steps measured.
    pub steps: usize,
    /// Median, µs.
    pub median_us: f64,
    /// 99th percentile (nearest rank), µs.
    pub p99_us: f64,
    /// Largest, µs.
    pub max_us: f64,
}

/// Runs `inner` and records each step's duration.
#[derive(Debug)]
pub struct Timed<C> {
    inner: C,
    durations_ns: Vec<u64>,
}

impl<C: EpsController> Timed<C> {
    /// Wraps a controller; `capacity` is the expected number of steps.
    pub fn new(inner: C, capacity: usize) -> Self {
        Self {
            inner,
            durations_ns: Vec::with_capacity(capacity),
        }
    }

    /// The wrapped controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }

    /// Median, 99th percentile and maximum of the recorded step times (`None` before any step).
    pub fn times(&self) -> Option<StepTimes> {
        step_times(&self.durations_ns)
    }

    /// Mean of the recorded step times, µs (`None` before any step).
    pub fn mean_us(&self) -> Option<f64> {
        let n = self.durations_ns.len();
        (n > 0).then(|| self.durations_ns.iter().sum::<u64>() as f64 * 1e-3 / n as f64)
    }
}

/// Order statistics of durations in ns, reported in µs.
pub fn step_times(durations_ns: &[u64]) -> Option<StepTimes> {
    if durations_ns.is_empty() {
        return None;
    }
    let mut d = durations_ns.to_vec();
    d.sort_unstable();
    let n = d.len();
    let rank = |q: f64| d[((q * n as f64).ceil() as usize).clamp(1, n) - 1] as f64 * 1e-3;
    Some(StepTimes {
        steps: n,
        median_us: rank(0.5),
        p99_us: rank(0.99),
        max_us: d[n - 1] as f64 * 1e-3,
    })
}

impl<C: EpsController> EpsController for Timed<C> {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn step(&mut self, sensors: &EcuSensors) -> EcuOutput {
        let t0 = Instant::now();
        let out = self.inner.step(sensors);
        self.durations_ns.push(t0.elapsed().as_nanos() as u64);
        out
    }

    fn target_feel(&self) -> Option<(&steerfeel_core::Calibration, steerfeel_core::Style)> {
        self.inner.target_feel()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_statistics_by_nearest_rank() {
        let d: Vec<u64> = (1..=100).map(|i| i * 1000).collect();
        let t = step_times(&d).unwrap();
        assert_eq!(t.steps, 100);
        assert_eq!(t.median_us, 50.0);
        assert_eq!(t.p99_us, 99.0);
        assert_eq!(t.max_us, 100.0);
        assert!(step_times(&[]).is_none());
    }
}

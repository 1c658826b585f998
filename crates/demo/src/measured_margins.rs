//! Stage (f): the EPS loop's margins measured in the closed loop by sine injection
//! (`steerfeel_sim::loop_margins`, docs/loop-margins.md), for the personalized controller with
//! each tracker, from hands off to the steering robot, over speed, beside the linearized model's.

use serde::Serialize;
use steerfeel_core::Style;
pub use steerfeel_sim::compare::Tracker;
use steerfeel_sim::controller::EpsController;
use steerfeel_sim::driver::StyleParams;
use steerfeel_sim::loop_margins::{
    measure_loop_margins, HandCondition, LoopMarginSpec, StabilityMargins, MIN_GAIN_MARGIN_DB,
    MIN_PHASE_MARGIN_DEG,
};
use steerfeel_sim::plant::PlantConfig;

use crate::progress::Progress;
use crate::{DemoConfig, DemoError};

/// Speeds of the full demo, km/h.
pub const SPEEDS_KPH: [f64; 5] = [0.0, 20.0, 60.0, 100.0, 140.0];
/// Speeds of `--quick`, km/h.
pub const QUICK_SPEEDS_KPH: [f64; 2] = [20.0, 100.0];

/// One measured condition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeasuredMargin {
    /// The personalized controller's tracker.
    pub tracker: Tracker,
    /// What holds the wheel.
    pub hands: &'static str,
    /// Held speed, km/h.
    pub speed_kph: f64,
    /// The margins read off the measured loop.
    pub margins: StabilityMargins,
    /// Gain margins of at least 6 dB and a phase margin of at least 45 deg.
    pub meets_bar: bool,
}

/// Measures every (tracker, hand condition, speed) of the demo on `plant`, normal style, on
/// `config.threads` threads; rows in that order.
pub fn measure(
    config: &DemoConfig,
    plant: &PlantConfig,
    progress: &dyn Progress,
) -> Result<Vec<MeasuredMargin>, DemoError> {
    let trackers: &[Tracker] = if config.quick {
        &[Tracker::Pid]
    } else {
        &[Tracker::Pid, Tracker::Mpc]
    };
    let speeds: &[f64] = if config.quick {
        &QUICK_SPEEDS_KPH
    } else {
        &SPEEDS_KPH
    };
    let mut jobs = Vec::new();
    for &tracker in trackers {
        for hands in HandCondition::ALL {
            for &kph in speeds {
                jobs.push((tracker, hands, kph));
            }
        }
    }
    let style = Style::Normal;
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let results: std::sync::Mutex<Vec<Option<Result<MeasuredMargin, DemoError>>>> =
        std::sync::Mutex::new((0..jobs.len()).map(|_| None).collect());
    progress.begin("measured margins", jobs.len());
    std::thread::scope(|s| {
        for _ in 0..config.threads.max(1) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(&(tracker, hands, kph)) = jobs.get(i) else {
                    break;
                };
                let spec = LoopMarginSpec::standard(
                    plant.clone(),
                    hands,
                    StyleParams::typical(style),
                    kph / 3.6,
                );
                let mut make = || -> Box<dyn EpsController> {
                    tracker
                        .controller(plant, style)
                        .expect("the default calibration is valid")
                };
                let row = measure_loop_margins(&spec, &mut make)
                    .map(|m| MeasuredMargin {
                        tracker,
                        hands: hands.name(),
                        speed_kph: kph,
                        margins: m.margins,
                        meets_bar: m.margins.meets(MIN_GAIN_MARGIN_DB, MIN_PHASE_MARGIN_DEG),
                    })
                    .map_err(|e| {
                        DemoError::run(
                            format!("margins, {tracker:?}, hands {}, {kph} km/h", hands.name()),
                            e,
                        )
                    });
                results.lock().expect("no poisoned lock")[i] = Some(row);
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress.advance(n);
            });
        }
    });
    progress.end();
    results
        .into_inner()
        .expect("no poisoned lock")
        .into_iter()
        .map(|r| r.unwrap_or(Err(DemoError::Worker)))
        .collect()
}

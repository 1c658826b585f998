//! The controller with stepped sines added to its output: the loop broken at the assist command.

use crate::closed_loop::STEP_S;
use crate::controller::{EcuOutput, EcuSensors, EpsController};

/// One frequency of the stepped sine: on from `start_step` until the next segment's start,
/// recorded over `[record_from_step, record_from_step + record_steps)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Segment {
    pub(super) frequency_hz: f64,
    pub(super) start_step: u64,
    pub(super) record_from_step: u64,
    pub(super) record_steps: usize,
}

/// What one segment recorded.
#[derive(Debug, Clone, Default, PartialEq)]
pub(super) struct Record {
    /// The controller's command `y`.
    pub(super) command_nm: Vec<f64>,
    /// What the plant received, `u = y + d`.
    pub(super) applied_nm: Vec<f64>,
    /// The torsion-bar torque the controller read (the ECU's torque sensor).
    pub(super) torsion_bar_nm: Vec<f64>,
}

/// Wraps a controller: the plant receives `u = y + d`, with `y` the controller's command and
/// `d = A sin(2 pi f (t - t_start))` the current segment's sine (zero before the first).
pub(super) struct Injected<'a> {
    inner: &'a mut dyn EpsController,
    amplitude_nm: f64,
    segments: Vec<Segment>,
    /// Index of the segment in force, `None` before the first.
    current: Option<usize>,
    step: u64,
    pub(super) records: Vec<Record>,
}

impl<'a> Injected<'a> {
    pub(super) fn new(
        inner: &'a mut dyn EpsController,
        amplitude_nm: f64,
        segments: Vec<Segment>,
    ) -> Self {
        let records = segments
            .iter()
            .map(|s| Record {
                command_nm: Vec::with_capacity(s.record_steps),
                applied_nm: Vec::with_capacity(s.record_steps),
                torsion_bar_nm: Vec::with_capacity(s.record_steps),
            })
            .collect();
        Injected {
            inner,
            amplitude_nm,
            segments,
            current: None,
            step: 0,
            records,
        }
    }
}

impl EpsController for Injected<'_> {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn step(&mut self, sensors: &EcuSensors) -> EcuOutput {
        let next = self.current.map_or(0, |i| i + 1);
        if self
            .segments
            .get(next)
            .is_some_and(|s| self.step >= s.start_step)
        {
            self.current = Some(next);
        }
        let mut out = self.inner.step(sensors);
        let y = out.assist_torque_nm;
        if let Some(i) = self.current {
            let s = self.segments[i];
            let t = (self.step - s.start_step) as f64 * STEP_S;
            let d = self.amplitude_nm * (std::f64::consts::TAU * s.frequency_hz * t).sin();
            out.assist_torque_nm = y + d;
            let r = &mut self.records[i];
            if self.step >= s.record_from_step && r.command_nm.len() < s.record_steps {
                r.command_nm.push(y);
                r.applied_nm.push(y + d);
                r.torsion_bar_nm.push(sensors.torsion_bar_torque_nm);
            }
        }
        self.step += 1;
        out
    }

    fn target_feel(&self) -> Option<(&steerfeel_core::Calibration, steerfeel_core::Style)> {
        self.inner.target_feel()
    }
}

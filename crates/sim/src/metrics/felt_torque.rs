//! Metrics of the torque the driver feels, computed at the 1 kHz loop rate while the run goes on,
//! so they do not depend on the logging rate: the torsion-bar torque's ripple above 10 Hz, the
//! fastest change of the assist torque, and the peak torsion-bar torque. Definitions:
//! `docs/metrics.md`, "Felt torque".

use serde::Serialize;

use crate::metrics::target_feel::FeelErrorParts;

/// Corner frequency of the ripple high-pass, Hz (the definition: what is above the
/// driver's own steering bandwidth is buzz, not feel).
pub const RIPPLE_CORNER_HZ: f64 = 10.0;

/// Time from the start of the run before the ripple counts, s (the start-up transient of the
/// initial state and of the filter itself is not ripple).
pub const RIPPLE_SETTLE_S: f64 = 0.5;

/// The felt-torque metrics of one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FeltTorqueMetrics {
    /// RMS of the torsion-bar torque high-passed at [`RIPPLE_CORNER_HZ`] (second-order
    /// Butterworth), over the run after [`RIPPLE_SETTLE_S`], Nm.
    pub torque_ripple_rms_nm: f64,
    /// Largest |d(assist torque)/dt| between consecutive 1 ms steps, over the whole run, Nm/s.
    pub assist_rate_max_nm_per_s: f64,
    /// Largest |torsion-bar torque| over the whole run, Nm.
    pub peak_driver_torque_nm: f64,
    /// RMS of the torsion-bar torque minus the torque the controller's target feel prescribes for
    /// the motion achieved (the style's map inverse plus the designed hysteresis,
    /// [`crate::metrics::target_feel`]), after [`RIPPLE_SETTLE_S`], over the steps where the map
    /// prescribes one, Nm; `None` (left out of the JSON) for a controller without a target feel.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub feel_torque_error_rms_nm: Option<f64>,
    /// Where that error comes from ([`FeelErrorParts`]), each part's RMS over the same steps;
    /// `None` (left out of the JSON) for a controller without a target feel or without the
    /// intermediate signals.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub feel_error_split: Option<FeelErrorSplit>,
}

/// RMS of each part of the felt-torque error ([`FeelErrorParts`]), Nm. The parts sum to the error
/// step by step, so their RMS values do not add: each says how large that source is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FeelErrorSplit {
    /// What the controller misreads of the driver's intent, Nm.
    pub intended_rms_nm: f64,
    /// What the rendering between the map and the target intensity adds (the virtual wheel), Nm.
    pub rendering_rms_nm: f64,
    /// The vehicle and position loops' tracking error, as torque, Nm.
    pub tracking_rms_nm: f64,
}

/// Second-order Butterworth high-pass by the bilinear transform, pre-warped so its -3 dB point
/// is exactly at the corner; direct form II transposed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ButterworthHighPass {
    b0: f64,
    b1: f64,
    b2: f64,
    a1: f64,
    a2: f64,
    z1: f64,
    z2: f64,
}

impl ButterworthHighPass {
    /// A filter with corner `corner_hz` at sample period `dt_s` (`corner_hz < 0.5 / dt_s`).
    pub fn new(corner_hz: f64, dt_s: f64) -> Self {
        // Analog prototype s^2 / (s^2 + sqrt2 wc s + wc^2), s = K (z - 1)/(z + 1), K = 2/dt,
        // with wc pre-warped: wc = K tan(pi f_c dt).
        let k = 2.0 / dt_s;
        let wc = k * (std::f64::consts::PI * corner_hz * dt_s).tan();
        let sqrt2 = std::f64::consts::SQRT_2;
        let d = k * k + sqrt2 * wc * k + wc * wc;
        Self {
            b0: k * k / d,
            b1: -2.0 * k * k / d,
            b2: k * k / d,
            a1: (2.0 * wc * wc - 2.0 * k * k) / d,
            a2: (k * k - sqrt2 * wc * k + wc * wc) / d,
            z1: 0.0,
            z2: 0.0,
        }
    }

    /// Starts the filter in steady state on a constant input `x0` (its output is then zero).
    pub fn settled_on(mut self, x0: f64) -> Self {
        // Steady state of DF-II transposed for constant x with y = 0: z1 = -b0 x0, z2 = b2 x0.
        self.z1 = -self.b0 * x0;
        self.z2 = self.b2 * x0;
        self
    }

    /// One sample.
    pub fn update(&mut self, x: f64) -> f64 {
        let y = self.b0 * x + self.z1;
        self.z1 = self.b1 * x - self.a1 * y + self.z2;
        self.z2 = self.b2 * x - self.a2 * y;
        y
    }
}

/// Accumulates [`FeltTorqueMetrics`] one loop step at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeltTorqueMeter {
    dt_s: f64,
    high_pass: Option<ButterworthHighPass>,
    last_assist_nm: Option<f64>,
    sum_sq_nm2: f64,
    count: u64,
    rate_max_nm_per_s: f64,
    peak_nm: f64,
    feel_error_sum_sq_nm2: f64,
    feel_error_count: u64,
    has_target_feel: bool,
    /// Sums of squares of the error's parts (intended, rendering, tracking), Nm^2.
    split_sum_sq_nm2: [f64; 3],
    split_count: u64,
}

impl FeltTorqueMeter {
    /// A meter for samples `dt_s` apart (the loop period).
    pub fn new(dt_s: f64) -> Self {
        Self {
            dt_s,
            high_pass: None,
            last_assist_nm: None,
            sum_sq_nm2: 0.0,
            count: 0,
            rate_max_nm_per_s: 0.0,
            peak_nm: 0.0,
            feel_error_sum_sq_nm2: 0.0,
            feel_error_count: 0,
            has_target_feel: false,
            split_sum_sq_nm2: [0.0; 3],
            split_count: 0,
        }
    }

    /// One sample of the felt torque against the target feel's prescription (`None` where the map
    /// prescribes none), with the error's parts where they exist (`None` where the controller's
    /// intermediate signals are missing or the map has no torque for its target); from the first
    /// call on, the metrics carry the feel error. A step counts only with both or neither: the
    /// error and its split cover the same steps.
    pub fn record_feel(
        &mut self,
        time_s: f64,
        torsion_bar_torque_nm: f64,
        prescribed_nm: Option<f64>,
        parts: Option<FeelErrorParts>,
    ) {
        self.has_target_feel = true;
        let Some(p) = prescribed_nm else {
            return;
        };
        let e = torsion_bar_torque_nm - p;
        if time_s < RIPPLE_SETTLE_S || !e.is_finite() {
            return;
        }
        self.feel_error_sum_sq_nm2 += e * e;
        self.feel_error_count += 1;
        if let Some(parts) = parts {
            let [i, r, t] = &mut self.split_sum_sq_nm2;
            *i += parts.intended_nm * parts.intended_nm;
            *r += parts.rendering_nm * parts.rendering_nm;
            *t += parts.tracking_nm * parts.tracking_nm;
            self.split_count += 1;
        }
    }

    /// One sample at time `time_s` from the start of the run. Non-finite samples are skipped.
    pub fn record(&mut self, time_s: f64, torsion_bar_torque_nm: f64, assist_torque_nm: f64) {
        if torsion_bar_torque_nm.is_finite() {
            let hp = self.high_pass.get_or_insert_with(|| {
                ButterworthHighPass::new(RIPPLE_CORNER_HZ, self.dt_s)
                    .settled_on(torsion_bar_torque_nm)
            });
            let ripple = hp.update(torsion_bar_torque_nm);
            if time_s >= RIPPLE_SETTLE_S {
                self.sum_sq_nm2 += ripple * ripple;
                self.count += 1;
            }
            self.peak_nm = self.peak_nm.max(torsion_bar_torque_nm.abs());
        }
        if assist_torque_nm.is_finite() {
            if let Some(last) = self.last_assist_nm {
                let rate = (assist_torque_nm - last).abs() / self.dt_s;
                self.rate_max_nm_per_s = self.rate_max_nm_per_s.max(rate);
            }
            self.last_assist_nm = Some(assist_torque_nm);
        }
    }

    /// The metrics so far (the ripple is NaN before any sample after [`RIPPLE_SETTLE_S`]).
    pub fn metrics(&self) -> FeltTorqueMetrics {
        FeltTorqueMetrics {
            torque_ripple_rms_nm: if self.count == 0 {
                f64::NAN
            } else {
                (self.sum_sq_nm2 / self.count as f64).sqrt()
            },
            assist_rate_max_nm_per_s: self.rate_max_nm_per_s,
            peak_driver_torque_nm: self.peak_nm,
            feel_torque_error_rms_nm: (self.has_target_feel && self.feel_error_count > 0)
                .then(|| (self.feel_error_sum_sq_nm2 / self.feel_error_count as f64).sqrt()),
            // Only when every counted step had its parts: a split over fewer steps than the
            // error would not explain it.
            feel_error_split: (self.split_count > 0 && self.split_count == self.feel_error_count)
                .then(|| {
                    let rms = |sum: f64| (sum / self.split_count as f64).sqrt();
                    let [i, r, t] = self.split_sum_sq_nm2;
                    FeelErrorSplit {
                        intended_rms_nm: rms(i),
                        rendering_rms_nm: rms(r),
                        tracking_rms_nm: rms(t),
                    }
                }),
        }
    }
}

//! The longitudinal acceleration the recognizer's speed-choice features read: a filtered
//! derivative of the measured vehicle speed.
//!
//! The ECU has the wheel-speed-based vehicle speed on the bus, not an accelerometer the
//! recognizer can trust for this (a longitudinal accelerometer also reads the road's grade).
//! The derivative is taken as `(v - v_lp) / tau`, where `v_lp` is `v` through a first-order low
//! pass of time constant `tau`: on a speed ramp of slope `a` the low pass lags by `a tau`, so the
//! estimate is `a`, and on a step it is a decaying pulse rather than a spike. A second low pass of
//! the same `tau` smooths the result against the speed signal's resolution and noise. Both are
//! discretized exactly (`1 - exp(-dt / tau)`), so any sample rate gives the same response; a
//! sample whose time does not advance leaves the estimate unchanged.

/// Filtered derivative of the vehicle speed; see the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedDerivative {
    initialized: bool,
    last_time_s: f64,
    low_passed_speed_mps: f64,
    accel_mps2: f64,
    /// The smoothing factor, with the `dt` and time constant it was computed for. It is reused
    /// while `dt` stays within a millionth of that `dt` (a fixed-rate signal, whose time stamps
    /// differ in their last bits), so the exponential is evaluated about once per log; the
    /// factor is then off by at most a millionth of itself.
    cached_dt_s: f64,
    cached_time_constant_s: f64,
    cached_alpha: f64,
}

impl Default for SpeedDerivative {
    fn default() -> Self {
        Self::new()
    }
}

impl SpeedDerivative {
    /// Before the first sample.
    pub const fn new() -> Self {
        SpeedDerivative {
            initialized: false,
            last_time_s: 0.0,
            low_passed_speed_mps: 0.0,
            accel_mps2: 0.0,
            cached_dt_s: 0.0,
            cached_time_constant_s: 0.0,
            cached_alpha: 0.0,
        }
    }

    /// The estimate after the latest sample, m/s^2 (0 before the second sample).
    pub const fn accel_mps2(&self) -> f64 {
        self.accel_mps2
    }

    /// Feeds one finite sample and returns the estimate, m/s^2. `time_constant_s` must be
    /// positive (the configuration's validation checks it).
    #[inline]
    pub fn update(&mut self, time_s: f64, speed_mps: f64, time_constant_s: f64) -> f64 {
        if !self.initialized {
            self.initialized = true;
            self.last_time_s = time_s;
            self.low_passed_speed_mps = speed_mps;
            self.accel_mps2 = 0.0;
            return 0.0;
        }
        let dt = time_s - self.last_time_s;
        if dt <= 0.0 {
            return self.accel_mps2;
        }
        self.last_time_s = time_s;
        if libm::fabs(dt - self.cached_dt_s) > 1e-6 * dt
            || time_constant_s != self.cached_time_constant_s
        {
            self.cached_dt_s = dt;
            self.cached_time_constant_s = time_constant_s;
            self.cached_alpha = 1.0 - libm::exp(-dt / time_constant_s);
        }
        let alpha = self.cached_alpha;
        self.low_passed_speed_mps += alpha * (speed_mps - self.low_passed_speed_mps);
        let derivative = (speed_mps - self.low_passed_speed_mps) / time_constant_s;
        self.accel_mps2 += alpha * (derivative - self.accel_mps2);
        self.accel_mps2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp_estimate(rate_hz: f64) -> f64 {
        let mut d = SpeedDerivative::new();
        let dt = 1.0 / rate_hz;
        let mut a = 0.0;
        for i in 0..(10.0 * rate_hz) as usize {
            let t = i as f64 * dt;
            a = d.update(t, 10.0 + 2.0 * t, 0.5);
        }
        a
    }

    #[test]
    fn a_speed_ramp_reads_as_its_slope_at_any_sample_rate() {
        // 2 m/s^2 for 10 s: after twenty time constants the estimate is the slope, to the
        // discretization's bias (the low pass sees the sample it is updated with).
        for rate in [50.0, 100.0, 1000.0] {
            let a = ramp_estimate(rate);
            assert!((a - 2.0).abs() < 0.05, "{rate} Hz: {a}");
        }
        // The same filter at 50 and 1000 Hz agrees to a few percent.
        assert!((ramp_estimate(50.0) - ramp_estimate(1000.0)).abs() < 0.05);
    }

    #[test]
    fn constant_speed_reads_zero_and_time_that_does_not_advance_changes_nothing() {
        let mut d = SpeedDerivative::new();
        for i in 0..200 {
            d.update(i as f64 * 0.02, 25.0, 0.5);
        }
        assert!(d.accel_mps2().abs() < 1e-12);
        let before = d;
        assert_eq!(d.update(3.98, 40.0, 0.5), before.accel_mps2());
        assert_eq!(d, before);
    }
}

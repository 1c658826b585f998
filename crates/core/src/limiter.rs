//! The last stage: a pure limiter of the assist torque command. It takes the previous output and
//! returns the new one, clamped to the authority envelope, the magnitude limit and the rate limit,
//! plus which way it clipped. Nothing after it can change the torque.

use crate::error::CalibrationError;
use crate::validate::{check_fields, Fields};

/// Which way the output limiter clipped last step (for anti-windup).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LimitDirection {
    /// Not clipped.
    #[default]
    None,
    /// Clipped from above (more positive torque was wanted).
    Upper,
    /// Clipped from below.
    Lower,
}

/// Assist torque limits (the last stage, a pure limiter).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct TorqueLimits {
    /// Largest |assist torque| at the column, Nm.
    pub max_assist_nm: f64,
    /// Largest |d assist / dt|, Nm/s.
    pub max_rate_nm_per_s: f64,
    /// Rate at which the output ramps to zero on a fault and the authority ramps back after, Nm/s.
    pub fault_ramp_nm_per_s: f64,
}

impl Default for TorqueLimits {
    /// The plant's own saturation (4.5 Nm x 18:1) and 10 Nm per ms, well above what the shaped
    /// reference needs, so the loop does not slew-limit into a limit cycle.
    fn default() -> Self {
        Self {
            max_assist_nm: 81.0,
            max_rate_nm_per_s: 10_000.0,
            fault_ramp_nm_per_s: 50.0,
        }
    }
}

impl TorqueLimits {
    /// Checks every field; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        check_fields!(f, self, positive: max_assist_nm, max_rate_nm_per_s, fault_ramp_nm_per_s);
        if self.fault_ramp_nm_per_s > self.max_rate_nm_per_s {
            return Err(f.out_of_range("fault_ramp_nm_per_s"));
        }
        Ok(())
    }
}

/// Limits applied in one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepLimits {
    /// Largest |torque|, Nm (the smaller of the configured limit and the authority envelope).
    pub max_abs_nm: f64,
    /// Largest change from the previous output in this step, Nm.
    pub max_step_nm: f64,
}

/// Limits `command_nm` given the previous output `last_nm`. A non-finite command is treated as a
/// request to hold the previous output (and, if that exceeds the limits, to move it inside them).
pub fn limit(command_nm: f64, last_nm: f64, limits: &StepLimits) -> (f64, LimitDirection) {
    let max_abs = if limits.max_abs_nm.is_finite() {
        libm::fabs(limits.max_abs_nm)
    } else {
        0.0
    };
    let max_step = if limits.max_step_nm.is_finite() {
        libm::fabs(limits.max_step_nm)
    } else {
        0.0
    };
    let last = if last_nm.is_finite() { last_nm } else { 0.0 };
    let wanted = if command_nm.is_finite() {
        command_nm
    } else {
        last
    };
    let by_rate = wanted.clamp(last - max_step, last + max_step);
    let out = by_rate.clamp(-max_abs, max_abs);
    let dir = if wanted > out {
        LimitDirection::Upper
    } else if wanted < out {
        LimitDirection::Lower
    } else {
        LimitDirection::None
    };
    (out, dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: StepLimits = StepLimits {
        max_abs_nm: 10.0,
        max_step_nm: 1.0,
    };

    #[test]
    fn passes_inside_and_clips_at_every_limit() {
        assert_eq!(limit(3.5, 3.0, &L), (3.5, LimitDirection::None));
        assert_eq!(limit(9.0, 3.0, &L), (4.0, LimitDirection::Upper));
        assert_eq!(limit(-9.0, 3.0, &L), (2.0, LimitDirection::Lower));
        assert_eq!(limit(20.0, 9.5, &L), (10.0, LimitDirection::Upper));
        assert_eq!(limit(f64::NAN, 3.0, &L), (3.0, LimitDirection::None));
    }

    #[test]
    fn boundary_sweep_never_exceeds_limits() {
        let mut last = 0.0;
        let mut k = 0;
        while k < 4000 {
            let cmd = if (k / 100) % 2 == 0 { 50.0 } else { -50.0 } + (k % 7) as f64 * 0.01;
            let (out, _) = limit(cmd, last, &L);
            assert!(out.abs() <= 10.0 && (out - last).abs() <= 1.0 + 1e-12);
            last = out;
            k += 1;
        }
        // A shrinking envelope pulls a larger previous output inside at the rate limit.
        let (out, _) = limit(
            9.0,
            9.0,
            &StepLimits {
                max_abs_nm: 2.0,
                max_step_nm: 1.0,
            },
        );
        assert_eq!(out, 2.0);
    }
}

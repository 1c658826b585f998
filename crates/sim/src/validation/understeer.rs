//! The understeer gradient of a real car, fitted from a log, with a 95 % confidence interval.
//!
//! Two fits, because a gently driven log barely excites the car and each fit has its own bias:
//! - **Steady state.** The single-track steady state is `delta_sw / i_s = L r / v + K v r` (Gillespie,
//!   *Fundamentals of Vehicle Dynamics*, ch. 6, with `a_y = v r`). For samples above a speed floor,
//!   the steering angle minus the kinematic term, `delta_sw / i_s - L r / v`, is regressed on
//!   `[v r, 1, 1 / v, v]`: the first coefficient is the understeer gradient, the constant the
//!   angle-sensor offset, and the `1 / v` and `v` terms absorb what a yaw-rate bias `b` adds
//!   (`-L b / v - K v b`). The yaw-rate sensor's quantization noise `n` sits on both sides (in
//!   `L r / v` and in `v r`), which biases `K` by `-L var(n) / var(v r)`; the fit removes that
//!   bias for a uniform quantization step ([`YAW_RATE_STEP_RADPS`], `var(n) = step^2 / 12`) and
//!   reports it. This fit ignores the car's yaw lag behind the steering.
//! - **Dynamic replay.** The preset's car with its rear cornering stiffness set for each `K` of a
//!   grid is fed the log's speed and steering angle ([`super::replay_yaw_rate`], which fits the two
//!   sensor offsets for each car); the sum of squared yaw-rate errors profiles `K`. The interval is
//!   the profile-likelihood one, `SSE(K) - SSE_min <= 3.84 SSE_min / (n_eff - 3)`.
//!
//! Samples 20 ms apart are far from independent, so both intervals use an effective sample count
//! `n_eff = n / (1 + 2 sum_k (1 - k / B) rho_k)` from the residuals' autocorrelation `rho_k` over a
//! Bartlett window of `B` = 2 s (the residual autocorrelation of the RAV4 log has died out by then).
//! The steady-state interval uses the Newey-West covariance with the same window.

use super::{replay_with_prediction, ReplayError, ReplayLog};
use crate::vehicle::VehicleParams;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use steerfeel_core::SingleTrack;

/// Bartlett window of the autocorrelation-robust statistics.
const CORRELATION_WINDOW_S: f64 = 2.0;
/// Quantization step of the RAV4 log's yaw rate (docs/plant.md, "Sensor model"), 0.244 deg/s.
pub const YAW_RATE_STEP_RADPS: f64 = 0.244 * core::f64::consts::PI / 180.0;
/// Chi-square quantile, one degree of freedom, 95 %.
const CHI2_1DOF_95: f64 = 3.841_458_820_694_124;
/// Two-sided normal quantile, 95 %.
const NORMAL_95: f64 = 1.959_963_984_540_054;
/// Step of the dynamic fit's grid of understeer gradients.
const GRID_STEP_RAD_PER_MPS2: f64 = 0.000_25;
/// Most oversteering gradient the dynamic fit tries.
const GRID_MIN_RAD_PER_MPS2: f64 = -0.006;
/// Share of the largest gradient a positive rear stiffness allows, `m lr / (L Cf)`, that the grid
/// reaches (beyond it the rear axle would need an absurd stiffness).
const GRID_MAX_SHARE: f64 = 0.9;

/// One fit of the understeer gradient.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct UndersteerFit {
    /// Best estimate.
    pub gradient_rad_per_mps2: f64,
    /// Lower end of the 95 % confidence interval.
    pub ci95_low_rad_per_mps2: f64,
    /// Upper end of the 95 % confidence interval.
    pub ci95_high_rad_per_mps2: f64,
    /// Whether the interval ran into the end of the grid of gradients tried (the dynamic fit
    /// only); the interval is then wider than reported on that side.
    pub ci95_clipped_by_grid: bool,
    /// Samples used.
    pub samples: usize,
    /// Effective number of independent samples (see the module docs).
    pub effective_samples: f64,
    /// RMS of the residual (rad of road-wheel angle for the steady-state fit, rad/s of yaw rate
    /// for the dynamic one).
    pub residual_rms: f64,
}

impl UndersteerFit {
    /// Whether `gradient` lies inside the 95 % interval.
    pub fn contains(&self, gradient_rad_per_mps2: f64) -> bool {
        (self.ci95_low_rad_per_mps2..=self.ci95_high_rad_per_mps2).contains(&gradient_rad_per_mps2)
    }
}

/// Both fits beside the preset's own gradient.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct UndersteerFits {
    /// The preset compared.
    pub vehicle: String,
    /// The preset's understeer gradient.
    pub preset_gradient_rad_per_mps2: f64,
    /// Lower speed bound of the steady-state fit.
    pub min_speed_mps: f64,
    /// RMS of `v r` over the steady-state fit's samples: how hard the log excites the car.
    pub lateral_accel_rms_mps2: f64,
    /// Bias of the plain steady-state regression from the yaw-rate quantization,
    /// `-L (step^2 / 12) / var(v r)`, which [`UndersteerFits::steady_state`] has removed.
    pub steady_state_quantization_bias_rad_per_mps2: f64,
    /// Steady-state regression.
    pub steady_state: UndersteerFit,
    /// Dynamic replay.
    pub dynamic: UndersteerFit,
}

/// Why a fit could not be made.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum UndersteerFitError {
    /// The replay refused the log.
    #[error(transparent)]
    Replay(#[from] ReplayError),
    /// Too few samples above the speed floor for the regression.
    #[error(
        "only {found} samples at or above {min_speed_mps} m/s; the fit needs at least {needed}"
    )]
    TooFewSamples {
        /// Samples found.
        found: usize,
        /// Samples needed.
        needed: usize,
        /// The speed floor.
        min_speed_mps: f64,
    },
    /// The regressors do not vary enough to separate the terms (for example constant speed).
    #[error("the log does not excite the car enough to separate the understeer gradient from the sensor offsets")]
    Singular,
}

/// Fits the understeer gradient of `vehicle`'s car from `log`, using samples at or above
/// `min_speed_mps` for the steady-state fit (the dynamic one replays the whole log).
pub fn fit_understeer_gradient(
    vehicle: &VehicleParams,
    log: &ReplayLog,
    min_speed_mps: f64,
) -> Result<UndersteerFits, UndersteerFitError> {
    // The replay checks the log (lengths, finite values, increasing time).
    let (_, _) = replay_with_prediction(vehicle, log)?;
    let window = correlation_window_samples(log);
    let (steady_state, steady_state_quantization_bias_rad_per_mps2, lateral_accel_rms_mps2) =
        steady_state_fit(vehicle, log, min_speed_mps, window)?;
    let dynamic = dynamic_fit(vehicle, log, window)?;
    Ok(UndersteerFits {
        vehicle: vehicle.name.clone(),
        preset_gradient_rad_per_mps2: vehicle.understeer_gradient_rad_per_mps2(),
        min_speed_mps,
        lateral_accel_rms_mps2,
        steady_state_quantization_bias_rad_per_mps2,
        steady_state,
        dynamic,
    })
}

fn correlation_window_samples(log: &ReplayLog) -> usize {
    let n = log.time_s.len();
    let span = log.time_s[n - 1] - log.time_s[0];
    let dt = span / (n - 1) as f64;
    ((CORRELATION_WINDOW_S / dt).round() as usize).clamp(1, n / 4)
}

/// Autocorrelation of `x` (about its mean) at `lag`.
fn autocorrelation(x: &[f64], lag: usize) -> f64 {
    let n = x.len();
    let m = x.iter().sum::<f64>() / n as f64;
    let var: f64 = x.iter().map(|v| (v - m) * (v - m)).sum();
    if var <= 0.0 || lag >= n {
        return 0.0;
    }
    let cov: f64 = (0..n - lag).map(|i| (x[i] - m) * (x[i + lag] - m)).sum();
    cov / var
}

/// `n / (1 + 2 sum_{k=1}^{B} (1 - k/B) rho_k)`, at most `n` and at least 1.
fn effective_samples(residuals: &[f64], window: usize) -> f64 {
    let mut inflation = 1.0;
    for k in 1..=window {
        let w = 1.0 - k as f64 / (window as f64 + 1.0);
        inflation += 2.0 * w * autocorrelation(residuals, k);
    }
    let n = residuals.len() as f64;
    (n / inflation.max(1.0)).clamp(1.0, n)
}

fn steady_state_fit(
    vehicle: &VehicleParams,
    log: &ReplayLog,
    min_speed_mps: f64,
    window: usize,
) -> Result<(UndersteerFit, f64, f64), UndersteerFitError> {
    const COLUMNS: usize = 4;
    let rows: Vec<usize> = (0..log.time_s.len())
        .filter(|&i| log.speed_mps[i] >= min_speed_mps)
        .collect();
    let needed = 10 * COLUMNS;
    if rows.len() < needed {
        return Err(UndersteerFitError::TooFewSamples {
            found: rows.len(),
            needed,
            min_speed_mps,
        });
    }
    let n = rows.len();
    let x = DMatrix::from_fn(n, COLUMNS, |row, col| {
        let i = rows[row];
        let (v, r) = (log.speed_mps[i], log.yaw_rate_radps[i]);
        match col {
            0 => v * r,
            1 => 1.0,
            2 => 1.0 / v,
            _ => v,
        }
    });
    let wheelbase_m = vehicle.wheelbase_m();
    let y = DVector::from_fn(n, |row, _| {
        let i = rows[row];
        let (v, r) = (log.speed_mps[i], log.yaw_rate_radps[i]);
        log.steering_wheel_angle_rad[i] / vehicle.steering_ratio - wheelbase_m * r / v
    });
    let xtx = x.transpose() * &x;
    let xtx_inv = xtx.try_inverse().ok_or(UndersteerFitError::Singular)?;
    let beta = &xtx_inv * x.transpose() * &y;
    let resid: Vec<f64> = (&y - &x * &beta).iter().copied().collect();
    // Newey-West covariance: (X'X)^-1 S (X'X)^-1, S = sum of Bartlett-weighted lagged products.
    let mut s = DMatrix::<f64>::zeros(COLUMNS, COLUMNS);
    for lag in 0..=window {
        let w = 1.0 - lag as f64 / (window as f64 + 1.0);
        let mut g = DMatrix::<f64>::zeros(COLUMNS, COLUMNS);
        for t in lag..n {
            let xt = x.row(t).transpose() * resid[t];
            let xs = x.row(t - lag) * resid[t - lag];
            g += xt * xs;
        }
        if lag == 0 {
            s += g;
        } else {
            s += (&g + g.transpose()) * w;
        }
    }
    let cov = &xtx_inv * s * &xtx_inv;
    let half = NORMAL_95 * cov[(0, 0)].max(0.0).sqrt();
    let ay = x.column(0);
    let ay_rms = (ay.iter().map(|a| a * a).sum::<f64>() / n as f64).sqrt();
    let ay_mean = ay.iter().sum::<f64>() / n as f64;
    let ay_var = ay.iter().map(|a| (a - ay_mean).powi(2)).sum::<f64>() / n as f64;
    let quantization_bias = -wheelbase_m * YAW_RATE_STEP_RADPS * YAW_RATE_STEP_RADPS
        / 12.0
        / ay_var.max(f64::MIN_POSITIVE);
    let k = beta[0] - quantization_bias;
    let rms = (resid.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt();
    Ok((
        UndersteerFit {
            gradient_rad_per_mps2: k,
            ci95_low_rad_per_mps2: k - half,
            ci95_high_rad_per_mps2: k + half,
            ci95_clipped_by_grid: false,
            samples: n,
            effective_samples: effective_samples(&resid, window),
            residual_rms: rms,
        },
        quantization_bias,
        ay_rms,
    ))
}

/// The preset with its rear cornering stiffness set so that its understeer gradient is `k`:
/// `K = m/L (lr/Cf - lf/Cr)` gives `Cr = lf / (lr/Cf - K L/m)`.
fn with_gradient(vehicle: &VehicleParams, k: f64) -> VehicleParams {
    let mut v = vehicle.clone();
    let (m, l) = (v.mass_kg, v.wheelbase_m());
    let denom = v.cg_to_rear_axle_m / v.front_cornering_stiffness_n_per_rad - k * l / m;
    v.rear_cornering_stiffness_n_per_rad = v.cg_to_front_axle_m / denom;
    v
}

fn dynamic_fit(
    vehicle: &VehicleParams,
    log: &ReplayLog,
    window: usize,
) -> Result<UndersteerFit, UndersteerFitError> {
    let k_max = GRID_MAX_SHARE * vehicle.mass_kg * vehicle.cg_to_rear_axle_m
        / (vehicle.wheelbase_m() * vehicle.front_cornering_stiffness_n_per_rad);
    let steps = ((k_max - GRID_MIN_RAD_PER_MPS2) / GRID_STEP_RAD_PER_MPS2).floor() as usize;
    let mut grid = Vec::with_capacity(steps + 1);
    for j in 0..=steps {
        let k = GRID_MIN_RAD_PER_MPS2 + j as f64 * GRID_STEP_RAD_PER_MPS2;
        let (_, pred) = replay_with_prediction(&with_gradient(vehicle, k), log)?;
        let sse: f64 = pred
            .iter()
            .zip(&log.yaw_rate_radps)
            .map(|(p, m)| (m - p) * (m - p))
            .sum();
        grid.push((k, sse));
    }
    let (j_min, &(k_grid, sse_grid)) = grid
        .iter()
        .enumerate()
        .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
        .expect("the grid has at least one point");
    // Refine the minimum with the parabola through it and its neighbours.
    let (k_best, sse_min) = if j_min > 0 && j_min + 1 < grid.len() {
        let (k0, s0) = grid[j_min - 1];
        let (k2, s2) = grid[j_min + 1];
        let curvature = s0 - 2.0 * sse_grid + s2;
        if curvature > 0.0 {
            let shift = 0.5 * (s0 - s2) / curvature;
            let k = k_grid + shift * GRID_STEP_RAD_PER_MPS2;
            let sse = sse_grid - 0.25 * (s0 - s2) * shift;
            debug_assert!((k0..=k2).contains(&k));
            (k, sse.min(sse_grid))
        } else {
            (k_grid, sse_grid)
        }
    } else {
        (k_grid, sse_grid)
    };
    let (_, pred) = replay_with_prediction(&with_gradient(vehicle, k_best), log)?;
    let resid: Vec<f64> = pred
        .iter()
        .zip(&log.yaw_rate_radps)
        .map(|(p, m)| m - p)
        .collect();
    let n = resid.len();
    let n_eff = effective_samples(&resid, window);
    // Three parameters: the gradient and the replay's two sensor offsets.
    let threshold = sse_min + CHI2_1DOF_95 * sse_min / (n_eff - 3.0).max(1.0);
    let crossing = |range: &mut dyn Iterator<Item = usize>| -> Option<f64> {
        let mut prev = j_min;
        for j in range {
            let (k, s) = grid[j];
            if s > threshold {
                let (kp, sp) = grid[prev];
                return Some(kp + (threshold - sp) / (s - sp) * (k - kp));
            }
            prev = j;
        }
        None
    };
    let low = crossing(&mut (0..j_min).rev());
    let high = crossing(&mut (j_min + 1..grid.len()));
    Ok(UndersteerFit {
        gradient_rad_per_mps2: k_best,
        ci95_low_rad_per_mps2: low.unwrap_or(grid[0].0),
        ci95_high_rad_per_mps2: high.unwrap_or(grid[grid.len() - 1].0),
        ci95_clipped_by_grid: low.is_none() || high.is_none(),
        samples: n,
        effective_samples: n_eff,
        residual_rms: (sse_min / n as f64).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn with_gradient_sets_the_gradient() {
        let v = VehicleParams::rav4_2017();
        for k in [-0.002, 0.0, 0.001, 0.004] {
            let g = with_gradient(&v, k).understeer_gradient_rad_per_mps2();
            assert!((g - k).abs() < 1e-12, "{k} -> {g}");
        }
    }

    #[test]
    fn white_noise_has_all_its_samples_and_a_random_walk_few() {
        // A deterministic pseudo-random sequence (no dependency on the driver's noise module).
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let white: Vec<f64> = (0..4000).map(|_| next()).collect();
        let n_white = effective_samples(&white, 100);
        assert!(n_white > 2500.0, "{n_white}");
        // AR(1) with rho 0.9: n_eff ~ n (1 - rho) / (1 + rho) = n / 19 for a long window.
        let mut x = 0.0;
        let ar: Vec<f64> = (0..4000)
            .map(|_| {
                x = 0.9 * x + next();
                x
            })
            .collect();
        let n_ar = effective_samples(&ar, 100);
        assert!((100.0..400.0).contains(&n_ar), "{n_ar}");
    }
}

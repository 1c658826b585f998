//! What a driver model may know about the car before it drives: geometry and steady-state gain.

use serde::Serialize;

/// Vehicle facts a driver model (and a scenario builder) may use. A human learns these by
/// driving the car; the models use them to scale their gains and to size steering profiles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DriverContext {
    /// Wheelbase L.
    pub wheelbase_m: f64,
    /// Overall steering ratio i_s (steering-wheel angle / road-wheel angle).
    pub steering_ratio: f64,
    /// Understeer gradient K, rad of road-wheel angle per m/s^2 (negative when oversteering).
    pub understeer_gradient_rad_per_mps2: f64,
    /// Overall vehicle width (for lane keeping and cone tracks).
    pub vehicle_width_m: f64,
    /// Period at which the runner calls [`crate::driver::Driver::step`]; fixes the length of the
    /// reaction-delay buffers.
    pub step_s: f64,
}

impl DriverContext {
    /// The `paper` preset (Guan et al. 2025, Table 3, axle distances swapped; the plant contract,
    /// `docs/plant-contract.md`): L = 2.70 m, i_s = 16,
    /// K = m/L (lr/Cf - lf/Cr) with m 1800 kg, lf 1.02 m, lr 1.68 m, Cf 68 000, Cr 64 000 N/rad,
    /// width 1.85 m (a mid-size car; the paper gives none), stepped at 1 kHz.
    pub fn paper_defaults() -> DriverContext {
        let (m, lf, lr, cf, cr) = (1800.0, 1.02, 1.68, 68_000.0, 64_000.0);
        let l = lf + lr;
        DriverContext {
            wheelbase_m: l,
            steering_ratio: 16.0,
            understeer_gradient_rad_per_mps2: m / l * (lr / cf - lf / cr),
            vehicle_width_m: 1.85,
            step_s: 1e-3,
        }
    }

    /// Steady-state steering-wheel angle per m/s^2 of lateral acceleration at `speed_mps`
    /// (linear single-track model): i_s (L / v^2 + K). Infinite at standstill.
    pub fn steering_wheel_angle_per_lateral_accel(&self, speed_mps: f64) -> f64 {
        self.steering_ratio
            * (self.wheelbase_m / (speed_mps * speed_mps) + self.understeer_gradient_rad_per_mps2)
    }
}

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
    /// How far the car's path (its lateral acceleration) lags the road-wheel angle.
    pub path_lag: PathLag,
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
            path_lag: PathLag::single_track(m, lf, lr, cf, cr, 1536.7),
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

/// The low-frequency lag of the lateral acceleration (the curvature of the car's path) behind the
/// road-wheel angle in the linear single-track model. With `C = Cf + Cr`, `D = Cf lf - Cr lr`,
/// `E = Cf lf^2 + Cr lr^2`, the lateral acceleration is
/// `a_y / delta = G (1 + (lr / u) s + Iz / (Cr L) s^2) / (1 + A1 s + A2 s^2)` with
/// `A1 = u (m E + C Iz) / (Cf Cr L^2 - m u^2 D)`, so its equivalent time lag is
/// `A1 - lr / u` (0.114 s at 60 km/h and 0.154 s at 100 km/h for the `paper` preset, against
/// 0.110 and 0.164 s read off the phase at 2.5 rad/s). A driver knows it as how late the car
/// answers the wheel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathLag {
    /// `m E + C Iz`.
    pub numerator: f64,
    /// `Cf Cr L^2`.
    pub constant: f64,
    /// `m D` (negative for an understeering car).
    pub speed_term: f64,
    /// CG to rear axle `lr`.
    pub cg_to_rear_axle_m: f64,
}

impl PathLag {
    /// From the single-track parameters: mass, CG to front and rear axle, front and rear axle
    /// cornering stiffness, yaw inertia.
    pub fn single_track(mass: f64, lf: f64, lr: f64, cf: f64, cr: f64, iz: f64) -> PathLag {
        let (c, d, e, l) = (
            cf + cr,
            cf * lf - cr * lr,
            cf * lf * lf + cr * lr * lr,
            lf + lr,
        );
        PathLag {
            numerator: mass * e + c * iz,
            constant: cf * cr * l * l,
            speed_term: mass * d,
            cg_to_rear_axle_m: lr,
        }
    }

    /// The lag at `speed_mps`, never negative; 0 at standstill and above an oversteering car's
    /// critical speed.
    pub fn lag_s(&self, speed_mps: f64) -> f64 {
        let u = speed_mps;
        let den = self.constant - self.speed_term * u * u;
        if !(u > 0.5 && den > 0.0) {
            return 0.0;
        }
        (u * self.numerator / den - self.cg_to_rear_axle_m / u).max(0.0)
    }
}

//! The linear single-track (bicycle) model's steady-state figures, written once for every set of
//! vehicle parameters in the workspace: the controller designer's [`crate::VehicleParameters`], the
//! MPC's prediction model and the simulator's plant all implement [`SingleTrack`] by naming their
//! five parameters, and get the same wheelbase, axle loads, understeer gradient and gains.
//!
//! Steady-state cornering of the linear single-track model (e.g. Gillespie, *Fundamentals of
//! Vehicle Dynamics*, ch. 6): `delta = L/R + K a_y` with the understeer gradient
//! `K = m/L (l_r/C_f - l_f/C_r)`, hence the yaw-rate gain `r/delta = v/(L + K v^2)` and the
//! lateral-acceleration gain `a_y/delta = v^2/(L + K v^2)`.

/// Standard gravity g_n, m/s^2 (ISO 80000-3; the one constant every crate uses).
pub const GRAVITY_MPS2: f64 = 9.806_65;

/// A vehicle described by the five parameters of the linear single-track model. Implementors name
/// the parameters; every derived figure is provided.
pub trait SingleTrack {
    /// Vehicle mass, kg.
    fn mass_kg(&self) -> f64;
    /// Centre of gravity to front axle, m.
    fn cg_to_front_axle_m(&self) -> f64;
    /// Centre of gravity to rear axle, m.
    fn cg_to_rear_axle_m(&self) -> f64;
    /// Front axle cornering stiffness (both tires), N/rad.
    fn front_cornering_stiffness_n_per_rad(&self) -> f64;
    /// Rear axle cornering stiffness (both tires), N/rad.
    fn rear_cornering_stiffness_n_per_rad(&self) -> f64;

    /// Wheelbase L, m.
    fn wheelbase_m(&self) -> f64 {
        self.cg_to_front_axle_m() + self.cg_to_rear_axle_m()
    }

    /// Static front axle load m g l_r / L, N.
    fn front_axle_load_n(&self) -> f64 {
        self.mass_kg() * GRAVITY_MPS2 * self.cg_to_rear_axle_m() / self.wheelbase_m()
    }

    /// Static rear axle load m g l_f / L, N.
    fn rear_axle_load_n(&self) -> f64 {
        self.mass_kg() * GRAVITY_MPS2 * self.cg_to_front_axle_m() / self.wheelbase_m()
    }

    /// Understeer gradient K = m/L (l_r/C_f - l_f/C_r), rad of road-wheel angle per m/s^2;
    /// negative means oversteer.
    fn understeer_gradient_rad_per_mps2(&self) -> f64 {
        self.mass_kg() / self.wheelbase_m()
            * (self.cg_to_rear_axle_m() / self.front_cornering_stiffness_n_per_rad()
                - self.cg_to_front_axle_m() / self.rear_cornering_stiffness_n_per_rad())
    }

    /// Understeer gradient in deg/g.
    fn understeer_gradient_deg_per_g(&self) -> f64 {
        self.understeer_gradient_rad_per_mps2() * (180.0 / core::f64::consts::PI) * GRAVITY_MPS2
    }

    /// Characteristic speed sqrt(L/K), where the yaw-rate gain peaks (understeering cars only), m/s.
    fn characteristic_speed_mps(&self) -> Option<f64> {
        let k = self.understeer_gradient_rad_per_mps2();
        (k > 0.0).then(|| libm::sqrt(self.wheelbase_m() / k))
    }

    /// Critical speed sqrt(-L/K), above which the car is unstable (oversteering cars only), m/s.
    fn critical_speed_mps(&self) -> Option<f64> {
        let k = self.understeer_gradient_rad_per_mps2();
        (k < 0.0).then(|| libm::sqrt(-self.wheelbase_m() / k))
    }

    /// Steady-state yaw-rate gain r/delta per road-wheel angle, v/(L + K v^2), 1/s. Beyond the
    /// critical speed of an oversteering car there is no steady state and the value is meaningless.
    fn yaw_rate_gain_per_s(&self, speed_mps: f64) -> f64 {
        speed_mps
            / (self.wheelbase_m() + self.understeer_gradient_rad_per_mps2() * speed_mps * speed_mps)
    }

    /// Steady-state lateral-acceleration gain a_y/delta per road-wheel angle, v^2/(L + K v^2),
    /// m/s^2 per rad (same caveat as [`SingleTrack::yaw_rate_gain_per_s`]).
    fn lateral_accel_gain_mps2_per_rad(&self, speed_mps: f64) -> f64 {
        let v2 = speed_mps * speed_mps;
        v2 / (self.wheelbase_m() + self.understeer_gradient_rad_per_mps2() * v2)
    }
}

/// Implements [`SingleTrack`] for a struct whose fields are named like the trait's five parameter
/// methods (`mass_kg`, `cg_to_front_axle_m`, ...), as every parameter set in the workspace is.
#[macro_export]
macro_rules! impl_single_track {
    ($type:ty) => {
        impl $crate::SingleTrack for $type {
            fn mass_kg(&self) -> f64 {
                self.mass_kg
            }
            fn cg_to_front_axle_m(&self) -> f64 {
                self.cg_to_front_axle_m
            }
            fn cg_to_rear_axle_m(&self) -> f64 {
                self.cg_to_rear_axle_m
            }
            fn front_cornering_stiffness_n_per_rad(&self) -> f64 {
                self.front_cornering_stiffness_n_per_rad
            }
            fn rear_cornering_stiffness_n_per_rad(&self) -> f64 {
                self.rear_cornering_stiffness_n_per_rad
            }
        }
    };
}

//! The MPC's prediction model: the column-EPS steering system of the plant contract, linearized at a
//! speed, in continuous time.
//!
//! State `x = [theta_sw, omega_sw, theta_c, omega_c]` (rad, rad/s, at the column), input the assist
//! torque at the column (Nm), disturbances `w = [T_hand, T_col]`: the driver's hand torque on the
//! steering wheel and a lumped torque on the lower column (both Nm).
//!
//! What is linearized, and how:
//! - the road load becomes a column stiffness `K_rack(v)` from the steady-state aligning torque of a
//!   linear single-track car plus the jacking torque, plus the standstill tire twist faded out with
//!   speed (see [`SteeringModel::rack_stiffness_nm_per_rad`]); optionally it saturates at the
//!   tire's peak, the difference being handed to the tracker as a known torque
//!   ([`SteeringModel::road_load_excess_nm`]);
//! - the Coulomb friction `1 Nm * tanh(omega_c / 0.02)` has no useful linearization (its slope at zero
//!   is 50 Nm s/rad, its effect a bounded offset), so it is left out unless an equivalent damping is set;
//! - the 1 ms motor lag is left out: the MPC samples at 5 ms and its first interval is the 1 ms control
//!   period, over which a 1 ms lag changes the delivered torque by about as much as the rate limit.

use nalgebra::{Matrix4, Matrix4x2, Vector4};
use serde::{Deserialize, Serialize};

use crate::error::MpcError;

/// Standard gravity (m/s^2).
const GRAVITY_MPS2: f64 = 9.81;

/// Physical parameters of the steering system and the vehicle, in SI units, torques and angles at the
/// column unless the name says otherwise.
///
/// `Default` is the plant contract (`docs/plant-contract.md`, the `paper` vehicle preset): Table 3 of Guan et
/// al. (2025) with the two axle distances swapped so that the car understeers (3.3 deg/g).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SteeringModel {
    /// Steering-wheel inertia J_sw (kg m^2).
    pub steering_wheel_inertia_kg_m2: f64,
    /// Steering-wheel viscous damping c_sw (Nm s/rad).
    pub steering_wheel_damping_nm_s_per_rad: f64,
    /// Torsion-bar stiffness k_tb (Nm/rad).
    pub torsion_bar_stiffness_nm_per_rad: f64,
    /// Torsion-bar damping c_tb (Nm s/rad).
    pub torsion_bar_damping_nm_s_per_rad: f64,
    /// Lower-column inertia J_c: column, worm, reflected motor, rack and road wheels (kg m^2).
    pub column_inertia_kg_m2: f64,
    /// Lower-column viscous damping c_c (Nm s/rad).
    pub column_damping_nm_s_per_rad: f64,
    /// Extra damping standing in for the Coulomb friction (Nm s/rad); 0 leaves friction out.
    pub friction_equivalent_damping_nm_s_per_rad: f64,
    /// Overall steering ratio i_s, steering-wheel angle over road-wheel angle (-).
    pub steering_ratio: f64,
    /// Vehicle mass (kg).
    pub mass_kg: f64,
    /// Distance from the centre of gravity to the front axle (m).
    pub cg_to_front_axle_m: f64,
    /// Distance from the centre of gravity to the rear axle (m).
    pub cg_to_rear_axle_m: f64,
    /// Front-axle cornering stiffness, both tires (N/rad).
    pub front_cornering_stiffness_n_per_rad: f64,
    /// Rear-axle cornering stiffness, both tires (N/rad).
    pub rear_cornering_stiffness_n_per_rad: f64,
    /// Pneumatic trail at zero slip, t_p0 (m).
    pub pneumatic_trail_m: f64,
    /// Mechanical (caster) trail, t_m (m).
    pub mechanical_trail_m: f64,
    /// Jacking lever d_jack: kingpin torque per front-axle load per road-wheel angle (m/rad).
    pub jacking_lever_m_per_rad: f64,
    /// Standstill torsional stiffness of one tire about its kingpin (Nm/rad, at the road wheel).
    pub tire_twist_stiffness_per_wheel_nm_per_rad: f64,
    /// Speed at which the tire-twist stiffness has faded out (m/s). The twist relaxes over about 0.3 m
    /// of rolling, so above 2 m/s it is gone within the 0.1 s horizon.
    pub tire_twist_fade_speed_mps: f64,
    /// Lever of the standstill twist torque's saturation (m): each tire saturates at
    /// mu (Fz_f / 2) r (2/3), the torque of a uniformly loaded contact patch of radius r.
    pub tire_twist_radius_m: f64,
    /// Road friction the road load saturates on. `None` keeps the road load linear (`K_rack(v)`
    /// theta); `Some(mu)` makes it `T_max tanh(K_rack theta / T_max)` with the peak `T_max(v)` of
    /// [`SteeringModel::road_load_limit_nm`], and the tracker feeds the difference to the linear
    /// model, at the current column angle, to the prediction and the observer as a known column
    /// torque, so the tire's saturation is not left to the disturbance estimate.
    pub road_friction_mu: Option<f64>,
}

impl Default for SteeringModel {
    fn default() -> Self {
        Self {
            steering_wheel_inertia_kg_m2: 0.04,
            steering_wheel_damping_nm_s_per_rad: 0.02,
            torsion_bar_stiffness_nm_per_rad: 143.0,
            torsion_bar_damping_nm_s_per_rad: 0.05,
            // column 0.005 + motor 4.5e-4 * 18^2 through the worm + two road wheels 1.2 / 16^2.
            column_inertia_kg_m2: 0.005 + 4.5e-4 * 18.0 * 18.0 + 2.0 * 1.2 / (16.0 * 16.0),
            column_damping_nm_s_per_rad: 0.6,
            friction_equivalent_damping_nm_s_per_rad: 0.0,
            steering_ratio: 16.0,
            mass_kg: 1800.0,
            cg_to_front_axle_m: 1.02,
            cg_to_rear_axle_m: 1.68,
            front_cornering_stiffness_n_per_rad: 68_000.0,
            rear_cornering_stiffness_n_per_rad: 64_000.0,
            pneumatic_trail_m: 0.04,
            mechanical_trail_m: 0.02,
            jacking_lever_m_per_rad: 0.008,
            tire_twist_stiffness_per_wheel_nm_per_rad: 5000.0,
            tire_twist_fade_speed_mps: 2.0,
            tire_twist_radius_m: 0.065,
            road_friction_mu: None,
        }
    }
}

/// Continuous-time linear model `dx/dt = A x + B u + E w` at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousModel {
    /// State matrix.
    pub a: Matrix4<f64>,
    /// Assist-torque input column.
    pub b: Vector4<f64>,
    /// Disturbance columns: hand torque, lumped column torque.
    pub e: Matrix4x2<f64>,
}

impl SteeringModel {
    /// Checks every parameter; the error names the first bad field.
    pub fn validate(&self) -> Result<(), MpcError> {
        let positive = [
            (
                "steering_wheel_inertia_kg_m2",
                self.steering_wheel_inertia_kg_m2,
            ),
            (
                "torsion_bar_stiffness_nm_per_rad",
                self.torsion_bar_stiffness_nm_per_rad,
            ),
            ("column_inertia_kg_m2", self.column_inertia_kg_m2),
            ("steering_ratio", self.steering_ratio),
            ("mass_kg", self.mass_kg),
            ("cg_to_front_axle_m", self.cg_to_front_axle_m),
            ("cg_to_rear_axle_m", self.cg_to_rear_axle_m),
            (
                "front_cornering_stiffness_n_per_rad",
                self.front_cornering_stiffness_n_per_rad,
            ),
            (
                "rear_cornering_stiffness_n_per_rad",
                self.rear_cornering_stiffness_n_per_rad,
            ),
            ("tire_twist_fade_speed_mps", self.tire_twist_fade_speed_mps),
            ("tire_twist_radius_m", self.tire_twist_radius_m),
            ("road_friction_mu", self.road_friction_mu.unwrap_or(1.0)),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(MpcError::InvalidModel {
                    field,
                    reason: "must be finite and > 0",
                });
            }
        }
        let non_negative = [
            (
                "steering_wheel_damping_nm_s_per_rad",
                self.steering_wheel_damping_nm_s_per_rad,
            ),
            (
                "torsion_bar_damping_nm_s_per_rad",
                self.torsion_bar_damping_nm_s_per_rad,
            ),
            (
                "column_damping_nm_s_per_rad",
                self.column_damping_nm_s_per_rad,
            ),
            (
                "friction_equivalent_damping_nm_s_per_rad",
                self.friction_equivalent_damping_nm_s_per_rad,
            ),
            ("pneumatic_trail_m", self.pneumatic_trail_m),
            ("mechanical_trail_m", self.mechanical_trail_m),
            ("jacking_lever_m_per_rad", self.jacking_lever_m_per_rad),
            (
                "tire_twist_stiffness_per_wheel_nm_per_rad",
                self.tire_twist_stiffness_per_wheel_nm_per_rad,
            ),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(MpcError::InvalidModel {
                    field,
                    reason: "must be finite and >= 0",
                });
            }
        }
        Ok(())
    }

    /// Wheelbase L (m).
    pub fn wheelbase_m(&self) -> f64 {
        self.cg_to_front_axle_m + self.cg_to_rear_axle_m
    }

    /// Understeer gradient K = m/L (lr/Cf - lf/Cr) (rad per m/s^2); negative means oversteer.
    pub fn understeer_gradient_rad_per_mps2(&self) -> f64 {
        self.mass_kg / self.wheelbase_m()
            * (self.cg_to_rear_axle_m / self.front_cornering_stiffness_n_per_rad
                - self.cg_to_front_axle_m / self.rear_cornering_stiffness_n_per_rad)
    }

    /// Static front-axle load m g lr / L (N).
    pub fn front_axle_load_n(&self) -> f64 {
        self.mass_kg * GRAVITY_MPS2 * self.cg_to_rear_axle_m / self.wheelbase_m()
    }

    /// Steady-state lateral-acceleration gain per road-wheel angle, v^2 / (L + K v^2) (m/s^2 per rad).
    ///
    /// Above the critical speed of an oversteering car the steady state does not exist; the
    /// denominator is floored at L/10 so the gain stays finite (and large) there.
    pub fn lateral_accel_gain_mps2_per_rad(&self, speed_mps: f64) -> f64 {
        let v = speed_mps.abs();
        let l = self.wheelbase_m();
        let denominator = (l + self.understeer_gradient_rad_per_mps2() * v * v).max(0.1 * l);
        v * v / denominator
    }

    /// Road-load stiffness at the column, K_rack(v) (Nm/rad of column angle).
    ///
    /// `[m_f (t_p0 + t_m) a_y/delta(v) + Fz_f d_jack + 2 k_twist fade(v)] / i_s^2`, where m_f is the
    /// front axle's share of the mass (so that m_f a_y is the steady front lateral force), and
    /// `fade` falls linearly from 1 at standstill to 0 at `tire_twist_fade_speed_mps`. Angles at the
    /// kingpin are the column angle over i_s and torques at the column are kingpin torques over i_s,
    /// hence i_s squared.
    pub fn rack_stiffness_nm_per_rad(&self, speed_mps: f64) -> f64 {
        let front_mass_kg = self.mass_kg * self.cg_to_rear_axle_m / self.wheelbase_m();
        let aligning = front_mass_kg
            * (self.pneumatic_trail_m + self.mechanical_trail_m)
            * self.lateral_accel_gain_mps2_per_rad(speed_mps);
        let jacking = self.front_axle_load_n() * self.jacking_lever_m_per_rad;
        let fade = (1.0 - speed_mps.abs() / self.tire_twist_fade_speed_mps).clamp(0.0, 1.0);
        let twist = 2.0 * self.tire_twist_stiffness_per_wheel_nm_per_rad * fade;
        (aligning + jacking + twist) / (self.steering_ratio * self.steering_ratio)
    }

    /// Peak of the road load at the column at `speed_mps` on `mu` (Nm): rolling, the aligning torque
    /// near 3/4 of mu Fz_f at the slip angle where the pneumatic trail has fallen to half,
    /// `0.75 mu Fz_f (t_p0 / 2 + t_m) / i_s`; at standstill the twist saturation of both tires,
    /// `2 mu (Fz_f / 2) r (2/3) / i_s`; between, blended with the tire-twist fade.
    pub fn road_load_limit_nm(&self, speed_mps: f64, mu: f64) -> f64 {
        let fz = self.front_axle_load_n();
        let aligning = 0.75 * mu * fz * (0.5 * self.pneumatic_trail_m + self.mechanical_trail_m)
            / self.steering_ratio;
        let twist = mu * fz * self.tire_twist_radius_m * (2.0 / 3.0) / self.steering_ratio;
        let fade = (1.0 - speed_mps.abs() / self.tire_twist_fade_speed_mps).clamp(0.0, 1.0);
        fade * twist + (1.0 - fade) * aligning
    }

    /// The linear road load `K_rack(v) theta_c` minus the saturating one at the column angle
    /// `column_angle_rad` (Nm): what the linear model over-counts, 0 when `road_friction_mu` is
    /// `None`.
    pub fn road_load_excess_nm(&self, speed_mps: f64, column_angle_rad: f64) -> f64 {
        let Some(mu) = self.road_friction_mu else {
            return 0.0;
        };
        let linear = self.rack_stiffness_nm_per_rad(speed_mps) * column_angle_rad;
        let limit = self.road_load_limit_nm(speed_mps, mu);
        if limit.is_nan() || limit <= 0.0 {
            return 0.0;
        }
        linear - limit * (linear / limit).tanh()
    }

    /// The continuous-time model linearized at `speed_mps`.
    pub fn continuous(&self, speed_mps: f64) -> ContinuousModel {
        let j_sw = self.steering_wheel_inertia_kg_m2;
        let j_c = self.column_inertia_kg_m2;
        let k_tb = self.torsion_bar_stiffness_nm_per_rad;
        let c_tb = self.torsion_bar_damping_nm_s_per_rad;
        let c_sw = self.steering_wheel_damping_nm_s_per_rad;
        let c_c = self.column_damping_nm_s_per_rad + self.friction_equivalent_damping_nm_s_per_rad;
        let k_rack = self.rack_stiffness_nm_per_rad(speed_mps);
        #[rustfmt::skip]
        let a = Matrix4::new(
            0.0,          1.0,                  0.0,                   0.0,
            -k_tb / j_sw, -(c_tb + c_sw) / j_sw, k_tb / j_sw,          c_tb / j_sw,
            0.0,          0.0,                  0.0,                   1.0,
            k_tb / j_c,   c_tb / j_c,           -(k_tb + k_rack) / j_c, -(c_tb + c_c) / j_c,
        );
        let b = Vector4::new(0.0, 0.0, 0.0, 1.0 / j_c);
        #[rustfmt::skip]
        let e = Matrix4x2::new(
            0.0,        0.0,
            1.0 / j_sw, 0.0,
            0.0,        0.0,
            0.0,        1.0 / j_c,
        );
        ContinuousModel { a, b, e }
    }

    /// The column alone at `speed_mps`, with the torsion-bar torque an input held over the horizon:
    /// `J_c domega_c/dt = u + T_tb - (c_c) omega_c - K_rack theta_c + T_col`, carried in the same
    /// four states with the column rows no longer coupled to the steering wheel, and the second
    /// disturbance `w[1] = T_tb + T_col` (the first, the hand torque, still drives the wheel rows,
    /// which the column does not see).
    pub fn continuous_column_held(&self, speed_mps: f64) -> ContinuousModel {
        let mut model = self.continuous(speed_mps);
        let j_c = self.column_inertia_kg_m2;
        let c_c = self.column_damping_nm_s_per_rad + self.friction_equivalent_damping_nm_s_per_rad;
        model.a[(3, 0)] = 0.0;
        model.a[(3, 1)] = 0.0;
        model.a[(3, 2)] = -self.rack_stiffness_nm_per_rad(speed_mps) / j_c;
        model.a[(3, 3)] = -c_c / j_c;
        model
    }

    /// Steady-state assist torque that holds the column at `column_angle_rad` against the
    /// torsion-bar torque `torsion_bar_torque_nm` and the lumped column torque `column_torque_nm`
    /// (Nm): the road load there minus what the driver and the disturbance already supply.
    pub fn steady_state_column_assist_nm(
        &self,
        speed_mps: f64,
        column_angle_rad: f64,
        torsion_bar_torque_nm: f64,
        column_torque_nm: f64,
    ) -> f64 {
        self.rack_stiffness_nm_per_rad(speed_mps) * column_angle_rad
            - torsion_bar_torque_nm
            - column_torque_nm
    }

    /// Steady-state assist torque that holds the steering wheel at `angle_rad` against the hand torque
    /// `hand_torque_nm` and the lumped column torque `column_torque_nm` (Nm).
    ///
    /// At rest the torsion bar carries the hand torque, so the column sits at
    /// `angle - T_hand / k_tb` and the assist balances the road load there.
    pub fn steady_state_assist_nm(
        &self,
        speed_mps: f64,
        angle_rad: f64,
        hand_torque_nm: f64,
        column_torque_nm: f64,
    ) -> f64 {
        let column_angle_rad = angle_rad - hand_torque_nm / self.torsion_bar_stiffness_nm_per_rad;
        self.rack_stiffness_nm_per_rad(speed_mps) * column_angle_rad
            - hand_torque_nm
            - column_torque_nm
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_matches_the_plant_contract_numbers() {
        let m = SteeringModel::default();
        // plant contract: K ~ 0.00584 rad/(m/s^2), front axle load ~ 10 990 N, J_c ~ 0.160.
        assert!((m.understeer_gradient_rad_per_mps2() - 0.00584).abs() < 1e-5);
        assert!((m.front_axle_load_n() - 10_990.0).abs() < 5.0);
        assert!((m.column_inertia_kg_m2 - 0.160).abs() < 1e-3);
        m.validate().unwrap();
    }

    #[test]
    fn rack_stiffness_has_the_twist_floor_at_standstill_and_grows_with_speed() {
        let m = SteeringModel::default();
        // standstill: 2 x 5000 / 256 from the twist plus 10990 * 0.008 / 256 from jacking.
        let k0 = m.rack_stiffness_nm_per_rad(0.0);
        assert!((k0 - (10_000.0 + 10_990.0 * 0.008) / 256.0).abs() < 0.05);
        // 20 m/s by hand: 1120 kg * 0.06 m * 400 / (2.7 + 0.00584 * 400) + 87.9, all over 256.
        let expected = (1120.0 * 0.06 * 400.0 / (2.7 + 0.00584 * 400.0) + 87.9) / 256.0;
        assert!((m.rack_stiffness_nm_per_rad(20.0) - expected).abs() < 0.05);
        assert!(m.rack_stiffness_nm_per_rad(30.0) > m.rack_stiffness_nm_per_rad(20.0));
    }

    #[test]
    fn steady_state_assist_zeroes_the_derivatives() {
        let m = SteeringModel::default();
        let (v, angle, hand) = (15.0, 0.3, 2.0);
        let u = m.steady_state_assist_nm(v, angle, hand, 0.0);
        let c = m.continuous(v);
        let x = Vector4::new(
            angle,
            0.0,
            angle - hand / m.torsion_bar_stiffness_nm_per_rad,
            0.0,
        );
        let dx = c.a * x + c.b * u + c.e * nalgebra::Vector2::new(hand, 0.0);
        assert!(dx.norm() < 1e-9, "{dx}");
    }

    #[test]
    fn column_held_model_is_the_column_alone_and_its_steady_state_balances() {
        let m = SteeringModel::default();
        let (v, angle, t_tb, t_col) = (20.0, 0.05, 1.5, -0.3);
        let c = m.continuous_column_held(v);
        // Column acceleration by hand: (u + T_tb + T_col - K_rack theta_c - c_c omega_c) / J_c.
        let (u, omega) = (2.0, 0.4);
        let x = Vector4::new(0.3, -2.0, angle, omega);
        let w = nalgebra::Vector2::new(7.0, t_tb + t_col);
        let dx = c.a * x + c.b * u + c.e * w;
        let k = m.rack_stiffness_nm_per_rad(v);
        let expected = (u + t_tb + t_col - k * angle - 0.6 * omega) / m.column_inertia_kg_m2;
        assert!((dx[3] - expected).abs() < 1e-9, "{} vs {expected}", dx[3]);
        assert!((dx[2] - omega).abs() < 1e-12);
        // The steady-state assist zeroes the column acceleration at rest.
        let u_ss = m.steady_state_column_assist_nm(v, angle, t_tb, t_col);
        let x = Vector4::new(0.0, 0.0, angle, 0.0);
        let dx = c.a * x + c.b * u_ss + c.e * w;
        assert!(dx[3].abs() < 1e-9, "{dx}");
    }

    #[test]
    fn road_load_excess_is_zero_when_linear_small_near_centre_and_the_overshoot_past_the_peak() {
        let linear = SteeringModel::default();
        assert_eq!(linear.road_load_excess_nm(20.0, 2.0), 0.0);
        let m = SteeringModel {
            road_friction_mu: Some(1.0),
            ..SteeringModel::default()
        };
        // 0.75 * 10 990 N * (0.02 + 0.02) m / 16 ~ 20.6 Nm at speed.
        let peak = m.road_load_limit_nm(20.0, 1.0);
        assert!((peak - 0.75 * m.front_axle_load_n() * 0.04 / 16.0).abs() < 1e-9);
        let k = m.rack_stiffness_nm_per_rad(20.0);
        // Near centre, tanh's cubic term: K theta (K theta / T)^2 / 3.
        let theta = 0.01;
        let small = m.road_load_excess_nm(20.0, theta);
        let cubic = k * theta * (k * theta / peak).powi(2) / 3.0;
        assert!((small - cubic).abs() < 0.05 * cubic, "{small} vs {cubic}");
        // Far past the peak the load is the peak: the excess is K theta - T_max, odd in theta.
        let far = 20.0 * peak / k;
        assert!((m.road_load_excess_nm(20.0, far) - (k * far - peak)).abs() < 1e-6);
        assert_eq!(
            m.road_load_excess_nm(20.0, -far),
            -m.road_load_excess_nm(20.0, far)
        );
    }

    #[test]
    fn validate_names_the_bad_field() {
        let m = SteeringModel {
            column_inertia_kg_m2: f64::NAN,
            ..SteeringModel::default()
        };
        let err = m.validate().unwrap_err();
        assert!(err.to_string().contains("column_inertia_kg_m2"), "{err}");
    }
}

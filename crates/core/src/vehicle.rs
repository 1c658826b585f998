//! Physical parameters of the vehicle and its column EPS, as the controller's *designer* knows
//! them. They are used off-line only: to compute the default calibration tables (inverse chassis
//! map, steady hold stiffness of the steering) and, in [`crate::tuning`], to linearize the steering
//! system. `step` never reads them. The `paper` preset matches the plant contract
//! (`docs/plant-contract.md`, vehicle `paper`).

use crate::error::CalibrationError;
use crate::single_track::SingleTrack;
use crate::validate::{check_fields, Fields};

/// Physical parameters of the vehicle and the column EPS (SI units, values at the column unless
/// a name says otherwise).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct VehicleParameters {
    /// Vehicle mass, kg.
    pub mass_kg: f64,
    /// Centre of gravity to front axle, m.
    pub cg_to_front_axle_m: f64,
    /// Centre of gravity to rear axle, m.
    pub cg_to_rear_axle_m: f64,
    /// Front axle cornering stiffness (both tires), N/rad.
    pub front_cornering_stiffness_n_per_rad: f64,
    /// Rear axle cornering stiffness (both tires), N/rad.
    pub rear_cornering_stiffness_n_per_rad: f64,
    /// Yaw moment of inertia, kg m^2.
    pub yaw_inertia_kg_m2: f64,
    /// Overall steering ratio, steering-wheel angle / road-wheel angle.
    pub steering_ratio: f64,
    /// Pneumatic trail at zero slip, m (falls linearly to zero at the sliding slip angle).
    pub pneumatic_trail_m: f64,
    /// Mechanical trail, m.
    pub mechanical_trail_m: f64,
    /// Jacking lever: kingpin moment per front axle load per rad of road-wheel angle, m/rad.
    pub jacking_lever_m_per_rad: f64,
    /// Standstill tire torsional (twist) stiffness per wheel, Nm/rad about the kingpin.
    pub tire_twist_stiffness_nm_per_rad: f64,
    /// Effective radius of the contact patch for the twist saturation, m.
    pub tire_twist_radius_m: f64,
    /// Rolling relaxation length of the twist, m.
    pub tire_twist_relaxation_m: f64,
    /// Road friction coefficient assumed for the default saturation levels.
    pub design_mu: f64,
    /// Steering-wheel inertia, kg m^2.
    pub steering_wheel_inertia_kg_m2: f64,
    /// Steering-wheel viscous damping, Nm s/rad.
    pub steering_wheel_damping_nm_s_per_rad: f64,
    /// Torsion-bar stiffness, Nm/rad.
    pub torsion_bar_stiffness_nm_per_rad: f64,
    /// Torsion-bar damping, Nm s/rad.
    pub torsion_bar_damping_nm_s_per_rad: f64,
    /// Lower column inertia, everything below the torsion bar reflected to the column, kg m^2.
    pub column_inertia_kg_m2: f64,
    /// Lower column viscous damping, Nm s/rad.
    pub column_damping_nm_s_per_rad: f64,
    /// Assist motor torque lag time constant, s.
    pub motor_lag_s: f64,
}

impl VehicleParameters {
    /// The plant contract's `paper` vehicle (docs/plant-contract.md): 1800 kg, L = 2.7 m, i_s = 16.
    pub const fn paper() -> Self {
        Self {
            mass_kg: 1800.0,
            cg_to_front_axle_m: 1.02,
            cg_to_rear_axle_m: 1.68,
            front_cornering_stiffness_n_per_rad: 68_000.0,
            rear_cornering_stiffness_n_per_rad: 64_000.0,
            // The simulator's `paper` preset (docs/plant-contract.md).
            yaw_inertia_kg_m2: 1536.7,
            steering_ratio: 16.0,
            pneumatic_trail_m: 0.04,
            mechanical_trail_m: 0.02,
            jacking_lever_m_per_rad: 0.008,
            tire_twist_stiffness_nm_per_rad: 5000.0,
            tire_twist_radius_m: 0.065,
            tire_twist_relaxation_m: 0.3,
            design_mu: 1.0,
            steering_wheel_inertia_kg_m2: 0.04,
            steering_wheel_damping_nm_s_per_rad: 0.02,
            torsion_bar_stiffness_nm_per_rad: 143.0,
            torsion_bar_damping_nm_s_per_rad: 0.05,
            // 0.005 + 4.5e-4 * 18^2 + 2 * 1.2 / 16^2 (docs/plant-contract.md).
            column_inertia_kg_m2: 0.005 + 4.5e-4 * 18.0 * 18.0 + 2.0 * 1.2 / 256.0,
            column_damping_nm_s_per_rad: 0.6,
            motor_lag_s: 0.001,
        }
    }

    /// Checks every parameter; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        check_fields!(f, self,
            positive: mass_kg, cg_to_front_axle_m, cg_to_rear_axle_m,
                front_cornering_stiffness_n_per_rad, rear_cornering_stiffness_n_per_rad,
                yaw_inertia_kg_m2,
                steering_ratio, tire_twist_radius_m, tire_twist_relaxation_m, design_mu,
                steering_wheel_inertia_kg_m2, torsion_bar_stiffness_nm_per_rad, column_inertia_kg_m2;
            non_negative: pneumatic_trail_m, mechanical_trail_m, jacking_lever_m_per_rad,
                tire_twist_stiffness_nm_per_rad, steering_wheel_damping_nm_s_per_rad,
                torsion_bar_damping_nm_s_per_rad, column_damping_nm_s_per_rad, motor_lag_s;
        );
        Ok(())
    }

    /// Steady stiffness of the road torque at the column while rolling (aligning + jacking,
    /// twist relaxed), Nm per rad of column angle, at `speed_mps`.
    pub fn rolling_column_stiffness_nm_per_rad(&self, speed_mps: f64) -> f64 {
        let is2 = self.steering_ratio * self.steering_ratio;
        // Front lateral force per road-wheel angle in steady cornering: Fy_f = m lr/L a_y.
        let fy_per_delta = self.mass_kg * self.cg_to_rear_axle_m / self.wheelbase_m()
            * self.lateral_accel_gain_mps2_per_rad(speed_mps);
        let aligning = fy_per_delta * (self.pneumatic_trail_m + self.mechanical_trail_m);
        let jacking = self.front_axle_load_n() * self.jacking_lever_m_per_rad;
        (aligning + jacking) / is2
    }

    /// Small-signal stiffness of the tire twist of both front wheels, at the column, Nm/rad.
    pub fn twist_column_stiffness_nm_per_rad(&self) -> f64 {
        2.0 * self.tire_twist_stiffness_nm_per_rad / (self.steering_ratio * self.steering_ratio)
    }

    /// Standstill hold stiffness at the column: tire twist plus jacking, Nm/rad.
    pub fn standstill_column_stiffness_nm_per_rad(&self) -> f64 {
        self.twist_column_stiffness_nm_per_rad()
            + self.front_axle_load_n() * self.jacking_lever_m_per_rad
                / (self.steering_ratio * self.steering_ratio)
    }

    /// Saturation of the standstill twist torque of both wheels, at the column, on `design_mu`, Nm.
    pub fn twist_saturation_column_nm(&self) -> f64 {
        self.twist_saturation_column_nm_on(self.design_mu)
    }

    /// Saturation of the standstill twist torque of both wheels, at the column, on `mu`, Nm: each
    /// tire saturates at mu (Fz_f / 2) r (2/3), the torque of a uniformly loaded disc of radius r.
    pub fn twist_saturation_column_nm_on(&self, mu: f64) -> f64 {
        let per_wheel =
            mu * 0.5 * self.front_axle_load_n() * self.tire_twist_radius_m * (2.0 / 3.0);
        2.0 * per_wheel / self.steering_ratio
    }

    /// Rough peak of the aligning torque at the column while rolling on `design_mu`, Nm: force near
    /// 3/4 of mu Fz at the slip angle where the pneumatic trail has fallen to half.
    pub fn aligning_peak_column_nm(&self) -> f64 {
        self.aligning_peak_column_nm_on(self.design_mu)
    }

    /// Rough peak of the aligning torque at the column while rolling on `mu`, Nm (see
    /// [`VehicleParameters::aligning_peak_column_nm`]).
    pub fn aligning_peak_column_nm_on(&self, mu: f64) -> f64 {
        0.75 * mu
            * self.front_axle_load_n()
            * (0.5 * self.pneumatic_trail_m + self.mechanical_trail_m)
            / self.steering_ratio
    }
}

/// Vehicle constants the controller itself needs on line.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct VehicleCalibration {
    /// Wheelbase, m.
    pub wheelbase_m: f64,
    /// Overall steering ratio (steering-wheel / road-wheel angle).
    pub steering_ratio: f64,
    /// Understeer gradient, rad of road-wheel angle per m/s^2.
    pub understeer_gradient_rad_per_mps2: f64,
    /// Torsion-bar stiffness, Nm/rad (to estimate the column angle from wheel angle and torque).
    pub torsion_bar_stiffness_nm_per_rad: f64,
    /// Steering-wheel inertia, kg m^2, for the hand-torque estimate.
    pub steering_wheel_inertia_kg_m2: f64,
    /// Steering-wheel viscous damping, Nm s/rad, for the hand-torque estimate.
    pub steering_wheel_damping_nm_s_per_rad: f64,
}

impl VehicleCalibration {
    /// The constants of the vehicle `p`.
    pub fn for_vehicle(p: &VehicleParameters) -> Self {
        Self {
            wheelbase_m: p.wheelbase_m(),
            steering_ratio: p.steering_ratio,
            understeer_gradient_rad_per_mps2: p.understeer_gradient_rad_per_mps2(),
            torsion_bar_stiffness_nm_per_rad: p.torsion_bar_stiffness_nm_per_rad,
            steering_wheel_inertia_kg_m2: p.steering_wheel_inertia_kg_m2,
            steering_wheel_damping_nm_s_per_rad: p.steering_wheel_damping_nm_s_per_rad,
        }
    }

    /// Checks every field; the error names the first bad one under `section`.
    pub fn validate(&self, section: &'static str) -> Result<(), CalibrationError> {
        let f = Fields::new(section);
        check_fields!(f, self, positive: wheelbase_m, steering_ratio);
        f.in_range(
            "understeer_gradient_rad_per_mps2",
            &self.understeer_gradient_rad_per_mps2,
            -0.05,
            0.05,
        )?;
        check_fields!(f, self,
            positive: torsion_bar_stiffness_nm_per_rad;
            non_negative: steering_wheel_inertia_kg_m2, steering_wheel_damping_nm_s_per_rad;
        );
        Ok(())
    }
}

crate::impl_single_track!(VehicleParameters);

impl Default for VehicleParameters {
    fn default() -> Self {
        Self::paper()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_vehicle_matches_plant_contract_numbers() {
        let p = VehicleParameters::paper();
        // docs/plant-contract.md: K ~ 0.00584 rad/(m/s^2), J_c ~ 0.160.
        assert!((p.understeer_gradient_rad_per_mps2() - 0.00584).abs() < 5e-5);
        // m g lr / L = 1800 x 9.80665 x 1.68 / 2.7.
        assert!((p.front_axle_load_n() - 10_983.448).abs() < 1e-3);
        assert!((p.column_inertia_kg_m2 - 0.160).abs() < 2e-3);
        // Characteristic speed sqrt(L/K) ~ 77 km/h.
        let vch_kph = (p.wheelbase_m() / p.understeer_gradient_rad_per_mps2()).sqrt() * 3.6;
        assert!((vch_kph - 77.0).abs() < 1.0, "{vch_kph}");
    }
}

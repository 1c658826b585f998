//! Column EPS mechanical parameters (steering wheel, torsion bar, column, motor, rack, tires about
//! the kingpins), with the source of every default.

use super::friction::FrictionParams;
use serde::{Deserialize, Serialize};

/// Mechanical parameters of a column-assist EPS. All torques and angles are at the column unless a
/// name says kingpin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpsParams {
    /// Steering-wheel inertia. Parmar & Hung EPS model 0.04; MathWorks systune EPS example 0.044.
    pub steering_wheel_inertia_kg_m2: f64,
    /// Viscous damping of the upper column bearing.
    pub steering_wheel_damping_nm_s_per_rad: f64,
    /// Torsion-bar stiffness, 143 Nm/rad = 2.5 Nm/deg (MathWorks systune EPS example).
    pub torsion_bar_stiffness_nm_per_rad: f64,
    /// Torsion-bar internal damping.
    pub torsion_bar_damping_nm_s_per_rad: f64,
    /// Everything below the torsion bar, reflected to the column: column 0.005, motor
    /// 4.5e-4 kg m^2 (Parmar & Hung) through the 18:1 worm (x 324), two road wheels of 1.2 kg m^2
    /// about their kingpins through ratio 16 (/ 256).
    pub column_inertia_kg_m2: f64,
    /// Viscous damping below the torsion bar, reflected to the column (motor, gear, rack).
    pub column_damping_nm_s_per_rad: f64,
    /// Friction of column and rack at the column: smoothed Coulomb by default, stick-slip
    /// selectable (see [`FrictionParams`]).
    pub friction: FrictionParams,
    /// Motor current-loop lag, first order.
    pub motor_lag_s: f64,
    /// Assist limit at the column: 4.5 Nm motor times the 18:1 worm gear.
    pub assist_limit_nm: f64,
    /// Pneumatic trail at zero slip; falls to zero at full sliding.
    pub pneumatic_trail_m: f64,
    /// Mechanical (caster) trail.
    pub mechanical_trail_m: f64,
    /// Jacking lever: kingpin torque = -front axle load * lever * sin(road-wheel angle). From
    /// kingpin inclination and caster, it returns the wheel at low speed.
    pub jacking_lever_m: f64,
    /// Torsional stiffness of one tire's contact patch about its kingpin, at standstill.
    pub tire_twist_stiffness_nm_per_rad: f64,
    /// Effective radius of the contact patch: the twist torque of one tire saturates at
    /// mu * Fz * radius * 2/3 (a uniformly loaded disc). 0.065 m puts unassisted parking effort
    /// in the 20-40 Nm that service data gives.
    pub tire_twist_radius_m: f64,
    /// Rolling distance over which the twist torque relaxes.
    pub tire_twist_relaxation_length_m: f64,
    /// Stiffness of the rack end stop, at the column.
    pub end_stop_stiffness_nm_per_rad: f64,
}

impl Default for EpsParams {
    fn default() -> Self {
        EpsParams {
            steering_wheel_inertia_kg_m2: 0.04,
            steering_wheel_damping_nm_s_per_rad: 0.02,
            torsion_bar_stiffness_nm_per_rad: 143.0,
            torsion_bar_damping_nm_s_per_rad: 0.05,
            column_inertia_kg_m2: 0.005 + 4.5e-4 * 18.0 * 18.0 + 2.0 * 1.2 / 256.0,
            column_damping_nm_s_per_rad: 0.6,
            friction: FrictionParams::default(),
            motor_lag_s: 0.001,
            assist_limit_nm: 4.5 * 18.0,
            pneumatic_trail_m: 0.04,
            mechanical_trail_m: 0.02,
            jacking_lever_m: 0.008,
            tire_twist_stiffness_nm_per_rad: 5000.0,
            tire_twist_radius_m: 0.065,
            tire_twist_relaxation_length_m: 0.3,
            end_stop_stiffness_nm_per_rad: 2000.0,
        }
    }
}

//! Steady-state Kalman observer of the column state and the two disturbances, from the three signals
//! the ECU has: steering-wheel angle, steering-wheel rate and torsion-bar torque.
//!
//! Why an observer: the driver's hand torque is not the torsion-bar torque while the wheel
//! accelerates (`T_hand = T_tb + c_sw omega + J_sw d(omega)/dt`), and the column angle and rate are
//! not measured. Taking `T_tb` as the hand torque and holding it over the horizon feeds the wheel's
//! own inertial reaction back as a "disturbance", which destabilizes a fast loop. The observer
//! models both disturbances as random walks (the hand torque on the wheel, a lumped torque on the
//! column that absorbs friction, motor lag and model error) and so also gives offset-free tracking.
//!
//! Augmented state `[theta_sw, omega_sw, theta_c, omega_c, T_hand, T_col]`, model over one control
//! period, gain from the discrete Riccati recursion iterated to convergence at construction.

use nalgebra::{Matrix3, Matrix3x6, Matrix6, Matrix6x3, Vector3, Vector6};

use crate::config::MpcConfig;
use crate::discrete::DiscreteModel;
use crate::error::MpcError;
use crate::model::SteeringModel;

/// Observer matrices for one speed bin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverGain {
    /// Augmented transition over one control period.
    pub transition: Matrix6<f64>,
    /// Augmented assist-torque input column.
    pub input: Vector6<f64>,
    /// Measurement matrix: angle, rate, torsion-bar torque.
    pub measurement: Matrix3x6<f64>,
    /// Steady-state Kalman gain (filter form).
    pub gain: Matrix6x3<f64>,
}

impl ObserverGain {
    /// Designs the observer for `model` at `speed_mps` with `config`'s noise levels.
    pub fn design(
        model: &SteeringModel,
        config: &MpcConfig,
        speed_mps: f64,
    ) -> Result<Self, MpcError> {
        let d =
            DiscreteModel::zero_order_hold(&model.continuous(speed_mps), config.control_period_s);
        let mut transition = Matrix6::<f64>::identity();
        transition.fixed_view_mut::<4, 4>(0, 0).copy_from(&d.a);
        transition.fixed_view_mut::<4, 2>(0, 4).copy_from(&d.e);
        let mut input = Vector6::<f64>::zeros();
        input.fixed_view_mut::<4, 1>(0, 0).copy_from(&d.b);
        let k_tb = model.vehicle.torsion_bar_stiffness_nm_per_rad;
        let c_tb = model.vehicle.torsion_bar_damping_nm_s_per_rad;
        #[rustfmt::skip]
        let measurement = Matrix3x6::new(
            1.0,  0.0,  0.0,   0.0,   0.0, 0.0,
            0.0,  1.0,  0.0,   0.0,   0.0, 0.0,
            k_tb, c_tb, -k_tb, -c_tb, 0.0, 0.0,
        );
        let q = Vector6::new(
            config.observer_angle_noise_rad.powi(2),
            config.observer_rate_noise_radps.powi(2),
            config.observer_angle_noise_rad.powi(2),
            config.observer_rate_noise_radps.powi(2),
            config.observer_hand_torque_walk_nm.powi(2),
            config.observer_column_torque_walk_nm.powi(2),
        );
        let process = Matrix6::from_diagonal(&q);
        let noise = Matrix3::from_diagonal(&Vector3::new(
            config.sensor_angle_noise_rad.powi(2),
            config.sensor_rate_noise_radps.powi(2),
            config.sensor_torque_noise_nm.powi(2),
        ));
        let fail = |reason| MpcError::Condensation { speed_mps, reason };
        let mut covariance = process;
        let mut gain = Matrix6x3::<f64>::zeros();
        for _ in 0..5000 {
            let prior = transition * covariance * transition.transpose() + process;
            let innovation = measurement * prior * measurement.transpose() + noise;
            let inverse = innovation
                .try_inverse()
                .ok_or(fail("observer innovation covariance singular"))?;
            let next_gain = prior * measurement.transpose() * inverse;
            covariance = (Matrix6::identity() - next_gain * measurement) * prior;
            let change = (next_gain - gain).abs().max();
            gain = next_gain;
            if change < 1e-12 {
                break;
            }
        }
        if !gain.iter().all(|v| v.is_finite()) {
            return Err(fail("observer gain not finite"));
        }
        Ok(Self {
            transition,
            input,
            measurement,
            gain,
        })
    }

    /// The state a first measurement implies: column at the static twist, column rate equal to the
    /// wheel's, the quasi-static hand torque and no column disturbance.
    pub fn initial_state(model: &SteeringModel, measured: &Vector3<f64>) -> Vector6<f64> {
        let (angle, rate, torque) = (measured[0], measured[1], measured[2]);
        Vector6::new(
            angle,
            rate,
            angle - torque / model.vehicle.torsion_bar_stiffness_nm_per_rad,
            rate,
            torque + model.vehicle.steering_wheel_damping_nm_s_per_rad * rate,
            0.0,
        )
    }

    /// One predict-correct update: from the previous estimate and the command applied since, to the
    /// estimate at the new measurement.
    pub fn update(
        &self,
        previous: &Vector6<f64>,
        applied_assist_nm: f64,
        measured: &Vector3<f64>,
    ) -> Vector6<f64> {
        let prior = self.transition * previous + self.input * applied_assist_nm;
        prior + self.gain * (measured - self.measurement * prior)
    }
}

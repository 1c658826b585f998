//! The personalized controller with the MPC steering-position tracker of `steerfeel-mpc` in place
//! of the PID, through `steerfeel-core`'s tracker seam: the core computes the intended torque, the
//! target intensity, the vehicle loop and return-to-center as before, hands its position reference
//! to [`MpcPositionTracker`], and puts the MPC's command through its own authority ramp, limiter and
//! fault handling, exactly as it does the PID's. The PID stays the MPC's fallback for any step whose
//! QP cannot be trusted. The simulator adds nothing to the torque.
//!
//! How the MPC sees the plant ([`PersonalizedMpcController::for_plant`]):
//! - it tracks the column angle, the same collocated variable the core's PID feeds back
//!   (`theta - T_tb/k_tb`), and predicts the column with the torsion-bar torque held over the
//!   horizon ([`Prediction::ColumnHeldTorsionBar`]): the core's low-passed cancellation estimate,
//!   not the measured torque, which would feed the steering wheel's mode on the torsion bar back
//!   (its observer still reads the measured torque), and with a lighter angle weight than the
//!   crate's default ([`COLUMN_ANGLE_ERROR_WEIGHT_PER_RAD2`]). Predicting the whole column with a free
//!   steering wheel under a held hand torque is wrong whenever something holds the wheel: against
//!   the steering robot (a 1000 Nm/rad servo) or a stiff arm the column meets the torsion bar's
//!   143 Nm/rad on top of the road's ~28 Nm/rad at 100 km/h, six times what such a model predicts;
//! - the road load saturates at the tire's aligning peak (`road_friction_mu` = the design
//!   friction, as in the core's hold map), so in a hard lane change the linear stiffness does not
//!   ask for tens of Nm the tires never push back with;
//! - during a core fault the tracker is not called, and the core resets it (PID and MPC estimator)
//!   when it restarts.
//!
//! The driver's hand torque, the friction and the rest of the model error are left to the MPC's
//! Kalman disturbance observer.

use crate::controller::personalized::{
    core_vehicle_parameters, feel_signals, PersonalizedController, CONTROL_PERIOD_S,
};
use crate::controller::{EcuOutput, EcuSensors, EpsController};
use crate::plant::PlantConfig;
use steerfeel_core::position_loop::PidTracker;
use steerfeel_core::{Calibration, Style};
use steerfeel_mpc::{
    MpcConfig, MpcError, MpcOutput, MpcPositionTracker, MpcTracker, Prediction, QpPolicy,
    SteeringModel,
};

/// The MPC's weight on the column angle's error behind the core's seam, per 5 ms of horizon
/// (1/rad^2), against `MpcConfig::default()`'s 3e4 (its tuning on the bare linear plant). In the
/// closed loop with a hand or the steering robot on the wheel that tuning crossed over near 15 Hz
/// with 35-46 deg of phase margin; 1e3 was the largest of those measured (3e4, 1e4, 3e3, 2e3, 1e3)
/// that kept 6 dB / 45 deg in every condition, every style, nominal and varied, and 5e2 since
/// return-to-center stopped holding a wheel near center (the conservative map with the robot at
/// 60 km/h: 44.4 deg with 1e3, 45.7 with 5e2; docs/loop-margins.md, "The MPC's margins"). The
/// reference it tracks is already shaped by the core, and the feel bars hold with it
/// (`felt_torque_bars`, `mpc_closed_loop`).
pub const COLUMN_ANGLE_ERROR_WEIGHT_PER_RAD2: f64 = 5.0e2;

/// Why the MPC-tracked controller could not be built.
#[derive(Debug, thiserror::Error)]
pub enum PersonalizedMpcError {
    /// The core calibration is invalid.
    #[error("calibration: {0}")]
    Calibration(#[from] steerfeel_core::CalibrationError),
    /// The MPC configuration is invalid.
    #[error("mpc: {0}")]
    Mpc(#[from] MpcError),
}

/// The MPC's prediction model for a plant: the designer's parameters of its vehicle and column, with
/// the road load saturating on the design friction, as the core's hold map does.
pub fn mpc_steering_model(plant: &PlantConfig) -> SteeringModel {
    SteeringModel {
        road_friction_mu: Some(1.0),
        ..SteeringModel::for_vehicle(core_vehicle_parameters(plant))
    }
}

/// Counts of how the MPC's steps went.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MpcCounts {
    /// Steps clarabel solved.
    pub solved: u64,
    /// Steps whose unconstrained optimum was feasible (no solver call).
    pub unconstrained: u64,
    /// Steps whose unconstrained optimum was clipped into the limits
    /// ([`QpPolicy::ClipUnconstrained`]).
    pub clipped: u64,
    /// Steps that fell back to the PID.
    pub fallback: u64,
    /// Steps the core spent faulted or recovering (the tracker not called).
    pub core_fault: u64,
}

/// The personalized controller with MPC position tracking.
#[derive(Debug)]
pub struct PersonalizedMpcController {
    core: PersonalizedController,
    tracker: MpcPositionTracker,
}

impl PersonalizedMpcController {
    /// A controller on `calibration` and `mpc_config`, with the prediction model of `plant`.
    /// The MPC's torque constraints are the calibration's limits.
    pub fn new(
        calibration: &Calibration,
        mpc_config: MpcConfig,
        plant: &PlantConfig,
        style: Style,
    ) -> Result<Self, PersonalizedMpcError> {
        let core = PersonalizedController::new(calibration, style)?;
        let config = MpcConfig {
            assist_limit_nm: calibration.limits.max_assist_nm,
            assist_rate_limit_nm_per_s: calibration.limits.max_rate_nm_per_s,
            control_period_s: CONTROL_PERIOD_S,
            ..mpc_config
        };
        let mpc = MpcTracker::new(config, mpc_steering_model(plant))?;
        let pid = PidTracker::new(calibration.position_loop, CONTROL_PERIOD_S);
        Ok(Self {
            core,
            tracker: MpcPositionTracker::new(mpc, pid),
        })
    }

    /// Calibrated from the plant's own parameters, with the default MPC weights and horizon and
    /// clarabel called only when a constraint would bind ([`QpPolicy::WhenConstrained`]: when the
    /// unconstrained minimizer is feasible it is the QP's optimum, so the result is the same).
    pub fn for_plant(plant: &PlantConfig, style: Style) -> Result<Self, PersonalizedMpcError> {
        let cal = Calibration::for_vehicle(&core_vehicle_parameters(plant));
        Self::with_calibration(&cal, plant, style)
    }

    /// Like [`Self::for_plant`], on an explicit core calibration.
    pub fn with_calibration(
        calibration: &Calibration,
        plant: &PlantConfig,
        style: Style,
    ) -> Result<Self, PersonalizedMpcError> {
        let config = MpcConfig {
            prediction: Prediction::ColumnHeldTorsionBar,
            qp_policy: QpPolicy::WhenConstrained,
            angle_error_weight_per_rad2: COLUMN_ANGLE_ERROR_WEIGHT_PER_RAD2,
            ..MpcConfig::default()
        };
        Self::new(calibration, config, plant, style)
    }

    /// Requests another style.
    pub fn set_style(&mut self, style: Style) {
        self.core.set_style(style);
    }

    /// The MPC's last output (`None` before the first MPC step).
    pub fn last_mpc_output(&self) -> Option<&MpcOutput> {
        self.tracker.last_output()
    }

    /// The core's last step output with all its internal signals (`None` before the first step).
    pub fn last_output(&self) -> Option<&steerfeel_core::StepOutput> {
        self.core.last_output()
    }

    /// How the steps went so far.
    pub fn counts(&self) -> MpcCounts {
        let c = self.tracker.counts();
        MpcCounts {
            solved: c.solved,
            unconstrained: c.unconstrained,
            clipped: c.clipped,
            fallback: c.fallback,
            core_fault: self.core.fault_steps(),
        }
    }

    /// Steps the core spent faulted or recovering.
    pub fn fault_steps(&self) -> u64 {
        self.core.fault_steps()
    }

    /// The MPC, for fault injection in tests.
    pub fn tracker_mut(&mut self) -> &mut MpcTracker {
        self.tracker.mpc_mut()
    }
}

impl EpsController for PersonalizedMpcController {
    fn name(&self) -> &str {
        "personalized-mpc"
    }

    fn step(&mut self, sensors: &EcuSensors) -> EcuOutput {
        let out = self.core.core_step_with(sensors, &mut self.tracker);
        EcuOutput {
            assist_torque_nm: out.assist_torque_nm,
            signals: feel_signals(&out),
        }
    }

    fn target_feel(&self) -> Option<(&steerfeel_core::Calibration, steerfeel_core::Style)> {
        self.core.target_feel()
    }
}

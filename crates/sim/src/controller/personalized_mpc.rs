//! The personalized controller with the MPC steering-position tracker of `steerfeel-mpc` in place
//! of the PID: the core computes the intended torque, the target intensity, the vehicle loop and
//! return-to-center as before, and its position reference goes to the MPC, which returns the assist
//! torque under the torque and torque-rate limits. The core's PID output is the MPC's fallback for
//! any step whose QP cannot be trusted, and while the core is in a fault or recovering, its safe
//! ramped output is passed through untouched.
//!
//! How the MPC sees the plant ([`PersonalizedMpcController::for_plant`]):
//! - it tracks the column angle, the same collocated variable the core's PID feeds back
//!   (`theta - T_tb/k_tb`), and predicts the column with the measured torsion-bar torque held over
//!   the horizon ([`Prediction::ColumnHeldTorsionBar`]). Predicting the whole column with a free
//!   steering wheel under a held hand torque is wrong whenever something holds the wheel: against
//!   the steering robot (a 1000 Nm/rad servo) or a stiff arm the column meets the torsion bar's
//!   143 Nm/rad on top of the road's ~28 Nm/rad at 100 km/h, six times what such a model predicts;
//! - the road load saturates at the tire's aligning peak (`road_friction_mu` = the design
//!   friction, as in the core's hold map), so in a hard lane change the linear stiffness does not
//!   ask for tens of Nm the tires never push back with;
//! - during a core fault the MPC does not run and its estimator is reset, and its output is bound by
//!   the core's authority ramp after recovery, like the PID's.
//!
//! The driver's hand torque, the friction and the rest of the model error are left to the MPC's
//! Kalman disturbance observer.

use crate::controller::personalized::{
    core_vehicle_parameters, feel_signals, PersonalizedController, CONTROL_PERIOD_S,
};
use crate::controller::{EcuOutput, EcuSensors, EpsController};
use crate::plant::PlantConfig;
use steerfeel_core::{Calibration, Status, Style};
use steerfeel_mpc::{
    MpcConfig, MpcError, MpcInput, MpcOutput, MpcTracker, Prediction, QpPolicy, SteeringModel,
};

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

/// The MPC's prediction model for a plant: its column and vehicle parameters.
pub fn mpc_steering_model(plant: &PlantConfig) -> SteeringModel {
    let v = &plant.vehicle;
    let e = &plant.eps;
    SteeringModel {
        steering_wheel_inertia_kg_m2: e.steering_wheel_inertia_kg_m2,
        steering_wheel_damping_nm_s_per_rad: e.steering_wheel_damping_nm_s_per_rad,
        torsion_bar_stiffness_nm_per_rad: e.torsion_bar_stiffness_nm_per_rad,
        torsion_bar_damping_nm_s_per_rad: e.torsion_bar_damping_nm_s_per_rad,
        column_inertia_kg_m2: e.column_inertia_kg_m2,
        column_damping_nm_s_per_rad: e.column_damping_nm_s_per_rad,
        steering_ratio: v.steering_ratio,
        mass_kg: v.mass_kg,
        cg_to_front_axle_m: v.cg_to_front_axle_m,
        cg_to_rear_axle_m: v.cg_to_rear_axle_m,
        front_cornering_stiffness_n_per_rad: v.front_cornering_stiffness_n_per_rad,
        rear_cornering_stiffness_n_per_rad: v.rear_cornering_stiffness_n_per_rad,
        pneumatic_trail_m: e.pneumatic_trail_m,
        mechanical_trail_m: e.mechanical_trail_m,
        jacking_lever_m_per_rad: e.jacking_lever_m,
        tire_twist_stiffness_per_wheel_nm_per_rad: e.tire_twist_stiffness_nm_per_rad,
        tire_twist_radius_m: e.tire_twist_radius_m,
        // The design friction, as the core's hold map: the road load saturates at the tire's peak.
        road_friction_mu: Some(1.0),
        ..SteeringModel::default()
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
    /// Steps passed through because the core was faulted or recovering.
    pub core_fault: u64,
}

/// The personalized controller with MPC position tracking.
#[derive(Debug)]
pub struct PersonalizedMpcController {
    core: PersonalizedController,
    mpc: MpcTracker,
    previous_assist_nm: f64,
    previous_reference_rad: Option<f64>,
    last: Option<MpcOutput>,
    counts: MpcCounts,
    max_assist_nm: f64,
    max_rate_nm_per_s: f64,
    /// The core's authority ramp, mirrored: after a fault the output's magnitude may grow only at
    /// the fault ramp rate, for the MPC's move as for the PID's.
    authority_nm: f64,
    authority_ramp_nm_per_s: f64,
}

impl PersonalizedMpcController {
    /// A controller on `calibration` and `mpc_config`, with the prediction model of `plant`.
    /// The MPC's torque limits are the calibration's.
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
        Ok(Self {
            core,
            mpc,
            previous_assist_nm: 0.0,
            previous_reference_rad: None,
            last: None,
            counts: MpcCounts::default(),
            max_assist_nm: calibration.limits.max_assist_nm,
            max_rate_nm_per_s: calibration.limits.max_rate_nm_per_s,
            authority_nm: calibration.limits.max_assist_nm,
            authority_ramp_nm_per_s: calibration.limits.fault_ramp_nm_per_s,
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
        self.last.as_ref()
    }

    /// How the steps went so far.
    pub fn counts(&self) -> MpcCounts {
        self.counts
    }

    /// Steps the core spent faulted or recovering.
    pub fn fault_steps(&self) -> u64 {
        self.core.fault_steps()
    }

    /// The tracker, for fault injection in tests.
    pub fn tracker_mut(&mut self) -> &mut MpcTracker {
        &mut self.mpc
    }
}

impl EpsController for PersonalizedMpcController {
    fn name(&self) -> &str {
        "personalized-mpc"
    }

    fn step(&mut self, sensors: &EcuSensors) -> EcuOutput {
        let out = self.core.core_step(sensors);
        let faulted = matches!(out.status, Status::Fault(_) | Status::Recovering);
        self.authority_nm = if faulted {
            out.assist_torque_nm.abs()
        } else {
            (self.authority_nm + self.authority_ramp_nm_per_s * CONTROL_PERIOD_S)
                .min(self.max_assist_nm)
        };
        let assist = match out.status {
            Status::Fault(_) | Status::Recovering => {
                self.counts.core_fault += 1;
                self.previous_reference_rad = None;
                // The MPC does not run meanwhile: its estimate would be stale on recovery.
                self.mpc.reset();
                out.assist_torque_nm
            }
            Status::Ok | Status::Limited => {
                // The core's reference is for the column angle (it feeds back θ - T_tb/k_tb), and
                // the MPC predicts and tracks the column with the torsion-bar torque held, so the
                // reference goes in unchanged; its rate (the core shapes it rate- and
                // acceleration-limited, so the difference is clean) is the preview.
                let reference = out.position_reference_rad;
                let reference_rate = self
                    .previous_reference_rad
                    .map_or(0.0, |r| (reference - r) / CONTROL_PERIOD_S);
                self.previous_reference_rad = Some(reference);
                let m = self.mpc.step(&MpcInput {
                    target_angle_rad: reference,
                    target_rate_radps: reference_rate,
                    steering_wheel_angle_rad: sensors.steering_wheel_angle_rad,
                    steering_wheel_rate_radps: sensors.steering_wheel_rate_radps,
                    torsion_bar_torque_nm: sensors.torsion_bar_torque_nm,
                    speed_mps: sensors.speed_mps,
                    previous_assist_torque_nm: self.previous_assist_nm,
                    fallback_assist_torque_nm: out.assist_torque_nm,
                });
                match m.status {
                    steerfeel_mpc::MpcStatus::Solved => self.counts.solved += 1,
                    steerfeel_mpc::MpcStatus::SolvedUnconstrained => self.counts.unconstrained += 1,
                    steerfeel_mpc::MpcStatus::ClippedUnconstrained => self.counts.clipped += 1,
                    steerfeel_mpc::MpcStatus::Fallback(_) => self.counts.fallback += 1,
                }
                self.last = Some(m);
                m.assist_torque_nm
            }
        };
        // One limiter on whatever was chosen, so a switch between the MPC's move and the core's
        // (PID or fault-ramp) output never steps the torque: the command is held within the core's
        // authority (the full limit, or the ramp back up after a fault), then the rate window
        // around the last output wins (the authority can drop at once when the core faults), then
        // the hard magnitude limit, which the last output already met.
        let max_step = self.max_rate_nm_per_s * CONTROL_PERIOD_S;
        let assist = assist
            .clamp(-self.authority_nm, self.authority_nm)
            .clamp(
                self.previous_assist_nm - max_step,
                self.previous_assist_nm + max_step,
            )
            .clamp(-self.max_assist_nm, self.max_assist_nm);
        self.previous_assist_nm = assist;
        EcuOutput {
            assist_torque_nm: assist,
            signals: feel_signals(&out),
        }
    }
}

//! The MPC behind `steerfeel-core`'s tracker seam: [`MpcPositionTracker`] implements
//! [`PositionTracker`], so the controller's authority ramp, output limiter and fault handling
//! govern the MPC exactly as they govern the built-in PID.
//!
//! Each step the core's position reference goes to the MPC, which predicts the column and returns an
//! assist torque; the tracker reports it through the seam as the nominal position that stands for
//! that torque ([`TrackerInput::nominal_position_for`]), so the core's inverse steering map turns it
//! back into the same command. The core's PID runs beside it every step, warm, and its command is
//! the MPC's fallback for any step whose QP cannot be trusted. The core calls
//! [`PositionTracker::reset`] when it restarts after a fault, which clears both the PID and the
//! MPC's estimator; during a fault the core does not call the tracker at all.

use steerfeel_core::position_loop::PidTracker;
use steerfeel_core::{PositionTracker, TrackerInput, TrackerOutput};

use crate::tracker::{MpcInput, MpcOutput, MpcStatus, MpcTracker};

/// How the MPC's steps went.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TrackerCounts {
    /// Steps clarabel solved.
    pub solved: u64,
    /// Steps whose unconstrained optimum was feasible (no solver call).
    pub unconstrained: u64,
    /// Steps whose unconstrained optimum was clipped into the constraints.
    pub clipped: u64,
    /// Steps that fell back to the PID.
    pub fallback: u64,
}

/// The MPC as a [`PositionTracker`], with the PID as its fallback.
#[derive(Debug)]
pub struct MpcPositionTracker {
    mpc: MpcTracker,
    pid: PidTracker,
    last: Option<MpcOutput>,
    counts: TrackerCounts,
}

impl MpcPositionTracker {
    /// The MPC `mpc` with the fallback PID `pid` (built from the same calibration the core runs).
    pub fn new(mpc: MpcTracker, pid: PidTracker) -> Self {
        Self {
            mpc,
            pid,
            last: None,
            counts: TrackerCounts::default(),
        }
    }

    /// The MPC's last output (`None` before the first step).
    pub fn last_output(&self) -> Option<&MpcOutput> {
        self.last.as_ref()
    }

    /// How the steps went so far.
    pub fn counts(&self) -> TrackerCounts {
        self.counts
    }

    /// The MPC, e.g. for fault injection in tests.
    pub fn mpc_mut(&mut self) -> &mut MpcTracker {
        &mut self.mpc
    }
}

impl PositionTracker for MpcPositionTracker {
    fn track(&mut self, input: &TrackerInput) -> TrackerOutput {
        let pid = self.pid.track(input);
        // The core's reference is for the column angle (it feeds back theta - T_tb/k_tb) and the
        // MPC tracks the column with the torsion-bar torque held, so the reference goes in as it
        // is, with its shaped rate as the preview. The torque held is what the core cancels, its
        // low-passed estimate of what the driver supplies: the measured one would close the loop
        // through the steering wheel's mode on the torsion bar (hands off, phase margins of
        // 11-26 deg; docs/loop-margins.md).
        let out = self.mpc.step(&MpcInput {
            target_angle_rad: input.reference_rad,
            target_rate_radps: input.reference_rate_radps,
            steering_wheel_angle_rad: input.steering_wheel_angle_rad,
            steering_wheel_rate_radps: input.steering_wheel_rate_radps,
            torsion_bar_torque_nm: input.torsion_bar_torque_nm,
            held_torsion_bar_torque_nm: Some(input.cancellation_torque_nm),
            speed_mps: input.speed_mps,
            previous_assist_torque_nm: input.last_assist_nm,
            fallback_assist_torque_nm: input.assist_command_nm(pid.nominal_position_rad),
        });
        self.last = Some(out);
        match out.status {
            MpcStatus::Solved => self.counts.solved += 1,
            MpcStatus::SolvedUnconstrained => self.counts.unconstrained += 1,
            MpcStatus::ClippedUnconstrained => self.counts.clipped += 1,
            MpcStatus::Fallback(_) => {
                self.counts.fallback += 1;
                return pid;
            }
        }
        let nominal = input.nominal_position_for(out.assist_torque_nm);
        TrackerOutput {
            nominal_position_rad: nominal,
            ff_rad: input.reference_rad,
            p_rad: nominal - input.reference_rad,
            i_rad: 0.0,
            d_rad: 0.0,
        }
    }

    fn reset(&mut self, measured_rad: f64) {
        self.pid.reset(measured_rad);
        self.mpc.reset();
    }
}

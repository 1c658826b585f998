//! `MpcTracker`: one MPC step per control period for the steering-position loop, with the PID's
//! output as the fallback whenever the QP cannot be trusted.
//!
//! Each step: check the inputs, pick the speed bin's condensed QP, estimate the unmeasured column
//! state and the driver's hand torque from the torsion-bar torque, form the linear term, solve
//! (clarabel, or the precomputed unconstrained optimum when it is feasible and the policy allows),
//! and return the first move, or else the fallback as it came. The tracker keeps only what its QP's
//! constraints need; the output limiter is the controller's (`steerfeel-core`), which acts on every
//! tracker's command alike (see [`crate::MpcPositionTracker`]).

use std::time::Instant;

use clarabel::solver::SolverStatus;
use nalgebra::{DVector, Vector3, Vector6};
use steerfeel_core::SingleTrack;

use crate::condensed::{CondensedQp, Z_LEN, Z_PREVIOUS, Z_STEADY, Z_TARGET, Z_TARGET_RATE};
use crate::config::{MpcConfig, Prediction, QpPolicy};
use crate::error::MpcError;
use crate::model::SteeringModel;
use crate::observer::ObserverGain;
use crate::qp::QpSolver;

/// The QP's constraints on the first move, in physical units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoveConstraints {
    /// Largest magnitude (Nm).
    pub max_torque_nm: f64,
    /// Largest change from the previous applied command in one control period (Nm).
    pub max_step_nm: f64,
}

impl MoveConstraints {
    /// The point of the constraint set nearest to `move_nm`: the rate window around `previous_nm`,
    /// then the magnitude limit (which wins when the previous command was itself outside it).
    pub fn clip(&self, move_nm: f64, previous_nm: f64) -> f64 {
        move_nm
            .clamp(
                previous_nm - self.max_step_nm,
                previous_nm + self.max_step_nm,
            )
            .clamp(-self.max_torque_nm, self.max_torque_nm)
    }

    /// Whether `move_nm` meets both constraints after `previous_nm` (with a rounding allowance).
    pub fn admits(&self, move_nm: f64, previous_nm: f64) -> bool {
        move_nm.abs() <= self.max_torque_nm + 1e-9
            && (move_nm - previous_nm).abs() <= self.max_step_nm + 1e-9
    }
}

/// What the tracker sees each step (all at the column, SI units, ISO 8855 signs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MpcInput {
    /// Target angle (rad): the steering wheel's, or the column's with
    /// [`Prediction::ColumnHeldTorsionBar`].
    pub target_angle_rad: f64,
    /// Rate of the target (rad/s): the short preview, the target is extrapolated with it over
    /// the horizon. 0 holds the target.
    pub target_rate_radps: f64,
    /// Measured steering-wheel angle (rad).
    pub steering_wheel_angle_rad: f64,
    /// Measured steering-wheel rate (rad/s).
    pub steering_wheel_rate_radps: f64,
    /// Measured torsion-bar torque (Nm), positive when the driver turns left.
    pub torsion_bar_torque_nm: f64,
    /// The torsion-bar torque the column prediction holds over the horizon
    /// ([`Prediction::ColumnHeldTorsionBar`]; unused with [`Prediction::SteeringWheel`]), Nm;
    /// `None` holds the measured one. The observer reads the measured torque either way. Behind
    /// the core's seam this is the core's cancellation estimate, the measured torque low-passed
    /// ([`crate::MpcPositionTracker`]): held at the measured value, the steering wheel's mode on the
    /// torsion bar (about 9.5 Hz hands off) passes straight into the move.
    pub held_torsion_bar_torque_nm: Option<f64>,
    /// Vehicle speed (m/s).
    pub speed_mps: f64,
    /// Assist torque command applied in the previous control period (Nm).
    pub previous_assist_torque_nm: f64,
    /// What the PID position loop commands this step; returned as it is when the MPC falls back.
    pub fallback_assist_torque_nm: f64,
}

/// Why a step returned the fallback instead of the MPC's move.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FallbackReason {
    /// An input was NaN or infinite.
    NonFiniteInput,
    /// clarabel certified the constraints infeasible (e.g. a previous command outside the limits).
    Infeasible,
    /// clarabel hit its iteration cap.
    IterationLimit,
    /// The solve went over `solve_time_limit_s`.
    TooSlow,
    /// clarabel stopped on a numerical error, lack of progress or another failure status.
    SolverFailed,
    /// clarabel returned a non-finite move.
    NonFiniteSolution,
    /// clarabel refused the step's data update.
    DataUpdateRejected,
}

/// How the step's assist torque was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MpcStatus {
    /// clarabel solved the constrained QP.
    Solved,
    /// The unconstrained optimum was feasible, so it is the QP's optimum; clarabel was not called
    /// ([`QpPolicy::WhenConstrained`] only).
    SolvedUnconstrained,
    /// The unconstrained optimum broke a constraint and its first move was clipped into the limits
    /// instead of solving the QP ([`QpPolicy::ClipUnconstrained`] only): the MPC's move, not the
    /// QP's optimum.
    ClippedUnconstrained,
    /// The fallback (PID) torque was returned.
    Fallback(FallbackReason),
}

impl MpcStatus {
    /// True when the output came from the MPC.
    pub fn is_solved(&self) -> bool {
        !matches!(self, MpcStatus::Fallback(_))
    }
}

/// One step's result and its intermediate terms, for logging.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MpcOutput {
    /// Assist torque command at the column (Nm): the MPC's move, within the QP's torque and rate
    /// constraints, or the fallback torque as it was given.
    pub assist_torque_nm: f64,
    /// Where the command came from.
    pub status: MpcStatus,
    /// clarabel iterations (0 when clarabel did not run).
    pub iterations: u32,
    /// Wall-clock time of the step, estimator and solve included (s).
    pub solve_time_s: f64,
    /// The MPC's first move before clipping (Nm); NaN when it fell back before solving.
    pub unlimited_move_nm: f64,
    /// Speed the prediction model is linearized at (m/s).
    pub model_speed_mps: f64,
    /// Estimated driver hand torque, held over the horizon (Nm); NaN on a non-finite input.
    pub hand_torque_estimate_nm: f64,
    /// Estimated lumped column torque (friction, lag, model error), held over the horizon (Nm).
    pub column_torque_estimate_nm: f64,
    /// Steady-state assist for the target at the estimated disturbances (Nm).
    pub steady_state_assist_nm: f64,
}

/// The intermediate terms of one step, before the solve.
#[derive(Debug, Clone, Copy)]
struct StepTerms {
    model_speed_mps: f64,
    hand_nm: f64,
    column_nm: f64,
    steady_nm: f64,
}

impl StepTerms {
    const UNKNOWN: Self = Self {
        model_speed_mps: f64::NAN,
        hand_nm: f64::NAN,
        column_nm: f64::NAN,
        steady_nm: f64::NAN,
    };
}

/// The MPC steering-position tracker: calibration, the per-speed QPs, the solver and the small
/// estimator state.
#[derive(Debug)]
pub struct MpcTracker {
    config: MpcConfig,
    model: SteeringModel,
    constraints: MoveConstraints,
    bins: Vec<CondensedQp>,
    observers: Vec<ObserverGain>,
    bin: usize,
    /// The bin whose Hessian clarabel holds; `None` after a refused update.
    solver_bin: Option<usize>,
    qp: QpSolver,
    z: DVector<f64>,
    unconstrained: DVector<f64>,
    estimate: Option<Vector6<f64>>,
    injected_faults: u32,
}

impl MpcTracker {
    /// Validates `config` and `model`, linearizes and condenses the QP on every speed bin, and sets
    /// up clarabel. All the heavy work is here, none in `step`.
    pub fn new(config: MpcConfig, model: SteeringModel) -> Result<Self, MpcError> {
        config.validate()?;
        model.validate()?;
        let top_speed_mps = (config.speed_bin_count() - 1) as f64 * config.speed_bin_width_mps;
        if model
            .vehicle
            .critical_speed_mps()
            .is_some_and(|critical| critical <= top_speed_mps)
        {
            return Err(MpcError::InvalidModel {
                field: "vehicle",
                reason: "oversteers with a critical speed inside the speed bins: no steady state to linearize about",
            });
        }
        let bins = (0..config.speed_bin_count())
            .map(|i| CondensedQp::build(&model, &config, i as f64 * config.speed_bin_width_mps))
            .collect::<Result<Vec<_>, _>>()?;
        let observers = bins
            .iter()
            .map(|bin| ObserverGain::design(&model, &config, bin.speed_mps))
            .collect::<Result<Vec<_>, _>>()?;
        let qp = QpSolver::new(&config, &bins[0].hessian_upper)?;
        let n = config.horizon_steps;
        Ok(Self {
            constraints: MoveConstraints {
                max_torque_nm: config.assist_limit_nm,
                max_step_nm: config.assist_rate_limit_nm_per_s * config.control_period_s,
            },
            config,
            model,
            bins,
            observers,
            bin: 0,
            solver_bin: Some(0),
            qp,
            z: DVector::zeros(Z_LEN),
            unconstrained: DVector::zeros(n),
            estimate: None,
            injected_faults: 0,
        })
    }

    /// The calibration in use.
    pub fn config(&self) -> &MpcConfig {
        &self.config
    }

    /// The physical model in use.
    pub fn model(&self) -> &SteeringModel {
        &self.model
    }

    /// The QP's constraints on the first move, which every move of the MPC's own meets.
    pub fn constraints(&self) -> MoveConstraints {
        self.constraints
    }

    /// The condensed QP the tracker would use at `speed_mps` (ignoring hysteresis).
    pub fn condensed_at(&self, speed_mps: f64) -> &CondensedQp {
        &self.bins[self.nearest_bin(speed_mps)]
    }

    /// Forgets the estimator's history (e.g. after the loop was switched off).
    pub fn reset(&mut self) {
        self.estimate = None;
    }

    /// Test hook: the next `steps` steps run clarabel with a one-iteration cap, so they fail inside
    /// the solver (status `MaxIterations`) and must fall back.
    pub fn inject_solver_faults(&mut self, steps: u32) {
        self.injected_faults = steps;
    }

    fn nearest_bin(&self, speed_mps: f64) -> usize {
        let index = (speed_mps.abs() / self.config.speed_bin_width_mps).round();
        // speed is finite here; the cast saturates and min() keeps it in range.
        (index as usize).min(self.bins.len() - 1)
    }

    fn select_bin(&mut self, speed_mps: f64) {
        let centre = self.bins[self.bin].speed_mps;
        let reach = 0.5 * self.config.speed_bin_width_mps + self.config.speed_hysteresis_mps;
        if (speed_mps.abs() - centre).abs() > reach {
            self.bin = self.nearest_bin(speed_mps);
        }
    }

    /// One control period. Never panics; allocates only inside clarabel's solve; its time is
    /// bounded by `max_iterations` (and `solve_time_limit_s` if set).
    pub fn step(&mut self, input: &MpcInput) -> MpcOutput {
        let started = Instant::now();
        let previous = input.previous_assist_torque_nm;
        let finite = [
            input.target_angle_rad,
            input.target_rate_radps,
            input.steering_wheel_angle_rad,
            input.steering_wheel_rate_radps,
            input.torsion_bar_torque_nm,
            input.held_torsion_bar_torque_nm.unwrap_or(0.0),
            input.speed_mps,
            previous,
        ]
        .iter()
        .all(|v| v.is_finite());
        if !finite {
            self.reset();
            let status = MpcStatus::Fallback(FallbackReason::NonFiniteInput);
            return self.finish(input, status, 0, started, f64::NAN, StepTerms::UNKNOWN);
        }
        self.select_bin(input.speed_mps);

        let measured = Vector3::new(
            input.steering_wheel_angle_rad,
            input.steering_wheel_rate_radps,
            input.torsion_bar_torque_nm,
        );
        let model_speed = self.bins[self.bin].speed_mps;
        // The saturating road load's excess over the linear model's, as a known column torque at
        // the column angle the last estimate had (0 with a linear road load).
        let estimate = match &self.estimate {
            Some(last) => {
                let excess = self.model.road_load_excess_nm(model_speed, last[2]);
                self.observers[self.bin].update(last, previous + excess, &measured)
            }
            None => ObserverGain::initial_state(&self.model, &measured),
        };
        let excess_nm = self.model.road_load_excess_nm(model_speed, estimate[2]);
        self.estimate = Some(estimate);
        let bin = &self.bins[self.bin];
        let (column_input_nm, steady_nm) = match self.config.prediction {
            Prediction::SteeringWheel => (
                estimate[5] + excess_nm,
                self.model.steady_state_assist_nm(
                    bin.speed_mps,
                    input.target_angle_rad,
                    estimate[4],
                    estimate[5] + excess_nm,
                ),
            ),
            // The column model's second disturbance is the held torsion-bar torque plus the
            // estimated column torque.
            Prediction::ColumnHeldTorsionBar => {
                let held = input
                    .held_torsion_bar_torque_nm
                    .unwrap_or(input.torsion_bar_torque_nm);
                (
                    held + estimate[5] + excess_nm,
                    self.model.steady_state_column_assist_nm(
                        bin.speed_mps,
                        input.target_angle_rad,
                        held,
                        estimate[5] + excess_nm,
                    ),
                )
            }
        };
        let terms = StepTerms {
            model_speed_mps: bin.speed_mps,
            hand_nm: estimate[4],
            column_nm: estimate[5],
            steady_nm,
        };
        for i in 0..5 {
            self.z[i] = estimate[i];
        }
        self.z[5] = column_input_nm;
        self.z[Z_TARGET] = input.target_angle_rad;
        self.z[Z_TARGET_RATE] = input.target_rate_radps;
        self.z[Z_PREVIOUS] = previous;
        self.z[Z_STEADY] = terms.steady_nm;

        let inject = self.injected_faults > 0;
        let policy = self.config.qp_policy;
        if policy != QpPolicy::Always && !inject {
            self.unconstrained
                .gemv(1.0, &bin.unconstrained_gain, &self.z, 0.0);
            let first = self.unconstrained[0];
            if self.is_feasible(previous) {
                let status = MpcStatus::SolvedUnconstrained;
                return self.finish(input, status, 0, started, first, terms);
            }
            if policy == QpPolicy::ClipUnconstrained {
                // `finish` clips the first move into the QP's constraints.
                let status = MpcStatus::ClippedUnconstrained;
                return self.finish(input, status, 0, started, first, terms);
            }
        }

        for (q, row) in self
            .qp
            .linear_term_mut()
            .iter_mut()
            .zip(bin.linear_map.row_iter())
        {
            *q = row.iter().zip(self.z.iter()).map(|(a, b)| a * b).sum();
        }
        if self.solver_bin != Some(self.bin) {
            let accepted = self.qp.set_hessian(&bin.hessian_upper);
            self.solver_bin = accepted.then_some(self.bin);
        }
        let fallback = |reason| MpcStatus::Fallback(reason);
        if self.solver_bin.is_none() {
            let status = fallback(FallbackReason::DataUpdateRejected);
            return self.finish(input, status, 0, started, f64::NAN, terms);
        }
        if inject {
            self.injected_faults -= 1;
        }
        if self
            .qp
            .set_iteration_cap_fault(inject, &self.config)
            .is_err()
        {
            let status = fallback(FallbackReason::SolverFailed);
            return self.finish(input, status, 0, started, f64::NAN, terms);
        }
        let Some(result) = self.qp.solve(previous) else {
            let status = fallback(FallbackReason::DataUpdateRejected);
            return self.finish(input, status, 0, started, f64::NAN, terms);
        };
        let too_slow = self
            .config
            .solve_time_limit_s
            .is_some_and(|limit| started.elapsed().as_secs_f64() > limit);
        let reason = match result.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => None,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                Some(FallbackReason::Infeasible)
            }
            SolverStatus::MaxIterations => Some(FallbackReason::IterationLimit),
            SolverStatus::MaxTime => Some(FallbackReason::TooSlow),
            _ => Some(FallbackReason::SolverFailed),
        }
        .or(too_slow.then_some(FallbackReason::TooSlow))
        .or((!result.first_move_nm.is_finite()).then_some(FallbackReason::NonFiniteSolution));
        let status = reason.map_or(MpcStatus::Solved, fallback);
        self.finish(
            input,
            status,
            result.iterations,
            started,
            result.first_move_nm,
            terms,
        )
    }

    /// Whether the unconstrained optimum in `self.unconstrained` meets every constraint.
    fn is_feasible(&self, previous_nm: f64) -> bool {
        let limit = self.config.assist_limit_nm;
        let mut last = previous_nm;
        for (k, &u) in self.unconstrained.iter().enumerate() {
            let max_change = self.config.assist_rate_limit_nm_per_s * self.config.interval_s(k);
            if !(u.abs() <= limit && (u - last).abs() <= max_change) {
                return false;
            }
            last = u;
        }
        true
    }

    /// The output: the MPC's move (clipped into the constraints when unconstrained-and-clipped,
    /// and projected onto them when the QP solved it: the interior-point solver meets them only to
    /// its tolerance, found 1.0e-6 Nm over a 62 Nm limit by `tests/limits.rs`), else the fallback
    /// as it came.
    fn finish(
        &self,
        input: &MpcInput,
        status: MpcStatus,
        iterations: u32,
        started: Instant,
        first_move_nm: f64,
        terms: StepTerms,
    ) -> MpcOutput {
        let assist_torque_nm = match status {
            MpcStatus::ClippedUnconstrained | MpcStatus::Solved => self
                .constraints
                .clip(first_move_nm, input.previous_assist_torque_nm),
            MpcStatus::SolvedUnconstrained => first_move_nm,
            MpcStatus::Fallback(_) => input.fallback_assist_torque_nm,
        };
        MpcOutput {
            assist_torque_nm,
            status,
            iterations,
            solve_time_s: started.elapsed().as_secs_f64(),
            unlimited_move_nm: first_move_nm,
            model_speed_mps: terms.model_speed_mps,
            hand_torque_estimate_nm: terms.hand_nm,
            column_torque_estimate_nm: terms.column_nm,
            steady_state_assist_nm: terms.steady_nm,
        }
    }
}

//! The 1 kHz step: the paper's three modules in a row (Fig. 4), with return-to-center, the output
//! limiter and fault handling.
//!
//! ```text
//! T_tb ─► intended = T_tb − hysteresis(θ, ω, v) ─► feel map (blended over styles) ─► a*
//! a*, actual intensity ─► vehicle loop (PID + feedthrough) ─► inverse chassis map ─► θ*
//! θ*, return-to-center ─► reference θ_ref ─► position tracker (PID, or any PositionTracker)
//!   ─► inverse steering map − T_tb ─► (grip-limit handover) ─► limiter ─► assist torque
//! ```
//!
//! Where the tires are saturated, the output is handed over to a conventional assist and back
//! ([`crate::grip_limit`]).
//!
//! Faults: a non-finite or implausible input (or, defensively, a non-finite internal result) sets
//! [`Status::Fault`]; the output then ramps to zero at `limits.fault_ramp_nm_per_s`, never by a step.
//! After the inputs have been valid for `input_limits.recovery_time_s`, the controller restarts from
//! the measurements and its authority envelope grows back at the same ramp rate.

use crate::config::ControllerConfig;
use crate::fault::{check_input, FaultKind, InputFault, InputField};
use crate::feel_map::StyleBlend;
use crate::hysteresis::{self, HysteresisState};
pub use crate::input::StepInput;
use crate::intensity::IntensityBlend;
use crate::limiter::LimitDirection;
use crate::limiter::{limit, StepLimits};
pub use crate::output::{Status, StepOutput};
use crate::position_loop::{hold_parameters, PidTracker, PositionTracker, TrackerInput};
use crate::return_to_center::{self, ReturnToCenterState};
use crate::vehicle_loop::{self, VehicleLoopInput, VehicleLoopState};
use crate::Style;

/// Below this the bumpless-transfer offset snaps to zero, rad: far below any angle sensor's
/// resolution, and it spares the decay's multiply once the offset is gone.
const TRANSFER_OFFSET_SNAP_RAD: f64 = 1e-9;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    /// No valid step yet: initialize from the first valid measurement.
    Fresh,
    Running,
    /// Faulted; counts valid steps toward recovery.
    Faulted {
        valid_steps: u32,
    },
}

/// The controller's memory between steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerState {
    core: CoreState,
    tracker: PidTracker,
}

/// Everything but the built-in tracker (kept apart so `step` can lend both without a copy).
#[derive(Debug, Clone, Copy, PartialEq)]
struct CoreState {
    mode: Mode,
    hysteresis: HysteresisState,
    blend: StyleBlend,
    vehicle: VehicleLoopState,
    rtc: ReturnToCenterState,
    estimate: crate::estimate::EstimateState,
    reference_rad: f64,
    reference_rate_radps: f64,
    target_intensity_mps2: f64,
    target_intensity_rate: f64,
    target_intensity_rate_lowpassed: f64,
    last_torque_nm: f64,
    last_assist_nm: f64,
    last_limited: LimitDirection,
    authority_nm: f64,
    grip_limit: crate::grip_limit::GripLimitState,
    transfer_offset_rad: f64,
    /// The column angle of the last step, rad (the twist rate's difference).
    last_column_angle_rad: f64,
    /// The torsion bar's twist rate, low-passed, rad/s.
    twist_rate_radps: f64,
}

impl ControllerState {
    /// A fresh state: starts on the normal style's map, full authority; the first valid step
    /// initializes the references from the measurements.
    pub fn new(config: &ControllerConfig) -> Self {
        Self {
            core: CoreState {
                mode: Mode::Fresh,
                hysteresis: HysteresisState::default(),
                blend: StyleBlend::new(Style::Normal),
                vehicle: VehicleLoopState::default(),
                rtc: ReturnToCenterState::default(),
                estimate: crate::estimate::EstimateState::default(),
                reference_rad: 0.0,
                reference_rate_radps: 0.0,
                target_intensity_mps2: 0.0,
                target_intensity_rate: 0.0,
                target_intensity_rate_lowpassed: 0.0,
                last_torque_nm: 0.0,
                last_assist_nm: 0.0,
                last_limited: LimitDirection::None,
                authority_nm: config.calibration().limits.max_assist_nm,
                grip_limit: crate::grip_limit::GripLimitState::default(),
                transfer_offset_rad: 0.0,
                last_column_angle_rad: 0.0,
                twist_rate_radps: 0.0,
            },
            tracker: PidTracker::new(config.calibration().position_loop, config.dt_s()),
        }
    }

    /// Like [`ControllerState::new`] but starting fully on `style`'s map (no initial blend).
    pub fn with_style(config: &ControllerConfig, style: Style) -> Self {
        let mut s = Self::new(config);
        s.core.blend = StyleBlend::new(style);
        s
    }

    /// Weights of the three styles' maps (in [`Style::ALL`] order).
    pub fn style_weights(&self) -> [f64; 3] {
        self.core.blend.weights
    }

    /// The previous assist output, Nm.
    pub fn last_assist_nm(&self) -> f64 {
        self.core.last_assist_nm
    }
}

impl CoreState {
    /// Restarts the dynamic parts from the measurements (keeps the style blend and last output).
    fn restart<T: PositionTracker>(
        &mut self,
        cal: &crate::calibration::Calibration,
        input: &StepInput,
        tracker: &mut T,
    ) {
        self.estimate =
            crate::estimate::EstimateState::new(&cal.estimate, &cal.vehicle, &measured(input));
        self.hysteresis = HysteresisState::default();
        self.hysteresis.acceleration =
            crate::filters::FilteredDerivative::new(input.steering_wheel_rate_radps);
        self.vehicle = VehicleLoopState::default();
        self.rtc = ReturnToCenterState {
            torque_filtered_nm: input.torsion_bar_torque_nm,
            desired_angle_rad: input.column_angle_rad,
            last_reference_rad: input.column_angle_rad,
            ..ReturnToCenterState::default()
        };
        // The reference restarts from the signal the position loop feeds back, so a restart under
        // load (the column twisted against the wheel) does not step the error.
        self.reference_rad = input.column_angle_rad;
        self.reference_rate_radps = 0.0;
        self.grip_limit = crate::grip_limit::GripLimitState::default();
        self.transfer_offset_rad = 0.0;
        self.last_torque_nm = input.torsion_bar_torque_nm;
        self.last_column_angle_rad = input.column_angle_rad;
        self.twist_rate_radps = 0.0;
        tracker.reset(input.column_angle_rad);
        self.mode = Mode::Running;
    }
}

/// The raw measurements of `input` that the estimates read.
fn measured(input: &StepInput) -> crate::estimate::Measured {
    crate::estimate::Measured {
        column_angle_rad: input.column_angle_rad,
        torque_nm: input.torsion_bar_torque_nm,
        speed_mps: input.speed_mps,
        lateral_accel_mps2: input.lateral_accel_mps2,
        yaw_rate_radps: input.yaw_rate_radps,
    }
}

/// One 1 ms step with the built-in PID position tracker. Never panics, never allocates, never
/// returns a non-finite torque.
pub fn step(
    config: &ControllerConfig,
    state: &mut ControllerState,
    input: &StepInput,
) -> StepOutput {
    step_core(config, &mut state.core, input, &mut state.tracker)
}

/// One step with an external position tracker in place of the built-in PID (the MPC seam, see
/// [`crate::position_loop`]). Everything else (maps, loops, limiter, faults) is the same.
pub fn step_with_tracker<T: PositionTracker>(
    config: &ControllerConfig,
    state: &mut ControllerState,
    input: &StepInput,
    tracker: &mut T,
) -> StepOutput {
    step_core(config, &mut state.core, input, tracker)
}

fn step_core<T: PositionTracker>(
    config: &ControllerConfig,
    state: &mut CoreState,
    input: &StepInput,
    tracker: &mut T,
) -> StepOutput {
    let cal = config.calibration();
    let dt = config.dt_s();
    let ramp_step = cal.limits.fault_ramp_nm_per_s * dt;

    if let Err(fault) = check_input(&cal.input_limits, input) {
        return fault_step(config, state, Status::Fault(fault), input.style);
    }
    match state.mode {
        Mode::Fresh => state.restart(cal, input, tracker),
        Mode::Faulted { valid_steps } => {
            let n = valid_steps.saturating_add(1);
            if n < config.recovery_steps {
                state.mode = Mode::Faulted { valid_steps: n };
                return fault_step(config, state, Status::Recovering, input.style);
            }
            state.restart(cal, input, tracker);
        }
        Mode::Running => {}
    }
    state.authority_nm = (state.authority_nm + ramp_step).min(cal.limits.max_assist_nm);

    let v = input.speed_mps;
    let theta = input.steering_wheel_angle_rad;
    let t_tb = input.torsion_bar_torque_nm;
    let est = state.estimate.update(
        &cal.estimate,
        &cal.vehicle,
        &config.estimate_coefficients,
        &measured(input),
        dt,
    );

    // Module 1: intended torque and target intensity.
    let hyst = hysteresis::update(
        &cal.hysteresis,
        &mut state.hysteresis,
        theta,
        input.steering_wheel_rate_radps,
        v,
        config.accel_coefficient,
        dt,
    );
    // The torsion bar carries the hand torque minus what accelerates and damps the wheel itself;
    // adding that back gives the driver's hand torque, so the wheel's own inertia reaction (large
    // hands off, when the column moves) never reads as a driver input.
    let hand = t_tb
        + cal.vehicle.steering_wheel_inertia_kg_m2 * hyst.acceleration_radps2
        + cal.vehicle.steering_wheel_damping_nm_s_per_rad * input.steering_wheel_rate_radps;
    let intended = hand - hyst.total_nm();
    state.blend.advance(input.style, config.blend_rate_per_step);
    // The maps at this speed: the target for the intended torque, and the gradients the virtual
    // wheel renders (at 0 g and at the intensity it has reached).
    let feel = state
        .blend
        .evaluate(&cal.feel, intended, v, state.target_intensity_mps2);
    let map_target = feel.target_mps2;
    // One blend of angle and lateral acceleration, for the estimate the loop closes on and for
    // the measurement the grip check reads.
    let blend = IntensityBlend::new(&cal.vehicle, &cal.intensity, theta, v);
    let intensity = blend.of(est.lateral_accel_mps2);
    // The torsion bar's twist rate: the rim's rate minus the column's, low-passed (only where
    // the calibration damps across the bar).
    if config.twist_damping_on {
        let column_rate = (input.column_angle_rad - state.last_column_angle_rad) / dt;
        state.last_column_angle_rad = input.column_angle_rad;
        state.twist_rate_radps += config.twist_rate_coefficient
            * (input.steering_wheel_rate_radps - column_rate - state.twist_rate_radps);
    }
    let twist_rate = state.twist_rate_radps;
    // A wheel let go (as return-to-center saw it last step) has no hand to damp against across
    // the bar: there the transient damping acts alone.
    let let_go = state.rtc.let_go;
    // The inverse chassis map's gain at this speed, for the virtual wheel and the vehicle loop.
    let angle_per_intensity = vehicle_loop::angle_per_intensity(&cal.vehicle_loop, v);
    let target_intensity = virtual_wheel(
        config,
        state,
        &feel,
        angle_per_intensity,
        twist_rate,
        let_go,
        v,
    );
    // The grip-limit handover's weight as the last step left it (this step's is decided below,
    // from this step's grip factor). Fully handed over to the conventional assist, the
    // personalized law's states track the car, not what the map asked of a saturated tire
    // (bumpless transfer): the virtual wheel holds the intensity achieved, so at the handback the
    // vehicle loop's error starts at zero. While the weight ramps either way they run on their
    // own, so a transfer never kicks the law that is still in the output.
    let handed_over = state.grip_limit.weight();
    let tracking = state.grip_limit.ramp >= 1.0;
    let target_intensity = if tracking {
        state.target_intensity_mps2 = intensity;
        state.target_intensity_rate = 0.0;
        intensity
    } else {
        target_intensity
    };

    // Module 2: vehicle-motion loop.
    let vl = vehicle_loop::update(
        &cal.vehicle_loop,
        &mut state.vehicle,
        &VehicleLoopInput {
            target_mps2: target_intensity,
            actual_mps2: intensity,
            measured_mps2: blend.of(input.lateral_accel_mps2),
            steering_wheel_angle_rad: theta,
            speed_mps: v,
            angle_per_intensity_rad_per_mps2: angle_per_intensity,
            freeze_integrator: state.rtc.activation > 0.0
                || state.last_limited != LimitDirection::None
                || handed_over > 0.0,
            measured_weight: blend.weight,
            correction_weight: 1.0 - handed_over,
        },
        &config.vehicle_coefficients,
        dt,
    );
    // Bumpless transfer of the angle: fully handed over, an offset takes up the difference between
    // the wheel and the vehicle loop's target angle (on a saturated tire the wheel is past what
    // the linear map gives for the intensity achieved); otherwise it decays over
    // `grip_limit.transfer_decay_s`, while the vehicle loop's integrator, frozen until the
    // handback, takes the model error over.
    if tracking {
        state.transfer_offset_rad = input.column_angle_rad - vl.target_angle_rad;
    } else if state.transfer_offset_rad != 0.0 {
        state.transfer_offset_rad *= config.transfer_decay_per_step;
        if libm::fabs(state.transfer_offset_rad) < TRANSFER_OFFSET_SNAP_RAD {
            state.transfer_offset_rad = 0.0;
        }
    }
    let target_angle = vl.target_angle_rad + state.transfer_offset_rad;

    // Return-to-center shapes the position reference.
    // It reads the column angle: its trajectory is a position reference, in the column-angle
    // space the position loop closes in, and it is never farther from center than the wheel's
    // own position; the steering-wheel angle's 0.1 deg steps would step it.
    let rtc = return_to_center::update(
        &cal.return_to_center,
        &mut state.rtc,
        hand,
        input.column_angle_rad,
        input.steering_wheel_rate_radps,
        hyst.acceleration_radps2,
        v,
        state.reference_rad,
        target_angle,
        config.rtc_coefficients,
        dt,
    );
    let wanted_reference = target_angle + rtc.activation * (rtc.desired_angle_rad - target_angle);
    // At the grip limit the output is handed over to the conventional assist, and the reference
    // follows the wheel meanwhile, so the handback starts where the wheel is.
    // What the wheel angle gives in the linear range (the column angle: the loops' space).
    let linear_intensity = input.column_angle_rad / vl.angle_per_intensity_rad_per_mps2;
    let handover = crate::grip_limit::update(
        &cal.grip_limit,
        &mut state.grip_limit,
        vl.grip_factor,
        intensity - linear_intensity,
        input.steering_wheel_rate_radps,
        dt,
    );
    let wanted_reference =
        wanted_reference + handover * (input.column_angle_rad - wanted_reference);
    let (reference, reference_rate) = shape_reference(
        wanted_reference,
        state.reference_rad,
        state.reference_rate_radps,
        cal.position_loop.reference_rate_limit_radps,
        cal.position_loop.reference_accel_limit_radps2,
        dt,
    );
    state.reference_rad = reference;
    state.reference_rate_radps = reference_rate;

    // Module 3: steering-position loop.
    // The column angle from the motor's position sensor: collocated with the motor, so the
    // steering-wheel mode stays outside the loop. The twist offset it leaves in steady state is
    // removed by the vehicle loop.
    let measured = input.column_angle_rad;
    // The inverse steady-state steering map at this speed, looked up once.
    let (k_hold, t_hold_max) = hold_parameters(&cal.position_loop, v);
    let k_fb = k_hold.max(cal.position_loop.stiffness_floor_nm_per_rad);
    let hold_at = |angle: f64| t_hold_max * libm::tanh(k_hold * angle / t_hold_max);
    let hold = hold_at(state.reference_rad);
    // The driver supplies T_tb of the column torque; cancel it with a lead for the motor lag.
    let torque_rate = (est.torque_nm - state.last_torque_nm) / dt;
    state.last_torque_nm = est.torque_nm;
    let cancellation = est.torque_nm + cal.position_loop.torque_cancellation_lead_s * torque_rate;
    let tracker_input = TrackerInput {
        reference_rad: state.reference_rad,
        reference_rate_radps: reference_rate,
        measured_rad: measured,
        speed_mps: v,
        dt_s: dt,
        limited: state.last_limited,
        feedback_stiffness_nm_per_rad: k_fb,
        hold_torque_nm: hold,
        cancellation_torque_nm: cancellation,
        steering_wheel_angle_rad: theta,
        steering_wheel_rate_radps: input.steering_wheel_rate_radps,
        torsion_bar_torque_nm: t_tb,
        last_assist_nm: state.last_assist_nm,
    };
    let tr = tracker.track(&tracker_input);
    let feedback = k_fb * (tr.nominal_position_rad - state.reference_rad);
    let personalized = hold + feedback - cancellation;
    let conventional = if handover > 0.0 {
        crate::grip_limit::conventional_assist_nm(
            &cal.grip_limit,
            t_tb,
            theta,
            input.steering_wheel_rate_radps,
            v,
        )
    } else {
        0.0
    };
    let command = personalized + handover * (conventional - personalized);
    if !command.is_finite() {
        let fault = InputFault {
            field: InputField::Internal,
            kind: FaultKind::NonFinite,
        };
        return fault_step(config, state, Status::Fault(fault), input.style);
    }

    // Last stage: the pure limiter.
    let limits = StepLimits {
        max_abs_nm: state.authority_nm.min(cal.limits.max_assist_nm),
        max_step_nm: cal.limits.max_rate_nm_per_s * dt,
    };
    let (assist, limited) = limit(command, state.last_assist_nm, &limits);
    state.last_assist_nm = assist;
    state.last_limited = limited;

    let kp = crate::table::interp1(
        &cal.position_loop.speed_breakpoints_mps,
        &cal.position_loop.kp,
        libm::fabs(v),
    );
    let rtc_torque =
        hold - hold_at(target_angle) + k_fb * kp * (state.reference_rad - target_angle);

    StepOutput {
        assist_torque_nm: assist,
        status: if limited == LimitDirection::None {
            Status::Ok
        } else {
            Status::Limited
        },
        friction_torque_nm: hyst.friction_nm,
        damping_torque_nm: hyst.damping_nm,
        inertia_torque_nm: hyst.inertia_nm,
        hand_torque_nm: hand,
        intended_torque_nm: intended,
        intensity_mps2: intensity,
        target_intensity_mps2: target_intensity,
        map_intensity_mps2: map_target,
        nominal_intensity_mps2: vl.nominal_intensity_mps2,
        vehicle_ff_mps2: vl.ff_mps2,
        vehicle_p_mps2: vl.p_mps2,
        vehicle_i_mps2: vl.i_mps2,
        vehicle_d_mps2: vl.d_mps2,
        grip_factor: vl.grip_factor,
        conventional_weight: handover,
        target_steering_wheel_angle_rad: target_angle,
        position_reference_rad: state.reference_rad,
        measured_position_rad: measured,
        nominal_position_rad: tr.nominal_position_rad,
        position_ff_rad: tr.ff_rad,
        position_p_rad: tr.p_rad,
        position_i_rad: tr.i_rad,
        position_d_rad: tr.d_rad,
        hold_torque_nm: hold,
        feedback_torque_nm: feedback,
        assist_command_nm: command,
        limited,
        return_to_center_active: rtc.activation > 0.0,
        return_to_center_activation: rtc.activation,
        return_to_center_desired_angle_rad: rtc.desired_angle_rad,
        return_to_center_rate_radps: rtc.target_rate_radps,
        return_to_center_torque_nm: rtc_torque,
        active_style: state.blend.dominant(),
        style_blend_weight: state.blend.weights[input.style.index()],
    }
}

/// The virtual steering wheel: the map's target passes a second-order low-pass with natural
/// frequency `1/sqrt(J_v g)`, where g = (angle per intensity) / (torque per intensity) is the
/// wheel's static compliance to torque, plus a transient damping `c_t` on the rate high-passed at
/// `virtual_transient_corner_radps`. Seen from the driver, the wheel is then a mass-spring with
/// inertia J_v (on top of the simulated hysteresis); since the position loop tracks much faster than
/// this, the driver's arm inertia, when smaller than J_v, cannot destabilize the torque-to-angle
/// loop. Where the map softens (`softening_per_mps2`), so does the spring, by the map's own
/// gradient at the intensity reached over its gradient at 0 g, while the inertia and the damping
/// stay those at 0 g: a mass and damper on a softening spring (crates/core/README.md, "Feel
/// presets"). Where `feel.virtual_twist_share` is above 0 (an option, off by default), that share of
/// the transient damping acts instead across the torsion bar, on its twist rate
/// `twist_rate_radps` (crates/core/README.md, "Damping across the torsion bar"), except on a
/// wheel let go (`let_go`). Semi-implicit Euler, exact enough at frequencies far below 1/dt.
#[inline]
fn virtual_wheel(
    config: &ControllerConfig,
    state: &mut CoreState,
    feel: &crate::feel_map::BlendedFeel,
    angle_per_intensity: f64,
    twist_rate_radps: f64,
    let_go: bool,
    v: f64,
) -> f64 {
    let cal = config.calibration();
    let dt = config.dt_s();
    let map_target = feel.target_mps2;
    let gradient = feel.gradient_nm_per_mps2;
    let compliance = angle_per_intensity / gradient;
    // min then max, not clamp: never a panic (the calibration's check keeps min <= max).
    let wn = (1.0 / libm::sqrt(cal.feel.virtual_inertia_kg_m2 * compliance))
        .min(cal.feel.virtual_max_frequency_radps)
        .max(crate::table::interp1(
            &cal.feel.speed_breakpoints_mps,
            &cal.feel.virtual_min_frequency_radps,
            libm::fabs(v),
        ));
    // The spring at the intensity reached (the map's local gradient); inertia and damping as at
    // 0 g.
    let spring = wn * wn * feel.local_gradient_nm_per_mps2 / gradient;
    let zeta = cal.feel.virtual_damping_ratio;
    // Transient damping: extra damping on the high-passed rate. It damps the mode the virtual
    // inertia forms with a stiff hand (or a steering robot) on the torsion bar, at a few Hz, and
    // leaves the slow feel (the on-center weave) nearly undamped.
    state.target_intensity_rate_lowpassed += config.transient_damping_coefficient
        * (state.target_intensity_rate - state.target_intensity_rate_lowpassed);
    let high_passed = state.target_intensity_rate - state.target_intensity_rate_lowpassed;
    // The share of the extra damping that acts across the torsion bar at this speed (none where
    // the calibration has none, without the lookups), and that damper, acting on the virtual
    // inertia `J_v` like the transient damping (so its damping ratio does not depend on the map's
    // compliance), in intensity units.
    let across = if config.twist_damping_on && !let_go {
        crate::table::interp1(
            &cal.feel.speed_breakpoints_mps,
            &cal.feel.virtual_twist_share,
            libm::fabs(v),
        )
    } else {
        0.0
    };
    let twist = if across > 0.0 {
        across * cal.feel.virtual_twist_damping_nm_s_per_rad / cal.feel.virtual_inertia_kg_m2
            * twist_rate_radps
            / angle_per_intensity
    } else {
        0.0
    };
    let accel = spring * (map_target - state.target_intensity_mps2) + twist
        - 2.0 * zeta * wn * state.target_intensity_rate
        - (1.0 - across) * cal.feel.virtual_transient_damping_nm_s_per_rad
            / cal.feel.virtual_inertia_kg_m2
            * high_passed;
    state.target_intensity_rate += accel * dt;
    state.target_intensity_mps2 += state.target_intensity_rate * dt;
    state.target_intensity_mps2
}

/// Moves the reference toward `wanted` with bounded rate and acceleration, braking in time
/// (`rate <= sqrt(2 a |error|)`) so it arrives without overshoot. Returns (reference, rate).
fn shape_reference(
    wanted: f64,
    reference: f64,
    rate: f64,
    max_rate: f64,
    max_accel: f64,
    dt: f64,
) -> (f64, f64) {
    let error = wanted - reference;
    let braking = libm::sqrt(2.0 * max_accel * libm::fabs(error));
    let desired = libm::copysign(braking.min(max_rate).min(libm::fabs(error) / dt), error);
    let dv = max_accel * dt;
    let new_rate = desired.clamp(rate - dv, rate + dv);
    (reference + new_rate * dt, new_rate)
}

/// The safe output: ramp the last output toward zero; shrink the authority with it.
fn fault_step(
    config: &ControllerConfig,
    state: &mut CoreState,
    status: Status,
    style: Style,
) -> StepOutput {
    let cal = config.calibration();
    let ramp_step = cal.limits.fault_ramp_nm_per_s * config.dt_s();
    let limits = StepLimits {
        max_abs_nm: cal.limits.max_assist_nm,
        max_step_nm: ramp_step,
    };
    let (assist, _) = limit(0.0, state.last_assist_nm, &limits);
    state.last_assist_nm = assist;
    state.last_limited = LimitDirection::None;
    state.authority_nm = libm::fabs(assist);
    if let Status::Fault(_) = status {
        state.mode = Mode::Faulted { valid_steps: 0 };
    }
    let mut out = StepOutput::safe(assist, status, state.blend.dominant());
    out.style_blend_weight = state.blend.weights[style.index()];
    out
}

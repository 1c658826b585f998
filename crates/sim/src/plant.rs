//! The plant: single-track vehicle plus column EPS mechanics, integrated with fixed-step RK4.
//!
//! Two rotational bodies couple through the torsion bar: the steering wheel (driver side) and the
//! lower column, which carries the worm-gear motor, the pinion, the rack and the road wheels
//! reflected through the overall ratio. The road pushes back on the kingpins with the tire aligning
//! torque (lateral force times pneumatic plus mechanical trail), the kingpin jacking torque, and at
//! standstill the contact-patch twist torque. Equations: `docs/plant.md`.

use crate::eps::EpsParams;
use crate::vehicle::body::{body_rates, longitudinal_accel_rate, BodyRates};
use crate::vehicle::combined_slip::CombinedSlip;
use crate::vehicle::tire::{pneumatic_trail_m, sliding_slip_angle_rad};
use crate::vehicle::{BodyState, RoadSurface, VehicleParams};
use steerfeel_core::SingleTrack;

/// Everything that defines a plant.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantConfig {
    /// The vehicle.
    pub vehicle: VehicleParams,
    /// The EPS mechanics.
    pub eps: EpsParams,
    /// The road surface.
    pub road: RoadSurface,
}

/// Inputs held over one step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlantInput {
    /// Torque of the driver's hands (or the robot) on the rim.
    pub hand_torque_nm: f64,
    /// Assist torque command at the column, from the ECU.
    pub assist_torque_cmd_nm: f64,
    /// Longitudinal acceleration command.
    pub longitudinal_accel_cmd_mps2: f64,
}

/// Steering-system state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SteeringState {
    /// Steering-wheel angle.
    pub steering_wheel_angle_rad: f64,
    /// Steering-wheel rate.
    pub steering_wheel_rate_radps: f64,
    /// Lower-column (pinion side) angle; road-wheel angle is this over the steering ratio.
    pub column_angle_rad: f64,
    /// Lower-column rate.
    pub column_rate_radps: f64,
    /// Achieved assist torque at the column (lagged, saturated command).
    pub assist_torque_nm: f64,
    /// Contact-patch twist torque about both kingpins.
    pub tire_twist_torque_nm: f64,
}

/// Full plant state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlantState {
    /// Steering system.
    pub steering: SteeringState,
    /// Vehicle body.
    pub body: BodyState,
}

/// What the sensors read after a step (the ECU's inputs) plus truth signals for logging.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlantOutput {
    /// Torsion-bar torque: the torque sensor, the "steering-wheel torque".
    pub torsion_bar_torque_nm: f64,
    /// Lateral acceleration at the CG.
    pub lateral_accel_mps2: f64,
    /// Longitudinal acceleration of the CG in the body frame (from the forces on the body).
    pub longitudinal_accel_mps2: f64,
    /// Front axle lateral force (wheel frame).
    pub front_lateral_force_n: f64,
    /// The tires' aligning torque about both kingpins: the front lateral force times pneumatic
    /// plus mechanical trail (part of `kingpin_torque_nm`).
    pub aligning_torque_nm: f64,
    /// Front road-wheel angle.
    pub road_wheel_angle_rad: f64,
    /// Total road torque about both kingpins (aligning + jacking + twist + end stop).
    pub kingpin_torque_nm: f64,
    /// Weight of the dynamic body model (0 kinematic, 1 dynamic).
    pub dynamic_weight: f64,
}

/// RK4 sub-steps per step. One suffices at 1 ms: the fastest modes left in the ODE (a stuck
/// column's rate relaxing to zero, 200 1/s; the smoothed friction, if selected, about 300 1/s) sit
/// well inside RK4's stability region; the motor lag, faster still, is integrated exactly outside
/// the ODE.
const SUBSTEPS: usize = 1;
/// Damping of the rack end stop at the column (about a third of critical with the column inertia).
const END_STOP_DAMPING_NMS_PER_RAD: f64 = 10.0;

/// The integrated plant.
#[derive(Debug, Clone)]
pub struct Plant {
    config: PlantConfig,
    state: PlantState,
    output: PlantOutput,
    /// The rates evaluated for `output` at the current state. The next step's first RK4 stage
    /// is at the same state but for its own inputs (hand torque, acceleration command) and
    /// assist; only those terms are recomputed (see [`Plant::rates_for_inputs`]).
    cached: Option<Rates>,
    /// `(dt, exp(-dt / motor_lag))` for the last step size.
    motor_decay: (f64, f64),
    /// Front axle sliding slip angle on this road (fixed by the configuration).
    front_sliding_slip_angle_rad: f64,
    /// The combined-slip model's constants, if the vehicle selects it.
    combined: Option<CombinedSlip>,
}

#[derive(Debug, Clone, Copy)]
struct Rates {
    steering: SteeringState,
    body: BodyRates,
    torsion_bar_torque_nm: f64,
    kingpin_torque_nm: f64,
    aligning_torque_nm: f64,
}

impl Plant {
    /// A plant at rest at the origin heading along X, at `speed_mps`, steering wheel at
    /// `steering_wheel_angle_rad` with the road wheels matching (no twist).
    pub fn new(config: PlantConfig, speed_mps: f64, steering_wheel_angle_rad: f64) -> Self {
        let mut state = PlantState::default();
        state.body.vx_mps = speed_mps.max(0.0);
        state.steering.steering_wheel_angle_rad = steering_wheel_angle_rad;
        state.steering.column_angle_rad = steering_wheel_angle_rad;
        let front_sliding_slip_angle_rad = sliding_slip_angle_rad(
            config.vehicle.front_cornering_stiffness_n_per_rad,
            config.road.mu,
            config.vehicle.front_axle_load_n(),
        );
        let combined = CombinedSlip::for_vehicle(&config.vehicle);
        let mut plant = Plant {
            config,
            state,
            output: PlantOutput::default(),
            cached: None,
            motor_decay: (f64::NAN, 0.0),
            front_sliding_slip_angle_rad,
            combined,
        };
        plant.output = plant.evaluate_output(&PlantInput::default());
        plant
    }

    /// The configuration.
    pub fn config(&self) -> &PlantConfig {
        &self.config
    }

    /// The state.
    pub fn state(&self) -> &PlantState {
        &self.state
    }

    /// Mutable state, for scenario set-up (e.g. a steady initial condition).
    pub fn state_mut(&mut self) -> &mut PlantState {
        self.cached = None;
        &mut self.state
    }

    /// Sensor readings and truth signals after the last step.
    pub fn output(&self) -> &PlantOutput {
        &self.output
    }

    /// Advances by `dt_s` with inputs held (zero-order hold), in RK4 sub-steps.
    pub fn step(&mut self, input: &PlantInput, dt_s: f64) {
        // The motor current loop is a first-order lag faster than the step: integrate it exactly
        // for the held command and drive the mechanics with its mean over the step.
        let e = &self.config.eps;
        let cmd = if input.assist_torque_cmd_nm.is_finite() {
            input
                .assist_torque_cmd_nm
                .clamp(-e.assist_limit_nm, e.assist_limit_nm)
        } else {
            0.0
        };
        let a0 = self.state.steering.assist_torque_nm;
        if self.motor_decay.0 != dt_s {
            self.motor_decay = (dt_s, (-dt_s / e.motor_lag_s).exp());
        }
        let decay = self.motor_decay.1;
        let mean_assist = cmd + (a0 - cmd) * e.motor_lag_s / dt_s * (1.0 - decay);
        self.state.steering.assist_torque_nm = mean_assist;
        let h = dt_s / SUBSTEPS as f64;
        let mut cached = self.cached.take();
        for _ in 0..SUBSTEPS {
            let s0 = self.state;
            let k1 = match cached.take() {
                Some(r) => self.rates_for_inputs(r, &s0, input),
                None => self.rates(&s0, input),
            };
            let k2 = self.rates(&add(&s0, &k1, h / 2.0), input);
            let k3 = self.rates(&add(&s0, &k2, h / 2.0), input);
            let k4 = self.rates(&add(&s0, &k3, h), input);
            let mut s = s0;
            axpy_all(&mut s, &k1, h / 6.0);
            axpy_all(&mut s, &k2, h / 3.0);
            axpy_all(&mut s, &k3, h / 3.0);
            axpy_all(&mut s, &k4, h / 6.0);
            s.steering.column_rate_radps = e
                .friction
                .settle_rate_radps(s0.steering.column_rate_radps, s.steering.column_rate_radps);
            if s.body.vx_mps <= 0.0 {
                s.body.vx_mps = 0.0;
                s.body.ax_mps2 = s.body.ax_mps2.max(0.0);
            }
            self.state = s;
        }
        self.state.steering.assist_torque_nm = cmd + (a0 - cmd) * decay;
        self.output = self.evaluate_output(input);
    }

    fn evaluate_output(&mut self, input: &PlantInput) -> PlantOutput {
        let r = self.rates(&self.state, input);
        self.cached = Some(r);
        PlantOutput {
            torsion_bar_torque_nm: r.torsion_bar_torque_nm,
            lateral_accel_mps2: r.body.lateral_accel_mps2,
            longitudinal_accel_mps2: r.body.longitudinal_accel_mps2,
            front_lateral_force_n: r.body.front_lateral_force_n,
            aligning_torque_nm: r.aligning_torque_nm,
            road_wheel_angle_rad: self.road_wheel_angle_rad(&self.state),
            kingpin_torque_nm: r.kingpin_torque_nm,
            dynamic_weight: r.body.dynamic_weight,
        }
    }

    fn road_wheel_angle_rad(&self, s: &PlantState) -> f64 {
        s.steering.column_angle_rad / self.config.vehicle.steering_ratio
    }

    /// Stored mechanical energy of the steering system: kinetic energy of both bodies, torsion-bar
    /// strain energy, jacking potential and contact-patch twist energy.
    pub fn steering_energy_j(&self) -> f64 {
        let e = &self.config.eps;
        let v = &self.config.vehicle;
        let s = &self.state.steering;
        let twist = s.steering_wheel_angle_rad - s.column_angle_rad;
        let delta = self.road_wheel_angle_rad(&self.state);
        let jacking = v.front_axle_load_n() * e.jacking_lever_m * (1.0 - delta.cos());
        let twist_stiffness = 2.0 * e.tire_twist_stiffness_nm_per_rad;
        0.5 * e.steering_wheel_inertia_kg_m2 * s.steering_wheel_rate_radps.powi(2)
            + 0.5 * e.column_inertia_kg_m2 * s.column_rate_radps.powi(2)
            + 0.5 * e.torsion_bar_stiffness_nm_per_rad * twist * twist
            + jacking
            + 0.5 * s.tire_twist_torque_nm.powi(2) / twist_stiffness
    }

    fn rates(&self, s: &PlantState, input: &PlantInput) -> Rates {
        let e = &self.config.eps;
        let v = &self.config.vehicle;
        let road = self.config.road;
        let st = &s.steering;
        let ratio = v.steering_ratio;
        let delta = st.column_angle_rad / ratio;
        let delta_rate = st.column_rate_radps / ratio;

        let body = body_rates(
            v,
            road,
            &s.body,
            delta,
            input.longitudinal_accel_cmd_mps2,
            self.combined.as_ref(),
        );

        let torsion_bar_torque_nm = e.torsion_bar_stiffness_nm_per_rad
            * (st.steering_wheel_angle_rad - st.column_angle_rad)
            + e.torsion_bar_damping_nm_s_per_rad
                * (st.steering_wheel_rate_radps - st.column_rate_radps);

        // Road torque about the kingpins, positive pushing the wheels left. With combined slip
        // each front wheel's trail falls with its own sliding (the body weighs the force by it).
        let aligning = match body.front_trail_weighted_force_n {
            None => {
                let trail_m = pneumatic_trail_m(
                    body.front_slip_angle_rad,
                    self.front_sliding_slip_angle_rad,
                    e.pneumatic_trail_m,
                ) + e.mechanical_trail_m;
                -body.front_lateral_force_n * trail_m
            }
            Some(weighted_n) => {
                -(weighted_n * e.pneumatic_trail_m
                    + body.front_lateral_force_n * e.mechanical_trail_m)
            }
        };
        let fz_f = body.front_axle_load_n;
        let jacking = -fz_f * e.jacking_lever_m * body.sin_road_wheel_angle;
        // Contact-patch twist, a Dahl model in road-wheel angle relaxing with rolling distance.
        let twist_stiffness = 2.0 * e.tire_twist_stiffness_nm_per_rad;
        let twist_max = road.mu * fz_f * e.tire_twist_radius_m * 2.0 / 3.0;
        let m_tw = st.tire_twist_torque_nm;
        let d_twist = -twist_stiffness * (delta_rate + delta_rate.abs() * m_tw / twist_max)
            - s.body.vx_mps.max(0.0) / e.tire_twist_relaxation_length_m * m_tw;
        let lock = v.max_road_wheel_angle_rad;
        let end_stop = if delta.abs() > lock {
            (-e.end_stop_stiffness_nm_per_rad * (delta - lock * delta.signum())
                - END_STOP_DAMPING_NMS_PER_RAD * delta_rate)
                * ratio
                * ratio
        } else {
            0.0
        };
        let kingpin_torque_nm = aligning + jacking + m_tw + end_stop;

        let d_sw_rate = steering_wheel_accel(e, st, input, torsion_bar_torque_nm);
        let d_col_rate = column_accel(e, st, torsion_bar_torque_nm, kingpin_torque_nm, ratio);

        Rates {
            steering: SteeringState {
                steering_wheel_angle_rad: st.steering_wheel_rate_radps,
                steering_wheel_rate_radps: d_sw_rate,
                column_angle_rad: st.column_rate_radps,
                column_rate_radps: d_col_rate,
                // Held over the step; integrated exactly in `step`.
                assist_torque_nm: 0.0,
                tire_twist_torque_nm: d_twist,
            },
            body,
            torsion_bar_torque_nm,
            kingpin_torque_nm,
            aligning_torque_nm: aligning,
        }
    }

    /// `rates(s, input)` from rates `r` evaluated at a state that differs from `s` at most in
    /// the held assist torque, for other inputs: the input- and assist-dependent terms are
    /// recomputed by the same expressions, so the result is bit for bit that of `rates`.
    fn rates_for_inputs(&self, mut r: Rates, s: &PlantState, input: &PlantInput) -> Rates {
        let e = &self.config.eps;
        let st = &s.steering;
        r.steering.steering_wheel_rate_radps =
            steering_wheel_accel(e, st, input, r.torsion_bar_torque_nm);
        r.steering.column_rate_radps = column_accel(
            e,
            st,
            r.torsion_bar_torque_nm,
            r.kingpin_torque_nm,
            self.config.vehicle.steering_ratio,
        );
        r.body.d.ax_mps2 = longitudinal_accel_rate(
            self.config.road,
            &s.body,
            input.longitudinal_accel_cmd_mps2,
            self.combined.is_some(),
        );
        r
    }
}

/// Angular acceleration of the steering wheel.
fn steering_wheel_accel(
    e: &EpsParams,
    st: &SteeringState,
    input: &PlantInput,
    torsion_bar_torque_nm: f64,
) -> f64 {
    (input.hand_torque_nm
        - torsion_bar_torque_nm
        - e.steering_wheel_damping_nm_s_per_rad * st.steering_wheel_rate_radps)
        / e.steering_wheel_inertia_kg_m2
}

/// Angular acceleration of the lower column. The friction depends on the other torques (a stuck
/// column holds them), so it is evaluated here, after them.
fn column_accel(
    e: &EpsParams,
    st: &SteeringState,
    torsion_bar_torque_nm: f64,
    kingpin_torque_nm: f64,
    ratio: f64,
) -> f64 {
    let other = torsion_bar_torque_nm + st.assist_torque_nm
        - e.column_damping_nm_s_per_rad * st.column_rate_radps
        + kingpin_torque_nm / ratio;
    let friction = e
        .friction
        .torque_nm(st.column_rate_radps, other, e.column_inertia_kg_m2);
    (other - friction) / e.column_inertia_kg_m2
}

fn add(s: &PlantState, k: &Rates, h: f64) -> PlantState {
    let mut out = *s;
    axpy_all(&mut out, k, h);
    out
}

fn axpy_all(s: &mut PlantState, k: &Rates, h: f64) {
    let (a, d) = (&mut s.steering, &k.steering);
    a.steering_wheel_angle_rad += h * d.steering_wheel_angle_rad;
    a.steering_wheel_rate_radps += h * d.steering_wheel_rate_radps;
    a.column_angle_rad += h * d.column_angle_rad;
    a.column_rate_radps += h * d.column_rate_radps;
    a.assist_torque_nm += h * d.assist_torque_nm;
    a.tire_twist_torque_nm += h * d.tire_twist_torque_nm;
    let (b, e) = (&mut s.body, &k.body.d);
    b.x_m += h * e.x_m;
    b.y_m += h * e.y_m;
    b.yaw_rad += h * e.yaw_rad;
    b.vx_mps += h * e.vx_mps;
    b.vy_mps += h * e.vy_mps;
    b.yaw_rate_radps += h * e.yaw_rate_radps;
    b.ax_mps2 += h * e.ax_mps2;
    b.front_slip_angle_rad += h * e.front_slip_angle_rad;
    b.rear_slip_angle_rad += h * e.rear_slip_angle_rad;
    b.load_transfer_ax_mps2 += h * e.load_transfer_ax_mps2;
    b.load_transfer_ay_mps2 += h * e.load_transfer_ay_mps2;
}

//! The ISO 7401 sine steer on the `paper` preset at 60 km/h, with the published relaxation length
//! selected and without (the preset's default), against the linear single-track model with and
//! without tire relaxation, derived and solved here independently of the simulator (the
//! derivation is in `docs/plant.md`, "Frequency response").
//!
//! The robot steers the steering wheel; the road-wheel angle it produces also depends on the
//! column's compliance (torsion bar, assist, aligning torque). The comparison therefore takes
//! the simulated road-wheel angle as the model's input: gains and phases are of yaw rate and
//! lateral acceleration against the road-wheel angle, all three fitted at the steering
//! frequency by the metrics' own projection on sin and cos.

use steerfeel_sim::controller::BaselineController;
use steerfeel_sim::driver::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::metrics::sine_steer::{gain_and_phase_deg, phasor};
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::runner::{run_scenario, RunSpec};
use steerfeel_sim::scenario::sine_steer::{sine_steer, SINE_STEER_AMPLITUDE_RAD};
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams, PUBLISHED_RELAXATION_LENGTH_M};

const SPEED_MPS: f64 = 60.0 / 3.6;
const FREQUENCIES_HZ: [f64; 3] = [0.5, 1.0, 2.0];
const GAIN_TOLERANCE_DB: f64 = 0.5;
const PHASE_TOLERANCE_DEG: f64 = 3.0;

/// A complex number, just enough for a 4 x 4 solve.
#[derive(Debug, Clone, Copy, PartialEq)]
struct C(f64, f64);

impl C {
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn sub(self, o: C) -> C {
        C(self.0 - o.0, self.1 - o.1)
    }
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    fn abs(self) -> f64 {
        self.0.hypot(self.1)
    }
    fn arg_deg(self) -> f64 {
        self.1.atan2(self.0).to_degrees()
    }
}

/// Solves `a x = b` by Gaussian elimination with partial pivoting.
fn solve(mut a: [[C; 4]; 4], mut b: [C; 4]) -> [C; 4] {
    for k in 0..4 {
        let p = (k..4)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap();
        a.swap(k, p);
        b.swap(k, p);
        let (pivot_row, pivot_b) = (a[k], b[k]);
        for (row, bi) in a.iter_mut().zip(b.iter_mut()).skip(k + 1) {
            let f = row[k].div(pivot_row[k]);
            for (aij, pj) in row.iter_mut().zip(pivot_row).skip(k) {
                *aij = aij.sub(f.mul(pj));
            }
            *bi = bi.sub(f.mul(pivot_b));
        }
    }
    let mut x = [C(0.0, 0.0); 4];
    for k in (0..4).rev() {
        let mut s = b[k];
        for (akj, xj) in a[k].iter().zip(x).skip(k + 1) {
            s = s.sub(akj.mul(xj));
        }
        x[k] = s.div(a[k][k]);
    }
    x
}

/// Yaw rate and lateral acceleration per road-wheel angle at `frequency_hz`, from the linear
/// single-track model at speed `u` with lagged slip angles (relaxation lengths `sigma_f`,
/// `sigma_r`; zero is the instantaneous tire). Unknowns (V_y, R, A_f, A_r) for a unit road-wheel
/// angle at s = j w:
///   j w m V_y + m u R - C_f A_f - C_r A_r = 0
///   j w I_z R - l_f C_f A_f + l_r C_r A_r = 0
///   V_y + l_f R + (u + j w sigma_f) A_f = u
///   V_y - l_r R + (u + j w sigma_r) A_r = 0
/// and a_y = j w V_y + u R.
fn linear_response(p: &Raw, sigma_f: f64, sigma_r: f64, frequency_hz: f64) -> (C, C) {
    let u = SPEED_MPS;
    let w = 2.0 * std::f64::consts::PI * frequency_hz;
    let jw = C(0.0, w);
    let r = |x: f64| C(x, 0.0);
    let a = [
        [jw.mul(r(p.m)), r(p.m * u), r(-p.cf), r(-p.cr)],
        [r(0.0), jw.mul(r(p.iz)), r(-p.lf * p.cf), r(p.lr * p.cr)],
        [r(1.0), r(p.lf), r(u).add(jw.mul(r(sigma_f))), r(0.0)],
        [r(1.0), r(-p.lr), r(0.0), r(u).add(jw.mul(r(sigma_r)))],
    ];
    let x = solve(a, [r(0.0), r(0.0), r(u), r(0.0)]);
    let yaw = x[1];
    let ay = jw.mul(x[0]).add(r(u).mul(x[1]));
    (yaw, ay)
}

/// The `paper` preset's numbers as `docs/plant-contract.md` prints them, typed in here so the
/// model does not read the simulator's parameters.
struct Raw {
    m: f64,
    iz: f64,
    lf: f64,
    lr: f64,
    cf: f64,
    cr: f64,
}

const PAPER: Raw = Raw {
    m: 1800.0,
    iz: 1536.7,
    lf: 1.02,
    lr: 1.68,
    cf: 68_000.0,
    cr: 64_000.0,
};
/// The relaxation length the relaxed runs select, front and rear (`docs/plant.md`).
const SIGMA_M: f64 = 0.5;

/// Simulated yaw rate and lateral acceleration per road-wheel angle, as (gain, phase in deg).
fn simulated(vehicle: VehicleParams, frequency_hz: f64) -> ((f64, f64), (f64, f64)) {
    let spec = RunSpec {
        scenario: sine_steer(SPEED_MPS, frequency_hz, SINE_STEER_AMPLITUDE_RAD).unwrap(),
        plant: PlantConfig {
            vehicle,
            eps: EpsParams::default(),
            road: RoadSurface::DRY,
        },
        style: StyleParams::typical(steerfeel_core::Style::Normal),
        seed: 1,
        log_rate_hz: 1000.0,
        sensors: steerfeel_sim::sensors::SensorConfig::default(),
    };
    let result = run_scenario(&spec, &mut BaselineController::default()).unwrap();
    let sc = &spec.scenario;
    let window: Vec<_> = result
        .trace
        .iter()
        .filter(|s| s.time_s >= sc.analysis_start_s && s.time_s <= sc.analysis_end_s)
        .collect();
    let col = |f: fn(&steerfeel_sim::trace::Sample) -> f64| -> Vec<f64> {
        window.iter().map(|s| f(s)).collect()
    };
    let t = col(|s| s.time_s);
    let fit = |x: &[f64]| phasor(&t, x, frequency_hz).unwrap();
    let delta = fit(&col(|s| s.road_wheel_angle_rad));
    let yaw = gain_and_phase_deg(fit(&col(|s| s.yaw_rate_radps)), delta);
    let ay = gain_and_phase_deg(fit(&col(|s| s.lateral_accel_mps2)), delta);
    // The metrics report the same response against the steering-wheel angle.
    let m = result.metrics.sine_steer.expect("sine-steer metrics");
    let theta = fit(&col(|s| s.steering_wheel_angle_rad));
    let (g, ph) = gain_and_phase_deg(fit(&col(|s| s.yaw_rate_radps)), theta);
    assert!((m.yaw_rate_gain_per_s / g - 1.0).abs() < 1e-6, "{m:?}");
    assert!((m.yaw_rate_phase_deg - ph).abs() < 1e-6, "{m:?}");
    (yaw, ay)
}

fn db(ratio: f64) -> f64 {
    20.0 * ratio.log10()
}

/// Compares one simulated response against the model; returns (gain error dB, phase error deg).
fn compare(what: &str, f: f64, sim: (f64, f64), model: C) -> (f64, f64) {
    let gain_err = db(sim.0 / model.abs());
    let phase_err = sim.1 - model.arg_deg();
    eprintln!(
        "{what} at {f} Hz: sim gain {:.4} phase {:+.2} deg, model gain {:.4} phase {:+.2} deg: \
         {gain_err:+.3} dB, {phase_err:+.2} deg",
        sim.0,
        sim.1,
        model.abs(),
        model.arg_deg()
    );
    (gain_err, phase_err)
}

fn check_against_model(vehicle: VehicleParams, sigma_m: f64, label: &str) -> Vec<f64> {
    let mut yaw_phases = Vec::new();
    for f in FREQUENCIES_HZ {
        let (yaw, ay) = simulated(vehicle.clone(), f);
        let (yaw_model, ay_model) = linear_response(&PAPER, sigma_m, sigma_m, f);
        for (what, sim, model) in [("yaw rate", yaw, yaw_model), ("a_y", ay, ay_model)] {
            let (g, p) = compare(&format!("{label} {what}"), f, sim, model);
            assert!(
                g.abs() < GAIN_TOLERANCE_DB,
                "{label} {what} at {f} Hz: {g} dB"
            );
            assert!(
                p.abs() < PHASE_TOLERANCE_DEG,
                "{label} {what} at {f} Hz: {p} deg"
            );
        }
        yaw_phases.push(yaw.1);
    }
    yaw_phases
}

#[test]
fn sine_steer_matches_the_linear_model_with_relaxation_within_half_a_db_and_3_deg() {
    assert_eq!(PUBLISHED_RELAXATION_LENGTH_M, SIGMA_M);
    let vehicle = VehicleParams {
        front_relaxation_length_m: SIGMA_M,
        rear_relaxation_length_m: SIGMA_M,
        ..VehicleParams::paper()
    };
    let phases = check_against_model(vehicle, SIGMA_M, "relaxed");
    // Without relaxation the model's 2 Hz phase is clearly different: the lag is measurable.
    let (yaw_instant, ay_instant) = linear_response(&PAPER, 0.0, 0.0, 2.0);
    let (yaw_relaxed, ay_relaxed) = linear_response(&PAPER, SIGMA_M, SIGMA_M, 2.0);
    let sim_vs_instant = phases[2] - yaw_instant.arg_deg();
    eprintln!(
        "2 Hz yaw phase: sim {:+.2} deg, model without relaxation {:+.2} deg ({sim_vs_instant:+.2}); \
         model phase shift by relaxation: yaw {:+.2} deg, a_y {:+.2} deg",
        phases[2],
        yaw_instant.arg_deg(),
        yaw_relaxed.arg_deg() - yaw_instant.arg_deg(),
        ay_relaxed.arg_deg() - ay_instant.arg_deg()
    );
    assert!(
        sim_vs_instant.abs() > 2.0 * PHASE_TOLERANCE_DEG,
        "{sim_vs_instant}"
    );
}

#[test]
fn the_preset_without_relaxation_matches_the_instantaneous_model() {
    let vehicle = VehicleParams {
        front_relaxation_length_m: 0.0,
        rear_relaxation_length_m: 0.0,
        ..VehicleParams::paper()
    };
    check_against_model(vehicle, 0.0, "instantaneous");
}

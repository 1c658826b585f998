//! The plant against physics: analytic bicycle-model steady states, the understeer gradient from a
//! ramp steer, friction-limited lateral acceleration, parking effort, return and energy.

use steerfeel_core::SingleTrack;
use steerfeel_sim::controller::{BaselineController, EcuSensors, EpsController};
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::{Plant, PlantConfig, PlantInput};
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams, GRAVITY_MPS2};

const DT_S: f64 = 0.001;

fn plant(vehicle: VehicleParams, mu: f64, speed_mps: f64, sw_angle_rad: f64) -> Plant {
    Plant::new(
        PlantConfig {
            vehicle,
            eps: EpsParams::default(),
            road: RoadSurface { mu },
        },
        speed_mps,
        sw_angle_rad,
    )
}

/// A stiff steering robot on the rim: PD on the steering-wheel angle.
fn robot_torque_nm(p: &Plant, target_rad: f64, target_rate_radps: f64) -> f64 {
    let s = &p.state().steering;
    400.0 * (target_rad - s.steering_wheel_angle_rad)
        + 6.0 * (target_rate_radps - s.steering_wheel_rate_radps)
}

fn cruise_mps2(p: &Plant, speed_mps: f64) -> f64 {
    2.0 * (speed_mps - p.state().body.vx_mps)
}

fn sensors(p: &Plant) -> EcuSensors {
    let s = p.state();
    EcuSensors {
        torsion_bar_torque_nm: p.output().torsion_bar_torque_nm,
        steering_wheel_angle_rad: s.steering.steering_wheel_angle_rad,
        column_angle_rad: s.steering.column_angle_rad,
        steering_wheel_rate_radps: s.steering.steering_wheel_rate_radps,
        speed_mps: s.body.vx_mps,
        lateral_accel_mps2: p.output().lateral_accel_mps2,
        yaw_rate_radps: s.body.yaw_rate_radps,
    }
}

#[test]
fn linear_steady_state_matches_the_bicycle_formula_within_2_percent() {
    let v = 60.0 / 3.6;
    let car = VehicleParams::paper();
    let mut p = plant(car.clone(), 1.0, v, 0.0);
    let sw_target = 4.0_f64.to_radians();
    for i in 0..8000 {
        let t = i as f64 * DT_S;
        let target = sw_target * (t / 1.0).min(1.0);
        let input = PlantInput {
            hand_torque_nm: robot_torque_nm(&p, target, 0.0),
            assist_torque_cmd_nm: 0.0,
            longitudinal_accel_cmd_mps2: cruise_mps2(&p, v),
        };
        p.step(&input, DT_S);
    }
    let delta = p.output().road_wheel_angle_rad;
    let speed = p.state().body.vx_mps;
    let r = p.state().body.yaw_rate_radps;
    let ay = p.output().lateral_accel_mps2;
    let r_expected = car.yaw_rate_gain_per_s(speed) * delta;
    let ay_expected = car.lateral_accel_gain_mps2_per_rad(speed) * delta;
    eprintln!("linear: r {r} vs {r_expected}, ay {ay} vs {ay_expected}");
    assert!(ay > 0.2 && ay < 0.5, "small-steer linear range, ay = {ay}");
    assert!(
        (r / r_expected - 1.0).abs() < 0.02,
        "yaw rate {r} vs {r_expected}"
    );
    assert!(
        (ay / ay_expected - 1.0).abs() < 0.02,
        "ay {ay} vs {ay_expected}"
    );
}

#[test]
fn ramp_steer_understeer_gradient_matches_k_within_5_percent() {
    let v = 80.0 / 3.6;
    let car = VehicleParams::paper();
    let l = car.wheelbase_m();
    let mut p = plant(car.clone(), 1.0, v, 0.0);
    let rate = 0.5_f64.to_radians();
    let (mut sx, mut sy, mut sxx, mut sxy, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..16_000 {
        let t = i as f64 * DT_S;
        let target = rate * t;
        let input = PlantInput {
            hand_torque_nm: robot_torque_nm(&p, target, rate),
            assist_torque_cmd_nm: 0.0,
            longitudinal_accel_cmd_mps2: cruise_mps2(&p, v),
        };
        p.step(&input, DT_S);
        let ay = p.output().lateral_accel_mps2;
        let s = p.state();
        if (0.1..0.6).contains(&ay) {
            // delta = L/R + K ay, with L/R = L r / v.
            let y = p.output().road_wheel_angle_rad - l * s.body.yaw_rate_radps / s.body.vx_mps;
            sx += ay;
            sy += y;
            sxx += ay * ay;
            sxy += ay * y;
            n += 1.0;
        }
    }
    assert!(n > 1000.0, "ramp must cross the fit range");
    let slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    let k = car.understeer_gradient_rad_per_mps2();
    eprintln!("ramp steer: K measured {slope}, from parameters {k}, {n} samples");
    assert!((slope / k - 1.0).abs() < 0.05, "measured K {slope} vs {k}");
}

#[test]
fn lateral_acceleration_saturates_near_mu_g_on_snow() {
    let v = 60.0 / 3.6;
    let mut p = plant(VehicleParams::paper(), 0.3, v, 0.0);
    let mut ay_max: f64 = 0.0;
    for i in 0..10_000 {
        let t = i as f64 * DT_S;
        let target = (20.0_f64.to_radians() * t).min(150.0_f64.to_radians());
        let input = PlantInput {
            hand_torque_nm: robot_torque_nm(&p, target, 0.0),
            assist_torque_cmd_nm: 0.0,
            longitudinal_accel_cmd_mps2: cruise_mps2(&p, v),
        };
        p.step(&input, DT_S);
        ay_max = ay_max.max(p.output().lateral_accel_mps2.abs());
    }
    let ay_g = ay_max / GRAVITY_MPS2;
    eprintln!("snow: ay max {ay_g} g");
    assert!((0.27..=0.31).contains(&ay_g), "ay max {ay_g} g on mu 0.3");
}

fn parking_peak_torque_nm(controller: Option<&mut dyn EpsController>) -> f64 {
    let mut p = plant(VehicleParams::paper(), 1.0, 0.0, 0.0);
    let mut ctrl = controller;
    let rate = 90.0_f64.to_radians();
    let mut peak: f64 = 0.0;
    for i in 0..4000 {
        let t = i as f64 * DT_S;
        let target = (rate * t).min(360.0_f64.to_radians());
        let assist = match ctrl.as_deref_mut() {
            Some(c) => c.step(&sensors(&p)).assist_torque_nm,
            None => 0.0,
        };
        let input = PlantInput {
            hand_torque_nm: robot_torque_nm(&p, target, if t < 4.0 { rate } else { 0.0 }),
            assist_torque_cmd_nm: assist,
            longitudinal_accel_cmd_mps2: 0.0,
        };
        p.step(&input, DT_S);
        if t > 0.5 {
            peak = peak.max(p.output().torsion_bar_torque_nm.abs());
        }
    }
    peak
}

#[test]
fn parking_effort_unassisted_20_to_40_nm_assisted_2_to_8_nm() {
    let unassisted = parking_peak_torque_nm(None);
    eprintln!("parking: unassisted {unassisted} Nm");
    assert!(
        (20.0..=40.0).contains(&unassisted),
        "unassisted {unassisted} Nm"
    );
    let mut baseline = BaselineController::default();
    let assisted = parking_peak_torque_nm(Some(&mut baseline));
    eprintln!("parking: assisted {assisted} Nm");
    assert!((2.0..=8.0).contains(&assisted), "assisted {assisted} Nm");
}

#[test]
fn released_at_speed_the_wheel_returns_toward_center() {
    let v = 35.0 / 3.6;
    let start = 90.0_f64.to_radians();
    let mut p = plant(VehicleParams::paper(), 1.0, v, start);
    // Hold for 3 s, settle into the turn, then let go.
    for i in 0..6000 {
        let hold = i < 3000;
        let input = PlantInput {
            hand_torque_nm: if hold {
                robot_torque_nm(&p, start, 0.0)
            } else {
                0.0
            },
            assist_torque_cmd_nm: 0.0,
            longitudinal_accel_cmd_mps2: cruise_mps2(&p, v),
        };
        p.step(&input, DT_S);
    }
    let end = p.state().steering.steering_wheel_angle_rad;
    eprintln!("return: {} deg after 3 s hands off", end.to_degrees());
    assert!(
        end.abs() < 0.5 * start,
        "returned only to {} deg",
        end.to_degrees()
    );
}

#[test]
fn hands_off_zero_assist_energy_never_grows_at_standstill() {
    let mut p = plant(VehicleParams::paper(), 1.0, 0.0, 0.0);
    // Wind the steering wheel up against the column, then let go.
    p.state_mut().steering.steering_wheel_angle_rad = 0.3;
    let mut last = p.steering_energy_j();
    assert!(last > 1.0);
    for _ in 0..5000 {
        p.step(&PlantInput::default(), DT_S);
        let e = p.steering_energy_j();
        assert!(
            e <= last + 1e-9 * last.max(1.0),
            "energy grew {last} -> {e}"
        );
        last = e;
    }
}

#[test]
fn coasting_at_speed_kinetic_energy_never_grows() {
    let mut p = plant(VehicleParams::paper(), 1.0, 25.0, 60.0_f64.to_radians());
    p.state_mut().body.yaw_rate_radps = 0.2;
    let ke = |p: &Plant| {
        let b = p.state().body;
        let c = &p.config().vehicle;
        0.5 * c.mass_kg * (b.vx_mps * b.vx_mps + b.vy_mps * b.vy_mps)
            + 0.5 * c.yaw_inertia_kg_m2 * b.yaw_rate_radps * b.yaw_rate_radps
    };
    let mut last = ke(&p);
    for _ in 0..5000 {
        p.step(&PlantInput::default(), DT_S);
        let e = ke(&p);
        assert!(
            e <= last * (1.0 + 1e-9),
            "kinetic energy grew {last} -> {e}"
        );
        last = e;
    }
}

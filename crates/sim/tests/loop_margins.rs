//! Stability margins of the EPS loop measured by sine injection in the closed loop (issue 10,
//! items 2 and 5; docs/loop-margins.md): the loop broken at the assist command, the realistic
//! plant and sensors, every hand condition from hands off to the steering robot, 0-140 km/h.

use std::sync::OnceLock;
use steerfeel_core::Style;
use steerfeel_sim::compare::Tracker;
use steerfeel_sim::controller::EpsController;
use steerfeel_sim::driver::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::loop_margins::{
    measure_loop_margins, HandCondition, LoopMarginMeasurement, LoopMarginSpec, MIN_GAIN_MARGIN_DB,
    MIN_PHASE_MARGIN_DEG,
};
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::plant_variation::PlantVariation;
use steerfeel_sim::sensors::SensorConfig;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

const SPEEDS_KPH: [f64; 5] = [0.0, 20.0, 60.0, 100.0, 140.0];

fn nominal() -> PlantConfig {
    PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road: RoadSurface::DRY,
    }
}

fn controller(tracker: Tracker, style: Style) -> Box<dyn EpsController> {
    tracker
        .controller(&nominal(), style)
        .expect("the default calibration is valid")
}

struct Row {
    tracker: Tracker,
    style: Style,
    hands: HandCondition,
    speed_kph: f64,
    variation: String,
    m: LoopMarginMeasurement,
}

impl Row {
    fn line(&self) -> String {
        let g = &self.m.margins;
        format!(
            "{:?} {:?} {} {} km/h {}: GM {:?} dB @ {:?} Hz, lower GM {:?} dB, PM {:?} deg @ {:?} Hz, modulus {:.2} @ {:.1} Hz",
            self.tracker,
            self.style,
            self.hands.name(),
            self.speed_kph,
            self.variation,
            g.gain_margin_db.map(|v| (v * 10.0).round() / 10.0),
            g.phase_crossover_hz.map(|v| (v * 10.0).round() / 10.0),
            g.lower_gain_margin_db.map(|v| (v * 10.0).round() / 10.0),
            g.phase_margin_deg.map(|v| v.round()),
            g.gain_crossover_hz.map(|v| (v * 10.0).round() / 10.0),
            g.modulus_margin,
            g.modulus_margin_hz
        )
    }
}

/// Every (tracker, style, variation) in parallel, each over every hand condition and speed.
fn measure(jobs: Vec<(Tracker, Style, PlantVariation)>, speeds: &'static [f64]) -> Vec<Row> {
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let jobs = std::sync::Mutex::new(jobs.into_iter().enumerate().collect::<Vec<_>>());
    let out = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let Some((k, (tracker, style, variation))) = jobs.lock().unwrap().pop() else {
                    break;
                };
                let plant = variation.apply(&nominal());
                let sensors = variation.apply_to_sensors(&SensorConfig::default());
                for hands in HandCondition::ALL {
                    for &kph in speeds {
                        let mut spec = LoopMarginSpec::standard(
                            plant.clone(),
                            hands,
                            StyleParams::typical(style),
                            kph / 3.6,
                        );
                        spec.sensors = sensors;
                        let m = measure_loop_margins(&spec, &mut || controller(tracker, style))
                            .unwrap_or_else(|e| {
                                panic!("{tracker:?} {style:?} {hands:?} {kph}: {e}")
                            });
                        out.lock().unwrap().push((
                            k,
                            Row {
                                tracker,
                                style,
                                hands,
                                speed_kph: kph,
                                variation: variation.to_string(),
                                m,
                            },
                        ));
                    }
                }
            });
        }
    });
    let mut rows = out.into_inner().unwrap();
    rows.sort_by_key(|a| a.0);
    rows.into_iter().map(|(_, r)| r).collect()
}

/// The nominal plant, both trackers, every style.
fn nominal_rows() -> &'static Vec<Row> {
    static R: OnceLock<Vec<Row>> = OnceLock::new();
    R.get_or_init(|| {
        let mut jobs = Vec::new();
        for tracker in [Tracker::Pid, Tracker::Mpc] {
            for style in [Style::Aggressive, Style::Normal, Style::Conservative] {
                jobs.push((tracker, style, PlantVariation::none()));
            }
        }
        let rows = measure(jobs, &SPEEDS_KPH);
        for r in &rows {
            println!("{}", r.line());
        }
        rows
    })
}

/// Fails naming every row under GM 6 dB / PM 45 deg.
fn assert_all_meet_the_bar<'a>(rows: impl Iterator<Item = &'a Row>) {
    let missed: Vec<String> = rows
        .filter(|r| !r.m.margins.meets(MIN_GAIN_MARGIN_DB, MIN_PHASE_MARGIN_DEG))
        .map(Row::line)
        .collect();
    assert!(
        missed.is_empty(),
        "{} missed:\n{}",
        missed.len(),
        missed.join("\n")
    );
}

#[test]
fn hands_off_the_torque_sensor_resonates_at_the_wheel_on_torsion_bar_mode() {
    // Hands off, the steering wheel is an inertia on the torsion bar, driven through it by the
    // column: the torque sensor's response to the assist, `T / U` (the plant's own, whatever the
    // controller), peaks at sqrt(k_tb / J_sw), raised by a few per cent by the column's finite
    // inertia. The measured peak in 5-20 Hz must lie within 12 % of it (the grid's 9 % spacing
    // and up to 5 % for the column), for each tracker and style, away from standstill.
    let eps = EpsParams::default();
    let mode_hz = (eps.torsion_bar_stiffness_nm_per_rad / eps.steering_wheel_inertia_kg_m2).sqrt()
        / std::f64::consts::TAU;
    for r in nominal_rows()
        .iter()
        .filter(|r| r.hands == HandCondition::Off && r.speed_kph >= 20.0)
    {
        let (peak_hz, peak) =
            r.m.frequencies_hz
                .iter()
                .zip(&r.m.torsion_bar_response)
                .filter(|(f, _)| (5.0..=20.0).contains(*f))
                .map(|(f, (re, im))| (*f, re.hypot(*im)))
                .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        assert!(
            (peak_hz / mode_hz - 1.0).abs() < 0.12,
            "{}: |T/U| peaks at {peak_hz:.2} Hz ({peak:.2}), mode {mode_hz:.2} Hz",
            r.line()
        );
        // A resonance, not a plateau: the peak stands well above the response an octave away.
        let off_peak =
            r.m.frequencies_hz
                .iter()
                .zip(&r.m.torsion_bar_response)
                .filter(|(f, _)| (**f - peak_hz / 2.0).abs() < 0.1 * peak_hz)
                .map(|(_, (re, im))| re.hypot(*im))
                .fold(0.0, f64::max);
        assert!(
            peak > 2.0 * off_peak,
            "{}: peak {peak:.2}, an octave below {off_peak:.2}",
            r.line()
        );
    }
}

#[test]
fn with_the_pid_tracker_the_nominal_loop_has_6_db_and_45_deg_in_every_condition() {
    // Issue 10's bar for the PID tracker on the nominal plant: every style, every hand condition
    // from hands off to the steering robot, 0-140 km/h. It rests on two defaults measured here
    // (docs/loop-margins.md): the 20 ms low-pass on the torque the position loop cancels (hands
    // off, the wheel-on-torsion-bar mode fed back through it left 1.6 dB at 20 km/h) and the
    // position loop's D at 20 km/h (Table 2's 0.23 s leaves the robot's hold mode near 2 Hz with
    // too little phase; next test).
    assert_all_meet_the_bar(nominal_rows().iter().filter(|r| r.tracker == Tracker::Pid));
}

/// The steering robot's loop at 20 km/h on `plant`, normal style, PID, with the nominal
/// calibration changed by `tweak` (the controller always calibrated for the nominal plant).
fn robot_at_20_kph(
    plant: &PlantConfig,
    tweak: impl Fn(&mut steerfeel_core::Calibration),
) -> steerfeel_sim::loop_margins::StabilityMargins {
    let nominal = nominal();
    let mut cal = steerfeel_core::Calibration::for_vehicle(
        &steerfeel_sim::controller::personalized::core_vehicle_parameters(&nominal),
    );
    tweak(&mut cal);
    let spec = LoopMarginSpec::standard(
        plant.clone(),
        HandCondition::Robot,
        StyleParams::typical(Style::Normal),
        20.0 / 3.6,
    );
    measure_loop_margins(&spec, &mut || {
        Tracker::Pid
            .controller_with(&cal, &nominal, Style::Normal)
            .expect("valid calibration")
    })
    .expect("measures")
    .margins
}

#[test]
fn table2_d_at_20_kph_is_why_the_default_differs_there() {
    // With Table 2's D at 20 km/h (0.23 s, P 8.52) the steering robot's stiff hold and the
    // virtual wheel form a mode near 2 Hz that the loop closes with too little margin; the
    // default's 1.0 s gives it the phase (docs/loop-margins.md, the D sweep).
    let plant = nominal();
    let measure_with = |kd_s: f64| robot_at_20_kph(&plant, |cal| cal.position_loop.kd_s[1] = kd_s);
    let table2 = measure_with(steerfeel_core::calibration::TABLE2_KD_S[1]);
    let default = measure_with(steerfeel_core::calibration::DEFAULT_KD_S[1]);
    assert!(
        !table2.meets(MIN_GAIN_MARGIN_DB, MIN_PHASE_MARGIN_DEG),
        "Table 2's D: {table2:?}"
    );
    assert!(
        default.meets(MIN_GAIN_MARGIN_DB, MIN_PHASE_MARGIN_DEG),
        "default D: {default:?}"
    );
}

#[test]
fn every_loop_stays_bounded_under_the_injection() {
    // The injected 3.6 Nm sines, stepped from 0.3 to 80 Hz, leave the wheel within 20 deg of
    // center and every measured point finite in every condition (an unstable loop or a limit
    // cycle would run away or NaN).
    for r in nominal_rows() {
        assert!(
            r.m.max_angle_deviation_rad.to_degrees() < 20.0,
            "{}: deviation {:.1} deg",
            r.line(),
            r.m.max_angle_deviation_rad.to_degrees()
        );
        assert!(r
            .m
            .response
            .iter()
            .all(|(a, b)| a.is_finite() && b.is_finite()));
    }
}

/// `tracker`'s rows, normal style, under each of the robustness set's plant variations, every
/// hand condition and speed (the controller on its nominal calibration).
fn varied_rows(tracker: Tracker) -> Vec<Row> {
    let jobs = steerfeel_sim::plant_variation::ROBUSTNESS_SET
        .iter()
        .map(|v| (tracker, Style::Normal, v.parse().unwrap()))
        .collect();
    measure(jobs, &SPEEDS_KPH)
}

#[test]
fn with_the_pid_tracker_every_varied_loop_has_6_db_and_45_deg_too() {
    // Issue 10 item 5 for the PID tracker: the six plant variations, the controller on its
    // nominal calibration, every hand condition, 0-140 km/h (120 conditions). Until the vehicle
    // loop's gain was scheduled (a third of it up to 20 km/h) five of them missed at 20 km/h, the
    // longer tire lag and the column's friction closing through the robot's hold mode (next test).
    assert_all_meet_the_bar(varied_rows(Tracker::Pid).iter());
}

#[test]
fn the_vehicle_loops_full_gain_at_20_kph_is_why_it_is_scheduled() {
    // With `vehicle_loop.kp` 1.5 at 20 km/h (no schedule) the robot's hold mode under a 1.5x
    // relaxation length has 0.2 dB / 1 deg (docs/loop-margins.md); the default's 0.5 meets the bar.
    let plant = "relaxation_length=1.5"
        .parse::<PlantVariation>()
        .unwrap()
        .apply(&nominal());
    let measure_with =
        |share: f64| robot_at_20_kph(&plant, |cal| cal.vehicle_loop.kp_speed_share[1] = share);
    let full = measure_with(1.0);
    let default = measure_with(steerfeel_core::vehicle_loop::DEFAULT_KP_SPEED_SHARE[1]);
    assert!(
        !full.meets(MIN_GAIN_MARGIN_DB, MIN_PHASE_MARGIN_DEG),
        "full gain: {full:?}"
    );
    assert!(
        default.meets(MIN_GAIN_MARGIN_DB, MIN_PHASE_MARGIN_DEG),
        "default share: {default:?}"
    );
}

#[test]
fn with_the_mpc_tracker_the_loop_has_6_db_and_45_deg_nominal_and_varied() {
    // The same bar for the MPC tracker: every style nominally, the normal style under the six
    // variations. It rests on two choices behind the core's seam (docs/loop-margins.md, "The
    // MPC's margins"): the column prediction holds the core's low-passed cancellation torque, not
    // the measured torsion-bar torque (hands off, phase margins were 11-26 deg at the steering
    // wheel's mode), and a lighter angle weight (with the crate's 3e4 the hand-on loops crossed
    // over near 15 Hz with 35-46 deg).
    let varied = varied_rows(Tracker::Mpc);
    assert_all_meet_the_bar(
        nominal_rows()
            .iter()
            .filter(|r| r.tracker == Tracker::Mpc)
            .chain(&varied),
    );
}

//! Independent check of `loop_margins::stability_margins` against python-control
//! (`control==0.10.1`, pinned by `scripts/setup-pyref.sh`, `scripts/pyref/margins_ref.py`): loops
//! measured by injection go to `control.stability_margins` as an FRD, and the gain margin, phase
//! margin and both crossover frequencies must agree with ours on the same points.
//!
//! Python is `$STEERFEEL_PYREF_PYTHON` or `<workspace>/.venv-pyref/bin/python`. Without it this
//! test is skipped with a printed reason, or fails under `CI=true` (run `scripts/setup-pyref.sh`).

use steerfeel_core::Style;
use steerfeel_sim::compare::Tracker;
use steerfeel_sim::driver::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::loop_margins::{measure_loop_margins, HandCondition, LoopMarginSpec};
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};
use steerfeel_testkit::{python_control_margins, require_or_skip, Tool};

#[test]
fn measured_loop_margins_agree_with_python_control() {
    let Some(python) = require_or_skip(
        Tool::PyrefPython,
        "measured_loop_margins_agree_with_python_control",
    ) else {
        return;
    };
    let plant = PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road: RoadSurface::DRY,
    };
    let style = Style::Normal;
    // The readers are compared where the measured response is clean. Until 2026-12-22 the cases
    // were hands off at 100 km/h and the MPC with a relaxed hand at 60 km/h; since
    // return-to-center no longer holds a wheel within 1 deg of center, those loops are the live
    // personalized loop, and their measured responses are noise-dominated where the readers
    // must interpolate (hands off: jagged by 2-5 dB and 20-40 deg between neighbouring points
    // around the wheel's mode at 8-10 Hz, so python-control's spline and our linear reading give
    // 18.1 against 17.3 dB; MPC relaxed: |L| 15-35 dB with random phase at 0.3-1.3 Hz, where the
    // spline finds spurious phase crossings). docs/loop-margins.md, "Where the measurement reads
    // noise".
    let cases: [(&str, HandCondition, f64, Tracker); 3] = [
        ("pid-firm-100", HandCondition::Firm, 100.0, Tracker::Pid),
        (
            "pid-relaxed-100",
            HandCondition::Relaxed,
            100.0,
            Tracker::Pid,
        ),
        ("mpc-firm-60", HandCondition::Firm, 60.0, Tracker::Mpc),
    ];
    for (tag, hands, kph, tracker) in cases {
        let mut make = || {
            tracker
                .controller(&plant, style)
                .expect("valid calibration")
        };
        let spec =
            LoopMarginSpec::standard(plant.clone(), hands, StyleParams::typical(style), kph / 3.6);
        let m = measure_loop_margins(&spec, &mut make).expect("measures");
        let points: Vec<(f64, f64, f64)> = m
            .frequencies_hz
            .iter()
            .zip(&m.response)
            .map(|(f, (re, im))| (std::f64::consts::TAU * f, *re, *im))
            .collect();
        let [gm_db, pm_deg, wpc, wgc] = python_control_margins(&python, &points, tag);
        let ours = m.margins;
        eprintln!("{tag}: python-control GM {gm_db} dB at {wpc} rad/s, PM {pm_deg} deg at {wgc} rad/s; ours {ours:?}");
        match ours.gain_margin_db {
            Some(g) => {
                assert!((g - gm_db).abs() < 0.3, "{tag}: GM {g} vs {gm_db}");
                let w = std::f64::consts::TAU * ours.phase_crossover_hz.unwrap();
                assert!(
                    (w / wpc - 1.0).abs() < 0.03,
                    "{tag}: phase crossover {w} vs {wpc}"
                );
            }
            None => assert!(
                !gm_db.is_finite() || gm_db < 0.0,
                "{tag}: python-control GM {gm_db}"
            ),
        }
        let p = ours.phase_margin_deg.expect("a gain crossover");
        assert!((p - pm_deg).abs() < 2.0, "{tag}: PM {p} vs {pm_deg}");
        let w = std::f64::consts::TAU * ours.gain_crossover_hz.unwrap();
        assert!(
            (w / wgc - 1.0).abs() < 0.03,
            "{tag}: gain crossover {w} vs {wgc}"
        );
    }
}

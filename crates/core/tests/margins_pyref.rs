//! Independent check of the loop-margin computation of `steerfeel_core::tuning` against
//! python-control (`control==0.10.1`, pinned by `scripts/setup-pyref.sh`): the frequency response
//! of the position loop at 100 km/h, hands off, goes to `control.stability_margins`, and the gain
//! margin, phase margin and both crossover frequencies must agree with `margins_of` on the same
//! sweep.
//!
//! Python is `$STEERFEEL_PYREF_PYTHON` or `<workspace>/.venv-pyref/bin/python`. Without it this
//! test is skipped with a printed reason, or fails under `CI=true` (run `scripts/setup-pyref.sh`).

use steerfeel_core::tuning::{loop_gain, margins_of, Hands, LoopController, LoopPlantModel};
use steerfeel_core::{Calibration, VehicleParameters};
use steerfeel_testkit::{python_control_margins, require_or_skip, Tool};

#[test]
fn position_loop_margins_agree_with_python_control() {
    let Some(python) = require_or_skip(
        Tool::PyrefPython,
        "position_loop_margins_agree_with_python_control",
    ) else {
        return;
    };
    let cal = Calibration::default();
    let p = VehicleParameters::paper();
    let v = 100.0 / 3.6;
    let model = LoopPlantModel::new(p, v, Hands::Off, 0.001);
    let ctrl = LoopController::from_calibration(&cal, v);
    let (w_min, w_max, n): (f64, f64, usize) = (1e-2, 2e4, 6000);
    let omega: Vec<f64> = (0..n)
        .map(|k| w_min * (w_max / w_min).powf(k as f64 / (n - 1) as f64))
        .collect();
    let points: Vec<(f64, f64, f64)> = omega
        .iter()
        .map(|&w| {
            let l = loop_gain(&model, &ctrl, w);
            (w, l.re, l.im)
        })
        .collect();
    let [gm_db, pm_deg, wpc, wgc] = python_control_margins(&python, &points, "core-position-loop");

    let m = margins_of(|w| loop_gain(&model, &ctrl, w), w_min, w_max, n, true);
    eprintln!(
        "python-control: GM {gm_db} dB at {wpc} rad/s, PM {pm_deg} deg at {wgc} rad/s; core: {m:?}"
    );
    assert!(m.stable);
    assert!(
        (m.gain_margin_db - gm_db).abs() < 0.05,
        "GM {} dB vs python-control {gm_db}",
        m.gain_margin_db
    );
    assert!(
        (m.phase_margin_deg - pm_deg).abs() < 0.2,
        "PM {} deg vs python-control {pm_deg}",
        m.phase_margin_deg
    );
    assert!(
        (m.phase_crossover_radps / wpc - 1.0).abs() < 0.01,
        "phase crossover {} vs {wpc}",
        m.phase_crossover_radps
    );
    assert!(
        (m.crossover_radps / wgc - 1.0).abs() < 0.01,
        "gain crossover {} vs {wgc}",
        m.crossover_radps
    );
}

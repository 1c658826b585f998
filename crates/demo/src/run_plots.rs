//! Charts of one closed-loop run, as `steerfeel simulate --plot` writes them: the steering-feel
//! diagram (torsion-bar torque against lateral acceleration, the style's map overlaid) and
//! intensity tracking against its target (the paper's Figs. 9-11 (a) and (b)).

use std::path::Path;
use steerfeel_core::feel_map::{feel_point, map_of, torque_for_intensity, FeelPoint};
use steerfeel_core::{Calibration, Style};
use steerfeel_io::write_atomic;
use steerfeel_report::{Axis, Chart, ChartSize, NamedValues, Series, TimeSeriesChart, XyChart};
use steerfeel_sim::runner::RunSpec;
use steerfeel_sim::trace::Sample;

use crate::DemoError;

/// Size of the charts [`write_run_plots`] writes.
pub const RUN_PLOT_SIZE: ChartSize = ChartSize {
    width_px: 900,
    height_px: 600,
};

/// The style's feel map at `speed_mps`.
pub fn feel_map_point(calibration: &Calibration, style: Style, speed_mps: f64) -> FeelPoint {
    feel_point(
        &calibration.feel.speed_breakpoints_mps,
        map_of(&calibration.feel, style),
        speed_mps,
    )
}

/// The map's steady-state torque over `-max..max` m/s^2 (the intended torque; the measured
/// torsion-bar torque adds the simulated hysteresis on top).
pub fn map_curve(p: &FeelPoint, max_mps2: f64) -> (Vec<f64>, Vec<f64>) {
    let n = 121;
    let mut ay = Vec::with_capacity(n);
    let mut torque = Vec::with_capacity(n);
    for i in 0..n {
        let a = -max_mps2 + 2.0 * max_mps2 * i as f64 / (n - 1) as f64;
        if let Some(t) = torque_for_intensity(p, a) {
            ay.push(a);
            torque.push(t);
        }
    }
    (ay, torque)
}

/// Torsion-bar torque against lateral acceleration over the samples from `from_s` on, with the
/// map (if any) as the dashed target.
pub fn feel_diagram(title: &str, trace: &[Sample], from_s: f64, map: Option<&FeelPoint>) -> Chart {
    let window: Vec<&Sample> = trace.iter().filter(|s| s.time_s >= from_s).collect();
    let ay: Vec<f64> = window.iter().map(|s| s.lateral_accel_mps2).collect();
    let torque: Vec<f64> = window.iter().map(|s| s.torsion_bar_torque_nm).collect();
    let mut chart = XyChart::new(
        title,
        Axis::new("Lateral acceleration", "m/s²"),
        Axis::new("Torsion-bar torque", "N·m"),
    )
    .with_series(Series::line("Measured", &ay, &torque));
    if let Some(p) = map {
        let peak = ay.iter().fold(0.5f64, |m, a| m.max(a.abs()));
        let (x, y) = map_curve(p, peak);
        chart = chart.with_target(Series::line("Target feel map (intended torque)", &x, &y));
    }
    Chart::Xy(chart)
}

/// Actual steering motion intensity against its target over time; `None` when the run has no
/// target (a conventional controller).
pub fn tracking_chart(title: &str, trace: &[Sample]) -> Option<Chart> {
    if !trace.iter().any(|s| s.target_intensity_mps2.is_finite()) {
        return None;
    }
    let t: Vec<f64> = trace.iter().map(|s| s.time_s).collect();
    let actual: Vec<f64> = trace
        .iter()
        .map(|s| {
            if s.intensity_mps2.is_finite() {
                s.intensity_mps2
            } else {
                s.lateral_accel_mps2
            }
        })
        .collect();
    let target: Vec<f64> = trace.iter().map(|s| s.target_intensity_mps2).collect();
    Some(Chart::TimeSeries(TimeSeriesChart::new(
        title,
        Axis::new("Steering motion intensity", "m/s²"),
        &t,
        NamedValues::new("Actual", &actual),
        NamedValues::new("Target", &target),
    )))
}

/// The feel controller a run used, for the target map of its plots.
#[derive(Debug, Clone, Copy)]
pub struct FeelTarget<'a> {
    /// The calibration the controller ran.
    pub calibration: &'a Calibration,
    /// Its feel style.
    pub style: Style,
}

fn write_svg(path: &Path, chart: &Chart) -> Result<(), DemoError> {
    let svg = chart
        .to_svg(RUN_PLOT_SIZE)
        .map_err(|source| DemoError::Plot {
            path: path.to_path_buf(),
            source,
        })?;
    write_atomic(path, svg.as_bytes())
        .map_err(|e| DemoError::io(format!("write {}", e.path.display()), e.source))
}

/// Writes `feel.svg` and, with a feel target, `tracking.svg` into `dir` (created); `target` is
/// `None` for a controller without a feel map (the baseline).
pub fn write_run_plots(
    dir: &Path,
    spec: &RunSpec,
    trace: &[Sample],
    target: Option<FeelTarget<'_>>,
) -> Result<(), DemoError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| DemoError::io(format!("create {}", dir.display()), e))?;
    let speed = spec.scenario.nominal_speed_mps();
    let name = &spec.scenario.name;
    let (map, label) = match target {
        None => (None, "baseline".to_string()),
        Some(t) => (
            Some(feel_map_point(t.calibration, t.style, speed)),
            format!("personalized, {}", t.style.name()),
        ),
    };
    let feel = feel_diagram(
        &format!("Steering feel: {name} ({label})"),
        trace,
        spec.scenario.analysis_start_s,
        map.as_ref(),
    );
    write_svg(&dir.join("feel.svg"), &feel)?;
    if let Some(chart) = tracking_chart(&format!("Intensity tracking: {name} ({label})"), trace) {
        write_svg(&dir.join("tracking.svg"), &chart)?;
    }
    Ok(())
}

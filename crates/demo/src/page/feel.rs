//! The feel-map section (paper Fig. 5) and each style's feel diagrams and intensity tracking
//! (paper Figs. 9-11).

use steerfeel_core::Style;
use steerfeel_report::{Axis, Figure, NamedValues, Report, Series, TimeSeriesChart, XyChart};
use steerfeel_sim::scenario::ScenarioKind;
use steerfeel_sim::vehicle::RoadSurface;

use super::common::{
    column, decimate, intensity, paper_figure, style_color, test_title, BASELINE_COLOR,
};
use crate::feel_runs::{find, Controller, FeelRun};
use steerfeel_core::feel_map::{feel_point, intensity_for_torque, map_of, torque_for_intensity};

/// The feel maps of the three styles at a low and a high speed.
pub fn feel_map_section(r: &mut Report) {
    let feel = steerfeel_sim::margin_sweep::our_calibration(&crate::plant(RoadSurface::DRY)).feel;
    let sec = r.section("Feel maps (paper Fig. 5)");
    sec.paragraph(
        "Each style's map from the driver's intended torque to the target steering motion \
         intensity: zero inside a deadband, then a torque gradient that saturates smoothly. \
         Aggressive is the heaviest (most torque per m/s²), conservative the lightest.",
    );
    let torque: Vec<f64> = (0..=240).map(|i| -6.0 + 0.05 * i as f64).collect();
    for (id, kph) in [("feel-map-low", 20.0), ("feel-map-high", 100.0)] {
        let mut chart = XyChart::new(
            format!("Feel maps at {kph:.0} km/h"),
            Axis::new("Intended torque", "N·m"),
            Axis::new("Target steering motion intensity", "m/s²"),
        );
        for style in Style::ALL {
            let p = feel_point(&feel.speed_breakpoints_mps, map_of(&feel, style), kph / 3.6);
            let a: Vec<f64> = torque
                .iter()
                .map(|&t| intensity_for_torque(&p, t))
                .collect();
            chart = chart.with_series(
                Series::line(style.name(), &torque, &a).with_color(style_color(style)),
            );
        }
        sec.figure(Figure::new(
            id,
            format!(
                "Target intensity against intended torque for the three styles at {kph:.0} km/h \
                 ({}).",
                if kph < 50.0 {
                    "low speed, paper Fig. 5a"
                } else {
                    "high speed, paper Fig. 5b"
                }
            ),
            chart,
        ));
    }
}

/// The target curve of a feel diagram: the map's steady-state torque for each intensity.
fn target_curve(style: Style, speed_mps: f64, max_mps2: f64) -> (Vec<f64>, Vec<f64>) {
    let feel = steerfeel_sim::margin_sweep::our_calibration(&crate::plant(RoadSurface::DRY)).feel;
    let p = feel_point(&feel.speed_breakpoints_mps, map_of(&feel, style), speed_mps);
    let n = 200;
    let lim = max_mps2.min(0.98 * p.saturation_mps2).max(0.1);
    let a: Vec<f64> = (0..=n)
        .map(|i| -lim + 2.0 * lim * i as f64 / n as f64)
        .collect();
    let t: Vec<f64> = a
        .iter()
        .map(|&x| torque_for_intensity(&p, x).unwrap_or(f64::NAN))
        .collect();
    (a, t)
}

/// Each style's feel diagram and intensity tracking per test on the dry road.
pub fn feel_sections(r: &mut Report, runs: &[FeelRun]) {
    for style in [Style::Normal, Style::Aggressive, Style::Conservative] {
        let sec = r.section(format!(
            "Steering feel, {} style (paper {})",
            style.name(),
            paper_figure(style)
        ));
        sec.paragraph(format!(
            "The {} feel controller (PID position loop) with a {}-style driver on the dry road. \
             In each pair, first the steering-feel diagram: torsion-bar torque against steering \
             motion intensity, with the target map dashed (the measured torque also carries the \
             simulated hysteresis, so it loops around the target); the baseline is drawn against \
             lateral acceleration. Then the intensity against its target over time. While the \
             controller is in a fault or recovering its assist ramps to zero and its intensity \
             and target read zero: the captions give how long that lasted.",
            style.name(),
            style.name()
        ));
        for kind in [
            ScenarioKind::Static,
            ScenarioKind::Dlc,
            ScenarioKind::OnCenter,
        ] {
            let Some(pid) = find(runs, style, kind, RoadSurface::DRY, Controller::Pid) else {
                continue;
            };
            let tr = decimate(&pid.trace);
            let x = column(&tr, intensity);
            let y = column(&tr, |s| s.torsion_bar_torque_nm);
            let peak = x
                .iter()
                .filter(|v| v.is_finite())
                .fold(0.0f64, |m, v| m.max(v.abs()));
            let (ta, tt) = target_curve(style, pid.speed_mps, 1.05 * peak);
            let mut chart = XyChart::new(
                format!("{} feel, {}", style.name(), test_title(kind)),
                Axis::new("Steering motion intensity", "m/s²"),
                Axis::new("Torsion-bar torque", "N·m"),
            )
            .with_series(
                Series::line(format!("{} controller", style.name()), &x, &y)
                    .with_color(style_color(style)),
            );
            if kind != ScenarioKind::Static {
                if let Some(base) = find(runs, style, kind, RoadSurface::DRY, Controller::Baseline)
                {
                    let b = decimate(&base.trace);
                    chart = chart.with_series(
                        Series::line(
                            "baseline",
                            &column(&b, |s| s.lateral_accel_mps2),
                            &column(&b, |s| s.torsion_bar_torque_nm),
                        )
                        .with_color(BASELINE_COLOR),
                    );
                }
            }
            chart = chart.with_target(Series::line("target map", &ta, &tt));
            sec.figure(Figure::new(
                format!("feel-{}-{}", style.name(), kind.name()),
                format!(
                    "Steering-feel diagram, {} at {:.0} km/h ({} a): torsion-bar torque against \
                     intensity, target map dashed{}.",
                    test_title(kind),
                    pid.speed_mps * 3.6,
                    paper_figure(style),
                    if kind == ScenarioKind::Static {
                        "; at standstill the intensity is the lateral acceleration the wheel \
                         angle would give at the kinematic reference speed"
                    } else {
                        ", baseline grey"
                    }
                ) + &if pid.status.core_fault_steps > 0 {
                    format!(
                        " The controller was in a fault or recovering for {} of {} steps.",
                        pid.status.core_fault_steps, pid.timing.steps
                    )
                } else {
                    String::new()
                },
                chart,
            ));
            let time = column(&tr, |s| s.time_s);
            let chart = TimeSeriesChart::new(
                format!("{} intensity tracking, {}", style.name(), test_title(kind)),
                Axis::new("Steering motion intensity", "m/s²"),
                &time,
                NamedValues::new("actual", &column(&tr, |s| s.intensity_mps2))
                    .with_color(style_color(style)),
                NamedValues::new("target", &column(&tr, |s| s.target_intensity_mps2)),
            );
            let nrmse = pid.metrics.tracking.and_then(|t| t.ay_tracking_nrmse);
            sec.figure(Figure::new(
                format!("tracking-{}-{}", style.name(), kind.name()),
                format!(
                    "Intensity tracking, {} ({} b): the actual steering motion intensity against \
                     the target the feel map asks for; NRMSE {}. The controller was in a fault or \
                     recovering (assist ramping to zero) for {} of {} steps.",
                    test_title(kind),
                    paper_figure(style),
                    nrmse.map_or("n/a".into(), |v| format!("{v:.3}")),
                    pid.status.core_fault_steps,
                    pid.timing.steps,
                ) + &pid.status.first_fault.as_ref().map_or(String::new(), |f| {
                    format!(
                        " First fault: {f} at {:.2} s.",
                        pid.status.first_fault_time_s.unwrap_or(f64::NAN)
                    )
                }),
                chart,
            ));
        }
    }
}

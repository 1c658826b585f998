//! The return-to-center section: steering-wheel angle after release, per road.

use steerfeel_core::Style;
use steerfeel_report::{Axis, Figure, Report, Series, XyChart};
use steerfeel_sim::scenario::ScenarioKind;

use super::common::{column, decimate, style_color, BASELINE_COLOR};
use crate::feel_runs::{find, Controller, FeelRun};
use crate::DemoConfig;

/// Steering-wheel angle after release on each road.
pub fn return_section(r: &mut Report, config: &DemoConfig, runs: &[FeelRun]) {
    let sec = r.section("Return to center");
    sec.paragraph(
        "The steering robot holds the wheel at 90 deg at 35 km/h and lets go; from then on only \
         the aligning torque and the controller bring the wheel back. Each style's controller \
         against the baseline.",
    );
    for road in config.roads() {
        let mut chart = XyChart::new(
            format!("Return to center, {} road", road.name()),
            Axis::new("Time", "s"),
            Axis::new("Steering-wheel angle", "deg"),
        );
        let mut any = false;
        for style in Style::ALL {
            if let Some(run) = find(runs, style, ScenarioKind::Return, road, Controller::Pid) {
                let tr = decimate(&run.trace);
                chart = chart.with_series(
                    Series::line(
                        style.name(),
                        &column(&tr, |s| s.time_s),
                        &column(&tr, |s| s.steering_wheel_angle_rad.to_degrees()),
                    )
                    .with_color(style_color(style)),
                );
                any = true;
            }
        }
        if let Some(base) = find(
            runs,
            Style::Normal,
            ScenarioKind::Return,
            road,
            Controller::Baseline,
        ) {
            let tr = decimate(&base.trace);
            chart = chart.with_series(
                Series::line(
                    "baseline",
                    &column(&tr, |s| s.time_s),
                    &column(&tr, |s| s.steering_wheel_angle_rad.to_degrees()),
                )
                .with_color(BASELINE_COLOR),
            );
        }
        if any {
            sec.figure(Figure::new(
                format!("return-{}", road.name()),
                format!(
                    "Steering-wheel angle after release on the {} road (mu {}), each style's \
                     controller and the baseline.",
                    road.name(),
                    road.mu
                ),
                chart,
            ));
        }
    }
}

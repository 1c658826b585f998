//! The feel-quality table: what the driver feels of the torque in each style's lane change and
//! on-center weave, beside the baseline (docs/metrics.md, "Felt torque" and "On-center").

use steerfeel_report::{Cell, Report, Table};
use steerfeel_sim::scenario::ScenarioKind;

use super::common::{opt_cell, test_title};
use crate::feel_runs::{find, Controller, FeelRun};

/// The tests the table covers.
const TESTS: [ScenarioKind; 2] = [ScenarioKind::Dlc, ScenarioKind::OnCenter];

/// The table of felt-torque and ISO 13674-1 on-center figures per style, test, road and
/// controller.
pub fn feel_quality_section(r: &mut Report, runs: &[FeelRun]) {
    let sec = r.section("Feel quality: the torque the driver feels");
    sec.paragraph(
        "What the driver feels, computed from the 1 kHz torsion-bar torque of every run: its \
         ripple above 10 Hz (a buzz), the largest rate of the assist torque, its peak, and how far \
         it is from the torque the style's target feel prescribes for the motion the car achieved \
         (feel error; the baseline has no target feel). For the on-center weave also the ISO \
         13674-1 set: torque gradient at 0 g, torque at 0.1 g, hysteresis torque and steering \
         sensitivity. Bars of the feel-quality work: ripple at most 1.5x the baseline's + 0.02 Nm, \
         rate at most 1 000 Nm/s, feel error at most 0.5 Nm on dry.",
    );
    let mut t = Table::new([
        "style",
        "test",
        "road",
        "controller",
        "ripple, Nm",
        "assist rate max, Nm/s",
        "peak torque, Nm",
        "feel error, Nm",
        "gradient at 0 g, Nm/g",
        "torque at 0.1 g, Nm",
        "hysteresis, Nm",
        "sensitivity, g/100 deg",
    ])
    .with_caption("Feel quality per style, test and road (n/a: not defined for that run).");
    let mut keys: Vec<_> = runs
        .iter()
        .filter(|r| r.key.controller == Controller::Pid && TESTS.contains(&r.key.kind))
        .map(|r| (r.key.style, r.key.kind, r.key.road))
        .collect();
    keys.dedup();
    for &(style, kind, road) in &keys {
        for controller in [Controller::Baseline, Controller::Pid, Controller::Mpc] {
            let Some(run) = find(runs, style, kind, road, controller) else {
                continue;
            };
            let felt = run.metrics.felt_torque;
            let oc = run.metrics.on_center;
            t.push_row(vec![
                Cell::text(style.name()),
                Cell::text(test_title(kind)),
                Cell::text(road.name()),
                Cell::text(controller.name()),
                opt_cell(felt.map(|f| f.torque_ripple_rms_nm), 4),
                opt_cell(felt.map(|f| f.assist_rate_max_nm_per_s), 0),
                opt_cell(felt.map(|f| f.peak_driver_torque_nm), 2),
                opt_cell(felt.and_then(|f| f.feel_torque_error_rms_nm), 3),
                opt_cell(oc.and_then(|o| o.torque_gradient_0g_nm_per_g), 1),
                opt_cell(oc.and_then(|o| o.torque_at_0p1g_nm), 2),
                opt_cell(oc.and_then(|o| o.hysteresis_torque_nm), 2),
                opt_cell(oc.and_then(|o| o.steering_sensitivity_g_per_100deg), 2),
            ]);
        }
    }
    sec.table(t);

    sec.paragraph(
        "Where the feel error comes from. Step by step it is the sum of three parts, cut at the \
         controller's own intended torque and target intensity (docs/metrics.md, \
         feel_error_split): what the controller misreads of the driver's intent (sensor noise \
         and delay, the wheel's own inertia and damping), what the rendering between the map and \
         the target intensity adds (the virtual wheel's inertia and damping, which lag the \
         target behind the torque), and the vehicle and position loops' tracking error, seen as \
         torque. Each column is that part's RMS; they do not add, each says how large its source \
         is.",
    );
    let mut split = Table::new([
        "style",
        "test",
        "road",
        "controller",
        "feel error, Nm",
        "intended, Nm",
        "rendering, Nm",
        "tracking, Nm",
    ])
    .with_caption("The feel error's parts (RMS) per style, test and road.");
    for (style, kind, road) in &keys {
        for controller in [Controller::Pid, Controller::Mpc] {
            let Some(felt) = find(runs, *style, *kind, *road, controller)
                .and_then(|run| run.metrics.felt_torque)
            else {
                continue;
            };
            let parts = felt.feel_error_split;
            split.push_row(vec![
                Cell::text(style.name()),
                Cell::text(test_title(*kind)),
                Cell::text(road.name()),
                Cell::text(controller.name()),
                opt_cell(felt.feel_torque_error_rms_nm, 3),
                opt_cell(parts.map(|p| p.intended_rms_nm), 3),
                opt_cell(parts.map(|p| p.rendering_rms_nm), 3),
                opt_cell(parts.map(|p| p.tracking_rms_nm), 3),
            ]);
        }
    }
    sec.table(split);
}

//! PID against MPC (paper Fig. 12): intensity traces of the aggressive style and the compare
//! table.

use steerfeel_core::Style;
use steerfeel_report::{Axis, Cell, Figure, Report, Series, Table, XyChart};
use steerfeel_sim::scenario::ScenarioKind;
use steerfeel_sim::vehicle::RoadSurface;

use super::common::{column, decimate, opt_cell, style_color, test_title, MPC_COLOR};
use crate::feel_runs::{find, Controller, FeelRun};
use steerfeel_sim::compare::{CompareRow, Tracker as CompareTracker};

/// PID against MPC: the aggressive style's traces and the compare table.
pub fn mpc_section(r: &mut Report, runs: &[FeelRun], compare: &[CompareRow]) {
    let sec = r.section("PID against MPC (paper Fig. 12)");
    sec.paragraph(
        "The same feel controller with the MPC steering-position tracker (a linear MPC solved by \
         clarabel each 1 ms step, the PID as its fallback) in place of the PID. The paper finds no \
         significant difference in the feel and a lower computing cost for the PID; the table \
         (from steerfeel compare's own runs) gives both trackers' tracking errors and the measured \
         wall-clock time per controller step on this machine (the only numbers on this page that \
         vary between runs).",
    );
    for kind in [
        ScenarioKind::Static,
        ScenarioKind::Dlc,
        ScenarioKind::OnCenter,
    ] {
        let style = Style::Aggressive;
        let (Some(pid), Some(mpc)) = (
            find(runs, style, kind, RoadSurface::DRY, Controller::Pid),
            find(runs, style, kind, RoadSurface::DRY, Controller::Mpc),
        ) else {
            continue;
        };
        let p = decimate(&pid.trace);
        let m = decimate(&mpc.trace);
        let chart = XyChart::new(
            format!("PID vs MPC, aggressive, {}", test_title(kind)),
            Axis::new("Time", "s"),
            Axis::new("Steering motion intensity", "m/s²"),
        )
        .with_series(
            Series::line(
                "PID",
                &column(&p, |s| s.time_s),
                &column(&p, |s| s.intensity_mps2),
            )
            .with_color(style_color(style)),
        )
        .with_series(
            Series::line(
                "MPC",
                &column(&m, |s| s.time_s),
                &column(&m, |s| s.intensity_mps2),
            )
            .with_color(MPC_COLOR),
        )
        .with_target(Series::line(
            "target (PID run)",
            &column(&p, |s| s.time_s),
            &column(&p, |s| s.target_intensity_mps2),
        ));
        sec.figure(Figure::new(
            format!("mpc-aggressive-{}", kind.name()),
            format!(
                "Aggressive style, {}, dry road: intensity with the PID and with the MPC tracker \
                 against the target (dashed); where the two trackers agree the MPC line covers the \
                 PID line.",
                test_title(kind)
            ),
            chart,
        ));
    }
    let mut t = Table::new([
        "style",
        "test",
        "PID NRMSE",
        "MPC NRMSE",
        "PID max torque, N·m",
        "MPC max torque, N·m",
        "PID step median, µs",
        "MPC step median, µs",
        "MPC step p99, µs",
        "MPC fallback steps",
        "core fault steps PID / MPC",
    ])
    .with_caption(
        "steerfeel compare's runs (dry road, logged at 1 kHz, one run at a time): intensity \
         tracking error, peak torsion-bar torque, measured controller step times and how often the \
         MPC fell back to the PID or the core faulted.",
    );
    for pid in compare.iter().filter(|c| c.tracker == CompareTracker::Pid) {
        let Some(mpc) = compare.iter().find(|c| {
            c.tracker == CompareTracker::Mpc && c.style == pid.style && c.scenario == pid.scenario
        }) else {
            continue;
        };
        t.push_row(vec![
            Cell::text(pid.style),
            Cell::text(pid.scenario),
            opt_cell(pid.ay_tracking_nrmse, 3),
            opt_cell(mpc.ay_tracking_nrmse, 3),
            Cell::number(pid.max_torque_nm, 2),
            Cell::number(mpc.max_torque_nm, 2),
            Cell::number(pid.step_us_median, 2),
            Cell::number(mpc.step_us_median, 2),
            Cell::number(mpc.step_us_p99, 1),
            Cell::integer(mpc.mpc_fallback_steps as i64),
            Cell::text(format!(
                "{} / {}",
                pid.core_fault_steps, mpc.core_fault_steps
            )),
        ]);
    }
    sec.table(t);
}

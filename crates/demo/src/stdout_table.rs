//! The short table the demo prints on stdout: recognition, tracking per style and test on the dry
//! road, and the margins.

use steerfeel_core::Style;

use crate::feel_runs::{Controller, TESTS};
use crate::Summary;

fn pct(x: f64) -> String {
    if x.is_finite() {
        format!("{:.1} %", 100.0 * x)
    } else {
        "n/a".to_string()
    }
}

fn num(x: Option<f64>, decimals: usize) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v:.decimals$}"),
        _ => "-".to_string(),
    }
}

/// The short table printed on stdout: recognition, tracking per style and test on the dry road,
/// and the margins.
pub fn stdout_table(s: &Summary) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let o = &s.offline;
    let _ = writeln!(
        out,
        "recognition: {} events from {} drivers; offline held-out accuracy {} ({} samples); \
         online {} vs FCM, {} vs truth ({} new drivers)",
        o.events_total,
        s.population.drivers,
        pct(o.held_out_accuracy),
        o.held_out_per_style.aggressive
            + o.held_out_per_style.normal
            + o.held_out_per_style.conservative,
        pct(s.online.accuracy_vs_fcm),
        pct(s.online.accuracy_vs_truth),
        s.online.drivers
    );
    let _ = writeln!(
        out,
        "feel runs, dry road: intensity tracking NRMSE (PID, MPC); torsion-bar torque, Nm (baseline, PID; \
         static: peak, dlc: max, on-center: at 0.1 g)"
    );
    let _ = writeln!(
        out,
        "  {:<13} {:<10} {:>8} {:>8} {:>10} {:>8}",
        "style", "test", "PID", "MPC", "T base", "T PID"
    );
    for style in Style::ALL {
        for kind in TESTS {
            let find = |c: Controller| {
                s.feel_runs.iter().find(|r| {
                    r.style == style.name()
                        && r.metrics.kind == kind.name()
                        && r.road == "dry"
                        && r.controller == c.name()
                })
            };
            let nrmse =
                |c| find(c).and_then(|r| r.metrics.tracking.and_then(|t| t.ay_tracking_nrmse));
            let peak = |c| find(c).and_then(|r| r.metrics.peak_torque_nm());
            let _ = writeln!(
                out,
                "  {:<13} {:<10} {:>8} {:>8} {:>10} {:>8}",
                style.name(),
                kind.name(),
                num(nrmse(Controller::Pid), 3),
                num(nrmse(Controller::Mpc), 3),
                num(peak(Controller::Baseline), 2),
                num(peak(Controller::Pid), 2)
            );
        }
    }
    let t = &s.tuning;
    let _ =
        write!(
        out,
        "tuning 0-140 km/h (linearized position loop): ours min GM {:.1} dB, min PM {:.1} deg ({}); \
         Table 2 min GM {:.1} dB, min PM {:.1} deg ({})",
        t.ours_min_gain_margin_db,
        t.ours_min_phase_margin_deg,
        if t.ours_meets_criteria { "meets 6 dB / 45 deg" } else { "misses 6 dB / 45 deg" },
        t.table2_min_gain_margin_db,
        t.table2_min_phase_margin_deg,
        if t.table2_meets_criteria {
            "meets".to_string()
        } else {
            format!("misses at {:?} km/h", t.table2_failing_speeds_kph)
        }
    );
    let m = &s.measured_margins;
    let _ = write!(
        out,
        "\nmargins measured in the closed loop (sine injection, whole controller): {} of {} \
         conditions meet 6 dB / 45 deg (docs/loop-margins.md)",
        m.meeting_bar, m.conditions
    );
    out
}

//! Every metric of every feel run against the baseline.

use steerfeel_report::{Cell, Report, Table};

use super::common::opt_cell;
use crate::feel_runs::{find, Controller, FeelRun};

/// The numeric metrics of a run, as (key, value) in the JSON's order.
fn numeric_metrics(run: &FeelRun) -> Vec<(String, Option<f64>)> {
    let mut out = Vec::new();
    for v in [
        serde_json::to_value(&run.metrics).unwrap_or_default(),
        serde_json::to_value(&run.status).unwrap_or_default(),
    ] {
        if let Some(obj) = v.as_object() {
            for (k, val) in obj {
                if matches!(
                    k.as_str(),
                    "duration_s" | "scenario" | "kind" | "first_fault" | "first_fault_time_s"
                ) {
                    continue;
                }
                if val.is_number() || val.is_null() {
                    out.push((k.clone(), val.as_f64()));
                }
            }
        }
    }
    out
}

/// The table of every metric of every feel run against the baseline.
pub fn metrics_section(r: &mut Report, runs: &[FeelRun]) {
    let sec = r.section("Every metric against the baseline");
    sec.paragraph(
        "Every metric of every feel run: the baseline, the personalized controller with the PID \
         and (where run) the MPC tracker, and the PID run's difference from the baseline. Metric \
         definitions are in docs/metrics.md; tracking metrics exist only for the personalized \
         controller.",
    );
    let mut t = Table::new([
        "style",
        "test",
        "road",
        "metric",
        "baseline",
        "PID",
        "MPC",
        "PID - baseline",
    ])
    .with_caption("All feel-run metrics (n/a: not defined for that run).");
    let mut keys: Vec<_> = runs
        .iter()
        .filter(|r| r.key.controller == Controller::Pid)
        .map(|r| (r.key.style, r.key.kind, r.key.road))
        .collect();
    keys.dedup();
    for (style, kind, road) in keys {
        let get = |c| find(runs, style, kind, road, c).map(numeric_metrics);
        let (Some(pid), base, mpc) = (
            get(Controller::Pid),
            get(Controller::Baseline),
            get(Controller::Mpc),
        ) else {
            continue;
        };
        let lookup = |m: &Option<Vec<(String, Option<f64>)>>, k: &str| {
            m.as_ref()
                .and_then(|v| v.iter().find(|(kk, _)| kk == k).and_then(|(_, x)| *x))
        };
        for (k, pv) in &pid {
            let b = lookup(&base, k);
            let m = lookup(&mpc, k);
            let count = k.ends_with("_steps") || k == "cones_hit";
            let cell = |v: Option<f64>| match v {
                Some(x) if count => Cell::integer(x as i64),
                _ => opt_cell(v, 3),
            };
            let d = match (pv, b) {
                (Some(p), Some(b)) if count => Cell::signed(p - b, 0),
                (Some(p), Some(b)) => Cell::signed(p - b, 3),
                _ => Cell::number(f64::NAN, 3),
            };
            t.push_row(vec![
                Cell::text(style.name()),
                Cell::text(kind.name()),
                Cell::text(road.name()),
                Cell::text(k),
                cell(b),
                cell(*pv),
                cell(m),
                d,
            ]);
        }
    }
    sec.table(t);
}

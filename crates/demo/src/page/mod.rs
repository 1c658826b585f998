//! The report page: every plot with a sentence saying what it shows, the tables, and the
//! headline numbers, one section per file. One colour per style in every chart.

mod common;
mod feel;
mod feel_quality;
mod metrics;
mod mpc;
mod recognition;
mod return_to_center;
mod tuning;

pub use common::{style_color, BASELINE_COLOR, MAX_POINTS, MPC_COLOR, TABLE2_COLOR};

use steerfeel_report::{Report, SummaryItem};
use steerfeel_sim::compare::CompareRow;
use steerfeel_sim::margin_sweep::MarginsTable;

use crate::feel_runs::FeelRun;
use crate::output::PLOTS_DIR;
use crate::recognition::{Offline, Online};
use crate::{DemoConfig, Summary};

/// Everything the page is drawn from.
#[derive(Debug, Clone, Copy)]
pub struct PageInputs<'a> {
    /// The demo's configuration.
    pub config: &'a DemoConfig,
    /// `summary.json`.
    pub summary: &'a Summary,
    /// The offline model and its events.
    pub offline: &'a Offline,
    /// The online check.
    pub online: &'a Online,
    /// Every feel run.
    pub runs: &'a [FeelRun],
    /// The compare runs.
    pub compare: &'a [CompareRow],
    /// The margin sweep.
    pub margins: &'a MarginsTable,
}

/// Builds the page.
pub fn build(inputs: &PageInputs<'_>) -> Report {
    let PageInputs {
        config,
        summary,
        offline,
        online,
        runs,
        compare,
        margins,
    } = *inputs;
    let mut r = Report::new("steerfeel demo: personalized EPS steering feel, end to end");
    r.with_figure_dir(PLOTS_DIR);
    r.intro(format!(
        "Every number on this page was produced by one steerfeel demo{} run (seed {}) on \
         built-in defaults: {} simulated drivers (1:2:1 aggressive, normal, conservative; the \
         torque-aware path-following driver of docs/driver.md) drove the eleven-curve \
         recognition course with the baseline controller; their steering events \
         trained the recognition model (Table 1 features, PCA, Fuzzy C-Means, a 3-10-3 network); \
         {} new drivers were recognized online; then each style's feel controller ran the \
         standard tests on {} against the baseline. All data are in summary.json.",
        if config.quick { " --quick" } else { "" },
        config.seed,
        summary.population.drivers,
        summary.online.drivers,
        config
            .roads()
            .iter()
            .map(|r| format!("{} (mu {})", r.name(), r.mu))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    headline(&mut r, summary);
    recognition::recognition_section(&mut r, summary, offline, online);
    feel::feel_map_section(&mut r);
    feel::feel_sections(&mut r, runs);
    feel_quality::feel_quality_section(&mut r, runs);
    mpc::mpc_section(&mut r, runs, compare);
    return_to_center::return_section(&mut r, config, runs);
    tuning::tuning_section(&mut r, summary, margins);
    metrics::metrics_section(&mut r, runs);
    r
}

fn headline(r: &mut Report, s: &Summary) {
    let h = &s.headline;
    let pct = |x: f64| format!("{:.1} %", 100.0 * x);
    r.summary(
        SummaryItem::new("Offline accuracy", pct(h.offline_held_out_accuracy)).with_detail(
            format!(
                "network vs FCM, {} held-out events (paper: 100 %)",
                s.offline.held_out_per_style.aggressive
                    + s.offline.held_out_per_style.normal
                    + s.offline.held_out_per_style.conservative
            ),
        ),
    );
    r.summary(
        SummaryItem::new("Online accuracy", pct(h.online_accuracy_vs_fcm)).with_detail(format!(
            "vs FCM label, {} new drivers (paper: 95 %)",
            s.online.drivers
        )),
    );
    r.summary(
        SummaryItem::new("Online vs truth", pct(h.online_accuracy_vs_truth))
            .with_detail("recognized style = the driver's latent style"),
    );
    r.summary(
        SummaryItem::new(
            "Worst tracking NRMSE",
            h.worst_pid_ay_tracking_nrmse
                .map_or("n/a".into(), |v| format!("{v:.3}")),
        )
        .with_detail("PID tracker, intensity vs target, over all feel runs"),
    );
    r.summary(
        SummaryItem::new(
            "Min phase margin",
            format!("{:.1} deg", h.min_phase_margin_deg),
        )
        .with_detail("our PID schedule, 0-140 km/h, hands on and off"),
    );
    r.summary(
        SummaryItem::new("Min gain margin", format!("{:.1} dB", h.min_gain_margin_db))
            .with_detail("our PID schedule, 0-140 km/h, hands on and off"),
    );
}

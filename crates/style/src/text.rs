//! The reports of training and recognition as plain text, one line per event, driver or stage
//! (what the `steerfeel` command prints; the JSON forms are the reports' serde output).

use steerfeel_core::Style;

use crate::{PopulationScore, ProjectionSource, RecognitionReport, TrainReport};

fn probs_text(p: &[f64; 3]) -> String {
    Style::ALL
        .iter()
        .map(|s| format!("{} {:.3}", s.name(), p[s.index()]))
        .collect::<Vec<_>>()
        .join(", ")
}

/// One log's recognition, as `steerfeel recognize --log` prints it.
pub fn recognition_text(r: &RecognitionReport) -> String {
    let mut s = format!(
        "{} samples over {:.1} s ({} skipped as non-finite), mode {}\n",
        r.samples, r.duration_s, r.samples_skipped, r.mode
    );
    for (i, e) in r.events.iter().enumerate() {
        s.push_str(&format!(
            "  event {:>3}: {:>8.2}-{:>8.2} s, {:>4} samples, {:<12} ({}) -> {}\n",
            i + 1,
            e.start_time_s,
            e.end_time_s,
            e.samples,
            e.style.map_or("-", |x| x.name()),
            probs_text(&e.probabilities.to_array()),
            e.decision.map_or("-", |x| x.name()),
        ));
    }
    match r.style {
        Some(style) => s.push_str(&format!(
            "style: {} ({}), {} event(s) used\n",
            style.name(),
            probs_text(&r.probabilities.to_array()),
            r.events_used
        )),
        None => s.push_str(&format!(
            "{}\n",
            r.message
                .as_deref()
                .unwrap_or("no steering event; no style recognized")
        )),
    }
    s
}

/// A population's scores, as `steerfeel recognize --population` prints it.
pub fn population_text(p: &PopulationScore) -> String {
    let name = |s: Option<Style>| s.map_or("-", |x| x.name());
    let mut s = format!(
        "{:<8} {:<18} {:<13} {:<13} {:<13} {:>6}  probabilities\n",
        "driver", "log", "truth", "recognized", "fcm", "events"
    );
    for r in &p.rows {
        s.push_str(&format!(
            "{:<8} {:<18} {:<13} {:<13} {:<13} {:>6}  {}\n",
            r.driver,
            r.log,
            name(r.truth_style),
            name(r.recognized_style),
            name(r.fcm_style),
            r.events_used,
            probs_text(&r.probabilities.to_array())
        ));
    }
    s.push_str(&format!(
        "{} drivers, mode {}: accuracy vs latent truth {:.1} %, vs FCM labels {:.1} %, {} without an event\n",
        p.drivers,
        p.mode,
        100.0 * p.accuracy_vs_truth,
        100.0 * p.accuracy_vs_fcm,
        p.drivers_without_event
    ));
    if let Some(ideal) = p.accuracy_ideal_vs_truth {
        s.push_str(&format!(
            "ceiling: the ideal classifier (latent parameters, generating distributions) {:.1} %\n",
            100.0 * ideal
        ));
    }
    let after: Vec<String> = p
        .accuracy_after_events
        .iter()
        .map(|a| {
            format!(
                "{}: {:.1} % ({:.1} % vs FCM)",
                a.events.map_or("all".to_string(), |n| n.to_string()),
                100.0 * a.vs_truth,
                100.0 * a.vs_fcm
            )
        })
        .collect();
    s.push_str(&format!(
        "accuracy vs truth after events {}\n",
        after.join(", ")
    ));
    s.push_str(&confusion_lines(
        "confusion vs truth",
        &p.confusion_vs_truth,
        "latent truth",
        "recognized",
    ));
    s.push_str(&confusion_lines(
        "confusion vs FCM",
        &p.confusion_vs_fcm,
        "FCM label",
        "recognized",
    ));
    s
}

fn pct(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

fn confusion_lines(title: &str, m: &[[usize; 3]; 3], rows: &str, cols: &str) -> String {
    let mut s = format!("{title} (rows {rows}, columns {cols}):\n");
    s.push_str(&format!(
        "  {:>14} {:>12} {:>12} {:>12}\n",
        "", "aggressive", "normal", "conservative"
    ));
    for style in Style::ALL {
        let r = m[style.index()];
        s.push_str(&format!(
            "  {:>14} {:>12} {:>12} {:>12}\n",
            style.name(),
            r[0],
            r[1],
            r[2]
        ));
    }
    s
}

/// A training report, as `steerfeel train` prints it.
pub fn train_text(r: &TrainReport) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "events: {} from {} drivers, {} kept after screening ({} removed)\n",
        r.events_total, r.drivers, r.events_kept, r.events_removed
    ));
    s.push_str(&format!("features: {}\n", r.options.features.name()));
    if let Some(effects) = &r.style_effect_sizes {
        s.push_str("effect size of the latent style (one-way ANOVA eta^2), as measured -> curve-normalized (the same with `paper`):\n");
        for e in effects {
            s.push_str(&format!(
                "  {:<26} {:.3} -> {:.3}{}\n",
                e.feature,
                e.eta_squared_raw,
                e.eta_squared,
                if e.used { "" } else { "  (not used)" }
            ));
        }
    }
    s.push_str(&format!(
        "projection: {}, retained variance of the 3 components: {}{}\n",
        match r.projection {
            ProjectionSource::Pca => "pca",
            ProjectionSource::Paper => "paper",
        },
        pct(r.retained_variance_ratio),
        if r.retained_at_least_95_percent {
            ""
        } else {
            " (below the paper's 95 %)"
        }
    ));
    let c = &r.cluster_sizes;
    s.push_str(&format!(
        "FCM clusters (c = 3, m = {}, {} iterations{}{}): aggressive {}, normal {}, conservative {} events\n",
        r.options.fuzzifier_m,
        r.fcm_iterations,
        if r.fcm_converged {
            ""
        } else {
            ", not converged"
        },
        match r.driver_cluster_sizes {
            Some(d) => format!(
                ", of the drivers' mean points: {} / {} / {} drivers",
                d.aggressive, d.normal, d.conservative
            ),
            None => ", of the events".to_string(),
        },
        c.aggressive,
        c.normal,
        c.conservative
    ));
    if let Some(a) = r.fcm_agreement_with_truth {
        s.push_str(&format!("FCM labels vs latent truth: {} of events", pct(a)));
        if let Some(d) = r.fcm_driver_agreement_with_truth {
            s.push_str(&format!(", {} of drivers (plurality label)", pct(d)));
        }
        s.push('\n');
    }
    if let Some(m) = &r.truth_vs_fcm_confusion {
        s.push_str(&confusion_lines(
            "truth vs FCM",
            m,
            "latent truth",
            "FCM label",
        ));
    }
    let h = &r.held_out_per_style;
    s.push_str(&format!(
        "network 3-10-3: {} training events, final loss {:.4}, training accuracy {}\n",
        r.training_samples,
        r.final_loss,
        pct(r.training_accuracy)
    ));
    s.push_str(&format!(
        "held-out accuracy vs FCM labels: {} on {} + {} + {} events\n",
        pct(r.held_out_accuracy),
        h.aggressive,
        h.normal,
        h.conservative
    ));
    s.push_str(&confusion_lines(
        "held-out confusion",
        &r.held_out_confusion,
        "FCM label",
        "network",
    ));
    s.push_str("hidden-size formula N = N_d / (alpha (N_in + N_out)):");
    for row in &r.hidden_size_formula {
        s.push_str(&format!(" a={}:{:.1}", row.alpha, row.hidden_neurons));
    }
    s.push('\n');
    s
}

//! The recognition section: PCA scatter, membership histograms, confusion matrices (paper
//! Figs. 2-3) and the online table.

use steerfeel_core::Style;
use steerfeel_report::{
    Axis, Cell, ConfusionChart, Figure, HistogramChart, NamedValues, Report, Rgb, ScatterChart,
    Series, Table, XyChart,
};

use super::common::{matrix, style_color, STYLE_LABELS};
use crate::recognition::{Offline, Online};
use crate::Summary;

/// The recognition section.
pub fn recognition_section(r: &mut Report, s: &Summary, offline: &Offline, online: &Online) {
    let o = &s.offline;
    let seg = steerfeel_core::recognizer::SegmentationConfig::default();
    let sec = r.section("Driving-style recognition (paper §2, Figs. 2-3)");
    let clustered = match o.driver_cluster_sizes {
        Some(d) => format!(
            "FCM clustered the drivers' mean points (a driver's events share a style; the paper \
             clusters the events) and converged in {} iterations to {} aggressive, {} normal and \
             {} conservative drivers; by their memberships to those clusters",
            o.fcm_iterations, d.aggressive, d.normal, d.conservative
        ),
        None => format!(
            "FCM clustered the events and converged in {} iterations; by their memberships",
            o.fcm_iterations
        ),
    };
    sec.paragraph(format!(
        "{} steering events (|steering-wheel angle| above {:.0} deg for at least {:.1} s) from {} \
         drivers; screening kept {}. The three principal components keep {:.1} % of the scaled \
         variance. {clustered}, the events fall into {} aggressive, {} normal and {} \
         conservative, named by their centroid's intensity; {:.1} % of the kept events \
         carry their driver's latent style.",
        o.events_total,
        seg.on_threshold_rad.to_degrees(),
        seg.min_duration_s,
        s.population.drivers,
        o.events_kept,
        100.0 * o.retained_variance_ratio,
        o.cluster_sizes.aggressive,
        o.cluster_sizes.normal,
        o.cluster_sizes.conservative,
        100.0 * o.fcm_agreement_with_truth.unwrap_or(f64::NAN)
    ));
    let points: Vec<[f64; 3]> = offline.events.iter().map(|e| e.projected).collect();
    let class_of: Vec<usize> = offline.events.iter().map(|e| e.label.index()).collect();
    let colors: Vec<Rgb> = Style::ALL.iter().map(|&s| style_color(s)).collect();
    for (id, dims, text) in [
        ("pca-scatter-12", [0, 1], "first and second"),
        ("pca-scatter-13", [0, 2], "first and third"),
    ] {
        if let Ok(chart) = ScatterChart::project_3d(
            format!("Training events on PC{} and PC{}", dims[0] + 1, dims[1] + 1),
            &points,
            &class_of,
            &STYLE_LABELS,
            dims,
            Axis::unitless(format!("PC{}", dims[0] + 1)),
            Axis::unitless(format!("PC{}", dims[1] + 1)),
        ) {
            sec.figure(Figure::new(
                id,
                format!(
                    "Every kept training event, scaled and projected on the {text} principal \
                     components, coloured by its FCM cluster (the style named after the \
                     cluster's intensity)."
                ),
                chart.with_colors(&colors),
            ));
        }
    }
    // The drivers' mean points, which FCM clustered: by cluster, and by latent style.
    let driver_points: Vec<[f64; 3]> = offline.drivers.iter().map(|d| d.projected).collect();
    let by_cluster: Vec<usize> = offline.drivers.iter().map(|d| d.label.index()).collect();
    let by_truth: Option<Vec<usize>> = offline
        .drivers
        .iter()
        .map(|d| d.truth.map(Style::index))
        .collect();
    for (id, title, classes, what) in [
        (
            "pca-drivers-fcm",
            "Training drivers' mean points by FCM cluster",
            Some(by_cluster),
            "coloured by the FCM cluster of the point",
        ),
        (
            "pca-drivers-truth",
            "Training drivers' mean points by latent style",
            by_truth,
            "coloured by the driver's latent style (never used in training), to compare with the \
             clusters",
        ),
    ] {
        // Only when FCM clustered these points (the default).
        let Some(classes) = classes.filter(|_| o.driver_cluster_sizes.is_some()) else {
            continue;
        };
        if let Ok(chart) = ScatterChart::project_3d(
            title,
            &driver_points,
            &classes,
            &STYLE_LABELS,
            [0, 1],
            Axis::unitless("PC1"),
            Axis::unitless("PC2"),
        ) {
            sec.figure(Figure::new(
                id,
                format!(
                    "Each training driver's mean projected point over its kept events, the \
                     samples FCM clustered, {what}."
                ),
                chart.with_colors(&colors),
            ));
        }
    }
    for style in Style::ALL {
        let mut chart = HistogramChart::new(
            format!("Membership in the {} cluster", style.name()),
            Axis::unitless(format!("Membership degree in {}", style.name())),
            (0.0, 1.0),
            20,
        );
        for label in Style::ALL {
            let values: Vec<f64> = offline
                .events
                .iter()
                .filter(|e| e.label == label)
                .map(|e| e.memberships[style.index()])
                .collect();
            chart.groups.push(
                NamedValues::new(format!("FCM label {}", label.name()), &values)
                    .with_color(style_color(label)),
            );
        }
        sec.figure(Figure::new(
            format!("membership-{}", style.name()),
            format!(
                "How strongly the training events belong to the {} cluster, grouped by the \
                 cluster they were assigned to: a well separated cluster has its own events near 1 \
                 and the others near 0.",
                style.name()
            ),
            chart,
        ));
    }
    sec.figure(Figure::new(
        "confusion-offline",
        format!(
            "Offline check (paper Fig. 2): the held-out events' FCM labels (rows) against the \
             network's output (columns); accuracy {:.1} %.",
            100.0 * o.held_out_accuracy
        ),
        ConfusionChart::new(
            "Offline: held-out events",
            &STYLE_LABELS,
            matrix(&o.held_out_confusion),
        )
        .with_axis_titles("FCM label", "Network"),
    ));
    sec.figure(Figure::new(
        "confusion-online",
        format!(
            "Online check (paper Fig. 3): each new driver's FCM label of the event the one-shot \
             recognizer used (rows) against the recognized style (columns); accuracy {:.1} %.",
            100.0 * online.score.accuracy_vs_fcm
        ),
        ConfusionChart::new(
            "Online: new drivers vs FCM",
            &STYLE_LABELS,
            matrix(&online.confusion_vs_fcm),
        )
        .with_axis_titles("FCM label", "Recognized"),
    ));
    sec.figure(Figure::new(
        "confusion-online-truth",
        format!(
            "Online against ground truth, which the paper could not know: each new driver's latent \
             style (rows) against the recognized style (columns); accuracy {:.1} %.",
            100.0 * online.score.accuracy_vs_truth
        ),
        ConfusionChart::new(
            "Online: new drivers vs truth",
            &STYLE_LABELS,
            matrix(&online.score.confusion_vs_truth),
        )
        .with_axis_titles("Latent style", "Recognized"),
    ));
    let mut t = Table::new([
        "driver",
        "latent style",
        "FCM label",
        "recognized",
        "P(aggressive)",
        "P(normal)",
        "P(conservative)",
    ])
    .with_caption(
        "Online recognition of each new driver (one-shot: the first steering event decides).",
    );
    let name = |s: Option<Style>| Cell::text(s.map_or("none", Style::name));
    for row in &online.score.rows {
        t.push_row(vec![
            Cell::text(&row.driver),
            name(row.truth_style),
            name(row.fcm_style),
            name(row.recognized_style),
            Cell::number(row.probabilities.aggressive, 3),
            Cell::number(row.probabilities.normal, 3),
            Cell::number(row.probabilities.conservative, 3),
        ]);
    }
    sec.table(t);
    against_truth(sec, s, online);
}

/// Recognition against the drivers' latent style: the features, their effect sizes, continuous
/// mode's accuracy against the events seen, and the ceiling.
fn against_truth(sec: &mut steerfeel_report::Section, s: &Summary, online: &Online) {
    let on = &s.online;
    let ceiling = on
        .accuracy_ideal_vs_truth
        .map_or("-".to_string(), |a| format!("{:.1} %", 100.0 * a));
    sec.paragraph(format!(
        "Against the drivers' latent style (issue 11). Features: {} (`driver`: the steering \
         rate, the peak torque and the speed choice around each curve, approach speed, braking \
         and exit acceleration, each measured against the training population on a curve of the \
         event's own radius, mean |a_y| / mean |r|^2; `curve`: all ten Table 1 features so \
         measured; `paper`: Table 1 as measured). One-shot: {:.1} % of the new drivers; continuous \
         mode, which accumulates the evidence of every event: {:.1} % ({:.1} % against the FCM \
         labels). The ceiling, the ideal classifier that knows every latent parameter and the \
         distributions they were drawn from: {ceiling}. The table after the chart gives the \
         spread over {} training populations.",
        s.offline.features,
        100.0 * on.accuracy_vs_truth,
        100.0 * on.continuous_accuracy_vs_truth,
        100.0 * on.continuous_accuracy_vs_fcm,
        s.recognition_over_seeds.seeds.len(),
    ));
    let all_events = online
        .continuous
        .rows
        .iter()
        .map(|r| r.events_used)
        .max()
        .unwrap_or(0) as f64;
    let after = &on.continuous_accuracy_after_events;
    let x: Vec<f64> = after
        .iter()
        .map(|a| a.events.map_or(all_events, f64::from))
        .collect();
    let truth: Vec<f64> = after.iter().map(|a| a.vs_truth).collect();
    let fcm: Vec<f64> = after.iter().map(|a| a.vs_fcm).collect();
    let flat = |v: f64| vec![v; x.len()];
    let mut chart = XyChart::new(
        "Continuous recognition against the events seen",
        Axis::unitless("Events classified"),
        Axis::unitless("Accuracy").with_range(0.0, 1.05),
    )
    .with_series(Series::line_points(
        "Continuous vs latent style",
        &x,
        &truth,
    ))
    .with_series(Series::line_points("Continuous vs FCM labels", &x, &fcm))
    .with_series(Series::line(
        "One-shot vs latent style",
        &x,
        &flat(on.accuracy_vs_truth),
    ));
    if let Some(ideal) = on.accuracy_ideal_vs_truth {
        chart = chart.with_series(Series::line("Ideal classifier (ceiling)", &x, &flat(ideal)));
    }
    sec.figure(Figure::new(
        "accuracy-vs-events",
        "Accuracy of the continuous decision after 1, 3, 5 and all of a driver's events (a \
         driver with fewer counts with its last decision), against the one-shot decision and the \
         ideal classifier's ceiling.",
        chart,
    ));
    let spread = &s.recognition_over_seeds;
    let pct = |v: f64| Cell::number(100.0 * v, 0);
    let mut t = Table::new([
        "training seed",
        "new-driver seed",
        "driver: one-shot vs truth, %",
        "driver: one-shot vs FCM, %",
        "driver: continuous vs truth, %",
        "paper: one-shot vs truth, %",
        "paper: continuous vs truth, %",
        "ideal classifier, %",
    ])
    .with_caption(
        "Recognition trained on each population and scored on its new drivers, with the \
         driver features and FCM over the drivers (the defaults) and the paper's pipeline (Table \
         1 features, FCM over the events), against the \
         drivers' latent style and against the FCM labels (issue 11's bars: one-shot mean 80 %, \
         none below 65 %; continuous 95 %; against FCM 90 %). The last row is the mean.",
    );
    for r in &spread.seeds {
        t.push_row(vec![
            Cell::text(r.training_seed.to_string()),
            Cell::text(r.new_driver_seed.to_string()),
            pct(r.driver_once_vs_truth),
            pct(r.driver_once_vs_fcm),
            pct(r.driver_continuous_vs_truth),
            pct(r.paper_once_vs_truth),
            pct(r.paper_continuous_vs_truth),
            r.ideal_vs_truth.map_or(Cell::text("-"), pct),
        ]);
    }
    t.push_row(vec![
        Cell::text("mean"),
        Cell::text(""),
        pct(spread.mean_driver_once_vs_truth),
        pct(spread.mean_driver_once_vs_fcm),
        pct(spread.mean_driver_continuous_vs_truth),
        pct(spread.mean_paper_once_vs_truth),
        pct(spread.mean_paper_continuous_vs_truth),
        Cell::text(""),
    ]);
    sec.table(t);
    if let Some(effects) = &s.offline.style_effect_sizes {
        let mut t = Table::new([
            "feature",
            "used",
            "eta^2, as measured",
            "eta^2, curve-normalized",
        ])
        .with_caption(
            "Effect size of the latent style on each feature over the kept training events \
             (one-way ANOVA eta^2): before and after the curve normalization. The features \
             not used are held at zero by the pipeline.",
        );
        for e in effects {
            t.push_row(vec![
                Cell::text(&e.feature),
                Cell::text(if e.used { "yes" } else { "no" }),
                Cell::number(e.eta_squared_raw, 3),
                Cell::number(e.eta_squared, 3),
            ]);
        }
        sec.table(t);
    }
}

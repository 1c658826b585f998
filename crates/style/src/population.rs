//! A population directory: one log per driver plus `truth.csv` (columns `driver`, `style`, `log`
//! at least; others are latent parameters and ignored here). Training from it and scoring the
//! recognizer against it.

use std::path::{Path, PathBuf};

use serde::Serialize;
use steerfeel_core::recognizer::{RecognizerInput, RecognizerMode, N_STYLES};
use steerfeel_core::Style;

use crate::column_map::ColumnMap;
use crate::error::StyleError;
use crate::log::read_log;
use crate::model::Model;
use crate::recognize::{recognize_samples, StyleProbabilities};
use crate::segment::segment_events;
use crate::serialize_style;
use crate::train::{train, TrainOptions, TrainReport, TrainingSample};

/// One driver of `truth.csv`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TruthRow {
    /// Driver id.
    pub driver: String,
    /// Latent style.
    #[serde(serialize_with = "serialize_style")]
    pub style: Option<Style>,
    /// The log's path.
    pub log: PathBuf,
    /// The ideal classifier's call from the driver's latent parameters (column `ideal_style`,
    /// optional): the recognition ceiling.
    #[serde(serialize_with = "serialize_style")]
    pub ideal_style: Option<Style>,
}

/// Reads `<dir>/truth.csv`; errors name line and column.
pub fn read_truth(dir: &Path) -> Result<Vec<TruthRow>, StyleError> {
    let path = dir.join("truth.csv");
    let file = std::fs::File::open(&path).map_err(|e| StyleError::io(&path, e))?;
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(file);
    let err = |line: u64, message: String| StyleError::Truth {
        path: path.clone(),
        line,
        message,
    };
    let header = rdr.headers().map_err(|e| err(1, e.to_string()))?.clone();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| err(1, format!("missing column `{name}`")))
    };
    let (ci, cs, cl) = (col("driver")?, col("style")?, col("log")?);
    let c_ideal = header.iter().position(|h| h == "ideal_style");
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| err(e.position().map_or(0, |p| p.line()), e.to_string()))?;
        let line = rec.position().map_or(0, |p| p.line());
        let get = |i: usize| rec.get(i).unwrap_or("").to_string();
        let style_name = get(cs);
        let style = Style::from_name(&style_name).ok_or_else(|| {
            err(
                line,
                format!("column `style`: `{style_name}` is not aggressive, normal or conservative"),
            )
        })?;
        let log = get(cl);
        if log.is_empty() {
            return Err(err(line, "column `log` is empty".into()));
        }
        let ideal_style = match c_ideal {
            None => None,
            Some(c) => {
                let name = get(c);
                Some(Style::from_name(&name).ok_or_else(|| {
                    err(
                        line,
                        format!("column `ideal_style`: `{name}` is not aggressive, normal or conservative"),
                    )
                })?)
            }
        };
        let driver = get(ci);
        if driver.is_empty() {
            return Err(err(line, "column `driver` is empty".into()));
        }
        if rows.iter().any(|r: &TruthRow| r.driver == driver) {
            return Err(err(
                line,
                format!("column `driver`: `{driver}` is listed twice (one row per driver)"),
            ));
        }
        rows.push(TruthRow {
            driver,
            style: Some(style),
            log: dir.join(log),
            ideal_style,
        });
    }
    if rows.is_empty() {
        return Err(err(1, "no drivers".into()));
    }
    Ok(rows)
}

/// Every `*.csv` file of `dir` except `truth.csv`, sorted by name, as drivers without a latent
/// style (for a directory of logs that has no `truth.csv`).
fn logs_without_truth(dir: &Path) -> Result<Vec<TruthRow>, StyleError> {
    let entries = std::fs::read_dir(dir).map_err(|e| StyleError::io(dir, e))?;
    let mut paths = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| StyleError::io(dir, e))?.path();
        let name = path.file_name().map(|f| f.to_string_lossy().into_owned());
        if path.extension().is_some_and(|x| x == "csv") && name.as_deref() != Some("truth.csv") {
            paths.push(path);
        }
    }
    paths.sort();
    if paths.is_empty() {
        return Err(StyleError::NotEnoughSamples {
            stage: format!(
                "training from {} (no truth.csv and no *.csv logs)",
                dir.display()
            ),
            needed: 1,
            found: 0,
        });
    }
    Ok(paths
        .into_iter()
        .map(|log| TruthRow {
            driver: log
                .file_stem()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default(),
            style: None,
            log,
            ideal_style: None,
        })
        .collect())
}

/// Reads every driver's log (our column names, SI), segments events with the options'
/// thresholds, and trains. With `truth.csv` the logs are the ones it lists and events carry
/// their driver's latent style for the agreement report; without it every `*.csv` of `dir` is a
/// driver of unknown style and the report has no agreement figures.
pub fn train_from_dir(
    dir: &Path,
    options: &TrainOptions,
) -> Result<(Model, TrainReport), StyleError> {
    let truth = if dir.join("truth.csv").exists() {
        read_truth(dir)?
    } else {
        logs_without_truth(dir)?
    };
    let mut samples = Vec::new();
    for row in &truth {
        // What the ECU measured, when the log has it (a steerfeel population).
        let log = read_log(&row.log, &ColumnMap::for_log(&row.log)?)?;
        for e in segment_events(&log.samples, &options.segmentation) {
            samples.push(TrainingSample {
                features: e.features,
                driver: Some(row.driver.clone()),
                truth: row.style,
            });
        }
    }
    let (model, mut report) = train(&samples, options)?;
    report.drivers = truth.len();
    Ok((model, report))
}

/// One driver's recognition result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PopulationRow {
    /// Driver id.
    pub driver: String,
    /// Log file name.
    pub log: String,
    /// Latent style from `truth.csv`.
    #[serde(serialize_with = "serialize_style")]
    pub truth_style: Option<Style>,
    /// What the recognizer said (`null`: no event).
    #[serde(serialize_with = "serialize_style")]
    pub recognized_style: Option<Style>,
    /// FCM label of the events the recognizer used (training clusters; plurality in continuous mode).
    #[serde(serialize_with = "serialize_style")]
    pub fcm_style: Option<Style>,
    /// Probabilities behind the decision.
    pub probabilities: StyleProbabilities,
    /// Events used.
    pub events_used: u32,
}

/// Accuracy of the decision standing after a number of classified events.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AccuracyAfterEvents {
    /// Events classified; `null` for all of a driver's events. A driver with fewer events counts
    /// with the decision after its last one.
    pub events: Option<u32>,
    /// Fraction of drivers whose decision then equals their latent style.
    pub vs_truth: f64,
    /// Fraction of drivers whose decision then equals the plurality FCM label of those events.
    pub vs_fcm: f64,
}

/// The recognizer scored on a population.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PopulationScore {
    /// `once` or `continuous`.
    pub mode: &'static str,
    /// Drivers scored.
    pub drivers: usize,
    /// Drivers for whom no event passed the threshold (counted as wrong).
    pub drivers_without_event: usize,
    /// Fraction of drivers whose recognized style equals their latent style.
    pub accuracy_vs_truth: f64,
    /// Fraction of drivers whose recognized style equals the FCM label of their used events.
    pub accuracy_vs_fcm: f64,
    /// The ceiling: fraction of drivers whose ideal-classifier call (`ideal_style` of
    /// `truth.csv`, from the latent parameters and the distributions they were drawn from)
    /// equals their latent style; `null` without that column.
    pub accuracy_ideal_vs_truth: Option<f64>,
    /// Latent truth (rows) against recognized (columns), style order; no-event drivers omitted.
    pub confusion_vs_truth: [[usize; N_STYLES]; N_STYLES],
    /// FCM label of the used events (rows) against recognized (columns), style order.
    pub confusion_vs_fcm: [[usize; N_STYLES]; N_STYLES],
    /// Accuracy after 1, 3, 5 and all events (in `once` mode every row is the first event's).
    pub accuracy_after_events: Vec<AccuracyAfterEvents>,
    /// One row per driver.
    pub rows: Vec<PopulationRow>,
}

/// One driver's log already in memory, for [`score_drivers`].
#[derive(Debug, Clone, Copy)]
pub struct DriverLog<'a> {
    /// Driver id.
    pub driver: &'a str,
    /// Log name (reported only).
    pub log: &'a str,
    /// Latent style, if known.
    pub truth: Option<Style>,
    /// The ideal classifier's call, if known.
    pub ideal: Option<Style>,
    /// The samples, in SI.
    pub samples: &'a [RecognizerInput],
}

/// Recognizes every driver of `dir` and compares with `truth.csv` and with the FCM labels.
pub fn score_population(
    model: &Model,
    dir: &Path,
    mode: RecognizerMode,
) -> Result<PopulationScore, StyleError> {
    let truth = read_truth(dir)?;
    let mut logs = Vec::with_capacity(truth.len());
    for t in &truth {
        logs.push(read_log(&t.log, &ColumnMap::for_log(&t.log)?)?);
    }
    let names: Vec<String> = truth
        .iter()
        .map(|t| {
            t.log
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default()
        })
        .collect();
    let drivers: Vec<DriverLog> = truth
        .iter()
        .zip(&logs)
        .zip(&names)
        .map(|((t, l), name)| DriverLog {
            driver: &t.driver,
            log: name,
            truth: t.style,
            ideal: t.ideal_style,
            samples: &l.samples,
        })
        .collect();
    Ok(score_drivers(model, &drivers, mode))
}

/// The plurality of `labels` (first style on ties), `None` when empty.
fn plurality(labels: &[Style]) -> Option<Style> {
    if labels.is_empty() {
        return None;
    }
    let mut votes = [0usize; N_STYLES];
    for l in labels {
        votes[l.index()] += 1;
    }
    let best = (0..N_STYLES).fold(0, |b, k| if votes[k] > votes[b] { k } else { b });
    Style::from_index(best)
}

/// Event counts of [`PopulationScore::accuracy_after_events`]; `None` is all.
const EVENT_COUNTS: [Option<u32>; 4] = [Some(1), Some(3), Some(5), None];

/// Recognizes every driver's in-memory log and compares with its latent style and with the FCM
/// labels of the events the recognizer used (what [`score_population`] does for a directory).
pub fn score_drivers(
    model: &Model,
    drivers: &[DriverLog],
    mode: RecognizerMode,
) -> PopulationScore {
    let mut rows = Vec::with_capacity(drivers.len());
    let mut confusion = [[0usize; N_STYLES]; N_STYLES];
    let mut confusion_fcm = [[0usize; N_STYLES]; N_STYLES];
    let (mut ok_truth, mut ok_fcm, mut none) = (0usize, 0usize, 0usize);
    let (mut ideal_right, mut ideal_known) = (0usize, 0usize);
    let mut after = [(0usize, 0usize); EVENT_COUNTS.len()];
    for t in drivers {
        let rep = recognize_samples(model, t.samples, mode);
        // FCM labels of the events: re-segment offline and label each.
        let events = segment_events(t.samples, &model.thresholds.segmentation());
        let labels: Vec<Style> = events
            .iter()
            .map(|e| model.fcm_label(&e.features).0)
            .collect();
        let used = (rep.events_used as usize).min(labels.len());
        let fcm_style = plurality(&labels[..used]);
        match rep.style {
            None => none += 1,
            Some(s) => {
                ok_truth += usize::from(t.truth == Some(s));
                ok_fcm += usize::from(fcm_style == Some(s));
                if let Some(ts) = t.truth {
                    confusion[ts.index()][s.index()] += 1;
                }
                if let Some(f) = fcm_style {
                    confusion_fcm[f.index()][s.index()] += 1;
                }
            }
        }
        if let (Some(ideal), Some(truth)) = (t.ideal, t.truth) {
            ideal_known += 1;
            ideal_right += usize::from(ideal == truth);
        }
        // The decision after n classified events, and the plurality FCM label of the events it
        // rested on (`once`: the first event only).
        for (k, n) in EVENT_COUNTS.iter().enumerate() {
            let seen = n.map_or(rep.events.len(), |n| (n as usize).min(rep.events.len()));
            let Some(event) = seen.checked_sub(1).map(|i| &rep.events[i]) else {
                continue;
            };
            let rested_on = match mode {
                RecognizerMode::Once => 1,
                RecognizerMode::Continuous => seen,
            }
            .min(labels.len());
            after[k].0 += usize::from(event.decision.is_some() && event.decision == t.truth);
            after[k].1 += usize::from(
                event.decision.is_some() && event.decision == plurality(&labels[..rested_on]),
            );
        }
        rows.push(PopulationRow {
            driver: t.driver.to_string(),
            log: t.log.to_string(),
            truth_style: t.truth,
            recognized_style: rep.style,
            fcm_style,
            probabilities: rep.probabilities,
            events_used: rep.events_used,
        });
    }
    let n = drivers.len().max(1) as f64;
    PopulationScore {
        mode: match mode {
            RecognizerMode::Once => "once",
            RecognizerMode::Continuous => "continuous",
        },
        drivers: drivers.len(),
        drivers_without_event: none,
        accuracy_vs_truth: ok_truth as f64 / n,
        accuracy_vs_fcm: ok_fcm as f64 / n,
        accuracy_ideal_vs_truth: (ideal_known > 0).then(|| ideal_right as f64 / ideal_known as f64),
        confusion_vs_truth: confusion,
        confusion_vs_fcm: confusion_fcm,
        accuracy_after_events: EVENT_COUNTS
            .iter()
            .zip(after)
            .map(|(&events, (truth, fcm))| AccuracyAfterEvents {
                events,
                vs_truth: truth as f64 / n,
                vs_fcm: fcm as f64 / n,
            })
            .collect(),
        rows,
    }
}

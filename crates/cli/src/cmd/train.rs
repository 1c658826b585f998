//! `steerfeel train`: the offline recognition pipeline over a population directory.

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use steerfeel_io::write_atomic;
use steerfeel_style::text::train_text;
use steerfeel_style::{train_from_dir, ClusterUnit, FeatureSet, ProjectionSource, TrainOptions};

/// Shown at the end of `--help`.
const EXAMPLES: &str = "Examples:
  steerfeel population --drivers 40 --seed 1 --out pop
  steerfeel train --logs pop --out model.json
  steerfeel train --logs pop --out model.json --seed 7 --projection paper --report train.json
  steerfeel train --logs pop --out paper-model.json --features paper
  steerfeel train --logs pop --out m.json --features paper --cluster drivers";

/// Arguments of `train`.
///
/// Reads every log listed in DIR/truth.csv (our column names, SI), segments steering events,
/// normalizes each feature against the population on a curve of the event's radius (unless
/// --features paper), screens outliers, min-max scales, projects to 3D, clusters the drivers'
/// mean points (or, with --cluster events, the events) with Fuzzy C-Means (c = 3, m = 2), and
/// trains the 3-10-3 network on the events' membership degrees, holding out 20 events per cluster.
/// The latent styles of truth.csv are only reported (FCM-vs-truth agreement), never trained on.
#[derive(Args)]
#[command(verbatim_doc_comment, after_help = EXAMPLES)]
pub struct TrainArgs {
    /// Population directory with truth.csv (columns driver, style, log) and the logs it lists;
    /// without truth.csv, every *.csv file in it is a driver of unknown style.
    #[arg(long)]
    logs: PathBuf,
    /// Model artifact to write (JSON, written atomically).
    #[arg(long)]
    out: PathBuf,
    /// Seed of FCM's initial memberships, the held-out draw and the network.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Event features: the driver set (steering rate, peak torque and speed choice, normalized
    /// against the population on a curve of the event's radius; the default), all ten Table 1
    /// features normalized the same way (curve), or Table 1 as measured (paper).
    #[arg(long, value_enum, default_value_t = FeaturesArg::Driver)]
    features: FeaturesArg,
    /// Projection to 3D: PCA fitted to the data, or the paper's printed matrix.
    #[arg(long, value_enum, default_value_t = ProjectionArg::Pca)]
    projection: ProjectionArg,
    /// What Fuzzy C-Means clusters: each driver's mean point over their events (a driver's
    /// events share a style), or every event (the paper). Default: drivers, or events with
    /// --features paper, so that `--features paper` alone is the paper's pipeline.
    #[arg(long, value_enum)]
    cluster: Option<ClusterArg>,
    /// Event opening threshold on |steering-wheel angle| in degrees (closing is 1 deg lower).
    #[arg(long)]
    event_threshold_deg: Option<f64>,
    /// Shortest event kept, in seconds (shorter ones are discarded as blips).
    #[arg(long)]
    min_event_s: Option<f64>,
    /// Outlier screening: Tukey fence multiplier k (an event outside [Q1 - k IQR, Q3 + k IQR] in
    /// any feature is removed).
    #[arg(long)]
    outlier_k: Option<f64>,
    /// Also write the full training report as JSON here.
    #[arg(long)]
    report: Option<PathBuf>,
}

/// Feature choice on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum FeaturesArg {
    /// The default: curve-normalized steering rate, peak torque and the speed choice around
    /// each curve (approach speed, braking, exit acceleration).
    Driver,
    /// All ten Table 1 features normalized against the curve's radius.
    Curve,
    /// The paper's Table 1 features as measured.
    Paper,
}

/// Projection choice on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum ProjectionArg {
    /// PCA fitted to the training events.
    Pca,
    /// The paper's printed 10 x 3 matrix.
    Paper,
}

/// Clustering choice on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum ClusterArg {
    /// The drivers' mean points.
    Drivers,
    /// Every event, as in the paper.
    Events,
}

/// Runs `train`.
pub fn run(args: &TrainArgs) -> Result<()> {
    let mut segmentation = TrainOptions::default().segmentation;
    if let Some(deg) = args.event_threshold_deg {
        if !(deg.is_finite() && deg > 1.0) {
            bail!("--event-threshold-deg must be a number above 1, got {deg}");
        }
        segmentation.on_threshold_rad = deg.to_radians();
        segmentation.off_threshold_rad = (deg - 1.0).to_radians();
    }
    if let Some(s) = args.min_event_s {
        if !(s.is_finite() && s >= 0.0) {
            bail!("--min-event-s must be a number >= 0, got {s}");
        }
        segmentation.min_duration_s = s;
    }
    let options = TrainOptions {
        segmentation,
        seed: args.seed,
        outlier_iqr_k: args
            .outlier_k
            .unwrap_or(TrainOptions::default().outlier_iqr_k),
        features: match args.features {
            FeaturesArg::Driver => FeatureSet::Driver,
            FeaturesArg::Curve => FeatureSet::Curve,
            FeaturesArg::Paper => FeatureSet::Paper,
        },
        projection: match args.projection {
            ProjectionArg::Pca => ProjectionSource::Pca,
            ProjectionArg::Paper => ProjectionSource::Paper,
        },
        cluster: match (args.cluster, args.features) {
            (Some(ClusterArg::Drivers), _) => ClusterUnit::Drivers,
            (Some(ClusterArg::Events), _) | (None, FeaturesArg::Paper) => ClusterUnit::Events,
            (None, _) => ClusterUnit::Drivers,
        },
        ..TrainOptions::default()
    };
    let start = std::time::Instant::now();
    let (model, report) = train_from_dir(&args.logs, &options)?;
    let elapsed_s = start.elapsed().as_secs_f64();
    // Report first (if asked), then the model: a model on disk always has its report beside it.
    if let Some(path) = &args.report {
        let json = serde_json::to_string_pretty(&report).context("serializing the report")?;
        write_atomic(path, json.as_bytes())?;
    }
    model.save(&args.out)?;
    super::recognize::emit(&format!(
        "{}trained in {elapsed_s:.1} s -> {}\n",
        train_text(&report),
        args.out.display()
    ))
}

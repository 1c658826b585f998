//! The offline pipeline: curve normalization (unless the paper's features are asked for),
//! screening, min-max scaling, projection to 3D, FCM, naming clusters by their centroid's
//! intensity, the 3-10-3 network on membership degrees, held-out evaluation.

use serde::Serialize;
use steerfeel_core::recognizer::{
    ContinuousConfig, FeatureVector, SegmentationConfig, FEATURE_NAMES, N_COMPONENTS, N_FEATURES,
    N_STYLES,
};
use steerfeel_core::Style;

use crate::bpnn::{self, BpnnOptions, HiddenSizeRow};
use crate::error::StyleError;
use crate::fcm::{fcm, memberships_of, random_memberships, FcmResult};
use crate::model::{
    FcmParams, FeatureSet, Model, NetworkParams, ProjectionParams, ProjectionSource, Thresholds,
    MODEL_FORMAT_VERSION,
};
use crate::normalize::{eta_squared, fit_normalization};
use crate::pca::{paper_projection, project, Pca};
use crate::rng::SplitMix64;
use crate::scaler::MinMaxScaler;
use crate::screening::screen_outliers;
use crate::{argmax_style, StyleCounts};

/// One training event.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingSample {
    /// Event features (Table 1 and the speed choice).
    pub features: FeatureVector,
    /// The driver it came from, if known.
    pub driver: Option<String>,
    /// The driver's latent style, if known (only reported, never used for training).
    pub truth: Option<Style>,
}

/// What Fuzzy C-Means clusters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ClusterUnit {
    /// The drivers (default): each driver's mean projected point over their kept events is one
    /// sample, and every event's memberships are then its distances to those clusters' centres.
    /// A driver's events share a style, so the clusters split where the drivers differ, not
    /// where the events' density does (which follows the road's curves). Needs every event's
    /// driver id, and at least two drivers per cluster.
    #[default]
    Drivers,
    /// Every event is one sample, as in the paper.
    Events,
}

/// Training settings; `Default` gives the documented defaults.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainOptions {
    /// Event segmentation stored in the model (and used by `train_from_dir`).
    #[serde(skip)]
    pub segmentation: SegmentationConfig,
    /// Continuous-mode rule stored in the model.
    #[serde(skip)]
    pub continuous: ContinuousConfig,
    /// The features the pipeline clusters: the driver set (default), all ten Table 1 features
    /// curve-normalized, or the paper's Table 1 as measured.
    pub features: FeatureSet,
    /// Tukey fence multiplier k for outlier screening (default 1.5, Tukey's inner fence).
    pub outlier_iqr_k: f64,
    /// PCA (default) or the paper's printed matrix.
    pub projection: ProjectionSource,
    /// What FCM clusters: drivers (default) or events (the paper).
    pub cluster: ClusterUnit,
    /// FCM fuzzifier m (default 2).
    pub fuzzifier_m: f64,
    /// FCM stop: Frobenius norm of the membership change (default 1e-6).
    pub fcm_tolerance: f64,
    /// FCM iteration cap (default 1000).
    pub fcm_max_iterations: usize,
    /// Seed for FCM's initial memberships, the held-out draw and the network (default 1).
    pub seed: u64,
    /// Held-out samples per FCM class (default 20; fewer if a class is small, see report).
    pub held_out_per_class: usize,
    /// Network training.
    pub bpnn: BpnnOptions,
}

impl Default for TrainOptions {
    fn default() -> Self {
        TrainOptions {
            segmentation: SegmentationConfig::default(),
            continuous: ContinuousConfig::default(),
            features: FeatureSet::Driver,
            outlier_iqr_k: 1.5,
            projection: ProjectionSource::Pca,
            cluster: ClusterUnit::Drivers,
            fuzzifier_m: 2.0,
            fcm_tolerance: 1e-6,
            fcm_max_iterations: 1000,
            seed: 1,
            held_out_per_class: 20,
            bpnn: BpnnOptions::default(),
        }
    }
}

impl TrainOptions {
    /// The paper's pipeline: its Table 1 features as measured, and FCM over the events; the
    /// other settings are the defaults.
    pub fn paper() -> Self {
        TrainOptions {
            features: FeatureSet::Paper,
            cluster: ClusterUnit::Events,
            ..TrainOptions::default()
        }
    }
}

/// Everything training measured. Keys carry units or are counts/ratios.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainReport {
    /// Options used.
    pub options: TrainOptions,
    /// Segmentation and decision thresholds stored in the model.
    pub thresholds: Thresholds,
    /// Drivers the events came from (0 when trained from bare events).
    pub drivers: usize,
    /// Events before screening.
    pub events_total: usize,
    /// Events after screening.
    pub events_kept: usize,
    /// Events removed by screening.
    pub events_removed: usize,
    /// Per feature, the one-way ANOVA eta^2 of the drivers' latent style over the kept events,
    /// of the Table 1 value and of the value the pipeline clusters (the same with the paper's
    /// features); `None` without latent truth.
    pub style_effect_sizes: Option<Vec<FeatureEffect>>,
    /// Per feature: how many events it flagged, with the feature's name.
    pub outlier_flags: Vec<(String, usize)>,
    /// Projection used.
    pub projection: ProjectionSource,
    /// Share of the scaled features' variance along each of the thirteen principal axes (PCA
    /// only; an unused feature's axis carries none).
    pub explained_variance_ratio: Vec<f64>,
    /// Share of the scaled features' total variance the three used components carry.
    pub retained_variance_ratio: f64,
    /// Whether that share is at least 95 % (the paper's claim).
    pub retained_at_least_95_percent: bool,
    /// FCM iterations run.
    pub fcm_iterations: usize,
    /// Whether FCM met its tolerance.
    pub fcm_converged: bool,
    /// FCM hard-label (argmax membership) counts per style, of the kept events.
    pub cluster_sizes: StyleCounts,
    /// When FCM clustered drivers: how many drivers (with a kept event) each cluster holds, by
    /// the argmax of the driver's own membership; `None` when it clustered events.
    pub driver_cluster_sizes: Option<StyleCounts>,
    /// FCM centres in projected space, style order.
    pub cluster_centers: Vec<[f64; N_COMPONENTS]>,
    /// Cluster centroids in scaled feature space (u^m-weighted), style order; their feature sums
    /// order the clusters (most intense = aggressive).
    pub cluster_centroids_scaled: Vec<[f64; N_FEATURES]>,
    /// Fraction of kept events whose FCM label equals their driver's latent style (events with
    /// known truth only); `None` without truth.
    pub fcm_agreement_with_truth: Option<f64>,
    /// Per driver (events with a driver id and truth): fraction of drivers whose plurality FCM
    /// label over their kept events equals their latent style.
    pub fcm_driver_agreement_with_truth: Option<f64>,
    /// Confusion of latent truth (rows) against FCM label (columns), style order.
    pub truth_vs_fcm_confusion: Option<[[usize; N_STYLES]; N_STYLES]>,
    /// Network training samples.
    pub training_samples: usize,
    /// Held-out samples per style (FCM label).
    pub held_out_per_style: StyleCounts,
    /// The paper's hidden-size formula for alpha = 2..10 at this training-set size.
    pub hidden_size_formula: Vec<HiddenSizeRow>,
    /// Final training loss (mean cross-entropy against memberships).
    pub final_loss: f64,
    /// Network accuracy against FCM labels on the training samples.
    pub training_accuracy: f64,
    /// Network accuracy against FCM labels on the held-out samples.
    pub held_out_accuracy: f64,
    /// Held-out confusion, FCM label (rows) against network (columns), style order.
    pub held_out_confusion: [[usize; N_STYLES]; N_STYLES],
}

/// One feature's effect size.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FeatureEffect {
    /// Feature name.
    pub feature: String,
    /// Whether the pipeline uses it (the others are held at zero).
    pub used: bool,
    /// eta^2 of the latent style on the value as measured.
    pub eta_squared_raw: f64,
    /// eta^2 on the value after the set's curve normalization (the measured value without it).
    pub eta_squared: f64,
}

fn options_err(field: &str, message: &str) -> StyleError {
    StyleError::Options {
        field: field.into(),
        message: message.into(),
    }
}

fn validate(o: &TrainOptions) -> Result<(), StyleError> {
    if !(o.outlier_iqr_k > 0.0 && o.outlier_iqr_k.is_finite()) {
        return Err(options_err("outlier_iqr_k", "must be finite and > 0"));
    }
    if !(o.fcm_tolerance > 0.0 && o.fcm_tolerance.is_finite()) {
        return Err(options_err("fcm_tolerance", "must be finite and > 0"));
    }
    if o.fcm_max_iterations == 0 {
        return Err(options_err("fcm_max_iterations", "must be at least 1"));
    }
    if o.bpnn.epochs == 0 {
        return Err(options_err("bpnn.epochs", "must be at least 1"));
    }
    if !(o.bpnn.learning_rate > 0.0 && o.bpnn.learning_rate.is_finite()) {
        return Err(options_err("bpnn.learning_rate", "must be finite and > 0"));
    }
    if o.projection == ProjectionSource::Paper && o.features == FeatureSet::Driver {
        return Err(options_err(
            "projection",
            "the paper's matrix projects the ten Table 1 features and would drop the driver \
             set's speed-choice features; use it with `features = paper` or `curve`",
        ));
    }
    Ok(())
}

/// Trains the model from events.
pub fn train(
    samples: &[TrainingSample],
    options: &TrainOptions,
) -> Result<(Model, TrainReport), StyleError> {
    validate(options)?;
    let needed = 3 * N_STYLES;
    if samples.len() < needed {
        return Err(StyleError::NotEnoughSamples {
            stage: "training".into(),
            needed,
            found: samples.len(),
        });
    }
    // 0. Curve normalization: each feature against the population on a curve of that radius;
    //    then the features the set does not use are held at zero.
    let measured: Vec<FeatureVector> = samples.iter().map(|s| s.features).collect();
    let normalization = options
        .features
        .normalized()
        .then(|| fit_normalization(&measured));
    let normalized: Vec<FeatureVector> = match &normalization {
        None => measured.clone(),
        Some(n) => {
            let core = n.to_core();
            measured.iter().map(|f| core.apply(f)).collect()
        }
    };
    let all: Vec<FeatureVector> = normalized
        .iter()
        .map(|f| options.features.mask(f))
        .collect();
    // 1. Screening.
    let screening = screen_outliers(&all, options.outlier_iqr_k);
    let kept: Vec<&TrainingSample> = screening.kept.iter().map(|&i| &samples[i]).collect();
    if kept.len() < needed {
        return Err(StyleError::NotEnoughSamples {
            stage: "training after screening".into(),
            needed,
            found: kept.len(),
        });
    }
    let raw: Vec<FeatureVector> = screening.kept.iter().map(|&i| all[i]).collect();
    let truths: Vec<Option<Style>> = kept.iter().map(|s| s.truth).collect();
    let style_effect_sizes = truths.iter().any(Option::is_some).then(|| {
        (0..N_FEATURES)
            .map(|k| {
                let column = |v: &[FeatureVector]| -> Vec<f64> {
                    screening.kept.iter().map(|&i| v[i][k]).collect()
                };
                FeatureEffect {
                    feature: FEATURE_NAMES[k].to_string(),
                    used: options.features.uses(k),
                    eta_squared_raw: eta_squared(&column(&measured), &truths),
                    eta_squared: eta_squared(&column(&normalized), &truths),
                }
            })
            .collect()
    });
    // 2. Scaling.
    let scaler = MinMaxScaler::fit(&raw);
    let scaled: Vec<FeatureVector> = raw.iter().map(|r| scaler.transform(r)).collect();
    // 3. Projection. The PCA is fitted either way: it reports the variance structure.
    let pca = Pca::fit(&scaled)?;
    let (mean, mut matrix) = match options.projection {
        ProjectionSource::Pca => (pca.mean, pca.projection()),
        ProjectionSource::Paper => ([0.0; N_FEATURES], paper_projection()),
    };
    // An unused feature is constant, so its loadings are zero up to rounding: make them exact,
    // so the online recognizer ignores what it measures there.
    for (k, row) in matrix.iter_mut().enumerate() {
        if !options.features.uses(k) {
            *row = [0.0; N_COMPONENTS];
        }
    }
    let projected: Vec<[f64; N_COMPONENTS]> =
        scaled.iter().map(|z| project(z, &mean, &matrix)).collect();
    let retained = match options.projection {
        ProjectionSource::Pca => pca.retained_variance_ratio(),
        ProjectionSource::Paper => retained_by(&scaled, &pca, &matrix),
    };
    // 4. FCM from seeded memberships, over the events or over the drivers' mean points; the
    //    events' memberships either way.
    let run_fcm = |data: &[[f64; N_COMPONENTS]]| -> Result<FcmResult<N_COMPONENTS>, StyleError> {
        fcm(
            data,
            &random_memberships(data.len(), options.seed),
            options.fuzzifier_m,
            options.fcm_tolerance,
            options.fcm_max_iterations,
        )
    };
    let (fc, event_memberships) = match options.cluster {
        ClusterUnit::Events => {
            let fc = run_fcm(&projected)?;
            let u = fc.memberships.clone();
            (fc, u)
        }
        ClusterUnit::Drivers => {
            let points: Vec<[f64; N_COMPONENTS]> = driver_mean_points(&kept, &projected)?
                .into_iter()
                .map(|(_, point)| point)
                .collect();
            let fc = run_fcm(&points)?;
            let u = projected
                .iter()
                .map(|y| memberships_of(y, &fc.centers, options.fuzzifier_m))
                .collect();
            (fc, u)
        }
    };
    // 5. Name clusters by their centroid's intensity. The centroid is taken in the scaled feature
    //    space with the events' weights u^m (their memberships, to the driver clusters by
    //    default), so it does not depend on the projection, and its intensity is the sum of its
    //    scaled features (unused ones are zero): the most intense is aggressive.
    let mut centroid10 = [[0.0; N_FEATURES]; N_STYLES];
    let mut weight = [0.0; N_STYLES];
    for (z, u) in scaled.iter().zip(&event_memberships) {
        for k in 0..N_STYLES {
            let w = u[k].powf(options.fuzzifier_m);
            weight[k] += w;
            for j in 0..N_FEATURES {
                centroid10[k][j] += w * z[j];
            }
        }
    }
    let mut intensity = [0.0; N_STYLES];
    for k in 0..N_STYLES {
        centroid10[k].iter_mut().for_each(|c| *c /= weight[k]);
        intensity[k] = centroid10[k].iter().sum();
    }
    let mut order: Vec<usize> = (0..N_STYLES).collect();
    order.sort_by(|&a, &b| intensity[b].total_cmp(&intensity[a]));
    // order[style index] = cluster index: most intense first = aggressive.
    let memberships: Vec<[f64; N_STYLES]> = event_memberships
        .iter()
        .map(|u| std::array::from_fn(|s| u[order[s]]))
        .collect();
    let centers: Vec<[f64; N_COMPONENTS]> = (0..N_STYLES).map(|s| fc.centers[order[s]]).collect();
    let cluster_centroids_scaled: Vec<[f64; N_FEATURES]> =
        (0..N_STYLES).map(|s| centroid10[order[s]]).collect();
    let labels: Vec<Style> = memberships.iter().map(argmax_style).collect();
    let mut cluster_sizes = StyleCounts::default();
    labels.iter().for_each(|&s| cluster_sizes.add(s));
    // The drivers' own memberships, in style order as the events' are.
    let driver_cluster_sizes = (options.cluster == ClusterUnit::Drivers).then(|| {
        let mut sizes = StyleCounts::default();
        for u in &fc.memberships {
            sizes.add(argmax_style(&std::array::from_fn(|s| u[order[s]])));
        }
        sizes
    });
    // Agreement with latent truth.
    let mut agree = 0usize;
    let mut with_truth = 0usize;
    let mut truth_conf = [[0usize; N_STYLES]; N_STYLES];
    for (s, &l) in kept.iter().zip(&labels) {
        if let Some(t) = s.truth {
            with_truth += 1;
            agree += usize::from(t == l);
            truth_conf[t.index()][l.index()] += 1;
        }
    }
    // 6. Held-out draw: per FCM class, a seeded shuffle, the first min(k, n/2) go to test.
    let mut rng = SplitMix64::new(options.seed ^ 0x005E_ED0F_4E1D_0075);
    let mut test = Vec::new();
    let mut train_idx = Vec::new();
    let mut held_out_per_style = StyleCounts::default();
    for style in Style::ALL {
        let mut idx: Vec<usize> = (0..labels.len()).filter(|&i| labels[i] == style).collect();
        rng.shuffle(&mut idx);
        let k = options.held_out_per_class.min(idx.len() / 2);
        for _ in 0..k {
            held_out_per_style.add(style);
        }
        test.extend_from_slice(&idx[..k]);
        train_idx.extend_from_slice(&idx[k..]);
    }
    train_idx.sort_unstable();
    test.sort_unstable();
    let x_train: Vec<[f64; N_COMPONENTS]> = train_idx.iter().map(|&i| projected[i]).collect();
    let u_train: Vec<[f64; N_STYLES]> = train_idx.iter().map(|&i| memberships[i]).collect();
    // 7. Network.
    let bp = BpnnOptions {
        seed: options.seed.wrapping_add(options.bpnn.seed),
        ..options.bpnn
    };
    let (weights, final_loss) = bpnn::train(&x_train, &u_train, &bp);
    let predict = |i: usize| argmax_style(&bpnn::forward(&weights, &projected[i]).1);
    let training_accuracy = accuracy(&train_idx, &labels, predict);
    let held_out_accuracy = accuracy(&test, &labels, predict);
    let mut held_out_confusion = [[0usize; N_STYLES]; N_STYLES];
    for &i in &test {
        held_out_confusion[labels[i].index()][predict(i).index()] += 1;
    }
    let model = Model {
        format_version: MODEL_FORMAT_VERSION,
        feature_names: FEATURE_NAMES.iter().map(|s| s.to_string()).collect(),
        style_names: Style::ALL.iter().map(|s| s.name().to_string()).collect(),
        features: options.features,
        normalization,
        scaler,
        projection: ProjectionParams {
            source: options.projection,
            mean: mean.to_vec(),
            matrix: matrix.iter().map(|r| r.to_vec()).collect(),
            retained_variance_ratio: retained,
        },
        network: NetworkParams {
            hidden_weights: weights.hidden_weights.iter().map(|r| r.to_vec()).collect(),
            hidden_bias: weights.hidden_bias.to_vec(),
            output_weights: weights.output_weights.iter().map(|r| r.to_vec()).collect(),
            output_bias: weights.output_bias.to_vec(),
        },
        fcm: FcmParams {
            fuzzifier_m: options.fuzzifier_m,
            centers: centers.iter().map(|c| c.to_vec()).collect(),
        },
        thresholds: Thresholds::new(&options.segmentation, &options.continuous),
    };
    let report = TrainReport {
        options: options.clone(),
        thresholds: model.thresholds,
        drivers: 0,
        events_total: samples.len(),
        events_kept: kept.len(),
        events_removed: screening.removed.len(),
        style_effect_sizes,
        outlier_flags: FEATURE_NAMES
            .iter()
            .zip(screening.flags_per_feature)
            .map(|(n, c)| (n.to_string(), c))
            .collect(),
        projection: options.projection,
        explained_variance_ratio: pca.explained_variance_ratio.clone(),
        retained_variance_ratio: retained,
        retained_at_least_95_percent: retained >= 0.95,
        fcm_iterations: fc.iterations,
        fcm_converged: fc.converged,
        cluster_sizes,
        driver_cluster_sizes,
        cluster_centers: centers,
        cluster_centroids_scaled,
        fcm_driver_agreement_with_truth: driver_agreement(&kept, &labels),
        fcm_agreement_with_truth: (with_truth > 0).then(|| agree as f64 / with_truth as f64),
        truth_vs_fcm_confusion: (with_truth > 0).then_some(truth_conf),
        training_samples: train_idx.len(),
        held_out_per_style,
        hidden_size_formula: bpnn::hidden_size_formula(train_idx.len()),
        final_loss,
        training_accuracy,
        held_out_accuracy,
        held_out_confusion,
    };
    Ok((model, report))
}

/// Each driver's mean projected point over their kept events (`projected[i]` is `kept[i]`'s),
/// with the driver's first kept event (its id and truth), in the order drivers first appear:
/// the samples FCM clusters with [`ClusterUnit::Drivers`]. Every event must name its driver,
/// and there must be at least two drivers per cluster.
pub fn driver_mean_points<'a>(
    kept: &[&'a TrainingSample],
    projected: &[[f64; N_COMPONENTS]],
) -> Result<Vec<(&'a TrainingSample, [f64; N_COMPONENTS])>, StyleError> {
    let mut index: std::collections::HashMap<&str, usize> = Default::default();
    let mut sums: Vec<(&'a TrainingSample, [f64; N_COMPONENTS], usize)> = Vec::new();
    for (&s, y) in kept.iter().zip(projected) {
        let Some(id) = s.driver.as_deref() else {
            return Err(options_err(
                "cluster",
                "clustering drivers needs every event's driver id, and an event has none; \
                 cluster events instead",
            ));
        };
        let j = *index.entry(id).or_insert_with(|| {
            sums.push((s, [0.0; N_COMPONENTS], 0));
            sums.len() - 1
        });
        sums[j].1.iter_mut().zip(y).for_each(|(a, b)| *a += b);
        sums[j].2 += 1;
    }
    // Two per cluster at least.
    let needed = 2 * N_STYLES;
    if sums.len() < needed {
        return Err(StyleError::NotEnoughSamples {
            stage: "clustering drivers (drivers with a kept event; or cluster events)".into(),
            needed,
            found: sums.len(),
        });
    }
    Ok(sums
        .into_iter()
        .map(|(first, sum, n)| (first, sum.map(|v| v / n as f64)))
        .collect())
}

/// Plurality FCM label per driver against the driver's truth.
fn driver_agreement(kept: &[&TrainingSample], labels: &[Style]) -> Option<f64> {
    let mut votes: std::collections::BTreeMap<&str, (Style, [usize; N_STYLES])> =
        Default::default();
    for (s, &l) in kept.iter().zip(labels) {
        if let (Some(d), Some(t)) = (s.driver.as_deref(), s.truth) {
            votes.entry(d).or_insert((t, [0; N_STYLES])).1[l.index()] += 1;
        }
    }
    if votes.is_empty() {
        return None;
    }
    let agree = votes
        .values()
        .filter(|(t, v)| {
            let best = (0..N_STYLES).fold(0, |b, k| if v[k] > v[b] { k } else { b });
            best == t.index()
        })
        .count();
    Some(agree as f64 / votes.len() as f64)
}

fn accuracy(idx: &[usize], labels: &[Style], predict: impl Fn(usize) -> Style) -> f64 {
    if idx.is_empty() {
        return f64::NAN;
    }
    idx.iter().filter(|&&i| predict(i) == labels[i]).count() as f64 / idx.len() as f64
}

/// Variance share of a non-orthonormal projection: variance of the data reconstructed from the
/// least-squares fit in the projection's column space, over the total variance.
fn retained_by(
    scaled: &[FeatureVector],
    pca: &Pca,
    matrix: &[[f64; N_COMPONENTS]; N_FEATURES],
) -> f64 {
    use nalgebra::{DMatrix, SMatrix};
    let p = SMatrix::<f64, N_FEATURES, N_COMPONENTS>::from_fn(|r, c| matrix[r][c]);
    let n = scaled.len();
    let x = DMatrix::<f64>::from_fn(n, N_FEATURES, |i, j| scaled[i][j] - pca.mean[j]);
    // Orthogonal projector onto span(P): P (P^T P)^-1 P^T.
    let Some(inv) = (p.transpose() * p).try_inverse() else {
        return f64::NAN;
    };
    let proj = p * inv * p.transpose();
    let proj = DMatrix::<f64>::from_fn(N_FEATURES, N_FEATURES, |r, c| proj[(r, c)]);
    let xr = &x * proj;
    let total: f64 = x.iter().map(|v| v * v).sum();
    if total > 0.0 {
        xr.iter().map(|v| v * v).sum::<f64>() / total
    } else {
        f64::NAN
    }
}

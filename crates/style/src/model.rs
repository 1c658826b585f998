//! The model artifact: versioned JSON holding scaler, projection, network, FCM centres and the
//! recognizer's thresholds. Loading checks version and every shape, naming the field at fault, and
//! converts to `steerfeel_core`'s fixed arrays.

use std::path::Path;

use serde::{Deserialize, Serialize};
use steerfeel_core::recognizer::{
    ContinuousConfig, FeatureNormalization, FeatureVector, NetworkWeights, RecognizerConfig,
    RecognizerMode, SegmentationConfig, FEATURE_NAMES, N_COMPONENTS, N_FEATURES, N_HIDDEN,
    N_STYLES, N_TABLE1_FEATURES,
};
use steerfeel_core::Style;

use crate::error::StyleError;
use crate::fcm::memberships_of;
use crate::normalize::NormalizationParams;
use crate::scaler::MinMaxScaler;

/// The artifact format this build writes and reads.
///
/// 2 since the speed-choice features (13 features; format 1 held Table 1's ten): a format-1 file
/// is refused with its version named, and `steerfeel train` writes a new one.
pub const MODEL_FORMAT_VERSION: u32 = 2;

/// Where the projection came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ProjectionSource {
    /// PCA fitted to the training events.
    Pca,
    /// The paper's printed matrix (§2.2).
    Paper,
}

/// Which event features the pipeline clusters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FeatureSet {
    /// The paper's Table 1 features as measured (what a model file without `features` holds).
    #[default]
    Paper,
    /// Table 1 features normalized against the training population on a curve of the event's
    /// radius (`steerfeel_core::recognizer::FeatureNormalization`).
    Curve,
    /// The default: the curve-normalized features that see the driver rather than the road,
    /// chosen by their effect size of latent style ([`FeatureSet::DRIVER_FEATURES`], the
    /// style README): the steering rate (mean and peak), the peak torque and the three
    /// speed-choice features.
    Driver,
}

impl FeatureSet {
    /// The name used on the command line and in the model.
    pub const fn name(self) -> &'static str {
        match self {
            FeatureSet::Paper => "paper",
            FeatureSet::Curve => "curve",
            FeatureSet::Driver => "driver",
        }
    }

    /// Indices (into `FEATURE_NAMES`) of [`FeatureSet::Driver`]'s features. Chosen on the
    /// exploration populations (seeds 11-13, not the test seeds): in order of eta^2 after curve
    /// normalization, each feature with a large effect (eta^2 >= 0.14, Cohen's "large") that is
    /// not nearly a copy (|r| >= 0.9) of one kept before it. The Table 1 features of lateral
    /// acceleration, yaw rate, angle x speed and torque all correlate at 0.9-0.99 after
    /// normalization: they measure one thing, the driver's curve speed, and are kept once.
    pub const DRIVER_FEATURES: [usize; 6] = [2, 3, 9, 10, 11, 12];

    /// Whether the pipeline uses feature `k`; the others are held at zero, so they carry no
    /// variance and get zero projection rows.
    pub fn uses(self, k: usize) -> bool {
        match self {
            FeatureSet::Paper | FeatureSet::Curve => k < N_TABLE1_FEATURES,
            FeatureSet::Driver => Self::DRIVER_FEATURES.contains(&k),
        }
    }

    /// `features` with the set's unused ones held at zero.
    pub fn mask(self, features: &FeatureVector) -> FeatureVector {
        std::array::from_fn(|k| if self.uses(k) { features[k] } else { 0.0 })
    }

    /// Whether the features are curve-normalized.
    pub const fn normalized(self) -> bool {
        matches!(self, FeatureSet::Curve | FeatureSet::Driver)
    }
}

/// Projection y = (z - mean) matrix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProjectionParams {
    /// Source of the matrix.
    pub source: ProjectionSource,
    /// Mean subtracted from the scaled features (13).
    pub mean: Vec<f64>,
    /// `[feature][component]`, 13 x 3.
    pub matrix: Vec<Vec<f64>>,
    /// Share of the scaled features' total variance that the three components carry.
    pub retained_variance_ratio: f64,
}

/// Network weights (3-10-3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NetworkParams {
    /// `[hidden][input]`, 10 x 3.
    pub hidden_weights: Vec<Vec<f64>>,
    /// 10.
    pub hidden_bias: Vec<f64>,
    /// `[output][hidden]`, 3 x 10.
    pub output_weights: Vec<Vec<f64>>,
    /// 3.
    pub output_bias: Vec<f64>,
}

/// The FCM clustering of the training data, to label new events the same way.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FcmParams {
    /// Fuzzifier m.
    pub fuzzifier_m: f64,
    /// Centres in projected space, 3 x 3, row k = `style_names[k]`.
    pub centers: Vec<Vec<f64>>,
}

/// Segmentation and decision thresholds for the online recognizer.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Thresholds {
    /// Event opens above this |angle| (rad).
    pub on_threshold_rad: f64,
    /// Event closes below this |angle| (rad).
    pub off_threshold_rad: f64,
    /// Minimum event span (s).
    pub min_duration_s: f64,
    /// Exit window after an event (s), for its exit acceleration.
    #[serde(default = "default_exit_window")]
    pub exit_window_s: f64,
    /// Time constant of the speed derivative (s).
    #[serde(default = "default_accel_time_constant")]
    pub accel_time_constant_s: f64,
    /// Continuous mode: weight of the evidence so far at each new event (absent in older
    /// files, which held the earlier vote rule: the default).
    #[serde(default = "default_forgetting")]
    pub continuous_forgetting: f64,
    /// Continuous mode: log-evidence lead needed to switch.
    #[serde(default = "default_switch_margin")]
    pub continuous_switch_margin: f64,
    /// Continuous mode: floor under each probability before its log.
    #[serde(default = "default_probability_floor")]
    pub continuous_probability_floor: f64,
}

fn default_exit_window() -> f64 {
    SegmentationConfig::default().exit_window_s
}

fn default_accel_time_constant() -> f64 {
    SegmentationConfig::default().accel_time_constant_s
}

fn default_forgetting() -> f64 {
    ContinuousConfig::default().forgetting
}

fn default_switch_margin() -> f64 {
    ContinuousConfig::default().switch_margin
}

fn default_probability_floor() -> f64 {
    ContinuousConfig::default().probability_floor
}

impl Thresholds {
    /// From the core configs.
    pub fn new(seg: &SegmentationConfig, cont: &ContinuousConfig) -> Self {
        Thresholds {
            on_threshold_rad: seg.on_threshold_rad,
            off_threshold_rad: seg.off_threshold_rad,
            min_duration_s: seg.min_duration_s,
            exit_window_s: seg.exit_window_s,
            accel_time_constant_s: seg.accel_time_constant_s,
            continuous_forgetting: cont.forgetting,
            continuous_switch_margin: cont.switch_margin,
            continuous_probability_floor: cont.probability_floor,
        }
    }

    /// The segmentation part.
    pub fn segmentation(&self) -> SegmentationConfig {
        SegmentationConfig {
            on_threshold_rad: self.on_threshold_rad,
            off_threshold_rad: self.off_threshold_rad,
            min_duration_s: self.min_duration_s,
            exit_window_s: self.exit_window_s,
            accel_time_constant_s: self.accel_time_constant_s,
        }
    }
}

/// The trained model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// Must equal [`MODEL_FORMAT_VERSION`].
    pub format_version: u32,
    /// Feature names in input order (must equal `FEATURE_NAMES`).
    pub feature_names: Vec<String>,
    /// Style of each network output (must be `aggressive, normal, conservative`).
    pub style_names: Vec<String>,
    /// The features the pipeline clusters; absent in older files, which hold the paper's.
    #[serde(default)]
    pub features: FeatureSet,
    /// The curve normalization (with `features = driver` or `curve` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normalization: Option<NormalizationParams>,
    /// Min-max scaler.
    pub scaler: MinMaxScaler,
    /// Projection to 3D.
    pub projection: ProjectionParams,
    /// The network.
    pub network: NetworkParams,
    /// FCM centres.
    pub fcm: FcmParams,
    /// Recognizer thresholds.
    pub thresholds: Thresholds,
}

fn shape_err(origin: &Path, field: &str, message: String) -> StyleError {
    StyleError::ModelShape {
        path: origin.to_path_buf(),
        field: field.to_string(),
        message,
    }
}

fn check_vec(origin: &Path, field: &str, v: &[f64], n: usize) -> Result<(), StyleError> {
    if v.len() != n {
        return Err(shape_err(
            origin,
            field,
            format!("expected {n} values, found {}", v.len()),
        ));
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(shape_err(origin, field, format!("value {i} is not finite")));
    }
    Ok(())
}

fn check_mat(
    origin: &Path,
    field: &str,
    m: &[Vec<f64>],
    rows: usize,
    cols: usize,
) -> Result<(), StyleError> {
    if m.len() != rows {
        return Err(shape_err(
            origin,
            field,
            format!("expected {rows} x {cols}, found {} rows", m.len()),
        ));
    }
    for (r, row) in m.iter().enumerate() {
        check_vec(origin, &format!("{field}[{r}]"), row, cols)?;
    }
    Ok(())
}

fn to_arr<const N: usize>(v: &[f64]) -> [f64; N] {
    std::array::from_fn(|i| v.get(i).copied().unwrap_or(0.0))
}

fn to_mat<const R: usize, const C: usize>(m: &[Vec<f64>]) -> [[f64; C]; R] {
    std::array::from_fn(|r| m.get(r).map_or([0.0; C], |row| to_arr(row)))
}

impl Model {
    /// Checks every shape and value; `origin` names the file in errors.
    pub fn validate(&self, origin: &Path) -> Result<(), StyleError> {
        if self.format_version != MODEL_FORMAT_VERSION {
            return Err(StyleError::ModelVersion {
                path: origin.to_path_buf(),
                found: self.format_version,
                expected: MODEL_FORMAT_VERSION,
            });
        }
        if self
            .feature_names
            .iter()
            .map(String::as_str)
            .ne(FEATURE_NAMES.iter().copied())
        {
            return Err(shape_err(
                origin,
                "feature_names",
                format!("expected {FEATURE_NAMES:?}"),
            ));
        }
        let styles: Vec<&str> = Style::ALL.iter().map(|s| s.name()).collect();
        if self
            .style_names
            .iter()
            .map(String::as_str)
            .ne(styles.iter().copied())
        {
            return Err(shape_err(
                origin,
                "style_names",
                format!("expected {styles:?}"),
            ));
        }
        match (self.features.normalized(), &self.normalization) {
            (false, None) => {}
            (false, Some(_)) => {
                return Err(shape_err(
                    origin,
                    "normalization",
                    "present, but `features` is `paper`".into(),
                ))
            }
            (true, None) => {
                return Err(shape_err(
                    origin,
                    "normalization",
                    format!("missing, but `features` is `{}`", self.features.name()),
                ))
            }
            (true, Some(n)) => {
                check_vec(
                    origin,
                    "normalization.log_radius_range",
                    &n.log_radius_range,
                    2,
                )?;
                if n.log_radius_range[1] < n.log_radius_range[0] {
                    return Err(shape_err(
                        origin,
                        "normalization.log_radius_range",
                        "max below min".into(),
                    ));
                }
                check_mat(origin, "normalization.mean", &n.mean, N_FEATURES, 3)?;
                check_mat(
                    origin,
                    "normalization.log_scale",
                    &n.log_scale,
                    N_FEATURES,
                    3,
                )?;
            }
        }
        check_vec(origin, "scaler.min", &self.scaler.min, N_FEATURES)?;
        check_vec(origin, "scaler.max", &self.scaler.max, N_FEATURES)?;
        if let Some(j) = (0..N_FEATURES).find(|&j| self.scaler.max[j] < self.scaler.min[j]) {
            return Err(shape_err(
                origin,
                "scaler.max",
                format!("feature {j}: max below min"),
            ));
        }
        check_vec(origin, "projection.mean", &self.projection.mean, N_FEATURES)?;
        check_mat(
            origin,
            "projection.matrix",
            &self.projection.matrix,
            N_FEATURES,
            N_COMPONENTS,
        )?;
        let n = &self.network;
        check_mat(
            origin,
            "network.hidden_weights",
            &n.hidden_weights,
            N_HIDDEN,
            N_COMPONENTS,
        )?;
        check_vec(origin, "network.hidden_bias", &n.hidden_bias, N_HIDDEN)?;
        check_mat(
            origin,
            "network.output_weights",
            &n.output_weights,
            N_STYLES,
            N_HIDDEN,
        )?;
        check_vec(origin, "network.output_bias", &n.output_bias, N_STYLES)?;
        check_mat(
            origin,
            "fcm.centers",
            &self.fcm.centers,
            N_STYLES,
            N_COMPONENTS,
        )?;
        if !(self.fcm.fuzzifier_m > 1.0 && self.fcm.fuzzifier_m.is_finite()) {
            return Err(shape_err(
                origin,
                "fcm.fuzzifier_m",
                "must be finite and > 1".into(),
            ));
        }
        self.recognizer_config(RecognizerMode::Once)
            .validate()
            .map_err(|e| shape_err(origin, "thresholds", e.to_string()))
    }

    /// Parses and validates JSON. The version is checked before the schema so an old or new
    /// artifact is refused as such, not as a confusing field error.
    pub fn from_json_str(text: &str, origin: &Path) -> Result<Self, StyleError> {
        let json_err = |e: serde_json::Error| StyleError::ModelJson {
            path: origin.to_path_buf(),
            message: e.to_string(),
        };
        let value: serde_json::Value = serde_json::from_str(text).map_err(json_err)?;
        let found = value
            .get("format_version")
            .and_then(serde_json::Value::as_u64);
        match found {
            Some(v) if v == u64::from(MODEL_FORMAT_VERSION) => {}
            Some(v) => {
                return Err(StyleError::ModelVersion {
                    path: origin.to_path_buf(),
                    found: u32::try_from(v).unwrap_or(u32::MAX),
                    expected: MODEL_FORMAT_VERSION,
                })
            }
            None => {
                return Err(shape_err(
                    origin,
                    "format_version",
                    "missing or not an integer".into(),
                ))
            }
        }
        let model: Model = serde_json::from_value(value).map_err(json_err)?;
        model.validate(origin)?;
        Ok(model)
    }

    /// Reads a model file.
    pub fn load(path: &Path) -> Result<Self, StyleError> {
        let text = std::fs::read_to_string(path).map_err(|e| StyleError::io(path, e))?;
        Self::from_json_str(&text, path)
    }

    /// Pretty JSON.
    pub fn to_json_string(&self) -> String {
        // A Model holds only strings, numbers and vectors: serialization cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Writes the JSON atomically (temporary file in the same directory, then rename), so a
    /// failed run leaves no half-written model.
    pub fn save(&self, path: &Path) -> Result<(), StyleError> {
        steerfeel_io::write_atomic(path, self.to_json_string().as_bytes())
            .map_err(|e| StyleError::io(e.path, e.source))
    }

    /// The core recognizer's configuration in the given mode. Call on a validated model.
    pub fn recognizer_config(&self, mode: RecognizerMode) -> RecognizerConfig {
        let scaler_inv = self.scaler.inv_range();
        RecognizerConfig {
            mode,
            segmentation: self.thresholds.segmentation(),
            continuous: ContinuousConfig {
                forgetting: self.thresholds.continuous_forgetting,
                switch_margin: self.thresholds.continuous_switch_margin,
                probability_floor: self.thresholds.continuous_probability_floor,
            },
            normalization: self.feature_normalization(),
            feature_min: to_arr(&self.scaler.min),
            feature_inv_range: scaler_inv,
            projection_mean: to_arr(&self.projection.mean),
            projection: to_mat(&self.projection.matrix),
            network: self.network_weights(),
        }
    }

    /// The network as fixed arrays.
    pub fn network_weights(&self) -> NetworkWeights {
        NetworkWeights {
            hidden_weights: to_mat(&self.network.hidden_weights),
            hidden_bias: to_arr(&self.network.hidden_bias),
            output_weights: to_mat(&self.network.output_weights),
            output_bias: to_arr(&self.network.output_bias),
        }
    }

    /// The curve normalization as the core recognizer applies it (identity for the paper's
    /// features).
    pub fn feature_normalization(&self) -> FeatureNormalization {
        self.normalization
            .as_ref()
            .map_or(FeatureNormalization::IDENTITY, NormalizationParams::to_core)
    }

    /// What the pipeline screens and clusters for an event with `features`: the features
    /// themselves or normalized against the curve, with the set's unused features held at zero
    /// (as in training).
    pub fn input_features(&self, features: &FeatureVector) -> FeatureVector {
        self.features
            .mask(&self.feature_normalization().apply(features))
    }

    /// Scaled and projected pipeline input ([`Self::input_features`]) of one event.
    pub fn project(&self, features: &[f64; N_FEATURES]) -> [f64; N_COMPONENTS] {
        let z = self.scaler.transform(features);
        crate::pca::project(
            &z,
            &to_arr(&self.projection.mean),
            &to_mat(&self.projection.matrix),
        )
    }

    /// The FCM label and memberships a new event gets from the training clusters.
    pub fn fcm_label(&self, features: &FeatureVector) -> (Style, [f64; N_STYLES]) {
        self.fcm_label_of(&self.input_features(features))
    }

    /// The FCM label and memberships of a pipeline input ([`Self::input_features`]).
    pub fn fcm_label_of(&self, input: &[f64; N_FEATURES]) -> (Style, [f64; N_STYLES]) {
        self.fcm_label_of_point(&self.project(input))
    }

    /// The FCM label and memberships of a point in the projected space (an event's, or a
    /// driver's mean point).
    pub fn fcm_label_of_point(&self, y: &[f64; N_COMPONENTS]) -> (Style, [f64; N_STYLES]) {
        let centers: [[f64; N_COMPONENTS]; N_STYLES] = to_mat(&self.fcm.centers);
        let u = memberships_of(y, &centers, self.fcm.fuzzifier_m);
        (crate::argmax_style(&u), u)
    }
}

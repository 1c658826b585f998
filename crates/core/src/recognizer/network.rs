//! Classification of one event's features: min-max scaling, projection to 3D, the 3-10-3 network
//! (sigmoid hidden layer, softmax output).

use super::config::{RecognizerConfig, N_COMPONENTS, N_HIDDEN, N_STYLES};
use super::features::FeatureVector;

/// Style probabilities for one event's features. Runs once per event, not per sample.
pub fn classify(config: &RecognizerConfig, features: &FeatureVector) -> [f64; N_STYLES] {
    let mut y = [0.0; N_COMPONENTS];
    for (i, &x) in features.iter().enumerate() {
        let z =
            (x - config.feature_min[i]) * config.feature_inv_range[i] - config.projection_mean[i];
        for (yk, pk) in y.iter_mut().zip(config.projection[i].iter()) {
            *yk += z * pk;
        }
    }
    let net = &config.network;
    let mut hidden = [0.0; N_HIDDEN];
    for (h, (w, b)) in hidden
        .iter_mut()
        .zip(net.hidden_weights.iter().zip(net.hidden_bias.iter()))
    {
        let a = b + w[0] * y[0] + w[1] * y[1] + w[2] * y[2];
        *h = 1.0 / (1.0 + libm::exp(-a));
    }
    let mut logits = [0.0; N_STYLES];
    for (l, (w, b)) in logits
        .iter_mut()
        .zip(net.output_weights.iter().zip(net.output_bias.iter()))
    {
        *l = b + w
            .iter()
            .zip(hidden.iter())
            .map(|(wi, hi)| wi * hi)
            .sum::<f64>();
    }
    softmax(&logits)
}

/// Numerically safe softmax (shifts by the maximum logit so exp never overflows).
fn softmax(logits: &[f64; N_STYLES]) -> [f64; N_STYLES] {
    let m = logits.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    let mut p = [0.0; N_STYLES];
    let mut sum = 0.0;
    for (pk, &l) in p.iter_mut().zip(logits.iter()) {
        *pk = libm::exp(l - m);
        sum += *pk;
    }
    for pk in p.iter_mut() {
        *pk /= sum;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn softmax_sums_to_one_and_survives_large_logits() {
        let p = softmax(&[1000.0, 999.0, -1000.0]);
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        // e^1 / (e^1 + 1): the analytic two-way split.
        let e = core::f64::consts::E;
        assert!((p[0] - e / (e + 1.0)).abs() < 1e-12);
        assert!(p[2] < 1e-300);
    }
}

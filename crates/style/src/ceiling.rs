//! The ceiling of an FCM-labelled recognizer: FCM run on the drivers' latent parameters
//! themselves, as if every feature measured them exactly.
//!
//! The recognizer learns from FCM's clusters, not from the latent styles (which it never sees),
//! so after the whole course it can be no more right about a new driver than the FCM clusters of
//! the training drivers are about the styles. This puts a number on that limit: min-max scale
//! the training drivers' parameter vectors, cluster them with the same FCM, name the clusters by
//! the permutation that agrees best with the latent styles (an upper bound on naming them by
//! their intensity, as training does), and call each new driver by its memberships to those
//! centres. It is a property of the population's distributions and of FCM, not of our features
//! or network: their noise can only lower it. The supervised ideal classifier
//! (`steerfeel-sim` `driver::ideal_classifier`) is the other ceiling, with the labels known.

use steerfeel_core::Style;

use crate::error::StyleError;
use crate::fcm::{fcm, memberships_of, random_memberships, N_CLUSTERS};

/// One population's FCM-on-parameters figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CeilingScore {
    /// Share of the training drivers whose cluster (best-permutation named) is their style.
    pub training_agreement: f64,
    /// Share of the new drivers called their style by their memberships to the centres.
    pub new_accuracy: f64,
}

/// FCM with fuzzifier `m` (initial memberships from `seed`, tolerance 1e-6, at most 1 000
/// iterations, as training) over the training drivers' parameter vectors `train`, then the new
/// drivers `new` scored against it. Each row is `(parameters, latent style)`.
pub fn fcm_on_parameters<const D: usize>(
    train: &[([f64; D], Style)],
    new: &[([f64; D], Style)],
    m: f64,
    seed: u64,
) -> Result<CeilingScore, StyleError> {
    let mut lo = [f64::INFINITY; D];
    let mut hi = [f64::NEG_INFINITY; D];
    for (x, _) in train {
        for j in 0..D {
            lo[j] = lo[j].min(x[j]);
            hi[j] = hi[j].max(x[j]);
        }
    }
    let scale = |x: &[f64; D]| -> [f64; D] {
        std::array::from_fn(|j| {
            let span = hi[j] - lo[j];
            if span > 0.0 {
                (x[j] - lo[j]) / span
            } else {
                0.0
            }
        })
    };
    let data: Vec<[f64; D]> = train.iter().map(|(x, _)| scale(x)).collect();
    let fc = fcm(&data, &random_memberships(data.len(), seed), m, 1e-6, 1000)?;
    let cluster = |u: &[f64; N_CLUSTERS]| -> usize {
        (0..N_CLUSTERS).fold(0, |best, k| if u[k] > u[best] { k } else { best })
    };
    let train_clusters: Vec<usize> = fc.memberships.iter().map(cluster).collect();
    let new_clusters: Vec<usize> = new
        .iter()
        .map(|(x, _)| cluster(&memberships_of(&scale(x), &fc.centers, m)))
        .collect();
    // Name the clusters: of the six permutations, the one that agrees best on the training
    // drivers (the first of equals).
    let share = |clusters: &[usize], rows: &[([f64; D], Style)], name: &[Style; N_CLUSTERS]| {
        let right = clusters
            .iter()
            .zip(rows)
            .filter(|(&k, (_, truth))| name[k] == *truth)
            .count();
        right as f64 / rows.len().max(1) as f64
    };
    let [a, n, c] = [Style::Aggressive, Style::Normal, Style::Conservative];
    let names = [
        [a, n, c],
        [a, c, n],
        [n, a, c],
        [n, c, a],
        [c, a, n],
        [c, n, a],
    ];
    let mut best = (f64::NEG_INFINITY, names[0]);
    for name in names {
        let s = share(&train_clusters, train, &name);
        if s > best.0 {
            best = (s, name);
        }
    }
    Ok(CeilingScore {
        training_agreement: best.0,
        new_accuracy: share(&new_clusters, new, &best.1),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(x: f64, y: f64, s: Style) -> ([f64; 2], Style) {
        ([x, y], s)
    }

    #[test]
    fn separated_styles_are_found_whatever_the_cluster_order() {
        let mut train = Vec::new();
        let mut new = Vec::new();
        for i in 0..6 {
            let d = 0.01 * i as f64;
            train.push(row(10.0 + d, 1.0, Style::Aggressive));
            train.push(row(5.0 - d, 0.5, Style::Normal));
            train.push(row(0.0 + d, 0.0, Style::Conservative));
        }
        new.push(row(9.0, 0.9, Style::Aggressive));
        new.push(row(5.2, 0.5, Style::Normal));
        new.push(row(0.5, 0.1, Style::Conservative));
        for seed in 1..5 {
            let s = fcm_on_parameters(&train, &new, 2.0, seed).unwrap();
            assert_eq!(s.training_agreement, 1.0);
            assert_eq!(s.new_accuracy, 1.0);
        }
    }

    #[test]
    fn a_driver_among_another_style_is_counted_wrong() {
        let mut train = Vec::new();
        for i in 0..5 {
            let d = 0.01 * i as f64;
            train.push(row(10.0 + d, 0.0, Style::Aggressive));
            train.push(row(5.0 + d, 0.0, Style::Normal));
            train.push(row(0.0 + d, 0.0, Style::Conservative));
        }
        // A "normal" driver who drives like the aggressive ones.
        train.push(row(10.0, 0.0, Style::Normal));
        let new = [row(10.0, 0.0, Style::Normal), row(5.0, 0.0, Style::Normal)];
        let s = fcm_on_parameters(&train, &new, 2.0, 3).unwrap();
        assert!((s.training_agreement - 15.0 / 16.0).abs() < 1e-12, "{s:?}");
        assert_eq!(s.new_accuracy, 0.5);
    }
}

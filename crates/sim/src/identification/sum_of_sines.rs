//! A sum of sines on harmonics of one base period, as used to identify a closed loop.

use serde::Serialize;

/// `f(t) = sum_k a sin(w_k t + phi_k)` with `w_k = n_k 2 pi / T`: every component completes a
/// whole number of cycles in the base period `T`, so a Fourier coefficient over any whole
/// number of base periods separates them exactly.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SumOfSines {
    /// Base period T.
    pub base_period_s: f64,
    /// Harmonic numbers n_k.
    pub harmonics: Vec<u32>,
    /// Amplitude of each component.
    pub amplitude: f64,
    /// Phase of each component (Schroeder phases keep the peak of the sum low).
    pub phases_rad: Vec<f64>,
}

impl SumOfSines {
    /// Components on `harmonics` of `base_period_s`, each of `amplitude`, with Schroeder phases
    /// `phi_k = -pi k (k - 1) / N`.
    pub fn new(base_period_s: f64, harmonics: &[u32], amplitude: f64) -> SumOfSines {
        let n = harmonics.len().max(1) as f64;
        let phases_rad = (0..harmonics.len())
            .map(|k| -std::f64::consts::PI * (k as f64) * (k as f64 - 1.0) / n)
            .collect();
        SumOfSines {
            base_period_s,
            harmonics: harmonics.to_vec(),
            amplitude,
            phases_rad,
        }
    }

    /// The angular frequencies w_k.
    pub fn frequencies_radps(&self) -> Vec<f64> {
        let w0 = std::f64::consts::TAU / self.base_period_s;
        self.harmonics.iter().map(|&n| f64::from(n) * w0).collect()
    }

    /// The value at `time_s`.
    pub fn value_at(&self, time_s: f64) -> f64 {
        let w0 = std::f64::consts::TAU / self.base_period_s;
        self.harmonics
            .iter()
            .zip(&self.phases_rad)
            .map(|(&n, &phi)| (f64::from(n) * w0 * time_s + phi).sin())
            .sum::<f64>()
            * self.amplitude
    }
}

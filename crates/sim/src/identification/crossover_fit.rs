//! Crossover frequency and effective delay from an open-loop describing function.

use serde::Serialize;
use thiserror::Error;

/// McRuer crossover-model figures of a measured open loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CrossoverFit {
    /// Where `|L|` falls through 1 (interpolated linearly in log |L| against log w, which is
    /// exact for the model's `w_c / w`).
    pub crossover_radps: f64,
    /// `tau_e` from the phase at crossover, `arg L(w_c) = -pi/2 - w_c tau_e` (phase interpolated
    /// linearly in w, exact for the model's `-pi/2 - w tau_e`).
    pub effective_delay_s: f64,
    /// Phase margin, `pi + arg L(w_c)`.
    pub phase_margin_rad: f64,
    /// Gain margin, `-20 log10 |L|` where the phase first falls through -180 deg above the
    /// crossover (interpolated as the crossover is); `None` if it does not inside the band.
    /// McRuer's model has `pi / (2 w_c tau_e)` of it; a loop whose `|L|` stays flat above
    /// crossover (too much lead or rate feedback) has little, and weaves.
    pub gain_margin_db: Option<f64>,
}

/// Why no crossover could be read.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum CrossoverFitError {
    /// Fewer than two frequencies, or lengths differ.
    #[error("crossover fit: need at least two frequencies with one response each")]
    TooFewPoints,
    /// A frequency or response is not finite, or the frequencies do not increase.
    #[error("crossover fit: `{0}` must be finite and increasing")]
    BadInput(&'static str),
    /// `|L|` does not fall through 1 between the lowest and highest frequency.
    #[error("crossover fit: |L| does not cross 1 inside the measured band")]
    NoCrossing,
}

/// Reads the crossover of `response` (`(re, im)` of L at each of `frequencies_radps`,
/// increasing). The phase is unwrapped along the frequencies, then placed so that its value at
/// crossover lies in (-3 pi/2, pi/2]: a driver-vehicle loop is often conditionally stable, with
/// its low-frequency phase below -pi (lateral position is a double integral of steering), so
/// the lowest frequency cannot anchor it.
pub fn fit_crossover(
    frequencies_radps: &[f64],
    response: &[(f64, f64)],
) -> Result<CrossoverFit, CrossoverFitError> {
    if frequencies_radps.len() < 2 || frequencies_radps.len() != response.len() {
        return Err(CrossoverFitError::TooFewPoints);
    }
    if frequencies_radps
        .iter()
        .any(|w| !(w.is_finite() && *w > 0.0))
        || frequencies_radps.windows(2).any(|p| p[1] <= p[0])
    {
        return Err(CrossoverFitError::BadInput("frequencies_radps"));
    }
    if response
        .iter()
        .any(|(re, im)| !(re.is_finite() && im.is_finite()))
    {
        return Err(CrossoverFitError::BadInput("response"));
    }
    let mut phase: Vec<f64> = Vec::with_capacity(response.len());
    for &(re, im) in response {
        let raw = im.atan2(re);
        let p = match phase.last() {
            None => raw,
            Some(&prev) => {
                let turns = ((prev - raw) / std::f64::consts::TAU).round();
                raw + turns * std::f64::consts::TAU
            }
        };
        phase.push(p);
    }
    let magnitude: Vec<f64> = response.iter().map(|(re, im)| re.hypot(*im)).collect();
    let k = (0..magnitude.len() - 1)
        .find(|&k| magnitude[k] >= 1.0 && magnitude[k + 1] < 1.0)
        .ok_or(CrossoverFitError::NoCrossing)?;
    let (w0, w1) = (frequencies_radps[k], frequencies_radps[k + 1]);
    let (m0, m1) = (magnitude[k].ln(), magnitude[k + 1].ln());
    let s = m0 / (m0 - m1);
    let wc = (w0.ln() + s * (w1.ln() - w0.ln())).exp();
    let phase_c = phase[k] + (wc - w0) / (w1 - w0) * (phase[k + 1] - phase[k]);
    let tau = std::f64::consts::TAU;
    let shift = -tau * ((phase_c - std::f64::consts::FRAC_PI_2) / tau).ceil();
    let phase_c = phase_c + shift;
    // The first fall of the (equally shifted) phase through -pi above the crossover.
    let below = |j: usize| phase[j] + shift <= -std::f64::consts::PI;
    let gain_margin_db = (k..magnitude.len() - 1)
        .find(|&j| !below(j) && below(j + 1))
        .map(|j| {
            let (p0, p1) = (phase[j] + shift, phase[j + 1] + shift);
            let a = (-std::f64::consts::PI - p0) / (p1 - p0);
            let (w0, w1) = (frequencies_radps[j], frequencies_radps[j + 1]);
            let w = w0 + a * (w1 - w0);
            let (m0, m1) = (magnitude[j].ln(), magnitude[j + 1].ln());
            let m = m0 + (w.ln() - w0.ln()) / (w1.ln() - w0.ln()) * (m1 - m0);
            -20.0 * m / std::f64::consts::LN_10
        });
    Ok(CrossoverFit {
        crossover_radps: wc,
        effective_delay_s: (-std::f64::consts::FRAC_PI_2 - phase_c) / wc,
        phase_margin_rad: std::f64::consts::PI + phase_c,
        gain_margin_db,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// McRuer's model `w_c exp(-j w tau) / (j w)` at `w`.
    fn model(wc: f64, tau: f64, w: f64) -> (f64, f64) {
        let (m, p) = (wc / w, -std::f64::consts::FRAC_PI_2 - w * tau);
        (m * p.cos(), m * p.sin())
    }

    #[test]
    fn recovers_the_crossover_model_exactly() {
        for (wc, tau) in [(3.0, 0.2), (2.2, 0.28), (4.4, 0.12)] {
            let w: Vec<f64> = [0.6, 1.1, 1.7, 2.7, 4.1, 6.3, 9.6].to_vec();
            let l: Vec<(f64, f64)> = w.iter().map(|&w| model(wc, tau, w)).collect();
            let fit = fit_crossover(&w, &l).unwrap();
            assert!((fit.crossover_radps - wc).abs() < 1e-9, "{fit:?}");
            assert!((fit.effective_delay_s - tau).abs() < 1e-9, "{fit:?}");
            let pm = std::f64::consts::FRAC_PI_2 - wc * tau;
            assert!((fit.phase_margin_rad - pm).abs() < 1e-9, "{fit:?}");
            // Phase -180 deg at pi / (2 tau): |L| = 2 w_c tau / pi there.
            let w180 = std::f64::consts::FRAC_PI_2 / tau;
            let gm = -20.0 * (wc / w180).log10();
            match fit.gain_margin_db {
                Some(g) if w180 < 9.6 => assert!((g - gm).abs() < 1e-9, "{fit:?} vs {gm}"),
                None if w180 >= 9.6 => {}
                other => panic!("{other:?}, expected {gm} dB at {w180} rad/s"),
            }
        }
    }

    #[test]
    fn a_conditionally_stable_loop_is_read_at_its_crossover() {
        // The model with an extra -90 deg (times -4j) at the two lowest frequencies only, as a
        // double-integrator position loop has: their phase is below -180 deg, which atan2
        // reports as positive.
        let (wc, tau) = (3.0, 0.2);
        let w = [0.5, 0.8, 1.7, 2.7, 4.1, 6.3];
        let l: Vec<(f64, f64)> = w
            .iter()
            .enumerate()
            .map(|(i, &w)| {
                let (re, im) = model(wc, tau, w);
                if i < 2 {
                    (4.0 * im, -4.0 * re)
                } else {
                    (re, im)
                }
            })
            .collect();
        let fit = fit_crossover(&w, &l).unwrap();
        assert!((fit.crossover_radps - wc).abs() < 1e-9, "{fit:?}");
        assert!((fit.effective_delay_s - tau).abs() < 1e-9, "{fit:?}");
    }

    #[test]
    fn a_loop_that_never_crosses_is_refused() {
        let w = [1.0, 2.0, 3.0];
        let l: Vec<(f64, f64)> = w.iter().map(|&w| model(30.0, 0.01, w)).collect();
        assert_eq!(fit_crossover(&w, &l), Err(CrossoverFitError::NoCrossing));
        assert_eq!(
            fit_crossover(&[1.0], &[(1.0, 0.0)]),
            Err(CrossoverFitError::TooFewPoints)
        );
        assert_eq!(
            fit_crossover(&[2.0, 1.0], &[(1.0, 0.0), (0.5, 0.0)]),
            Err(CrossoverFitError::BadInput("frequencies_radps"))
        );
    }
}

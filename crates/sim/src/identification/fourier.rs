//! The complex Fourier coefficient of a sampled signal at one frequency.

/// `X(w) = (2 / N) sum_n x_n exp(-j w t_n)` over uniformly sampled `signal` (sample `n` at
/// `n * step_s`), as `(re, im)`: for `x = a sin(w t + phi)` over a whole number of cycles it is
/// `a exp(j (phi - pi/2))`. Ratios of two coefficients give a transfer function.
pub fn fourier_coefficient(signal: &[f64], step_s: f64, omega_radps: f64) -> (f64, f64) {
    let (mut re, mut im) = (0.0, 0.0);
    // Rotate a phasor instead of calling sin/cos per sample, renormalized now and then.
    let (c, s) = ((omega_radps * step_s).cos(), -(omega_radps * step_s).sin());
    let (mut pr, mut pi) = (1.0f64, 0.0f64);
    for (n, x) in signal.iter().enumerate() {
        re += x * pr;
        im += x * pi;
        let r = pr * c - pi * s;
        pi = pr * s + pi * c;
        pr = r;
        if n % 1024 == 1023 {
            let m = pr.hypot(pi);
            pr /= m;
            pi /= m;
        }
    }
    let k = 2.0 / signal.len().max(1) as f64;
    (re * k, im * k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sine_over_whole_cycles_gives_its_amplitude_and_phase() {
        let (dt, w, a, phi) = (1e-3, 2.0 * std::f64::consts::PI * 1.25, 0.7, 0.4);
        let x: Vec<f64> = (0..8000)
            .map(|n| a * (w * n as f64 * dt + phi).sin() + 0.3 * (3.0 * w * n as f64 * dt).cos())
            .collect();
        let (re, im) = fourier_coefficient(&x, dt, w);
        assert!((re.hypot(im) - a).abs() < 1e-9);
        assert!((im.atan2(re) - (phi - std::f64::consts::FRAC_PI_2)).abs() < 1e-9);
    }
}

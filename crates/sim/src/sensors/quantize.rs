//! Rounding a value to a sensor's resolution.

/// `value` rounded to the nearest multiple of `step`; `step <= 0` leaves it as it is.
pub fn quantize(value: f64, step: f64) -> f64 {
    if step > 0.0 {
        (value / step).round() * step
    } else {
        value
    }
}

#[cfg(test)]
mod tests {
    use super::quantize;

    #[test]
    fn rounds_to_the_nearest_multiple() {
        assert_eq!(quantize(0.26, 0.1), 0.30000000000000004);
        assert_eq!(quantize(-0.04, 0.1), -0.0);
        assert_eq!(quantize(1.234, 0.0), 1.234);
    }
}

//! Style distributions: stated means, overlap between neighbouring styles, determinism, and
//! the 1:2:1 population with its ground truth.

use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;
use steerfeel_core::Style;
use steerfeel_sim::driver::StyleParams;

fn draws(style: Style, n: usize, seed: u64) -> Vec<StyleParams> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| StyleParams::sample(style, &mut rng))
        .collect()
}

fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len() as f64
}

#[test]
fn tolerance_means_are_the_comfort_anchors() {
    // The comfort anchors in `steerfeel_sim::driver::style_params`'s module doc: 4.5 / 3.0 / 2.0 m/s^2.
    for (style, want) in [
        (Style::Aggressive, 4.5),
        (Style::Normal, 3.0),
        (Style::Conservative, 2.0),
    ] {
        let d = draws(style, 4000, 42);
        let m = mean(
            &d.iter()
                .map(|p| p.lateral_accel_tolerance_mps2)
                .collect::<Vec<_>>(),
        );
        // Standard error of the mean with sd <= 0.6 and n = 4000 is 0.01; clamping at 1.2 m/s^2
        // shifts the conservative mean by far less than that.
        assert!((m - want).abs() < 0.04, "{style:?}: {m}");
        assert!(d.iter().all(|p| p.style == style));
    }
}

#[test]
fn every_parameter_orders_the_styles_on_average() {
    let a = draws(Style::Aggressive, 2000, 1);
    let n = draws(Style::Normal, 2000, 2);
    let c = draws(Style::Conservative, 2000, 3);
    type Field = fn(&StyleParams) -> f64;
    let fields: [(&str, Field, bool); 8] = [
        ("tolerance", |p| p.lateral_accel_tolerance_mps2, true),
        ("straight speed", |p| p.straight_speed_mps, true),
        ("preview", |p| p.preview_time_s, false),
        ("gain", |p| p.steering_gain, true),
        ("reaction", |p| p.reaction_time_s, false),
        ("accel", |p| p.max_accel_mps2, true),
        ("brake", |p| p.max_brake_mps2, true),
        ("noise", |p| p.steering_noise_rad, true),
    ];
    for (name, f, aggressive_higher) in fields {
        let m = |d: &[StyleParams]| mean(&d.iter().map(f).collect::<Vec<_>>());
        let (ma, mn, mc) = (m(&a), m(&n), m(&c));
        if aggressive_higher {
            assert!(ma > mn && mn > mc, "{name}: {ma} {mn} {mc}");
        } else {
            assert!(ma < mn && mn < mc, "{name}: {ma} {mn} {mc}");
        }
    }
}

#[test]
fn neighbouring_styles_overlap() {
    // A real share of each style lies on the far side of its neighbour's mean, so the
    // latent parameters alone do not separate the styles.
    let a = draws(Style::Aggressive, 4000, 7);
    let n = draws(Style::Normal, 4000, 8);
    let c = draws(Style::Conservative, 4000, 9);
    let tol = |d: &[StyleParams]| {
        d.iter()
            .map(|p| p.lateral_accel_tolerance_mps2)
            .collect::<Vec<_>>()
    };
    let share_below = |xs: &[f64], t: f64| xs.iter().filter(|&&x| x < t).count() as f64 / 4000.0;
    let share_above = |xs: &[f64], t: f64| xs.iter().filter(|&&x| x > t).count() as f64 / 4000.0;
    // Aggressive below 3.75 (half-way to normal): P(z < -1.25) = 0.106.
    let p = share_below(&tol(&a), 3.75);
    assert!((0.07..0.15).contains(&p), "{p}");
    // Normal above 3.75: P(z > 1.67) = 0.048; normal below 2.5: P(z < -1.11) = 0.13.
    let p = share_above(&tol(&n), 3.75);
    assert!((0.03..0.07).contains(&p), "{p}");
    let p = share_below(&tol(&n), 2.5);
    assert!((0.10..0.17).contains(&p), "{p}");
    // Conservative above 2.5: P(z > 1.67) = 0.048.
    let p = share_above(&tol(&c), 2.5);
    assert!((0.03..0.07).contains(&p), "{p}");
}

#[test]
fn same_seed_same_parameters() {
    assert_eq!(draws(Style::Normal, 10, 5), draws(Style::Normal, 10, 5));
    assert_ne!(draws(Style::Normal, 10, 5), draws(Style::Normal, 10, 6));
    assert_eq!(
        StyleParams::population(30, 11),
        StyleParams::population(30, 11)
    );
    assert_ne!(
        StyleParams::population(30, 11),
        StyleParams::population(30, 12)
    );
}

#[test]
fn population_is_one_two_one_with_ground_truth() {
    let pop = StyleParams::population(40, 3);
    let count = |s| pop.iter().filter(|p| p.style == s).count();
    assert_eq!(count(Style::Aggressive), 10);
    assert_eq!(count(Style::Normal), 20);
    assert_eq!(count(Style::Conservative), 10);
    // The order is shuffled, not blocked.
    assert!(pop[..10].iter().any(|p| p.style != Style::Aggressive));
    // Recorded style is serialized by name.
    let json = serde_json::to_string(&pop[0]).unwrap();
    assert!(
        json.contains(&format!("\"style\":\"{}\"", pop[0].style.name())),
        "{json}"
    );
    for p in &pop {
        assert!(p.reaction_time_s >= 0.05 && p.reaction_time_s <= 0.25);
        assert!(p.lateral_accel_tolerance_mps2 >= 1.2);
        assert!(p.steering_noise_rad >= 0.0);
    }
}

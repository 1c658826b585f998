//! Every metric on synthetic traces whose answers are known in closed form.

use std::f64::consts::PI;
use steerfeel_sim::driver::DriverContext;
use steerfeel_sim::metrics::{compute, VehicleFootprint, GRAVITY_MPS2};
use steerfeel_sim::scenario::double_lane_change::double_lane_change;
use steerfeel_sim::scenario::on_center::on_center_robot;
use steerfeel_sim::scenario::return_to_center::return_to_center;
use steerfeel_sim::scenario::static_steering::static_steering;
use steerfeel_sim::scenario::{Cone, ScenarioKind};
use steerfeel_sim::trace::Sample;

const G: f64 = GRAVITY_MPS2;

fn blank(t: f64) -> Sample {
    Sample {
        time_s: t,
        target_intensity_mps2: f64::NAN,
        intensity_mps2: f64::NAN,
        intended_torque_nm: f64::NAN,
        target_steering_wheel_angle_rad: f64::NAN,
        ..Sample::default()
    }
}

fn footprint() -> VehicleFootprint {
    VehicleFootprint {
        length_m: 4.6,
        width_m: 1.8,
        cg_to_front_bumper_m: 2.0,
    }
}

/// A weave: angle A sin(wt), ay = s * angle (optionally lagging by `lag_s`), torque =
/// a * ay + b * sign(rate).
fn weave(a_nm_per_mps2: f64, b_nm: f64, s_mps2_per_rad: f64, lag_s: f64) -> Vec<Sample> {
    let f = 0.2;
    let w = 2.0 * PI * f;
    let amp = 0.3;
    (0..3000)
        .map(|i| {
            let t = i as f64 * 0.01;
            let angle = amp * (w * t).sin();
            let rate = amp * w * (w * t).cos();
            let ay = s_mps2_per_rad * amp * (w * (t - lag_s)).sin();
            Sample {
                steering_wheel_angle_rad: angle,
                steering_wheel_rate_radps: rate,
                lateral_accel_mps2: ay,
                torsion_bar_torque_nm: a_nm_per_mps2 * ay + b_nm * rate.signum(),
                ..blank(t)
            }
        })
        .collect()
}

#[test]
fn on_center_loop_gives_gradient_hysteresis_and_zero_crossings() {
    let ctx = DriverContext::paper_defaults();
    let sc = on_center_robot(&ctx, 100.0 / 3.6, 0.2, 0.2 * G).unwrap();
    let (a, b, s) = (1.5, 0.4, 7.0);
    let m = compute(&sc, &weave(a, b, s, 0.0), &footprint()).unwrap();
    let oc = m.on_center.unwrap();
    let close = |x: Option<f64>, want: f64, tol: f64| {
        let x = x.expect("metric missing");
        assert!((x - want).abs() <= tol, "{x} vs {want}");
    };
    close(oc.torque_gradient_0g_nm_per_g, a * G, 1e-9);
    close(oc.hysteresis_torque_nm, 2.0 * b, 1e-9);
    // At +0.1 g both branches average to a * 0.1 g.
    close(oc.torque_at_0p1g_nm, a * 0.1 * G, 1e-6);
    // Torque crosses zero at ay = -+b/a; the metric is that half-width.
    // The sign step of the synthetic loop sits exactly at the turning points, so the crossing
    // is read where the line a*ay +- b passes 0, interpolated between 10 ms samples.
    close(oc.ay_at_zero_torque_mps2, b / a, 0.02 * b / a);
    // ay = s * angle: sensitivity s per rad, in g per 100 deg.
    close(
        oc.steering_sensitivity_g_per_100deg,
        s / G * 100f64.to_radians(),
        1e-9,
    );
    assert!((oc.peak_lateral_accel_mps2 - s * 0.3).abs() < 1e-3);
    assert_eq!(m.kind, "on-center");
}

#[test]
fn on_center_loop_without_hysteresis_has_none() {
    let ctx = DriverContext::paper_defaults();
    let sc = on_center_robot(&ctx, 100.0 / 3.6, 0.2, 0.2 * G).unwrap();
    let m = compute(&sc, &weave(2.0, 0.0, 6.0, 0.0), &footprint()).unwrap();
    let oc = m.on_center.unwrap();
    assert!(oc.hysteresis_torque_nm.unwrap().abs() < 1e-9);
    assert!(oc.ay_at_zero_torque_mps2.unwrap().abs() < 1e-9);
}

#[test]
fn on_center_below_0p1g_leaves_torque_at_0p1g_null() {
    let ctx = DriverContext::paper_defaults();
    let sc = on_center_robot(&ctx, 100.0 / 3.6, 0.2, 0.2 * G).unwrap();
    // Peak ay 0.3 rad * 2 = 0.6 m/s^2 < 0.1 g.
    let m = compute(&sc, &weave(2.0, 0.2, 2.0, 0.0), &footprint()).unwrap();
    assert_eq!(m.on_center.unwrap().torque_at_0p1g_nm, None);
    let json = m.to_json_pretty();
    assert!(json.contains("\"torque_at_0p1g_nm\": null"), "{json}");
}

#[test]
fn static_loop_gives_peak_and_width() {
    let sc = static_steering(0.0).unwrap();
    // Triangle sweep 0 -> +A -> -A -> +A -> 0, torque = k angle + b sign(rate).
    let (k, b, amp) = (3.0, 1.7, 2.0 * PI);
    let mut trace = Vec::new();
    let mut t = 0.0;
    let legs = [(0.0, amp), (amp, -amp), (-amp, amp), (amp, 0.0)];
    for (from, to) in legs {
        let n = 500;
        for i in 0..n {
            let angle = from + (to - from) * i as f64 / n as f64;
            let rate = (to - from).signum();
            trace.push(Sample {
                steering_wheel_angle_rad: angle,
                steering_wheel_rate_radps: rate,
                torsion_bar_torque_nm: k * angle + b * rate,
                ..blank(t)
            });
            t += 0.01;
        }
    }
    let m = compute(&sc, &trace, &footprint()).unwrap();
    let st = m.static_steering.unwrap();
    assert!((st.peak_torque_nm - (k * amp + b)).abs() < 0.05, "{st:?}");
    assert!((st.hysteresis_nm.unwrap() - 2.0 * b).abs() < 1e-6, "{st:?}");
    assert!((st.peak_angle_deg - 360.0).abs() < 1.0);
}

#[test]
fn return_metrics_read_residual_and_overshoot() {
    let sc = return_to_center(35.0 / 3.6, PI / 2.0).unwrap();
    let release = sc.release_time_s().unwrap();
    // Before release: 90 deg. After: exponential decay to -10 deg and back: angle =
    // -10 deg + 100 deg exp(-t/0.5) for 2 s, then a linear return to -2 deg.
    let tau = 0.5;
    let deg = PI / 180.0;
    let trace: Vec<Sample> = (0..1500)
        .map(|i| {
            let t = i as f64 * 0.01;
            let u = t - release;
            let angle = if u <= 0.0 {
                90.0 * deg
            } else if u <= 2.0 {
                -10.0 * deg + 100.0 * deg * (-u / tau).exp()
            } else {
                let a2 = -10.0 * deg + 100.0 * deg * (-2.0 / tau).exp();
                a2 + (-2.0 * deg - a2) * ((u - 2.0) / 2.0).min(1.0)
            };
            Sample {
                steering_wheel_angle_rad: angle,
                ..blank(t)
            }
        })
        .collect();
    let m = compute(&sc, &trace, &footprint()).unwrap();
    let r = m.return_to_center.unwrap();
    let a2 = -10.0 + 100.0 * (-2.0f64 / tau).exp();
    let at3 = a2 + (-2.0 - a2) * 0.5;
    assert!((r.release_angle_deg - 90.0).abs() < 1e-9);
    assert!((r.residual_angle_deg_3s - at3).abs() < 1e-6, "{r:?}");
    assert!((r.returnability_pct - 100.0 * (1.0 - at3 / 90.0)).abs() < 1e-6);
    // The most negative point is at u = 2 s: -a2 past centre.
    assert!((r.overshoot_deg - (-a2)).abs() < 1e-6, "{r:?}");
}

#[test]
fn return_metrics_need_three_seconds_after_release() {
    let sc = return_to_center(35.0 / 3.6, PI / 2.0).unwrap();
    let release = sc.release_time_s().unwrap();
    let trace: Vec<Sample> = (0..((release + 1.0) * 100.0) as usize)
        .map(|i| Sample {
            steering_wheel_angle_rad: 1.0,
            ..blank(i as f64 * 0.01)
        })
        .collect();
    assert!(compute(&sc, &trace, &footprint()).is_err());
}

/// Drives straight along y = `y`, heading +X, from x = -20 to 130 m.
fn straight_run(y: f64) -> Vec<Sample> {
    (0..=150)
        .map(|i| Sample {
            x_m: -20.0 + i as f64,
            y_m: y,
            lateral_accel_mps2: if i == 70 { -3.0 } else { 0.5 },
            torsion_bar_torque_nm: if i == 40 { 4.5 } else { 1.0 },
            ..blank(i as f64 * 0.06)
        })
        .collect()
}

#[test]
fn cone_hits_follow_the_footprint() {
    let mut sc = double_lane_change(60.0 / 3.6, 1.8).unwrap();
    // Two rows of 4 cones each at y = +-1.0 m, x = 0..15.
    sc.cones = (0..4)
        .flat_map(|i| {
            let x = 5.0 * i as f64;
            [Cone { x_m: x, y_m: 1.0 }, Cone { x_m: x, y_m: -1.0 }]
        })
        .collect();
    // Centred, half-width 0.9 < 1.0: no hits.
    let m = compute(&sc, &straight_run(0.0), &footprint()).unwrap();
    let d = m.double_lane_change.unwrap();
    assert_eq!(d.cones_hit, 0);
    assert!((d.max_ay_mps2 - 3.0).abs() < 1e-12);
    assert!((d.max_torque_nm - 4.5).abs() < 1e-12);
    // 0.15 m to the left: the left side at 1.05 m sweeps the whole left row.
    let m = compute(&sc, &straight_run(0.15), &footprint()).unwrap();
    assert_eq!(m.double_lane_change.unwrap().cones_hit, 4);
    // 2.5 m off: entirely outside both rows, no hits.
    let m = compute(&sc, &straight_run(2.5), &footprint()).unwrap();
    assert_eq!(m.double_lane_change.unwrap().cones_hit, 0);
}

#[test]
fn a_yawed_footprint_reaches_further_sideways() {
    use steerfeel_sim::metrics::double_lane_change::footprint_contains;
    let fp = footprint();
    let cone = Cone { x_m: 1.5, y_m: 1.2 };
    // Straight: the left side is at y = 0.9, the cone 0.3 m outside is missed.
    assert!(!footprint_contains(&fp, 0.0, 0.0, 0.0, &cone));
    // Yawed 20 deg left, the cone lies in body coordinates at 1.5 cos + 1.2 sin = 1.82 m
    // along (front at 2.0) and -1.5 sin + 1.2 cos = 0.62 m across (side at 0.9): inside.
    assert!(footprint_contains(&fp, 0.0, 0.0, 20f64.to_radians(), &cone));
    assert!(footprint_contains(
        &fp,
        0.0,
        0.0,
        0.0,
        &Cone {
            x_m: -2.59,
            y_m: 0.89
        }
    ));
    assert!(!footprint_contains(
        &fp,
        0.0,
        0.0,
        0.0,
        &Cone {
            x_m: -2.61,
            y_m: 0.0
        }
    ));
}

#[test]
fn tracking_is_rms_and_normalised_by_peak_target() {
    let sc = static_steering(0.0).unwrap();
    let mut trace: Vec<Sample> = (0..400)
        .map(|i| {
            let t = i as f64 * 0.1;
            let target = 2.0 * (0.5 * t).sin();
            Sample {
                target_intensity_mps2: target,
                intensity_mps2: target + if i % 2 == 0 { 0.3 } else { -0.3 },
                ..blank(t)
            }
        })
        .collect();
    let m = compute(&sc, &trace, &footprint()).unwrap();
    let tr = m.tracking.unwrap();
    assert!((tr.ay_tracking_rms_mps2 - 0.3).abs() < 1e-12);
    let peak = trace
        .iter()
        .fold(0.0f64, |p, s| p.max(s.target_intensity_mps2.abs()));
    assert!((tr.ay_tracking_nrmse.unwrap() - 0.3 / peak).abs() < 1e-12);
    // Without a target: no tracking section at all.
    for s in &mut trace {
        s.target_intensity_mps2 = f64::NAN;
    }
    let m = compute(&sc, &trace, &footprint()).unwrap();
    assert!(m.tracking.is_none());
    assert!(!m.to_json_pretty().contains("ay_tracking"));
}

#[test]
fn json_is_flat_with_unit_suffixed_keys() {
    let ctx = DriverContext::paper_defaults();
    let sc = on_center_robot(&ctx, 100.0 / 3.6, 0.2, 0.2 * G).unwrap();
    assert_eq!(sc.kind, ScenarioKind::OnCenter);
    let m = compute(&sc, &weave(1.5, 0.4, 7.0, 0.1), &footprint()).unwrap();
    let v: serde_json::Value = serde_json::from_str(&m.to_json_pretty()).unwrap();
    let obj = v.as_object().unwrap();
    for key in [
        "torque_gradient_0g_nm_per_g",
        "torque_at_0p1g_nm",
        "hysteresis_torque_nm",
        "steering_sensitivity_g_per_100deg",
        "ay_at_zero_torque_mps2",
    ] {
        assert!(obj.contains_key(key), "missing {key}");
    }
    let units = [
        "_nm",
        "_nm_per_g",
        "_g_per_100deg",
        "_mps2",
        "_s",
        "_deg",
        "_pct",
        "_m",
        "_mps",
    ];
    for key in obj.keys() {
        if key == "scenario" || key == "kind" || key == "cones_hit" || key == "ay_tracking_nrmse" {
            continue;
        }
        assert!(
            units.iter().any(|u| key.ends_with(u)),
            "key without unit: {key}"
        );
    }
}

#[test]
fn empty_window_and_bad_footprint_are_errors() {
    let sc = static_steering(0.0).unwrap();
    assert!(compute(&sc, &[], &footprint()).is_err());
    let dlc = double_lane_change(60.0 / 3.6, 1.8).unwrap();
    let bad = VehicleFootprint {
        width_m: f64::NAN,
        ..footprint()
    };
    let e = compute(&dlc, &straight_run(0.0), &bad).unwrap_err();
    assert!(e.to_string().contains("width_m"), "{e}");
}

mod felt_torque {
    use std::f64::consts::PI;
    use steerfeel_sim::metrics::felt_torque::{
        FeltTorqueMeter, FeltTorqueMetrics, RIPPLE_CORNER_HZ, RIPPLE_SETTLE_S,
    };

    const DT_S: f64 = 0.001;

    /// Feeds `steps` 1 ms samples of (torsion-bar torque, assist torque) at t = i dt.
    fn meter(steps: usize, f: impl Fn(f64) -> (f64, f64)) -> FeltTorqueMetrics {
        let mut m = FeltTorqueMeter::new(DT_S);
        for i in 0..=steps {
            let t = i as f64 * DT_S;
            let (tb, assist) = f(t);
            m.record(t, tb, assist);
        }
        m.metrics()
    }

    /// Gain of the bilinear, pre-warped second-order Butterworth high-pass at `f_hz`: the analog
    /// gain r^2 / sqrt(1 + r^4) at the warped frequency ratio r = tan(pi f dt) / tan(pi f_c dt).
    fn high_pass_gain(f_hz: f64) -> f64 {
        let r = (PI * f_hz * DT_S).tan() / (PI * RIPPLE_CORNER_HZ * DT_S).tan();
        r * r / (1.0 + r.powi(4)).sqrt()
    }

    #[test]
    fn ripple_of_a_sine_is_its_rms_times_the_filter_gain() {
        // 5 s: the window after 0.5 s holds whole periods of every frequency below.
        for (f_hz, amp) in [(50.0, 0.8), (26.0, 2.0), (10.0, 1.0), (2.0, 3.0)] {
            let m = meter(5000, |t| (amp * (2.0 * PI * f_hz * t).sin(), 0.0));
            let want = amp / 2f64.sqrt() * high_pass_gain(f_hz);
            // The filter's start transient (time constant 1/(sqrt2 pi f_c) = 23 ms) is over long
            // before the 0.5 s window starts; what is left is the sampled sine's exact RMS.
            assert!(
                (m.torque_ripple_rms_nm - want).abs() < 2e-3 * want,
                "{f_hz} Hz: {} vs {want}",
                m.torque_ripple_rms_nm
            );
        }
        // At the corner the gain is 1/sqrt2 by construction.
        assert!((high_pass_gain(RIPPLE_CORNER_HZ) - 0.5f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn ripple_ignores_steering_and_a_constant_but_sees_buzz_on_top() {
        // A 0.2 Hz weave of 2 Nm on a 1 Nm offset: gain (0.02)^2, so below 1 mNm.
        let weave = |t: f64| 1.0 + 2.0 * (2.0 * PI * 0.2 * t).sin();
        let m = meter(10_000, |t| (weave(t), 0.0));
        assert!(m.torque_ripple_rms_nm < 1e-3, "{}", m.torque_ripple_rms_nm);
        // The same weave with a 0.1 Nm, 40 Hz buzz: the ripple is the buzz's filtered RMS.
        let m = meter(10_000, |t| {
            (weave(t) + 0.1 * (2.0 * PI * 40.0 * t).sin(), 0.0)
        });
        let want = 0.1 / 2f64.sqrt() * high_pass_gain(40.0);
        assert!((m.torque_ripple_rms_nm - want).abs() < 0.01 * want);
        // Buzz only before the settle time does not count.
        let m = meter(5000, |t| {
            let buzz = if t < RIPPLE_SETTLE_S - 0.2 { 1.0 } else { 0.0 };
            (buzz * (2.0 * PI * 40.0 * t).sin(), 0.0)
        });
        assert!(m.torque_ripple_rms_nm < 1e-3, "{}", m.torque_ripple_rms_nm);
    }

    #[test]
    fn assist_rate_and_peak_torque() {
        // A 300 Nm/s ramp to 3 Nm, a 2 Nm step at 2 s, and a 0.25 Hz torque of 3 Nm amplitude
        // that peaks exactly on a sample (t = 1 s).
        let m = meter(4000, |t| {
            let ramp = (300.0 * t).min(3.0);
            let step = if t >= 2.0 { 2.0 } else { 0.0 };
            (3.0 * (2.0 * PI * 0.25 * t).sin(), ramp + step)
        });
        assert!((m.assist_rate_max_nm_per_s - 2.0 / DT_S).abs() < 1e-6);
        assert!((m.peak_driver_torque_nm - 3.0).abs() < 1e-12);
        let m = meter(4000, |t| (-1.5, (300.0 * t).min(3.0)));
        assert!((m.assist_rate_max_nm_per_s - 300.0).abs() < 1e-6);
        assert_eq!(m.peak_driver_torque_nm, 1.5);
        assert!(
            m.torque_ripple_rms_nm.abs() < 1e-12,
            "constant torque: {}",
            m.torque_ripple_rms_nm
        );
    }

    /// The split's parts sum to the step's error exactly, and a part that is not finite gives no
    /// parts (never a NaN in the metrics).
    #[test]
    fn feel_error_parts_sum_to_the_error() {
        use steerfeel_sim::metrics::target_feel::{FeelErrorParts, Prescription};
        let p = Prescription {
            map_nm: 2.5,
            hysteresis_nm: 0.4,
        };
        let parts = FeelErrorParts::of(4.0, 3.1, 2.8, &p).expect("finite");
        assert!(
            (parts.sum_nm() - (4.0 - p.total_nm())).abs() < 1e-15,
            "{parts:?}"
        );
        assert!((parts.intended_nm - 0.5).abs() < 1e-12, "{parts:?}");
        assert!((parts.rendering_nm - 0.3).abs() < 1e-12, "{parts:?}");
        assert!((parts.tracking_nm - 0.3).abs() < 1e-12, "{parts:?}");
        assert_eq!(FeelErrorParts::of(4.0, f64::NAN, 2.8, &p), None);
    }

    /// Each part's RMS over the error's steps; no split when some counted step had none (it
    /// would not explain the error), and none for a meter that never saw a target feel.
    #[test]
    fn feel_error_split_covers_the_same_steps_as_the_error() {
        use steerfeel_sim::metrics::target_feel::{FeelErrorParts, Prescription};
        let p = Prescription {
            map_nm: 1.0,
            hysteresis_nm: 0.0,
        };
        let run = |gap: bool| {
            let mut m = FeltTorqueMeter::new(DT_S);
            // 1 500 counted steps (from 0.5 s), as many of each sign.
            for i in 0..2000 {
                let t = i as f64 * DT_S;
                // Alternating signs: rendering +-0.3, tracking 0.1, intended 0.
                let s = if i % 2 == 0 { 1.0 } else { -1.0 };
                let target_map = 1.1;
                let intended = target_map + 0.3 * s;
                let tb = intended;
                let parts = if gap && i == 1500 {
                    None
                } else {
                    FeelErrorParts::of(tb, intended, target_map, &p)
                };
                m.record(t, tb, 0.0);
                m.record_feel(t, tb, Some(p.total_nm()), parts);
            }
            m.metrics()
        };
        let m = run(false);
        let split = m.feel_error_split.expect("every step had its parts");
        assert!(split.intended_rms_nm.abs() < 1e-12, "{split:?}");
        assert!((split.rendering_rms_nm - 0.3).abs() < 1e-12, "{split:?}");
        assert!((split.tracking_rms_nm - 0.1).abs() < 1e-12, "{split:?}");
        let e = m.feel_torque_error_rms_nm.expect("a target feel was seen");
        // Error 0.1 +- 0.3 alternating: RMS sqrt(0.1^2 + 0.3^2).
        assert!((e - (0.1f64.powi(2) + 0.09).sqrt()).abs() < 1e-12, "{e}");
        assert_eq!(run(true).feel_error_split, None);
        let mut none = FeltTorqueMeter::new(DT_S);
        none.record(0.0, 1.0, 0.0);
        assert_eq!(none.metrics().feel_error_split, None);
    }
}

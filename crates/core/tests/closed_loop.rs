//! Closed-loop tests of `step` against a plant written here, independently of the controller's own
//! model code: column EPS (steering wheel, torsion bar, column with Coulomb friction, 1 ms motor lag,
//! +-81 Nm), a single-track vehicle with tanh-saturating tires, aligning torque from a pneumatic
//! trail that collapses toward sliding, and jacking. Parameters are docs/plant-contract.md's `paper` vehicle.

use steerfeel_core::feel_map::{feel_point, intensity_for_torque, map_of};
use steerfeel_core::{
    step, Calibration, ControllerConfig, ControllerState, Status, StepInput, Style,
};

const G: f64 = 9.81;

#[derive(Clone, Copy)]
struct Plant {
    mu: f64,
    vx: f64,
    th_sw: f64,
    w_sw: f64,
    th_c: f64,
    w_c: f64,
    t_assist: f64,
    vy: f64,
    r: f64,
}

/// What the driver does to the wheel this instant.
#[derive(Clone, Copy)]
enum Hand {
    Off,
    /// Pure torque, Nm (hands as a torque source).
    Torque(f64),
    /// Holding at an angle with an arm stiffness and damping.
    Hold {
        angle_rad: f64,
    },
}

struct Measured {
    a_y: f64,
}

impl Plant {
    fn new(speed_mps: f64, mu: f64) -> Self {
        Self {
            mu,
            vx: speed_mps,
            th_sw: 0.0,
            w_sw: 0.0,
            th_c: 0.0,
            w_c: 0.0,
            t_assist: 0.0,
            vy: 0.0,
            r: 0.0,
        }
    }

    fn torsion_bar(&self) -> f64 {
        143.0 * (self.th_sw - self.th_c) + 0.05 * (self.w_sw - self.w_c)
    }

    fn tire(&self, c: f64, fz: f64, alpha: f64) -> f64 {
        let fmax = self.mu * fz;
        fmax * (c * alpha / fmax).tanh()
    }

    /// Advances by `h` with the assist command `cmd` held; returns a_y.
    fn advance(&mut self, h: f64, cmd: f64, hand: Hand) -> Measured {
        let (m, lf, lr, iz, cf, cr, is) = (1800.0, 1.02, 1.68, 1536.7, 68_000.0, 64_000.0, 16.0);
        let l = lf + lr;
        let fzf = m * G * lr / l;
        let fzr = m * G * lf / l;
        let delta = self.th_c / is;
        let af = delta - (self.vy + lf * self.r) / self.vx;
        let ar = -(self.vy - lr * self.r) / self.vx;
        let fyf = self.tire(cf, fzf, af);
        let fyr = self.tire(cr, fzr, ar);
        let a_slide = 3.0 * self.mu * fzf / cf;
        let tp = 0.04 * (1.0 - af.abs() / a_slide).max(0.0);
        let m_king = -fyf * (tp + 0.02) - fzf * 0.008 * delta.sin();
        let t_tb = self.torsion_bar();
        let t_hand = match hand {
            Hand::Off => 0.0,
            Hand::Torque(t) => t,
            Hand::Hold { angle_rad } => 40.0 * (angle_rad - self.th_sw) - 1.0 * self.w_sw,
        };
        let j_sw = match hand {
            Hand::Off => 0.04,
            _ => 0.04 + 0.05,
        };
        let c_sw = match hand {
            Hand::Off => 0.02,
            _ => 0.02 + 0.5,
        };
        let dw_sw = (t_hand - t_tb - c_sw * self.w_sw) / j_sw;
        let fric = 1.0 * (self.w_c / 0.02).tanh();
        let jc = 0.005 + 4.5e-4 * 324.0 + 2.0 * 1.2 / 256.0;
        let dw_c = (t_tb + self.t_assist - fric - 0.6 * self.w_c + m_king / is) / jc;
        let a_y = (fyf * delta.cos() + fyr) / m;
        let dvy = a_y - self.vx * self.r;
        let dr = (lf * fyf * delta.cos() - lr * fyr) / iz;
        let target = cmd.clamp(-81.0, 81.0);
        // Semi-implicit Euler: velocities first, then positions with the new velocities.
        self.w_sw += h * dw_sw;
        self.w_c += h * dw_c;
        self.th_sw += h * self.w_sw;
        self.th_c += h * self.w_c;
        self.vy += h * dvy;
        self.r += h * dr;
        self.t_assist += (target - self.t_assist) * (1.0 - (-h / 0.001f64).exp());
        Measured { a_y }
    }
}

struct Log {
    t: Vec<f64>,
    angle: Vec<f64>,
    a_y: Vec<f64>,
    target: Vec<f64>,
    torque: Vec<f64>,
    assist: Vec<f64>,
    vehicle_i: Vec<f64>,
    friction: Vec<f64>,
    conventional: Vec<f64>,
}

/// Runs `seconds` of closed loop; `hand(t, plant)` is the driver.
fn run(
    config: &ControllerConfig,
    style: Style,
    plant: &mut Plant,
    seconds: f64,
    hand: impl Fn(f64) -> Hand,
) -> Log {
    let mut state = ControllerState::with_style(config, style);
    let dt = config.dt_s();
    let sub = 10;
    let h = dt / sub as f64;
    let mut log = Log {
        t: vec![],
        angle: vec![],
        a_y: vec![],
        target: vec![],
        torque: vec![],
        assist: vec![],
        vehicle_i: vec![],
        friction: vec![],
        conventional: vec![],
    };
    let mut a_y = 0.0;
    let n = (seconds / dt) as usize;
    for k in 0..n {
        let t = k as f64 * dt;
        let input = StepInput {
            torsion_bar_torque_nm: plant.torsion_bar(),
            steering_wheel_angle_rad: plant.th_sw,
            column_angle_rad: plant.th_c,
            steering_wheel_rate_radps: plant.w_sw,
            speed_mps: plant.vx,
            lateral_accel_mps2: a_y,
            yaw_rate_radps: plant.r,
            style,
        };
        let out = step(config, &mut state, &input);
        assert!(
            !matches!(out.status, Status::Fault(_)),
            "fault at {t}: {:?}",
            out.status
        );
        assert!(out.assist_torque_nm.is_finite());
        let cmd = out.assist_torque_nm;
        log.t.push(t);
        log.angle.push(plant.th_sw);
        log.a_y.push(a_y);
        log.target.push(out.target_intensity_mps2);
        log.torque.push(input.torsion_bar_torque_nm);
        log.assist.push(out.assist_torque_nm);
        log.vehicle_i.push(out.vehicle_i_mps2);
        log.friction.push(out.friction_torque_nm);
        log.conventional.push(out.conventional_weight);
        for _ in 0..sub {
            a_y = plant.advance(h, cmd, hand(t)).a_y;
        }
    }
    log
}

fn config() -> ControllerConfig {
    config_of(&Calibration::default())
}

fn config_of(calibration: &Calibration) -> ControllerConfig {
    match steerfeel_core::ControllerConfig::new(calibration, 0.001) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    }
}

/// The vehicle loop's integrator stays under 0.5 m/s^2 from sample `windup_from` on, and the wheel
/// angle moves over less than 3 deg from sample `settled_from` on.
fn assert_settled_without_windup(log: &Log, windup_from: usize, settled_from: usize) {
    for i in &log.vehicle_i[windup_from..] {
        assert!(i.abs() < 0.5, "vehicle-loop integrator wound up: {i}");
    }
    let (lo, hi) = log.angle[settled_from..]
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
    assert!(
        hi - lo < 3f64.to_radians(),
        "angle oscillates over {} deg",
        (hi - lo).to_degrees()
    );
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Steady cornering under a held torque: the achieved a_y matches the style's map (the map's
/// inverse at the achieved a_y, plus the friction the driver pushes through while winding up).
fn steady_ay(style: Style, speed_mps: f64, torque_nm: f64) -> (f64, f64, f64) {
    let cfg = config();
    let mut p = Plant::new(speed_mps, 1.0);
    let log = run(&cfg, style, &mut p, 6.0, |t| {
        Hand::Torque(torque_nm * (t / 1.5).min(1.0))
    });
    let tail = log.t.len() - 1000;
    (
        mean(&log.a_y[tail..]),
        mean(&log.target[tail..]),
        mean(&log.friction[tail..]),
    )
}

#[test]
fn steady_cornering_tracks_the_feel_map_for_every_style() {
    let cal = Calibration::default();
    let v = 80.0 / 3.6;
    for style in Style::ALL {
        let (ay, target, friction) = steady_ay(style, v, 2.5);
        // The controller's own target is reached...
        assert!(
            (ay - target).abs() < 0.05 * target.abs() + 0.02,
            "{style:?}: a_y {ay} target {target}"
        );
        // ...the achieved a_y lies inside the style map's hysteresis band at the held torque
        // (friction envelope 0.5 Nm at speed)...
        let p = feel_point(&cal.feel.speed_breakpoints_mps, map_of(&cal.feel, style), v);
        let (lo, hi) = (
            intensity_for_torque(&p, 2.5 - 0.5),
            intensity_for_torque(&p, 2.5 + 0.5),
        );
        assert!(
            ay >= 0.98 * lo && ay <= 1.02 * hi,
            "{style:?}: a_y {ay} outside [{lo}, {hi}]"
        );
        // ...and on the map at the held torque minus the friction the hysteresis reports.
        assert!(friction.abs() <= 0.5 + 1e-9);
        let expect = intensity_for_torque(&p, 2.5 - friction);
        assert!(
            (ay - expect).abs() < 0.03 * expect,
            "{style:?}: a_y {ay} map {expect}"
        );
    }
}

#[test]
fn measured_torque_gradients_differ_by_style_as_the_presets_say() {
    // Gradient between 2 and 3 Nm held torque, in Nm/g. The friction state at rest depends on the
    // path the wheel took (how far it relaxed toward the envelope), so the torque is taken net of
    // the friction the hysteresis reports: the slope of the map the driver steers along.
    let v = 100.0 / 3.6;
    let cal = Calibration::default();
    // (measured slope, the map's own slope between the same net torques), Nm/g.
    let grad = |s| {
        let (a1, _, f1) = steady_ay(s, v, 2.0);
        let (a2, _, f2) = steady_ay(s, v, 3.0);
        let (t1, t2) = (2.0 - f1, 3.0 - f2);
        let p = feel_point(&cal.feel.speed_breakpoints_mps, map_of(&cal.feel, s), v);
        let design = (t2 - t1) / (intensity_for_torque(&p, t2) - intensity_for_torque(&p, t1)) * G;
        ((t2 - t1) / (a2 - a1) * G, design)
    };
    let (a, n, c) = (
        grad(Style::Aggressive),
        grad(Style::Normal),
        grad(Style::Conservative),
    );
    let (ga, gn, gc) = (a.0, n.0, c.0);
    eprintln!(
        "gradients at 100 km/h, Nm/g: aggressive {ga:.2} normal {gn:.2} conservative {gc:.2}"
    );
    // Design criterion: neighbouring styles at least 20 % apart, so a driver feels the difference
    // (measured: 27.13 / 19.20 = 1.41 and 19.20 / 13.33 = 1.44).
    assert!(
        ga > 1.2 * gn && gn > 1.2 * gc,
        "aggressive {ga} normal {gn} conservative {gc}"
    );
    // Design criterion: each style steers along the slope its feel map is designed for between
    // the same net torques, within 5 % (at 0 g the presets' 27 / 19 / 13 Nm/g at 100 km/h; the
    // normal and conservative maps soften above center, the tanh saturation stiffens all three a
    // little). Measured with linear maps: 27.13, 19.20, 13.33 Nm/g (0.5 %, 1.1 %, 2.5 % above
    // the 0 g gradient).
    for (style, (measured, design)) in [
        (Style::Aggressive, a),
        (Style::Normal, n),
        (Style::Conservative, c),
    ] {
        eprintln!("{style:?}: {measured:.2} Nm/g, the map's slope {design:.2}");
        assert!(
            (measured / design - 1.0).abs() < 0.05,
            "{style:?}: {measured} Nm/g, designed for {design}"
        );
    }
}

#[test]
fn on_center_sine_tracks_target_intensity() {
    // 0.2 Hz torque sine, +-2.2 Nm, at 100 km/h: nrmse = rms(a_y - target) / peak target.
    let cfg = config();
    let v = 100.0 / 3.6;
    let cal = Calibration::default();
    for style in Style::ALL {
        // Amplitude for about 0.2 g on this style's map, plus the friction envelope.
        let fp = feel_point(&cal.feel.speed_breakpoints_mps, map_of(&cal.feel, style), v);
        let amp = fp.deadband_nm + 0.5 + 0.2 * G * fp.gradient_nm_per_mps2;
        let mut p = Plant::new(v, 1.0);
        let log = run(&cfg, style, &mut p, 12.0, |t| {
            Hand::Torque(amp * (2.0 * std::f64::consts::PI * 0.2 * t).sin())
        });
        let start = 2000;
        let err: f64 = log.a_y[start..]
            .iter()
            .zip(&log.target[start..])
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            / (log.t.len() - start) as f64;
        let peak = log.target[start..]
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let nrmse = err.sqrt() / peak;
        assert!(peak > 1.0, "{style:?} peak {peak}");
        assert!(nrmse <= 0.10, "{style:?}: nrmse {nrmse}");
    }
}

#[test]
fn released_from_90_deg_at_35_kph_returns_within_10_deg_in_3_s_with_little_overshoot() {
    let cfg = config();
    let mut p = Plant::new(35.0 / 3.6, 1.0);
    let theta0 = 90f64.to_radians();
    let release = 4.0;
    let log = run(&cfg, Style::Normal, &mut p, release + 4.0, |t| {
        if t < release {
            Hand::Hold {
                angle_rad: theta0 * (t / 1.5).min(1.0),
            }
        } else {
            Hand::Off
        }
    });
    let k_rel = (release / 0.001) as usize;
    assert!(
        (log.angle[k_rel] - theta0).abs() < 10f64.to_radians(),
        "held at {} deg",
        log.angle[k_rel].to_degrees()
    );
    let k3 = k_rel + 3000;
    assert!(
        log.angle[k3].abs() < 10f64.to_radians(),
        "after 3 s: {} deg",
        log.angle[k3].to_degrees()
    );
    let overshoot = log.angle[k_rel..].iter().fold(0.0f64, |m, x| m.max(-x));
    assert!(
        overshoot <= 5f64.to_radians(),
        "overshoot {} deg",
        overshoot.to_degrees()
    );
    // No torque step at release: the assist changes by at most the rate limit per ms.
    for w in log.assist.windows(2) {
        assert!((w[1] - w[0]).abs() <= 4.0 + 1e-9);
    }
}

#[test]
fn hands_off_at_speed_settles_without_sustained_oscillation() {
    let cfg = config();
    let mut p = Plant::new(100.0 / 3.6, 1.0);
    p.th_sw = 0.15;
    p.th_c = 0.15;
    let log = run(&cfg, Style::Normal, &mut p, 6.0, |_| Hand::Off);
    let tail = &log.angle[4000..];
    let amp = tail.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(amp < 1f64.to_radians(), "residual {} deg", amp.to_degrees());
}

#[test]
fn snowy_road_does_not_wind_up_or_oscillate() {
    // mu 0.3 at 80 km/h and 10 Nm held: the map asks for more than ~2.9 m/s^2 of grip. This is
    // the personalized law's own anti-windup, so the grip-limit handover is off: with it, the
    // conventional assist passes the collapsed rack load to the hand, and a hand that is a pure
    // torque source (no stiffness, unlike an arm) winds the wheel to the lock, as it would on any
    // conventional EPS (`the_grip_limit_hands_over_to_a_conventional_assist` below).
    let mut calibration = Calibration::default();
    calibration.grip_limit.enabled = false;
    let cfg = config_of(&calibration);
    let mut p = Plant::new(80.0 / 3.6, 0.3);
    let log = run(&cfg, Style::Normal, &mut p, 8.0, |t| {
        Hand::Torque(10.0 * (t / 1.0).min(1.0))
    });
    let tail = log.t.len() - 3000;
    let target = mean(&log.target[tail..]);
    assert!(
        target > 0.3 * G * 1.3,
        "target {target} must exceed grip for this test"
    );
    assert_settled_without_windup(&log, tail, tail);
    for a in &log.assist {
        assert!(a.abs() <= 81.0);
    }
}

/// The normal style at 80 km/h on mu 0.3 under `hand` for `seconds`, with the grip-limit handover
/// off and on (the default).
fn without_and_with_handover(seconds: f64, hand: impl Fn(f64) -> Hand + Copy) -> (Log, Log) {
    let mut calibration = Calibration::default();
    calibration.grip_limit.enabled = false;
    let [without, with] = [config_of(&calibration), config()].map(|cfg| {
        run(
            &cfg,
            Style::Normal,
            &mut Plant::new(80.0 / 3.6, 0.3),
            seconds,
            hand,
        )
    });
    (without, with)
}

/// Held by an arm (40 Nm/rad about 150 deg) at 80 km/h on mu 0.3: far beyond grip. Without the
/// grip-limit handover the position loop holds the wheel where the map puts it and the assist
/// opposes the arm; with it (the default) the output is the conventional assist, which never
/// opposes the driver's torque beyond its damping, the wheel settles where the arm and the rack's
/// collapsed load balance, and nothing winds up, oscillates or faults.
#[test]
fn the_grip_limit_hands_over_to_a_conventional_assist() {
    let hold = |t: f64| Hand::Hold {
        angle_rad: 150f64.to_radians() * (t / 1.0).min(1.0),
    };
    let opposing = |log: &Log| {
        log.torque
            .iter()
            .zip(&log.assist)
            .fold(
                0.0f64,
                |m, (t, a)| if t * a < 0.0 { m.max(a.abs()) } else { m },
            )
    };
    let (without, log) = without_and_with_handover(6.0, hold);
    let tail = log.t.len() - 3000;
    eprintln!(
        "assist opposing the driver: {:.2} Nm without the handover, {:.2} Nm with it; peak driver torque {:.2} / {:.2} Nm",
        opposing(&without),
        opposing(&log),
        without.torque.iter().fold(0.0f64, |m, x| m.max(x.abs())),
        log.torque.iter().fold(0.0f64, |m, x| m.max(x.abs())),
    );
    assert!(
        log.conventional[tail..].iter().all(|w| *w == 1.0),
        "handed over for the last 3 s"
    );
    let peak_ay = log.a_y.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(peak_ay < 0.3 * G * 1.05, "beyond grip: a_y {peak_ay}");
    assert_settled_without_windup(&log, 0, tail);
    // Handed over, the assist opposes the driver only through its damping (0.12 Nm s/rad at
    // 80 km/h) and the transition; take the last 3 s.
    let late = log.torque[tail..]
        .iter()
        .zip(&log.assist[tail..])
        .fold(
            0.0f64,
            |m, (t, a)| if t * a < 0.0 { m.max(a.abs()) } else { m },
        );
    assert!(late < 0.5, "assist opposes the driver by {late} Nm");
}

/// Issue 10, item 4: near the grip limit the feel tells the driver that grip is fading. An arm
/// (40 Nm/rad) winds its target slowly from 0 to 150 deg at 80 km/h on mu 0.3; the torsion-bar
/// torque the driver feels, smoothed over 0.2 s, peaks and then falls while the lateral
/// acceleration stays at the road's limit, as the aligning torque does (the rack load collapses
/// with the pneumatic trail). Without the grip-limit handover the position loop keeps the feel on
/// the map and the torque only rises (27.8 Nm at the end of the ramp, against a peak of 7.4 Nm
/// falling to 2.8 Nm with it).
#[test]
fn the_felt_torque_drops_past_the_grip_limit() {
    let ramp = |t: f64| Hand::Hold {
        angle_rad: 150f64.to_radians() * (t / 8.0).min(1.0),
    };
    let smoothed = |x: &[f64]| -> Vec<f64> {
        let w = 200;
        (0..x.len())
            .map(|k| {
                let lo = k.saturating_sub(w);
                x[lo..=k].iter().sum::<f64>() / (k + 1 - lo) as f64
            })
            .collect()
    };
    let drop_after_peak = |log: &Log| {
        let t = smoothed(&log.torque);
        let (k_peak, peak) = t.iter().enumerate().fold((0, 0.0f64), |(kb, b), (k, x)| {
            if x.abs() > b {
                (k, x.abs())
            } else {
                (kb, b)
            }
        });
        let end = t[t.len() - 1].abs();
        (log.t[k_peak], peak, end)
    };
    let (without, log) = without_and_with_handover(9.0, ramp);
    let (t0, p0, e0) = drop_after_peak(&without);
    let (t1, p1, e1) = drop_after_peak(&log);
    eprintln!(
        "felt torque without the handover: peak {p0:.2} Nm at {t0:.2} s, {e0:.2} Nm at the end; with it: peak {p1:.2} Nm at {t1:.2} s, {e1:.2} Nm at the end"
    );
    let peak_ay = log.a_y.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(peak_ay < 0.3 * G * 1.05, "beyond grip: a_y {peak_ay}");
    let ay_at_peak = log.a_y[(t1 / 0.001) as usize].abs();
    eprintln!("a_y at the torque peak {ay_at_peak:.2} m/s^2, largest {peak_ay:.2} m/s^2");
    // The torque peaks near the limit (the lateral acceleration within 20 % of its largest) and
    // then falls by at least 20 % (assumed: twice a 10 % just-noticeable difference of torque)
    // while the arm still winds on; without the handover it does neither.
    assert!(
        ay_at_peak > 0.8 * peak_ay,
        "torque peaked at {ay_at_peak} m/s^2"
    );
    assert!(
        t1 < 7.0 && e1 < 0.8 * p1,
        "with the handover: peak {p1} at {t1} s, end {e1}"
    );
    assert!(
        e0 > 0.8 * p0,
        "without it the torque keeps rising: peak {p0}, end {e0}"
    );
}

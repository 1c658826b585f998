//! Limit behaviour with load transfer and combined slip: a slow ramp steer at constant speed on
//! mu 1.0, 0.5 and 0.3. The peak lateral acceleration is checked against a quasi-static limit
//! derived here independently of the simulator (loads, load sensitivity, two-coefficient brush
//! tires, friction circle, force and yaw balance; `docs/plant.md`), and the tires' aligning torque
//! must peak before the front lateral force.

use steerfeel_core::SingleTrack;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::{Plant, PlantConfig, PlantInput};
use steerfeel_sim::vehicle::{RoadSurface, TireForceModel, VehicleParams, GRAVITY_MPS2};

const DT_S: f64 = 0.001;
const SPEED_MPS: f64 = 80.0 / 3.6;
/// Steering-wheel ramp rate: slow enough to be quasi-static (the yaw and load-transfer lags are
/// about 0.1-0.2 s; a_y moves by under 1 % of its peak in that time near the peak).
const RAMP_RATE_RADPS: f64 = 10.0 * std::f64::consts::PI / 180.0;
/// Ramp to 500 deg at the wheel (31 deg at the road wheel, inside the 35 deg lock).
const RAMP_END_RAD: f64 = 500.0 * std::f64::consts::PI / 180.0;
/// Band around the quasi-static limit: what the ramp's own dynamics and the cruise controller's
/// speed error leave (the limit uses the measured kinematics at the peak, see `predicted_peak`).
const PEAK_BAND: f64 = 0.02;

/// The realistic tires without their relaxation: the limit is quasi-static, and the tire lag
/// (checked by the sine-steer tests) only moves where along the flat top of the ramp the largest
/// sample falls. `relaxation_leaves_the_limit_where_it_is` checks that it leaves the limit itself.
fn car() -> VehicleParams {
    VehicleParams {
        tire_force_model: TireForceModel::Combined,
        front_relaxation_length_m: 0.0,
        rear_relaxation_length_m: 0.0,
        ..VehicleParams::paper()
    }
}

/// What the ramp measured.
struct Ramp {
    peak_ay_mps2: f64,
    /// Kinematics at the a_y peak: road-wheel angle, lateral velocity, yaw rate.
    delta_rad: f64,
    vy_mps: f64,
    yaw_rate_radps: f64,
    vx_mps: f64,
    /// The longitudinal state at the peak: the (lagged) acceleration demand the front tires
    /// deliver, and the body's longitudinal acceleration.
    demand_mps2: f64,
    ax_mps2: f64,
    peak_force_time_s: f64,
    peak_aligning_time_s: f64,
    peak_force_n: f64,
}

fn ramp(vehicle: VehicleParams, mu: f64) -> Ramp {
    let mut p = Plant::new(
        PlantConfig {
            vehicle,
            eps: EpsParams::default(),
            road: RoadSurface { mu },
        },
        SPEED_MPS,
        0.0,
    );
    let mut out = Ramp {
        peak_ay_mps2: 0.0,
        delta_rad: 0.0,
        vy_mps: 0.0,
        yaw_rate_radps: 0.0,
        vx_mps: 0.0,
        demand_mps2: 0.0,
        ax_mps2: 0.0,
        peak_force_time_s: 0.0,
        peak_aligning_time_s: 0.0,
        peak_force_n: 0.0,
    };
    let mut peak_aligning: f64 = 0.0;
    let steps = (RAMP_END_RAD / RAMP_RATE_RADPS / DT_S) as usize;
    for i in 0..steps {
        let t = i as f64 * DT_S;
        let target = RAMP_RATE_RADPS * t;
        let s = &p.state().steering;
        let input = PlantInput {
            // A stiff robot on the rim, no assist, cruise control on the speed.
            hand_torque_nm: 400.0 * (target - s.steering_wheel_angle_rad)
                + 6.0 * (RAMP_RATE_RADPS - s.steering_wheel_rate_radps),
            assist_torque_cmd_nm: 0.0,
            longitudinal_accel_cmd_mps2: 2.0 * (SPEED_MPS - p.state().body.vx_mps),
        };
        p.step(&input, DT_S);
        let o = *p.output();
        let b = p.state().body;
        if o.lateral_accel_mps2 > out.peak_ay_mps2 {
            out.peak_ay_mps2 = o.lateral_accel_mps2;
            out.delta_rad = o.road_wheel_angle_rad;
            out.vy_mps = b.vy_mps;
            out.yaw_rate_radps = b.yaw_rate_radps;
            out.vx_mps = b.vx_mps;
            out.demand_mps2 = b.ax_mps2;
            out.ax_mps2 = o.longitudinal_accel_mps2;
        }
        if o.front_lateral_force_n > out.peak_force_n {
            out.peak_force_n = o.front_lateral_force_n;
            out.peak_force_time_s = t;
        }
        // The aligning torque pushes the wheels back: negative in a left turn.
        if -o.aligning_torque_nm > peak_aligning {
            peak_aligning = -o.aligning_torque_nm;
            out.peak_aligning_time_s = t;
        }
    }
    out
}

/// One tire of the two-coefficient brush model (Fiala form with the sliding part of the patch at
/// mu_s = u mu_a), from the tangent of the slip angle; `fa` is mu_a Fz.
fn brush_n(tan: f64, c: f64, fa: f64, u: f64) -> f64 {
    let z = c * tan / (3.0 * fa);
    if z >= 1.0 {
        u * fa
    } else {
        c * tan * (1.0 - (2.0 - u) * z + (1.0 - 2.0 * u / 3.0) * z * z)
    }
}

/// The quasi-static limit of an understeering front-drive car, with the measured state at the
/// peak: road-wheel angle, the drive demand and the body's longitudinal acceleration. Steady yaw:
/// lf F_fb = lr F_r, so m a_y = F_fb L / lr with F_fb = Fyf cos(delta) + Fxf sin(delta) the front
/// force across the body. The drive force is the demand m a_dem on the front wheels (front-wheel
/// drive), half per wheel, at most 0.9 of the wheel's grip (the traction cap). Loads: front axle
/// m g lr / L - m a_x h / L; across it chi_f m a_y h / t. Each wheel's peak grip is
/// mu (1 - kappa dFz / Fz0) Fz, the drive force takes its share of the friction circle, the brush
/// tire (u = 0.5 for sliding/peak 0.8, adhesion = grip / peak share 0.625) gives the lateral force,
/// whose maximum over the slip angle is the front limit. Solved by fixed point in a_y.
fn predicted_peak(p: &VehicleParams, mu: f64, r: &Ramp) -> f64 {
    assert_eq!(p.sliding_friction_ratio, 0.8);
    assert_eq!(p.front_drive_share, 1.0);
    let u = 0.5;
    let adhesion_over_peak = 1.0 / ((4.0 - 3.0 * u) / ((3.0 - 2.0 * u) * (3.0 - 2.0 * u)));
    let (m, lf, lr, h) = (
        p.mass_kg,
        p.cg_to_front_axle_m,
        p.cg_to_rear_axle_m,
        p.cg_height_m,
    );
    let l = lf + lr;
    let ax = r.ax_mps2;
    let (sin_d, cos_d) = r.delta_rad.sin_cos();
    let fz0 = 0.5 * m * GRAVITY_MPS2 * lr / l;
    let front = 2.0 * fz0 - m * ax * h / l;
    let c_wheel = 0.5 * p.front_cornering_stiffness_n_per_rad;
    let mut ay = mu * GRAVITY_MPS2;
    for _ in 0..100 {
        let shift = p.front_roll_stiffness_share * m * ay * h / p.track_width_m;
        let mut fxf = 0.0;
        let mut best: f64 = 0.0;
        for k in 1..=20_000 {
            let tan = 1.5 * k as f64 / 20_000.0;
            let (mut f, mut fx_sum) = (0.0, 0.0);
            for wheel in [0.5 * front - shift, 0.5 * front + shift] {
                let grip = mu * (1.0 - p.tire_load_sensitivity * (wheel - fz0) / fz0) * wheel;
                let fx = (0.5 * m * r.demand_mps2).clamp(-0.9 * grip, 0.9 * grip);
                let lateral = (grip * grip - fx * fx).max(0.0).sqrt();
                f += brush_n(tan, c_wheel, adhesion_over_peak * lateral, u);
                fx_sum += fx;
            }
            if f > best {
                (best, fxf) = (f, fx_sum);
            }
        }
        ay = (best * cos_d + fxf * sin_d) * l / (lr * m);
    }
    ay
}

#[test]
fn ramp_steer_peaks_at_the_derived_limit_and_the_aligning_torque_peaks_first_at_every_mu() {
    let p = car();
    for mu in [1.0, 0.5, 0.3] {
        let r = ramp(p.clone(), mu);
        let limit = predicted_peak(&p, mu, &r);
        let g = mu * GRAVITY_MPS2;
        eprintln!(
            "mu {mu}: peak a_y {:.3} m/s^2 = {:.3} mu g, quasi-static limit {:.3} m/s^2 = {:.3} mu g \
             ({:+.2} %), at delta {:.2} deg, beta {:.2} deg, v {:.2} m/s, demand {:.2} m/s^2, a_x \
             {:.2} m/s^2; aligning torque peaks \
             at {:.2} s, front force at {:.2} s ({:.0} N = {:.3} of mu Fz_f)",
            r.peak_ay_mps2,
            r.peak_ay_mps2 / g,
            limit,
            limit / g,
            100.0 * (r.peak_ay_mps2 / limit - 1.0),
            r.delta_rad.to_degrees(),
            (r.vy_mps / r.vx_mps).atan().to_degrees(),
            r.vx_mps,
            r.demand_mps2,
            r.ax_mps2,
            r.peak_aligning_time_s,
            r.peak_force_time_s,
            r.peak_force_n,
            r.peak_force_n / (mu * p.front_axle_load_n()),
        );
        // Friction circle: never more than mu g.
        assert!(r.peak_ay_mps2 <= g, "mu {mu}: {} > mu g", r.peak_ay_mps2);
        assert!(
            (r.peak_ay_mps2 / limit - 1.0).abs() <= PEAK_BAND,
            "mu {mu}: peak {} vs quasi-static limit {limit}",
            r.peak_ay_mps2
        );
        assert!(
            r.peak_aligning_time_s < r.peak_force_time_s,
            "mu {mu}: aligning torque peaks at {} s, not before the force at {} s",
            r.peak_aligning_time_s,
            r.peak_force_time_s
        );
    }
}

/// The tires' relaxation (the realistic plant's 0.5 m) is a lag of about 25 ms at this speed, far
/// shorter than the ramp's time to cross the peak: the peak lateral acceleration stays within 1 %
/// of the quasi-static plant's at every mu, and the aligning torque still peaks first. (Where along the flat top the largest sample falls does
/// move; on dry it moves from 19 to 28 deg of road-wheel angle, where the front tires are past
/// their peak and the drive force's share across the body holds a_y up, which is why the limit
/// above is derived for the car without relaxation.)
#[test]
fn relaxation_leaves_the_limit_where_it_is() {
    let relaxed = VehicleParams {
        front_relaxation_length_m: steerfeel_sim::vehicle::PUBLISHED_RELAXATION_LENGTH_M,
        rear_relaxation_length_m: steerfeel_sim::vehicle::PUBLISHED_RELAXATION_LENGTH_M,
        ..car()
    };
    assert!(relaxed.front_relaxation_length_m > 0.0);
    for mu in [1.0, 0.5, 0.3] {
        let quasi_static = ramp(car(), mu).peak_ay_mps2;
        let r = ramp(relaxed.clone(), mu);
        assert!(
            r.peak_aligning_time_s < r.peak_force_time_s,
            "mu {mu}, with relaxation: aligning torque peaks at {} s, not before the force at {} s",
            r.peak_aligning_time_s,
            r.peak_force_time_s
        );
        let lagged = r.peak_ay_mps2;
        eprintln!("mu {mu}: peak a_y {quasi_static:.3} without relaxation, {lagged:.3} with");
        assert!(
            (lagged / quasi_static - 1.0).abs() <= 0.01,
            "mu {mu}: {lagged} with relaxation against {quasi_static} without"
        );
    }
}

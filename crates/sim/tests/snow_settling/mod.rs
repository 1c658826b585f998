//! The snow lane change's bars (`driver_closed_loop`): on mu 0.3 at
//! 60 km/h the lane change is beyond the tires, so cones may fall, but the car must not spin and
//! the driver must settle on the straight run-out.

use steerfeel_sim::trace::Sample;

/// Asserts the bars on `trace` (a 100 Hz log: its last 200 samples are the last 2 s); `what`
/// names the run in the messages.
pub fn assert_bounded_and_settles(trace: &[Sample], what: &str) {
    let max_abs = |f: fn(&Sample) -> f64| trace.iter().fold(0.0f64, |m, s| m.max(f(s).abs()));
    // On mu 0.3 the tyres give at most 2.9 m/s^2: a yaw rate above a_max / v = 0.18 rad/s
    // by more than the transient overshoot means the car is spinning.
    let yaw = max_abs(|s| s.yaw_rate_radps);
    let sw = max_abs(|s| s.steering_wheel_angle_rad).to_degrees();
    // The last 2 s (straight run-out): no oscillation left, heading back along the road.
    let tail = &trace[trace.len() - 200..];
    let yaw_tail = tail
        .iter()
        .fold(0.0f64, |m, s| m.max(s.yaw_rate_radps.abs()));
    let sw_tail = tail
        .iter()
        .fold(0.0f64, |m, s| m.max(s.steering_wheel_angle_rad.abs()))
        .to_degrees();
    let heading = tail.last().map_or(f64::NAN, |s| s.yaw_rad.abs());
    eprintln!(
        "{what}: yaw {yaw:.3}, sw {sw:.1} deg, tail yaw {yaw_tail:.3}, tail sw {sw_tail:.2} deg, heading {heading:.3}"
    );
    assert!(yaw < 0.35, "{what}: yaw rate {yaw}");
    assert!(sw < 120.0, "{what}: steering-wheel angle {sw} deg");
    assert!(yaw_tail < 0.05, "{what}: yaw rate at the end {yaw_tail}");
    assert!(sw_tail < 10.0, "{what}: steering at the end {sw_tail} deg");
    assert!(heading < 0.05, "{what}: heading at the end {heading}");
}

//! A whole recognition-course drive per style on the independent test plant: the driver
//! finishes in about the estimated time, stays on the road, and takes each curve near its own
//! lateral-acceleration tolerance.

mod driver_support;

use driver_support::run_with_substeps;
use steerfeel_core::Style;
use steerfeel_sim::driver::{DriverContext, StyleParams};
use steerfeel_sim::metrics::{compute, VehicleFootprint};
use steerfeel_sim::scenario::course::{course_for_driver, estimated_course_time_s};

#[test]
fn each_style_drives_the_course_at_its_tolerance() {
    let ctx = DriverContext::paper_defaults();
    let fp = VehicleFootprint::from_axles(1.02, 1.68, 0.9, 0.9, 1.85);
    for style in [Style::Aggressive, Style::Conservative] {
        let p = StyleParams::typical(style);
        let sc = course_for_driver(&p).unwrap();
        let mut d = sc.build_driver(&ctx, &p, 21);
        let trace = run_with_substeps(&sc, d.as_mut(), 3.0, 3);
        let m = compute(&sc, &trace, &fp).unwrap();
        let c = m.course.unwrap();
        let est = estimated_course_time_s(sc.path.as_ref().unwrap(), &p);
        eprintln!(
            "{style:?}: course {:?} s (estimate {est:.0}), mean speed {:.1} m/s, peak ay {:.2} (tolerance {:.2}), max offset {:.2} m, rms {:.3} m",
            c.course_time_s, c.mean_speed_mps, c.peak_lateral_accel_mps2,
            p.lateral_accel_tolerance_mps2, c.max_lateral_offset_m, c.rms_lateral_offset_m
        );
        let t = c.course_time_s.expect("did not finish");
        assert!((t / est - 1.0).abs() < 0.05, "{t} vs {est}");
        assert!(c.max_lateral_offset_m < 1.0);
        // Curve speed comes from the tolerance; transients add a little.
        let ratio = c.peak_lateral_accel_mps2 / p.lateral_accel_tolerance_mps2;
        assert!((0.95..1.3).contains(&ratio), "{ratio}");
    }
}

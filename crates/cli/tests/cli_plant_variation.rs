//! `simulate --plant-variation`: scales the plant while the controller keeps its nominal
//! calibration; bad keys or factors are refused before any work, naming the key.

mod common;

use common::{path_str, stderr, steerfeel, tmp_dir};

fn dlc(dir: &std::path::Path, out: &str, extra: &[&str]) -> std::process::Output {
    let csv = dir.join(out);
    let mut args = vec![
        "simulate",
        "--scenario",
        "dlc",
        "--controller",
        "personalized",
        "--out",
        path_str(&csv),
    ];
    args.extend_from_slice(extra);
    steerfeel(&args)
}

#[test]
fn a_variation_changes_the_run_and_unit_factors_do_not() {
    let dir = tmp_dir("plant-variation");
    let o = dlc(&dir, "nominal.csv", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = dlc(
        &dir,
        "unit.csv",
        &["--plant-variation", "mass=1,tire_stiffness=1"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = dlc(&dir, "heavy.csv", &["--plant-variation", "mass=1.3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("plant variation: mass=1.3"),
        "{}",
        stderr(&o)
    );
    assert!(
        stderr(&o).contains("calibration: default for vehicle `paper`"),
        "the controller keeps the nominal calibration: {}",
        stderr(&o)
    );
    let read = |name: &str| std::fs::read(dir.join(name)).unwrap();
    assert!(
        read("nominal.csv") == read("unit.csv"),
        "factor 1 changed the run"
    );
    assert!(
        read("nominal.csv") != read("heavy.csv"),
        "mass x1.3 changed nothing"
    );
}

#[test]
fn bad_keys_and_factors_are_refused_before_any_work() {
    let dir = tmp_dir("plant-variation-bad");
    for (variation, named) in [
        ("masss=1.1", "masss"),
        ("mass=0", "mass"),
        ("mass=-2", "mass"),
        ("tire_stiffness=nan", "tire_stiffness"),
        ("yaw_inertia=inf", "yaw_inertia"),
        ("steering_ratio", "steering_ratio"),
    ] {
        let out = format!("{}.csv", variation.replace(['=', '.'], "_"));
        let o = dlc(&dir, &out, &["--plant-variation", variation]);
        assert!(!o.status.success(), "{variation} accepted");
        assert!(stderr(&o).contains(named), "{variation}: {}", stderr(&o));
        assert!(!dir.join(&out).exists(), "{variation}: output written");
    }
}

//! Calibration files are checked whole: `vehicle calibration` writes a complete file that
//! `simulate --calibration` runs exactly like the default, and an unknown or missing section or key
//! is refused with the file and its name, a non-zero exit and no output written.

mod common;

use common::{path_str, stderr, steerfeel, tmp_dir};

fn simulate_with(
    dir: &std::path::Path,
    calibration: &std::path::Path,
    out: &str,
) -> std::process::Output {
    steerfeel(&[
        "simulate",
        "--scenario",
        "on-center",
        "--controller",
        "personalized",
        "--calibration",
        path_str(calibration),
        "--out",
        path_str(&dir.join(out)),
    ])
}

#[test]
fn the_written_default_runs_like_the_built_in_default() {
    let dir = tmp_dir("calibration-default");
    let cal = dir.join("cal.toml");
    let o = steerfeel(&["vehicle", "calibration", "--out", path_str(&cal)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = simulate_with(&dir, &cal, "from-file.csv");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!("calibration: {}", cal.display())),
        "{}",
        stderr(&o)
    );
    let o = steerfeel(&[
        "simulate",
        "--scenario",
        "on-center",
        "--controller",
        "personalized",
        "--out",
        path_str(&dir.join("built-in.csv")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("default for vehicle `paper`"),
        "{}",
        stderr(&o)
    );
    let a = std::fs::read(dir.join("from-file.csv")).unwrap();
    let b = std::fs::read(dir.join("built-in.csv")).unwrap();
    assert!(a == b, "the TOML round trip changed the run");
}

#[test]
fn unknown_and_missing_keys_are_refused_by_name() {
    let dir = tmp_dir("calibration-bad");
    let good = dir.join("good.toml");
    let o = steerfeel(&["vehicle", "calibration", "--out", path_str(&good)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&good).unwrap();
    let without_limits: String = {
        let start = text.find("[limits]").unwrap();
        let end = text[start..]
            .find("\n[")
            .map_or(text.len(), |e| start + e + 1);
        format!("{}{}", &text[..start], &text[end..])
    };
    let cases = [
        ("not-a-calibration.toml", "foo = 1\n".to_string(), "foo"),
        (
            "typo-section.toml",
            text.replace("[feel.normal]", "[feel.norml]"),
            "norml",
        ),
        (
            "typo-key.toml",
            text.replace("max_assist_nm =", "max_asist_nm ="),
            "max_asist_nm",
        ),
        ("no-limits.toml", without_limits, "limits"),
        (
            "bad-value.toml",
            text.replace("max_assist_nm = 81.0", "max_assist_nm = -1.0"),
            "limits.max_assist_nm",
        ),
    ];
    for (name, body, named) in cases {
        let path = dir.join(name);
        std::fs::write(&path, body).unwrap();
        let out = format!("{name}.csv");
        let o = simulate_with(&dir, &path, &out);
        assert!(!o.status.success(), "{name} was accepted");
        let err = stderr(&o);
        assert!(err.contains(name) && err.contains(named), "{name}: {err}");
        assert!(!dir.join(&out).exists(), "{name}: output written");
    }
    // The workspace manifest is no calibration either.
    let manifest = common::workspace().join("Cargo.toml");
    let o = simulate_with(&dir, &manifest, "manifest.csv");
    assert!(
        !o.status.success() && stderr(&o).contains("workspace"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_vehicle_without_a_valid_default_says_why() {
    let o = steerfeel(&["vehicle", "calibration", "--vehicle", "paper-as-printed"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("paper-as-printed"), "{}", stderr(&o));
}

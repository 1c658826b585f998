//! `steerfeel margins` end to end: one condition measured, its table line and JSON (the measured
//! response, the margins and whether the bar is met), and bad flags refused with one clear line
//! before any work, nothing written.

mod common;

use common::{path_str, stderr, stdout, steerfeel, tmp_dir};

#[test]
fn one_condition_is_measured_and_written() {
    let dir = tmp_dir("margins-one");
    let out = dir.join("m.json");
    let o = steerfeel(&[
        "margins",
        "--hands",
        "relaxed",
        "--speeds-kph",
        "100",
        "--json",
        path_str(&out),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("relaxed"), "{text}");
    assert!(text.contains("of 1 conditions meet"), "{text}");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(v["controller"], "personalized");
    assert_eq!(v["tracker"], "pid");
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 1);
    let m = &rows[0]["measurement"];
    let f = m["frequencies_hz"].as_array().unwrap();
    let l = m["response"].as_array().unwrap();
    // 0.3-80 Hz at 8 per octave, and the refinement's midpoints, in increasing order.
    assert!(f.len() >= 65, "{}", f.len());
    assert!(f.windows(2).all(|w| w[0].as_f64() < w[1].as_f64()));
    assert_eq!(l.len(), f.len());
    assert!(f[0].as_f64().unwrap() > 0.29 && f[f.len() - 1].as_f64().unwrap() < 80.5);
    assert!(m["margins"]["modulus_margin"].as_f64().unwrap() > 0.0);
    assert!(rows[0]["meets_bar"].is_boolean());
}

#[test]
fn bad_flags_are_refused_by_name_and_nothing_is_written() {
    let dir = tmp_dir("margins-bad");
    let out = dir.join("m.json");
    for (args, needle) in [
        (vec!["--speeds-kph", "300"], "--speeds-kph"),
        (vec!["--speeds-kph", "nan"], "--speeds-kph"),
        (vec!["--mu", "0"], "--mu"),
        (vec!["--hands", "gloves"], "--hands"),
        (vec!["--plant-variation", "tyre=2"], "tyre"),
        (vec!["--plant-variation", "mass=0"], "mass"),
    ] {
        let mut all = vec!["margins", "--json", path_str(&out)];
        all.extend_from_slice(&args);
        let o = steerfeel(&all);
        assert!(!o.status.success(), "{args:?} accepted");
        let e = stderr(&o);
        assert!(e.contains(needle), "{args:?}: {e}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

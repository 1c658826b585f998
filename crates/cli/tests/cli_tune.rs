//! `steerfeel tune` end to end: the default schedule keeps GM >= 6 dB and PM >= 45 deg over
//! 0-140 km/h hands off and on, the designed gains reach the requested bandwidth, Table 2 is shown
//! beside the schedule, and bad flags fail with one clear line.

mod common;

use common::steerfeel;

fn json(args: &[&str]) -> serde_json::Value {
    let o = steerfeel(args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("json")
}

#[test]
fn schedule_meets_the_margins_over_0_to_140_kph() {
    let v = json(&["tune", "--json"]);
    let rows = v["schedule"].as_array().expect("schedule");
    assert_eq!(rows.len(), 8);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r["speed_kph"].as_f64(), Some(20.0 * i as f64));
        for hands in ["scheduled_hands_off", "scheduled_hands_on"] {
            let m = &r[hands];
            assert_eq!(m["stable"].as_bool(), Some(true), "{r}");
            // null = infinite (the phase never reaches -180 deg).
            let gm = m["gain_margin_db"].as_f64().unwrap_or(f64::INFINITY);
            let pm = m["phase_margin_deg"].as_f64().expect("a gain crossover");
            assert!(gm >= 6.0, "{} km/h {hands}: GM {gm}", 20 * i);
            assert!(pm >= 45.0, "{} km/h {hands}: PM {pm}", 20 * i);
        }
        // Table 2 side by side, and the schedule equals it above 20 km/h (standstill and
        // 20 km/h have their own points, crates/core/src/position_loop.rs).
        let t2 = &r["table2"];
        assert!(t2["kp"].is_number() && t2["kd_s"].is_number());
        if i > 1 {
            assert_eq!(t2["kp"], r["scheduled"]["kp"]);
            assert_eq!(t2["kd_s"], r["scheduled"]["kd_s"]);
        }
    }
    assert!(v["comparison"].as_str().unwrap().contains("Table 2"));
}

#[test]
fn designed_gains_reach_the_requested_bandwidth() {
    for hz in [10.0, 25.0] {
        let arg = format!("{hz}");
        let v = json(&[
            "tune",
            "--bandwidth-hz",
            &arg,
            "--speed-kph",
            "50",
            "--json",
        ]);
        let d = &v["detail"];
        assert_eq!(d["speed_kph"].as_f64(), Some(50.0));
        // The designed loop is a first-order closed loop: its crossover is the bandwidth.
        let fc = d["designed_hands_off"]["crossover_hz"]
            .as_f64()
            .expect("crossover");
        assert!(
            (fc / hz - 1.0).abs() < 0.15,
            "{hz} Hz asked, {fc} Hz crossover"
        );
        assert_eq!(d["designed_hands_off"]["stable"].as_bool(), Some(true));
    }
}

#[test]
fn bad_flags_fail_with_one_clear_line() {
    let o = steerfeel(&["tune", "--speed-kph", "200"]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("--speed-kph"), "{e}");
    let o = steerfeel(&["tune", "--bandwidth-hz", "0"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--bandwidth-hz"));
}

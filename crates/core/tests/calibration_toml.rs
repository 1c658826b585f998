//! The calibration round-trips through TOML (with the `serde` feature); a bad value read from TOML is
//! named by `validate`; an unknown or missing key or section is refused by name.
#![cfg(feature = "serde")]

use steerfeel_core::Calibration;

fn default_toml() -> String {
    match toml::to_string(&Calibration::default()) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    }
}

/// The default calibration's TOML without the lines of `key`, parsed (a file written before the
/// field existed).
fn parse_without(key: &str) -> Calibration {
    let old: String = default_toml()
        .lines()
        .filter(|l| !l.starts_with(key))
        .collect::<Vec<_>>()
        .join("\n");
    match toml::from_str(&old) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    }
}

fn parse_error(text: &str) -> String {
    match toml::from_str::<Calibration>(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn default_round_trips_through_toml() {
    let text = default_toml();
    assert!(text.contains("[feel.normal]"));
    let back: Calibration = match toml::from_str(&text) {
        Ok(b) => b,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(back, Calibration::default());
}

#[test]
fn bad_value_from_toml_is_named() {
    let text = default_toml().replace("max_assist_nm = 81.0", "max_assist_nm = -5.0");
    let c: Calibration = match toml::from_str(&text) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    };
    let err = c.validate().expect_err("negative assist limit");
    assert_eq!(
        err.to_string(),
        "calibration field `limits.max_assist_nm` is out of range"
    );
}

#[test]
fn unknown_keys_and_sections_are_refused_by_name() {
    let typo_key = default_toml().replace("max_assist_nm =", "max_asist_nm =");
    assert!(parse_error(&typo_key).contains("max_asist_nm"));
    let typo_section = default_toml().replace("[feel.normal]", "[feel.norml]");
    assert!(parse_error(&typo_section).contains("norml"));
    let extra = format!("foo = 1\n{}", default_toml());
    assert!(parse_error(&extra).contains("foo"));
}

#[test]
fn missing_sections_and_keys_are_refused_by_name() {
    // A file that is not a calibration at all.
    assert!(parse_error("foo = 1\n").contains("foo"));
    assert!(parse_error("").contains("missing field"));
    let no_limits: String = {
        let text = default_toml();
        let start = text.find("[limits]").expect("limits section");
        let end = text[start..]
            .find("\n[")
            .map_or(text.len(), |e| start + e + 1);
        format!("{}{}", &text[..start], &text[end..])
    };
    assert!(
        parse_error(&no_limits).contains("limits"),
        "{}",
        parse_error(&no_limits)
    );
    let no_key: String = default_toml()
        .lines()
        .filter(|l| !l.starts_with("fault_ramp_nm_per_s"))
        .collect::<Vec<_>>()
        .join("\n");
    assert!(parse_error(&no_key).contains("fault_ramp_nm_per_s"));
}

#[test]
fn a_file_without_the_vehicle_loops_speed_share_keeps_kp_at_every_speed() {
    // Written before `vehicle_loop.kp_speed_share` existed: read as all ones, the gain the file
    // was made with, not the new default's quarter at low speed.
    let cal = parse_without("kp_speed_share");
    assert_eq!(cal.vehicle_loop.kp_speed_share, [1.0; 8]);
    assert_eq!(
        steerfeel_core::vehicle_loop::proportional_gain(&cal.vehicle_loop, 5.0),
        cal.vehicle_loop.kp
    );
    assert_ne!(Calibration::default().vehicle_loop.kp_speed_share, [1.0; 8]);
}

#[test]
fn a_file_without_the_maps_softening_keeps_their_gradient() {
    // Written before `feel.<style>.softening_per_mps2` existed: read as 0, the linear build-up
    // the file was made with, not the presets' softening.
    let cal = parse_without("softening_per_mps2");
    for map in [
        &cal.feel.aggressive,
        &cal.feel.normal,
        &cal.feel.conservative,
    ] {
        assert_eq!(map.softening_per_mps2, [0.0; 8]);
    }
    assert_ne!(
        Calibration::default().feel.normal.softening_per_mps2,
        [0.0; 8]
    );
}

#[test]
fn a_file_without_the_return_to_centers_engage_angle_engages_at_any_angle() {
    // Written before `return_to_center.engage_min_angle_rad` existed: read as 0, as before.
    let cal = parse_without("engage_min_angle_rad");
    assert_eq!(cal.return_to_center.engage_min_angle_rad, 0.0);
    assert!(Calibration::default().return_to_center.engage_min_angle_rad > 0.0);
}

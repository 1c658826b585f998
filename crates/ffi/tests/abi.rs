//! The C ABI called from Rust as C would: statuses for null, foreign, stale and double-freed
//! handles, bad calibrations named by field, NaN inputs answered by the core's fault ramp, reset,
//! and many instances at once.

#![allow(unsafe_code)] // calls the C ABI the way C does

use std::ffi::{c_char, CStr, CString};
use std::ptr::{null, null_mut};
use steerfeel_ffi::abi::*;
use steerfeel_ffi::{
    calibration_for_vehicle, Controller, SteerfeelControllerStatus, SteerfeelFaultInput,
    SteerfeelFaultKind, SteerfeelInput, SteerfeelOutput, SteerfeelStatus,
};

fn last_error() -> String {
    // SAFETY: the library returns a NUL-terminated thread-local string valid until the next call.
    unsafe { CStr::from_ptr(steerfeel_last_error()) }
        .to_str()
        .unwrap()
        .to_string()
}

fn new_for(vehicle: &str, style: u32) -> (SteerfeelStatus, *mut SteerfeelController) {
    let name = CString::new(vehicle).unwrap();
    let mut c = null_mut();
    // SAFETY: valid C string and out pointer.
    let s = unsafe { steerfeel_controller_new_for_vehicle(name.as_ptr(), style, &mut c) };
    (s, c)
}

fn new_from_toml(text: &str) -> (SteerfeelStatus, *mut SteerfeelController) {
    let text = CString::new(text).unwrap();
    let mut c = null_mut();
    // SAFETY: valid C string and out pointer.
    let s = unsafe { steerfeel_controller_new_from_toml(text.as_ptr(), 1, &mut c) };
    (s, c)
}

fn step(c: *mut SteerfeelController, input: &SteerfeelInput) -> (SteerfeelStatus, SteerfeelOutput) {
    let mut out = std::mem::MaybeUninit::<SteerfeelOutput>::zeroed();
    // SAFETY: valid input and output pointers; the handle is checked by the library.
    let s = unsafe { steerfeel_controller_step(c, input, out.as_mut_ptr()) };
    // SAFETY: zero-initialized plain data (every enum field has a zero variant).
    (s, unsafe { out.assume_init() })
}

fn free(c: *mut SteerfeelController) -> SteerfeelStatus {
    // SAFETY: the handle is checked by the library.
    unsafe { steerfeel_controller_free(c) }
}

/// A driver steering left at 20 m/s, step `k`.
fn input(k: usize) -> SteerfeelInput {
    let t = k as f64 * STEERFEEL_PERIOD_S;
    SteerfeelInput {
        torsion_bar_torque_nm: 2.0 * (2.0 * t).sin(),
        steering_wheel_angle_rad: 0.3 * (2.0 * t).sin(),
        column_angle_rad: 0.3 * (2.0 * t).sin(),
        steering_wheel_rate_radps: 0.6 * (2.0 * t).cos(),
        speed_mps: 20.0,
        lateral_accel_mps2: 1.5 * (2.0 * t).sin(),
        yaw_rate_radps: 0.075 * (2.0 * t).sin(),
        style: 1,
    }
}

#[test]
fn the_abi_steps_like_the_rust_controller() {
    let (s, c) = new_for("paper", 0);
    assert_eq!(s, SteerfeelStatus::Ok, "{}", last_error());
    assert!(!c.is_null());
    let mut rust = Controller::new(
        &calibration_for_vehicle("paper").unwrap(),
        steerfeel_core::Style::Aggressive,
    )
    .unwrap();
    let mut moved = 0.0_f64;
    for k in 0..3000 {
        let i = SteerfeelInput {
            style: 0,
            ..input(k)
        };
        let (s, out) = step(c, &i);
        assert_eq!(s, SteerfeelStatus::Ok);
        assert_eq!(out, rust.step(&i).unwrap());
        moved = moved.max(out.assist_command_nm.abs());
    }
    assert!(moved > 0.1, "the controller assisted ({moved} Nm)");
    assert_eq!(free(c), SteerfeelStatus::Ok);
}

#[test]
fn null_foreign_and_freed_handles_are_statuses() {
    let i = input(0);
    assert_eq!(step(null_mut(), &i).0, SteerfeelStatus::NullPointer);
    assert!(last_error().contains("controller"), "{}", last_error());
    let mut not_a_controller = [0u64; 64];
    let foreign = not_a_controller.as_mut_ptr().cast::<SteerfeelController>();
    assert_eq!(step(foreign, &i).0, SteerfeelStatus::InvalidHandle);
    // SAFETY: the library checks the handle before any use.
    assert_eq!(
        unsafe { steerfeel_controller_reset(foreign) },
        SteerfeelStatus::InvalidHandle
    );
    assert_eq!(free(foreign), SteerfeelStatus::InvalidHandle);
    assert_eq!(
        not_a_controller, [0u64; 64],
        "nothing was written through it"
    );

    let (_, c) = new_for("paper", 1);
    let mut out = std::mem::MaybeUninit::<SteerfeelOutput>::zeroed();
    // SAFETY: null input and output are checked by the library.
    assert_eq!(
        unsafe { steerfeel_controller_step(c, null(), out.as_mut_ptr()) },
        SteerfeelStatus::NullPointer
    );
    assert!(last_error().contains("`input`"), "{}", last_error());
    // SAFETY: as above.
    assert_eq!(
        unsafe { steerfeel_controller_step(c, &i, null_mut()) },
        SteerfeelStatus::NullPointer
    );
    assert_eq!(free(c), SteerfeelStatus::Ok);
    assert_eq!(last_error(), "", "a successful call clears the error");
    assert_eq!(free(c), SteerfeelStatus::InvalidHandle, "double free");
    assert_eq!(
        step(c, &i).0,
        SteerfeelStatus::InvalidHandle,
        "use after free"
    );
    assert_eq!(
        free(null_mut()),
        SteerfeelStatus::Ok,
        "free(NULL) is a no-op"
    );

    // SAFETY: null arguments are checked by the library.
    unsafe {
        assert_eq!(
            steerfeel_controller_new_for_vehicle(c"paper".as_ptr(), 1, null_mut()),
            SteerfeelStatus::NullPointer
        );
        let mut h = std::ptr::NonNull::<SteerfeelController>::dangling().as_ptr();
        assert_eq!(
            steerfeel_controller_new_for_vehicle(null(), 1, &mut h),
            SteerfeelStatus::NullPointer
        );
        assert!(h.is_null(), "a failed create writes NULL");
        assert_eq!(
            steerfeel_controller_new_from_toml(null(), 1, &mut h),
            SteerfeelStatus::NullPointer
        );
        assert!(
            last_error().contains("calibration_toml"),
            "{}",
            last_error()
        );
        let bad = [0xffu8, 0xfe, 0];
        assert_eq!(
            steerfeel_controller_new_for_vehicle(bad.as_ptr().cast::<c_char>(), 1, &mut h),
            SteerfeelStatus::InvalidUtf8
        );
    }
}

#[test]
fn bad_names_styles_and_calibrations_are_refused_with_text() {
    let (s, c) = new_for("tractor", 1);
    assert_eq!(s, SteerfeelStatus::UnknownVehicle);
    assert!(c.is_null());
    assert!(last_error().contains("tractor") && last_error().contains("rav4-2017"));
    assert_eq!(new_for("paper", 3).0, SteerfeelStatus::InvalidStyle);
    assert!(last_error().contains("style code 3"), "{}", last_error());

    let (s, _) = new_from_toml("this is not toml");
    assert_eq!(s, SteerfeelStatus::CalibrationParse);
    assert!(
        last_error().starts_with("calibration TOML:"),
        "{}",
        last_error()
    );

    // A complete calibration that parses, with one field out of range.
    let good = toml::to_string(&calibration_for_vehicle("paper").unwrap()).unwrap();
    let (s, c) = new_from_toml(&good);
    assert_eq!(s, SteerfeelStatus::Ok, "{}", last_error());
    assert_eq!(free(c), SteerfeelStatus::Ok);
    let mut cal = calibration_for_vehicle("paper").unwrap();
    cal.limits.max_assist_nm = -1.0;
    let (s, c) = new_from_toml(&toml::to_string(&cal).unwrap());
    assert_eq!(s, SteerfeelStatus::CalibrationInvalid);
    assert!(c.is_null());
    assert!(
        last_error().contains("limits.max_assist_nm"),
        "names the field: {}",
        last_error()
    );

    // A bad style in a step changes nothing: the next valid step is the one a fresh run takes.
    let (_, a) = new_for("paper", 1);
    let (_, b) = new_for("paper", 1);
    let (s, _) = step(
        a,
        &SteerfeelInput {
            style: 7,
            ..input(0)
        },
    );
    assert_eq!(s, SteerfeelStatus::InvalidStyle);
    for k in 0..50 {
        assert_eq!(step(a, &input(k)), step(b, &input(k)));
    }
    assert_eq!(
        (free(a), free(b)),
        (SteerfeelStatus::Ok, SteerfeelStatus::Ok)
    );
    // SAFETY: static strings.
    let text = unsafe { CStr::from_ptr(steerfeel_status_description(6)) };
    assert_eq!(text.to_str().unwrap(), "calibration failed validation");
    // SAFETY: as above.
    let text = unsafe { CStr::from_ptr(steerfeel_status_description(99)) };
    assert_eq!(text.to_str().unwrap(), "unknown status");
}

#[test]
fn nan_inputs_fault_and_the_output_ramps_down_finite() {
    let (_, c) = new_for("paper", 1);
    let cal = calibration_for_vehicle("paper").unwrap();
    let mut last = 0.0;
    for k in 0..2000 {
        let (s, out) = step(c, &input(k));
        assert_eq!(s, SteerfeelStatus::Ok);
        last = out.assist_command_nm;
    }
    assert!(last.abs() > 0.1, "assisting before the fault ({last} Nm)");
    let ramp_per_step = cal.limits.fault_ramp_nm_per_s * STEERFEEL_PERIOD_S;
    let mut faulted = 0;
    for k in 2000..4000 {
        let i = SteerfeelInput {
            torsion_bar_torque_nm: f64::NAN,
            ..input(k)
        };
        let (s, out) = step(c, &i);
        assert_eq!(s, SteerfeelStatus::InputFault);
        assert_eq!(out.status, SteerfeelControllerStatus::Fault);
        assert_eq!(out.fault_input, SteerfeelFaultInput::TorsionBarTorque);
        assert_eq!(out.fault_kind, SteerfeelFaultKind::NonFinite);
        assert!(out.assist_command_nm.is_finite());
        assert!(
            (out.assist_command_nm - last).abs() <= ramp_per_step + 1e-12,
            "step {k}: {last} -> {} Nm jumps more than the fault ramp",
            out.assist_command_nm
        );
        assert!(
            out.assist_command_nm.abs() <= last.abs() + 1e-12,
            "towards zero"
        );
        last = out.assist_command_nm;
        faulted += 1;
    }
    assert!(
        last.abs() < 1e-9,
        "ramped to zero after {faulted} steps ({last} Nm)"
    );
    assert!(
        last_error().contains("torsion_bar_torque_nm") && last_error().contains("not finite"),
        "{}",
        last_error()
    );
    // Valid inputs again: recovering, then normal control.
    let (s, out) = step(c, &input(4000));
    assert_eq!(s, SteerfeelStatus::Ok);
    assert_eq!(out.status, SteerfeelControllerStatus::Recovering);
    let statuses: Vec<_> = (4001..5000).map(|k| step(c, &input(k)).1.status).collect();
    assert!(statuses.contains(&SteerfeelControllerStatus::Ok));
    assert_eq!(free(c), SteerfeelStatus::Ok);
}

#[test]
fn reset_repeats_the_run_and_many_instances_are_independent() {
    let handles: Vec<_> = (0..3u32)
        .flat_map(|style| (0..4).map(move |_| style))
        .map(|style| {
            let (s, c) = new_for("rav4-2017", style);
            assert_eq!(s, SteerfeelStatus::Ok);
            (style, c)
        })
        .collect();
    let run = |c, style| -> Vec<f64> {
        (0..1500)
            .map(|k| {
                step(c, &SteerfeelInput { style, ..input(k) })
                    .1
                    .assist_command_nm
            })
            .collect()
    };
    let first: Vec<_> = handles.iter().map(|&(style, c)| run(c, style)).collect();
    for (i, &(style, c)) in handles.iter().enumerate() {
        // SAFETY: a live handle.
        assert_eq!(
            unsafe { steerfeel_controller_reset(c) },
            SteerfeelStatus::Ok
        );
        assert_eq!(run(c, style), first[i], "instance {i} after reset");
        assert_eq!(
            first[i],
            first[(style * 4) as usize],
            "same style, same torques"
        );
    }
    assert_ne!(first[0], first[4], "the styles differ");
    assert_ne!(first[4], first[8], "the styles differ");
    for (_, c) in handles {
        assert_eq!(free(c), SteerfeelStatus::Ok);
    }
    // Repeated create/free.
    for _ in 0..200 {
        let (s, c) = new_for("paper", 2);
        assert_eq!(s, SteerfeelStatus::Ok);
        assert_eq!(free(c), SteerfeelStatus::Ok);
    }
}

#[test]
fn the_version_is_the_crate_version() {
    // SAFETY: a static NUL-terminated string.
    let v = unsafe { CStr::from_ptr(steerfeel_version()) };
    assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
}

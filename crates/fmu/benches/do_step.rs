//! Cost of one 1 ms step: the Rust controller, the C ABI (`steerfeel_controller_step`) and the FMU
//! (`fmi2SetReal` of the six inputs + `fmi2DoStep(1 ms)` + `fmi2GetReal` of the command), on the
//! same steering input. The budget: the FMU step at most 2x the native step.

#![allow(unsafe_code)] // calls the C ABI and the fmi2 functions as an importer does
#![allow(missing_docs)] // criterion's macros generate undocumented items

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use std::ffi::CString;
use steerfeel_controller::fmi2::*;
use steerfeel_controller::resources::{FmuResources, RESOURCE_FILE};
use steerfeel_core::{Calibration, Style};
use steerfeel_ffi::abi::*;
use steerfeel_ffi::{calibration_for_vehicle, Controller, SteerfeelInput, SteerfeelOutput};

fn input(k: u64) -> SteerfeelInput {
    let t = (k % 10_000) as f64 * 1e-3;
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

fn bench(c: &mut Criterion) {
    let cal: Calibration = calibration_for_vehicle("paper").unwrap();
    let mut g = c.benchmark_group("one_1ms_step");

    let mut native = Controller::new(&cal, Style::Normal).unwrap();
    let mut k = 0;
    g.bench_function("rust_controller", |b| {
        b.iter(|| {
            k += 1;
            black_box(native.step(black_box(&input(k))).unwrap().assist_command_nm)
        })
    });

    let mut h = std::ptr::null_mut();
    // SAFETY: valid C string and out pointer.
    unsafe { steerfeel_controller_new_for_vehicle(c"paper".as_ptr(), 1, &mut h) };
    let mut out = std::mem::MaybeUninit::<SteerfeelOutput>::uninit();
    let mut k = 0;
    g.bench_function("c_abi_step", |b| {
        b.iter(|| {
            k += 1;
            let i = input(k);
            // SAFETY: a live handle, valid input and output pointers.
            black_box(unsafe { steerfeel_controller_step(h, &i, out.as_mut_ptr()) })
        })
    });
    // SAFETY: a live handle.
    unsafe { steerfeel_controller_free(h) };

    // An instance on the FMU's resources, unpacked to a temporary directory.
    let dir = std::env::temp_dir().join(format!("steerfeel-fmu-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let resources = FmuResources::new(&cal, Style::Normal);
    std::fs::write(
        dir.join(RESOURCE_FILE),
        toml::to_string(&resources).unwrap(),
    )
    .unwrap();
    let uri = CString::new(format!("file://{}", dir.display())).unwrap();
    let guid = CString::new(resources.guid.clone()).unwrap();
    // SAFETY: valid strings; no callbacks (null), as the importer may pass.
    let fmu = unsafe {
        fmi2Instantiate(
            c"bench".as_ptr(),
            1,
            guid.as_ptr(),
            uri.as_ptr(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(!fmu.is_null());
    assert_eq!(fmi2SetupExperiment(fmu, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
    assert_eq!(fmi2EnterInitializationMode(fmu), FMI2_OK);
    assert_eq!(fmi2ExitInitializationMode(fmu), FMI2_OK);
    let vrs = [0u32, 1, 2, 3, 4, 5];
    let mut k = 0;
    g.bench_function("fmi2_do_step", |b| {
        b.iter(|| {
            k += 1;
            let i = input(k);
            let values = [
                i.torsion_bar_torque_nm,
                i.steering_wheel_angle_rad,
                i.steering_wheel_rate_radps,
                i.speed_mps,
                i.lateral_accel_mps2,
                i.yaw_rate_radps,
            ];
            let mut command = [0.0];
            // SAFETY: arrays of the stated lengths; a live instance.
            unsafe {
                fmi2SetReal(fmu, vrs.as_ptr(), 6, values.as_ptr());
                fmi2DoStep(fmu, k as f64 * 1e-3, 1e-3, 1);
                fmi2GetReal(fmu, [10u32].as_ptr(), 1, command.as_mut_ptr());
            }
            black_box(command[0])
        })
    });
    fmi2FreeInstance(fmu);
    std::fs::remove_dir_all(&dir).ok();
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

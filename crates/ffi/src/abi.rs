//! The `extern "C"` functions. Each catches panics, checks every pointer, returns a
//! [`SteerfeelStatus`] and leaves the text of a failure in the calling thread's last error.
//!
//! Handles are checked against the set of live controllers, so a null, foreign, stale or
//! double-freed handle is `STEERFEEL_STATUS_INVALID_HANDLE`, not a crash. A handle may be used by
//! one thread at a time, and must not be freed while another thread uses it.

use crate::controller::{calibration_for_vehicle, calibration_from_toml, style_from_code};
use crate::controller::{Controller, FfiError};
use crate::types::{SteerfeelControllerStatus, SteerfeelInput, SteerfeelOutput, SteerfeelStatus};
use std::cell::RefCell;
use std::collections::BTreeSet;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;
use steerfeel_core::Calibration;

/// The controller period, s: every `steerfeel_controller_step` advances the controller by 1 ms.
pub const STEERFEEL_PERIOD_S: f64 = 0.001;

/// An opaque controller handle, created by `steerfeel_controller_new_*` and released by
/// `steerfeel_controller_free`.
pub struct SteerfeelController {
    inner: Controller,
}

/// Addresses of the live controllers.
static LIVE: Mutex<BTreeSet<usize>> = Mutex::new(BTreeSet::new());

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn live() -> std::sync::MutexGuard<'static, BTreeSet<usize>> {
    // The set is only ever inserted into or removed from: a poisoned lock still holds a valid set.
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

fn set_last_error(text: &str) {
    let c = CString::new(text.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = c);
}

/// Runs `body`, turning a panic into `Internal` and recording the outcome as the last error.
pub(crate) fn guard(body: impl FnOnce() -> Result<SteerfeelStatus, FfiError>) -> SteerfeelStatus {
    let result = catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|payload| {
        let msg = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "panic".to_string());
        Err(FfiError::Internal(msg))
    });
    match result {
        Ok(SteerfeelStatus::Ok) => {
            set_last_error("");
            SteerfeelStatus::Ok
        }
        Ok(other) => other,
        Err(e) => {
            set_last_error(&e.to_string());
            e.status()
        }
    }
}

/// The `&str` behind a C string argument.
///
/// # Safety
/// `ptr` is null or points to a NUL-terminated string that stays valid for the call.
#[allow(unsafe_code)]
unsafe fn str_arg<'a>(ptr: *const c_char, name: &'static str) -> Result<&'a str, FfiError> {
    if ptr.is_null() {
        return Err(FfiError::NullPointer(name));
    }
    // SAFETY: non-null, and the caller promises a NUL-terminated string valid for the call.
    let c = unsafe { CStr::from_ptr(ptr) };
    c.to_str().map_err(|_| FfiError::InvalidUtf8(name))
}

/// Boxes `controller`, registers it and writes the handle to `out`.
#[allow(unsafe_code)]
fn publish(controller: Controller, out: *mut *mut SteerfeelController) -> SteerfeelStatus {
    let ptr = Box::into_raw(Box::new(SteerfeelController { inner: controller }));
    live().insert(ptr as usize);
    // SAFETY: the callers checked `out` is non-null; the C caller promises it is writable.
    unsafe { out.write(ptr) };
    SteerfeelStatus::Ok
}

/// The live controller behind `handle`.
///
/// # Safety
/// `handle` is not used by another thread during the returned borrow.
#[allow(unsafe_code)]
unsafe fn controller_mut<'a>(
    handle: *mut SteerfeelController,
) -> Result<&'a mut SteerfeelController, FfiError> {
    if handle.is_null() {
        return Err(FfiError::NullPointer("controller"));
    }
    if !live().contains(&(handle as usize)) {
        return Err(FfiError::InvalidHandle);
    }
    // SAFETY: the address is in the live set, so it came from `Box::into_raw` in `publish` and
    // has not been freed; the caller promises exclusive use during the borrow.
    Ok(unsafe { &mut *handle })
}

/// Creates a controller from a calibration TOML text (every section and key, as
/// `steerfeel vehicle calibration` writes it), starting fully on `style`'s feel map.
///
/// On success writes the handle to `*out` and returns `STEERFEEL_STATUS_OK`; otherwise writes
/// NULL to `*out` (when `out` is not null) and returns the failure: `CALIBRATION_PARSE`,
/// `CALIBRATION_INVALID` (the error text names the field), `INVALID_STYLE`, `INVALID_UTF8` or
/// `NULL_POINTER`.
///
/// # Safety
/// `calibration_toml` is null or a NUL-terminated string; `out` is null or writable.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn steerfeel_controller_new_from_toml(
    calibration_toml: *const c_char,
    style: u32,
    out: *mut *mut SteerfeelController,
) -> SteerfeelStatus {
    // SAFETY: the caller's promises on `out` and `calibration_toml`.
    unsafe {
        create(
            out,
            style,
            calibration_toml,
            "calibration_toml",
            calibration_from_toml,
        )
    }
}

/// Creates a controller on the default calibration of a vehicle preset (`"paper"`,
/// `"paper-as-printed"`, `"rav4-2017"`), starting fully on `style`'s feel map.
///
/// Results as `steerfeel_controller_new_from_toml`, plus `UNKNOWN_VEHICLE`.
///
/// # Safety
/// `vehicle` is null or a NUL-terminated string; `out` is null or writable.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn steerfeel_controller_new_for_vehicle(
    vehicle: *const c_char,
    style: u32,
    out: *mut *mut SteerfeelController,
) -> SteerfeelStatus {
    // SAFETY: the caller's promises on `out` and `vehicle`.
    unsafe { create(out, style, vehicle, "vehicle", calibration_for_vehicle) }
}

/// What both constructors share: clears `*out`, reads the string argument `arg` (named `name` in
/// errors), checks the style, builds the calibration from the string with `calibration`, and
/// publishes the new controller's handle in `*out`.
///
/// # Safety
/// `out` is null or writable; `arg` is null or a NUL-terminated string.
#[allow(unsafe_code)]
unsafe fn create(
    out: *mut *mut SteerfeelController,
    style: u32,
    arg: *const c_char,
    name: &'static str,
    calibration: fn(&str) -> Result<Calibration, FfiError>,
) -> SteerfeelStatus {
    guard(|| {
        if out.is_null() {
            return Err(FfiError::NullPointer("out"));
        }
        // SAFETY: non-null, writable by the caller's promise.
        unsafe { out.write(std::ptr::null_mut()) };
        // SAFETY: the caller's promise on `arg`.
        let text = unsafe { str_arg(arg, name) }?;
        let style = style_from_code(style)?;
        let controller = Controller::new(&calibration(text)?, style)?;
        Ok(publish(controller, out))
    })
}

/// Advances the controller by one 1 ms step on `*input` and writes what it computed to `*output`.
///
/// Returns `OK`, or `INPUT_FAULT` when an input was non-finite or implausible: the output is then
/// still written and valid (finite, ramping to zero at the calibration's fault ramp) and the error
/// text names the input. Any other status (`NULL_POINTER`, `INVALID_HANDLE`, `INVALID_STYLE`)
/// means nothing was stepped and `*output` was not written.
///
/// # Safety
/// `controller` is null or any pointer (it is checked against the live handles); `input` is null
/// or readable; `output` is null or writable.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn steerfeel_controller_step(
    controller: *mut SteerfeelController,
    input: *const SteerfeelInput,
    output: *mut SteerfeelOutput,
) -> SteerfeelStatus {
    guard(|| {
        // SAFETY: the handle is checked against the live set; exclusive use is the caller's duty.
        let c = unsafe { controller_mut(controller) }?;
        if input.is_null() {
            return Err(FfiError::NullPointer("input"));
        }
        if output.is_null() {
            return Err(FfiError::NullPointer("output"));
        }
        // SAFETY: non-null and readable by the caller's promise; `SteerfeelInput` is plain data
        // valid for every bit pattern (f64s and a u32).
        let input = unsafe { input.read_unaligned() };
        let out = c.inner.step(&input)?;
        // SAFETY: non-null and writable by the caller's promise.
        unsafe { output.write_unaligned(out) };
        if out.status == SteerfeelControllerStatus::Fault {
            set_last_error(&format!(
                "input fault: `{}` is {}; the assist command ramps to zero",
                out.fault_input.field_name(),
                match out.fault_kind {
                    crate::types::SteerfeelFaultKind::NonFinite => "not finite",
                    _ => "outside the calibration's input_limits",
                }
            ));
            return Ok(SteerfeelStatus::InputFault);
        }
        Ok(SteerfeelStatus::Ok)
    })
}

/// Puts the controller back into its state right after creation (fresh, fully on the creation
/// style's map; the next step starts from its measurements).
///
/// # Safety
/// `controller` is null or any pointer (it is checked against the live handles).
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn steerfeel_controller_reset(
    controller: *mut SteerfeelController,
) -> SteerfeelStatus {
    guard(|| {
        // SAFETY: the handle is checked against the live set; exclusive use is the caller's duty.
        let c = unsafe { controller_mut(controller) }?;
        c.inner.reset();
        Ok(SteerfeelStatus::Ok)
    })
}

/// Releases a controller. A null handle is a no-op (`OK`); a handle that is not live (foreign or
/// already freed) is `INVALID_HANDLE` and nothing is freed.
///
/// # Safety
/// `controller` is null or any pointer; no other thread uses it during the call.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn steerfeel_controller_free(
    controller: *mut SteerfeelController,
) -> SteerfeelStatus {
    guard(|| {
        if controller.is_null() {
            return Ok(SteerfeelStatus::Ok);
        }
        if !live().remove(&(controller as usize)) {
            return Err(FfiError::InvalidHandle);
        }
        // SAFETY: the address was live, so it came from `Box::into_raw` and is freed only here,
        // once (it has just left the live set).
        drop(unsafe { Box::from_raw(controller) });
        Ok(SteerfeelStatus::Ok)
    })
}

/// The text of the last call's failure on this thread, or `""` after a successful call. The
/// string belongs to the library and stays valid until the next `steerfeel_*` call on this thread.
// SAFETY: `no_mangle` on a `steerfeel_`-prefixed name no other library exports.
#[allow(unsafe_code)]
#[no_mangle]
pub extern "C" fn steerfeel_last_error() -> *const c_char {
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}

/// A fixed description of a status code (`"unknown status"` for a code that is none), a static
/// string.
// SAFETY: `no_mangle` on a `steerfeel_`-prefixed name no other library exports.
#[allow(unsafe_code)]
#[no_mangle]
pub extern "C" fn steerfeel_status_description(status: u32) -> *const c_char {
    SteerfeelStatus::from_code(status)
        .map_or(c"unknown status", SteerfeelStatus::description)
        .as_ptr()
}

/// The library's version, a static string such as `"0.1.0"`.
// SAFETY: `no_mangle` on a `steerfeel_`-prefixed name no other library exports.
#[allow(unsafe_code)]
#[no_mangle]
pub extern "C" fn steerfeel_version() -> *const c_char {
    const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), "\0");
    VERSION.as_ptr().cast()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn last_error_text() -> String {
        LAST_ERROR.with(|e| e.borrow().to_str().unwrap().to_string())
    }

    #[test]
    fn a_panic_is_caught_and_reported_as_internal() {
        let status = guard(|| -> Result<SteerfeelStatus, FfiError> { panic!("boom {}", 42) });
        assert_eq!(status, SteerfeelStatus::Internal);
        assert!(
            last_error_text().contains("boom 42"),
            "{}",
            last_error_text()
        );
        let status = guard(|| Ok(SteerfeelStatus::Ok));
        assert_eq!(status, SteerfeelStatus::Ok);
        assert_eq!(last_error_text(), "");
    }
}

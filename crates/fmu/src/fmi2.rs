//! The FMI 2.0 Co-Simulation functions (common and CS, as `fmi2Functions.h` names them).
//!
//! Timing: `fmi2DoStep(t, h)` takes `h` = n x 1 ms (n >= 1; any other `h` is `fmi2Error`) and runs n
//! controller steps on the inputs set before the call (held through the step); the outputs are those
//! of the last of them. So the output after `fmi2DoStep(t, 0.001)` is the command of the controller
//! step whose inputs were set at `t`: a native 1 kHz log's row k (time k ms) is reproduced by setting
//! its `ecu_` inputs at t = (k - 1) ms and reading the outputs at k ms.
//!
//! The FMU state functions, directional derivatives, input and output derivatives and
//! `fmi2CancelStep` make no sense here: they log why and return `fmi2Error`. No panic crosses the
//! boundary; null and unknown instances are refused.

use crate::resources::{FmuResources, RESOURCE_FILE};
use crate::variables::{
    parameter_values, real_outputs, with_parameters, ACTIVE_STYLE_VR, FAULT_INPUT_VR, INPUTS,
    INPUT_VR, PARAMETERS, PARAMETER_VR, REAL_OUTPUTS, REAL_OUTPUT_VR, STATUS_VR, STYLE_VR,
};
use std::collections::BTreeSet;
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
#[cfg(test)]
use std::path::PathBuf;
use std::sync::Mutex;
use steerfeel_core::{Calibration, Style};
use steerfeel_ffi::{
    Controller, SteerfeelControllerStatus, SteerfeelFaultInput, SteerfeelFaultKind, SteerfeelInput,
    SteerfeelOutput, SteerfeelStyle,
};

/// `fmi2Status`.
pub type Fmi2Status = c_int;
/// `fmi2OK`.
pub const FMI2_OK: Fmi2Status = 0;
/// `fmi2Warning`.
pub const FMI2_WARNING: Fmi2Status = 1;
/// `fmi2Discard`.
pub const FMI2_DISCARD: Fmi2Status = 2;
/// `fmi2Error`.
pub const FMI2_ERROR: Fmi2Status = 3;
/// `fmi2Fatal`.
pub const FMI2_FATAL: Fmi2Status = 4;
/// `fmi2CoSimulation` (`fmi2Type`).
const FMI2_CO_SIMULATION: c_int = 1;
/// The controller period, s.
const PERIOD_S: f64 = steerfeel_ffi::abi::STEERFEEL_PERIOD_S;

/// `fmi2CallbackLogger`.
pub type Logger = unsafe extern "C" fn(
    env: *mut c_void,
    instance_name: *const c_char,
    status: Fmi2Status,
    category: *const c_char,
    message: *const c_char,
    ...
);

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct CallbackFunctions {
    /// `logger`.
    pub logger: Option<Logger>,
    /// `allocateMemory` (unused).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `freeMemory` (unused).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// `stepFinished` (unused: steps are synchronous).
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    /// `componentEnvironment`.
    pub component_environment: *mut c_void,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Instantiated,
    Initialization,
    Stepping,
    Terminated,
}

/// One FMU instance.
pub struct Instance {
    name: CString,
    logger: Option<Logger>,
    env: *mut c_void,
    logging_on: bool,
    base: Calibration,
    base_style: Style,
    parameters: [f64; PARAMETERS.len()],
    style: Style,
    inputs: [f64; 7],
    output: SteerfeelOutput,
    controller: Option<Controller>,
    mode: Mode,
    time_s: f64,
    faulted: bool,
}

fn initial_output(style: Style) -> SteerfeelOutput {
    SteerfeelOutput {
        assist_command_nm: 0.0,
        unlimited_assist_command_nm: 0.0,
        hand_torque_nm: 0.0,
        intended_torque_nm: 0.0,
        intensity_mps2: 0.0,
        target_intensity_mps2: 0.0,
        target_steering_wheel_angle_rad: 0.0,
        position_reference_rad: 0.0,
        style_blend_weight: 1.0,
        status: SteerfeelControllerStatus::Ok,
        fault_input: SteerfeelFaultInput::None,
        fault_kind: SteerfeelFaultKind::None,
        active_style: SteerfeelStyle::from(style),
    }
}

impl Instance {
    #[allow(unsafe_code)]
    fn log(&self, status: Fmi2Status, category: &CStr, message: &str) {
        if !self.logging_on && status == FMI2_OK {
            return;
        }
        if let Some(logger) = self.logger {
            let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
            // SAFETY: the importer's logger, called as fmi2CallbackLogger with a "%s" format and
            // one NUL-terminated string argument, so the message is never read as a format.
            unsafe {
                logger(
                    self.env,
                    self.name.as_ptr(),
                    status,
                    category.as_ptr(),
                    c"%s".as_ptr(),
                    msg.as_ptr(),
                )
            };
        }
    }

    fn error(&self, message: &str) -> Fmi2Status {
        self.log(FMI2_ERROR, c"logStatusError", message);
        FMI2_ERROR
    }

    fn reset(&mut self) {
        self.parameters = parameter_values(&self.base);
        self.style = self.base_style;
        self.inputs = [0.0; 7];
        self.output = initial_output(self.base_style);
        self.controller = None;
        self.mode = Mode::Instantiated;
        self.time_s = 0.0;
        self.faulted = false;
    }

    fn exit_initialization(&mut self) -> Fmi2Status {
        if self.mode != Mode::Initialization {
            return self.error("fmi2ExitInitializationMode outside initialization mode");
        }
        let calibration = with_parameters(&self.base, &self.parameters);
        match Controller::new(&calibration, self.style) {
            Ok(c) => {
                self.controller = Some(c);
                self.output = initial_output(self.style);
                self.mode = Mode::Stepping;
                FMI2_OK
            }
            Err(e) => self.error(&format!("the parameters give an invalid calibration: {e}")),
        }
    }

    fn do_step(&mut self, current_s: f64, step_s: f64) -> Fmi2Status {
        if self.mode != Mode::Stepping {
            return self
                .error("fmi2DoStep before fmi2ExitInitializationMode or after fmi2Terminate");
        }
        let steps = (step_s / PERIOD_S).round();
        if !(step_s.is_finite()
            && steps >= 1.0
            && (step_s - steps * PERIOD_S).abs() <= 1e-9 * step_s.max(PERIOD_S))
        {
            return self.error(&format!(
                "communication step {step_s} s is not a positive multiple of the controller's 1 ms period"
            ));
        }
        let Some(controller) = self.controller.as_mut() else {
            return self.error("no controller (initialization failed)");
        };
        let [t, a, r, c, v, ay, yaw] = self.inputs;
        let input = SteerfeelInput {
            torsion_bar_torque_nm: t,
            steering_wheel_angle_rad: a,
            steering_wheel_rate_radps: r,
            column_angle_rad: c,
            speed_mps: v,
            lateral_accel_mps2: ay,
            yaw_rate_radps: yaw,
            style: self.style as u32,
        };
        for _ in 0..steps as u64 {
            match controller.step(&input) {
                Ok(out) => self.output = out,
                Err(e) => return self.error(&e.to_string()),
            }
        }
        let faulted = self.output.status == SteerfeelControllerStatus::Fault;
        if faulted && !self.faulted {
            let msg = format!(
                "t = {current_s} s: input fault on `{}`; the assist command ramps to zero",
                self.output.fault_input.field_name()
            );
            self.log(FMI2_WARNING, c"logStatusWarning", &msg);
        }
        self.faulted = faulted;
        self.time_s = current_s + step_s;
        FMI2_OK
    }

    fn get_real(&self, vr: u32) -> Option<f64> {
        let out = real_outputs(&self.output);
        if let Some(i) = vr
            .checked_sub(INPUT_VR)
            .filter(|i| (*i as usize) < INPUTS.len())
        {
            Some(self.inputs[i as usize])
        } else if let Some(i) = vr
            .checked_sub(REAL_OUTPUT_VR)
            .filter(|i| (*i as usize) < REAL_OUTPUTS.len())
        {
            Some(out[i as usize])
        } else {
            vr.checked_sub(PARAMETER_VR)
                .and_then(|i| self.parameters.get(i as usize).copied())
        }
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        if let Some(i) = vr
            .checked_sub(INPUT_VR)
            .filter(|i| (*i as usize) < INPUTS.len())
        {
            self.inputs[i as usize] = value;
            return Ok(());
        }
        if let Some(i) = vr
            .checked_sub(PARAMETER_VR)
            .filter(|i| (*i as usize) < PARAMETERS.len())
        {
            let name = PARAMETERS[i as usize].name;
            if !matches!(self.mode, Mode::Instantiated | Mode::Initialization) {
                return Err(format!(
                    "parameter `{name}` is fixed: set it before fmi2ExitInitializationMode"
                ));
            }
            self.parameters[i as usize] = value;
            return Ok(());
        }
        Err(format!(
            "value reference {vr} is not a settable Real variable"
        ))
    }

    fn get_integer(&self, vr: u32) -> Option<c_int> {
        match vr {
            STATUS_VR => Some(self.output.status as c_int),
            FAULT_INPUT_VR => Some(self.output.fault_input as c_int),
            ACTIVE_STYLE_VR => Some(self.output.active_style as c_int),
            STYLE_VR => Some(self.style.index() as c_int),
            _ => None,
        }
    }

    fn set_integer(&mut self, vr: u32, value: c_int) -> Result<(), String> {
        if vr != STYLE_VR {
            return Err(format!(
                "value reference {vr} is not a settable Integer variable"
            ));
        }
        let style = usize::try_from(value)
            .ok()
            .and_then(Style::from_index)
            .ok_or_else(|| {
                format!("style {value} is not 0 aggressive, 1 normal or 2 conservative")
            })?;
        self.style = style;
        Ok(())
    }
}

/// Addresses of the live instances.
static LIVE: Mutex<BTreeSet<usize>> = Mutex::new(BTreeSet::new());

fn live() -> std::sync::MutexGuard<'static, BTreeSet<usize>> {
    // Only inserted into and removed from: a poisoned lock still holds a valid set.
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Runs `body` on the live instance behind `c`; `fmi2Error` for null or unknown instances and
/// `fmi2Fatal` for a caught panic.
#[allow(unsafe_code)]
fn with_instance(c: *mut c_void, body: impl FnOnce(&mut Instance) -> Fmi2Status) -> Fmi2Status {
    if c.is_null() || !live().contains(&(c as usize)) {
        return FMI2_ERROR;
    }
    // SAFETY: the address is live, so it came from `Box::into_raw` in `fmi2Instantiate` and was not
    // freed; FMI 2.0 forbids concurrent calls on one instance, so the borrow is exclusive.
    let instance = unsafe { &mut *c.cast::<Instance>() };
    catch_unwind(AssertUnwindSafe(|| body(instance))).unwrap_or(FMI2_FATAL)
}

/// The `nvr` value references at `vr`, or an error when `vr` is null with `nvr > 0`.
///
/// # Safety
/// `vr` is null or points to `nvr` readable values.
#[allow(unsafe_code)]
unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: non-null; the importer promises `n` readable elements.
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// `ptr` is null or points to `n` writable values.
#[allow(unsafe_code)]
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: non-null; the importer promises `n` writable elements.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// The local path of a `file:` URI (`file:///a/b`, `file:/a/b`, `file://localhost/a/b`),
/// percent-decoded.
pub fn path_of_file_uri(uri: &str) -> Option<std::path::PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let rest = match rest.strip_prefix("//") {
        Some(r) => r.strip_prefix("localhost").unwrap_or(r),
        None => rest,
    };
    if !rest.starts_with('/') {
        return None;
    }
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(std::path::PathBuf::from(String::from_utf8(out).ok()?))
}

fn load_resources(location: &str) -> Result<FmuResources, String> {
    let dir = path_of_file_uri(location)
        .ok_or_else(|| format!("resource location `{location}` is not a local file: URI"))?;
    let path = dir.join(RESOURCE_FILE);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// `fmi2GetTypesPlatform`.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: the FMI-mandated name; an FMU library exports one set of fmi2 functions.
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2SetDebugLogging`: turns the logging of `fmi2OK` messages on or off (warnings and errors
/// are always logged).
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    logging_on: c_int,
    _n_categories: usize,
    _categories: *const *const c_char,
) -> Fmi2Status {
    with_instance(c, |i| {
        i.logging_on = logging_on != 0;
        FMI2_OK
    })
}

/// `fmi2Instantiate`: reads `resources/steerfeel.toml`, checks the GUID; NULL on any failure
/// (logged when a logger was given).
///
/// # Safety
/// The string arguments are null or NUL-terminated; `functions` is null or a valid
/// `fmi2CallbackFunctions`.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    fmu_guid: *const c_char,
    fmu_resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> *mut c_void {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: null or a valid struct by the importer's promise.
        let callbacks = unsafe { functions.as_ref() };
        let text = |p: *const c_char| {
            // SAFETY: null or NUL-terminated by the importer's promise.
            (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
        };
        let name = text(instance_name).unwrap_or_default();
        let mut instance = Instance {
            name: CString::new(name).unwrap_or_default(),
            logger: callbacks.and_then(|f| f.logger),
            env: callbacks.map_or(std::ptr::null_mut(), |f| f.component_environment),
            logging_on: logging_on != 0,
            base: Calibration::default(),
            base_style: Style::Normal,
            parameters: parameter_values(&Calibration::default()),
            style: Style::Normal,
            inputs: [0.0; 7],
            output: initial_output(Style::Normal),
            controller: None,
            mode: Mode::Instantiated,
            time_s: 0.0,
            faulted: false,
        };
        if fmu_type != FMI2_CO_SIMULATION {
            instance.error("this FMU supports Co-Simulation only");
            return None;
        }
        let resources = match text(fmu_resource_location)
            .ok_or_else(|| "no resource location".to_string())
            .and_then(|l| load_resources(&l))
        {
            Ok(r) => r,
            Err(e) => {
                instance.error(&e);
                return None;
            }
        };
        if text(fmu_guid).as_deref() != Some(resources.guid.as_str()) {
            instance.error(&format!(
                "GUID {:?} does not match the FMU's {}",
                text(fmu_guid),
                resources.guid
            ));
            return None;
        }
        let Some(style) = resources.start_style() else {
            instance.error(&format!("resources: unknown style `{}`", resources.style));
            return None;
        };
        if let Err(e) = resources.calibration.validate() {
            instance.error(&format!("resources: {e}"));
            return None;
        }
        instance.base = resources.calibration;
        instance.base_style = style;
        instance.reset();
        let ptr = Box::into_raw(Box::new(instance));
        live().insert(ptr as usize);
        Some(ptr.cast::<c_void>())
    }));
    result.ok().flatten().unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`: null and unknown instances are ignored.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if c.is_null() || !live().remove(&(c as usize)) {
        return;
    }
    // SAFETY: the address was live (from `Box::into_raw`) and has just left the set: freed once.
    let _ = catch_unwind(|| drop(unsafe { Box::from_raw(c.cast::<Instance>()) }));
}

/// `fmi2SetupExperiment`: the start time is accepted; the tolerance and stop time are unused.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tolerance_defined: c_int,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: c_int,
    _stop_time: f64,
) -> Fmi2Status {
    with_instance(c, |i| {
        if i.mode != Mode::Instantiated {
            return i.error("fmi2SetupExperiment after initialization");
        }
        i.time_s = start_time;
        FMI2_OK
    })
}

/// `fmi2EnterInitializationMode`.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> Fmi2Status {
    with_instance(c, |i| {
        if i.mode != Mode::Instantiated {
            return i.error("fmi2EnterInitializationMode twice");
        }
        i.mode = Mode::Initialization;
        FMI2_OK
    })
}

/// `fmi2ExitInitializationMode`: builds the controller from the baked calibration and the
/// parameters; `fmi2Error` (the log names the field) when they fail validation.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> Fmi2Status {
    with_instance(c, Instance::exit_initialization)
}

/// `fmi2Terminate`.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub extern "C" fn fmi2Terminate(c: *mut c_void) -> Fmi2Status {
    with_instance(c, |i| {
        i.mode = Mode::Terminated;
        FMI2_OK
    })
}

/// `fmi2Reset`: back to the state right after `fmi2Instantiate` (parameters to their start values).
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub extern "C" fn fmi2Reset(c: *mut c_void) -> Fmi2Status {
    with_instance(c, |i| {
        i.reset();
        FMI2_OK
    })
}

/// `fmi2GetReal`.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements (or are null with `nvr` 0).
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void,
    vr: *const c_uint,
    nvr: usize,
    value: *mut f64,
) -> Fmi2Status {
    with_instance(c, |i| {
        // SAFETY: the importer's promise on the arrays.
        let (Some(vr), Some(value)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            return i.error("fmi2GetReal: null array");
        };
        for (r, v) in vr.iter().zip(value.iter_mut()) {
            match i.get_real(*r) {
                Some(x) => *v = x,
                None => return i.error(&format!("fmi2GetReal: unknown value reference {r}")),
            }
        }
        FMI2_OK
    })
}

/// `fmi2GetInteger` (the status, fault input, active style and style).
///
/// # Safety
/// As `fmi2GetReal`.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub unsafe extern "C" fn fmi2GetInteger(
    c: *mut c_void,
    vr: *const c_uint,
    nvr: usize,
    value: *mut c_int,
) -> Fmi2Status {
    with_instance(c, |i| {
        // SAFETY: the importer's promise on the arrays.
        let (Some(vr), Some(value)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            return i.error("fmi2GetInteger: null array");
        };
        for (r, v) in vr.iter().zip(value.iter_mut()) {
            match i.get_integer(*r) {
                Some(x) => *v = x,
                None => return i.error(&format!("fmi2GetInteger: unknown value reference {r}")),
            }
        }
        FMI2_OK
    })
}

/// `fmi2GetBoolean`: the FMU has no Boolean variables.
///
/// # Safety
/// As `fmi2GetReal`.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub unsafe extern "C" fn fmi2GetBoolean(
    c: *mut c_void,
    _vr: *const c_uint,
    nvr: usize,
    _value: *mut c_int,
) -> Fmi2Status {
    with_instance(c, |i| {
        if nvr == 0 {
            FMI2_OK
        } else {
            i.error("fmi2GetBoolean: the FMU has no Boolean variables")
        }
    })
}

/// `fmi2GetString`: the FMU has no String variables.
///
/// # Safety
/// As `fmi2GetReal`.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub unsafe extern "C" fn fmi2GetString(
    c: *mut c_void,
    _vr: *const c_uint,
    nvr: usize,
    _value: *mut *const c_char,
) -> Fmi2Status {
    with_instance(c, |i| {
        if nvr == 0 {
            FMI2_OK
        } else {
            i.error("fmi2GetString: the FMU has no String variables")
        }
    })
}

/// `fmi2SetReal` (inputs at any time; calibration parameters before `fmi2ExitInitializationMode`).
///
/// # Safety
/// As `fmi2GetReal`.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void,
    vr: *const c_uint,
    nvr: usize,
    value: *const f64,
) -> Fmi2Status {
    with_instance(c, |i| {
        // SAFETY: the importer's promise on the arrays.
        let (Some(vr), Some(value)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) })
        else {
            return i.error("fmi2SetReal: null array");
        };
        for (r, v) in vr.iter().zip(value) {
            if let Err(e) = i.set_real(*r, *v) {
                return i.error(&format!("fmi2SetReal: {e}"));
            }
        }
        FMI2_OK
    })
}

/// `fmi2SetInteger` (the style, at any time).
///
/// # Safety
/// As `fmi2GetReal`.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub unsafe extern "C" fn fmi2SetInteger(
    c: *mut c_void,
    vr: *const c_uint,
    nvr: usize,
    value: *const c_int,
) -> Fmi2Status {
    with_instance(c, |i| {
        // SAFETY: the importer's promise on the arrays.
        let (Some(vr), Some(value)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) })
        else {
            return i.error("fmi2SetInteger: null array");
        };
        for (r, v) in vr.iter().zip(value) {
            if let Err(e) = i.set_integer(*r, *v) {
                return i.error(&format!("fmi2SetInteger: {e}"));
            }
        }
        FMI2_OK
    })
}

/// `fmi2SetBoolean`: the FMU has no Boolean variables.
///
/// # Safety
/// As `fmi2GetReal`.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub unsafe extern "C" fn fmi2SetBoolean(
    c: *mut c_void,
    _vr: *const c_uint,
    nvr: usize,
    _value: *const c_int,
) -> Fmi2Status {
    with_instance(c, |i| {
        if nvr == 0 {
            FMI2_OK
        } else {
            i.error("fmi2SetBoolean: the FMU has no Boolean variables")
        }
    })
}

/// `fmi2SetString`: the FMU has no String variables.
///
/// # Safety
/// As `fmi2GetReal`.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub unsafe extern "C" fn fmi2SetString(
    c: *mut c_void,
    _vr: *const c_uint,
    nvr: usize,
    _value: *const *const c_char,
) -> Fmi2Status {
    with_instance(c, |i| {
        if nvr == 0 {
            FMI2_OK
        } else {
            i.error("fmi2SetString: the FMU has no String variables")
        }
    })
}

/// `fmi2DoStep`: see the module documentation for the timing.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub extern "C" fn fmi2DoStep(
    c: *mut c_void,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: c_int,
) -> Fmi2Status {
    with_instance(c, |i| {
        i.do_step(current_communication_point, communication_step_size)
    })
}

/// Defines an fmi2 function that makes no sense for this FMU: it logs why and returns `fmi2Error`.
macro_rules! unsupported {
    ($name:ident ( $($arg:ident : $ty:ty),* ) $why:literal) => {
        #[doc = concat!("`", stringify!($name), "`: not supported (", $why, "); `fmi2Error`.")]
        #[allow(unsafe_code)]
        #[no_mangle] // SAFETY: the FMI-mandated name.
        pub extern "C" fn $name(c: *mut c_void, $(_: $ty),*) -> Fmi2Status {
            $( let _ = stringify!($arg); )*
            with_instance(c, |i| i.error(concat!(stringify!($name), " is not supported: ", $why)))
        }
    };
}

unsupported!(fmi2GetFMUstate(state: *mut *mut c_void) "canGetAndSetFMUstate is false");
unsupported!(fmi2SetFMUstate(state: *mut c_void) "canGetAndSetFMUstate is false");
unsupported!(fmi2FreeFMUstate(state: *mut *mut c_void) "canGetAndSetFMUstate is false");
unsupported!(fmi2SerializedFMUstateSize(state: *mut c_void, size: *mut usize) "canSerializeFMUstate is false");
unsupported!(fmi2SerializeFMUstate(state: *mut c_void, bytes: *mut c_char, size: usize) "canSerializeFMUstate is false");
unsupported!(fmi2DeSerializeFMUstate(bytes: *const c_char, size: usize, state: *mut *mut c_void) "canSerializeFMUstate is false");
unsupported!(fmi2GetDirectionalDerivative(unknown: *const c_uint, n_unknown: usize, known: *const c_uint, n_known: usize, dv_known: *const f64, dv_unknown: *mut f64) "providesDirectionalDerivative is false");
unsupported!(fmi2SetRealInputDerivatives(vr: *const c_uint, nvr: usize, order: *const c_int, value: *const f64) "canInterpolateInputs is false: inputs are held");
unsupported!(fmi2GetRealOutputDerivatives(vr: *const c_uint, nvr: usize, order: *const c_int, value: *mut f64) "maxOutputDerivativeOrder is 0");
unsupported!(fmi2CancelStep() "fmi2DoStep is synchronous");
unsupported!(fmi2GetStatus(kind: c_int, value: *mut c_int) "fmi2DoStep is synchronous and never pending");
unsupported!(fmi2GetIntegerStatus(kind: c_int, value: *mut c_int) "no integer status is defined");
unsupported!(fmi2GetStringStatus(kind: c_int, value: *mut *const c_char) "fmi2DoStep is never pending");

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` (2) gives the time after the last step.
///
/// # Safety
/// `value` is null or writable.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: *mut c_void,
    kind: c_int,
    value: *mut f64,
) -> Fmi2Status {
    with_instance(c, |i| {
        if kind != 2 || value.is_null() {
            return i
                .error("fmi2GetRealStatus: only fmi2LastSuccessfulTime, into a non-null pointer");
        }
        // SAFETY: non-null and writable by the importer's promise.
        unsafe { value.write(i.time_s) };
        FMI2_OK
    })
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` (3) is always false (the FMU never ends a run).
///
/// # Safety
/// `value` is null or writable.
#[allow(unsafe_code)]
#[no_mangle] // SAFETY: as above.
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: *mut c_void,
    kind: c_int,
    value: *mut c_int,
) -> Fmi2Status {
    with_instance(c, |i| {
        if kind != 3 || value.is_null() {
            return i.error("fmi2GetBooleanStatus: only fmi2Terminated, into a non-null pointer");
        }
        // SAFETY: non-null and writable by the importer's promise.
        unsafe { value.write(0) };
        FMI2_OK
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_become_paths() {
        for (uri, path) in [
            ("file:///tmp/x/resources", "/tmp/x/resources"),
            ("file:/tmp/x/resources/", "/tmp/x/resources/"),
            ("file://localhost/tmp/a%20b", "/tmp/a b"),
        ] {
            assert_eq!(path_of_file_uri(uri), Some(PathBuf::from(path)), "{uri}");
        }
        for bad in [
            "http://host/x",
            "file://host/x",
            "file:relative",
            "file:///bad%zz",
            "/tmp",
        ] {
            assert_eq!(path_of_file_uri(bad), None, "{bad}");
        }
    }

    #[test]
    fn null_and_unknown_instances_are_errors() {
        let mut junk = [0u8; 64];
        for c in [std::ptr::null_mut(), junk.as_mut_ptr().cast::<c_void>()] {
            assert_eq!(fmi2EnterInitializationMode(c), FMI2_ERROR);
            assert_eq!(fmi2DoStep(c, 0.0, 0.001, 1), FMI2_ERROR);
            assert_eq!(fmi2Reset(c), FMI2_ERROR);
            fmi2FreeInstance(c);
        }
        assert_eq!(junk, [0u8; 64]);
    }
}

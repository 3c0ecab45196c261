//! The exported FMI 2.0 Co-Simulation C API.
//!
//! Every entry point
//! - checks the instance pointer (null, or not made by `fmi2Instantiate`: `fmi2Error`);
//! - checks that the call is legal in the current state of the standard's state machine
//!   (section 4.2.4; the masks below), otherwise `fmi2Error` and a logged
//!   "illegal call sequence" message;
//! - runs under `catch_unwind`: a panic never crosses the C boundary, it becomes `fmi2Fatal`
//!   (the instance can then only be freed);
//! - turns an error into `fmi2Error`, one message to the logger, and the instance's `error`
//!   state, from which `fmi2Reset`, `fmi2SetFMUstate` and `fmi2FreeInstance` lead out.
//!
//! All state lives in the instance, so instances in one process are independent. The one
//! global is the counter that numbers FMU states (below).
//!
//! # FMU states
//! An `fmi2FMUstate` is an opaque handle, not an address: a number from a process-wide counter
//! that never repeats, under which the instance keeps its saved copy of the slave. Every call
//! that takes a state looks the handle up among the instance's own live states and never
//! dereferences it, so a freed state, another instance's or a made-up pointer is an
//! `fmi2Error` naming the function. The states an instance still holds are freed with it by
//! `fmi2FreeInstance`; `fmi2Reset` leaves them.
//!
//! # Safety
//! The functions are called from C. Pointers must satisfy the FMI 2.0 standard: a component
//! returned by `fmi2Instantiate` and not yet freed, arrays of the given lengths, NUL-terminated
//! strings.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::collections::HashMap;
use std::ffi::{c_char, c_int, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::description::{guid, LOG_CATEGORIES};
use crate::ffi::*;
use crate::slave::{path_from_file_uri, FmuError, Slave, State, StateMask, Value};
use crate::variables::VarType;

const MAGIC: u64 = 0x7264_7765_6172_666d;

/// The next `fmi2FMUstate` handle (0 is never one: it reads as a null pointer).
static NEXT_STATE: AtomicUsize = AtomicUsize::new(1);

const fn mask(states: &[State]) -> StateMask {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i].bit();
        i += 1;
    }
    m
}

use State::{
    Error as ErrorState, InitializationMode, Instantiated, StepCanceled, StepComplete, StepFailed,
    Terminated,
};

/// Every state but fatal.
const ANY: StateMask = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    ErrorState,
]);
const GET: StateMask = mask(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    ErrorState,
]);
const SET: StateMask = mask(&[Instantiated, InitializationMode, StepComplete]);
const STATUS: StateMask = mask(&[StepComplete, StepFailed, Terminated]);

/// An FMU instance (what `fmi2Component` points to).
pub struct Instance {
    magic: u64,
    name: CString,
    callbacks: Fmi2CallbackFunctions,
    logging_on: bool,
    categories: [bool; LOG_CATEGORIES.len()],
    slave: Slave,
    /// Saved slaves by `fmi2FMUstate` handle: the states handed out and not yet freed.
    states: HashMap<usize, Slave>,
}

fn log_with(
    callbacks: &Fmi2CallbackFunctions,
    name: &CStr,
    status: Fmi2Status,
    category: &str,
    message: &str,
) {
    let Some(logger) = callbacks.logger else {
        return;
    };
    let category = CString::new(category).unwrap_or_default();
    let message = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
    // SAFETY: the logger comes from the master's callback struct; the format "%s" takes
    // exactly the one C-string argument passed.
    unsafe {
        logger(
            callbacks.component_environment,
            name.as_ptr(),
            status as c_int,
            category.as_ptr(),
            c"%s".as_ptr(),
            message.as_ptr(),
        );
    }
}

impl Instance {
    fn category_on(&self, category: &str) -> bool {
        LOG_CATEGORIES
            .iter()
            .position(|(c, _)| *c == category)
            .is_some_and(|i| self.categories[i])
    }

    /// Errors are always logged; everything else when logging is on for its category.
    fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        if category == "logStatusError" || (self.logging_on && self.category_on(category)) {
            log_with(&self.callbacks, &self.name, status, category, message);
        }
    }

    /// The handle of a live state of this instance (never dereferenced).
    fn live_state(&self, state: Fmi2FmuState, function: &'static str) -> Result<usize, FmuError> {
        if state.is_null() {
            return Err(FmuError::NullPointer {
                function,
                argument: "FMUstate",
            });
        }
        let handle = state.addr();
        if self.states.contains_key(&handle) {
            Ok(handle)
        } else {
            Err(FmuError::UnknownFmuState { function })
        }
    }

    fn flush_events(&mut self) {
        let events = std::mem::take(&mut self.slave.events);
        for (category, message) in events {
            self.log(Fmi2Status::Ok, category, &message);
        }
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// The common frame of every entry point that takes an instance.
unsafe fn entry(
    c: Fmi2Component,
    function: &'static str,
    allowed: StateMask,
    body: impl FnOnce(&mut Instance) -> Result<Fmi2Status, FmuError>,
) -> Fmi2Status {
    if c.is_null() {
        return Fmi2Status::Error;
    }
    // SAFETY: c was returned by fmi2Instantiate (FMI contract); the magic number catches
    // most pointers that were not.
    let inst = unsafe { &mut *(c as *mut Instance) };
    if inst.magic != MAGIC {
        return Fmi2Status::Error;
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        let state = inst.slave.state;
        if state.bit() & allowed == 0 {
            return Err(FmuError::IllegalCall { function, state });
        }
        body(inst)
    }));
    match result {
        Ok(Ok(status)) => {
            inst.flush_events();
            status
        }
        Ok(Err(e)) => {
            inst.flush_events();
            if inst.slave.state != State::Fatal {
                inst.slave.state = ErrorState;
            }
            inst.log(Fmi2Status::Error, "logStatusError", &e.to_string());
            Fmi2Status::Error
        }
        Err(payload) => {
            inst.slave.state = State::Fatal;
            let message = format!(
                "{function}: internal error: {}",
                panic_message(payload.as_ref())
            );
            let _ = catch_unwind(AssertUnwindSafe(|| {
                inst.log(Fmi2Status::Fatal, "logStatusError", &message)
            }));
            Fmi2Status::Fatal
        }
    }
}

unsafe fn slice<'a, T>(
    p: *const T,
    n: usize,
    function: &'static str,
    argument: &'static str,
) -> Result<&'a [T], FmuError> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(FmuError::NullPointer { function, argument })
    } else {
        // SAFETY: the caller passes an array of n elements (FMI contract).
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

unsafe fn slice_mut<'a, T>(
    p: *mut T,
    n: usize,
    function: &'static str,
    argument: &'static str,
) -> Result<&'a mut [T], FmuError> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(FmuError::NullPointer { function, argument })
    } else {
        // SAFETY: the caller passes an array of n elements (FMI contract).
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

const OK: Result<Fmi2Status, FmuError> = Ok(Fmi2Status::Ok);

// ---------------------------------------------------------------------------------------------
// Inquire platform and version, logging

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    unsafe {
        entry(c, F, ANY, |inst| {
            let names = slice(categories, n_categories, F, "categories")?;
            let on = logging_on != FMI2_FALSE;
            if names.is_empty() {
                inst.categories = [on; LOG_CATEGORIES.len()];
            }
            for &name in names {
                if name.is_null() {
                    return Err(FmuError::NullPointer {
                        function: F,
                        argument: "categories[i]",
                    });
                }
                // SAFETY: a NUL-terminated string (FMI contract).
                let name = CStr::from_ptr(name).to_string_lossy();
                let i = LOG_CATEGORIES
                    .iter()
                    .position(|(c, _)| *c == name)
                    .ok_or_else(|| FmuError::UnknownLogCategory {
                        function: F,
                        category: name.to_string(),
                    })?;
                inst.categories[i] = on;
            }
            inst.logging_on = on || inst.categories.iter().any(|&b| b);
            OK
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Creation and destruction

unsafe fn instantiate(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    if functions.is_null() {
        return ptr::null_mut();
    }
    // SAFETY: a valid callback struct (FMI contract); copied, the master may free its own.
    let callbacks = unsafe { *functions };
    let fail = |name: &CStr, message: String| {
        log_with(
            &callbacks,
            name,
            Fmi2Status::Error,
            "logStatusError",
            &message,
        );
        ptr::null_mut()
    };
    if instance_name.is_null() {
        return fail(
            c"",
            "fmi2Instantiate: instanceName is a null pointer".into(),
        );
    }
    // SAFETY: NUL-terminated (FMI contract).
    let name = unsafe { CStr::from_ptr(instance_name) }.to_owned();
    if name.as_bytes().is_empty() {
        return fail(&name, "fmi2Instantiate: instanceName is empty".into());
    }
    if fmu_type != FMI2_CO_SIMULATION {
        let kind = if fmu_type == FMI2_MODEL_EXCHANGE {
            "model exchange"
        } else {
            "an unknown fmuType"
        };
        return fail(
            &name,
            format!("fmi2Instantiate: this FMU supports co-simulation only, not {kind}"),
        );
    }
    let expected = guid();
    if fmu_guid.is_null() {
        return fail(&name, "fmi2Instantiate: fmuGUID is a null pointer".into());
    }
    // SAFETY: NUL-terminated (FMI contract).
    let given = unsafe { CStr::from_ptr(fmu_guid) }
        .to_string_lossy()
        .into_owned();
    if given.trim().is_empty() {
        return fail(
            &name,
            format!("fmi2Instantiate: fmuGUID is empty; it must be this binary's GUID {expected}, the guid attribute of its modelDescription.xml"),
        );
    }
    if given != expected {
        return fail(
            &name,
            format!(
                "fmi2Instantiate: GUID {} does not match this binary's GUID \"{expected}\": modelDescription.xml and the library come from different builds",
                rodwear_well::error::quote(&given)
            ),
        );
    }
    let resource_dir = if resource_location.is_null() {
        None
    } else {
        // SAFETY: NUL-terminated (FMI contract).
        let uri = unsafe { CStr::from_ptr(resource_location) }
            .to_string_lossy()
            .into_owned();
        path_from_file_uri(&uri)
    };
    let on = logging_on != FMI2_FALSE;
    let inst = Box::new(Instance {
        magic: MAGIC,
        name,
        callbacks,
        logging_on: on,
        categories: [on; LOG_CATEGORIES.len()],
        slave: Slave::new(resource_dir.clone()),
        states: HashMap::new(),
    });
    inst.log(
        Fmi2Status::Ok,
        "logEvents",
        &format!(
            "instantiated; resources: {}",
            resource_dir.map_or("(none)".into(), |d| d.display().to_string())
        ),
    );
    Box::into_raw(inst) as Fmi2Component
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    catch_unwind(|| unsafe {
        instantiate(
            instance_name,
            fmu_type,
            fmu_guid,
            resource_location,
            functions,
            logging_on,
        )
    })
    .unwrap_or(ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(|| {
        // SAFETY: c came from fmi2Instantiate (Box::into_raw) and is freed once (FMI contract).
        let inst = unsafe { &mut *(c as *mut Instance) };
        if inst.magic != MAGIC {
            return;
        }
        inst.magic = 0;
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    });
}

// ---------------------------------------------------------------------------------------------
// Initialisation, termination, reset

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    unsafe {
        entry(c, "fmi2SetupExperiment", Instantiated.bit(), |inst| {
            let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
            inst.slave.setup_experiment(start_time, stop)?;
            OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        entry(
            c,
            "fmi2EnterInitializationMode",
            Instantiated.bit(),
            |inst| {
                inst.slave.enter_initialization_mode();
                OK
            },
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        entry(
            c,
            "fmi2ExitInitializationMode",
            InitializationMode.bit(),
            |inst| {
                inst.slave.exit_initialization_mode()?;
                OK
            },
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        entry(
            c,
            "fmi2Terminate",
            mask(&[StepComplete, StepFailed]),
            |inst| {
                inst.slave.terminate();
                OK
            },
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        entry(c, "fmi2Reset", ANY, |inst| {
            inst.slave.reset();
            OK
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Getting and setting variables

unsafe fn get_values<T>(
    c: Fmi2Component,
    function: &'static str,
    ty: VarType,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    convert: impl Fn(Value<'_>) -> Option<T>,
) -> Fmi2Status {
    unsafe {
        entry(c, function, GET, |inst| {
            let vr = slice(vr, nvr, function, "vr")?;
            let out = slice_mut(value, nvr, function, "value")?;
            for (r, o) in vr.iter().zip(out.iter_mut()) {
                let v = inst.slave.get(function, ty, *r)?;
                *o = convert(v).ok_or(FmuError::UnknownValueReference {
                    function,
                    ty: ty.xml_element(),
                    vr: *r,
                })?;
            }
            OK
        })
    }
}

unsafe fn set_values<T: Copy>(
    c: Fmi2Component,
    function: &'static str,
    ty: VarType,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const T,
    convert: impl Fn(T) -> Result<Value<'static>, FmuError>,
) -> Fmi2Status {
    unsafe {
        entry(c, function, SET, |inst| {
            let vr = slice(vr, nvr, function, "vr")?;
            let values = slice(value, nvr, function, "value")?;
            for (r, v) in vr.iter().zip(values) {
                inst.slave.set(function, ty, *r, convert(*v)?)?;
            }
            OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    unsafe {
        get_values(
            c,
            "fmi2GetReal",
            VarType::Real,
            vr,
            nvr,
            value,
            |v| match v {
                Value::Real(x) => Some(x),
                _ => None,
            },
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    unsafe {
        get_values(
            c,
            "fmi2GetInteger",
            VarType::Integer,
            vr,
            nvr,
            value,
            |v| match v {
                Value::Integer(x) => Some(x),
                _ => None,
            },
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        get_values(
            c,
            "fmi2GetBoolean",
            VarType::Boolean,
            vr,
            nvr,
            value,
            |v| match v {
                Value::Boolean(b) => Some(if b { FMI2_TRUE } else { FMI2_FALSE }),
                _ => None,
            },
        )
    }
}

/// The returned pointers stay valid until the string parameter is set again, or the instance
/// is reset, restored from an FMU state or freed.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    unsafe {
        get_values(
            c,
            "fmi2GetString",
            VarType::String,
            vr,
            nvr,
            value,
            |v| match v {
                Value::String(s) => Some(s.as_ptr()),
                _ => None,
            },
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    unsafe {
        set_values(c, "fmi2SetReal", VarType::Real, vr, nvr, value, |x| {
            Ok(Value::Real(x))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    unsafe {
        set_values(c, "fmi2SetInteger", VarType::Integer, vr, nvr, value, |x| {
            Ok(Value::Integer(x))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        set_values(c, "fmi2SetBoolean", VarType::Boolean, vr, nvr, value, |x| {
            Ok(Value::Boolean(x != FMI2_FALSE))
        })
    }
}

/// The strings are copied.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    const F: &str = "fmi2SetString";
    unsafe {
        set_values(c, F, VarType::String, vr, nvr, value, |s| {
            if s.is_null() {
                Err(FmuError::NullPointer {
                    function: F,
                    argument: "value[i]",
                })
            } else {
                // SAFETY: NUL-terminated and alive for this call (FMI contract); Slave::set
                // copies it before the call returns.
                Ok(Value::String(CStr::from_ptr::<'static>(s)))
            }
        })
    }
}

// ---------------------------------------------------------------------------------------------
// FMU state

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    unsafe {
        entry(c, F, ANY, |inst| {
            if state.is_null() {
                return Err(FmuError::NullPointer {
                    function: F,
                    argument: "FMUstate",
                });
            }
            // SAFETY: state points to an fmi2FMUstate of the caller (FMI contract).
            let existing = *state;
            let handle = if existing.is_null() {
                NEXT_STATE.fetch_add(1, Ordering::Relaxed)
            } else {
                // overwrite a state this instance handed out before
                inst.live_state(existing, F)?
            };
            inst.states.insert(handle, inst.slave.clone());
            *state = ptr::without_provenance_mut(handle);
            OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    unsafe {
        entry(c, F, ANY, |inst| {
            let handle = inst.live_state(state, F)?;
            if let Some(saved) = inst.states.get(&handle) {
                inst.slave = saved.clone();
            }
            OK
        })
    }
}

/// A null `FMUstate` or `*FMUstate` is nothing to free (fmi2OK).
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    unsafe {
        entry(c, F, ANY, |inst| {
            // SAFETY: a non-null state points to an fmi2FMUstate of the caller (FMI contract).
            if state.is_null() || (*state).is_null() {
                return OK;
            }
            let handle = inst.live_state(*state, F)?;
            inst.states.remove(&handle);
            *state = ptr::null_mut();
            OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    _size: *mut usize,
) -> Fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    unsafe {
        entry(c, F, ANY, |inst| {
            inst.live_state(state, F)?;
            Err(FmuError::Unsupported {
                function: F,
                what: "serializing the FMU state",
            })
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    _bytes: *mut Fmi2Byte,
    _size: usize,
) -> Fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    unsafe {
        entry(c, F, ANY, |inst| {
            inst.live_state(state, F)?;
            Err(FmuError::Unsupported {
                function: F,
                what: "serializing the FMU state",
            })
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    _bytes: *const Fmi2Byte,
    _size: usize,
    _state: *mut Fmi2FmuState,
) -> Fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    unsafe {
        entry(c, F, ANY, |_| {
            Err(FmuError::Unsupported {
                function: F,
                what: "serializing the FMU state",
            })
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    _v_unknown_ref: *const Fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const Fmi2Real,
    _dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    unsafe {
        entry(c, F, GET, |_| {
            Err(FmuError::Unsupported {
                function: F,
                what: "directional derivatives",
            })
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Co-simulation

/// Order 1 of `polished_rod_position` only (see [`crate::slave::InputHold`]).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const Fmi2Integer,
    value: *const Fmi2Real,
) -> Fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    unsafe {
        entry(c, F, SET, |inst| {
            let vr = slice(vr, nvr, F, "vr")?;
            let order = slice(order, nvr, F, "order")?;
            let value = slice(value, nvr, F, "value")?;
            for i in 0..vr.len() {
                inst.slave.set_input_derivative(vr[i], order[i], value[i])?;
            }
            OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    unsafe {
        entry(c, F, GET, |_| {
            Err(FmuError::Unsupported {
                function: F,
                what: "output derivatives (maxOutputDerivativeOrder = 0)",
            })
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        entry(c, "fmi2DoStep", StepComplete.bit(), |inst| {
            inst.slave
                .do_step(current_communication_point, communication_step_size)?;
            OK
        })
    }
}

/// Steps are synchronous: there is never a step in progress to cancel.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    unsafe { entry(c, "fmi2CancelStep", 0, |_| OK) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: Fmi2Component,
    _kind: Fmi2StatusKind,
    _value: *mut c_int,
) -> Fmi2Status {
    const F: &str = "fmi2GetStatus";
    unsafe {
        entry(c, F, STATUS, |_| {
            Err(FmuError::Unsupported {
                function: F,
                what:
                    "fmi2DoStepStatus and fmi2PendingStatus (fmi2DoStep never returns fmi2Pending)",
            })
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    unsafe {
        entry(c, F, STATUS, |inst| {
            if kind != FMI2_LAST_SUCCESSFUL_TIME {
                return Err(FmuError::Unsupported {
                    function: F,
                    what: "a status kind other than fmi2LastSuccessfulTime",
                });
            }
            let out = slice_mut(value, 1, F, "value")?;
            out[0] = inst.slave.time();
            OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    _kind: Fmi2StatusKind,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    const F: &str = "fmi2GetIntegerStatus";
    unsafe {
        entry(c, F, STATUS, |_| {
            Err(FmuError::Unsupported {
                function: F,
                what: "integer status (FMI 2.0 defines none)",
            })
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    unsafe {
        entry(c, F, STATUS, |_| {
            if kind != FMI2_TERMINATED {
                return Err(FmuError::Unsupported {
                    function: F,
                    what: "a status kind other than fmi2Terminated",
                });
            }
            let out = slice_mut(value, 1, F, "value")?;
            // the FMU never asks to end the simulation
            out[0] = FMI2_FALSE;
            OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    const F: &str = "fmi2GetStringStatus";
    unsafe {
        entry(c, F, STATUS, |_| {
            let what = if kind == FMI2_PENDING_STATUS {
                "fmi2PendingStatus (fmi2DoStep never returns fmi2Pending)"
            } else {
                "this status kind"
            };
            Err(FmuError::Unsupported { function: F, what })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_kinds_match_the_header() {
        assert_eq!(FMI2_DO_STEP_STATUS, 0);
        assert_eq!(Fmi2Status::Pending as i32, 5);
    }
}

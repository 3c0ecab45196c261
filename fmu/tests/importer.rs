//! A Rust importer: loads the built shared library with libloading and drives it through the
//! FMI 2.0 C API only, with its own copies of the C types (written from the standard's
//! headers, not taken from the crate), as a master would.

#![allow(non_snake_case, clippy::unwrap_used)]

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::ptr;
use std::sync::Mutex;

type Component = *mut c_void;
type Status = c_int;
const OK: Status = 0;
const ERROR: Status = 3;

/// A logger with the header's variadic signature.
type Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

#[repr(C)]
struct CallbackFunctions {
    logger: Option<Logger>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    component_environment: *mut c_void,
}

/// Messages one instance logged: (status, category, text).
#[derive(Default, Debug)]
struct Log {
    messages: Mutex<Vec<(c_int, String, String)>>,
}

impl Log {
    fn texts(&self) -> Vec<String> {
        self.messages
            .lock()
            .unwrap()
            .iter()
            .map(|m| m.2.clone())
            .collect()
    }
    fn errors(&self) -> Vec<String> {
        self.messages
            .lock()
            .unwrap()
            .iter()
            .filter(|m| m.0 == ERROR)
            .map(|m| m.2.clone())
            .collect()
    }
}

/// The FMU calls the logger with the format "%s" and the message as the one variadic
/// argument. Rust cannot define a C-variadic function on stable, so this logger takes that
/// argument as a sixth named parameter; on the x86-64 System V and AArch64 Linux ABIs the
/// variadic arguments travel exactly like named ones, which makes this a valid receiver of
/// the call (test-only). It also checks that the format is "%s", so a `%` in a path cannot be
/// taken for a conversion.
unsafe extern "C" fn logger6(
    env: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    arg: *const c_char,
) {
    // SAFETY: env is the Log this test passed as componentEnvironment; the strings are the
    // FMU's NUL-terminated arguments.
    let (log, format, category) = unsafe {
        (
            &*(env as *const Log),
            CStr::from_ptr(format).to_string_lossy().into_owned(),
            CStr::from_ptr(category).to_string_lossy().into_owned(),
        )
    };
    let text = if format == "%s" {
        unsafe { CStr::from_ptr(arg) }
            .to_string_lossy()
            .into_owned()
    } else {
        format!("UNEXPECTED FORMAT {format}")
    };
    log.messages.lock().unwrap().push((status, category, text));
}

fn logger() -> Logger {
    let f: unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const c_char,
    ) = logger6;
    // SAFETY: see logger6.
    unsafe { std::mem::transmute(f) }
}

/// The FMI functions of one loaded library.
struct Fmi {
    _lib: libloading::Library,
    instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const CallbackFunctions,
        c_int,
        c_int,
    ) -> Component,
    free_instance: unsafe extern "C" fn(Component),
    setup_experiment: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status,
    enter_init: unsafe extern "C" fn(Component) -> Status,
    exit_init: unsafe extern "C" fn(Component) -> Status,
    terminate: unsafe extern "C" fn(Component) -> Status,
    reset: unsafe extern "C" fn(Component) -> Status,
    get_real: unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> Status,
    get_integer: unsafe extern "C" fn(Component, *const c_uint, usize, *mut c_int) -> Status,
    get_string: unsafe extern "C" fn(Component, *const c_uint, usize, *mut *const c_char) -> Status,
    set_real: unsafe extern "C" fn(Component, *const c_uint, usize, *const f64) -> Status,
    set_integer: unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int) -> Status,
    set_boolean: unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int) -> Status,
    set_string:
        unsafe extern "C" fn(Component, *const c_uint, usize, *const *const c_char) -> Status,
    do_step: unsafe extern "C" fn(Component, f64, f64, c_int) -> Status,
    get_fmu_state: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status,
    set_fmu_state: unsafe extern "C" fn(Component, *mut c_void) -> Status,
    free_fmu_state: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status,
    serialized_size: unsafe extern "C" fn(Component, *mut c_void, *mut usize) -> Status,
    set_debug_logging:
        unsafe extern "C" fn(Component, c_int, usize, *const *const c_char) -> Status,
    get_version: unsafe extern "C" fn() -> *const c_char,
    get_types_platform: unsafe extern "C" fn() -> *const c_char,
}

/// The cdylib cargo built for this test run: next to the test executable's deps folder, or in
/// target/<profile>/.
fn library_path() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    let name = format!(
        "{}rodwear_fmu{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    );
    for dir in [deps, deps.parent().unwrap()] {
        let p = dir.join(&name);
        if p.exists() {
            return p;
        }
    }
    panic!("{name} not found next to {}", exe.display());
}

fn load() -> Fmi {
    // SAFETY: loading our own cdylib, whose initialisers are Rust's.
    unsafe {
        let lib = libloading::Library::new(library_path()).unwrap();
        macro_rules! sym {
            ($name:literal) => {
                *lib.get($name).unwrap()
            };
        }
        Fmi {
            instantiate: sym!(b"fmi2Instantiate"),
            free_instance: sym!(b"fmi2FreeInstance"),
            setup_experiment: sym!(b"fmi2SetupExperiment"),
            enter_init: sym!(b"fmi2EnterInitializationMode"),
            exit_init: sym!(b"fmi2ExitInitializationMode"),
            terminate: sym!(b"fmi2Terminate"),
            reset: sym!(b"fmi2Reset"),
            get_real: sym!(b"fmi2GetReal"),
            get_integer: sym!(b"fmi2GetInteger"),
            get_string: sym!(b"fmi2GetString"),
            set_real: sym!(b"fmi2SetReal"),
            set_integer: sym!(b"fmi2SetInteger"),
            set_boolean: sym!(b"fmi2SetBoolean"),
            set_string: sym!(b"fmi2SetString"),
            do_step: sym!(b"fmi2DoStep"),
            get_fmu_state: sym!(b"fmi2GetFMUstate"),
            set_fmu_state: sym!(b"fmi2SetFMUstate"),
            free_fmu_state: sym!(b"fmi2FreeFMUstate"),
            serialized_size: sym!(b"fmi2SerializedFMUstateSize"),
            set_debug_logging: sym!(b"fmi2SetDebugLogging"),
            get_version: sym!(b"fmi2GetVersion"),
            get_types_platform: sym!(b"fmi2GetTypesPlatform"),
            _lib: lib,
        }
    }
}

/// Value references, read from the XML the library's own crate writes (so the test follows
/// the table rather than copying numbers).
fn vr(name: &str) -> c_uint {
    let xml = rodwear_fmu::model_description_xml();
    let needle = format!("name=\"{name}\" valueReference=\"");
    let start = xml
        .find(&needle)
        .unwrap_or_else(|| panic!("{name} not in XML"))
        + needle.len();
    let end = start + xml[start..].find('"').unwrap();
    xml[start..end].parse().unwrap()
}

/// The repository's wells/ folder, laid out like the FMU's resources/ (paper-example inside).
fn wells_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../wells")
        .canonicalize()
        .unwrap()
}

fn resource_uri() -> CString {
    CString::new(format!("file://{}", wells_dir().display())).unwrap()
}

/// One instance with its own log.
struct Instance<'a> {
    fmi: &'a Fmi,
    c: Component,
    log: Box<Log>,
    _callbacks: Box<CallbackFunctions>,
}

impl<'a> Instance<'a> {
    fn new(fmi: &'a Fmi, name: &str, guid: &str) -> Result<Self, Box<Log>> {
        let log = Box::new(Log::default());
        let callbacks = Box::new(CallbackFunctions {
            logger: Some(logger()),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*log as *const Log as *mut c_void,
        });
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        let c = unsafe {
            (fmi.instantiate)(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                resource_uri().as_ptr(),
                &*callbacks,
                0,
                0,
            )
        };
        if c.is_null() {
            return Err(log);
        }
        Ok(Instance {
            fmi,
            c,
            log,
            _callbacks: callbacks,
        })
    }

    fn set_real(&self, name: &str, x: f64) -> Status {
        unsafe { (self.fmi.set_real)(self.c, &vr(name), 1, &x) }
    }
    fn set_integer(&self, name: &str, x: i32) -> Status {
        unsafe { (self.fmi.set_integer)(self.c, &vr(name), 1, &x) }
    }
    fn set_boolean(&self, name: &str, x: bool) -> Status {
        unsafe { (self.fmi.set_boolean)(self.c, &vr(name), 1, &(x as c_int)) }
    }
    fn set_string(&self, name: &str, s: &str) -> Status {
        let s = CString::new(s).unwrap();
        let p = s.as_ptr();
        unsafe { (self.fmi.set_string)(self.c, &vr(name), 1, &p) }
    }
    fn real(&self, name: &str) -> f64 {
        let mut x = f64::NAN;
        assert_eq!(
            unsafe { (self.fmi.get_real)(self.c, &vr(name), 1, &mut x) },
            OK,
            "get {name}"
        );
        x
    }
    fn integer(&self, name: &str) -> i32 {
        let mut x = -1;
        assert_eq!(
            unsafe { (self.fmi.get_integer)(self.c, &vr(name), 1, &mut x) },
            OK
        );
        x
    }
    fn string(&self, name: &str) -> String {
        let mut p: *const c_char = ptr::null();
        assert_eq!(
            unsafe { (self.fmi.get_string)(self.c, &vr(name), 1, &mut p) },
            OK
        );
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
    fn setup(&self, start: f64) -> Status {
        unsafe { (self.fmi.setup_experiment)(self.c, 0, 0.0, start, 0, 0.0) }
    }
    fn init(&self) -> Status {
        let s = unsafe { (self.fmi.enter_init)(self.c) };
        if s != OK {
            return s;
        }
        unsafe { (self.fmi.exit_init)(self.c) }
    }
    fn step(&self, t: f64, h: f64) -> Status {
        unsafe { (self.fmi.do_step)(self.c, t, h, 1) }
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        unsafe { (self.fmi.free_instance)(self.c) }
    }
}

/// Outputs recorded at each communication point.
fn record(inst: &Instance, t0: f64, steps: &[f64]) -> Vec<[f64; 4]> {
    let mut t = t0;
    let mut out = Vec::new();
    for &h in steps {
        assert_eq!(inst.step(t, h), OK, "{:?}", inst.log.errors());
        t += h;
        out.push([
            inst.real("polished_rod_load"),
            inst.real("pump_load"),
            inst.real("max_contact_force"),
            inst.real("tubing_wear_depth_max"),
        ]);
    }
    out
}

fn same_bits(a: &[[f64; 4]], b: &[[f64; 4]]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()))
}

fn guid() -> String {
    rodwear_fmu::guid()
}

#[test]
fn version_and_platform() {
    let fmi = load();
    unsafe {
        assert_eq!(CStr::from_ptr((fmi.get_version)()).to_str().unwrap(), "2.0");
        assert_eq!(
            CStr::from_ptr((fmi.get_types_platform)()).to_str().unwrap(),
            "default"
        );
    }
}

#[test]
fn lifecycle_parameters_steps_and_outputs() {
    let fmi = load();
    let inst = Instance::new(&fmi, "a", &guid()).unwrap_or_else(|l| panic!("{:?}", l.texts()));
    assert_eq!(inst.set_integer("model", 2), OK);
    assert_eq!(inst.set_real("node_spacing", 0.5), OK);
    let well = wells_dir().join("paper-example");
    let well_str = well.to_str().unwrap();
    assert_eq!(inst.set_string("well", well_str), OK);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), OK, "{:?}", inst.log.errors());
    // strings come back as set, and the pointer stays valid until the next set
    assert_eq!(inst.string("well"), well_str);
    assert_eq!(inst.integer("model"), 2);
    let rows = record(&inst, 0.0, &[0.01; 50]);
    assert!(rows.iter().flatten().all(|x| x.is_finite()));
    // bins: 20 of equal length down to the rod-string length of the well
    let length = rodwear_well::load_well(&well).unwrap().rod_string_length();
    let bin = inst.real("contact_bin_length");
    let n_bins = (1..)
        .take_while(|i| {
            rodwear_fmu::model_description_xml().contains(&format!("contact_force[{i}]"))
        })
        .count();
    assert_eq!(n_bins, 20);
    assert!(
        (bin * n_bins as f64 - length).abs() < 1e-9,
        "{bin} x {n_bins} vs {length}"
    );
    // the bin holding the node of max_contact_force carries that force, and no bin more
    let max = inst.real("max_contact_force");
    let md = inst.real("max_contact_md");
    assert!(max > 0.0, "rods touch the tubing after 0.5 s");
    let bins: Vec<f64> = (1..=n_bins)
        .map(|i| inst.real(&format!("contact_force[{i}]")))
        .collect();
    let k = ((md / bin) as usize).min(n_bins - 1);
    assert_eq!(
        bins[k].to_bits(),
        max.to_bits(),
        "bin {k} of {bins:?}, max {max} at {md} m"
    );
    assert!(bins.iter().all(|&b| b <= max));
    assert!(inst.integer("couplings_in_contact") >= 0);
    assert_eq!(unsafe { (fmi.terminate)(inst.c) }, OK);
    assert!(inst.log.errors().is_empty());
}

#[test]
fn wrong_guid_gives_null_and_a_message() {
    let fmi = load();
    let log = match Instance::new(&fmi, "a", "{00000000-0000-0000-0000-000000000000}") {
        Ok(_) => panic!("instantiated with a wrong GUID"),
        Err(log) => log,
    };
    let errors = log.errors();
    assert_eq!(errors.len(), 1);
    assert!(
        errors[0].contains("GUID") && errors[0].contains(&guid()),
        "{errors:?}"
    );
}

#[test]
fn missing_well_folder_is_an_error_naming_the_path() {
    let fmi = load();
    let inst = Instance::new(&fmi, "a", &guid()).unwrap();
    // a '%' in the path must come through verbatim: the logger format is "%s"
    let missing = "/nonexistent/rodwear-%s-well";
    assert_eq!(inst.set_string("well", missing), OK);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), ERROR);
    let errors = inst.log.errors();
    assert!(errors.iter().any(|e| e.contains(missing)), "{errors:?}");
    // the instance is in the error state: stepping is refused, reset leads out
    assert_eq!(inst.step(0.0, 0.01), ERROR);
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    assert_eq!(inst.string_after_reset(), "");
}

impl Instance<'_> {
    /// After fmi2Reset the string parameter is back at its start value (read in init mode).
    fn string_after_reset(&self) -> String {
        assert_eq!(self.setup(0.0), OK);
        assert_eq!(unsafe { (self.fmi.enter_init)(self.c) }, OK);
        self.string("well")
    }
}

#[test]
fn illegal_call_sequences_are_errors_not_crashes() {
    let fmi = load();
    let inst = Instance::new(&fmi, "a", &guid()).unwrap();
    // doStep before initialisation
    assert_eq!(inst.step(0.0, 0.01), ERROR);
    assert!(inst
        .log
        .errors()
        .last()
        .unwrap()
        .contains("illegal call sequence"));
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    // reading before initialisation mode
    let mut x = 0.0;
    assert_eq!(
        unsafe { (fmi.get_real)(inst.c, &vr("polished_rod_load"), 1, &mut x) },
        ERROR
    );
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    // setting an output
    assert_eq!(inst.set_real("polished_rod_load", 1.0), ERROR);
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    // an out-of-range parameter value
    assert_eq!(inst.set_integer("model", 4), ERROR);
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    // an unknown value reference
    assert_eq!(unsafe { (fmi.set_real)(inst.c, &9999, 1, &1.0) }, ERROR);
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    // null pointers
    assert_eq!(
        unsafe { (fmi.set_real)(inst.c, ptr::null(), 1, &1.0) },
        ERROR
    );
    assert_eq!(
        unsafe { (fmi.do_step)(ptr::null_mut(), 0.0, 0.01, 1) },
        ERROR
    );
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    // a proper run, then a negative and a zero step, then a step at the wrong time
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), OK);
    assert_eq!(inst.step(0.0, 0.01), OK);
    assert_eq!(inst.step(0.01, -0.01), ERROR);
    assert!(inst.log.errors().last().unwrap().contains("-0.01"));
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), OK);
    assert_eq!(inst.step(0.0, 0.0), ERROR);
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), OK);
    assert_eq!(inst.step(0.5, 0.01), ERROR);
    // parameters cannot change after initialisation
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), OK);
    assert_eq!(inst.set_integer("model", 2), ERROR);
    // serialisation is not supported: an error with a message, for a live state too
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    let (status, mut state) = inst.get_state();
    assert_eq!(status, OK);
    let mut size = 0usize;
    assert_eq!(
        unsafe { (fmi.serialized_size)(inst.c, state, &mut size) },
        ERROR
    );
    assert!(inst.log.errors().last().unwrap().contains("not supported"));
    assert_eq!(unsafe { (fmi.free_fmu_state)(inst.c, &mut state) }, OK);
    // every error was logged, each once (the null component has no logger to report to)
    assert_eq!(inst.log.errors().len(), 11, "{:?}", inst.log.errors());
}

fn driven_run(fmi: &Fmi, name: &str, model: i32, steps: &[f64]) -> Vec<[f64; 4]> {
    let inst = Instance::new(fmi, name, &guid()).unwrap();
    assert_eq!(inst.set_integer("model", model), OK);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), OK);
    record(&inst, 0.0, steps)
}

#[test]
fn two_instances_in_one_process_give_the_results_of_each_alone() {
    let fmi = load();
    let steps = [0.01; 100];
    let alone_1 = driven_run(&fmi, "one", 1, &steps);
    let alone_3 = driven_run(&fmi, "three", 3, &steps);
    let a = Instance::new(&fmi, "a", &guid()).unwrap();
    let b = Instance::new(&fmi, "b", &guid()).unwrap();
    assert_eq!(a.set_integer("model", 1), OK);
    assert_eq!(b.set_integer("model", 3), OK);
    for inst in [&a, &b] {
        assert_eq!(inst.setup(0.0), OK);
        assert_eq!(inst.init(), OK);
    }
    let mut t = 0.0;
    let (mut ra, mut rb) = (Vec::new(), Vec::new());
    for &h in &steps {
        ra.extend(record(&a, t, &[h]));
        rb.extend(record(&b, t, &[h]));
        t += h;
    }
    assert!(same_bits(&ra, &alone_1));
    assert!(same_bits(&rb, &alone_3));
}

#[test]
fn reset_then_a_second_run_gives_the_first_runs_results() {
    let fmi = load();
    let inst = Instance::new(&fmi, "a", &guid()).unwrap();
    let steps: Vec<f64> = (0..80).map(|i| 0.004 + 0.002 * (i % 5) as f64).collect();
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), OK);
    let first = record(&inst, 0.0, &steps);
    assert_eq!(unsafe { (fmi.terminate)(inst.c) }, OK);
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), OK);
    let second = record(&inst, 0.0, &steps);
    assert!(same_bits(&first, &second));
}

#[test]
fn fmu_state_rolls_back() {
    let fmi = load();
    let inst = Instance::new(&fmi, "a", &guid()).unwrap();
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), OK);
    record(&inst, 0.0, &[0.01; 30]);
    let mut state: *mut c_void = ptr::null_mut();
    assert_eq!(unsafe { (fmi.get_fmu_state)(inst.c, &mut state) }, OK);
    let first = record(&inst, 0.3, &[0.01; 30]);
    assert_eq!(unsafe { (fmi.set_fmu_state)(inst.c, state) }, OK);
    let again = record(&inst, 0.3, &[0.01; 30]);
    assert!(same_bits(&first, &again));
    assert_eq!(unsafe { (fmi.free_fmu_state)(inst.c, &mut state) }, OK);
    assert!(state.is_null());
}

#[test]
fn input_drives_the_polished_rod_when_the_internal_unit_is_off() {
    let fmi = load();
    let inst = Instance::new(&fmi, "a", &guid()).unwrap();
    assert_eq!(inst.set_boolean("use_internal_unit", false), OK);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), OK);
    // a ramp at 0.3 m/s: the first step has no slope yet (the rod ends it 3 mm behind); the
    // rod then moves at the ramp's speed plus the offset over the longest step, so the offset
    // shrinks every step (at least by the share of the step after the internal grid point)
    // and the rod follows the ramp without lag
    let h = 0.01;
    let mut t = 0.0;
    let mut last_error = f64::INFINITY;
    for k in 0..100 {
        assert_eq!(inst.set_real("polished_rod_position", 0.3 * t), OK);
        assert_eq!(inst.step(t, h), OK);
        t += h;
        let error = (inst.real("polished_rod_displacement") - 0.3 * t).abs();
        if k == 0 {
            assert!((error - 0.3 * h).abs() < 1e-12, "first step: {error}");
        } else if error > 1e-12 {
            assert!(error < last_error, "step {k}: {error} after {last_error}");
        }
        if k >= 40 {
            assert!(error < 1e-9, "t {t}: {error}");
        }
        last_error = error;
    }
}

#[test]
fn two_instances_on_two_threads_at_once_give_the_results_of_each_alone() {
    let fmi = load();
    let steps = [0.01; 100];
    let alone_1 = driven_run(&fmi, "one", 1, &steps);
    let alone_2 = driven_run(&fmi, "two", 2, &steps);
    let (r1, r2) = std::thread::scope(|s| {
        let a = s.spawn(|| driven_run(&fmi, "a", 1, &steps));
        let b = s.spawn(|| driven_run(&fmi, "b", 2, &steps));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert!(same_bits(&r1, &alone_1));
    assert!(same_bits(&r2, &alone_2));
}

#[test]
fn reading_outputs_does_not_change_the_run_and_the_wear_depth_grows_from_zero() {
    // Outputs are computed lazily on the first read after a step (the wear projection only
    // when tubing_wear_depth_max is read): a run read at every step and a run read only at
    // the end must agree bit for bit.
    let fmi = load();
    let steps = [0.01; 150];
    let every = driven_run(&fmi, "every", 1, &steps);
    let inst = Instance::new(&fmi, "end", &guid()).unwrap();
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), OK);
    assert!(
        inst.real("tubing_wear_depth_max").abs() < 1e-300,
        "no wear before the first step"
    );
    let mut t = 0.0;
    for &h in &steps {
        assert_eq!(inst.step(t, h), OK);
        t += h;
    }
    let last = [
        inst.real("polished_rod_load"),
        inst.real("pump_load"),
        inst.real("max_contact_force"),
        inst.real("tubing_wear_depth_max"),
    ];
    assert!(same_bits(&[last], &every[every.len() - 1..]));
    assert!(last[3] > 0.0, "rods touch the tubing in 1.5 s: some wear");
}

#[test]
fn debug_logging_switches_informational_messages_errors_always_come() {
    let fmi = load();
    let inst = Instance::new(&fmi, "a", &guid()).unwrap();
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), OK);
    assert!(
        inst.log.texts().is_empty(),
        "logging is off: {:?}",
        inst.log.texts()
    );
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    let category = CString::new("logEvents").unwrap();
    let p = category.as_ptr();
    assert_eq!(unsafe { (fmi.set_debug_logging)(inst.c, 1, 1, &p) }, OK);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), OK);
    assert!(
        inst.log
            .texts()
            .iter()
            .any(|m| m.contains("paper-example loaded")),
        "{:?}",
        inst.log.texts()
    );
    // an unknown category is an error
    let bad = CString::new("logNothing").unwrap();
    let p = bad.as_ptr();
    assert_eq!(unsafe { (fmi.set_debug_logging)(inst.c, 1, 1, &p) }, ERROR);
    assert!(inst.log.errors().last().unwrap().contains("logNothing"));
}

#[test]
fn a_broken_well_toml_is_an_error_naming_the_file() {
    let fmi = load();
    let dir = std::env::temp_dir().join(format!("rodwear-fmu-bad-well-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = std::fs::read_to_string(wells_dir().join("paper-example/well.toml")).unwrap();
    std::fs::write(dir.join("well.toml"), good.replace("\"22 mm\"", "22")).unwrap();
    std::fs::copy(
        wells_dir().join("paper-example/survey.csv"),
        dir.join("survey.csv"),
    )
    .unwrap();
    let inst = Instance::new(&fmi, "a", &guid()).unwrap();
    assert_eq!(inst.set_string("well", dir.to_str().unwrap()), OK);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), ERROR);
    let errors = inst.log.errors();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        errors
            .iter()
            .any(|e| e.contains("well.toml") && e.contains("diameter")),
        "{errors:?}"
    );
}

#[test]
fn the_models_time_zero_is_the_experiments_start_time() {
    let fmi = load();
    let steps = [0.01; 40];
    let from_zero = driven_run(&fmi, "zero", 1, &steps);
    let inst = Instance::new(&fmi, "later", &guid()).unwrap();
    assert_eq!(inst.setup(3.0), OK);
    assert_eq!(inst.init(), OK);
    // a step from any other time than the start is refused
    assert_eq!(inst.step(0.0, 0.01), ERROR);
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    assert_eq!(inst.setup(3.0), OK);
    assert_eq!(inst.init(), OK);
    let from_three = record(&inst, 3.0, &steps);
    assert!(same_bits(&from_zero, &from_three));
}

#[test]
fn issue_11_an_empty_or_blank_guid_gives_null_and_a_message() {
    let fmi = load();
    for given in ["", " ", "\t "] {
        let log = match Instance::new(&fmi, "a", given) {
            Ok(_) => panic!("instantiated with the GUID {given:?}"),
            Err(log) => log,
        };
        let errors = log.errors();
        assert_eq!(errors.len(), 1, "{given:?}: {errors:?}");
        assert!(
            errors[0].contains("fmuGUID is empty") && errors[0].contains(&guid()),
            "{errors:?}"
        );
    }
    // the right GUID with a space around it differs from it
    let padded = format!(" {} ", guid());
    assert!(Instance::new(&fmi, "a", &padded).is_err());
}

impl Instance<'_> {
    fn log_events(&self) {
        let category = CString::new("logEvents").unwrap();
        let p = category.as_ptr();
        assert_eq!(
            unsafe { (self.fmi.set_debug_logging)(self.c, 1, 1, &p) },
            OK
        );
    }

    fn get_state(&self) -> (Status, *mut c_void) {
        let mut state: *mut c_void = ptr::null_mut();
        let status = unsafe { (self.fmi.get_fmu_state)(self.c, &mut state) };
        (status, state)
    }
}

/// wells/s-shaped has `node_spacing = "12.5 ft"`: the FMU ran it at its parameter's 0.5 m.
#[test]
fn issue_11_the_wells_node_spacing_is_used_unless_the_master_sets_it() {
    let fmi = load();
    let well = wells_dir().join("s-shaped");
    let run = |node_spacing: Option<f64>| {
        let inst = Instance::new(&fmi, "s", &guid()).unwrap();
        inst.log_events();
        assert_eq!(inst.set_string("well", well.to_str().unwrap()), OK);
        if let Some(x) = node_spacing {
            assert_eq!(inst.set_real("node_spacing", x), OK);
        }
        assert_eq!(inst.setup(0.0), OK);
        assert_eq!(inst.init(), OK, "{:?}", inst.log.errors());
        let parameter = inst.real("node_spacing");
        let loaded = inst
            .log
            .texts()
            .into_iter()
            .find(|m| m.contains("loaded"))
            .unwrap();
        (parameter, loaded, record(&inst, 0.0, &[0.01; 20]))
    };
    let (parameter, own_log, own) = run(None);
    assert_eq!(parameter.to_bits(), 0.0_f64.to_bits(), "the start value");
    assert!(
        own_log.contains("node spacing 3.81 m (well.toml)")
            && own_log.contains("model 1 (well.toml)"),
        "{own_log}"
    );
    let (_, same_log, same) = run(Some(12.5 * 0.3048));
    assert!(
        same_log.contains("node spacing 3.81 m (parameter node_spacing)"),
        "{same_log}"
    );
    assert!(same_bits(&own, &same));
    let (_, other_log, other) = run(Some(2.54));
    assert!(other_log.contains("node spacing 2.54 m"), "{other_log}");
    assert!(!same_bits(&own, &other));
}

#[test]
fn issue_11_out_of_range_model_and_node_spacing_are_refused_when_set() {
    let fmi = load();
    let inst = Instance::new(&fmi, "a", &guid()).unwrap();
    assert_eq!(inst.set_integer("model", 4), ERROR);
    assert!(inst.log.errors().last().unwrap().contains("model = 4"));
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    assert_eq!(inst.set_real("node_spacing", -1.0), ERROR);
    assert_eq!(unsafe { (fmi.reset)(inst.c) }, OK);
    // positive but under the well's 0.05 m floor: refused with the well's check, at the end of
    // initialisation
    assert_eq!(inst.set_real("node_spacing", 0.01), OK);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.init(), ERROR);
    let errors = inst.log.errors();
    assert!(
        errors
            .iter()
            .any(|e| e.contains("transverse.node_spacing")
                && e.contains("the FMU's parameters over")),
        "{errors:?}"
    );
}

#[test]
fn issue_11_freed_foreign_and_made_up_fmu_states_are_errors() {
    let fmi = load();
    let a = Instance::new(&fmi, "a", &guid()).unwrap();
    let b = Instance::new(&fmi, "b", &guid()).unwrap();
    for inst in [&a, &b] {
        assert_eq!(inst.setup(0.0), OK);
        assert_eq!(inst.init(), OK);
    }
    let (status, mut freed) = a.get_state();
    assert_eq!(status, OK);
    let kept = freed;
    assert_eq!(unsafe { (fmi.free_fmu_state)(a.c, &mut freed) }, OK);
    assert!(freed.is_null());
    let (status, live) = a.get_state();
    assert_eq!(status, OK);
    assert_ne!(live, kept, "a handle is never handed out twice");
    let made_up = 0x1234_usize as *mut c_void;
    let mut size = 0usize;
    for (bad, what) in [(kept, "freed"), (made_up, "made up")] {
        assert_eq!(unsafe { (fmi.set_fmu_state)(a.c, bad) }, ERROR, "{what}");
        assert_eq!(unsafe { (fmi.reset)(a.c) }, OK);
        let mut p = bad;
        assert_eq!(
            unsafe { (fmi.free_fmu_state)(a.c, &mut p) },
            ERROR,
            "{what}"
        );
        assert_eq!(p, bad, "{what}: left as it was");
        assert_eq!(unsafe { (fmi.serialized_size)(a.c, bad, &mut size) }, ERROR);
        let errors = a.log.errors();
        let last3 = &errors[errors.len() - 3..];
        for (e, function) in last3.iter().zip([
            "fmi2SetFMUstate",
            "fmi2FreeFMUstate",
            "fmi2SerializedFMUstateSize",
        ]) {
            assert!(
                e.starts_with(function) && e.contains("not a live state of this instance"),
                "{what}: {e}"
            );
        }
    }
    // a's live state is not b's
    assert_eq!(unsafe { (fmi.set_fmu_state)(b.c, live) }, ERROR);
    assert!(b
        .log
        .errors()
        .last()
        .unwrap()
        .contains("another instance's"));
    // overwriting through a handle that is not live is refused too
    let mut p = kept;
    assert_eq!(unsafe { (fmi.get_fmu_state)(a.c, &mut p) }, ERROR);
    // the live one still works, and a second get through it overwrites it in place
    assert_eq!(unsafe { (fmi.set_fmu_state)(a.c, live) }, OK);
    let mut again = live;
    assert_eq!(unsafe { (fmi.get_fmu_state)(a.c, &mut again) }, OK);
    assert_eq!(again, live);
    // a state left unfreed goes with its instance (fmi2FreeInstance in Drop)
}

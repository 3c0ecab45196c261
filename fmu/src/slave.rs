//! The co-simulation slave in plain Rust: the FMI 2.0 state machine, parameters, the input
//! hold, time keeping and the model. The C layer ([`crate::api`]) checks pointers, catches
//! panics, logs and turns the `Result`s into `fmi2Status`.

use std::ffi::CString;
use std::path::PathBuf;

use crate::model::{self, CoSimModel, Drive, ModelConfig, ModelError, Outputs};
use crate::variables::{self, Causality, VarId, VarSpec, VarType};

/// States of the FMI 2.0 co-simulation state machine (section 4.2.4 of the standard).
/// `stepInProgress` never occurs: `fmi2DoStep` always completes before it returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl State {
    /// Bit of this state in a [`StateMask`].
    pub const fn bit(self) -> u16 {
        1 << (self as u16)
    }
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::StepFailed => "stepFailed",
            State::StepCanceled => "stepCanceled",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
        }
    }
}

/// A set of states, as bits of [`State::bit`].
pub type StateMask = u16;

/// Errors of FMI calls. Each becomes `fmi2Error` and one logged message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FmuError {
    #[error("{function}: illegal call sequence: not allowed in state {}", .state.name())]
    IllegalCall {
        function: &'static str,
        state: State,
    },
    #[error("{function}: {argument} is a null pointer")]
    NullPointer {
        function: &'static str,
        argument: &'static str,
    },
    #[error("{function}: no {ty} variable has value reference {vr}")]
    UnknownValueReference {
        function: &'static str,
        ty: &'static str,
        vr: u32,
    },
    #[error("{name} ({causality}) cannot be set in state {}", .state.name())]
    NotSettable {
        name: String,
        causality: &'static str,
        state: State,
    },
    #[error("{name} = {value}: {reason}")]
    InvalidValue {
        name: String,
        value: String,
        reason: &'static str,
    },
    #[error("fmi2DoStep: communicationStepSize {step} s must be positive and finite")]
    BadStepSize { step: f64 },
    #[error(
        "fmi2DoStep: currentCommunicationPoint {given} s differs from the FMU's time {expected} s"
    )]
    TimeMismatch { given: f64, expected: f64 },
    #[error("{function}: {what} is not supported by this FMU")]
    Unsupported {
        function: &'static str,
        what: &'static str,
    },
    #[error("{function}: FMUstate is not a live state of this instance (not handed out by its fmi2GetFMUstate, already freed with fmi2FreeFMUstate, or another instance's)")]
    UnknownFmuState { function: &'static str },
    #[error("{function}: unknown log category \"{category}\"")]
    UnknownLogCategory {
        function: &'static str,
        category: String,
    },
    #[error("the default well needs the FMU's resources folder, but fmi2Instantiate got no file:// resource location")]
    NoResourceLocation,
    #[error("{0}")]
    Model(#[from] ModelError),
}

/// Parameter values, defaults from the start values of the variable table.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Kept as a C string so `fmi2GetString` can hand out a pointer that stays valid until
    /// the parameter is set again, the instance is reset or freed.
    pub well: CString,
    /// 1, 2 or 3; 0 (the start value): well.toml's `transverse.model`.
    pub model: i32,
    /// Target node spacing, m; 0 (the start value): well.toml's `transverse.node_spacing`.
    pub node_spacing: f64,
    pub use_internal_unit: bool,
}

fn start(id: VarId) -> &'static str {
    variables::spec(id).start.unwrap_or("")
}

impl Params {
    /// The start values of [`variables::VARIABLES`].
    pub fn from_start_values() -> Self {
        Params {
            well: CString::new(start(VarId::Well)).unwrap_or_default(),
            model: start(VarId::Model).parse().unwrap_or(-1),
            node_spacing: start(VarId::NodeSpacing).parse().unwrap_or(f64::NAN),
            use_internal_unit: start(VarId::UseInternalUnit) == "true",
        }
    }
}

/// The input `polished_rod_position` and how it is held over a communication step.
///
/// First-order hold, extrapolated: over the step from `t` to `t + h` the master's signal is the
/// line through `u(t)` with slope `u'(t)`, where `u(t)` is the value set before `fmi2DoStep`
/// and `u'(t)` is the derivative set with `fmi2SetRealInputDerivatives` (order 1), or, without
/// one, the slope from the previous communication point's value. The simulation follows that
/// line from where the rod stands, taking up the offset left by the previous line gradually
/// (`rodwear_sim::Simulation`): the rod's position stays continuous, does not lag the master's
/// signal, and its speed has no spikes when the steps vary; for a smooth signal the position
/// error is O(h^2 u'').
#[derive(Debug, Clone, PartialEq)]
pub struct InputHold {
    pub value: f64,
    pub derivative: Option<f64>,
    /// (time, value) at the previous communication point.
    pub previous: Option<(f64, f64)>,
}

impl InputHold {
    fn new() -> Self {
        InputHold {
            value: start(VarId::PolishedRodPosition).parse().unwrap_or(0.0),
            derivative: None,
            previous: None,
        }
    }

    /// The slope of the held signal over the step starting at `t`, m/s.
    fn slope(&self, t: f64) -> f64 {
        self.derivative.unwrap_or_else(|| match self.previous {
            Some((tp, up)) if t > tp => (self.value - up) / (t - tp),
            _ => 0.0,
        })
    }

    /// The position the held signal reaches at `t + h`.
    fn target(&self, t: f64, h: f64) -> f64 {
        self.value + self.slope(t) * h
    }
}

/// A value read or written through the API.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value<'a> {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'a std::ffi::CStr),
}

/// Messages the slave wants logged (category, text) in addition to errors.
pub type Events = Vec<(&'static str, String)>;

/// The co-simulation slave.
pub struct Slave {
    pub state: State,
    resource_dir: Option<PathBuf>,
    params: Params,
    input: InputHold,
    start_time: f64,
    stop_time: Option<f64>,
    time: f64,
    model: Option<Box<dyn CoSimModel>>,
    /// Outputs read from the model, computed lazily: on the first read after a step.
    outputs: Outputs,
    outputs_fresh: bool,
    /// `outputs.tubing_wear_depth_max` is up to date (computed only when read: expensive).
    wear_fresh: bool,
    /// Informational messages since the last drain.
    pub events: Events,
}

impl Clone for Slave {
    fn clone(&self) -> Self {
        Slave {
            state: self.state,
            resource_dir: self.resource_dir.clone(),
            params: self.params.clone(),
            input: self.input.clone(),
            start_time: self.start_time,
            stop_time: self.stop_time,
            time: self.time,
            model: self.model.as_ref().map(|m| m.clone_box()),
            outputs: self.outputs.clone(),
            outputs_fresh: self.outputs_fresh,
            wear_fresh: self.wear_fresh,
            events: Vec::new(),
        }
    }
}

impl Slave {
    /// A freshly instantiated slave. `resource_dir` is the FMU's resources folder.
    pub fn new(resource_dir: Option<PathBuf>) -> Self {
        Slave {
            state: State::Instantiated,
            resource_dir,
            params: Params::from_start_values(),
            input: InputHold::new(),
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            model: None,
            outputs: Outputs::default(),
            outputs_fresh: false,
            wear_fresh: false,
            events: Vec::new(),
        }
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    /// fmi2Reset: back to the state right after fmi2Instantiate, start values included.
    pub fn reset(&mut self) {
        let resources = self.resource_dir.take();
        *self = Slave::new(resources);
        self.events
            .push(("logEvents", "reset to the instantiated state".into()));
    }

    pub fn setup_experiment(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), FmuError> {
        if !start_time.is_finite() {
            return Err(FmuError::InvalidValue {
                name: "startTime".into(),
                value: start_time.to_string(),
                reason: "must be finite",
            });
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return Err(FmuError::InvalidValue {
                    name: "stopTime".into(),
                    value: stop.to_string(),
                    reason: "must be finite and not before startTime",
                });
            }
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.time = start_time;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) {
        self.state = State::InitializationMode;
    }

    /// The resolved well path: the parameter, or the shipped paper example when empty.
    pub fn well_path(&self) -> Result<PathBuf, FmuError> {
        let bytes = self.params.well.as_bytes();
        if bytes.is_empty() {
            return self
                .resource_dir
                .as_ref()
                .map(|d| d.join("paper-example"))
                .ok_or(FmuError::NoResourceLocation);
        }
        Ok(path_from_bytes(bytes))
    }

    fn config(&self) -> Result<ModelConfig, FmuError> {
        Ok(ModelConfig {
            well: self.well_path()?,
            model: (self.params.model != 0).then_some(self.params.model),
            node_spacing: (self.params.node_spacing != 0.0).then_some(self.params.node_spacing),
            use_internal_unit: self.params.use_internal_unit,
        })
    }

    /// Build the model from the parameters if that has not been done since they last changed.
    fn ensure_model(&mut self) -> Result<(), FmuError> {
        if self.model.is_none() {
            let config = self.config()?;
            let built = model::build(&config)?;
            let t = built.transverse();
            self.model = Some(built);
            self.mark_outputs_stale();
            let from = |parameter: bool, name: &str| {
                if parameter {
                    format!("parameter {name}")
                } else {
                    "well.toml".to_string()
                }
            };
            self.events.push((
                "logEvents",
                format!(
                    "well {} loaded: model {} ({}), node spacing {} m ({}), {}",
                    config.well.display(),
                    t.model,
                    from(t.model_from_parameter, "model"),
                    t.node_spacing,
                    from(t.node_spacing_from_parameter, "node_spacing"),
                    if config.use_internal_unit {
                        "internal pumping unit"
                    } else {
                        "driven by input polished_rod_position"
                    }
                ),
            ));
        }
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        self.ensure_model()?;
        self.input.previous = None;
        self.state = State::StepComplete;
        Ok(())
    }

    pub fn terminate(&mut self) {
        self.state = State::Terminated;
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmuError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(FmuError::BadStepSize { step: h });
        }
        let tolerance = 1e-9 * self.time.abs().max(1.0);
        if !t.is_finite() || (t - self.time).abs() > tolerance {
            return Err(FmuError::TimeMismatch {
                given: t,
                expected: self.time,
            });
        }
        let drive = if self.params.use_internal_unit {
            Drive::Internal
        } else {
            Drive::PolishedRod {
                position_m: self.input.target(t, h),
                speed_m_per_s: self.input.slope(t),
            }
        };
        let model = self.model.as_mut().ok_or(FmuError::IllegalCall {
            function: "fmi2DoStep",
            state: self.state,
        })?;
        if let Err(e) = model.step(h, drive) {
            self.state = State::StepFailed;
            return Err(e.into());
        }
        self.mark_outputs_stale();
        self.input.previous = Some((t, self.input.value));
        self.time = t + h;
        Ok(())
    }

    fn mark_outputs_stale(&mut self) {
        self.outputs_fresh = false;
        self.wear_fresh = false;
    }

    /// Bring the cached outputs up to date for a read of `id`.
    fn refresh_outputs(&mut self, id: VarId) {
        let Some(model) = self.model.as_ref() else {
            return;
        };
        if !self.outputs_fresh {
            let wear = self.outputs.tubing_wear_depth_max;
            self.outputs = Outputs {
                tubing_wear_depth_max: wear,
                ..model.outputs()
            };
            self.outputs_fresh = true;
        }
        if id == VarId::TubingWearDepthMax && !self.wear_fresh {
            self.outputs.tubing_wear_depth_max = model.tubing_wear_depth();
            self.wear_fresh = true;
        }
    }

    fn check_settable(&self, spec: &VarSpec, name: String) -> Result<(), FmuError> {
        let ok = match spec.causality {
            Causality::Parameter => {
                matches!(self.state, State::Instantiated | State::InitializationMode)
            }
            Causality::Input => matches!(
                self.state,
                State::Instantiated | State::InitializationMode | State::StepComplete
            ),
            Causality::Output | Causality::CalculatedParameter => false,
        };
        if ok {
            Ok(())
        } else {
            Err(FmuError::NotSettable {
                name,
                causality: spec.causality.as_str(),
                state: self.state,
            })
        }
    }

    /// Set one variable.
    pub fn set(
        &mut self,
        function: &'static str,
        ty: VarType,
        vr: u32,
        value: Value<'_>,
    ) -> Result<(), FmuError> {
        let (spec, element) = variables::lookup(vr, ty).ok_or(FmuError::UnknownValueReference {
            function,
            ty: ty.xml_element(),
            vr,
        })?;
        let name = element_name(spec, element);
        self.check_settable(spec, name.clone())?;
        let invalid = |value: String, reason| FmuError::InvalidValue {
            name: name.clone(),
            value,
            reason,
        };
        match (spec.id, value) {
            (VarId::Well, Value::String(s)) => self.params.well = s.to_owned(),
            (VarId::Model, Value::Integer(m)) => {
                if !(0..=3).contains(&m) {
                    return Err(invalid(
                        m.to_string(),
                        "the transverse model must be 1, 2 or 3, or 0 for well.toml's",
                    ));
                }
                self.params.model = m;
            }
            (VarId::NodeSpacing, Value::Real(x)) => {
                if !(x.is_finite() && x >= 0.0) {
                    return Err(invalid(
                        x.to_string(),
                        "must be finite and positive, or 0 for well.toml's",
                    ));
                }
                // -0 is 0: the well's own spacing
                self.params.node_spacing = x + 0.0;
            }
            (VarId::UseInternalUnit, Value::Boolean(b)) => self.params.use_internal_unit = b,
            (VarId::PolishedRodPosition, Value::Real(x)) => {
                if !x.is_finite() {
                    return Err(invalid(x.to_string(), "must be finite"));
                }
                self.input.value = x;
                self.input.derivative = None;
                return Ok(());
            }
            _ => {
                return Err(FmuError::UnknownValueReference {
                    function,
                    ty: ty.xml_element(),
                    vr,
                })
            }
        }
        // a parameter changed: the model is built again from the new values
        self.model = None;
        Ok(())
    }

    /// Read one variable. In initialisation mode, reading a calculated variable builds the
    /// model from the parameters set so far.
    pub fn get(
        &mut self,
        function: &'static str,
        ty: VarType,
        vr: u32,
    ) -> Result<Value<'_>, FmuError> {
        let (spec, element) = variables::lookup(vr, ty).ok_or(FmuError::UnknownValueReference {
            function,
            ty: ty.xml_element(),
            vr,
        })?;
        let calculated = matches!(
            spec.causality,
            Causality::Output | Causality::CalculatedParameter
        );
        if calculated {
            if self.state == State::InitializationMode {
                self.ensure_model()?;
            }
            self.refresh_outputs(spec.id);
        }
        let o = &self.outputs;
        Ok(match spec.id {
            VarId::Well => Value::String(self.params.well.as_c_str()),
            VarId::Model => Value::Integer(self.params.model),
            VarId::NodeSpacing => Value::Real(self.params.node_spacing),
            VarId::UseInternalUnit => Value::Boolean(self.params.use_internal_unit),
            VarId::PolishedRodPosition => Value::Real(self.input.value),
            VarId::PolishedRodDisplacement => Value::Real(o.polished_rod_displacement),
            VarId::PolishedRodLoad => Value::Real(o.polished_rod_load),
            VarId::PumpLoad => Value::Real(o.pump_load),
            VarId::MaxContactForce => Value::Real(o.max_contact_force),
            VarId::MaxContactMd => Value::Real(o.max_contact_md),
            VarId::CouplingsInContact => Value::Integer(o.couplings_in_contact),
            VarId::TubingWearDepthMax => Value::Real(o.tubing_wear_depth_max),
            VarId::ContactBinLength => Value::Real(o.contact_bin_length),
            VarId::ContactForce => {
                Value::Real(o.contact_force.get(element).copied().unwrap_or(f64::NAN))
            }
        })
    }

    /// fmi2SetRealInputDerivatives: only order 1 of the one input.
    pub fn set_input_derivative(
        &mut self,
        vr: u32,
        order: i32,
        value: f64,
    ) -> Result<(), FmuError> {
        let function = "fmi2SetRealInputDerivatives";
        let (spec, _) =
            variables::lookup(vr, VarType::Real).ok_or(FmuError::UnknownValueReference {
                function,
                ty: "Real",
                vr,
            })?;
        if spec.id != VarId::PolishedRodPosition {
            return Err(FmuError::InvalidValue {
                name: format!("{function}: the derivative of {}", spec.name),
                value: value.to_string(),
                reason: "only the input polished_rod_position takes derivatives",
            });
        }
        if order != 1 {
            return Err(FmuError::Unsupported {
                function,
                what: "an input derivative of order other than 1",
            });
        }
        if !value.is_finite() {
            return Err(FmuError::InvalidValue {
                name: "der(polished_rod_position)".into(),
                value: value.to_string(),
                reason: "must be finite",
            });
        }
        self.input.derivative = Some(value);
        Ok(())
    }
}

/// `name` or `name[i]` (1-based) of an element.
pub fn element_name(spec: &VarSpec, element: usize) -> String {
    if spec.count == 1 {
        spec.name.to_string()
    } else {
        format!("{}[{}]", spec.name, element + 1)
    }
}

#[cfg(unix)]
fn path_from_bytes(bytes: &[u8]) -> PathBuf {
    use std::os::unix::ffi::OsStrExt;
    PathBuf::from(std::ffi::OsStr::from_bytes(bytes))
}

#[cfg(not(unix))]
fn path_from_bytes(bytes: &[u8]) -> PathBuf {
    PathBuf::from(String::from_utf8_lossy(bytes).into_owned())
}

/// The folder of a `file:` URI (`file:///abs`, `file:/abs`, `file://localhost/abs`),
/// percent-decoded. Other schemes: `None`.
pub fn path_from_file_uri(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // authority: empty or localhost
        let slash = after.find('/')?;
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        &after[slash..]
    } else {
        rest
    };
    let bytes = path.as_bytes();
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
    Some(path_from_bytes(&out))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_values_parse() {
        let p = Params::from_start_values();
        assert_eq!(p.model, 0);
        assert_eq!(p.node_spacing.to_bits(), 0.0_f64.to_bits());
        assert!(p.use_internal_unit);
        assert!(p.well.as_bytes().is_empty());
    }

    fn set(slave: &mut Slave, id: VarId, value: Value<'_>) -> Result<(), FmuError> {
        let spec = variables::spec(id);
        slave.set("fmi2Set", spec.ty, spec.vr, value)
    }

    /// Issue 11: the start values leave the well's transverse settings in place; a value the
    /// master sets replaces them, and fmi2Reset brings the well's back.
    #[test]
    fn issue_11_model_and_node_spacing_apply_only_when_set() {
        let mut slave = Slave::new(None);
        slave.params.well = CString::new("/some/well").unwrap_or_default();
        let config = slave.config().map_err(|e| e.to_string());
        assert_eq!(
            config.as_ref().map(|c| (c.model, c.node_spacing)),
            Ok((None, None))
        );
        assert_eq!(set(&mut slave, VarId::Model, Value::Integer(2)), Ok(()));
        assert_eq!(
            set(&mut slave, VarId::NodeSpacing, Value::Real(3.81)),
            Ok(())
        );
        let config = slave.config().map_err(|e| e.to_string());
        assert_eq!(
            config.as_ref().map(|c| (c.model, c.node_spacing)),
            Ok((Some(2), Some(3.81)))
        );
        // 0 again: the well's
        assert_eq!(set(&mut slave, VarId::Model, Value::Integer(0)), Ok(()));
        assert_eq!(
            set(&mut slave, VarId::NodeSpacing, Value::Real(-0.0)),
            Ok(())
        );
        let config = slave.config().map_err(|e| e.to_string());
        assert_eq!(
            config.as_ref().map(|c| (c.model, c.node_spacing)),
            Ok((None, None))
        );
        for bad in [-1, 4] {
            let e = set(&mut slave, VarId::Model, Value::Integer(bad));
            assert!(
                matches!(e, Err(FmuError::InvalidValue { .. })),
                "{bad}: {e:?}"
            );
        }
        for bad in [-0.5, f64::NAN, f64::INFINITY] {
            let e = set(&mut slave, VarId::NodeSpacing, Value::Real(bad));
            assert!(
                matches!(e, Err(FmuError::InvalidValue { .. })),
                "{bad}: {e:?}"
            );
        }
        assert_eq!(set(&mut slave, VarId::Model, Value::Integer(3)), Ok(()));
        slave.reset();
        assert_eq!(slave.params.model, 0);
        assert_eq!(slave.params.node_spacing.to_bits(), 0.0_f64.to_bits());
    }

    #[test]
    fn file_uris() {
        assert_eq!(
            path_from_file_uri("file:///a/b%20c/res"),
            Some(PathBuf::from("/a/b c/res"))
        );
        assert_eq!(path_from_file_uri("file:/a/b"), Some(PathBuf::from("/a/b")));
        assert_eq!(
            path_from_file_uri("file://localhost/a"),
            Some(PathBuf::from("/a"))
        );
        assert_eq!(path_from_file_uri("file://host/a"), None);
        assert_eq!(path_from_file_uri("http://x/a"), None);
        assert_eq!(
            path_from_file_uri("file:///a%2"),
            Some(PathBuf::from("/a%2"))
        );
    }

    #[test]
    fn input_hold_extrapolates_without_lag() {
        let mut hold = InputHold::new();
        hold.value = 1.0;
        assert!(
            (hold.target(0.0, 0.1) - 1.0).abs() < 1e-15,
            "no history: hold"
        );
        hold.previous = Some((0.0, 1.0));
        hold.value = 1.5;
        // slope 5 m/s from the previous sample
        assert!((hold.target(0.1, 0.1) - 2.0).abs() < 1e-12);
        hold.derivative = Some(-1.0);
        assert!((hold.target(0.1, 0.1) - 1.4).abs() < 1e-12);
    }
}

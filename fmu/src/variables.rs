//! The FMU's variables: one table, [`VARIABLES`], read by the C API (value references, types,
//! which calls may set what) and by the modelDescription.xml writer, so the two cannot drift.
//!
//! Value references are unique over all types (FMI 2.0 only needs them unique per type).
//! Array variables (`contact_force`) are expanded into structured scalar names
//! `contact_force[1]` ... `contact_force[N]` with consecutive value references.

/// Number of measured-depth bins of the `contact_force[i]` outputs.
///
/// The bins are fixed for a run: `CONTACT_BINS` bins of equal length `contact_bin_length`
/// from the wellhead (MD 0) down to the rod-string length (the pump's MD at the bottom of the
/// stroke); bin `i` (1-based) covers MD `[(i-1) b, i b)` with `b = contact_bin_length`, the
/// last bin closed at its bottom. Its value is the largest contact force per length, N/m,
/// among the transverse nodes whose current MD lies in the bin (0 when none touches), as
/// `rodwear_sim::Outputs::contact_force_bins_n_per_m` gives it.
pub const CONTACT_BINS: usize = 20;

/// FMI 2.0 base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    pub fn xml_element(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

/// FMI 2.0 causality (the subset this FMU uses).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// FMI 2.0 variability (the subset this FMU uses).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` attribute. Inputs carry no `initial` attribute (they have a start value).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Calculated,
    /// Attribute left out (inputs).
    Unspecified,
}

impl Initial {
    pub fn as_str(self) -> Option<&'static str> {
        match self {
            Initial::Exact => Some("exact"),
            Initial::Calculated => Some("calculated"),
            Initial::Unspecified => None,
        }
    }
}

/// What a variable is, for the code that reads and writes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarId {
    Well,
    Model,
    NodeSpacing,
    UseInternalUnit,
    PolishedRodPosition,
    PolishedRodDisplacement,
    PolishedRodLoad,
    PumpLoad,
    MaxContactForce,
    MaxContactMd,
    CouplingsInContact,
    TubingWearDepthMax,
    ContactBinLength,
    ContactForce,
}

/// One row of the variable table. `count > 1` makes an array expanded to `name[1]..name[count]`
/// with value references `vr .. vr + count - 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VarSpec {
    pub id: VarId,
    pub name: &'static str,
    pub vr: u32,
    pub count: usize,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Initial,
    /// Start value as written into the XML and parsed for the instance's defaults.
    pub start: Option<&'static str>,
    /// `min` and `max` attributes of the XML: the range `fmi2Set*` accepts (Real and Integer).
    pub min: Option<&'static str>,
    pub max: Option<&'static str>,
    pub unit: Option<&'static str>,
    pub description: &'static str,
}

/// Template of a fixed parameter with an exact start value.
const PARAMETER: VarSpec = VarSpec {
    id: VarId::Well,
    name: "",
    vr: 0,
    count: 1,
    ty: VarType::Real,
    causality: Causality::Parameter,
    variability: Variability::Fixed,
    initial: Initial::Exact,
    start: None,
    min: None,
    max: None,
    unit: None,
    description: "",
};

/// Template of a continuous Real output computed by the model.
const OUTPUT: VarSpec = VarSpec {
    causality: Causality::Output,
    variability: Variability::Continuous,
    initial: Initial::Calculated,
    ..PARAMETER
};

/// The variable table, in modelDescription.xml order.
pub const VARIABLES: &[VarSpec] = &[
    VarSpec {
        id: VarId::Well,
        name: "well",
        vr: 0,
        ty: VarType::String,
        start: Some(""),
        description: "Well folder (well.toml + survey.csv) or its well.toml; empty: the \
                      paper-example well shipped in the FMU's resources/paper-example",
        ..PARAMETER
    },
    VarSpec {
        id: VarId::Model,
        name: "model",
        vr: 1,
        ty: VarType::Integer,
        start: Some("0"),
        min: Some("0"),
        max: Some("3"),
        description: "Transverse model of the seed paper: 0 (the start value): [transverse] \
                      model of well.toml; 1, 2 or 3: that model instead of the well's",
        ..PARAMETER
    },
    VarSpec {
        id: VarId::NodeSpacing,
        name: "node_spacing",
        vr: 2,
        start: Some("0"),
        min: Some("0"),
        unit: Some("m"),
        description: "Target transverse node spacing: 0 (the start value): [transverse] \
                      node_spacing of well.toml; otherwise that spacing instead of the well's, \
                      checked against the well like well.toml's (at least 0.05 m, at most a \
                      rod's length)",
        ..PARAMETER
    },
    VarSpec {
        id: VarId::UseInternalUnit,
        name: "use_internal_unit",
        vr: 3,
        ty: VarType::Boolean,
        start: Some("true"),
        description: "true: the well's own pumping-unit model moves the polished rod; false: \
                      the input polished_rod_position does",
        ..PARAMETER
    },
    VarSpec {
        id: VarId::PolishedRodPosition,
        name: "polished_rod_position",
        vr: 4,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: Initial::Unspecified,
        start: Some("0"),
        unit: Some("m"),
        description: "Polished-rod position, positive down from the top of the stroke (used \
                      when use_internal_unit = false); first-order hold, see the crate docs",
        ..PARAMETER
    },
    VarSpec {
        id: VarId::PolishedRodDisplacement,
        name: "polished_rod_displacement",
        vr: 5,
        unit: Some("m"),
        description: "Polished-rod position the model used, positive down from the top of the \
                      stroke",
        ..OUTPUT
    },
    VarSpec {
        id: VarId::PolishedRodLoad,
        name: "polished_rod_load",
        vr: 6,
        unit: Some("N"),
        description: "Polished-rod load (tension positive)",
        ..OUTPUT
    },
    VarSpec {
        id: VarId::PumpLoad,
        name: "pump_load",
        vr: 8,
        unit: Some("N"),
        description: "Axial load on the bottom of the rod string (tension positive)",
        ..OUTPUT
    },
    VarSpec {
        id: VarId::MaxContactForce,
        name: "max_contact_force",
        vr: 9,
        unit: Some("N/m"),
        description: "Largest rod-tubing contact force per length over all nodes at this instant",
        ..OUTPUT
    },
    VarSpec {
        id: VarId::MaxContactMd,
        name: "max_contact_md",
        vr: 10,
        unit: Some("m"),
        description: "Measured depth of the node carrying max_contact_force (0 when no node is \
                      in contact)",
        ..OUTPUT
    },
    VarSpec {
        id: VarId::CouplingsInContact,
        name: "couplings_in_contact",
        vr: 11,
        ty: VarType::Integer,
        variability: Variability::Discrete,
        description: "Number of coupling nodes touching the tubing at this instant",
        ..OUTPUT
    },
    VarSpec {
        id: VarId::TubingWearDepthMax,
        name: "tubing_wear_depth_max",
        vr: 12,
        unit: Some("m"),
        description: "Deepest tubing wear groove, at the wear rate accumulated since the \
                      start of the run, projected to one operating year",
        ..OUTPUT
    },
    VarSpec {
        id: VarId::ContactBinLength,
        name: "contact_bin_length",
        vr: 13,
        causality: Causality::CalculatedParameter,
        variability: Variability::Fixed,
        unit: Some("m"),
        description: "Length of each contact_force[i] MD bin: rod-string length / number of \
                      bins; bin i covers MD [(i-1), i) x contact_bin_length",
        ..OUTPUT
    },
    VarSpec {
        id: VarId::ContactForce,
        name: "contact_force",
        vr: 100,
        count: CONTACT_BINS,
        unit: Some("N/m"),
        description: "Largest contact force per length among the nodes now in MD bin i, \
                      [(i-1), i) x contact_bin_length from the wellhead",
        ..OUTPUT
    },
];

/// One scalar variable after array expansion.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub spec: &'static VarSpec,
    /// 0-based element index within an array (0 for scalars).
    pub element: usize,
    /// Structured name (`contact_force[3]` for arrays).
    pub name: String,
    pub vr: u32,
}

/// All scalar variables in XML order (arrays expanded).
pub fn scalar_variables() -> Vec<ScalarVariable> {
    let mut out = Vec::new();
    for spec in VARIABLES {
        for element in 0..spec.count {
            let name = if spec.count == 1 {
                spec.name.to_string()
            } else {
                format!("{}[{}]", spec.name, element + 1)
            };
            out.push(ScalarVariable {
                spec,
                element,
                name,
                vr: spec.vr + element as u32,
            });
        }
    }
    out
}

/// The table row and element index for a value reference of the given type.
pub fn lookup(vr: u32, ty: VarType) -> Option<(&'static VarSpec, usize)> {
    VARIABLES.iter().find_map(|spec| {
        let count = spec.count as u32;
        (spec.ty == ty && vr >= spec.vr && vr - spec.vr < count)
            .then(|| (spec, (vr - spec.vr) as usize))
    })
}

/// The table row for a variable id (every id has exactly one row).
pub fn spec(id: VarId) -> &'static VarSpec {
    // The table is a constant that lists every VarId; a test checks it.
    VARIABLES
        .iter()
        .find(|s| s.id == id)
        .unwrap_or(&VARIABLES[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_and_names_are_unique() {
        let vars = scalar_variables();
        for (i, a) in vars.iter().enumerate() {
            for b in &vars[i + 1..] {
                assert_ne!(a.vr, b.vr, "{} and {}", a.name, b.name);
                assert_ne!(a.name, b.name);
            }
        }
        assert_eq!(vars.len(), VARIABLES.len() - 1 + CONTACT_BINS);
    }

    #[test]
    fn every_id_has_its_own_row_and_lookup_round_trips() {
        let ids = [
            VarId::Well,
            VarId::Model,
            VarId::NodeSpacing,
            VarId::UseInternalUnit,
            VarId::PolishedRodPosition,
            VarId::PolishedRodDisplacement,
            VarId::PolishedRodLoad,
            VarId::PumpLoad,
            VarId::MaxContactForce,
            VarId::MaxContactMd,
            VarId::CouplingsInContact,
            VarId::TubingWearDepthMax,
            VarId::ContactBinLength,
            VarId::ContactForce,
        ];
        assert_eq!(ids.len(), VARIABLES.len());
        for id in ids {
            assert_eq!(VARIABLES.iter().filter(|s| s.id == id).count(), 1);
            assert_eq!(spec(id).id, id);
        }
        for v in scalar_variables() {
            let (s, e) = lookup(v.vr, v.spec.ty).expect("lookup");
            assert_eq!((s.id, e), (v.spec.id, v.element));
            // a value reference of another type is not found
            let other = if v.spec.ty == VarType::Real {
                VarType::Integer
            } else {
                VarType::Real
            };
            assert!(lookup(v.vr, other).is_none());
        }
    }

    #[test]
    fn start_values_lie_within_min_and_max() {
        for s in VARIABLES {
            let Some(start) = s.start else { continue };
            for (bound, below) in [(s.min, true), (s.max, false)] {
                let Some(bound) = bound else { continue };
                let (start, bound): (f64, f64) = match (start.parse(), bound.parse()) {
                    (Ok(a), Ok(b)) => (a, b),
                    _ => panic!("{}: {start} or {bound} is not a number", s.name),
                };
                assert!(
                    if below {
                        bound <= start
                    } else {
                        start <= bound
                    },
                    "{}: start {start}, bound {bound}",
                    s.name
                );
            }
        }
    }

    #[test]
    fn inputs_and_parameters_have_start_values_outputs_do_not() {
        for s in VARIABLES {
            match s.causality {
                Causality::Parameter | Causality::Input => assert!(s.start.is_some(), "{}", s.name),
                Causality::Output | Causality::CalculatedParameter => {
                    assert!(s.start.is_none(), "{}", s.name);
                    assert_eq!(s.initial, Initial::Calculated);
                }
            }
        }
    }
}

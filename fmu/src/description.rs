//! modelDescription.xml, written from [`crate::variables::VARIABLES`] (the same table the C
//! API dispatches on), and the GUID that ties the XML to the binary.
//!
//! The GUID is a 128-bit FNV-1a hash of the XML written without it, formatted like a UUID: it
//! changes whenever anything in the description changes, and the binary computes the same
//! value at `fmi2Instantiate`, so an FMU whose XML and library come from different builds is
//! refused.

use std::fmt::Write as _;

use crate::variables::{scalar_variables, Causality, Initial};

/// FMI `modelIdentifier`: the shared library is `binaries/linux64/rodwear.so`.
pub const MODEL_IDENTIFIER: &str = "rodwear";

/// Log categories offered in the XML and accepted by `fmi2SetDebugLogging`.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logStatusError",
        "Calls that return fmi2Error or fmi2Fatal (always logged)",
    ),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    (
        "logEvents",
        "Initialisation, parameters applied, reset, terminate",
    ),
];

/// Units used by the variables, with their SI base-unit exponents (kg, m, s).
const UNITS: &[(&str, i32, i32, i32)] = &[("m", 0, 1, 0), ("N", 1, 1, -2), ("N/m", 1, 0, -2)];

/// Escape text for an XML attribute value.
pub fn escape_xml(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// 128-bit FNV-1a.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u128::from(b)).wrapping_mul(PRIME))
}

fn write_description(guid: &str) -> String {
    let vars = scalar_variables();
    let mut x = String::new();
    // `write!` into a String cannot fail.
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="rodwear" guid="{guid}" description="{}" author="rodwear" version="{}" generationTool="rodwear-fmu {}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        escape_xml(
            "Sucker-rod string in a directional well: longitudinal wave equation, transverse \
             vibration models 1-3 with rod-tubing contact, tubing wear"
        ),
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>"#
    );
    let _ = writeln!(x, "  <UnitDefinitions>");
    for (name, kg, m, s) in UNITS {
        let mut base = String::new();
        for (exp, sym) in [(kg, "kg"), (m, "m"), (s, "s")] {
            if *exp != 0 {
                let _ = write!(base, r#" {sym}="{exp}""#);
            }
        }
        let _ = writeln!(
            x,
            r#"    <Unit name="{}"><BaseUnit{base}/></Unit>"#,
            escape_xml(name)
        );
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
    let _ = writeln!(x, "  <LogCategories>");
    for (name, d) in LOG_CATEGORIES {
        let _ = writeln!(
            x,
            r#"    <Category name="{name}" description="{}"/>"#,
            escape_xml(d)
        );
    }
    let _ = writeln!(x, "  </LogCategories>");
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.01"/>"#
    );
    let _ = writeln!(x, "  <ModelVariables>");
    for (i, v) in vars.iter().enumerate() {
        let s = v.spec;
        let _ = writeln!(x, "    <!-- index {} -->", i + 1);
        let mut attrs = format!(
            r#"name="{}" valueReference="{}" causality="{}" variability="{}""#,
            escape_xml(&v.name),
            v.vr,
            s.causality.as_str(),
            s.variability.as_str()
        );
        if let Some(initial) = s.initial.as_str() {
            let _ = write!(attrs, r#" initial="{initial}""#);
        }
        let _ = write!(attrs, r#" description="{}""#, escape_xml(s.description));
        let mut type_attrs = String::new();
        if let Some(unit) = s.unit {
            let _ = write!(type_attrs, r#" unit="{}""#, escape_xml(unit));
        }
        for (attr, value) in [("min", s.min), ("max", s.max), ("start", s.start)] {
            if let Some(value) = value {
                let _ = write!(type_attrs, r#" {attr}="{}""#, escape_xml(value));
            }
        }
        let _ = writeln!(
            x,
            "    <ScalarVariable {attrs}>\n      <{}{type_attrs}/>\n    </ScalarVariable>",
            s.ty.xml_element()
        );
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    let _ = writeln!(x, "    <Outputs>");
    for (i, v) in vars.iter().enumerate() {
        if v.spec.causality == Causality::Output {
            let _ = writeln!(x, r#"      <Unknown index="{}"/>"#, i + 1);
        }
    }
    let _ = writeln!(x, "    </Outputs>");
    let _ = writeln!(x, "    <InitialUnknowns>");
    for (i, v) in vars.iter().enumerate() {
        let calculated_output =
            v.spec.causality == Causality::Output && v.spec.initial == Initial::Calculated;
        if calculated_output || v.spec.causality == Causality::CalculatedParameter {
            let _ = writeln!(x, r#"      <Unknown index="{}"/>"#, i + 1);
        }
    }
    let _ = writeln!(x, "    </InitialUnknowns>");
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

/// The GUID of this build's model description.
pub fn guid() -> String {
    let h = fnv1a_128(write_description("").as_bytes());
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The complete modelDescription.xml.
pub fn model_description_xml() -> String {
    write_description(&guid())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn guid_is_stable_and_embedded() {
        let g = guid();
        assert_eq!(g, guid());
        assert_eq!(g.len(), 38);
        assert!(model_description_xml().contains(&format!("guid=\"{g}\"")));
    }

    #[test]
    fn every_variable_appears_once_with_its_value_reference() {
        let xml = model_description_xml();
        for v in scalar_variables() {
            let needle = format!(r#"name="{}" valueReference="{}""#, v.name, v.vr);
            assert_eq!(xml.matches(&needle).count(), 1, "{needle}");
        }
    }

    #[test]
    fn the_guid_is_never_empty_and_looks_like_a_uuid() {
        let g = guid();
        assert!(g.starts_with('{') && g.ends_with('}'), "{g}");
        let groups: Vec<usize> = g[1..g.len() - 1].split('-').map(str::len).collect();
        assert_eq!(groups, [8, 4, 4, 4, 12], "{g}");
        assert!(g[1..g.len() - 1]
            .chars()
            .all(|c| c == '-' || c.is_ascii_hexdigit()));
    }

    #[test]
    fn model_and_node_spacing_start_at_zero_within_their_min_and_max() {
        let xml = model_description_xml();
        assert!(
            xml.contains(r#"<Integer min="0" max="3" start="0"/>"#),
            "model"
        );
        assert!(
            xml.contains(r#"<Real unit="m" min="0" start="0"/>"#),
            "node_spacing"
        );
        assert!(xml.contains("0 (the start value): [transverse] model of well.toml"));
        assert!(xml.contains("0 (the start value): [transverse] node_spacing of well.toml"));
    }

    #[test]
    fn escaping() {
        assert_eq!(escape_xml(r#"a<b>&"c'"#), "a&lt;b&gt;&amp;&quot;c&apos;");
    }
}

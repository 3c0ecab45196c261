//! Quantities with units at the edges: `"22 mm"`, `"30e6 psi"`, `"6 spm"`.
//!
//! Every physical quantity in `well.toml` is a string holding a number and a unit. This module
//! turns such strings into SI values (m, kg, s, N, Pa, rad) and rejects bare numbers and
//! unknown units. Inside rodwear everything is SI; units appear only here and in reports.

use std::fmt;

/// The physical dimension a field expects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    Length,
    Mass,
    Time,
    Density,
    Pressure,
    Force,
    /// Strokes per time; SI value in strokes per second (Hz).
    StrokeRate,
    /// Wear factor, 1/pressure; SI value in 1/Pa.
    InversePressure,
    /// Damping per length of rod, force * time / length^2 (N*s/m2).
    DampingPerLength,
    /// Mass per length (kg/m).
    LinearDensity,
    /// Angle; SI value in radians.
    Angle,
    /// Speed (m/s).
    Velocity,
    /// Dynamic viscosity (Pa*s).
    Viscosity,
}

impl Dimension {
    /// Units accepted for this dimension, for error messages.
    pub fn examples(self) -> &'static str {
        match self {
            Dimension::Length => "m, mm, cm, km, in, ft",
            Dimension::Mass => "kg, g, lb",
            Dimension::Time => "s, ms, min, h",
            Dimension::Density => "kg/m3, g/cm3, lb/ft3, lb/gal",
            Dimension::Pressure => "Pa, kPa, MPa, GPa, bar, psi, ksi",
            Dimension::Force => "N, kN, lbf, klbf",
            Dimension::StrokeRate => "spm, 1/min, 1/s, Hz",
            Dimension::InversePressure => "1/Pa, 1/MPa, 1/psi",
            Dimension::DampingPerLength => "N*s/m2, lbf*s/ft2",
            Dimension::LinearDensity => "kg/m, lb/ft",
            Dimension::Angle => "deg, rad",
            Dimension::Velocity => "m/s, ft/s, ft/min",
            Dimension::Viscosity => "Pa*s, mPa*s, cP",
        }
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            Dimension::Length => "length",
            Dimension::Mass => "mass",
            Dimension::Time => "time",
            Dimension::Density => "density",
            Dimension::Pressure => "pressure",
            Dimension::Force => "force",
            Dimension::StrokeRate => "stroke rate",
            Dimension::InversePressure => "inverse pressure (wear factor)",
            Dimension::DampingPerLength => "damping per length",
            Dimension::LinearDensity => "mass per length",
            Dimension::Angle => "angle",
            Dimension::Velocity => "velocity",
            Dimension::Viscosity => "viscosity",
        };
        f.write_str(s)
    }
}

/// One inch, m (exact).
pub const INCH: f64 = 0.0254;
/// One international foot, m (exact).
pub const FOOT: f64 = 0.3048;
/// One avoirdupois pound, kg (exact).
pub const POUND: f64 = 0.453_592_37;
/// One pound-force, N (exact: POUND times standard gravity).
pub const LBF: f64 = 4.448_221_615_260_5;
/// One pound-force per square inch, Pa.
pub const PSI: f64 = 6_894.757_293_168_361;
/// Standard gravity, m/s2 (exact), the factor of kgf.
pub const GRAVITY: f64 = 9.806_65;

/// (unit spelling, dimension, factor to SI).
const UNITS: &[(&str, Dimension, f64)] = &[
    ("m", Dimension::Length, 1.0),
    ("mm", Dimension::Length, 1e-3),
    ("cm", Dimension::Length, 1e-2),
    ("km", Dimension::Length, 1e3),
    ("in", Dimension::Length, INCH),
    ("ft", Dimension::Length, FOOT),
    ("kg", Dimension::Mass, 1.0),
    ("g", Dimension::Mass, 1e-3),
    ("lb", Dimension::Mass, POUND),
    ("lbm", Dimension::Mass, POUND),
    ("s", Dimension::Time, 1.0),
    ("ms", Dimension::Time, 1e-3),
    ("min", Dimension::Time, 60.0),
    ("h", Dimension::Time, 3600.0),
    ("kg/m3", Dimension::Density, 1.0),
    ("g/cm3", Dimension::Density, 1e3),
    ("lb/ft3", Dimension::Density, POUND / (FOOT * FOOT * FOOT)),
    ("lbm/ft3", Dimension::Density, POUND / (FOOT * FOOT * FOOT)),
    ("lb/gal", Dimension::Density, POUND / 3.785_411_784e-3),
    ("ppg", Dimension::Density, POUND / 3.785_411_784e-3),
    ("Pa", Dimension::Pressure, 1.0),
    ("kPa", Dimension::Pressure, 1e3),
    ("MPa", Dimension::Pressure, 1e6),
    ("GPa", Dimension::Pressure, 1e9),
    ("bar", Dimension::Pressure, 1e5),
    ("psi", Dimension::Pressure, PSI),
    ("ksi", Dimension::Pressure, 1e3 * PSI),
    ("N", Dimension::Force, 1.0),
    ("kN", Dimension::Force, 1e3),
    ("lbf", Dimension::Force, LBF),
    ("klbf", Dimension::Force, 1e3 * LBF),
    ("kgf", Dimension::Force, GRAVITY),
    ("spm", Dimension::StrokeRate, 1.0 / 60.0),
    ("1/min", Dimension::StrokeRate, 1.0 / 60.0),
    ("1/s", Dimension::StrokeRate, 1.0),
    ("Hz", Dimension::StrokeRate, 1.0),
    ("1/Pa", Dimension::InversePressure, 1.0),
    ("1/kPa", Dimension::InversePressure, 1e-3),
    ("1/MPa", Dimension::InversePressure, 1e-6),
    ("1/psi", Dimension::InversePressure, 1.0 / PSI),
    ("N*s/m2", Dimension::DampingPerLength, 1.0),
    ("Pa*s", Dimension::Viscosity, 1.0),
    ("mPa*s", Dimension::Viscosity, 1e-3),
    ("cP", Dimension::Viscosity, 1e-3),
    (
        "lbf*s/ft2",
        Dimension::DampingPerLength,
        LBF / (FOOT * FOOT),
    ),
    ("kg/m", Dimension::LinearDensity, 1.0),
    ("lb/ft", Dimension::LinearDensity, POUND / FOOT),
    ("deg", Dimension::Angle, std::f64::consts::PI / 180.0),
    ("rad", Dimension::Angle, 1.0),
    ("m/s", Dimension::Velocity, 1.0),
    ("ft/s", Dimension::Velocity, FOOT),
    ("ft/min", Dimension::Velocity, FOOT / 60.0),
];

/// Why a quantity string could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UnitError {
    #[error("{q} has no unit; write it as e.g. \"{example} {unit}\" (units for {dimension}: {units})", example = .value, unit = .suggest, units = .dimension.examples(), q = crate::error::quote(.text))]
    MissingUnit {
        text: String,
        value: f64,
        suggest: &'static str,
        dimension: Dimension,
    },
    #[error("{q}: unknown unit {uq} for {dimension} (use one of: {units})", units = .dimension.examples(), q = crate::error::quote(.text), uq = crate::error::quote(.unit))]
    UnknownUnit {
        text: String,
        unit: String,
        dimension: Dimension,
    },
    #[error("{q}: {uq} is a unit of {found}, but {dimension} is expected (use one of: {units})", units = .dimension.examples(), q = crate::error::quote(.text), uq = crate::error::quote(.unit))]
    WrongDimension {
        text: String,
        unit: String,
        found: Dimension,
        dimension: Dimension,
    },
    #[error("{q} is not a number followed by a unit", q = crate::error::quote(.text))]
    NotANumber { text: String },
    #[error("{q} is not finite", q = crate::error::quote(.text))]
    NotFinite { text: String },
}

fn si_unit(dimension: Dimension) -> &'static str {
    UNITS
        .iter()
        .find(|(_, d, f)| *d == dimension && (*f - 1.0).abs() < 1e-15)
        .map(|(u, _, _)| *u)
        .unwrap_or("m")
}

/// Normalise the spelling of a unit: `kg/m^3` and `kg/m³` become `kg/m3`, `N·s/m²` becomes
/// `N*s/m2`, spaces are dropped.
fn normalise_unit(unit: &str) -> String {
    unit.chars()
        .filter(|c| !c.is_whitespace() && *c != '^')
        .map(|c| match c {
            '³' => '3',
            '²' => '2',
            '·' | '.' => '*',
            other => other,
        })
        .collect()
}

/// Parse `"<number> <unit>"` into an SI value of the given dimension.
pub fn parse_quantity(text: &str, dimension: Dimension) -> Result<f64, UnitError> {
    let trimmed = text.trim();
    let split = trimmed
        .char_indices()
        .find(|&(i, c)| {
            !(c.is_ascii_digit()
                || c == '.'
                || c == '+'
                || c == '-'
                || ((c == 'e' || c == 'E')
                    && trimmed[i + 1..]
                        .chars()
                        .next()
                        .is_some_and(|n| n.is_ascii_digit() || n == '-' || n == '+')))
        })
        .map(|(i, _)| i)
        .unwrap_or(trimmed.len());
    let (number, unit) = trimmed.split_at(split);
    let value: f64 = number.trim().parse().map_err(|_| UnitError::NotANumber {
        text: text.to_string(),
    })?;
    if !value.is_finite() {
        return Err(UnitError::NotFinite {
            text: text.to_string(),
        });
    }
    let unit = normalise_unit(unit);
    if unit.is_empty() {
        return Err(UnitError::MissingUnit {
            text: text.to_string(),
            value,
            suggest: si_unit(dimension),
            dimension,
        });
    }
    match UNITS.iter().find(|(u, _, _)| *u == unit) {
        Some((_, d, factor)) if *d == dimension => Ok(value * factor),
        Some((u, d, _)) => Err(UnitError::WrongDimension {
            text: text.to_string(),
            unit: (*u).to_string(),
            found: *d,
            dimension,
        }),
        None => Err(UnitError::UnknownUnit {
            text: text.to_string(),
            unit,
            dimension,
        }),
    }
}

/// Factor that converts an SI value into the given unit, for column headers and reports.
pub fn factor_to_si(unit: &str) -> Option<f64> {
    let unit = normalise_unit(unit);
    UNITS
        .iter()
        .find(|(u, _, _)| *u == unit)
        .map(|(_, _, f)| *f)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    #[test]
    fn field_units_convert_to_si() {
        assert!(close(
            parse_quantity("0.875 in", Dimension::Length).unwrap(),
            0.022225,
            1e-12
        ));
        assert!(close(
            parse_quantity("30e6 psi", Dimension::Pressure).unwrap(),
            2.068_427e11,
            1e-6
        ));
        assert!(close(
            parse_quantity("6 spm", Dimension::StrokeRate).unwrap(),
            0.1,
            1e-12
        ));
        assert!(close(
            parse_quantity("62.4 lb/ft3", Dimension::Density).unwrap(),
            999.55,
            1e-4
        ));
        assert!(close(
            parse_quantity("1 lbf", Dimension::Force).unwrap(),
            4.448_221_6,
            1e-7
        ));
        assert!(close(
            parse_quantity("2 kg/m^3", Dimension::Density).unwrap(),
            2.0,
            1e-12
        ));
    }

    #[test]
    fn wear_factor_conversion_matches_handbook_value() {
        // 1e-10 1/psi = 1.4504e-14 1/Pa.
        let v = parse_quantity("1e-10 1/psi", Dimension::InversePressure).unwrap();
        assert!(close(v, 1.4504e-14, 1e-4), "{v}");
    }

    #[test]
    fn bare_number_and_unknown_unit_are_rejected() {
        assert!(matches!(
            parse_quantity("22", Dimension::Length),
            Err(UnitError::MissingUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("22 furlong", Dimension::Length),
            Err(UnitError::UnknownUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("22 psi", Dimension::Length),
            Err(UnitError::WrongDimension { .. })
        ));
        assert!(matches!(
            parse_quantity("abc m", Dimension::Length),
            Err(UnitError::NotANumber { .. })
        ));
        assert!(parse_quantity("NaN m", Dimension::Length).is_err());
        assert!(parse_quantity("inf m", Dimension::Length).is_err());
    }

    #[test]
    fn negative_and_exponent_numbers_parse() {
        assert!(close(
            parse_quantity("-1.5e3 mm", Dimension::Length).unwrap(),
            -1.5,
            1e-12
        ));
        assert!(close(
            parse_quantity("2E-3m", Dimension::Length).unwrap(),
            2e-3,
            1e-12
        ));
    }
}

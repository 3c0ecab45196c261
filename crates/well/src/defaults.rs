//! Every default value of well.toml, in one place, SI units, each with its source.
//!
//! A key may be left out of well.toml only where a default is listed here; the geometry a user
//! always knows (tubing, rod diameters and lengths, plunger size, stroke and speed) has none.

use crate::model::{ContactForceRule, RodGrade, TransverseModel};

use crate::units::{FOOT, INCH, LBF, POUND, PSI};

/// Survey file name next to well.toml: `"survey.csv"` (docs/formats.md).
pub const SURVEY_FILE: &str = "survey.csv";

/// Tubing minimum yield strength: 55 ksi = 379.2 MPa, the API 5CT J-55 grade, the most common
/// grade of production tubing in rod-pumped wells.
pub const TUBING_YIELD_STRENGTH: f64 = 55e3 * PSI;
/// Tubing head pressure: 0.5 MPa (about 70 psi), a typical flow-line back pressure.
pub const WELLHEAD_PRESSURE: f64 = 0.5e6;

/// Length of one sucker rod: 25 ft = 7.62 m, the API Spec 11B standard length.
pub const ROD_LENGTH: f64 = 25.0 * FOOT;
/// Coupling length: 4 in = 101.6 mm, API Spec 11B full-size couplings for 5/8 to 1 in rods.
pub const COUPLING_LENGTH: f64 = 4.0 * INCH;
/// Steel density: 7850 kg/m3 (API RP 11L uses 490 lb/ft3 = 7849 kg/m3).
pub const STEEL_DENSITY: f64 = 7850.0;
/// Young's modulus of rod steel: 30.5e6 psi = 210.3 GPa, the value of API RP 11L.
pub const STEEL_ELASTIC_MODULUS: f64 = 30.5e6 * PSI;

/// API Spec 11B full-size coupling outer diameters by rod size (rod diameter, coupling OD), m.
/// Used when `coupling_diameter` is left out and the rod diameter is within
/// [`API_SIZE_TOLERANCE`] of one of these sizes; other sizes must give it.
pub const API_COUPLINGS: &[(f64, f64)] = &[
    (0.625 * INCH, 1.5 * INCH),
    (0.75 * INCH, 1.625 * INCH),
    (0.875 * INCH, 1.8125 * INCH),
    (1.0 * INCH, 2.1875 * INCH),
    (1.125 * INCH, 2.375 * INCH),
];
/// API RP 11L rod weights in air, couplings included (rod diameter, mass per length), kg/m:
/// 5/8 in 1.135, 3/4 in 1.634, 7/8 in 2.224, 1 in 2.904, 1-1/8 in 3.676 lb/ft (API RP 11L,
/// "Recommended Practice for Design Calculations for Sucker Rod Pumping Systems", table of
/// rod data). The weights field analyses use; steel density times the body and coupling
/// volumes gives about 4 % less (upsets, wrench squares). Used for a `kind = "rod"` taper of an
/// API size whose well.toml gives neither `density` nor `weight_per_length`. With the default
/// modulus ([`STEEL_ELASTIC_MODULUS`]) they give a wave speed of 16,287 to 16,291 ft/s, the
/// RP 11L field value 16,300 ft/s to 0.1 %.
pub const API_ROD_WEIGHTS: &[(f64, f64)] = &[
    (0.625 * INCH, 1.135 * POUND / FOOT),
    (0.75 * INCH, 1.634 * POUND / FOOT),
    (0.875 * INCH, 2.224 * POUND / FOOT),
    (1.0 * INCH, 2.904 * POUND / FOOT),
    (1.125 * INCH, 3.676 * POUND / FOOT),
];
/// How close (m) a rod diameter must be to an API size to take its coupling default: 0.3 mm
/// (so a metric 22 mm rod takes the 7/8 in coupling, 46.0 mm, as in the seed paper).
pub const API_SIZE_TOLERANCE: f64 = 0.3e-3;

/// Pump fillage: 1.0 (a full barrel every stroke).
pub const PUMP_FILLAGE: f64 = 1.0;
/// Plunger-barrel friction: 500 N (about 110 lbf), a typical value for a metal plunger.
pub const PUMP_FRICTION: f64 = 500.0;
/// Pump intake pressure: 1 MPa (about 145 psi), a typical intake pressure of a pumped-off
/// well with a fluid level some 100 m above the pump.
pub const PUMP_INTAKE_PRESSURE: f64 = 1.0e6;

/// Rod grade: D (API Spec 11B, T = 115 ksi), the common grade of rods in deviated wells.
pub const ROD_GRADE: RodGrade = RodGrade::D;
/// API RP 11BR service factor: 1.0 (non-corrosive service).
pub const SERVICE_FACTOR: f64 = 1.0;

/// Fluid density: 1000 kg/m3 (specific gravity 1, the reference of API RP 11L).
pub const FLUID_DENSITY: f64 = 1000.0;
/// Dimensionless damping factor of the wave equation: 0.05 (Gibbs' typical 0.05-0.1 range).
pub const FLUID_DAMPING: f64 = 0.05;

/// Longitudinal grid spacing: 5 m.
pub const SEGMENT_LENGTH: f64 = 5.0;
/// Rod-tubing Coulomb friction coefficient: 0.2 (steel on steel in produced fluid).
pub const FRICTION_COEFFICIENT: f64 = 0.2;
/// Warm-up cycles at most before the periodic state: 20.
pub const MAX_CYCLES: u32 = 20;
/// Cycle-to-cycle relative change of the polished-rod load taken as periodic: 1e-3.
pub const PERIODIC_TOLERANCE: f64 = 1e-3;

/// Transverse model: model 1, the seed paper's.
pub const TRANSVERSE_MODEL: TransverseModel = TransverseModel::One;
/// Transverse node spacing: 0.5 m (seed paper, section 5: node positions are multiples of 0.5 m).
pub const NODE_SPACING: f64 = 0.5;
/// Rod-tube restitution coefficient gamma_s: 0.3 (assumption; the seed gives no value).
pub const RESTITUTION: f64 = 0.3;
/// Impact duration t_s of eq. (28): 1 ms.
pub const IMPACT_DURATION: f64 = 1e-3;
/// Viscous damping mu of eq. (15): 0.5 N*s/m2 per metre of rod (assumption).
pub const TRANSVERSE_DAMPING: f64 = 0.5;
/// Contact force rule: physical (docs/physics.md, erratum 7).
pub const CONTACT_RULE: ContactForceRule = ContactForceRule::Physical;

/// Tubing wear factor against steel couplings: 2e-10 1/psi (order of the White-Dawson
/// laboratory values for steel on steel in brine; calibrate to the field).
pub const TUBING_WEAR_FACTOR: f64 = 2e-10 / PSI;
/// Tubing wear factor against the rod body: 2e-10 1/psi (as for couplings).
pub const ROD_BODY_WEAR_FACTOR: f64 = 2e-10 / PSI;
/// Wear factor of the coupling itself: 1e-10 1/psi (assumption: hardened couplings).
pub const COUPLING_WEAR_FACTOR: f64 = 1e-10 / PSI;
/// Share of the year the unit runs: 0.95.
pub const RUNTIME_FRACTION: f64 = 0.95;
/// Fraction of the tubing wall worn at end of life: 0.5.
pub const ALLOWED_WALL_LOSS: f64 = 0.5;
/// Side load per coupling above which guides are recommended: 200 lbf = 890 N (a common
/// rule of thumb in rod-guide placement).
pub const GUIDE_THRESHOLD: f64 = 200.0 * LBF;

/// Guides per rod: 4.
pub const GUIDES_PER_ROD: u32 = 4;
/// Guide length: 4 in = 101.6 mm (molded guides are 3 to 6 in long).
pub const GUIDE_LENGTH: f64 = 4.0 * INCH;
/// Wear factor of a polymer guide against the tubing: 2e-11 1/psi, a tenth of steel on steel
/// (assumption, order of magnitude only; calibrate to the field).
pub const GUIDE_WEAR_FACTOR: f64 = 2e-11 / PSI;

/// The API RP 11L weight in air (couplings included) for a rod diameter, kg/m, if it is an
/// API size.
pub fn api_rod_weight(rod_diameter: f64) -> Option<f64> {
    API_ROD_WEIGHTS
        .iter()
        .find(|(d, _)| (d - rod_diameter).abs() <= API_SIZE_TOLERANCE)
        .map(|&(_, w)| w)
}

/// The API coupling outer diameter for a rod diameter, if it is an API size.
pub fn api_coupling_diameter(rod_diameter: f64) -> Option<f64> {
    API_COUPLINGS
        .iter()
        .find(|(d, _)| (d - rod_diameter).abs() <= API_SIZE_TOLERANCE)
        .map(|&(_, c)| c)
}

//! Wear law, wall loss and burst strength: closed forms used by the accumulator and the report.

/// Seconds in a (Julian) year, 365.25 days.
pub const SECONDS_PER_YEAR: f64 = 365.25 * 86_400.0;

/// White-Dawson / Archard wear law: worn volume, m3, from the frictional energy `energy`, J,
/// and the wear factor `wear_factor`, 1/Pa: `V = WF * E`. Per unit length of tubing this reads
/// groove area = WF x (side force per length) x sliding distance.
pub fn worn_volume(wear_factor: f64, energy: f64) -> f64 {
    wear_factor * energy
}

/// Tubing wall thickness (OD - ID) / 2, m.
pub fn wall_thickness(inner_diameter: f64, outer_diameter: f64) -> f64 {
    0.5 * (outer_diameter - inner_diameter)
}

/// Barlow's formula: internal (burst) pressure at which the hoop stress reaches the yield
/// strength, `P = 2 Y t / OD`, Pa, for a remaining wall `t` (m; negative is taken as 0).
pub fn barlow_burst_pressure(yield_strength: f64, remaining_wall: f64, outer_diameter: f64) -> f64 {
    2.0 * yield_strength * remaining_wall.max(0.0) / outer_diameter
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn barlow_matches_api_example() {
        // 2-7/8 in J-55 tubing, 0.217 in wall: 2 * 55 ksi * 0.217 / 2.875 = 8303 psi.
        use rodwear_well::units::{INCH, PSI};
        let p = barlow_burst_pressure(55e3 * PSI, 0.217 * INCH, 2.875 * INCH) / PSI;
        assert!((p - 8302.6).abs() < 0.5, "{p}");
        assert!(barlow_burst_pressure(1.0, -1.0, 1.0).abs() < 1e-300);
    }
}

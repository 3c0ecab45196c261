//! The SVG plots of `rodwear longitudinal`.

use rodwear_longitudinal::PeriodicCycle;
use rodwear_plot::LinePlot;
use rodwear_well::Well;

/// The surface and pump dynamometer cards and the axial-force envelope of the periodic
/// cycle.
pub fn cards_and_axial(well: &Well, c: &PeriodicCycle) -> (String, String, String) {
    // Cards as the industry reads them: position above the bottom of the stroke (the
    // upstroke runs left to right along the top of the card); cards.csv keeps the model's
    // position, down from the top of the stroke.
    let kn = |v: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        let bottom = v.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        let mut pts: Vec<(f64, f64)> = v.into_iter().map(|(x, y)| (bottom - x, y / 1e3)).collect();
        if let Some(first) = pts.first().copied() {
            pts.push(first);
        }
        pts
    };
    let surface = LinePlot::new(
        &format!("Surface dynamometer card: {}", well.name),
        "Polished-rod position above the bottom of the stroke (m)",
        "Polished-rod load (kN)",
    )
    .line("periodic cycle", kn(c.surface_card()))
    .to_svg();
    let pump = LinePlot::new(
        &format!("Pump card: {}", well.name),
        "Plunger position above the bottom of its stroke (m)",
        "Pump load (kN, effective)",
    )
    .line("periodic cycle", kn(c.pump_card()))
    .hline(0.0, "zero load")
    .to_svg();
    let e = c.envelope();
    let series = |v: &[f64]| -> Vec<(f64, f64)> {
        v.iter().zip(&e.md).map(|(f, md)| (f / 1e3, *md)).collect()
    };
    let axial = LinePlot::new(
        &format!(
            "Axial force envelope: {} (left of zero: compression)",
            well.name
        ),
        "Axial force (kN, tension positive)",
        "Measured depth at the bottom of the stroke (m)",
    )
    .line("effective min", series(&e.effective_min))
    .line("effective max", series(&e.effective_max))
    .line("effective mean", series(&e.effective_mean))
    .line("true min", series(&e.true_min))
    .line("true max", series(&e.true_max))
    .vline(0.0, "zero")
    .invert_y()
    .to_svg();
    (surface, pump, axial)
}

//! The SVG plots of `rodwear trajectory`.

use rodwear_plot::LinePlot;
use rodwear_well::Trajectory;

/// The plan view (north against east, equal scales) and the vertical section (TVD against
/// the horizontal displacement along the closure azimuth) of the trajectory sampled at `mds`,
/// with the survey stations by minimum curvature.
pub fn trajectory(name: &str, traj: &Trajectory, mds: &[f64]) -> (String, String) {
    let pts: Vec<_> = mds.iter().map(|&m| traj.at(m).position).collect();
    let mc = traj.minimum_curvature_positions();
    let plan = LinePlot::new(&format!("{name}: plan view"), "East (m)", "North (m)")
        .line(
            "smooth trajectory",
            pts.iter().map(|p| (p.y, p.x)).collect(),
        )
        .markers(
            "survey stations (minimum curvature)",
            mc.iter().map(|p| (p.y, p.x)).collect(),
        )
        .equal_aspect()
        .to_svg();
    let last = mc[mc.len() - 1];
    let closure = last.y.atan2(last.x);
    let (c, s) = (closure.cos(), closure.sin());
    let vs = |north: f64, east: f64| north * c + east * s;
    let section = LinePlot::new(
        &format!(
            "{name}: vertical section (closure azimuth {:.1} deg)",
            rodwear_well::csv_input::normalise_azimuth(closure).to_degrees()
        ),
        "Vertical section (m)",
        "TVD (m)",
    )
    .line(
        "smooth trajectory",
        pts.iter().map(|p| (vs(p.x, p.y), p.z)).collect(),
    )
    .markers(
        "survey stations (minimum curvature)",
        mc.iter().map(|p| (vs(p.x, p.y), p.z)).collect(),
    )
    .invert_y()
    .to_svg();
    (plan, section)
}

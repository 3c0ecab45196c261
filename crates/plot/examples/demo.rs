//! Writes demo plots to the current folder (for looking at the rendering).
use rodwear_plot::{Heatmap, LinePlot};

fn main() -> std::io::Result<()> {
    let card: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let t = i as f64 / 200.0 * std::f64::consts::TAU;
            (
                3.0 * (1.0 - t.cos()),
                40.0 + 15.0 * t.sin() + 5.0 * (2.0 * t).sin(),
            )
        })
        .collect();
    let svg = LinePlot::new(
        "Surface card",
        "Polished-rod position (m)",
        "Polished-rod load (kN)",
    )
    .line("cycle 1", card.clone())
    .markers("samples", card.iter().step_by(10).copied().collect())
    .hline(40.0, "static load")
    .to_svg();
    std::fs::write("card.svg", svg)?;
    let (nx, ny) = (60, 80);
    let x: Vec<f64> = (0..nx).map(|i| i as f64 * 10.0 / nx as f64).collect();
    let y: Vec<f64> = (0..ny).map(|j| j as f64 * 1305.0 / ny as f64).collect();
    let mut v = Vec::new();
    for yy in &y {
        for xx in &x {
            v.push((xx * 0.6).sin().abs() * (-((yy - 400.0) / 80.0).powi(2)).exp() * 1000.0);
        }
    }
    let svg = Heatmap::new(
        "Contact force, model 1",
        "Time (s)",
        "Measured depth (m)",
        "N/m",
        x,
        y,
        v,
    )
    .invert_y()
    .to_svg();
    std::fs::write("map.svg", svg)?;
    Ok(())
}

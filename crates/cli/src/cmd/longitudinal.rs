//! `rodwear longitudinal WELL --out DIR [--cycles N]`: pumping-unit motion and the damped
//! wave equation run to the periodic state; dynamometer cards, the axial-force envelope and a
//! summary.
//!
//! Writes `cards.csv` (one row per recorded instant of the periodic cycle), `axial.csv`
//! (force envelope by depth: MD of the node at the bottom of the stroke, min/max/mean true
//! axial force, then min/max/mean effective force), `summary.json`, and the plots
//! `surface_card.svg`, `pump_card.svg`, `axial_force.svg`.

use std::fmt::Write as _;
use std::path::PathBuf;

use rodwear_longitudinal::{run_to_periodic, CycleOptions, LongitudinalError, PeriodicCycle};
use rodwear_plot::LinePlot;
use rodwear_well::{load_well, Trajectory, Well};

use crate::error::CliError;
use crate::output::OutputDir;

#[derive(clap::Args)]
pub struct Args {
    /// Well folder or its well.toml.
    pub well: PathBuf,
    /// Output folder.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Run exactly N pumping cycles (the last one is recorded) instead of running until the
    /// cycle repeats (well.toml longitudinal.periodic_tolerance, at most max_cycles).
    #[arg(long, allow_negative_numbers = true)]
    pub cycles: Option<u32>,
}

fn failed(e: LongitudinalError) -> CliError {
    match e {
        LongitudinalError::Input(i) => CliError::Input(i),
        other => CliError::Failed(other.to_string()),
    }
}

pub fn run(args: &Args) -> Result<(), CliError> {
    if args.cycles == Some(0) {
        return Err(CliError::Usage("--cycles must be at least 1".into()));
    }
    let well = load_well(&args.well)?;
    let trajectory = Trajectory::from_survey(&well.survey)?;
    let mut opts = CycleOptions::from_well(&well);
    opts.fixed_cycles = args.cycles;
    let cycle = run_to_periodic(&well, &trajectory, &opts).map_err(failed)?;
    if !cycle.converged && args.cycles.is_none() {
        eprintln!(
            "warning: {}: not periodic after {} cycles (last relative change of the polished-rod load {:.2e}, tolerance {:.2e}); the last cycle is written",
            well.name, cycle.cycles_run, cycle.last_change, opts.tolerance
        );
    }

    let mut out = OutputDir::new(&args.out)?;
    out.write("cards.csv", cards_csv(&cycle))?;
    out.write("axial.csv", axial_csv(&cycle))?;
    out.write("summary.json", summary_json(&well, &cycle)?)?;
    let (surface, pump, axial) = plots(&well, &cycle);
    out.write("surface_card.svg", surface)?;
    out.write("pump_card.svg", pump)?;
    out.write("axial_force.svg", axial)?;
    for path in out.commit()? {
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn cards_csv(c: &PeriodicCycle) -> String {
    let mut s = String::from(
        "time_s,polished_rod_position_m,polished_rod_load_n,pump_position_m,pump_load_n\n",
    );
    for (k, t) in c.times().iter().enumerate() {
        let snap = c.snapshot_scalars(k);
        let _ = writeln!(
            s,
            "{:.4},{:.6},{:.3},{:.6},{:.3}",
            t, snap.0, snap.1, snap.2, snap.3
        );
    }
    s
}

fn axial_csv(c: &PeriodicCycle) -> String {
    let e = c.envelope();
    let mut s = String::from(
        "md_m,min_axial_force_n,max_axial_force_n,mean_axial_force_n,min_effective_force_n,max_effective_force_n,mean_effective_force_n\n",
    );
    for i in 0..e.md.len() {
        let _ = writeln!(
            s,
            "{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3}",
            e.md[i],
            e.true_min[i],
            e.true_max[i],
            e.true_mean[i],
            e.effective_min[i],
            e.effective_max[i],
            e.effective_mean[i]
        );
    }
    s
}

fn summary_json(well: &Well, c: &PeriodicCycle) -> Result<String, CliError> {
    let env = c.envelope();
    let range = |r: Option<(f64, f64)>| match r {
        Some((a, b)) => serde_json::json!({ "top_md_m": a, "bottom_md_m": b }),
        None => serde_json::Value::Null,
    };
    let pump_loads = c.pump_load();
    let v = serde_json::json!({
        "well": well.name,
        "peak_polished_rod_load_n": c.peak_polished_rod_load(),
        "min_polished_rod_load_n": c.min_polished_rod_load(),
        "polished_rod_stroke_m": c.stroke(),
        "pump_stroke_m": c.pump_stroke(),
        "delivered_plunger_travel_m": c.delivered_travel,
        "peak_pump_load_n": pump_loads.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v)),
        "min_pump_load_n": pump_loads.iter().fold(f64::INFINITY, |m, v| m.min(*v)),
        "period_s": c.period(),
        "time_step_s": c.time_step,
        "record_count": c.len(),
        "cycles_run": c.cycles_run,
        "converged": c.converged,
        "last_cycle_change": if c.last_change.is_finite() { serde_json::json!(c.last_change) } else { serde_json::Value::Null },
        "periodic_tolerance": well.longitudinal.periodic_tolerance,
        "energy": c.energy,
        "effective_compression": range(env.compression_range(true)),
        "true_compression": range(env.compression_range(false)),
        "notes": "Loads in N, tension positive. Polished-rod load is a true force; pump load and the effective columns are effective forces (true + fluid pressure x rod area), which govern buckling and side load. md_m of axial.csv is the MD of each rod node at the bottom of the stroke (eq. 16 with u_s = S).",
    });
    serde_json::to_string_pretty(&v).map_err(|e| CliError::Failed(e.to_string()))
}

fn plots(well: &Well, c: &PeriodicCycle) -> (String, String, String) {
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

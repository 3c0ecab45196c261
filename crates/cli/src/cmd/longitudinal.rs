//! `rodwear longitudinal WELL --out DIR [--cycles N]`: pumping-unit motion and the damped
//! wave equation run to the periodic state; dynamometer cards, the axial-force envelope and a
//! summary.
//!
//! Writes `cards.csv` (one row per recorded instant of the periodic cycle), `axial.csv`
//! (force envelope by depth: MD of the node at the bottom of the stroke, min/max/mean true
//! axial force, then min/max/mean effective force), `summary.json`, and the plots
//! `surface_card.svg`, `pump_card.svg`, `axial_force.svg`.

use std::path::PathBuf;

use rodwear_longitudinal::{run_to_periodic, CycleOptions, LongitudinalError};
use rodwear_output::table::{AxialTable, CardsTable, LongitudinalSummary, Table};
use rodwear_report::plots::longitudinal as plots;
use rodwear_well::{load_well, Trajectory};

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
    super::check_out_folder("--out", &args.out)?;
    if let Some(c) = args.cycles {
        crate::options::check_cycles(c)?;
    }
    let well = load_well(&args.well)?;
    let trajectory = Trajectory::from_survey(&well.survey)?;
    let mut opts = CycleOptions::from_well(&well);
    opts.fixed_cycles = args.cycles;
    let cycle = run_to_periodic(&well, &trajectory, &opts).map_err(failed)?;
    if !cycle.converged && args.cycles.is_none() {
        errln!(
            "warning: {}: not periodic after {} cycles (last relative change of the polished-rod load {:.2e}, tolerance {:.2e}); the last cycle is written",
            well.name, cycle.cycles_run, cycle.last_change, opts.tolerance
        );
    }

    let mut out = OutputDir::new(&args.out, "longitudinal")?;
    out.write("cards.csv", CardsTable(&cycle).to_csv())?;
    out.write("axial.csv", AxialTable(cycle.envelope()).to_csv())?;
    let summary = LongitudinalSummary::new(&well, &cycle)
        .to_json()
        .map_err(|e| CliError::Failed(e.to_string()))?;
    out.write("summary.json", summary)?;
    let (surface, pump, axial) = plots::cards_and_axial(&well, &cycle);
    out.write("surface_card.svg", surface)?;
    out.write("pump_card.svg", pump)?;
    out.write("axial_force.svg", axial)?;
    for path in out.commit()? {
        outln!("wrote {}", path.display());
    }
    Ok(())
}

//! `rodwear card WELL --card FILE --out DIR`: the diagnostic of a measured surface card.
//!
//! Reads the card CSV (`docs/formats.md`, section 9), checks it against the well, runs the
//! downward diagnostic (`rodwear_card`, `docs/card.md`) and writes `pump_card.csv` (the
//! downhole card on the diagnostic's time grid) and `summary.json` (strokes, fluid load,
//! fillage, intake pressure, the pump condition flag, the load-cell warnings). Warnings are
//! printed on stderr too.

use std::path::PathBuf;

use rodwear_card::{
    diagnose, read_card, CardError, CardWarning, DiagnosticOptions, PumpCardAnalysis,
    StringWeights, TimePlacement,
};
use rodwear_output::table::{PumpCardTable, Table};
use rodwear_well::{load_well, Trajectory};
use serde::Serialize;

use crate::error::CliError;
use crate::output::OutputDir;

#[derive(clap::Args)]
pub struct Args {
    /// Well folder or its well.toml.
    pub well: PathBuf,
    /// The measured surface card CSV.
    #[arg(long)]
    pub card: PathBuf,
    /// Output folder.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

fn failed(e: CardError) -> CliError {
    match e {
        CardError::Input(i) => CliError::Input(i),
        CardError::Longitudinal(rodwear_longitudinal::LongitudinalError::Input(i)) => {
            CliError::Input(i)
        }
        other => CliError::Failed(other.to_string()),
    }
}

#[derive(Serialize)]
struct CardSummary<'a> {
    well: &'a str,
    card: String,
    samples: usize,
    time_placement: TimePlacement,
    period_s: f64,
    surface_stroke_m: f64,
    /// None when the pump card has no stroke.
    pump: Option<PumpCardAnalysis>,
    weights: StringWeights,
    warnings: &'a [CardWarning],
    friction_iterations_max: usize,
    time_points: usize,
    nodes: usize,
}

pub fn run(args: &Args) -> Result<(), CliError> {
    super::check_out_folder("--out", &args.out)?;
    let well = load_well(&args.well)?;
    let trajectory = Trajectory::from_survey(&well.survey)?;
    let card = read_card(&args.card, &well.unit).map_err(failed)?;
    let d = diagnose(&well, &trajectory, &card, DiagnosticOptions::default()).map_err(failed)?;
    for w in &d.warnings {
        errln!("warning: {}", w.message);
    }
    let dh = &d.downhole;
    let summary = CardSummary {
        well: &well.name,
        card: args.card.display().to_string(),
        samples: card.len(),
        time_placement: card.placement,
        period_s: card.period,
        surface_stroke_m: card.stroke(),
        pump: d.analysis,
        weights: d.weights,
        warnings: &d.warnings,
        friction_iterations_max: dh.friction_iterations,
        time_points: dh.n_t(),
        nodes: dh.x.len(),
    };
    let json =
        serde_json::to_string_pretty(&summary).map_err(|e| CliError::Failed(e.to_string()))?;
    let mut out = OutputDir::new(&args.out, "card")?;
    out.write(
        "pump_card.csv",
        PumpCardTable {
            time: &dh.times,
            position: &dh.pump_position,
            load: &dh.pump_load,
        }
        .to_csv(),
    )?;
    out.write("summary.json", json + "\n")?;
    for path in out.commit()? {
        outln!("wrote {}", path.display());
    }
    Ok(())
}

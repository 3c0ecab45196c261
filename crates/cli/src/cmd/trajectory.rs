//! `rodwear trajectory WELL --out DIR [--spacing 1m]`: the borehole trajectory from the survey.
//!
//! Writes into `--out`:
//! - `trajectory.csv`: `md_m, north_m, east_m, tvd_m, inc_deg, azi_deg, dls_deg_per_30m,
//!   curvature_per_m, torsion_per_m` every `--spacing` (default 1 m, any length unit) from the
//!   first to the last station (the last station always included). Positions, inclination,
//!   azimuth, curvature and torsion are those of the smooth trajectory the simulations use
//!   (crates/well/src/trajectory.rs); `dls_deg_per_30m` is the minimum-curvature dogleg
//!   severity of the survey interval containing the MD (of the interval above, at a station).
//! - `stations.csv`: `md_m, inc_deg, azi_deg, north_m, east_m, tvd_m, dls_deg_per_30m` at the
//!   survey stations, positions by minimum curvature (the industry standard), DLS of the
//!   interval ending at the station (0 at the first).
//! - `plan_view.svg` (north against east, equal scales) and `vertical_section.svg` (TVD against
//!   the horizontal displacement along the closure azimuth, the direction from the first to
//!   the last station).

use std::path::PathBuf;

use rodwear_output::table::{StationsTable, Table, TrajectoryTable};
use rodwear_report::plots::trajectory as plots;
use rodwear_well::units::{parse_quantity, Dimension};
use rodwear_well::{load_well, Trajectory};

use crate::error::CliError;
use crate::output::OutputDir;

/// Rows written at most (a guard against `--spacing 1 nm`).
const MAX_ROWS: f64 = 10_000_000.0;

#[derive(clap::Args)]
pub struct Args {
    /// Well folder or its well.toml.
    pub well: PathBuf,
    /// Output folder.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// MD spacing of trajectory.csv, with a unit ("1 m", "0.5m", "10 ft").
    #[arg(long, default_value = "1 m", allow_hyphen_values = true)]
    pub spacing: String,
}

/// The MDs of trajectory.csv: from the first to the last station every `spacing`, the last
/// station included.
pub fn sample_mds(traj: &Trajectory, spacing: f64) -> Vec<f64> {
    let (a, b) = (traj.start_md(), traj.total_md());
    let n = ((b - a) / spacing + 1e-9).floor() as usize;
    let mut v: Vec<f64> = (0..=n).map(|i| a + i as f64 * spacing).collect();
    if b - v[v.len() - 1] > 1e-9 * spacing.max(1.0) {
        v.push(b);
    }
    v
}

pub fn run(args: &Args) -> Result<(), CliError> {
    super::check_out_folder("--out", &args.out)?;
    let spacing = parse_quantity(&args.spacing, Dimension::Length)
        .map_err(|e| CliError::Usage(format!("--spacing: {e}")))?;
    if spacing <= 0.0 {
        return Err(CliError::Usage(format!(
            "--spacing: \"{}\" must be greater than zero",
            args.spacing
        )));
    }
    let well = load_well(&args.well)?;
    let traj = Trajectory::from_survey(&well.survey)?;
    if (traj.total_md() - traj.start_md()) / spacing > MAX_ROWS {
        return Err(CliError::Usage(format!(
            "--spacing: \"{}\" would write more than {MAX_ROWS} rows",
            args.spacing
        )));
    }
    let mds = sample_mds(&traj, spacing);
    let mut out = OutputDir::new(&args.out, "trajectory")?;
    let table = TrajectoryTable {
        trajectory: &traj,
        mds: &mds,
    };
    out.write("trajectory.csv", table.to_csv())?;
    out.write("stations.csv", StationsTable::new(&traj).to_csv())?;
    let (plan, section) = plots::trajectory(&well.name, &traj, &mds);
    out.write("plan_view.svg", plan)?;
    out.write("vertical_section.svg", section)?;
    for path in out.commit()? {
        outln!("wrote {}", path.display());
    }
    Ok(())
}

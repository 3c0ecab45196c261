//! rodwear-report: the annual wear-life report of a well — a self-contained HTML page (inline
//! CSS and SVG plots, no scripts, no external files), `summary.json` and CSV tables.
//!
//! Layers:
//! - [`input`]: the plain data a report is made from ([`ReportInput`]);
//! - [`guides`]: side load per coupling and the guide recommendation;
//! - [`summary`]: every number of the report, rounded once ([`Summary`] = summary.json);
//! - [`html`]: the page, printing the summary's numbers tagged with their JSON path;
//! - [`pipeline`]: from a [`rodwear_well::Well`] to a [`ReportInput`] through rodwear-sim;
//! - [`build`]: all files of one well's report, in memory (the CLI writes them atomically).
//!
//! The same input gives the same bytes (no time stamps, no hash-map order).
//!
//! Every file and column the report writes is listed in `docs/formats.md`.
//!
//! # Example
//!
//! The guide recommendation: two adjacent rod joints of the paper-example well whose side load
//! per coupling exceeds the 200 lbf threshold give one interval to guide, from the coupling
//! above the first to the coupling below the second, with a guide 60 % of the way from the
//! coupling OD (46 mm) to the tubing ID (62 mm):
//!
//! ```
//! use rodwear_report::{recommend, CouplingLoad};
//! let well = rodwear_well::load_well(std::path::Path::new("../../wells/paper-example"))?;
//! let joint = |number: usize, x: f64, side_load: f64| CouplingLoad {
//!     number, x, mean_md: x - 3.0, side_load, max_force_per_length: 0.0,
//!     contact_fraction: 1.0, radial_loss_per_year: 0.0, guided: false,
//!     rod_above_top: x - 9.0, rod_below_bottom: x + 9.0, // 9 m rods
//! };
//! let loads = [joint(40, 360.0, 950.0), joint(41, 369.0, 1200.0), joint(42, 378.0, 300.0)];
//! let rec = recommend(&well, &loads, well.wear.guide_threshold);
//! assert_eq!(rec.intervals.len(), 1);
//! assert_eq!((rec.intervals[0].from_x, rec.intervals[0].to_x), (351.0, 378.0));
//! assert!((rec.guides[0].outer_diameter - 0.0556).abs() < 1e-12);
//! # Ok::<(), rodwear_well::InputError>(())
//! ```

pub mod guides;
pub mod html;
pub mod input;
pub mod pipeline;
pub mod summary;

use std::fmt::Write as _;

pub use guides::{
    recommend, side_load_per_coupling, CouplingLoad, GuideInterval, GuideRecommendation,
};
pub use input::{
    AxialRow, Cards, ContactMap, GuidedRun, ReportInput, ReportOptions, RunView, TrajectoryRow,
};
pub use pipeline::{prepare, trajectory_table, PipelineOptions, ReportError, Stage};
pub use summary::{summarize, Summary};

/// The files of one well's report: `(file name, contents)`, in a fixed order.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportFiles {
    pub summary: Summary,
    pub files: Vec<(String, Vec<u8>)>,
}

/// Build report.html, summary.json and the CSV tables.
pub fn build(input: &ReportInput) -> Result<ReportFiles, serde_json::Error> {
    let summary = summarize(input);
    let html = html::render(input, &summary);
    let mut json = serde_json::to_string_pretty(&summary)?;
    json.push('\n');
    let files = vec![
        ("report.html".to_string(), html.into_bytes()),
        ("summary.json".to_string(), json.into_bytes()),
        (
            "wear_by_depth.csv".to_string(),
            wear_by_depth_csv(input).into_bytes(),
        ),
        (
            "couplings.csv".to_string(),
            couplings_csv(input).into_bytes(),
        ),
        (
            "critical_depths.csv".to_string(),
            critical_csv(&summary).into_bytes(),
        ),
        ("guides.csv".to_string(), guides_csv(&summary).into_bytes()),
    ];
    Ok(ReportFiles { summary, files })
}

fn num(x: f64) -> String {
    if x.is_finite() {
        html::show(summary::sig(x, 8))
    } else {
        String::new()
    }
}

/// Wear per MD bin of tubing (every bin).
fn wear_by_depth_csv(input: &ReportInput) -> String {
    let w = &input.run.wear;
    let year = input.options.year;
    let guided = input.guided.as_ref();
    let mut o = String::from(
        "md_m,energy_j_per_year,groove_area_mm2_per_year,wall_loss_mm_after_year,wall_loss_fraction_after_year,life_years,angle_from_high_side_deg,groove_radius_mm",
    );
    if guided.is_some() {
        o.push_str(",wall_loss_mm_after_year_with_guides,life_years_with_guides");
    }
    o.push('\n');
    for (k, b) in w.bins.iter().enumerate() {
        let d = b.depth_after(year, w.bore_radius);
        let _ = write!(
            o,
            "{},{},{},{},{},{},{},{}",
            num(b.md),
            num(b.energy_per_year),
            num(b.area_per_year * 1e6),
            num(d * 1e3),
            num(d / w.wall_thickness),
            b.life_years.map_or_else(String::new, num),
            num(b.angle_from_high_side.to_degrees()),
            num(b.groove_radius * 1e3)
        );
        if let Some(g) = guided {
            let gb = g.wear.bins.get(k);
            let _ = write!(
                o,
                ",{},{}",
                gb.map_or_else(String::new, |b| num(b
                    .depth_after(year, g.wear.bore_radius)
                    * 1e3)),
                gb.and_then(|b| b.life_years).map_or_else(String::new, num)
            );
        }
        o.push('\n');
    }
    o
}

fn couplings_csv(input: &ReportInput) -> String {
    let mut o = String::from(
        "coupling,x_m,mean_md_m,side_load_n,side_load_lbf,max_force_per_length_n_per_m,contact_fraction,radial_wear_mm_per_year,guided,above_guide_threshold\n",
    );
    for c in side_load_per_coupling(&input.run.wear) {
        let _ = writeln!(
            o,
            "{},{},{},{},{},{},{},{},{},{}",
            c.number,
            num(c.x),
            num(c.mean_md),
            num(c.side_load),
            num(c.side_load / 4.448_221_615_260_5),
            num(c.max_force_per_length),
            num(c.contact_fraction),
            num(c.radial_loss_per_year * 1e3),
            c.guided,
            c.side_load > input.options.guide_threshold
        );
    }
    o
}

fn critical_csv(s: &Summary) -> String {
    let mut o = String::from(
        "rank,md_m,life_years,wall_loss_mm,angle_from_high_side_deg,deviation_section\n",
    );
    for e in &s.critical_depths {
        let _ = writeln!(
            o,
            "{},{},{},{},{},{}",
            e.rank,
            html::show(e.md_m),
            html::show(e.life_years),
            html::show(e.wall_loss_mm),
            html::show(e.angle_from_high_side_deg),
            e.in_deviation_section
                .map_or_else(String::new, |n| n.to_string())
        );
    }
    o
}

fn guides_csv(s: &Summary) -> String {
    let mut o = String::from(
        "from_md_m,to_md_m,couplings_above_threshold,max_side_load_n,per_rod,guide_od_mm,guide_length_m,guide_wear_factor_per_psi\n",
    );
    for g in &s.recommended_guides {
        let _ = writeln!(
            o,
            "{},{},{},{},{},{},{},{}",
            html::show(g.from_md_m),
            html::show(g.to_md_m),
            g.couplings_above_threshold,
            html::show(g.max_side_load_n),
            g.per_rod,
            html::show(g.guide_od_mm),
            html::show(g.guide_length_m),
            html::show(g.guide_wear_factor_per_psi)
        );
    }
    o
}

//! `rodwear simulate WELL [--model 1|2|3|all] [--cycles N] [--snapshot T]... [--monitor MD]...
//! --out DIR`: the seed's transverse models with rod-tubing contact.
//!
//! Writes (with `--model all`, every per-model file gets a `_model1`/`_model2`/`_model3`
//! suffix and summary.json holds all models plus their comparison):
//! - `nodes.csv`: one row per transverse node: node, md_m (rod coordinate = MD at the bottom
//!   of the stroke), kind (rod | coupling | guide), mean / max contact force (N/m, per node
//!   tributary length as the seed's tables), time of max (s from the top of the stroke of the
//!   recorded cycle), contact fraction, contact work per cycle (J), mean / max side load (N),
//!   mean / max distance from the borehole axis (m);
//! - `couplings.csv`, `rods.csv`: side load per coupling and per rod body (N, as industry
//!   reports it);
//! - `summary.json`: the seed's Table 1 (mean, max, where, when), Tables 2 and 3 at each
//!   `--snapshot`, Table 4 at each `--monitor`, model comparison statistics, wear summary;
//! - `snapshot_<T>s.csv` per snapshot, `monitor_<MD>m.csv` per monitor;
//! - SVG plots in the manner of the seed's Figs. 5-13: contact force and distance from the
//!   axis vs depth (cycle statistics and at each snapshot), vs time at each monitored depth,
//!   and the depth-time map of the contact force.
//!
//! `--paper-comparison FILE` (with `--model all` on the paper-example well) also writes the
//! Markdown comparison with the seed's Tables 1 and 3 (reports/paper-comparison.md).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use rodwear_plot::{Heatmap, LinePlot};
use rodwear_sim::{
    compare, ContactBody, ContactForceRule, ModelComparison, PeriodicCriterion, RunResult,
    SimError, SimOptions, Stroke, TransverseModel,
};
use rodwear_well::load_well;

use crate::error::CliError;
use crate::output::OutputDir;

#[derive(clap::Args)]
pub struct Args {
    /// Well folder or its well.toml.
    pub well: PathBuf,
    /// Transverse model of the seed paper: 1, 2, 3 or all (default: well.toml transverse.model).
    #[arg(long)]
    pub model: Option<String>,
    /// Transverse cycles simulated from rest; statistics come from the last.
    #[arg(long, default_value_t = 2, allow_negative_numbers = true)]
    pub cycles: u32,
    /// Instead of a fixed --cycles, run until the cycle repeats: per-node mean contact force
    /// within this relative change between consecutive cycles (e.g. 0.01), at most 10 cycles.
    #[arg(long, value_name = "TOLERANCE", allow_negative_numbers = true)]
    pub until_periodic: Option<f64>,
    /// Snapshot time within the recorded cycle, s from the top of the stroke (repeatable).
    #[arg(long = "snapshot", allow_negative_numbers = true)]
    pub snapshots: Vec<f64>,
    /// Monitored depth, m (rod coordinate = MD at the bottom of the stroke; repeatable).
    #[arg(long = "monitor", allow_negative_numbers = true)]
    pub monitors: Vec<f64>,
    /// Contact force rule: physical (default, erratum 7) or paper (eq. 30 as printed).
    #[arg(long)]
    pub contact_rule: Option<String>,
    /// Transverse time step, s (default: from the RK4 stability limit).
    #[arg(long, allow_negative_numbers = true)]
    pub time_step: Option<f64>,
    /// Also write the Markdown comparison with the seed's tables to this file (--model all).
    #[arg(long)]
    pub paper_comparison: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

/// The CLI error of a failed simulation: bad input (exit 2) where the cause is something the
/// user set (the well's files, an option, a time step or node spacing RK4 cannot work with),
/// else a failed run (exit 1).
pub(crate) fn failed(e: SimError) -> CliError {
    match e {
        SimError::Input(i) => CliError::Input(i),
        SimError::Longitudinal(rodwear_longitudinal::LongitudinalError::Input(i)) => {
            CliError::Input(i)
        }
        SimError::BadOption { .. } => CliError::Usage(e.to_string()),
        // A step the user asked for (--time-step or transverse.time_step) that RK4 cannot
        // take is bad input, not a failed run.
        SimError::Transverse(rodwear_transverse::TransverseError::UnstableStep {
            dt_s,
            limit_s,
        }) => CliError::Usage(format!(
            "--time-step / transverse.time_step: {dt_s} s exceeds the RK4 stability limit \
             {limit_s:.6} s of this well's mesh; use a smaller step or leave it out"
        )),
        // A node spacing so fine that the explicit step falls below the accepted minimum.
        SimError::Transverse(
            ref t @ rodwear_transverse::TransverseError::TimeStepTooSmall { .. },
        ) => CliError::Usage(format!(
            "transverse.node_spacing (or a short taper): {t}; use a coarser node_spacing"
        )),
        other => CliError::Failed(other.to_string()),
    }
}

pub fn run(args: &Args) -> Result<(), CliError> {
    if let Some(tol) = args.until_periodic {
        if !(tol > 0.0 && tol.is_finite()) {
            return Err(CliError::Usage(format!(
                "--until-periodic {tol}: the tolerance must be a positive relative change, e.g. 0.01"
            )));
        }
    }
    if args.cycles == 0 {
        return Err(CliError::Usage("--cycles must be at least 1".into()));
    }
    for &t in &args.snapshots {
        if !(t.is_finite() && t >= 0.0) {
            return Err(CliError::Usage(format!(
                "--snapshot {t}: must be a time >= 0 s from the top of the stroke"
            )));
        }
    }
    for &m in &args.monitors {
        if !(m.is_finite() && m >= 0.0) {
            return Err(CliError::Usage(format!(
                "--monitor {m}: must be a rod coordinate >= 0 m"
            )));
        }
    }
    if let Some(dt) = args.time_step {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(CliError::Usage(format!(
                "--time-step {dt}: must be a step > 0 s"
            )));
        }
    }
    let well = load_well(&args.well)?;
    let models: Vec<TransverseModel> = match args.model.as_deref() {
        None => vec![well.transverse.model],
        Some("all") => vec![
            TransverseModel::One,
            TransverseModel::Two,
            TransverseModel::Three,
        ],
        Some(m) => match m.parse::<i64>().ok().and_then(TransverseModel::from_number) {
            Some(model) => vec![model],
            None => {
                return Err(CliError::Usage(format!(
                    "--model {m}: expected 1, 2, 3 or all"
                )))
            }
        },
    };
    let contact_rule = match args.contact_rule.as_deref() {
        None => None,
        Some("physical") => Some(ContactForceRule::Physical),
        Some("paper") => Some(ContactForceRule::Paper),
        Some(r) => {
            return Err(CliError::Usage(format!(
                "--contact-rule {r}: expected physical or paper"
            )))
        }
    };
    if args.paper_comparison.is_some() && models.len() != 3 {
        return Err(CliError::Usage(
            "--paper-comparison needs --model all".into(),
        ));
    }
    // The comparison sets our numbers beside the seed's Tables 1 and 3, which belong to the
    // seed's example well only: on any other well the document would mislead.
    if args.paper_comparison.is_some() && well.name != "paper-example" {
        return Err(CliError::Usage(format!(
            "--paper-comparison: compares with the seed's tables of its example well; {} is the well \"{}\", not paper-example",
            args.well.display(),
            well.name
        )));
    }
    let string_length = well.rod_string_length();
    for &m in &args.monitors {
        if m > string_length {
            return Err(CliError::Usage(format!(
                "--monitor {m}: below the pump (the rod string ends at {string_length:.2} m)"
            )));
        }
    }
    let period = well.unit.period();
    for &t in &args.snapshots {
        if t > period {
            return Err(CliError::Usage(format!(
                "--snapshot {t}: beyond the pumping period ({period:.3} s)"
            )));
        }
    }
    let opts = SimOptions {
        model: None,
        contact_rule,
        time_step: args.time_step,
        cycles: args.cycles,
        until_periodic: args.until_periodic.map(|tolerance| PeriodicCriterion {
            tolerance,
            ..PeriodicCriterion::default()
        }),
        snapshot_times: args.snapshots.clone(),
        monitor_depths: args.monitors.clone(),
        ..SimOptions::default()
    };
    let mut results = Vec::new();
    for &model in &models {
        let o = SimOptions {
            model: Some(model),
            ..opts.clone()
        };
        let r = rodwear_sim::run(&well, &o, &mut |_| {}).map_err(failed)?;
        results.push(r);
    }
    let comparison = if results.len() > 1 {
        Some(compare(&results))
    } else {
        None
    };

    let mut out = OutputDir::new(&args.out)?;
    for r in &results {
        let sfx = if results.len() > 1 {
            format!("_model{}", r.model.number())
        } else {
            String::new()
        };
        write_model(&mut out, r, &sfx)?;
    }
    out.write(
        "summary.json",
        summary_json(&well.name, &results, comparison.as_ref())?,
    )?;
    if results.len() > 1 {
        out.write("contact_force_models.svg", models_plot(&results))?;
    }
    // The comparison also shows the literal eq. (30) (contact rule "paper"), the rule the
    // seed's tables were made with.
    let literal =
        if args.paper_comparison.is_some() && contact_rule != Some(ContactForceRule::Paper) {
            let mut v = Vec::new();
            for &model in &models {
                let o = SimOptions {
                    model: Some(model),
                    contact_rule: Some(ContactForceRule::Paper),
                    wear: false,
                    ..opts.clone()
                };
                v.push(rodwear_sim::run(&well, &o, &mut |_| {}).map_err(failed)?);
            }
            Some(v)
        } else {
            None
        };
    let comparison_text = match (&args.paper_comparison, &comparison) {
        (Some(_), Some(c)) => Some(paper_comparison(args, &results, c, literal.as_deref())),
        _ => None,
    };
    let written = out.commit()?;
    remove_stale(&args.out, &written)?;
    for path in written {
        println!("wrote {}", path.display());
    }
    if let (Some(path), Some(text)) = (&args.paper_comparison, comparison_text) {
        write_whole(path, &text)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Whether `name` is a file `rodwear simulate` writes (with any model suffix, snapshot time
/// or monitored depth).
fn is_simulate_output(name: &str) -> bool {
    let Some((stem, ext)) = name.rsplit_once('.') else {
        return false;
    };
    let stem = match stem.rsplit_once("_model") {
        Some((s, "1" | "2" | "3")) => s,
        _ => stem,
    };
    match ext {
        "csv" => {
            matches!(stem, "nodes" | "couplings" | "rods")
                || (stem.starts_with("snapshot_") && stem.ends_with('s'))
                || (stem.starts_with("monitor_") && stem.ends_with('m'))
        }
        "svg" => {
            matches!(
                stem,
                "contact_force" | "distance" | "contact_map" | "contact_force_models"
            ) || (stem.starts_with("snapshot_") && stem.ends_with('s'))
                || (stem.starts_with("monitor_") && stem.ends_with('m'))
        }
        _ => false,
    }
}

/// Remove the files an earlier `rodwear simulate` left in `out` that this run did not write
/// (other models, snapshots or monitors), so that the folder holds one run's outputs and
/// matches its summary.json. Other files in the folder are left alone.
fn remove_stale(out: &Path, written: &[PathBuf]) -> Result<(), CliError> {
    let keep: Vec<&std::ffi::OsStr> = written.iter().filter_map(|p| p.file_name()).collect();
    for entry in std::fs::read_dir(out)? {
        let entry = entry?;
        let name = entry.file_name();
        let stale = name.to_str().is_some_and(is_simulate_output)
            && !keep.contains(&name.as_os_str())
            && entry.file_type()?.is_file();
        if stale {
            std::fs::remove_file(entry.path())?;
        }
    }
    Ok(())
}

fn write_whole(path: &Path, text: &str) -> Result<(), CliError> {
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)?;
        }
    }
    let tmp = path.with_extension("md.tmp");
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, path)?;
    Ok(())
}

fn write_model(out: &mut OutputDir, r: &RunResult, sfx: &str) -> Result<(), CliError> {
    out.write(&format!("nodes{sfx}.csv"), nodes_csv(r))?;
    out.write(
        &format!("couplings{sfx}.csv"),
        side_load_csv("coupling", &r.coupling_side_loads),
    )?;
    out.write(
        &format!("rods{sfx}.csv"),
        side_load_csv("rod", &r.rod_side_loads),
    )?;
    for s in &r.snapshots {
        out.write(
            &format!("snapshot_{}s{sfx}.csv", label(s.requested_time_s)),
            snapshot_csv(r, s),
        )?;
        out.write(
            &format!("snapshot_{}s{sfx}.svg", label(s.requested_time_s)),
            snapshot_plot(r, s),
        )?;
    }
    for m in &r.monitors {
        out.write(
            &format!("monitor_{}m{sfx}.csv", label(m.requested_x_m)),
            monitor_csv(m),
        )?;
        out.write(
            &format!("monitor_{}m{sfx}.svg", label(m.requested_x_m)),
            monitor_plot(r, m),
        )?;
    }
    out.write(&format!("contact_force{sfx}.svg"), depth_plot(r))?;
    out.write(&format!("distance{sfx}.svg"), distance_plot(r))?;
    out.write(&format!("contact_map{sfx}.svg"), map_plot(r))?;
    Ok(())
}

/// `3` -> "3", `2.5` -> "2.5", `531` -> "531" (file-name friendly).
fn label(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    s.replace('.', "p")
}

fn nodes_csv(r: &RunResult) -> String {
    let mut s = String::from("node,md_m,kind,mean_contact_force_n_per_m,max_contact_force_n_per_m,time_of_max_s,contact_fraction,contact_work_j_per_cycle,mean_side_load_n,max_side_load_n,mean_distance_from_axis_m,max_distance_from_axis_m,contact_angle_from_high_side_deg\n");
    for n in &r.node_stats {
        // Force-weighted mean bearing side (0 = high side, 180 = low side); empty: no contact.
        let angle = n
            .mean_contact_angle_rad
            .map(|a| format!("{:.1}", a.to_degrees()))
            .unwrap_or_default();
        let _ = writeln!(
            s,
            "{},{:.3},{},{:.6},{:.6},{:.4},{:.6},{:.6},{:.6},{:.6},{:.6e},{:.6e},{angle}",
            n.node,
            n.x_m,
            n.body.as_str(),
            n.mean_force_n_per_m,
            n.max_force_n_per_m,
            n.time_of_max_s,
            n.contact_fraction,
            n.contact_work_j,
            n.mean_side_load_n,
            n.max_side_load_n,
            n.mean_distance_m,
            n.max_distance_m
        );
    }
    s
}

fn side_load_csv(kind: &str, loads: &[rodwear_sim::SideLoad]) -> String {
    let mut s = format!("{kind},md_m,mean_side_load_n,max_side_load_n,contact_fraction\n");
    for l in loads {
        let _ = writeln!(
            s,
            "{},{:.3},{:.6},{:.6},{:.6}",
            l.number, l.x_m, l.mean_n, l.max_n, l.contact_fraction
        );
    }
    s
}

fn snapshot_csv(r: &RunResult, snap: &rodwear_sim::Snapshot) -> String {
    let mut s = String::from("node,md_m,kind,contact_force_n_per_m,distance_from_axis_m,in_contact,angle_from_high_side_deg,md_now_m\n");
    for (i, n) in r.nodes.iter().enumerate() {
        let _ = writeln!(
            s,
            "{},{:.3},{},{:.6},{:.6e},{},{:.3},{:.3}",
            i,
            n.x,
            n.body.as_str(),
            snap.force_n_per_m[i],
            snap.distance_m[i],
            u8::from(snap.in_contact[i]),
            if snap.in_contact[i] {
                snap.angle_from_high_side_rad[i].to_degrees()
            } else {
                0.0
            },
            snap.md_m[i]
        );
    }
    s
}

fn monitor_csv(m: &rodwear_sim::MonitorSeries) -> String {
    let mut s =
        String::from("time_s,contact_force_n_per_m,distance_from_axis_m,u_m,w_m,in_contact\n");
    for k in 0..m.time_s.len() {
        let _ = writeln!(
            s,
            "{:.6},{:.6},{:.6e},{:.6e},{:.6e},{}",
            m.time_s[k],
            m.force_n_per_m[k],
            m.distance_m[k],
            m.u_m[k],
            m.w_m[k],
            u8::from(m.in_contact[k])
        );
    }
    s
}

fn model_json(r: &RunResult) -> serde_json::Value {
    let couplings_touching = r
        .coupling_side_loads
        .iter()
        .filter(|c| c.contact_fraction > 0.0)
        .count();
    let wear = r.wear.as_ref().map(|w| {
        serde_json::json!({
            "tubing_life_years": w.tubing_life_years,
            "critical_md_m": w.critical.as_ref().map(|c| c.md),
            "critical_depth_after_one_year_m": w.critical.as_ref().map(|c| c.depth_after_one_year),
        })
    });
    serde_json::json!({
        "model": r.model.number(),
        "contact_rule": match r.contact_rule { ContactForceRule::Physical => "physical", ContactForceRule::Paper => "paper" },
        "time_step_s": r.time_step_s,
        "period_s": r.period_s,
        "cycles": r.cycles,
        "until_periodic": r.periodic.required,
        "periodic_reached": r.periodic.reached,
        "periodic_last_change": r.periodic.last_change,
        "nodes": r.nodes.len(),
        "couplings": r.coupling_side_loads.len(),
        "rods": r.rod_side_loads.len(),
        "impacts_in_cycle": r.impacts,
        "table1": r.cycle_table,
        "couplings_touching_in_cycle": couplings_touching,
        "largest_coupling_side_load_n": r.coupling_side_loads.iter().map(|c| c.max_n).fold(0.0, f64::max),
        "largest_mean_coupling_side_load_n": r.coupling_side_loads.iter().map(|c| c.mean_n).fold(0.0, f64::max),
        "snapshots": r.snapshot_tables,
        "monitors": r.monitor_tables,
        "wear": wear,
    })
}

fn summary_json(
    name: &str,
    results: &[RunResult],
    comparison: Option<&ModelComparison>,
) -> Result<String, CliError> {
    let v = serde_json::json!({
        "well": name,
        "models": results.iter().map(model_json).collect::<Vec<_>>(),
        "comparison": comparison,
    });
    serde_json::to_string_pretty(&v).map_err(|e| CliError::Failed(e.to_string()))
}

fn series(r: &RunResult, body: ContactBody, f: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
    r.nodes
        .iter()
        .enumerate()
        .filter(|(_, n)| n.body == body)
        .map(|(i, n)| (n.x, f(i)))
        .collect()
}

fn depth_plot(r: &RunResult) -> String {
    let mut p = LinePlot::new(
        &format!("Contact force over one cycle, model {}", r.model.number()),
        "Contact force (N/m)",
        "Measured depth at bottom of stroke (m)",
    )
    .invert_y();
    for body in [ContactBody::Coupling, ContactBody::Rod, ContactBody::Guide] {
        let max = series(r, body, |i| r.node_stats[i].max_force_n_per_m);
        if max.is_empty() {
            continue;
        }
        let mean = series(r, body, |i| r.node_stats[i].mean_force_n_per_m);
        p = p
            .markers(&format!("{} max", body.as_str()), swap(max))
            .line(&format!("{} mean", body.as_str()), swap(mean));
    }
    p.to_svg()
}

fn swap(v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    v.into_iter().map(|(a, b)| (b, a)).collect()
}

fn distance_plot(r: &RunResult) -> String {
    let mut p = LinePlot::new(
        &format!(
            "Distance from the borehole axis over one cycle, model {}",
            r.model.number()
        ),
        "Distance from borehole axis (mm)",
        "Measured depth at bottom of stroke (m)",
    )
    .invert_y();
    for body in [ContactBody::Coupling, ContactBody::Rod] {
        let max = series(r, body, |i| 1e3 * r.node_stats[i].max_distance_m);
        let mean = series(r, body, |i| 1e3 * r.node_stats[i].mean_distance_m);
        if max.is_empty() {
            continue;
        }
        p = p
            .line(&format!("{} max", body.as_str()), swap(max))
            .line(&format!("{} mean", body.as_str()), swap(mean));
    }
    p.to_svg()
}

fn snapshot_plot(r: &RunResult, s: &rodwear_sim::Snapshot) -> String {
    let mut p = LinePlot::new(
        &format!(
            "Contact force at t = {:.2} s, model {}",
            s.requested_time_s,
            r.model.number()
        ),
        "Contact force (N/m)",
        "Measured depth at bottom of stroke (m)",
    )
    .invert_y();
    let mut d = LinePlot::new(
        &format!(
            "Distance from the borehole axis at t = {:.2} s, model {}",
            s.requested_time_s,
            r.model.number()
        ),
        "Distance from borehole axis (mm)",
        "Measured depth at bottom of stroke (m)",
    )
    .invert_y();
    for body in [ContactBody::Coupling, ContactBody::Rod, ContactBody::Guide] {
        let v = series(r, body, |i| s.force_n_per_m[i]);
        if !v.is_empty() {
            p = p.markers(body.as_str(), swap(v));
            let dist = series(r, body, |i| 1e3 * s.distance_m[i]);
            d = d.markers(body.as_str(), swap(dist));
        }
    }
    stack(&[p.to_svg(), d.to_svg()])
}

fn monitor_plot(r: &RunResult, m: &rodwear_sim::MonitorSeries) -> String {
    let pts: Vec<(f64, f64)> = m
        .time_s
        .iter()
        .zip(&m.force_n_per_m)
        .map(|(&t, &f)| (t, f))
        .collect();
    let dist: Vec<(f64, f64)> = m
        .time_s
        .iter()
        .zip(&m.distance_m)
        .map(|(&t, &d)| (t, 1e3 * d))
        .collect();
    let clearance = r.nodes[m.node].clearance * 1e3;
    let a = LinePlot::new(
        &format!(
            "{} node at {:.1} m, model {}: contact force",
            m.body.as_str(),
            m.x_m,
            r.model.number()
        ),
        "Time in cycle (s)",
        "Contact force (N/m)",
    )
    .line("contact force", pts)
    .to_svg();
    let b = LinePlot::new(
        &format!(
            "{} node at {:.1} m, model {}: distance from axis",
            m.body.as_str(),
            m.x_m,
            r.model.number()
        ),
        "Time in cycle (s)",
        "Distance from borehole axis (mm)",
    )
    .line("distance", dist)
    .hline(clearance, "clearance")
    .to_svg();
    stack(&[a, b])
}

/// Two SVGs one above the other in one document.
fn stack(parts: &[String]) -> String {
    let mut body = String::new();
    let mut y = 0.0;
    let mut width: f64 = 0.0;
    for p in parts {
        let (w, h) = svg_size(p);
        let _ = write!(body, "<g transform=\"translate(0,{y})\">{p}</g>");
        y += h;
        width = width.max(w);
    }
    format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{y}\" viewBox=\"0 0 {width} {y}\">{body}</svg>")
}

fn svg_size(svg: &str) -> (f64, f64) {
    let attr = |name: &str| -> f64 {
        svg.find(&format!("{name}=\""))
            .and_then(|i| {
                let rest = &svg[i + name.len() + 2..];
                rest.find('"').and_then(|j| rest[..j].parse::<f64>().ok())
            })
            .unwrap_or(420.0)
    };
    (attr("width"), attr("height"))
}

fn map_plot(r: &RunResult) -> String {
    let (times, xs, values) = r.contact_map.downsample(250, 300);
    Heatmap::new(
        &format!(
            "Contact force (largest in each cell), model {}",
            r.model.number()
        ),
        "Time in cycle (s)",
        "Measured depth at bottom of stroke (m)",
        "Contact force (N/m)",
        times,
        xs,
        values,
    )
    .invert_y()
    .to_svg()
}

fn models_plot(results: &[RunResult]) -> String {
    let mut p = LinePlot::new(
        "Mean coupling contact force over one cycle, models 1-3",
        "Contact force (N/m)",
        "Measured depth at bottom of stroke (m)",
    )
    .invert_y();
    for r in results {
        let v = series(r, ContactBody::Coupling, |i| {
            r.node_stats[i].mean_force_n_per_m
        });
        p = p.line(&format!("model {}", r.model.number()), swap(v));
    }
    p.to_svg()
}

/// The seed's published numbers (physics.md section 4, seed Tables 1 and 3).
const SEED_TABLE1: [(f64, f64, f64, f64); 3] = [
    (14.91, 405.0, 0.807, 1361.1),
    (14.99, 396.0, 0.798, 1370.2),
    (14.76, 386.0, 0.762, 536.1),
];
const SEED_TABLE1_STD: [f64; 2] = [17.72, 56.10];
/// (time, type, model, mean, x of max, max, std vs model 1).
const SEED_TABLE3: [(f64, &str, u8, f64, f64, f64, f64); 12] = [
    (3.0, "coupling", 1, 319.13, 378.0, 1126.0, f64::NAN),
    (3.0, "coupling", 2, 321.10, 405.0, 1129.4, 74.31),
    (3.0, "coupling", 3, 141.61, 387.0, 472.6, 223.83),
    (3.0, "rod", 1, 1.17, 500.5, 92.79, f64::NAN),
    (3.0, "rod", 2, 1.16, 391.5, 94.25, 2.25),
    (3.0, "rod", 3, 11.77, 411.5, 122.73, 23.20),
    (9.0, "coupling", 1, 152.70, 396.0, 560.80, f64::NAN),
    (9.0, "coupling", 2, 158.06, 396.0, 573.03, 48.22),
    (9.0, "coupling", 3, 95.80, 414.0, 293.04, 98.83),
    (9.0, "rod", 1, 3.02, 1294.5, 196.75, f64::NAN),
    (9.0, "rod", 2, 3.06, 1297.5, 217.97, 12.86),
    (9.0, "rod", 3, 5.49, 375.0, 69.61, 16.67),
];

/// The seed's time axis starts at the bottom of the stroke: its 9 s snapshot is in the
/// downstroke with the bottom of the string in compression, its largest contact force at
/// 0.8 s comes as the load is picked up at the start of the upstroke. Ours starts at the top
/// of the stroke (eq. 22), so seed time = our time - period / 2 (mod period).
fn seed_time(ours: f64, period: f64) -> f64 {
    (ours - 0.5 * period).rem_euclid(period)
}

fn our_time(seed: f64, period: f64) -> f64 {
    (seed + 0.5 * period).rem_euclid(period)
}

fn opt(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "—".to_string()
    }
}

fn paper_comparison(
    args: &Args,
    results: &[RunResult],
    c: &ModelComparison,
    literal: Option<&[RunResult]>,
) -> String {
    let mut s = String::new();
    let cmd = format!(
        "rodwear simulate {} --model all --cycles {}{}{}{} --paper-comparison {} --out {}",
        args.well.display(),
        args.cycles,
        args.snapshots
            .iter()
            .map(|t| format!(" --snapshot {t}"))
            .collect::<String>(),
        args.monitors
            .iter()
            .map(|m| format!(" --monitor {m}"))
            .collect::<String>(),
        args.contact_rule
            .as_ref()
            .map(|r| format!(" --contact-rule {r}"))
            .unwrap_or_default(),
        args.paper_comparison
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_default(),
        args.out.display()
    );
    let _ = writeln!(
        s,
        "# Paper comparison: models 1-3 on the paper-example well\n"
    );
    let _ = writeln!(s, "Generated by `{cmd}` (see `scripts/paper-comparison`). Every number below from \"ours\" is computed by that command; the seed's numbers are those printed in its Tables 1 and 3 (physics.md section 4).\n");
    let _ = writeln!(s, "The example well is a reconstruction (the seed gives its trajectory, suspension motion and axial force only as figures), so compare findings, not digits.\n");
    let r0 = &results[0];
    let _ = writeln!(s, "Run: {} transverse nodes ({} couplings, {} rods), time step {:.3e} s (RK4 stability limit), period {:.2} s, {} cycles from rest on the axis, statistics from the last cycle; contact rule `{}`.\n",
        r0.nodes.len(), r0.coupling_side_loads.len(), r0.rod_side_loads.len(), r0.time_step_s, r0.period_s, r0.cycles,
        match r0.contact_rule { ContactForceRule::Physical => "physical", ContactForceRule::Paper => "paper" });
    let _ = writeln!(s, "Time axes: ours starts at the top of the stroke (eq. 22: downstroke first). The seed's starts at the bottom: its 9 s snapshot has the bottom of the string in compression, which happens on the downstroke, and its largest force at 0.8 s comes as the fluid load is picked up at the start of the upstroke. So seed time = our time - {:.1} s (mod the period); our snapshots at {:.1} s and {:.1} s stand for the seed's 3 s and 9 s, and times below are given in the seed's convention.\n", 0.5 * r0.period_s, our_time(3.0, r0.period_s), our_time(9.0, r0.period_s));
    let _ = writeln!(s, "## Table 1: contact force over one cycle, all nodes\n");
    let _ = writeln!(s, "| model | mean N/m (seed) | mean N/m (ours) | max N/m (seed) | max N/m (ours) | at m (seed) | at m (ours) | node | time s (seed) | time s (ours, seed axis) | std of diff. vs model 1 N/m (seed) | (ours) |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in results {
        let m = r.model.number() as usize;
        let seed = SEED_TABLE1[m - 1];
        let (seed_std, our_std) = if m == 1 {
            ("—".to_string(), "—".to_string())
        } else {
            let d = c.differences.iter().find(|d| d.model as usize == m);
            (
                opt(SEED_TABLE1_STD[m - 2], 2),
                d.map(|d| opt(d.cycle_std_n_per_m, 2)).unwrap_or_default(),
            )
        };
        let t = &r.cycle_table;
        let _ = writeln!(
            s,
            "| {m} | {:.2} | {:.2} | {:.1} | {:.1} | {:.0} | {:.1} | {} | {:.3} | {:.3} | {seed_std} | {our_std} |",
            seed.0, t.mean_force_n_per_m, seed.3, t.max_force_n_per_m, seed.1, t.max_x_m, t.max_body.as_str(), seed.2, seed_time(t.max_time_s, r.period_s)
        );
    }
    if let Some(lit) = literal {
        literal_table(&mut s, lit);
    }
    let _ = writeln!(
        s,
        "\n## Table 3: contact force at 3 s and 9 s by node type\n"
    );
    let _ = writeln!(s, "| t s | nodes | model | mean N/m (seed) | mean (ours) | max N/m (seed) | max (ours) | at m (seed) | at m (ours) | in contact (ours) | std vs model 1 (seed) | (ours) |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for row in SEED_TABLE3 {
        let (t, ty, m, mean, x, max, sd) = row;
        let Some(r) = results.iter().find(|r| r.model.number() == m) else {
            continue;
        };
        let t_ours = our_time(t, r.period_s);
        let ours = r
            .snapshot_tables
            .iter()
            .find(|st| (st.time_s - t_ours).abs() < 1e-6 && st.node_type == ty);
        let our_sd = c
            .differences
            .iter()
            .find(|d| d.model == m)
            .and_then(|d| {
                d.snapshot_std
                    .iter()
                    .find(|(tt, tyy, _)| (tt - t_ours).abs() < 1e-6 && tyy == ty)
                    .map(|x| x.2)
            })
            .unwrap_or(f64::NAN);
        match ours {
            Some(o) => {
                let _ = writeln!(
                    s,
                    "| {t:.0} | {ty} | {m} | {mean:.2} | {:.2} | {max:.1} | {:.1} | {x:.1} | {:.1} | {}/{} | {} | {} |",
                    o.mean_force_n_per_m,
                    o.max_force_n_per_m,
                    o.max_x_m,
                    o.nodes_in_contact,
                    o.nodes,
                    opt(sd, 2),
                    opt(our_sd, 2)
                );
            }
            None => {
                let _ = writeln!(s, "| {t:.0} | {ty} | {m} | {mean:.2} | (no snapshot) | {max:.1} | | {x:.1} | | | {} | |", opt(sd, 2));
            }
        }
    }
    let _ = writeln!(s, "\n## Findings\n");
    s.push_str(&findings(results));
    s
}

/// Table 1 with the literal eq. (30).
fn literal_table(s: &mut String, lit: &[RunResult]) {
    let lc = compare(lit);
    let _ = writeln!(s, "\nThe same with the seed's literal eq. (30), F_t = F_s + F_n (`--contact-rule paper`: every step that ends on the wall is a collision and F_n is added; physics.md erratum 7 — it double counts the carried load, 2.00x on the inclined-section test):\n");
    let _ = writeln!(s, "| model | mean N/m (seed) | mean N/m (ours, eq. 30) | max N/m (seed) | max N/m (ours, eq. 30) | at m (ours) | time s (ours, seed axis) | std vs model 1 (seed) | (ours) |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    for r in lit {
        let m = r.model.number() as usize;
        let seed = SEED_TABLE1[m - 1];
        let (seed_std, our_std) = if m == 1 {
            ("—".to_string(), "—".to_string())
        } else {
            let d = lc.differences.iter().find(|d| d.model as usize == m);
            (
                opt(SEED_TABLE1_STD[m - 2], 2),
                d.map(|d| opt(d.cycle_std_n_per_m, 2)).unwrap_or_default(),
            )
        };
        let t = &r.cycle_table;
        let _ = writeln!(
            s,
            "| {m} | {:.2} | {:.2} | {:.1} | {:.1} | {:.1} | {:.3} | {seed_std} | {our_std} |",
            seed.0,
            t.mean_force_n_per_m,
            seed.3,
            t.max_force_n_per_m,
            t.max_x_m,
            seed_time(t.max_time_s, r.period_s)
        );
    }
}

/// The seed's qualitative findings, each checked on our results.
fn findings(results: &[RunResult]) -> String {
    let mut s = String::new();
    let get = |m: u8| results.iter().find(|r| r.model.number() == m);
    if let Some(r1) = get(1) {
        let t = &r1.cycle_table;
        let _ = writeln!(s, "- Largest contact force (model 1): {:.1} N/m at {:.1} m ({}) at {:.3} s on the seed's time axis ({:.3} s on ours). The seed: in the first deviation section (near 400 m), around 0.8 s.", t.max_force_n_per_m, t.max_x_m, t.max_body.as_str(), seed_time(t.max_time_s, r1.period_s), t.max_time_s);
        let (mut cm, mut cn, mut rm, mut rn) = (0.0, 0, 0.0, 0);
        for n in &r1.node_stats {
            match n.body {
                ContactBody::Coupling => {
                    cm += n.mean_force_n_per_m;
                    cn += 1;
                }
                ContactBody::Rod => {
                    rm += n.mean_force_n_per_m;
                    rn += 1;
                }
                ContactBody::Guide => {}
            }
        }
        let cm = cm / cn.max(1) as f64;
        let rm = rm / rn.max(1) as f64;
        let _ = writeln!(s, "- Couplings against rod bodies (model 1, cycle mean per node): couplings {cm:.2} N/m, rod-body nodes {rm:.3} N/m, ratio {:.0}. The seed: couplings carry far more (Table 3).", cm / rm.max(1e-12));
        // Vibration: the time standard deviation of each node's distance from the axis over
        // each half of the cycle, averaged over the compressed bottom section and the rest.
        match r1.compressed_bottom_section() {
            Some((top, bottom)) => {
                let v = |a: f64, b: f64, st: Stroke| 1e3 * r1.vibration(a, b, st).unwrap_or(0.0);
                let (bd, bu) = (v(top, bottom, Stroke::Down), v(top, bottom, Stroke::Up));
                let (rd, ru) = (v(0.0, top, Stroke::Down), v(0.0, top, Stroke::Up));
                let _ = writeln!(s, "- Vibration (model 1; time standard deviation of each node's distance from the axis, averaged over nodes): compressed bottom section ({top:.0}-{bottom:.0} m) {bd:.3} mm on the downstroke vs {bu:.3} mm on the upstroke; rest of the string {rd:.3} mm vs {ru:.3} mm. The seed: strongest vibration in the compressed bottom section during the downstroke (its 9 s).");
            }
            None => {
                let _ = writeln!(s, "- Vibration: the bottom of the string is never in effective compression in this run, so there is no compressed section to compare. The seed: strongest vibration in the compressed bottom section during the downstroke (its 9 s).");
            }
        }
    }
    if let Some(r1) = get(1) {
        let l = &r1.longitudinal;
        let compressed: Vec<usize> = (0..l.x_m.len())
            .filter(|&i| l.min_effective_force_n[i] < 0.0)
            .collect();
        let min_f = l
            .min_effective_force_n
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        if let Some(&first) = compressed.first() {
            let ei = r1.nodes.last().map(|n| n.bending_stiffness).unwrap_or(0.0);
            let span = r1
                .coupling_side_loads
                .windows(2)
                .map(|w| w[1].x_m - w[0].x_m)
                .next()
                .unwrap_or(9.0);
            let euler = 4.0 * std::f64::consts::PI.powi(2) * ei / (span * span);
            // The conclusion depends on the numbers: say the one that holds.
            let verdict = if -min_f > euler {
                "at the pump the compression exceeds that load, so the bottom spans can buckle between their couplings on the downstroke; the seed's Fig. 4(c) shows a longer compressed section"
            } else {
                "the seed's Fig. 4(c) shows a longer, deeper compressed section; where our bottom section does not vibrate more on the downstroke, this is why: our compression is too weak to buckle the spans between couplings"
            };
            let _ = writeln!(s, "- Compression in our reconstruction: the effective force goes negative below {:.0} m at some time of the cycle, down to {:.0} N at the pump (its friction), against {:.0} N, the Euler load of one {span:.0} m rod span clamped at its couplings: {verdict}.", l.x_m[first], min_f, euler);
        }
    }
    if let (Some(r1), Some(r3)) = (get(1), get(3)) {
        let _ = writeln!(s, "- Model 3 against model 1: max {:.1} vs {:.1} N/m (ratio {:.2}), means {:.2} vs {:.2} N/m. The seed: model 3's max well below model 1's (536 vs 1361), means close (14.76 vs 14.91).",
            r3.cycle_table.max_force_n_per_m, r1.cycle_table.max_force_n_per_m,
            r3.cycle_table.max_force_n_per_m / r1.cycle_table.max_force_n_per_m.max(1e-12),
            r3.cycle_table.mean_force_n_per_m, r1.cycle_table.mean_force_n_per_m);
    }
    if let (Some(r1), Some(r2)) = (get(1), get(2)) {
        let _ = writeln!(s, "- Model 2 against model 1: means {:.2} vs {:.2} N/m, max {:.1} vs {:.1} N/m. The seed: model 2 close to model 1 on average (14.99 vs 14.91), different instant by instant (std of the difference 17.72 N/m; ours in Table 1).",
            r2.cycle_table.mean_force_n_per_m, r1.cycle_table.mean_force_n_per_m,
            r2.cycle_table.max_force_n_per_m, r1.cycle_table.max_force_n_per_m);
    }
    let _ = writeln!(s, "\n## Where ours differs, and why\n");
    let _ = writeln!(s, "- Where the maximum sits: our reconstructed survey (wells/paper-example/README.md) is vertical to 350 m and builds at 6 deg/30 m from there, so the hole curvature jumps at 350 m and the largest `F k` lands on the first couplings below the kick-off (about 360 m); the seed's trajectory is only a figure and its first deviation section peaks near 400 m. Both are in the first deviation section.");
    let _ = writeln!(s, "- How large the maximum is: it sits where the tension is highest (the top of the string at the start of the upstroke, when the fluid load is picked up) and scales with the curvature at the kick-off, which the reconstruction does not know; the seed's own number also depends on its eq. (30), which double counts (erratum 7; with `--contact-rule paper` ours roughly doubles).");
    let _ = writeln!(s, "- Standard deviations of the difference between models: ours are computed from the contact force of every node sampled {} times per cycle (the seed does not say how it sampled).", get(1).map(|r| r.contact_map.times_s.len()).unwrap_or(0));
    let _ = writeln!(s, "- Model 1 against model 2: in ours the borehole excitation from the axial motion (eq. 16) changes little because the string slides through a smooth hole; the seed also finds the two close on average.");
    s
}

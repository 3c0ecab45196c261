//! The Markdown comparison of our models 1-3 with the seed's Tables 1 and 3 on the
//! paper-example well (`rodwear simulate --model all --paper-comparison FILE`, written to
//! reports/paper-comparison.md by scripts/paper-comparison). The seed's published numbers are
//! the typed tables [`SEED_TABLE1`] and [`SEED_TABLE3`].

use std::fmt::Write as _;

use rodwear_sim::{compare, ContactBody, ModelComparison, RunResult, Stroke};

/// One row of the seed's Table 1: the contact force over one cycle, all nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedCycleRow {
    /// Transverse model, 1 to 3.
    pub model: u8,
    /// Mean contact force, N/m.
    pub mean_n_per_m: f64,
    /// Rod coordinate of the largest contact force, m.
    pub max_md_m: f64,
    /// Time of the largest contact force on the seed's time axis (from the bottom of the
    /// stroke), s.
    pub max_time_s: f64,
    /// Largest contact force, N/m.
    pub max_n_per_m: f64,
    /// Standard deviation of the difference from model 1, N/m (None for model 1).
    pub std_vs_model1_n_per_m: Option<f64>,
}

/// The seed's Table 1.
pub const SEED_TABLE1: [SeedCycleRow; 3] = [
    SeedCycleRow {
        model: 1,
        mean_n_per_m: 14.91,
        max_md_m: 405.0,
        max_time_s: 0.807,
        max_n_per_m: 1361.1,
        std_vs_model1_n_per_m: None,
    },
    SeedCycleRow {
        model: 2,
        mean_n_per_m: 14.99,
        max_md_m: 396.0,
        max_time_s: 0.798,
        max_n_per_m: 1370.2,
        std_vs_model1_n_per_m: Some(17.72),
    },
    SeedCycleRow {
        model: 3,
        mean_n_per_m: 14.76,
        max_md_m: 386.0,
        max_time_s: 0.762,
        max_n_per_m: 536.1,
        std_vs_model1_n_per_m: Some(56.10),
    },
];

/// One row of the seed's Table 3: the contact force at one instant over one kind of node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedSnapshotRow {
    /// Time on the seed's axis (from the bottom of the stroke), s.
    pub time_s: f64,
    /// `coupling` or `rod`.
    pub kind: &'static str,
    /// Transverse model, 1 to 3.
    pub model: u8,
    /// Mean contact force over those nodes, N/m.
    pub mean_n_per_m: f64,
    /// Rod coordinate of the largest, m.
    pub max_md_m: f64,
    /// Largest contact force, N/m.
    pub max_n_per_m: f64,
    /// Standard deviation of the difference from model 1, N/m (None for model 1).
    pub std_vs_model1_n_per_m: Option<f64>,
}

const fn t3(
    time_s: f64,
    kind: &'static str,
    model: u8,
    mean_n_per_m: f64,
    max_md_m: f64,
    max_n_per_m: f64,
    std_vs_model1_n_per_m: Option<f64>,
) -> SeedSnapshotRow {
    SeedSnapshotRow {
        time_s,
        kind,
        model,
        mean_n_per_m,
        max_md_m,
        max_n_per_m,
        std_vs_model1_n_per_m,
    }
}

/// The seed's Table 3.
pub const SEED_TABLE3: [SeedSnapshotRow; 12] = [
    t3(3.0, "coupling", 1, 319.13, 378.0, 1126.0, None),
    t3(3.0, "coupling", 2, 321.10, 405.0, 1129.4, Some(74.31)),
    t3(3.0, "coupling", 3, 141.61, 387.0, 472.6, Some(223.83)),
    t3(3.0, "rod", 1, 1.17, 500.5, 92.79, None),
    t3(3.0, "rod", 2, 1.16, 391.5, 94.25, Some(2.25)),
    t3(3.0, "rod", 3, 11.77, 411.5, 122.73, Some(23.20)),
    t3(9.0, "coupling", 1, 152.70, 396.0, 560.80, None),
    t3(9.0, "coupling", 2, 158.06, 396.0, 573.03, Some(48.22)),
    t3(9.0, "coupling", 3, 95.80, 414.0, 293.04, Some(98.83)),
    t3(9.0, "rod", 1, 3.02, 1294.5, 196.75, None),
    t3(9.0, "rod", 2, 3.06, 1297.5, 217.97, Some(12.86)),
    t3(9.0, "rod", 3, 5.49, 375.0, 69.61, Some(16.67)),
];

/// The command line written at the top of the document.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperCommand {
    pub well: String,
    pub cycles: u32,
    pub snapshots: Vec<f64>,
    pub monitors: Vec<f64>,
    pub contact_rule: Option<&'static str>,
    pub file: String,
    pub out: String,
}

impl std::fmt::Display for PaperCommand {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "rodwear simulate {} --model all --cycles {}",
            self.well, self.cycles
        )?;
        for t in &self.snapshots {
            write!(f, " --snapshot {t}")?;
        }
        for m in &self.monitors {
            write!(f, " --monitor {m}")?;
        }
        if let Some(r) = self.contact_rule {
            write!(f, " --contact-rule {r}")?;
        }
        write!(f, " --paper-comparison {} --out {}", self.file, self.out)
    }
}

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

/// The comparison document: `results` are models 1-3 with the run's contact rule, `c` their
/// comparison, `literal` the same models with the literal eq. (30) where the run used
/// another rule.
pub fn comparison(
    command: &PaperCommand,
    results: &[RunResult],
    c: &ModelComparison,
    literal: Option<&[RunResult]>,
) -> String {
    let mut s = String::new();
    let cmd = command.to_string();
    let _ = writeln!(
        s,
        "# Paper comparison: models 1-3 on the paper-example well\n"
    );
    let _ = writeln!(s, "Generated by `{cmd}` (see `scripts/paper-comparison`). Every number below from \"ours\" is computed by that command; the seed's numbers are those printed in its Tables 1 and 3 (docs/physics.md, section 7: the seed's example well).\n");
    let _ = writeln!(s, "The example well is a reconstruction (the seed gives its trajectory, suspension motion and axial force only as figures), so compare findings, not digits.\n");
    let r0 = &results[0];
    let _ = writeln!(s, "Run: {} transverse nodes ({} couplings, {} rods), time step {:.3e} s (RK4 stability limit), period {:.2} s, {} cycles from rest on the axis, statistics from the last cycle; contact rule `{}`.\n",
        r0.nodes.len(), r0.coupling_side_loads.len(), r0.rod_side_loads.len(), r0.time_step_s, r0.period_s, r0.cycles,
        rodwear_output::table::contact_rule_name(r0.contact_rule));
    let _ = writeln!(s, "Time axes: ours starts at the top of the stroke (eq. 22: downstroke first). The seed's starts at the bottom: its 9 s snapshot has the bottom of the string in compression, which happens on the downstroke, and its largest force at 0.8 s comes as the fluid load is picked up at the start of the upstroke. So seed time = our time - {:.1} s (mod the period); our snapshots at {:.1} s and {:.1} s stand for the seed's 3 s and 9 s, and times below are given in the seed's convention.\n", 0.5 * r0.period_s, our_time(3.0, r0.period_s), our_time(9.0, r0.period_s));
    let _ = writeln!(s, "## Table 1: contact force over one cycle, all nodes\n");
    let _ = writeln!(s, "| model | mean N/m (seed) | mean N/m (ours) | max N/m (seed) | max N/m (ours) | at m (seed) | at m (ours) | node | time s (seed) | time s (ours, seed axis) | std of diff. vs model 1 N/m (seed) | (ours) |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in results {
        let m = r.model.number() as usize;
        let seed = SEED_TABLE1[m - 1];
        let (seed_std, our_std) = std_pair(&seed, c, m);
        let t = &r.cycle_table;
        let _ = writeln!(
            s,
            "| {m} | {:.2} | {:.2} | {:.1} | {:.1} | {:.0} | {:.1} | {} | {:.3} | {:.3} | {seed_std} | {our_std} |",
            seed.mean_n_per_m, t.mean_force_n_per_m, seed.max_n_per_m, t.max_force_n_per_m, seed.max_md_m, t.max_x_m, t.max_body.as_str(), seed.max_time_s, seed_time(t.max_time_s, r.period_s)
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
        let SeedSnapshotRow {
            time_s: t,
            kind: ty,
            model: m,
            mean_n_per_m: mean,
            max_md_m: x,
            max_n_per_m: max,
            std_vs_model1_n_per_m: sd,
        } = row;
        let sd = sd.unwrap_or(f64::NAN);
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
    let _ = writeln!(s, "\nThe same with the seed's literal eq. (30), F_t = F_s + F_n (`--contact-rule paper`: every step that ends on the wall is a collision and F_n is added; docs/physics.md, erratum 7 — it double counts the carried load, 2.00x on the inclined-section test):\n");
    let _ = writeln!(s, "| model | mean N/m (seed) | mean N/m (ours, eq. 30) | max N/m (seed) | max N/m (ours, eq. 30) | at m (ours) | time s (ours, seed axis) | std vs model 1 (seed) | (ours) |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    for r in lit {
        let m = r.model.number() as usize;
        let seed = SEED_TABLE1[m - 1];
        let (seed_std, our_std) = std_pair(&seed, &lc, m);
        let t = &r.cycle_table;
        let _ = writeln!(
            s,
            "| {m} | {:.2} | {:.2} | {:.1} | {:.1} | {:.1} | {:.3} | {seed_std} | {our_std} |",
            seed.mean_n_per_m,
            t.mean_force_n_per_m,
            seed.max_n_per_m,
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

/// The seed's and our standard deviation of the difference from model 1 ("—" for model 1).
fn std_pair(seed: &SeedCycleRow, c: &ModelComparison, m: usize) -> (String, String) {
    match seed.std_vs_model1_n_per_m {
        None => ("—".to_string(), "—".to_string()),
        Some(sd) => {
            let d = c.differences.iter().find(|d| d.model as usize == m);
            (
                opt(sd, 2),
                d.map(|d| opt(d.cycle_std_n_per_m, 2)).unwrap_or_default(),
            )
        }
    }
}

//! The driver loop and its observers.

use std::time::Instant;

use rodwear_longitudinal::{
    run_to_periodic, static_effective_force, AxialSnapshot, CycleOptions, LongitudinalModel,
    PeriodicCycle,
};
use rodwear_transverse::stats::{
    std_of_difference, ContactMapRecorder, CycleTable, MonitorRecorder, MonitorTable,
    NodeStatsRecorder, SnapshotRecorder, SnapshotTable,
};
use rodwear_transverse::{
    GeometryTable, Mesh, NodalAxial, StepFrame, TransverseParams, TransverseSolver,
};
use rodwear_wear::{ContactFrame, ContactNode, TubingGrid, WearAccumulator};
use rodwear_well::{ContactBody, ContactForceRule, Trajectory, TransverseModel, Well};

use crate::error::SimError;
use crate::result::{
    ContactMap, LongitudinalCycle, ModelComparison, ModelDifference, PeriodicState, RunResult,
    SideLoad,
};

/// Options of a run, beside what the well says. `None` fields take the well's value.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// Transverse model; None: `well.transverse.model`.
    pub model: Option<TransverseModel>,
    /// Contact force rule; None: `well.transverse.contact_rule`.
    pub contact_rule: Option<ContactForceRule>,
    /// Transverse time step, s; None: `well.transverse.time_step`, else the stability limit.
    pub time_step: Option<f64>,
    /// Transverse cycles [`run`] simulates from rest; statistics come from the last. >= 1.
    /// Default 2 (the first absorbs the start from rest on the axis).
    pub cycles: u32,
    /// Snapshot times, s from the start of the recorded cycle (seed: 3 s and 9 s).
    pub snapshot_times: Vec<f64>,
    /// Monitored depths (rod coordinate = MD at the bottom of the stroke), m.
    pub monitor_depths: Vec<f64>,
    /// Number of fixed depth bins of [`Outputs::contact_force_bins_n_per_m`]. Default 20.
    pub depth_bins: usize,
    /// Samples per cycle of the contact map. Default 1000.
    pub map_samples_per_cycle: usize,
    /// Set up the wear accumulator. Default true.
    pub wear: bool,
    /// Run transverse cycles until the cycle repeats instead of a fixed `cycles`: see
    /// [`PeriodicCriterion`]. None (default): exactly `cycles` cycles.
    pub until_periodic: Option<PeriodicCriterion>,
}

/// When the transverse cycle counts as repeating: the per-node cycle-mean contact force of
/// two consecutive cycles differs by less than `tolerance`, relative, in the L1 norm over all
/// nodes (the quantity the wear model integrates). The cycle after the first repeat is
/// recorded; at most `max_cycles` cycles in all (the last recorded even if not repeating,
/// which [`RunResult::periodic`] reports).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicCriterion {
    /// Relative L1 change of the per-node mean contact force between consecutive cycles.
    /// Default 0.01.
    pub tolerance: f64,
    /// Most cycles simulated, recorded one included (>= 3). Default 10.
    pub max_cycles: u32,
}

impl Default for PeriodicCriterion {
    fn default() -> Self {
        PeriodicCriterion {
            tolerance: 0.01,
            max_cycles: 10,
        }
    }
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            model: None,
            contact_rule: None,
            time_step: None,
            cycles: 2,
            snapshot_times: Vec::new(),
            monitor_depths: Vec::new(),
            depth_bins: 20,
            map_samples_per_cycle: 1000,
            wear: true,
            until_periodic: None,
        }
    }
}

/// What moves the polished rod in [`Simulation::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// The well's own pumping unit.
    Internal,
    /// A polished-rod position from outside (FMU input), m, positive down from the top of the
    /// stroke, reached at the end of the step.
    PolishedRod { position_m: f64 },
}

/// The live outputs of a [`Simulation`] (the FMU's output variables).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Outputs {
    pub time_s: f64,
    pub polished_rod_position_m: f64,
    pub polished_rod_load_n: f64,
    pub pump_load_n: f64,
    /// Largest contact force per length over the nodes in the last step, N/m.
    pub max_contact_force_n_per_m: f64,
    /// MD (now) of that node, m.
    pub max_contact_md_m: f64,
    /// Couplings on the tubing wall now.
    pub couplings_in_contact: usize,
    /// Deepest tubing groove predicted so far after one operating year at the wear rate
    /// accumulated up to now, m.
    pub max_tubing_wear_depth_m: f64,
    /// Upper MD of each depth bin, m (bins of equal length from the wellhead).
    pub bin_bottom_md_m: Vec<f64>,
    /// Contact force per length in each depth bin (largest over the nodes in it now), N/m.
    pub contact_force_bins_n_per_m: Vec<f64>,
}

/// Progress of [`run`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// "longitudinal" or "transverse".
    pub phase: &'static str,
    /// Share of the phase done, 0..=1.
    pub fraction: f64,
}

/// One cycle of axial loading, played back periodically (t in [0, period), t = 0 at the top of
/// the stroke). Implemented for the longitudinal model's periodic cycle; tests and studies
/// can give their own.
pub trait AxialCycle {
    /// Pumping period, s.
    fn period(&self) -> f64;
    /// The axial state at time `t` (any t; taken modulo the period).
    fn snapshot(&self, t: f64) -> AxialSnapshot;
}

impl AxialCycle for PeriodicCycle {
    fn period(&self) -> f64 {
        PeriodicCycle::period(self)
    }
    fn snapshot(&self, t: f64) -> AxialSnapshot {
        self.at(t)
    }
}

/// MD spacing of the transverse geometry table, m.
const GEOMETRY_STEP: f64 = 0.05;

/// The transverse geometry table of a well: Bishop curvature and gravity components every
/// 5 cm from the wellhead to below the pump.
pub fn geometry_table(well: &Well, trajectory: &Trajectory) -> Result<GeometryTable, SimError> {
    let md_end = well.rod_string_length().max(trajectory.total_md()).max(1.0);
    Ok(GeometryTable::from_trajectory(
        trajectory,
        md_end,
        GEOMETRY_STEP,
    )?)
}

/// The coupled simulation for stepping (FMU): the live longitudinal model and the
/// transverse model advance together.
#[derive(Debug, Clone)]
pub struct Simulation {
    well: Well,
    trajectory: Trajectory,
    opts: SimOptions,
    longitudinal: LongitudinalModel,
    initial_longitudinal: LongitudinalModel,
    solver: TransverseSolver,
    axial: NodalAxial,
    initial_axial: NodalAxial,
    snapshot: AxialSnapshot,
    wear: Option<WearAccumulator>,
    initial_wear: Option<WearAccumulator>,
    /// Largest tension seen, N (for the transverse stability limit).
    max_tension: f64,
    time: f64,
}

impl Simulation {
    /// Build trajectory, longitudinal model, transverse model and wear accumulator, at rest
    /// on the borehole axis at the top of the stroke (eq. 22). Model 3 needs its static
    /// axial force: the cycle mean of the effective force, from one periodic run of the
    /// well's own unit.
    pub fn new(well: &Well, opts: &SimOptions) -> Result<Simulation, SimError> {
        let trajectory = Trajectory::from_survey(&well.survey)?;
        let geometry = geometry_table(well, &trajectory)?;
        let longitudinal = LongitudinalModel::new(well, &trajectory)?;
        let snapshot = longitudinal.snapshot();
        let (mesh, params) = transverse_setup(well, opts)?;
        let mut axial = NodalAxial::zeros(mesh.len(), 0.0);
        axial.fill_from_snapshot(&snapshot, &mesh);
        axial.time = 0.0;
        let x: Vec<f64> = mesh.nodes().iter().map(|p| p.x).collect();
        let model = params.model;
        let wear = if opts.wear {
            Some(wear_accumulator(well, &mesh)?)
        } else {
            None
        };
        let mut solver = TransverseSolver::new(mesh, geometry, params, &axial)?;
        if model == TransverseModel::Three {
            solver.set_static_force(static_effective_force(well, &trajectory, &x)?)?;
        }
        let max_tension = axial.force.iter().copied().fold(0.0, f64::max);
        Ok(Simulation {
            well: well.clone(),
            trajectory,
            opts: opts.clone(),
            initial_longitudinal: longitudinal.clone(),
            longitudinal,
            solver,
            initial_axial: axial.clone(),
            axial,
            snapshot,
            initial_wear: wear.clone(),
            wear,
            max_tension,
            time: 0.0,
        })
    }

    /// Advance the coupled models by `dt` seconds. The longitudinal model moves first over
    /// each transverse sub-step (it sub-steps itself), then the transverse model follows with
    /// the axial force varying linearly over the sub-step; the wear accumulator sees every
    /// transverse step. With [`Drive::PolishedRod`] the polished rod moves linearly to the
    /// given position over `dt`.
    pub fn step(&mut self, dt: f64, drive: Drive) -> Result<(), SimError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(SimError::BadOption {
                name: "dt",
                value: format!("{dt} s"),
                expected: "a positive, finite communication step",
            });
        }
        // Margin on the largest tension seen so far: the force grows within a step.
        let limit = self
            .opts
            .time_step
            .or(self.well.transverse.time_step)
            .unwrap_or(f64::INFINITY)
            .min(self.solver.checked_time_step(1.25 * self.max_tension)?);
        let n = (dt / limit - 1e-9).ceil().max(1.0) as usize;
        let h = dt / n as f64;
        let start = self.snapshot.polished_rod_position;
        let t0 = self.time;
        for k in 1..=n {
            match drive {
                Drive::Internal => self.longitudinal.step_internal(h)?,
                Drive::PolishedRod { position_m } => {
                    let target = start + (position_m - start) * k as f64 / n as f64;
                    self.longitudinal.step(h, target)?
                }
            }
            self.snapshot = self.longitudinal.snapshot();
            let t = t0 + h * k as f64;
            self.axial
                .fill_from_snapshot(&self.snapshot, self.solver.mesh());
            self.axial.time = t;
            let peak = self.axial.force.iter().copied().fold(0.0, f64::max);
            if peak > self.max_tension {
                self.max_tension = peak;
            }
            self.solver.step(&self.axial)?;
            if let Some(w) = self.wear.as_mut() {
                w.observe(&contact_frame(&self.solver.frame()));
            }
        }
        self.time = t0 + dt;
        Ok(())
    }

    /// The current outputs.
    pub fn outputs(&self) -> Outputs {
        Outputs {
            max_tubing_wear_depth_m: self.tubing_wear_depth(),
            ..self.outputs_without_wear()
        }
    }

    /// [`Outputs::max_tubing_wear_depth_m`] alone: the expensive part of [`Self::outputs`]
    /// (a groove depth for every tubing bin), the deepest `depth_after_one_year` of
    /// [`WearAccumulator::finish`] without the rest of its results.
    pub fn tubing_wear_depth(&self) -> f64 {
        self.wear
            .as_ref()
            .filter(|w| w.observed_time() > 0.0)
            .map(|w| w.deepest_groove_after(1.0, self.time).0)
            .unwrap_or(0.0)
    }

    /// The current outputs except the wear projection (`max_tubing_wear_depth_m` is 0): cheap
    /// enough for every communication step of the FMU, which reads the wear depth with
    /// [`Self::tubing_wear_depth`] only when a master asks for it.
    pub fn outputs_without_wear(&self) -> Outputs {
        let f = self.solver.frame();
        let nodes = self.solver.mesh().nodes();
        let mut max = (0.0, 0.0);
        let mut couplings = 0;
        let bins = self.opts.depth_bins.max(1);
        let bottom = self.well.rod_string_length();
        let bin_len = bottom / bins as f64;
        let mut binned = vec![0.0f64; bins];
        for (i, p) in nodes.iter().enumerate() {
            let q = f.force_per_length[i];
            if q > max.0 {
                max = (q, f.md[i]);
            }
            if f.in_contact[i] && p.body == ContactBody::Coupling {
                couplings += 1;
            }
            let md = f.md[i];
            if md >= 0.0 && bin_len > 0.0 {
                let b = ((md / bin_len) as usize).min(bins - 1);
                binned[b] = binned[b].max(q);
            }
        }
        Outputs {
            time_s: self.time,
            polished_rod_position_m: self.snapshot.polished_rod_position,
            polished_rod_load_n: self.snapshot.polished_rod_load,
            pump_load_n: self.snapshot.pump_load,
            max_contact_force_n_per_m: max.0,
            max_contact_md_m: max.1,
            couplings_in_contact: couplings,
            max_tubing_wear_depth_m: 0.0,
            bin_bottom_md_m: (1..=bins).map(|k| k as f64 * bin_len).collect(),
            contact_force_bins_n_per_m: binned,
        }
    }

    /// Back to t = 0: at rest on the borehole axis at the top of the stroke (eq. 22).
    pub fn reset(&mut self) -> Result<(), SimError> {
        self.longitudinal = self.initial_longitudinal.clone();
        self.snapshot = self.longitudinal.snapshot();
        self.axial.copy_from(&self.initial_axial);
        self.solver.reset(&self.initial_axial);
        self.wear.clone_from(&self.initial_wear);
        self.max_tension = self.axial.force.iter().copied().fold(0.0, f64::max);
        self.time = 0.0;
        Ok(())
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The transverse state after the last step (per-node force, distance, contact).
    pub fn frame(&self) -> StepFrame<'_> {
        self.solver.frame()
    }

    /// The transverse nodes.
    pub fn nodes(&self) -> &[rodwear_transverse::TransverseNode] {
        self.solver.mesh().nodes()
    }

    /// The trajectory the run uses.
    pub fn trajectory(&self) -> &Trajectory {
        &self.trajectory
    }

    /// Wear accumulated so far (None without the wear model).
    pub fn wear(&self) -> Option<rodwear_wear::WearResult> {
        self.wear.as_ref().map(|w| w.finish(self.time))
    }
}

/// Mesh and transverse parameters of a well with the run's overrides.
fn transverse_setup(well: &Well, opts: &SimOptions) -> Result<(Mesh, TransverseParams), SimError> {
    let mesh = Mesh::build(
        &well.rods,
        &well.guides,
        well.tubing.inner_diameter,
        well.fluid.density,
        well.transverse.node_spacing,
    )?;
    let mut params = TransverseParams::from_well(well);
    params.model = opts.model.unwrap_or(well.transverse.model);
    params.contact_rule = opts.contact_rule.unwrap_or(well.transverse.contact_rule);
    Ok((mesh, params))
}

/// What the wear model reads of a transverse step.
fn contact_frame<'a>(f: &StepFrame<'a>) -> ContactFrame<'a> {
    ContactFrame {
        time: f.time,
        dt: f.dt,
        md: f.md,
        force_per_length: f.force_per_length,
        angle_from_high_side: f.angle_from_high_side,
        axial_velocity: f.axial_velocity,
    }
}

/// The full batch / CLI run of one model: longitudinal to its periodic state, then
/// `opts.cycles` transverse cycles from rest, recording the last.
pub fn run(
    well: &Well,
    opts: &SimOptions,
    progress: &mut dyn FnMut(Progress),
) -> Result<RunResult, SimError> {
    let trajectory = Trajectory::from_survey(&well.survey)?;
    progress(Progress {
        phase: "longitudinal",
        fraction: 0.0,
    });
    let cycle = run_to_periodic(well, &trajectory, &CycleOptions::from_well(well))?;
    let geometry = geometry_table(well, &trajectory)?;
    run_with(well, opts, geometry, &cycle, progress)
}

/// The transverse part of [`run`] with the geometry and the axial cycle given.
pub fn run_with(
    well: &Well,
    opts: &SimOptions,
    geometry: GeometryTable,
    cycle: &dyn AxialCycle,
    progress: &mut dyn FnMut(Progress),
) -> Result<RunResult, SimError> {
    if opts.cycles == 0 {
        return Err(SimError::BadOption {
            name: "cycles",
            value: "0".into(),
            expected: "at least 1",
        });
    }
    if let Some(p) = opts.until_periodic {
        if !(p.tolerance > 0.0 && p.tolerance.is_finite()) {
            return Err(SimError::BadOption {
                name: "periodic tolerance",
                value: p.tolerance.to_string(),
                expected: "a positive relative change",
            });
        }
        if p.max_cycles < 3 {
            return Err(SimError::BadOption {
                name: "max cycles",
                value: p.max_cycles.to_string(),
                expected: "at least 3 (two cycles to compare, one to record)",
            });
        }
    }
    let period = cycle.period();
    if !(period > 0.0 && period.is_finite()) {
        return Err(SimError::BadOption {
            name: "period",
            value: period.to_string(),
            expected: "a positive pumping period",
        });
    }
    for &t in &opts.snapshot_times {
        if !(0.0..=period).contains(&t) {
            return Err(SimError::BadOption {
                name: "snapshot",
                value: format!("{t} s"),
                expected: "a time within one pumping period",
            });
        }
    }
    let (mesh, params) = transverse_setup(well, opts)?;
    let model = params.model;
    let rule = params.contact_rule;

    // Axial samples of the cycle on the longitudinal grid: the cycle is sampled every
    // `sample_dt` and interpolated linearly in between.
    let n = mesh.len();
    // The cycle is sampled every `sample_dt` (5 ms, the longitudinal record interval) and
    // interpolated linearly in between; samples are fetched as the run goes (no table of
    // nodal forces is kept). A first pass gathers the longitudinal cycle and the largest
    // tension (for the stability limit), and the cycle-mean force for model 3.
    let samples = 400usize.max((period / 0.005).ceil() as usize);
    let sample_dt = period / samples as f64;
    let mut lon = LongitudinalCycle {
        period_s: period,
        ..Default::default()
    };
    let mut env_min: Vec<f64> = Vec::new();
    let mut env_max: Vec<f64> = Vec::new();
    let mut env_sum: Vec<f64> = Vec::new();
    let mut nodal = NodalAxial::zeros(n, 0.0);
    let mut nodal_mean = vec![0.0; n];
    let mut max_tension: f64 = 0.0;
    let mut initial = NodalAxial::zeros(n, 0.0);
    for k in 0..samples {
        let t = k as f64 * sample_dt;
        let snap = cycle.snapshot(t);
        lon.time_s.push(t);
        lon.polished_rod_position_m.push(snap.polished_rod_position);
        lon.polished_rod_load_n.push(snap.polished_rod_load);
        lon.pump_position_m.push(snap.pump_position);
        lon.pump_load_n.push(snap.pump_load);
        if env_min.is_empty() {
            lon.x_m = snap.x.clone();
            env_min = snap.effective_force.clone();
            env_max = snap.effective_force.clone();
            env_sum = vec![0.0; snap.effective_force.len()];
        }
        for (j, &f) in snap.effective_force.iter().enumerate().take(env_sum.len()) {
            env_min[j] = env_min[j].min(f);
            env_max[j] = env_max[j].max(f);
            env_sum[j] += f / samples as f64;
        }
        nodal.fill_from_snapshot(&snap, &mesh);
        nodal.time = t;
        for (m, &f) in nodal_mean.iter_mut().zip(&nodal.force) {
            *m += f / samples as f64;
            max_tension = max_tension.max(f);
        }
        if k == 0 {
            initial.copy_from(&nodal);
        }
        if k % 100 == 0 {
            progress(Progress {
                phase: "longitudinal",
                fraction: k as f64 / samples as f64,
            });
        }
    }
    lon.min_effective_force_n = env_min;
    lon.max_effective_force_n = env_max;
    lon.mean_effective_force_n = env_sum;

    let mut solver = TransverseSolver::new(mesh.clone(), geometry, params, &initial)?;
    if model == TransverseModel::Three {
        // Eq. (19): a time-independent axial force, the cycle mean of the effective force.
        solver.set_static_force(nodal_mean)?;
    }
    let dt_stable = solver.checked_time_step(max_tension)?;
    let dt = match opts.time_step.or(well.transverse.time_step) {
        Some(dt) if dt > 0.0 && dt.is_finite() => {
            if dt > dt_stable / solver.params().safety {
                return Err(rodwear_transverse::TransverseError::UnstableStep {
                    dt_s: dt,
                    limit_s: dt_stable / solver.params().safety,
                }
                .into());
            }
            dt
        }
        Some(dt) => {
            return Err(SimError::BadOption {
                name: "time_step",
                value: format!("{dt} s"),
                expected: "a positive time step",
            })
        }
        None => dt_stable,
    };
    // Whole number of steps per sample interval.
    // (A relative tolerance so that a requested step dividing the interval is kept: 0.01 /
    // 0.002 is 5.000000000000001 in floating point.)
    let sub = (sample_dt / dt * (1.0 - 1e-9)).ceil().max(1.0) as usize;
    let dt = sample_dt / sub as f64;

    // Warm-up: the cycles before the recorded one. With a fixed count, `cycles - 1` of them;
    // until periodic, until two consecutive cycles give the same per-node mean contact force.
    let started = Instant::now();
    let max_warm = match opts.until_periodic {
        Some(p) => p.max_cycles - 1,
        None => opts.cycles - 1,
    };
    let progress_total = (max_warm as usize + 1) * samples;
    let mut end = initial.clone();
    let mut k_global = 0usize;
    let mut warm_cycles = 0u32;
    let mut previous_mean: Option<Vec<f64>> = None;
    let mut periodic = PeriodicState {
        required: opts.until_periodic.is_some(),
        reached: false,
        last_change: None,
    };
    while warm_cycles < max_warm {
        let mut mean = vec![0.0; n];
        for _ in 0..samples {
            k_global += 1;
            let t = k_global as f64 * sample_dt;
            end.fill_from_snapshot(&cycle.snapshot(t.rem_euclid(period)), &mesh);
            end.time = t;
            let mut observe = |f: &StepFrame<'_>| {
                for (m, &q) in mean.iter_mut().zip(f.force_per_length) {
                    *m += q * f.dt;
                }
            };
            solver.advance(&end, dt * 1.000_000_1, &mut observe)?;
            if k_global.is_multiple_of(200) {
                progress(Progress {
                    phase: "transverse",
                    fraction: k_global as f64 / progress_total as f64,
                });
            }
        }
        warm_cycles += 1;
        if let Some(p) = opts.until_periodic {
            if let Some(prev) = &previous_mean {
                let diff: f64 = mean.iter().zip(prev).map(|(a, b)| (a - b).abs()).sum();
                let norm: f64 = mean.iter().map(|a| a.abs()).sum();
                let change = if norm > 0.0 { diff / norm } else { 0.0 };
                periodic.last_change = Some(change);
                if change < p.tolerance {
                    periodic.reached = true;
                    break;
                }
            }
            previous_mean = Some(mean);
        }
    }
    let cycles_run = warm_cycles + 1;

    let t_rec = warm_cycles as f64 * period;
    let t_end = cycles_run as f64 * period;
    let mut node_rec = NodeStatsRecorder::new(&mesh, t_rec, t_end);
    let map_samples = opts.map_samples_per_cycle.max(1);
    let mut map_rec = ContactMapRecorder::new(n, t_rec, period / map_samples as f64, map_samples);
    let mut snap_rec = SnapshotRecorder::new(t_rec, &opts.snapshot_times);
    let mut mon_rec = MonitorRecorder::new(&mesh, t_rec, t_end, &opts.monitor_depths);
    let mut wear = if opts.wear {
        Some(wear_accumulator(well, &mesh)?)
    } else {
        None
    };
    let mut coupling_contact = vec![0.0; n];
    let mut rod_contact: Vec<f64> = vec![0.0; mesh.rod_count() + 1];
    let mut rod_force: Vec<(f64, f64)> = vec![(0.0, 0.0); mesh.rod_count() + 1];
    let mut rod_any = vec![false; mesh.rod_count() + 1];
    let mut impacts_before_rec = 0u64;

    let mut err: Option<SimError> = None;
    for j in 1..=samples {
        let k = k_global + j;
        let t = k as f64 * sample_dt;
        end.fill_from_snapshot(&cycle.snapshot(t.rem_euclid(period)), &mesh);
        end.time = t;
        if j == 1 {
            impacts_before_rec = solver.impacts();
        }
        let nodes = mesh.nodes();
        let mut observe = |f: &StepFrame<'_>| {
            node_rec.observe(f);
            map_rec.observe(f);
            snap_rec.observe(f);
            mon_rec.observe(f);
            if f.time > t_rec + 1e-9 {
                if let Some(w) = wear.as_mut() {
                    w.observe(&contact_frame(f));
                }
                rod_any.fill(false);
                for (i, p) in nodes.iter().enumerate() {
                    if f.in_contact[i] {
                        if p.body == ContactBody::Coupling {
                            coupling_contact[i] += f.dt;
                        } else if p.body == ContactBody::Rod {
                            rod_any[p.rod] = true;
                        }
                    }
                }
                for (r, any) in rod_any.iter().enumerate() {
                    if *any {
                        rod_contact[r] += f.dt;
                    }
                }
                // Instantaneous rod-body side load (sum over its body nodes) for the max.
                let mut current = 0usize;
                let mut acc = 0.0;
                for (i, p) in nodes.iter().enumerate() {
                    if p.body == ContactBody::Coupling {
                        continue;
                    }
                    if p.rod != current {
                        if current > 0 {
                            rod_force[current].1 = rod_force[current].1.max(acc);
                        }
                        current = p.rod;
                        acc = 0.0;
                    }
                    if p.body == ContactBody::Rod {
                        acc += f.force_per_length[i] * p.tributary_length;
                    }
                }
                if current > 0 {
                    rod_force[current].1 = rod_force[current].1.max(acc);
                }
            }
        };
        if let Err(e) = solver.advance(&end, dt * 1.000_000_1, &mut observe) {
            err = Some(e.into());
            break;
        }
        if k.is_multiple_of(200) {
            progress(Progress {
                phase: "transverse",
                fraction: (warm_cycles as usize * samples + j) as f64 / progress_total as f64,
            });
        }
    }
    if let Some(e) = err {
        return Err(e);
    }
    let _ = sub;
    progress(Progress {
        phase: "transverse",
        fraction: 1.0,
    });
    let transverse_seconds = started.elapsed().as_secs_f64();

    let node_stats = node_rec.finish(&mesh);
    let cycle_table = CycleTable::from_nodes(&node_stats);
    let snapshot_tables = snap_rec
        .snapshots
        .iter()
        .flat_map(|s| SnapshotTable::from_snapshot(&mesh, s))
        .collect();
    let monitor_tables = mon_rec
        .series
        .iter()
        .map(MonitorTable::from_series)
        .collect();
    let duration = node_rec.duration().max(f64::MIN_POSITIVE);
    let coupling_side_loads = mesh
        .nodes()
        .iter()
        .enumerate()
        .filter_map(|(i, p)| {
            p.coupling.map(|c| SideLoad {
                number: c,
                x_m: p.x,
                mean_n: node_stats[i].mean_side_load_n,
                max_n: node_stats[i].max_side_load_n,
                contact_fraction: coupling_contact[i] / duration,
            })
        })
        .collect();
    let mut rod_side_loads: Vec<SideLoad> = (1..=mesh.rod_count())
        .map(|r| SideLoad {
            number: r,
            x_m: 0.0,
            mean_n: 0.0,
            max_n: rod_force[r].1,
            contact_fraction: rod_contact[r] / duration,
        })
        .collect();
    let mut rod_extent: Vec<(f64, f64)> =
        vec![(f64::INFINITY, f64::NEG_INFINITY); mesh.rod_count() + 1];
    for (i, p) in mesh.nodes().iter().enumerate() {
        if p.body == ContactBody::Rod {
            rod_side_loads[p.rod - 1].mean_n += node_stats[i].mean_side_load_n;
        }
        if p.body != ContactBody::Coupling {
            rod_extent[p.rod].0 = rod_extent[p.rod].0.min(p.x);
            rod_extent[p.rod].1 = rod_extent[p.rod].1.max(p.x);
        }
    }
    for s in &mut rod_side_loads {
        let (a, b) = rod_extent[s.number];
        s.x_m = if a.is_finite() { 0.5 * (a + b) } else { 0.0 };
    }
    let wear_result = wear.map(|w| w.finish(period));
    let times_s = map_rec.times();
    Ok(RunResult {
        well_name: well.name.clone(),
        model,
        contact_rule: rule,
        time_step_s: dt,
        period_s: period,
        cycles: cycles_run,
        periodic,
        nodes: mesh.nodes().to_vec(),
        node_stats,
        cycle_table,
        snapshots: snap_rec.snapshots,
        snapshot_tables,
        monitors: mon_rec.series,
        monitor_tables,
        contact_map: ContactMap {
            times_s,
            x_m: mesh.nodes().iter().map(|p| p.x).collect(),
            force_n_per_m: map_rec.force,
            distance_m: map_rec.distance,
        },
        coupling_side_loads,
        rod_side_loads,
        longitudinal: lon,
        wear: wear_result,
        impacts: solver.impacts().saturating_sub(impacts_before_rec),
        transverse_seconds,
    })
}

fn wear_accumulator(well: &Well, mesh: &Mesh) -> Result<WearAccumulator, SimError> {
    let nodes: Vec<ContactNode> = mesh
        .nodes()
        .iter()
        .map(|p| {
            // The mesh carries the index of the spec that placed the guide (matched on the
            // rod's middle), so a guide near the ends of its interval keeps its own factor.
            let guide = p.guide.and_then(|g| well.guides.get(g));
            ContactNode {
                x: p.x,
                body: p.body,
                // The contract: force_per_length x length = node force. Our force per length
                // is per tributary length.
                length: p.tributary_length,
                // The body's own length (coupling / guide length): the coupling's radial
                // wear is spread over its own lateral surface.
                body_length: p.body_length,
                radius: p.radius,
                tubing_wear_factor: rodwear_wear::tubing_wear_factor(p.body, &well.wear, guide),
            }
        })
        .collect();
    let md_bottom = well.rod_string_length().max(1.0);
    let grid = TubingGrid::standard(md_bottom)?;
    Ok(WearAccumulator::new(nodes, &well.tubing, &well.wear, grid)?)
}

/// Statistics of each result against the model-1 result among `results` (the seed's
/// "standard deviation of the difference with model 1"). Results must come from the same
/// well and options. Without a model-1 result, the first result is the reference.
pub fn compare(results: &[RunResult]) -> ModelComparison {
    let Some(reference) = results
        .iter()
        .find(|r| r.model == TransverseModel::One)
        .or(results.first())
    else {
        return ModelComparison {
            differences: Vec::new(),
        };
    };
    let mut differences = Vec::new();
    for r in results {
        if std::ptr::eq(r, reference) {
            continue;
        }
        let cycle_std = std_of_difference(
            &r.contact_map.force_n_per_m,
            &reference.contact_map.force_n_per_m,
        );
        let mut snapshot_std = Vec::new();
        let mut state_diff = Vec::new();
        for (sa, sb) in r.snapshots.iter().zip(&reference.snapshots) {
            for body in [ContactBody::Coupling, ContactBody::Rod, ContactBody::Guide] {
                let idx: Vec<usize> = r
                    .nodes
                    .iter()
                    .enumerate()
                    .filter(|(_, p)| p.body == body)
                    .map(|(i, _)| i)
                    .collect();
                if idx.is_empty() {
                    continue;
                }
                let a: Vec<f64> = idx.iter().map(|&i| sa.force_n_per_m[i]).collect();
                let b: Vec<f64> = idx.iter().map(|&i| sb.force_n_per_m[i]).collect();
                snapshot_std.push((
                    sa.requested_time_s,
                    body.as_str().to_string(),
                    std_of_difference(&a, &b),
                ));
            }
            let couplings = r
                .nodes
                .iter()
                .enumerate()
                .filter(|(i, p)| {
                    p.body == ContactBody::Coupling && sa.in_contact[*i] != sb.in_contact[*i]
                })
                .count();
            let rods_a = rods_in_contact(&r.nodes, &sa.in_contact);
            let rods_b = rods_in_contact(&reference.nodes, &sb.in_contact);
            let rods = rods_a.iter().zip(&rods_b).filter(|(x, y)| x != y).count();
            state_diff.push((sa.requested_time_s, couplings, rods));
        }
        let nx = r.contact_map.x_m.len();
        let nt = r
            .contact_map
            .times_s
            .len()
            .min(reference.contact_map.times_s.len());
        let monitor_std = r
            .monitors
            .iter()
            .map(|m| {
                let a: Vec<f64> = (0..nt)
                    .map(|k| r.contact_map.force_n_per_m[k * nx + m.node] as f64)
                    .collect();
                let b: Vec<f64> = (0..nt)
                    .map(|k| reference.contact_map.force_n_per_m[k * nx + m.node] as f64)
                    .collect();
                (m.x_m, std_of_difference(&a, &b))
            })
            .collect();
        differences.push(ModelDifference {
            model: r.model.number(),
            cycle_std_n_per_m: cycle_std,
            snapshot_std,
            monitor_std,
            snapshot_state_differences: state_diff,
        });
    }
    ModelComparison { differences }
}

fn rods_in_contact(nodes: &[rodwear_transverse::TransverseNode], contact: &[bool]) -> Vec<bool> {
    let rods = nodes.iter().map(|p| p.rod).max().unwrap_or(0);
    let mut out = vec![false; rods + 1];
    for (p, &c) in nodes.iter().zip(contact) {
        if c && p.body == ContactBody::Rod {
            out[p.rod] = true;
        }
    }
    out
}

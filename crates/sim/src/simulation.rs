//! The coupled simulation for stepping (the FMU's doStep): the live longitudinal model and
//! the transverse model advance together, the wear accumulator watching every step.

use rodwear_longitudinal::{static_effective_force, AxialSnapshot, LongitudinalModel};
use rodwear_transverse::{NodalAxial, StepFrame, StepObserver, TransverseSolver};
use rodwear_well::{ContactBody, Trajectory, TransverseModel, Well};

use crate::error::SimError;
use crate::record::WearRecorder;
use crate::setup::{geometry_table, transverse_setup, wear_accumulator, SimOptions};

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
    wear: Option<WearRecorder>,
    initial_wear: Option<WearRecorder>,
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
            Some(WearRecorder::every_step(wear_accumulator(well, &mesh)?))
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
            self.wear.observe(&self.solver.frame());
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
    /// [`rodwear_wear::WearAccumulator::finish`] without the rest of its results.
    pub fn tubing_wear_depth(&self) -> f64 {
        self.wear
            .as_ref()
            .map(WearRecorder::accumulator)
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
        self.wear
            .as_ref()
            .map(|w| w.accumulator().finish(self.time))
    }
}

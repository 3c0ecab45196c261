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
    /// A polished-rod path from outside (FMU input): the master's signal over the step is the
    /// straight line through `position_m` (m, positive down from the top of the stroke) at the
    /// end of the step with slope `speed_m_per_s` (m/s).
    PolishedRod { position_m: f64, speed_m_per_s: f64 },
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
///
/// # Internal time grid
///
/// The models advance on their own grid of internal steps, whatever the caller's
/// (communication) steps: [`Self::step`] takes grid steps until the grid reaches or passes the
/// requested time and reports the outputs there by linear interpolation between the last two
/// grid points. Cutting time differently therefore changes nothing in the state: with the
/// well's own unit, any sequence of steps sees the same grid states, and the outputs at a time
/// t are the same function of t. (A step that ended between grid points and re-entered a model
/// stepped to that point would make the model's steps depend on how the master cuts time:
/// steps alternating between 10 and 11 ms gave polished-rod loads of -105 to 344 kN instead
/// of 12 to 72 kN.)
///
/// The grid step is the smaller of the transverse RK4 limit for a design tension (1.25 times
/// the largest axial force seen) and the user's `time_step`, split into equal longitudinal
/// sub-steps within the longitudinal stability limit; when the axial force grows above the design tension the grid step shrinks from
/// that grid point on (a decision taken on the grid state alone, so still independent of the
/// caller's steps).
///
/// Driven by an outside polished-rod path ([`Drive::PolishedRod`]: the master's line over the
/// step), the rod follows that line, taking up any offset from the previous line gradually
/// (see `set_drive_line`); grid steps past the end of the step extrapolate it until the next
/// step sets a new one.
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
    /// Largest axial force seen, N.
    max_tension: f64,
    /// The grid and the caller's clock.
    grid: Grid,
    initial_grid: Grid,
}

/// Fastest polished-rod speed an outside drive may ask for, m/s: twice the peak speed of the
/// fastest beam pumping units (some 5 m/s). A faster input is refused with the step's time.
pub const MAX_POLISHED_ROD_SPEED: f64 = 10.0;

/// Most internal steps one [`Simulation::step`] may take (about a minute of computing on a
/// paper-size well); a longer step is refused at once, before any work.
pub const MAX_INTERNAL_STEPS_PER_STEP: usize = 200_000;

/// The internal time grid of a [`Simulation`] and where the caller's clock stands on it.
#[derive(Debug, Clone)]
struct Grid {
    /// The caller's time, s (the end of the last [`Simulation::step`]).
    time: f64,
    /// Time of the models' state, s (>= `time`, less than one grid step beyond it).
    state_time: f64,
    /// Current grid step, s.
    h: f64,
    /// Axial force the grid step is stable for, N.
    design_tension: f64,
    /// Outputs at the grid point before `state_time` and that step's length (None at t = 0).
    before: Option<(Outputs, f64)>,
    /// Polished-rod path of an outside drive: (t0, position at t0, speed), m and m/s.
    line: (f64, f64, f64),
    /// The outside drive's last slope and step length (m/s, s; None before the first step).
    last_drive: Option<(f64, f64)>,
    /// Longest step of the outside drive so far, s.
    longest_step: f64,
    /// Polished-rod acceleration estimate of the outside drive, m/s2.
    top_acceleration: f64,
}

impl Grid {
    /// t = 0, the polished rod at `position` (m), no grid step yet.
    fn at_rest(position: f64) -> Grid {
        Grid {
            time: 0.0,
            state_time: 0.0,
            h: 0.0,
            design_tension: 0.0,
            before: None,
            line: (0.0, position, 0.0),
            last_drive: None,
            longest_step: 0.0,
            top_acceleration: 0.0,
        }
    }
}

/// Margin of the design tension over the largest axial force seen.
const TENSION_MARGIN: f64 = 1.25;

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
        let position = snapshot.polished_rod_position;
        let mut sim = Simulation {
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
            grid: Grid::at_rest(position),
            initial_grid: Grid::at_rest(position),
        };
        sim.redesign_grid(TENSION_MARGIN * max_tension)?;
        sim.initial_grid = sim.grid.clone();
        Ok(sim)
    }

    /// Set the grid step for axial forces up to `tension`: the smaller of the transverse RK4
    /// limit and the user's step (the longitudinal model takes a fixed number of equal
    /// sub-steps within each grid step, see [`Self::grid_step`]).
    fn redesign_grid(&mut self, tension: f64) -> Result<(), SimError> {
        let h = self
            .opts
            .time_step
            .or(self.well.transverse.time_step)
            .unwrap_or(f64::INFINITY)
            .min(self.solver.checked_time_step(tension)?);
        self.grid.h = h;
        self.grid.design_tension = tension;
        Ok(())
    }

    /// The current internal (grid) step, s.
    pub fn internal_time_step(&self) -> f64 {
        self.grid.h
    }

    /// Advance the caller's clock by `dt` seconds (any length, from far below to far above
    /// the internal step; see the type's doc for the grid). On each grid step the longitudinal
    /// model moves first, then the transverse model follows with the axial force varying
    /// linearly over the step; the wear accumulator sees every grid step. With
    /// [`Drive::PolishedRod`] the polished rod follows the given line. A step needing more than
    /// [`MAX_INTERNAL_STEPS_PER_STEP`] grid steps is refused before any work.
    pub fn step(&mut self, dt: f64, drive: Drive) -> Result<(), SimError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(SimError::BadOption {
                name: "dt",
                value: format!("{dt} s"),
                expected: "a positive, finite communication step",
            });
        }
        let end = self.grid.time + dt;
        let steps = (end - self.grid.state_time) / self.grid.h;
        if steps > MAX_INTERNAL_STEPS_PER_STEP as f64 {
            return Err(SimError::StepTooLong {
                step_s: dt,
                steps,
                internal_s: self.grid.h,
                max: MAX_INTERNAL_STEPS_PER_STEP,
                max_step_s: MAX_INTERNAL_STEPS_PER_STEP as f64 * self.grid.h,
            });
        }
        if let Drive::PolishedRod {
            position_m,
            speed_m_per_s,
        } = drive
        {
            // The master's slope (not the catch-up speed of `set_drive_line`, which over a
            // tiny step may be large while the path is smooth).
            if speed_m_per_s.is_nan() || speed_m_per_s.abs() > MAX_POLISHED_ROD_SPEED {
                return Err(SimError::InputTooFast {
                    time_s: end,
                    speed_m_per_s,
                    max: MAX_POLISHED_ROD_SPEED,
                });
            }
            self.set_drive_line(end, position_m, speed_m_per_s);
        }
        // Grid points within a billionth of a step of `end` count as reaching it.
        while self.grid.state_time < end - 1e-9 * self.grid.h {
            if self.grid.state_time + self.grid.h >= end - 1e-9 * self.grid.h {
                self.grid.before = Some((self.grid_outputs(), self.grid.h));
            }
            self.grid_step(drive)?;
        }
        self.grid.time = end;
        Ok(())
    }

    /// The outside drive's path for the step ending at `end`: the master's line through
    /// `position_m` at `end` with slope `speed`.
    ///
    /// The models may stand up to one grid step past the start of the step, on the previous
    /// line's extension, and the previous line itself ended off the new one by the master's
    /// extrapolation error. The rod does not jump to the new line, nor make up the offset
    /// within the step (over a short step that is a speed spike of offset / step, the rod's
    /// answer to which is a load spike of the rod impedance times it): it moves at the new
    /// slope less offset / tau, tau the longer of the grid step and the longest step so far
    /// (never shrinking, so a short step after a long one does not hurry the catch-up): its
    /// speed is off the master's slope by at most the master's extrapolation error per
    /// longest step, and the offset decays from step to step. The acceleration estimate for
    /// the polished-rod load is the change of the master's slope over the mean of the last
    /// two steps' lengths.
    fn set_drive_line(&mut self, end: f64, position_m: f64, speed: f64) {
        let g = &mut self.grid;
        let (t0, p0, v0) = g.line;
        let dt = end - g.time;
        g.top_acceleration = match g.last_drive {
            Some((v_prev, dt_prev)) => (speed - v_prev) / (0.5 * (dt + dt_prev)),
            None => 0.0,
        };
        g.last_drive = Some((speed, dt));
        g.longest_step = g.longest_step.max(dt);
        let tau = g.h.max(g.longest_step);
        let ts = g.state_time;
        let p_ts = p0 + v0 * (ts - t0);
        let offset = p_ts - (position_m + speed * (ts - end));
        g.line = (ts, p_ts, speed - offset / tau);
    }

    /// One grid step of the coupled models: the longitudinal model in equal sub-steps within
    /// its own limit, then one transverse step.
    fn grid_step(&mut self, drive: Drive) -> Result<(), SimError> {
        let h = self.grid.h;
        let t = self.grid.state_time + h;
        match drive {
            Drive::Internal => self.longitudinal.step_internal(h)?,
            Drive::PolishedRod { .. } => {
                let (t0, p0, v) = self.grid.line;
                let n = (h / self.longitudinal.max_time_step() - 1e-9)
                    .ceil()
                    .max(1.0) as usize;
                let sub = h / n as f64;
                for k in 1..=n {
                    let tk = self.grid.state_time + sub * k as f64;
                    self.longitudinal.step_boundary(
                        sub,
                        p0 + v * (tk - t0),
                        self.grid.top_acceleration,
                    )?;
                }
            }
        }
        self.snapshot = self.longitudinal.snapshot();
        self.axial
            .fill_from_snapshot(&self.snapshot, self.solver.mesh());
        self.axial.time = t;
        let peak = self.axial.force.iter().copied().fold(0.0, f64::max);
        self.max_tension = self.max_tension.max(peak);
        self.solver.step(&self.axial)?;
        self.wear.observe(&self.solver.frame());
        self.grid.state_time = t;
        if self.max_tension > self.grid.design_tension {
            self.redesign_grid(TENSION_MARGIN * self.max_tension)?;
        }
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
            .map(|w| w.deepest_groove_after(1.0, self.grid.state_time).0)
            .unwrap_or(0.0)
    }

    /// The current outputs except the wear projection (`max_tubing_wear_depth_m` is 0): cheap
    /// enough for every communication step of the FMU, which reads the wear depth with
    /// [`Self::tubing_wear_depth`] only when a master asks for it. Between grid points the
    /// values are interpolated linearly in time between the two grid states (the MD of the
    /// largest contact force and the couplings in contact are those of the nearer one).
    pub fn outputs_without_wear(&self) -> Outputs {
        let now = self.grid_outputs();
        let Some((before, h)) = &self.grid.before else {
            return Outputs {
                time_s: self.grid.time,
                ..now
            };
        };
        // Weight of the later grid point.
        let theta = (1.0 - (self.grid.state_time - self.grid.time) / h).clamp(0.0, 1.0);
        if theta >= 1.0 {
            return Outputs {
                time_s: self.grid.time,
                ..now
            };
        }
        let lerp = |a: f64, b: f64| a + (b - a) * theta;
        let nearer = if theta >= 0.5 { &now } else { before };
        Outputs {
            time_s: self.grid.time,
            polished_rod_position_m: lerp(
                before.polished_rod_position_m,
                now.polished_rod_position_m,
            ),
            polished_rod_load_n: lerp(before.polished_rod_load_n, now.polished_rod_load_n),
            pump_load_n: lerp(before.pump_load_n, now.pump_load_n),
            max_contact_force_n_per_m: lerp(
                before.max_contact_force_n_per_m,
                now.max_contact_force_n_per_m,
            ),
            max_contact_md_m: nearer.max_contact_md_m,
            couplings_in_contact: nearer.couplings_in_contact,
            max_tubing_wear_depth_m: 0.0,
            bin_bottom_md_m: now.bin_bottom_md_m.clone(),
            contact_force_bins_n_per_m: before
                .contact_force_bins_n_per_m
                .iter()
                .zip(&now.contact_force_bins_n_per_m)
                .map(|(&a, &b)| lerp(a, b))
                .collect(),
        }
    }

    /// The outputs at the grid point the models stand on.
    fn grid_outputs(&self) -> Outputs {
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
            time_s: self.grid.state_time,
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
        self.grid = self.initial_grid.clone();
        Ok(())
    }

    /// Simulated time, s (the caller's: the end of the last step).
    pub fn time(&self) -> f64 {
        self.grid.time
    }

    /// Time of the models' state, s: the first grid point at or after [`Self::time`].
    pub fn state_time(&self) -> f64 {
        self.grid.state_time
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
            .map(|w| w.accumulator().finish(self.grid.state_time))
    }
}

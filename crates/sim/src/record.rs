//! The step observers of a run beside the transverse statistics: the side loads per coupling
//! and rod, the wear model (an adapter to the wear crate's frame), the cycle-mean contact
//! force of the periodicity test, and the set of recorders of the recorded cycle.

use rodwear_transverse::stats::{
    ContactMapRecorder, MonitorRecorder, NodeStats, NodeStatsRecorder, SnapshotRecorder,
};
use rodwear_transverse::{Mesh, StepFrame, StepObserver};
use rodwear_wear::{ContactFrame, WearAccumulator};
use rodwear_well::{ContactBody, Well};

use crate::error::SimError;
use crate::result::SideLoad;
use crate::setup::{wear_accumulator, SimOptions};

/// Whether a frame belongs to the recording that starts at `start` (the steps ending after it).
fn after(frame: &StepFrame<'_>, start: f64) -> bool {
    frame.time > start + 1e-9
}

/// The wear model as a step observer: hands every frame (or those after a start time) to a
/// [`WearAccumulator`] as the wear crate's [`ContactFrame`].
#[derive(Debug, Clone)]
pub(crate) struct WearRecorder {
    accumulator: WearAccumulator,
    /// Only frames ending after this time, s (None: all).
    start: Option<f64>,
}

impl WearRecorder {
    /// Sees every step (stepping).
    pub(crate) fn every_step(accumulator: WearAccumulator) -> WearRecorder {
        WearRecorder {
            accumulator,
            start: None,
        }
    }

    /// Sees the steps that end after `start` s (the recorded cycle).
    pub(crate) fn after(accumulator: WearAccumulator, start: f64) -> WearRecorder {
        WearRecorder {
            accumulator,
            start: Some(start),
        }
    }

    pub(crate) fn accumulator(&self) -> &WearAccumulator {
        &self.accumulator
    }
}

impl StepObserver for WearRecorder {
    fn observe(&mut self, f: &StepFrame<'_>) {
        if self.start.is_some_and(|start| !after(f, start)) {
            return;
        }
        self.accumulator.observe(&ContactFrame {
            time: f.time,
            dt: f.dt,
            md: f.md,
            force_per_length: f.force_per_length,
            angle_from_high_side: f.angle_from_high_side,
            axial_velocity: f.axial_velocity,
        });
    }
}

/// Time in contact per coupling and per rod body, and the largest instantaneous side load of
/// each rod body (the sum over its body nodes), over the steps ending after `start`.
#[derive(Debug, Clone)]
pub(crate) struct SideLoadRecorder<'a> {
    mesh: &'a Mesh,
    start: f64,
    /// Per node (couplings only), s.
    coupling_contact: Vec<f64>,
    /// Per rod number (index 0 unused), s.
    rod_contact: Vec<f64>,
    /// Per rod number, N.
    rod_max: Vec<f64>,
    /// Work space: rods with a body node on the wall in this step.
    rod_any: Vec<bool>,
}

impl<'a> SideLoadRecorder<'a> {
    pub(crate) fn new(mesh: &'a Mesh, start: f64) -> SideLoadRecorder<'a> {
        let rods = mesh.rod_count() + 1;
        SideLoadRecorder {
            mesh,
            start,
            coupling_contact: vec![0.0; mesh.len()],
            rod_contact: vec![0.0; rods],
            rod_max: vec![0.0; rods],
            rod_any: vec![false; rods],
        }
    }

    /// Side loads per coupling and per rod body: means from the per-node statistics,
    /// contact fractions over `duration` s.
    pub(crate) fn finish(
        &self,
        node_stats: &[NodeStats],
        duration: f64,
    ) -> (Vec<SideLoad>, Vec<SideLoad>) {
        let mesh = self.mesh;
        let couplings = mesh
            .nodes()
            .iter()
            .enumerate()
            .filter_map(|(i, p)| {
                p.coupling.map(|c| SideLoad {
                    number: c,
                    x_m: p.x,
                    mean_n: node_stats[i].mean_side_load_n,
                    max_n: node_stats[i].max_side_load_n,
                    contact_fraction: self.coupling_contact[i] / duration,
                })
            })
            .collect();
        let mut rods: Vec<SideLoad> = (1..=mesh.rod_count())
            .map(|r| SideLoad {
                number: r,
                x_m: 0.0,
                mean_n: 0.0,
                max_n: self.rod_max[r],
                contact_fraction: self.rod_contact[r] / duration,
            })
            .collect();
        let mut extent: Vec<(f64, f64)> =
            vec![(f64::INFINITY, f64::NEG_INFINITY); mesh.rod_count() + 1];
        for (i, p) in mesh.nodes().iter().enumerate() {
            if p.body == ContactBody::Rod {
                rods[p.rod - 1].mean_n += node_stats[i].mean_side_load_n;
            }
            if p.body != ContactBody::Coupling {
                extent[p.rod].0 = extent[p.rod].0.min(p.x);
                extent[p.rod].1 = extent[p.rod].1.max(p.x);
            }
        }
        for s in &mut rods {
            let (a, b) = extent[s.number];
            s.x_m = if a.is_finite() { 0.5 * (a + b) } else { 0.0 };
        }
        (couplings, rods)
    }
}

impl StepObserver for SideLoadRecorder<'_> {
    fn observe(&mut self, f: &StepFrame<'_>) {
        if !after(f, self.start) {
            return;
        }
        let nodes = self.mesh.nodes();
        self.rod_any.fill(false);
        for (i, p) in nodes.iter().enumerate() {
            if f.in_contact[i] {
                if p.body == ContactBody::Coupling {
                    self.coupling_contact[i] += f.dt;
                } else if p.body == ContactBody::Rod {
                    self.rod_any[p.rod] = true;
                }
            }
        }
        for (r, any) in self.rod_any.iter().enumerate() {
            if *any {
                self.rod_contact[r] += f.dt;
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
                    self.rod_max[current] = self.rod_max[current].max(acc);
                }
                current = p.rod;
                acc = 0.0;
            }
            if p.body == ContactBody::Rod {
                acc += f.force_per_length[i] * p.tributary_length;
            }
        }
        if current > 0 {
            self.rod_max[current] = self.rod_max[current].max(acc);
        }
    }
}

/// Time integral of each node's contact force per length over the steps it sees, N s/m
/// (divided by the period: the cycle-mean force the periodicity test compares).
#[derive(Debug, Clone)]
pub(crate) struct ForceIntegral(pub(crate) Vec<f64>);

impl StepObserver for ForceIntegral {
    fn observe(&mut self, f: &StepFrame<'_>) {
        for (m, &q) in self.0.iter_mut().zip(f.force_per_length) {
            *m += q * f.dt;
        }
    }
}

/// Everything that watches the recorded cycle `(start, end]`.
#[derive(Debug)]
pub(crate) struct Recorders<'a> {
    pub(crate) nodes: NodeStatsRecorder,
    pub(crate) map: ContactMapRecorder,
    pub(crate) snapshots: SnapshotRecorder,
    pub(crate) monitors: MonitorRecorder,
    pub(crate) wear: Option<WearRecorder>,
    pub(crate) side_loads: SideLoadRecorder<'a>,
}

impl<'a> Recorders<'a> {
    pub(crate) fn new(
        well: &Well,
        mesh: &'a Mesh,
        opts: &SimOptions,
        start: f64,
        end: f64,
        period: f64,
    ) -> Result<Recorders<'a>, SimError> {
        let map_samples = opts.map_samples_per_cycle.max(1);
        Ok(Recorders {
            nodes: NodeStatsRecorder::new(mesh, start, end),
            map: ContactMapRecorder::new(
                mesh.len(),
                start,
                period / map_samples as f64,
                map_samples,
            ),
            snapshots: SnapshotRecorder::new(start, &opts.snapshot_times),
            monitors: MonitorRecorder::new(mesh, start, end, &opts.monitor_depths),
            wear: if opts.wear {
                Some(WearRecorder::after(wear_accumulator(well, mesh)?, start))
            } else {
                None
            },
            side_loads: SideLoadRecorder::new(mesh, start),
        })
    }
}

impl StepObserver for Recorders<'_> {
    fn observe(&mut self, f: &StepFrame<'_>) {
        self.nodes.observe(f);
        self.map.observe(f);
        self.snapshots.observe(f);
        self.monitors.observe(f);
        self.wear.observe(f);
        self.side_loads.observe(f);
    }
}

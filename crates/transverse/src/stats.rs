//! Observers of the transverse solution and the statistics of the seed's Tables 1-4.
//!
//! All recorders watch a time window `[t_start, t_end]` (one pumping cycle in the CLI) and
//! report times relative to `t_start`, so "time of max" reads like the seed's (0-10 s from the
//! top of the stroke).

use serde::Serialize;

use rodwear_well::ContactBody;

use std::f64::consts::TAU;

use crate::mesh::Mesh;
use crate::observer::{StepFrame, StepObserver};

/// Per-node statistics over the window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NodeStats {
    pub node: usize,
    /// Rod coordinate (= MD at the bottom of the stroke), m.
    pub x_m: f64,
    #[serde(serialize_with = "ser_body")]
    pub body: ContactBody,
    /// Time-averaged contact force per tributary length, N/m.
    pub mean_force_n_per_m: f64,
    /// Largest contact force per tributary length, N/m.
    pub max_force_n_per_m: f64,
    /// When the largest force occurred, s from the window start.
    pub time_of_max_s: f64,
    /// Share of the window spent on the tubing wall.
    pub contact_fraction: f64,
    /// Contact work over the window: integral of side load x |axial sliding speed|, J.
    pub contact_work_j: f64,
    /// Time-averaged side load of the node (force per length x tributary length), N.
    pub mean_side_load_n: f64,
    /// Largest side load, N.
    pub max_side_load_n: f64,
    /// Time-averaged distance from the borehole axis, m.
    pub mean_distance_m: f64,
    /// Largest distance from the borehole axis, m.
    pub max_distance_m: f64,
    /// Where the node bears on the tubing: the contact-force-weighted circular mean of its
    /// contact angle from the high side of the hole, rad in [0, 2 pi) (pi = low side). None
    /// when the node never touches the wall in the window.
    pub mean_contact_angle_rad: Option<f64>,
}

/// Accumulates [`NodeStats`] over a window.
#[derive(Debug, Clone)]
pub struct NodeStatsRecorder {
    t_start: f64,
    t_end: f64,
    duration: f64,
    sum_force: Vec<f64>,
    max_force: Vec<f64>,
    time_max: Vec<f64>,
    contact_time: Vec<f64>,
    work: Vec<f64>,
    sum_distance: Vec<f64>,
    max_distance: Vec<f64>,
    /// Force-weighted sums of cos and sin of the contact angle.
    angle_cos: Vec<f64>,
    angle_sin: Vec<f64>,
    trib: Vec<f64>,
}

impl NodeStatsRecorder {
    pub fn new(mesh: &Mesh, t_start: f64, t_end: f64) -> NodeStatsRecorder {
        let n = mesh.len();
        NodeStatsRecorder {
            t_start,
            t_end,
            duration: 0.0,
            sum_force: vec![0.0; n],
            max_force: vec![0.0; n],
            time_max: vec![0.0; n],
            contact_time: vec![0.0; n],
            work: vec![0.0; n],
            sum_distance: vec![0.0; n],
            max_distance: vec![0.0; n],
            angle_cos: vec![0.0; n],
            angle_sin: vec![0.0; n],
            trib: mesh.nodes().iter().map(|p| p.tributary_length).collect(),
        }
    }

    /// Window length actually observed, s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    pub fn finish(&self, mesh: &Mesh) -> Vec<NodeStats> {
        let inv = if self.duration > 0.0 {
            1.0 / self.duration
        } else {
            0.0
        };
        mesh.nodes()
            .iter()
            .enumerate()
            .map(|(i, p)| NodeStats {
                node: i,
                x_m: p.x,
                body: p.body,
                mean_force_n_per_m: self.sum_force[i] * inv,
                max_force_n_per_m: self.max_force[i],
                time_of_max_s: self.time_max[i],
                contact_fraction: self.contact_time[i] * inv,
                contact_work_j: self.work[i],
                mean_side_load_n: self.sum_force[i] * inv * p.tributary_length,
                max_side_load_n: self.max_force[i] * p.tributary_length,
                mean_distance_m: self.sum_distance[i] * inv,
                max_distance_m: self.max_distance[i],
                mean_contact_angle_rad: (self.sum_force[i] > 0.0)
                    .then(|| self.angle_sin[i].atan2(self.angle_cos[i]).rem_euclid(TAU)),
            })
            .collect()
    }
}

impl StepObserver for NodeStatsRecorder {
    fn observe(&mut self, frame: &StepFrame<'_>) {
        if !in_window(frame.time, self.t_start, self.t_end) {
            return;
        }
        let dt = frame.dt;
        self.duration += dt;
        let rel = frame.time - self.t_start;
        for i in 0..self.sum_force.len() {
            let f = frame.force_per_length[i];
            self.sum_force[i] += f * dt;
            if f > self.max_force[i] {
                self.max_force[i] = f;
                self.time_max[i] = rel;
            }
            if frame.in_contact[i] {
                self.contact_time[i] += dt;
            }
            self.work[i] += f * self.trib[i] * frame.axial_velocity[i].abs() * dt;
            if f > 0.0 {
                let (sin, cos) = frame.angle_from_high_side[i].sin_cos();
                self.angle_cos[i] += f * dt * cos;
                self.angle_sin[i] += f * dt * sin;
            }
            let d = frame.distance_from_axis[i];
            self.sum_distance[i] += d * dt;
            if d > self.max_distance[i] {
                self.max_distance[i] = d;
            }
        }
    }
}

fn ser_body<S: serde::Serializer>(b: &ContactBody, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(b.as_str())
}

fn in_window(t: f64, a: f64, b: f64) -> bool {
    let eps = 1e-9 * (1.0 + b.abs());
    t > a + eps && t <= b + eps
}

/// The contact force of every node sampled at fixed times `t_start + k * interval`
/// (the first step ending at or after each sample time), for the depth-time map and the
/// standard deviation of the difference between models.
#[derive(Debug, Clone)]
pub struct ContactMapRecorder {
    t_start: f64,
    interval: f64,
    samples: usize,
    n: usize,
    next: usize,
    /// Row-major `[sample][node]`, N/m.
    pub force: Vec<f32>,
    /// Row-major `[sample][node]`, m.
    pub distance: Vec<f32>,
}

impl ContactMapRecorder {
    pub fn new(n_nodes: usize, t_start: f64, interval: f64, samples: usize) -> Self {
        ContactMapRecorder {
            t_start,
            interval,
            samples,
            n: n_nodes,
            next: 0,
            force: Vec::with_capacity(samples * n_nodes),
            distance: Vec::with_capacity(samples * n_nodes),
        }
    }

    /// Number of samples recorded.
    pub fn len(&self) -> usize {
        self.next
    }
    pub fn is_empty(&self) -> bool {
        self.next == 0
    }
    pub fn nodes(&self) -> usize {
        self.n
    }
    /// Sample times relative to the window start, s.
    pub fn times(&self) -> Vec<f64> {
        (0..self.next).map(|k| k as f64 * self.interval).collect()
    }
    pub fn interval(&self) -> f64 {
        self.interval
    }
}

impl StepObserver for ContactMapRecorder {
    fn observe(&mut self, frame: &StepFrame<'_>) {
        while self.next < self.samples {
            let ts = self.t_start + self.next as f64 * self.interval;
            if frame.time + 1e-9 * (1.0 + ts.abs()) < ts {
                break;
            }
            self.force
                .extend(frame.force_per_length.iter().map(|&v| v as f32));
            self.distance
                .extend(frame.distance_from_axis.iter().map(|&v| v as f32));
            self.next += 1;
        }
    }
}

/// The state of every node at one time (seed Figs. 6-9).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Snapshot {
    /// Requested time, s from the window start.
    pub requested_time_s: f64,
    /// Time of the step it was taken at, s from the window start.
    pub time_s: f64,
    pub polished_rod_position_m: f64,
    pub force_n_per_m: Vec<f64>,
    pub distance_m: Vec<f64>,
    pub in_contact: Vec<bool>,
    pub angle_from_high_side_rad: Vec<f64>,
    pub md_m: Vec<f64>,
}

/// Takes [`Snapshot`]s at given times (relative to `t_start`).
#[derive(Debug, Clone)]
pub struct SnapshotRecorder {
    t_start: f64,
    times: Vec<f64>,
    pub snapshots: Vec<Snapshot>,
}

impl SnapshotRecorder {
    pub fn new(t_start: f64, times: &[f64]) -> Self {
        let mut times = times.to_vec();
        times.sort_by(f64::total_cmp);
        SnapshotRecorder {
            t_start,
            times,
            snapshots: Vec::new(),
        }
    }
}

impl StepObserver for SnapshotRecorder {
    fn observe(&mut self, frame: &StepFrame<'_>) {
        while let Some(&t) = self.times.get(self.snapshots.len()) {
            let abs = self.t_start + t;
            if frame.time + 1e-9 * (1.0 + abs.abs()) < abs {
                break;
            }
            self.snapshots.push(Snapshot {
                requested_time_s: t,
                time_s: frame.time - self.t_start,
                polished_rod_position_m: frame.polished_rod_position,
                force_n_per_m: frame.force_per_length.to_vec(),
                distance_m: frame.distance_from_axis.to_vec(),
                in_contact: frame.in_contact.to_vec(),
                angle_from_high_side_rad: frame.angle_from_high_side.to_vec(),
                md_m: frame.md.to_vec(),
            });
        }
    }
}

/// Time series at one node (seed Figs. 10-13).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonitorSeries {
    /// Requested depth (rod coordinate), m.
    pub requested_x_m: f64,
    pub node: usize,
    pub x_m: f64,
    #[serde(serialize_with = "ser_body")]
    pub body: ContactBody,
    /// s from the window start.
    pub time_s: Vec<f64>,
    pub force_n_per_m: Vec<f64>,
    pub distance_m: Vec<f64>,
    pub u_m: Vec<f64>,
    pub w_m: Vec<f64>,
    pub in_contact: Vec<bool>,
}

/// Records [`MonitorSeries`] at given nodes every step of the window.
#[derive(Debug, Clone)]
pub struct MonitorRecorder {
    t_start: f64,
    t_end: f64,
    pub series: Vec<MonitorSeries>,
}

impl MonitorRecorder {
    pub fn new(mesh: &Mesh, t_start: f64, t_end: f64, depths: &[f64]) -> Self {
        let series = depths
            .iter()
            .map(|&x| {
                let node = mesh.nearest_node(x);
                let p = &mesh.nodes()[node];
                MonitorSeries {
                    requested_x_m: x,
                    node,
                    x_m: p.x,
                    body: p.body,
                    time_s: Vec::new(),
                    force_n_per_m: Vec::new(),
                    distance_m: Vec::new(),
                    u_m: Vec::new(),
                    w_m: Vec::new(),
                    in_contact: Vec::new(),
                }
            })
            .collect();
        MonitorRecorder {
            t_start,
            t_end,
            series,
        }
    }
}

impl StepObserver for MonitorRecorder {
    fn observe(&mut self, frame: &StepFrame<'_>) {
        if !in_window(frame.time, self.t_start, self.t_end) {
            return;
        }
        for s in &mut self.series {
            let i = s.node;
            s.time_s.push(frame.time - self.t_start);
            s.force_n_per_m.push(frame.force_per_length[i]);
            s.distance_m.push(frame.distance_from_axis[i]);
            s.u_m.push(frame.u[i]);
            s.w_m.push(frame.w[i]);
            s.in_contact.push(frame.in_contact[i]);
        }
    }
}

/// Table 1 of the seed: contact force over one cycle, all nodes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleTable {
    /// Mean over nodes and time, N/m.
    pub mean_force_n_per_m: f64,
    pub max_force_n_per_m: f64,
    /// Rod coordinate of the node with the largest force, m.
    pub max_x_m: f64,
    #[serde(serialize_with = "ser_body")]
    pub max_body: ContactBody,
    /// When, s from the cycle start.
    pub max_time_s: f64,
}

impl CycleTable {
    pub fn from_nodes(stats: &[NodeStats]) -> CycleTable {
        let n = stats.len().max(1) as f64;
        let mean = stats.iter().map(|s| s.mean_force_n_per_m).sum::<f64>() / n;
        let best = stats
            .iter()
            .max_by(|a, b| a.max_force_n_per_m.total_cmp(&b.max_force_n_per_m));
        CycleTable {
            mean_force_n_per_m: mean,
            max_force_n_per_m: best.map(|s| s.max_force_n_per_m).unwrap_or(0.0),
            max_x_m: best.map(|s| s.x_m).unwrap_or(0.0),
            max_body: best.map(|s| s.body).unwrap_or(ContactBody::Rod),
            max_time_s: best.map(|s| s.time_of_max_s).unwrap_or(0.0),
        }
    }
}

/// Tables 2 and 3 of the seed at one snapshot time, for one node kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SnapshotTable {
    pub time_s: f64,
    /// "coupling" or "rod" (rod-body nodes; guides are reported with couplings' peers apart).
    pub node_type: String,
    pub mean_force_n_per_m: f64,
    pub max_force_n_per_m: f64,
    pub max_x_m: f64,
    /// Nodes of this kind in contact.
    pub nodes_in_contact: usize,
    pub nodes: usize,
    /// Couplings (coupling table) or rods (rod table) in contact, 1-based, as ranges
    /// ("6, 8~11, ...").
    pub in_contact: String,
    /// The numbers themselves.
    pub in_contact_list: Vec<usize>,
}

impl SnapshotTable {
    /// Build the coupling and rod tables of one snapshot.
    pub fn from_snapshot(mesh: &Mesh, snap: &Snapshot) -> Vec<SnapshotTable> {
        let mut out = Vec::new();
        for body in [ContactBody::Coupling, ContactBody::Rod, ContactBody::Guide] {
            let idx = crate::mesh::nodes_of_body(mesh.nodes(), body);
            if idx.is_empty() {
                continue;
            }
            let mean = idx.iter().map(|&i| snap.force_n_per_m[i]).sum::<f64>() / idx.len() as f64;
            let best = idx
                .iter()
                .copied()
                .max_by(|&a, &b| snap.force_n_per_m[a].total_cmp(&snap.force_n_per_m[b]))
                .unwrap_or(0);
            let contact: Vec<usize> = idx
                .iter()
                .copied()
                .filter(|&i| snap.in_contact[i])
                .collect();
            let mut list: Vec<usize> = match body {
                ContactBody::Coupling => contact
                    .iter()
                    .filter_map(|&i| mesh.nodes()[i].coupling)
                    .collect(),
                _ => contact.iter().map(|&i| mesh.nodes()[i].rod).collect(),
            };
            list.sort_unstable();
            list.dedup();
            out.push(SnapshotTable {
                time_s: snap.requested_time_s,
                node_type: body.as_str().to_string(),
                mean_force_n_per_m: mean,
                max_force_n_per_m: snap.force_n_per_m[best],
                max_x_m: mesh.nodes()[best].x,
                nodes_in_contact: contact.len(),
                nodes: idx.len(),
                in_contact: format_ranges(&list),
                in_contact_list: list,
            });
        }
        out
    }
}

/// Table 4 of the seed: one node over the cycle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonitorTable {
    pub x_m: f64,
    pub node_type: String,
    pub mean_force_n_per_m: f64,
    pub max_force_n_per_m: f64,
    pub time_of_max_s: f64,
}

impl MonitorTable {
    pub fn from_series(s: &MonitorSeries) -> MonitorTable {
        let mut mean = 0.0;
        let mut total = 0.0;
        let mut best = (0.0, 0.0);
        let mut prev = 0.0;
        for (k, (&t, &f)) in s.time_s.iter().zip(&s.force_n_per_m).enumerate() {
            let dt = if k == 0 { t } else { t - prev };
            prev = t;
            mean += f * dt;
            total += dt;
            if f > best.0 {
                best = (f, t);
            }
        }
        MonitorTable {
            x_m: s.x_m,
            node_type: s.body.as_str().to_string(),
            mean_force_n_per_m: if total > 0.0 { mean / total } else { 0.0 },
            max_force_n_per_m: best.0,
            time_of_max_s: best.1,
        }
    }
}

/// Population standard deviation of `a - b` (the seed's "standard deviation of the
/// difference with model 1").
pub fn std_of_difference<A, B>(a: &[A], b: &[B]) -> f64
where
    A: Copy + Into<f64>,
    B: Copy + Into<f64>,
{
    let n = a.len().min(b.len());
    if n == 0 {
        return 0.0;
    }
    let d: Vec<f64> = (0..n).map(|i| a[i].into() - b[i].into()).collect();
    let mean = d.iter().sum::<f64>() / n as f64;
    (d.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n as f64).sqrt()
}

/// `[1, 2, 3, 5, 7, 8]` -> `"1~3, 5, 7, 8"` (the seed's Table 2 style; pairs are listed).
pub fn format_ranges(list: &[usize]) -> String {
    let mut out = Vec::new();
    let mut i = 0;
    while i < list.len() {
        let mut j = i;
        while j + 1 < list.len() && list[j + 1] == list[j] + 1 {
            j += 1;
        }
        if j >= i + 2 {
            out.push(format!("{}~{}", list[i], list[j]));
        } else {
            for v in &list[i..=j] {
                out.push(v.to_string());
            }
        }
        i = j + 1;
    }
    out.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_format_like_the_seed() {
        assert_eq!(format_ranges(&[6, 8, 9, 10, 11, 14, 15]), "6, 8~11, 14, 15");
        assert_eq!(format_ranges(&[]), "");
    }

    #[test]
    fn std_of_difference_ignores_a_constant_offset() {
        let a = [1.0, 2.0, 3.0];
        let b = [11.0, 12.0, 13.0];
        assert!(std_of_difference(&a, &b).abs() < 1e-12);
        let c = [1.0, 3.0];
        let d = [0.0, 0.0];
        assert!((std_of_difference(&c, &d) - 1.0).abs() < 1e-12);
    }
}

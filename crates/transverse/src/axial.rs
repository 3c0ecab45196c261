//! Axial loading on the transverse nodes: the effective axial force F(x, t) (eq. 9's
//! F_e_tau, tension positive) and the polished-rod motion u_s(t) that moves the string through
//! the curved hole (eq. 16).

use rodwear_longitudinal::AxialSnapshot;

use crate::mesh::Mesh;

/// The axial state at one instant, on the transverse nodes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NodalAxial {
    /// Time, s.
    pub time: f64,
    /// Polished-rod displacement u_s, m, positive down from the top of the stroke.
    pub polished_rod_position: f64,
    /// Polished-rod velocity, m/s, positive down.
    pub polished_rod_velocity: f64,
    /// Effective axial force at each node, N, tension positive.
    pub force: Vec<f64>,
    /// Axial velocity of each node, m/s, positive down (sliding speed against the tubing).
    pub axial_velocity: Vec<f64>,
}

impl NodalAxial {
    /// Zero loading on `n` nodes at time `time`.
    pub fn zeros(n: usize, time: f64) -> NodalAxial {
        NodalAxial {
            time,
            polished_rod_position: 0.0,
            polished_rod_velocity: 0.0,
            force: vec![0.0; n],
            axial_velocity: vec![0.0; n],
        }
    }

    /// The same force everywhere, the string at rest at polished-rod position `u_s`.
    pub fn uniform(n: usize, time: f64, u_s: f64, force: f64) -> NodalAxial {
        NodalAxial {
            time,
            polished_rod_position: u_s,
            polished_rod_velocity: 0.0,
            force: vec![force; n],
            axial_velocity: vec![0.0; n],
        }
    }

    /// Fill from a longitudinal snapshot, interpolating its effective force and axial velocity
    /// linearly from its grid (`snapshot.x`, rod coordinate) to the mesh nodes. No allocation
    /// once the vectors have the mesh's length.
    pub fn fill_from_snapshot(&mut self, snapshot: &AxialSnapshot, mesh: &Mesh) {
        let n = mesh.len();
        self.time = snapshot.time;
        self.polished_rod_position = snapshot.polished_rod_position;
        self.polished_rod_velocity = snapshot.polished_rod_velocity;
        self.force.resize(n, 0.0);
        self.axial_velocity.resize(n, 0.0);
        let xs = &snapshot.x;
        let fs = &snapshot.effective_force;
        let vs = &snapshot.velocity;
        let m = xs.len().min(fs.len());
        if m == 0 {
            self.force.fill(0.0);
            self.axial_velocity.fill(snapshot.polished_rod_velocity);
            return;
        }
        let mut j = 0usize;
        for (i, node) in mesh.nodes().iter().enumerate() {
            let x = node.x;
            while j + 2 < m && xs[j + 1] < x {
                j += 1;
            }
            let (f, v) = if m == 1 || x <= xs[0] {
                (
                    fs[0],
                    vs.first()
                        .copied()
                        .unwrap_or(snapshot.polished_rod_velocity),
                )
            } else if x >= xs[m - 1] {
                (
                    fs[m - 1],
                    vs.get(m - 1)
                        .copied()
                        .unwrap_or(snapshot.polished_rod_velocity),
                )
            } else {
                let span = xs[j + 1] - xs[j];
                let t = if span > 0.0 { (x - xs[j]) / span } else { 0.0 };
                let f = fs[j] + t * (fs[j + 1] - fs[j]);
                let v = match (vs.get(j), vs.get(j + 1)) {
                    (Some(a), Some(b)) => a + t * (b - a),
                    _ => snapshot.polished_rod_velocity,
                };
                (f, v)
            };
            self.force[i] = f;
            self.axial_velocity[i] = v;
        }
    }

    /// `self = a + theta (b - a)` (time, forces, velocities linear; u_s by cubic Hermite
    /// interpolation with the end velocities, so the borehole excitation of model 1 stays
    /// smooth inside a step).
    pub fn interpolate(&mut self, a: &NodalAxial, b: &NodalAxial, theta: f64) {
        let dt = b.time - a.time;
        self.time = a.time + theta * dt;
        self.polished_rod_position = hermite(
            a.polished_rod_position,
            a.polished_rod_velocity,
            b.polished_rod_position,
            b.polished_rod_velocity,
            dt,
            theta,
        );
        self.polished_rod_velocity =
            a.polished_rod_velocity + theta * (b.polished_rod_velocity - a.polished_rod_velocity);
        lerp_into(&mut self.force, &a.force, &b.force, theta);
        lerp_into(
            &mut self.axial_velocity,
            &a.axial_velocity,
            &b.axial_velocity,
            theta,
        );
    }

    /// Copy `other` into `self` without reallocating.
    pub fn copy_from(&mut self, other: &NodalAxial) {
        self.time = other.time;
        self.polished_rod_position = other.polished_rod_position;
        self.polished_rod_velocity = other.polished_rod_velocity;
        self.force.clone_from(&other.force);
        self.axial_velocity.clone_from(&other.axial_velocity);
    }
}

fn lerp_into(out: &mut Vec<f64>, a: &[f64], b: &[f64], t: f64) {
    out.resize(a.len(), 0.0);
    for ((o, &x), &y) in out.iter_mut().zip(a).zip(b) {
        *o = x + t * (y - x);
    }
}

/// Cubic Hermite interpolation of a position with end velocities over a step `dt`.
pub(crate) fn hermite(p0: f64, v0: f64, p1: f64, v1: f64, dt: f64, t: f64) -> f64 {
    let t2 = t * t;
    let t3 = t2 * t;
    (2.0 * t3 - 3.0 * t2 + 1.0) * p0
        + (t3 - 2.0 * t2 + t) * dt * v0
        + (-2.0 * t3 + 3.0 * t2) * p1
        + (t3 - t2) * dt * v1
}

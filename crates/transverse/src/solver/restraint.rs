//! The borehole restraint of section 3.4, applied after every step: the wellhead clamp
//! (eq. 21), the projection back onto the tubing wall with impacts (eqs. 23-28, errata 3, 4,
//! 7), and the contact force of the step (impulse released over the impact duration plus the
//! impulse of sustained contact).

use rodwear_well::ContactForceRule;

use super::TransverseSolver;
use crate::error::TransverseError;

/// Contact state of every node and the contact force of the last step.
#[derive(Debug, Clone)]
pub(super) struct Contact {
    pub(super) in_contact: Vec<bool>,
    /// On the wall and not rebounding (sustained contact, erratum 7).
    resting: Vec<bool>,
    impulse_left: Vec<f64>,
    impulse_rate: Vec<f64>,
    /// Radial momentum removed from a resting node by this step's projection, N s.
    resting_impulse: Vec<f64>,
    /// Contact force per tributary length over the last step, N/m.
    pub(super) force_pl: Vec<f64>,
    /// Contact angle from the high side, rad.
    pub(super) angle: Vec<f64>,
    /// Distance from the borehole axis, m.
    pub(super) distance: Vec<f64>,
    /// Impacts (arrivals above the threshold) so far.
    pub(super) impacts: u64,
}

impl Contact {
    pub(super) fn new(n: usize) -> Contact {
        Contact {
            in_contact: vec![false; n],
            resting: vec![false; n],
            impulse_left: vec![0.0; n],
            impulse_rate: vec![0.0; n],
            resting_impulse: vec![0.0; n],
            force_pl: vec![0.0; n],
            angle: vec![0.0; n],
            distance: vec![0.0; n],
            impacts: 0,
        }
    }

    /// No node in contact, no impulse pending, no impact counted.
    pub(super) fn reset(&mut self) {
        self.in_contact.fill(false);
        self.resting.fill(false);
        self.impulse_left.fill(0.0);
        self.impulse_rate.fill(0.0);
        self.resting_impulse.fill(0.0);
        self.force_pl.fill(0.0);
        self.angle.fill(0.0);
        self.distance.fill(0.0);
        self.impacts = 0;
    }
}

impl TransverseSolver {
    /// Wellhead clamp (eq. 21): nodes with s_w <= 0 at the current polished-rod position are
    /// held on the axis. Called at the start of a step.
    pub(super) fn clamp_wellhead(&mut self) {
        let ff = self.compute_first_free(self.axial_now.polished_rod_position);
        if ff != self.first_free {
            let n = self.n;
            for i in 0..ff {
                for k in 0..4 {
                    self.y[k * n + i] = 0.0;
                }
                self.contact.in_contact[i] = false;
                self.contact.resting[i] = false;
                self.contact.distance[i] = 0.0;
            }
            self.first_free = ff;
            self.rk.k1_valid = false;
        }
    }

    /// Index of the first node free to move with the polished rod at `u_s`.
    pub(super) fn compute_first_free(&self, u_s: f64) -> usize {
        if !self.problem.terms.moving_geometry {
            return 1;
        }
        let shift = self.params.stroke - u_s;
        self.problem
            .co
            .x
            .partition_point(|&x| x - shift <= 0.0)
            .max(1)
    }

    /// Put every node found beyond the wall back on it, with the impact or sustained-contact
    /// bookkeeping of [`TransverseSolver::step`]; detect divergence.
    // Indexes several parallel arrays per node: a range loop reads clearest.
    #[allow(clippy::needless_range_loop)]
    pub(super) fn restrain(&mut self, dt: f64) -> Result<(), TransverseError> {
        let n = self.n;
        let gamma = self.params.restitution;
        let ts = self.params.impact_duration;
        let t_window = ts.max(2.0 * dt);
        let floor = self.params.impact_speed_floor;
        let paper = self.params.contact_rule == ContactForceRule::Paper;
        let nodes = self.mesh.nodes();
        let k1 = &self.rk.k1;
        let contact = &mut self.contact;
        for i in self.first_free..n - 1 {
            let (u, w, vu, vw) = (
                self.y[i],
                self.y[n + i],
                self.y[2 * n + i],
                self.y[3 * n + i],
            );
            let c = nodes[i].clearance;
            let r = u.hypot(w);
            if !(r.is_finite() && vu.is_finite() && vw.is_finite()) {
                return Err(self.diverged(i, "non-finite displacement or velocity"));
            }
            if r > self.params.divergence_factor * c {
                return Err(self.diverged(i, "displacement far beyond the clearance"));
            }
            let vmax = self.params.divergence_speed;
            if vu * vu + vw * vw > vmax * vmax {
                return Err(self.diverged(i, "transverse speed beyond any physical value"));
            }
            contact.distance[i] = r;
            if r < c {
                contact.in_contact[i] = false;
                contact.resting[i] = false;
                continue;
            }
            let mut rebound = false;
            let (e1, e2) = (u / r, w / r);
            self.y[i] = c * e1;
            self.y[n + i] = c * e2;
            contact.distance[i] = c;
            let vr = vu * e1 + vw * e2;
            if vr > 0.0 {
                let m = nodes[i].mass;
                let (impulse, vr_new) = if paper {
                    contact.impacts += 1;
                    (m * (1.0 + gamma) * vr, -gamma * vr)
                } else {
                    let a_n = k1[2 * n + i] * e1 + k1[3 * n + i] * e2;
                    let v_th = a_n.max(0.0) * t_window + floor;
                    if vr > v_th {
                        contact.impacts += 1;
                        rebound = gamma > 0.0;
                        (m * (1.0 + gamma) * vr, -gamma * vr)
                    } else if !contact.in_contact[i] {
                        (m * vr, 0.0)
                    } else {
                        // Sustained contact: the radial momentum the projection removes is
                        // the impulse the wall gives in this step, less what the viscous
                        // damping took from the outward drift inside the step, which a node
                        // held on the wall never has (see `damping_free_factor`).
                        let x = self.params.damping * self.problem.co.inv_mpl[i] * dt;
                        contact.resting_impulse[i] = m * vr * damping_free_factor(x);
                        (0.0, 0.0)
                    }
                };
                let dv = vr_new - vr;
                self.y[2 * n + i] = vu + dv * e1;
                self.y[3 * n + i] = vw + dv * e2;
                if impulse > 0.0 {
                    contact.impulse_left[i] += impulse;
                    contact.impulse_rate[i] = contact.impulse_left[i] / ts;
                }
            }
            contact.in_contact[i] = true;
            contact.resting[i] = paper || !rebound;
        }
        Ok(())
    }

    /// The contact force per tributary length of the step just taken and the contact angle
    /// of the nodes on the wall, from the restrained end state (its right-hand side in
    /// `rk.k1`).
    #[allow(clippy::needless_range_loop)]
    pub(super) fn contact_forces(&mut self, dt: f64) {
        let n = self.n;
        let paper = self.params.contact_rule == ContactForceRule::Paper;
        let nodes = self.mesh.nodes();
        let k1 = &self.rk.k1;
        let s0 = &self.s0;
        let contact = &mut self.contact;
        for i in 0..n {
            let mut force = 0.0;
            if contact.impulse_left[i] > 0.0 {
                let released = (contact.impulse_rate[i] * dt).min(contact.impulse_left[i]);
                contact.impulse_left[i] -= released;
                if contact.impulse_left[i] <= 1e-300 {
                    contact.impulse_left[i] = 0.0;
                    contact.impulse_rate[i] = 0.0;
                }
                force += released / dt;
            }
            if contact.resting_impulse[i] > 0.0 {
                force += contact.resting_impulse[i] / dt;
                contact.resting_impulse[i] = 0.0;
            }
            if contact.in_contact[i] {
                let (u, w) = (self.y[i], self.y[n + i]);
                let c = nodes[i].clearance;
                let (e1, e2) = (u / c, w / c);
                if paper && contact.resting[i] {
                    // Eq. (29)-(30) as printed: F_n from the non-contact forces, added to the
                    // collision force (erratum 7: double counts).
                    let a_r = k1[2 * n + i] * e1 + k1[3 * n + i] * e2;
                    force += (nodes[i].mass * a_r).max(0.0);
                }
                let h1 = -s0.down1[i];
                let h2 = -s0.down2[i];
                let norm = h1.hypot(h2);
                let (h1, h2) = if norm > 1e-9 {
                    (h1 / norm, h2 / norm)
                } else {
                    (1.0, 0.0)
                };
                let ang = (h1 * e2 - h2 * e1).atan2(h1 * e1 + h2 * e2);
                contact.angle[i] = if ang < 0.0 {
                    ang + std::f64::consts::TAU
                } else {
                    ang
                };
            }
            contact.force_pl[i] = force / nodes[i].tributary_length;
        }
    }

    pub(super) fn diverged(&self, node: usize, what: &'static str) -> TransverseError {
        TransverseError::Diverged {
            node,
            x_m: self.problem.co.x[node],
            md_m: self.md[node],
            time_s: self.time,
            what,
        }
    }
}

/// A node resting on the wall starts each step with zero radial speed and drifts outward
/// under its (step-constant) radial load a until the restraint removes the speed it gained.
/// With the linear damping `-c v` of eq. (15) acting on that drift (c = mu L / m), the speed
/// at the end of the step is `v = a (1 - e^(-c dt)) / c`, so the load impulse the wall must
/// return is `m a dt = m v x / (1 - e^(-x))`, x = c dt. The damping of the drift is an
/// artefact of restraining after the step (the held node never moves radially); without
/// this factor the contact force reads `c dt / 2` low (2e-4 at mu = 0.5 N s/m2 and 2 ms,
/// 2 % at mu = 30).
#[inline]
fn damping_free_factor(x: f64) -> f64 {
    if x < 1e-4 {
        1.0 + 0.5 * x + x * x / 12.0
    } else {
        x / (1.0 - (-x).exp())
    }
}

//! The integrator of section 4 (eq. 31): classical RK4 with the axial loading interpolated
//! linearly over the step, the first stage reused from the end of the previous step (FSAL),
//! the stability limit of the automatic time step, and the sub-stepping of
//! [`TransverseSolver::advance`].

use super::problem::{Problem, Stage};
use super::TransverseSolver;
use crate::axial::{hermite, NodalAxial};
use crate::error::TransverseError;
use crate::observer::{StepFrame, StepObserver};

/// The stages of one RK4 step and its work space.
#[derive(Debug, Clone)]
pub(super) struct Rk4 {
    /// Right-hand side at the start of the step (and, after a step, at its restrained end).
    pub(super) k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    /// Stage state.
    ys: Vec<f64>,
    /// `k1` is the right-hand side of the current state and loading.
    pub(super) k1_valid: bool,
}

impl Rk4 {
    pub(super) fn new(len: usize) -> Rk4 {
        Rk4 {
            k1: vec![0.0; len],
            k2: vec![0.0; len],
            k3: vec![0.0; len],
            k4: vec![0.0; len],
            ys: vec![0.0; len],
            k1_valid: false,
        }
    }

    /// `y += dt/6 (k1 + 2 k2 + 2 k3 + k4)` with the stage inputs at the start (`s0`), middle
    /// (`sh`) and end (`s1`) of the step. `k1` is computed only if not valid already.
    pub(super) fn step(
        &mut self,
        problem: &mut Problem,
        [s0, sh, s1]: [&Stage; 3],
        first_free: usize,
        y: &mut [f64],
        dt: f64,
    ) {
        if !self.k1_valid {
            problem.rhs(s0, first_free, y, &mut self.k1);
        }
        let half = 0.5 * dt;
        axpy(&mut self.ys, y, half, &self.k1);
        problem.rhs(sh, first_free, &self.ys, &mut self.k2);
        axpy(&mut self.ys, y, half, &self.k2);
        problem.rhs(sh, first_free, &self.ys, &mut self.k3);
        axpy(&mut self.ys, y, dt, &self.k3);
        problem.rhs(s1, first_free, &self.ys, &mut self.k4);
        let sixth = dt / 6.0;
        for ((((y, a), b), c), d) in y
            .iter_mut()
            .zip(&self.k1)
            .zip(&self.k2)
            .zip(&self.k3)
            .zip(&self.k4)
        {
            *y += sixth * (a + 2.0 * (b + c) + d);
        }
    }
}

impl TransverseSolver {
    /// Largest stable RK4 step with axial forces up to `max_tension` N.
    ///
    /// The highest eigenfrequency of the discrete operator is bounded (Gershgorin, exact for
    /// the uniform stencil) by `omega_max^2 = EI/(rho A) (2/h)^4 + F/(rho A) (2/h)^2`, taken
    /// over the nodes with the rod-body mass per length and the shorter adjacent interval.
    /// RK4 is stable on the imaginary axis for |lambda dt| <= 2 sqrt 2 ~ 2.83, so
    /// `dt = safety * 2.8 / omega_max`.
    pub fn stable_time_step(&self, max_tension: f64) -> f64 {
        let h = self.mesh.intervals();
        let mpl = self.mesh.mass_per_length();
        let mut omega2: f64 = 0.0;
        for i in 0..self.n {
            let hmin = match i {
                0 => h[0],
                _ if i == self.n - 1 => h[i - 1],
                _ => h[i - 1].min(h[i]),
            };
            let q = 2.0 / hmin;
            let q2 = q * q;
            let f = if self.problem.terms.geometric_stiffness {
                max_tension.max(0.0)
            } else {
                0.0
            };
            let w2 = (self.problem.co.ei[i] * q2 * q2 + f * q2) / mpl[i];
            omega2 = omega2.max(w2);
        }
        self.params.safety * 2.8 / omega2.sqrt().max(1e-12)
    }

    /// [`Self::stable_time_step`], or an error naming the shortest mesh interval when that
    /// step is below `params.min_time_step` (or not finite), instead of a run that never ends.
    pub fn checked_time_step(&self, max_tension: f64) -> Result<f64, TransverseError> {
        let dt = self.stable_time_step(max_tension);
        if dt.is_finite() && dt >= self.params.min_time_step {
            return Ok(dt);
        }
        let h = self.mesh.intervals();
        let (i, &hmin) = h
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .unwrap_or((0, &0.0));
        Err(TransverseError::TimeStepTooSmall {
            dt_s: dt,
            min_s: self.params.min_time_step,
            x_m: self.problem.co.x.get(i).copied().unwrap_or(0.0),
            interval_m: hmin,
        })
    }

    /// Advance to `end.time`, sub-stepping with at most `max_dt` per step (loading interpolated
    /// linearly between the current loading and `end`), calling `observer` after each step.
    /// [`Self::advance_observed`] with a closure.
    pub fn advance(
        &mut self,
        end: &NodalAxial,
        max_dt: f64,
        observer: &mut dyn FnMut(&StepFrame<'_>),
    ) -> Result<(), TransverseError> {
        self.advance_observed(end, max_dt, observer)
    }

    /// Advance to `end.time`, sub-stepping with at most `max_dt` per step (loading interpolated
    /// linearly between the current loading and `end`); `observer` sees the state after every
    /// step ([`Self::frame`]).
    pub fn advance_observed<O: StepObserver + ?Sized>(
        &mut self,
        end: &NodalAxial,
        max_dt: f64,
        observer: &mut O,
    ) -> Result<(), TransverseError> {
        let span = end.time - self.time;
        if !(span > 0.0 && span.is_finite() && max_dt > 0.0) {
            return Err(TransverseError::BadStep {
                from_s: self.time,
                to_s: end.time,
            });
        }
        // Relative tolerance: a span that is a whole number of max_dt up to rounding (the
        // driver's `sample_dt / sub`, or times k * sample_dt) must not get an extra, shorter
        // step; alternating step lengths showed as a 10 % sawtooth in resting contact forces.
        let steps = (span / max_dt * (1.0 - 1e-9)).ceil().max(1.0) as usize;
        if steps == 1 {
            self.step(end)?;
            observer.observe(&self.frame());
            return Ok(());
        }
        let mut start = std::mem::take(&mut self.axial_sub[0]);
        let mut sub = std::mem::take(&mut self.axial_sub[1]);
        start.copy_from(&self.axial_now);
        let mut result = Ok(());
        for k in 1..=steps {
            if k == steps {
                sub.copy_from(end);
            } else {
                sub.interpolate(&start, end, k as f64 / steps as f64);
                // Keep the Hermite position but use the interpolated velocity at the node.
                sub.polished_rod_position = hermite(
                    start.polished_rod_position,
                    start.polished_rod_velocity,
                    end.polished_rod_position,
                    end.polished_rod_velocity,
                    span,
                    k as f64 / steps as f64,
                );
            }
            if let Err(e) = self.step(&sub) {
                result = Err(e);
                break;
            }
            observer.observe(&self.frame());
        }
        self.axial_sub = [start, sub];
        result
    }

    /// One RK4 step from the current time to `end.time` (eq. 31), then the borehole
    /// restraint (section 3.4, errata 3, 4, 7). The caller keeps the step below
    /// [`Self::stable_time_step`].
    ///
    /// Restraint, per node, after the step:
    /// - eq. (23): the node is on or beyond the wall when sqrt(u^2 + w^2) >= R - r_i;
    /// - eqs. (24)-(25) with atan2 (erratum 4): it is put back on the wall along its own
    ///   radial direction;
    /// - eqs. (26)-(27) with the physical rule (erratum 3): the radial velocity component is
    ///   reversed and scaled by gamma_s, the circumferential component is kept;
    /// - eq. (28): an impact carries the impulse m (1 + gamma_s) v_r, spread evenly over t_s;
    /// - erratum 7 (Physical rule): an arrival is an impact only if its radial speed exceeds
    ///   `v_th = a_n+ max(t_s, 2 dt) + v_floor`, where a_n+ is the outward radial acceleration
    ///   from the non-contact forces. Below it the impulse of the arrival is no larger than
    ///   what the steady load itself delivers in one impact duration (and than the drift one
    ///   step of that load builds up), so it cannot be told from resting contact: the node
    ///   stays on the wall (radial speed removed, no rebound). A first slow arrival carries
    ///   the impulse m v_r spread over t_s like an impact; while the node rests on the wall,
    ///   its contact force in a step is the radial momentum the projection removed in that
    ///   step, m v_r / dt (with the damping of the in-step drift added back, see
    ///   `damping_free_factor`; eq. 29: the wall supplies what the load and the centripetal term
    ///   m v_t^2 / c push outwards, measured rather than estimated, without the double count
    ///   of eq. 30). Every radial velocity the restraint removes is thus booked as contact
    ///   impulse, so over a periodic state the time-mean contact force equals the load the
    ///   wall carries exactly (momentum balance; tested with chattering couplings to 3e-5 in
    ///   crates/transverse/tests/contact_balance.rs).
    ///   The earlier estimate, F_n = m a_r + m v_t^2/c from the end-of-step accelerations,
    ///   is sampled only at steps that end on the wall, i.e. preferentially when the node is
    ///   being pushed outward, and read 13 % high on chattering coupled strings.
    /// - Paper rule: every step that ends on the wall is a collision (eq. 28), and F_n is added
    ///   (eq. 30, F_t = F_s + F_n), as the seed prints it.
    pub fn step(&mut self, end: &NodalAxial) -> Result<(), TransverseError> {
        let dt = end.time - self.time;
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(TransverseError::BadStep {
                from_s: self.time,
                to_s: end.time,
            });
        }
        if end.force.len() != self.n {
            return Err(TransverseError::AxialMismatch {
                expected: self.n,
                got: end.force.len(),
            });
        }
        self.clamp_wellhead();
        // Stage inputs: s0 is the current loading (already filled), sh the mid-step, s1 the end.
        let mut mid = std::mem::take(&mut self.axial_mid);
        mid.interpolate(&self.axial_now, end, 0.5);
        self.problem.fill_stage(&mut self.sh, &mid);
        self.axial_mid = mid;
        self.problem.fill_stage(&mut self.s1, end);

        let stages = [&self.s0, &self.sh, &self.s1];
        self.rk
            .step(&mut self.problem, stages, self.first_free, &mut self.y, dt);
        self.time = end.time;
        self.last_dt = dt;
        self.axial_now.copy_from(end);
        std::mem::swap(&mut self.s0, &mut self.s1);
        self.update_md(end.polished_rod_position);

        self.restrain(dt)?;

        // FSAL: the right-hand side at the restrained end state is the next step's first
        // stage, and gives the non-contact forces that sustained contact must balance.
        self.problem
            .rhs(&self.s0, self.first_free, &self.y, &mut self.rk.k1);
        self.rk.k1_valid = true;
        self.contact_forces(dt);
        Ok(())
    }
}

/// `out = y + h k`.
#[inline]
fn axpy(out: &mut [f64], y: &[f64], h: f64, k: &[f64]) {
    for ((o, &a), &b) in out.iter_mut().zip(y).zip(k) {
        *o = a + h * b;
    }
}

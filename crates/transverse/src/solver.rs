//! The transverse problem (right-hand side of eqs. 9 / 17 / 19 in the Bishop frame), the RK4
//! integrator of section 4 (eq. 31) and the borehole restraint of section 3.4 applied after
//! every step.
//!
//! State: one flat `Vec<f64>` `[u_0..u_{N-1} | w_0..w_{N-1} | v_u | v_w]` (u along m1, w along
//! m2). No allocation inside [`TransverseSolver::step`]; the stencil loops run over plain
//! slices so the compiler can vectorise them.

use rodwear_well::{ContactForceRule, TransverseModel, Well};

use crate::axial::{hermite, NodalAxial};
use crate::error::TransverseError;
use crate::geometry::{GeometrySample, GeometryTable};
use crate::mesh::Mesh;

/// Parameters of the transverse model and its restraint.
#[derive(Debug, Clone, PartialEq)]
pub struct TransverseParams {
    /// Which of the seed's three models.
    pub model: TransverseModel,
    /// Polished-rod stroke S, m (eq. 16).
    pub stroke: f64,
    /// Viscous damping mu of eq. (15), N s/m2.
    pub damping: f64,
    /// Collision recovery coefficient gamma_s (eq. 27).
    pub restitution: f64,
    /// Impact duration t_s of eq. (28), s.
    pub impact_duration: f64,
    /// How the contact force is formed (erratum 7).
    pub contact_rule: ContactForceRule,
    /// Fraction of the RK4 stability limit used by the automatic time step. Default 0.9.
    pub safety: f64,
    /// Smallest radial arrival speed counted as an impact, m/s (added to the load-based
    /// threshold, see [`TransverseSolver::step`]). Default 1 mm/s.
    pub impact_speed_floor: f64,
    /// A node found this many clearances from the axis in one step has diverged. Default 10.
    pub divergence_factor: f64,
    /// A transverse speed above this has diverged (the wall bounds real ones to well under
    /// 1 m/s; a blow-up kept inside the tubing by the restraint still shows here), m/s.
    /// Default 50 m/s.
    pub divergence_speed: f64,
    /// Smallest automatic time step accepted, s ([`TransverseSolver::checked_time_step`]).
    /// Default 10 us: the paper well's 0.5 m nodes give 3.3 ms, 0.03 m nodes about 10 us
    /// (a million steps per 10 s cycle); below it a run would effectively never finish, and
    /// the cause is a mesh interval far shorter than intended (a very short taper).
    pub min_time_step: f64,
}

impl TransverseParams {
    /// Parameters from a well's `[transverse]` settings and its stroke.
    pub fn from_well(well: &Well) -> TransverseParams {
        let t = &well.transverse;
        TransverseParams {
            model: t.model,
            stroke: well.unit.stroke,
            damping: t.damping,
            restitution: t.restitution,
            impact_duration: t.impact_duration,
            contact_rule: t.contact_rule,
            ..TransverseParams::default()
        }
    }

    fn validate(&self) -> Result<(), TransverseError> {
        let checks: [(&'static str, f64, bool, &'static str); 5] = [
            ("stroke", self.stroke, self.stroke >= 0.0, ">= 0 m"),
            ("damping", self.damping, self.damping >= 0.0, ">= 0 N*s/m2"),
            (
                "restitution",
                self.restitution,
                (0.0..=1.0).contains(&self.restitution),
                "in [0, 1]",
            ),
            (
                "impact_duration",
                self.impact_duration,
                self.impact_duration > 0.0,
                "> 0 s",
            ),
            (
                "safety",
                self.safety,
                self.safety > 0.0 && self.safety <= 1.0,
                "in (0, 1]",
            ),
        ];
        for (name, value, ok, expected) in checks {
            if !(ok && value.is_finite()) {
                return Err(TransverseError::BadParameter {
                    name,
                    value,
                    expected,
                });
            }
        }
        Ok(())
    }
}

impl Default for TransverseParams {
    fn default() -> Self {
        TransverseParams {
            model: TransverseModel::One,
            stroke: 0.0,
            damping: 0.5,
            restitution: 0.3,
            impact_duration: 1e-3,
            contact_rule: ContactForceRule::Physical,
            safety: 0.9,
            impact_speed_floor: 1e-3,
            divergence_factor: 10.0,
            divergence_speed: 50.0,
            min_time_step: 1e-5,
        }
    }
}

/// Geometry and axial force at one RK stage time.
#[derive(Debug, Clone)]
struct Stage {
    u_s: f64,
    force: Vec<f64>,
    /// Half-node forces (F_i + F_{i+1}) / 2.
    force_half: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    down1: Vec<f64>,
    down2: Vec<f64>,
    /// Fixed geometry (models 2, 3) already tabulated.
    geometry_ready: bool,
}

impl Stage {
    fn new(n: usize) -> Stage {
        Stage {
            u_s: 0.0,
            force: vec![0.0; n],
            force_half: vec![0.0; n.saturating_sub(1)],
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            down1: vec![0.0; n],
            down2: vec![0.0; n],
            geometry_ready: false,
        }
    }
}

/// Precomputed per-node coefficients.
#[derive(Debug, Clone)]
struct Coeffs {
    x: Vec<f64>,
    ei: Vec<f64>,
    /// Tributary length / mass, 1/(kg/m).
    inv_mpl: Vec<f64>,
    /// Buoyant weight per tributary length, N/m.
    weight_pl: Vec<f64>,
    /// Second-difference weights: u''_i = a_i u_{i-1} + b_i u_i + c_i u_{i+1}.
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    /// 2 / (h_{i-1} + h_i).
    alpha: Vec<f64>,
    inv_h: Vec<f64>,
}

/// Which terms of the seed's equations a model keeps.
#[derive(Debug, Clone, Copy)]
struct Terms {
    /// Geometry follows s_w(t) (eq. 16); otherwise fixed at s = x.
    moving_geometry: bool,
    /// EI k'' (and the torsion products that make it up in the Frenet form) kept.
    bending_of_hole: bool,
    /// (F u')' geometric stiffness kept.
    geometric_stiffness: bool,
}

impl Terms {
    fn of(model: TransverseModel) -> Terms {
        match model {
            TransverseModel::One => Terms {
                moving_geometry: true,
                bending_of_hole: true,
                geometric_stiffness: true,
            },
            TransverseModel::Two => Terms {
                moving_geometry: false,
                bending_of_hole: false,
                geometric_stiffness: true,
            },
            TransverseModel::Three => Terms {
                moving_geometry: false,
                bending_of_hole: false,
                geometric_stiffness: false,
            },
        }
    }
}

/// Read-only view of the state after a step: what observers (statistics, wear) see.
#[derive(Debug, Clone, Copy)]
pub struct StepFrame<'a> {
    /// Time at the end of the step, s.
    pub time: f64,
    /// Step length, s.
    pub dt: f64,
    /// Polished-rod position u_s at the end of the step, m.
    pub polished_rod_position: f64,
    /// Rod coordinate of each node, m.
    pub x: &'a [f64],
    /// MD of each node now, s_w = x - (S - u_s) (eq. 16), m.
    pub md: &'a [f64],
    /// Contact force per tributary length over the step, N/m (the seed's unit).
    pub force_per_length: &'a [f64],
    /// Contact angle from the high side, rad in [0, 2 pi) (meaningful where in contact).
    pub angle_from_high_side: &'a [f64],
    /// Whether the node is on the tubing wall at the end of the step.
    pub in_contact: &'a [bool],
    /// Distance of the node from the borehole axis, m.
    pub distance_from_axis: &'a [f64],
    /// Axial velocity of each node, m/s, positive down.
    pub axial_velocity: &'a [f64],
    /// Displacements along m1 and m2, m.
    pub u: &'a [f64],
    pub w: &'a [f64],
}

/// The transverse model of one rod string: state, coefficients and work space.
#[derive(Debug, Clone)]
pub struct TransverseSolver {
    mesh: Mesh,
    geometry: GeometryTable,
    params: TransverseParams,
    terms: Terms,
    co: Coeffs,
    n: usize,
    // State.
    time: f64,
    y: Vec<f64>,
    first_free: usize,
    axial_now: NodalAxial,
    axial_mid: NodalAxial,
    axial_sub: [NodalAxial; 2],
    static_force: Option<Vec<f64>>,
    // RK work space.
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    ys: Vec<f64>,
    mu: Vec<f64>,
    mw: Vec<f64>,
    s0: Stage,
    sh: Stage,
    s1: Stage,
    k1_valid: bool,
    // Contact.
    in_contact: Vec<bool>,
    /// On the wall and not rebounding (sustained contact, erratum 7).
    resting: Vec<bool>,
    impulse_left: Vec<f64>,
    impulse_rate: Vec<f64>,
    /// Radial momentum removed from a resting node by this step's projection, N s.
    resting_impulse: Vec<f64>,
    force_pl: Vec<f64>,
    angle: Vec<f64>,
    md: Vec<f64>,
    distance: Vec<f64>,
    impacts: u64,
    last_dt: f64,
}

impl TransverseSolver {
    /// Build the model on `mesh` in the hole described by `geometry`, at rest on the
    /// borehole axis (eq. 22) with the axial loading `initial` (whose time is the start time).
    pub fn new(
        mesh: Mesh,
        geometry: GeometryTable,
        params: TransverseParams,
        initial: &NodalAxial,
    ) -> Result<TransverseSolver, TransverseError> {
        params.validate()?;
        let n = mesh.len();
        if n < 3 {
            return Err(TransverseError::EmptyString {
                taper: 0,
                length_m: mesh.length(),
            });
        }
        if initial.force.len() != n {
            return Err(TransverseError::AxialMismatch {
                expected: n,
                got: initial.force.len(),
            });
        }
        let h = mesh.intervals();
        let nodes = mesh.nodes();
        let mut a = vec![0.0; n];
        let mut b = vec![0.0; n];
        let mut c = vec![0.0; n];
        let mut alpha = vec![0.0; n];
        for i in 0..n {
            // Mirror ghosts at both ends (clamped: u_{-1} = u_1, u_N = u_{N-2}); the weights
            // at the end nodes act on the mirrored neighbour.
            let (hm, hp) = if i == 0 {
                (h[0], h[0])
            } else if i == n - 1 {
                (h[n - 2], h[n - 2])
            } else {
                (h[i - 1], h[i])
            };
            a[i] = 2.0 / (hm * (hm + hp));
            b[i] = -2.0 / (hm * hp);
            c[i] = 2.0 / (hp * (hm + hp));
            alpha[i] = 2.0 / (hm + hp);
        }
        let co = Coeffs {
            x: nodes.iter().map(|p| p.x).collect(),
            ei: nodes.iter().map(|p| p.bending_stiffness).collect(),
            inv_mpl: nodes
                .iter()
                .map(|p| p.tributary_length / p.mass.max(f64::MIN_POSITIVE))
                .collect(),
            weight_pl: nodes
                .iter()
                .map(|p| p.buoyant_weight / p.tributary_length.max(f64::MIN_POSITIVE))
                .collect(),
            a,
            b,
            c,
            alpha,
            inv_h: h.iter().map(|v| 1.0 / v).collect(),
        };
        let terms = Terms::of(params.model);
        let mut solver = TransverseSolver {
            geometry,
            terms,
            co,
            n,
            time: initial.time,
            y: vec![0.0; 4 * n],
            first_free: 1,
            axial_now: initial.clone(),
            axial_mid: initial.clone(),
            axial_sub: [initial.clone(), initial.clone()],
            static_force: None,
            k1: vec![0.0; 4 * n],
            k2: vec![0.0; 4 * n],
            k3: vec![0.0; 4 * n],
            k4: vec![0.0; 4 * n],
            ys: vec![0.0; 4 * n],
            mu: vec![0.0; n],
            mw: vec![0.0; n],
            s0: Stage::new(n),
            sh: Stage::new(n),
            s1: Stage::new(n),
            k1_valid: false,
            in_contact: vec![false; n],
            resting: vec![false; n],
            impulse_left: vec![0.0; n],
            impulse_rate: vec![0.0; n],
            resting_impulse: vec![0.0; n],
            force_pl: vec![0.0; n],
            angle: vec![0.0; n],
            md: vec![0.0; n],
            distance: vec![0.0; n],
            impacts: 0,
            last_dt: 0.0,
            mesh,
            params,
        };
        solver.reset(initial);
        Ok(solver)
    }

    /// Model 3 (eq. 19): the time-independent axial force to use instead of the live one.
    /// The sim driver passes the cycle-mean effective force.
    pub fn set_static_force(&mut self, force: Vec<f64>) -> Result<(), TransverseError> {
        if force.len() != self.n {
            return Err(TransverseError::AxialMismatch {
                expected: self.n,
                got: force.len(),
            });
        }
        self.static_force = Some(force);
        self.k1_valid = false;
        let init = self.axial_now.clone();
        self.fill_stage(StageSlot::Start, &init);
        Ok(())
    }

    /// Back to rest on the borehole axis (eq. 22) with loading `initial`.
    pub fn reset(&mut self, initial: &NodalAxial) {
        self.y.fill(0.0);
        self.time = initial.time;
        self.axial_now.copy_from(initial);
        self.in_contact.fill(false);
        self.resting.fill(false);
        self.impulse_left.fill(0.0);
        self.impulse_rate.fill(0.0);
        self.resting_impulse.fill(0.0);
        self.force_pl.fill(0.0);
        self.angle.fill(0.0);
        self.distance.fill(0.0);
        self.impacts = 0;
        self.k1_valid = false;
        self.fill_stage(StageSlot::Start, initial);
        self.first_free = self.compute_first_free(initial.polished_rod_position);
        self.update_md(initial.polished_rod_position);
    }

    /// Set displacements and velocities (tests, restarts). Slices have one value per node.
    pub fn set_state(&mut self, u: &[f64], w: &[f64], vu: &[f64], vw: &[f64]) {
        let n = self.n;
        for (k, src) in [u, w, vu, vw].into_iter().enumerate() {
            for (dst, &v) in self.y[k * n..(k + 1) * n].iter_mut().zip(src) {
                *dst = v;
            }
        }
        self.k1_valid = false;
    }

    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }
    pub fn params(&self) -> &TransverseParams {
        &self.params
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Displacement along m1, m.
    pub fn u(&self) -> &[f64] {
        &self.y[..self.n]
    }
    /// Displacement along m2, m.
    pub fn w(&self) -> &[f64] {
        &self.y[self.n..2 * self.n]
    }
    pub fn velocity_u(&self) -> &[f64] {
        &self.y[2 * self.n..3 * self.n]
    }
    pub fn velocity_w(&self) -> &[f64] {
        &self.y[3 * self.n..]
    }
    /// Number of impacts (arrivals above the threshold) so far.
    pub fn impacts(&self) -> u64 {
        self.impacts
    }
    /// Index of the first node free to move (nodes above it are held by the wellhead clamp).
    pub fn first_free_node(&self) -> usize {
        self.first_free
    }

    /// The state after the last step.
    pub fn frame(&self) -> StepFrame<'_> {
        StepFrame {
            time: self.time,
            dt: self.last_dt,
            polished_rod_position: self.axial_now.polished_rod_position,
            x: &self.co.x,
            md: &self.md,
            force_per_length: &self.force_pl,
            angle_from_high_side: &self.angle,
            in_contact: &self.in_contact,
            distance_from_axis: &self.distance,
            axial_velocity: &self.axial_now.axial_velocity,
            u: &self.y[..self.n],
            w: &self.y[self.n..2 * self.n],
        }
    }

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
            let f = if self.terms.geometric_stiffness {
                max_tension.max(0.0)
            } else {
                0.0
            };
            let w2 = (self.co.ei[i] * q2 * q2 + f * q2) / mpl[i];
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
            x_m: self.co.x.get(i).copied().unwrap_or(0.0),
            interval_m: hmin,
        })
    }

    /// Advance to `end.time`, sub-stepping with at most `max_dt` per step (loading interpolated
    /// linearly between the current loading and `end`), calling `observer` after each step.
    pub fn advance(
        &mut self,
        end: &NodalAxial,
        max_dt: f64,
        observer: &mut dyn FnMut(&StepFrame<'_>),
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
            observer(&self.frame());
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
            observer(&self.frame());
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
    ///   wall carries exactly (momentum balance; tested with chattering couplings to 2e-4).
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
        // Wellhead clamp (eq. 21): nodes with s_w <= 0 are held on the axis.
        let ff = self.compute_first_free(self.axial_now.polished_rod_position);
        if ff != self.first_free {
            let n = self.n;
            for i in 0..ff {
                for k in 0..4 {
                    self.y[k * n + i] = 0.0;
                }
                self.in_contact[i] = false;
                self.resting[i] = false;
                self.distance[i] = 0.0;
            }
            self.first_free = ff;
            self.k1_valid = false;
        }
        // Stage inputs: s0 is the current loading (already filled), sh the mid-step, s1 the end.
        let mut mid = std::mem::take(&mut self.axial_mid);
        mid.interpolate(&self.axial_now, end, 0.5);
        self.fill_stage(StageSlot::Half, &mid);
        self.axial_mid = mid;
        self.fill_stage(StageSlot::End, end);

        if !self.k1_valid {
            rhs(
                &self.co,
                self.terms,
                self.params.damping,
                &self.s0,
                self.first_free,
                &self.y,
                &mut self.k1,
                &mut self.mu,
                &mut self.mw,
            );
        }
        let half = 0.5 * dt;
        axpy(&mut self.ys, &self.y, half, &self.k1);
        rhs(
            &self.co,
            self.terms,
            self.params.damping,
            &self.sh,
            self.first_free,
            &self.ys,
            &mut self.k2,
            &mut self.mu,
            &mut self.mw,
        );
        axpy(&mut self.ys, &self.y, half, &self.k2);
        rhs(
            &self.co,
            self.terms,
            self.params.damping,
            &self.sh,
            self.first_free,
            &self.ys,
            &mut self.k3,
            &mut self.mu,
            &mut self.mw,
        );
        axpy(&mut self.ys, &self.y, dt, &self.k3);
        rhs(
            &self.co,
            self.terms,
            self.params.damping,
            &self.s1,
            self.first_free,
            &self.ys,
            &mut self.k4,
            &mut self.mu,
            &mut self.mw,
        );
        let sixth = dt / 6.0;
        for ((((y, a), b), c), d) in self
            .y
            .iter_mut()
            .zip(&self.k1)
            .zip(&self.k2)
            .zip(&self.k3)
            .zip(&self.k4)
        {
            *y += sixth * (a + 2.0 * (b + c) + d);
        }
        self.time = end.time;
        self.last_dt = dt;
        self.axial_now.copy_from(end);
        std::mem::swap(&mut self.s0, &mut self.s1);
        self.update_md(end.polished_rod_position);

        self.restrain(dt)?;

        // FSAL: the right-hand side at the restrained end state is the next step's first
        // stage, and gives the non-contact forces that sustained contact must balance.
        rhs(
            &self.co,
            self.terms,
            self.params.damping,
            &self.s0,
            self.first_free,
            &self.y,
            &mut self.k1,
            &mut self.mu,
            &mut self.mw,
        );
        self.k1_valid = true;
        self.contact_forces(dt);
        Ok(())
    }

    fn compute_first_free(&self, u_s: f64) -> usize {
        if !self.terms.moving_geometry {
            return 1;
        }
        let shift = self.params.stroke - u_s;
        self.co.x.partition_point(|&x| x - shift <= 0.0).max(1)
    }

    fn update_md(&mut self, u_s: f64) {
        let shift = self.params.stroke - u_s;
        for (md, &x) in self.md.iter_mut().zip(&self.co.x) {
            *md = x - shift;
        }
    }

    fn fill_stage(&mut self, slot: StageSlot, axial: &NodalAxial) {
        let stage = match slot {
            StageSlot::Start => &mut self.s0,
            StageSlot::Half => &mut self.sh,
            StageSlot::End => &mut self.s1,
        };
        stage.u_s = axial.polished_rod_position;
        match &self.static_force {
            Some(f) => stage.force.copy_from_slice(f),
            None => stage.force.copy_from_slice(&axial.force),
        }
        for (i, fh) in stage.force_half.iter_mut().enumerate() {
            *fh = 0.5 * (stage.force[i] + stage.force[i + 1]);
        }
        let shift = if self.terms.moving_geometry {
            self.params.stroke - axial.polished_rod_position
        } else {
            0.0
        };
        if !self.terms.moving_geometry && stage.geometry_ready {
            return;
        }
        stage.geometry_ready = !self.terms.moving_geometry;
        for i in 0..self.n {
            let g: GeometrySample = self.geometry.at(self.co.x[i] - shift);
            stage.k1[i] = g.k1;
            stage.k2[i] = g.k2;
            stage.down1[i] = g.down1;
            stage.down2[i] = g.down2;
        }
    }

    // Indexes several parallel arrays per node: a range loop reads clearest.
    #[allow(clippy::needless_range_loop)]
    fn restrain(&mut self, dt: f64) -> Result<(), TransverseError> {
        let n = self.n;
        let gamma = self.params.restitution;
        let ts = self.params.impact_duration;
        let t_window = ts.max(2.0 * dt);
        let floor = self.params.impact_speed_floor;
        let paper = self.params.contact_rule == ContactForceRule::Paper;
        let nodes = self.mesh.nodes();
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
            self.distance[i] = r;
            if r < c {
                self.in_contact[i] = false;
                self.resting[i] = false;
                continue;
            }
            let mut rebound = false;
            let (e1, e2) = (u / r, w / r);
            self.y[i] = c * e1;
            self.y[n + i] = c * e2;
            self.distance[i] = c;
            let vr = vu * e1 + vw * e2;
            if vr > 0.0 {
                let m = nodes[i].mass;
                let (impulse, vr_new) = if paper {
                    self.impacts += 1;
                    (m * (1.0 + gamma) * vr, -gamma * vr)
                } else {
                    let a_n = self.k1[2 * n + i] * e1 + self.k1[3 * n + i] * e2;
                    let v_th = a_n.max(0.0) * t_window + floor;
                    if vr > v_th {
                        self.impacts += 1;
                        rebound = gamma > 0.0;
                        (m * (1.0 + gamma) * vr, -gamma * vr)
                    } else if !self.in_contact[i] {
                        (m * vr, 0.0)
                    } else {
                        // Sustained contact: the radial momentum the projection removes is
                        // the impulse the wall gives in this step, less what the viscous
                        // damping took from the outward drift inside the step, which a node
                        // held on the wall never has (see `damping_free_factor`).
                        let x = self.params.damping * self.co.inv_mpl[i] * dt;
                        self.resting_impulse[i] = m * vr * damping_free_factor(x);
                        (0.0, 0.0)
                    }
                };
                let dv = vr_new - vr;
                self.y[2 * n + i] = vu + dv * e1;
                self.y[3 * n + i] = vw + dv * e2;
                if impulse > 0.0 {
                    self.impulse_left[i] += impulse;
                    self.impulse_rate[i] = self.impulse_left[i] / ts;
                }
            }
            self.in_contact[i] = true;
            self.resting[i] = paper || !rebound;
        }
        Ok(())
    }

    #[allow(clippy::needless_range_loop)]
    fn contact_forces(&mut self, dt: f64) {
        let n = self.n;
        let paper = self.params.contact_rule == ContactForceRule::Paper;
        let nodes = self.mesh.nodes();
        for i in 0..n {
            let mut force = 0.0;
            if self.impulse_left[i] > 0.0 {
                let released = (self.impulse_rate[i] * dt).min(self.impulse_left[i]);
                self.impulse_left[i] -= released;
                if self.impulse_left[i] <= 1e-300 {
                    self.impulse_left[i] = 0.0;
                    self.impulse_rate[i] = 0.0;
                }
                force += released / dt;
            }
            if self.resting_impulse[i] > 0.0 {
                force += self.resting_impulse[i] / dt;
                self.resting_impulse[i] = 0.0;
            }
            if self.in_contact[i] {
                let (u, w) = (self.y[i], self.y[n + i]);
                let c = nodes[i].clearance;
                let (e1, e2) = (u / c, w / c);
                if paper && self.resting[i] {
                    // Eq. (29)-(30) as printed: F_n from the non-contact forces, added to the
                    // collision force (erratum 7: double counts).
                    let a_r = self.k1[2 * n + i] * e1 + self.k1[3 * n + i] * e2;
                    force += (nodes[i].mass * a_r).max(0.0);
                }
                let h1 = -self.s0.down1[i];
                let h2 = -self.s0.down2[i];
                let norm = h1.hypot(h2);
                let (h1, h2) = if norm > 1e-9 {
                    (h1 / norm, h2 / norm)
                } else {
                    (1.0, 0.0)
                };
                let ang = (h1 * e2 - h2 * e1).atan2(h1 * e1 + h2 * e2);
                self.angle[i] = if ang < 0.0 {
                    ang + std::f64::consts::TAU
                } else {
                    ang
                };
            }
            self.force_pl[i] = force / nodes[i].tributary_length;
        }
    }

    fn diverged(&self, node: usize, what: &'static str) -> TransverseError {
        TransverseError::Diverged {
            node,
            x_m: self.co.x[node],
            md_m: self.md[node],
            time_s: self.time,
            what,
        }
    }

    /// Discrete mechanical energy (kinetic + bending + geometric-stiffness potential) of the
    /// current state with the current axial force, J. Conserved by the semi-discrete equations
    /// without damping, contact, gravity and hole curvature (the operator is symmetric in the
    /// tributary-length inner product).
    pub fn discrete_energy(&self) -> f64 {
        let n = self.n;
        let nodes = self.mesh.nodes();
        let h = self.mesh.intervals();
        let f = &self.s0.force;
        let mut e = 0.0;
        for k in 0..2 {
            let u = &self.y[k * n..(k + 1) * n];
            let v = &self.y[(2 + k) * n..(3 + k) * n];
            for i in 0..n {
                e += 0.5 * nodes[i].mass * v[i] * v[i];
                let um = if i == 0 { u[1] } else { u[i - 1] };
                let up = if i == n - 1 { u[n - 2] } else { u[i + 1] };
                let curv = self.co.a[i] * um + self.co.b[i] * u[i] + self.co.c[i] * up;
                e += 0.5 * nodes[i].tributary_length * self.co.ei[i] * curv * curv;
            }
            if self.terms.geometric_stiffness {
                for i in 0..n - 1 {
                    let slope = (u[i + 1] - u[i]) / h[i];
                    e += 0.5 * 0.5 * (f[i] + f[i + 1]) * h[i] * slope * slope;
                }
            }
        }
        e
    }

    /// The right-hand side (accelerations of the free nodes) at the current state, without
    /// contact (tests: compare with analytic operators).
    pub fn accelerations(&mut self) -> (Vec<f64>, Vec<f64>) {
        let mut out = vec![0.0; 4 * self.n];
        rhs(
            &self.co,
            self.terms,
            self.params.damping,
            &self.s0,
            self.first_free,
            &self.y,
            &mut out,
            &mut self.mu,
            &mut self.mw,
        );
        let n = self.n;
        (out[2 * n..3 * n].to_vec(), out[3 * n..].to_vec())
    }
}

#[derive(Debug, Clone, Copy)]
enum StageSlot {
    Start,
    Half,
    End,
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

/// `out = y + h k`.
#[inline]
fn axpy(out: &mut [f64], y: &[f64], h: f64, k: &[f64]) {
    for ((o, &a), &b) in out.iter_mut().zip(y).zip(k) {
        *o = a + h * b;
    }
}

/// The right-hand side of eq. (31) in the Bishop frame (see the crate docs for the
/// derivation): for each free node,
///
/// rho A u_tt = F k1 + (F u')' - (EI (u'' + k1))'' - mu u_t + (rho - rho_l) g A (m1 . down)
///
/// and the same for w with k2, m2. Models 2 and 3 drop the EI k terms (eqs. 18, 20), model 3
/// also the (F u')' term (eq. 20) and uses a static F. Lumped masses (coupling excess mass)
/// enter through `inv_mpl` (tributary length / node mass).
#[allow(clippy::too_many_arguments)]
fn rhs(
    co: &Coeffs,
    terms: Terms,
    damping: f64,
    st: &Stage,
    first_free: usize,
    y: &[f64],
    dy: &mut [f64],
    mu: &mut [f64],
    mw: &mut [f64],
) {
    let n = co.x.len();
    let (u, rest) = y.split_at(n);
    let (w, rest) = rest.split_at(n);
    let (vu, vw) = rest.split_at(n);
    let (du, rest) = dy.split_at_mut(n);
    let (dw, rest) = rest.split_at_mut(n);
    let (dvu, dvw) = rest.split_at_mut(n);
    du.copy_from_slice(vu);
    dw.copy_from_slice(vw);
    let kf = if terms.bending_of_hole { 1.0 } else { 0.0 };
    // Bending moments M = EI (u'' + k1) at every node (mirror ghosts at the ends).
    mu[0] = co.ei[0] * ((co.a[0] + co.c[0]) * u[1] + co.b[0] * u[0] + kf * st.k1[0]);
    mw[0] = co.ei[0] * ((co.a[0] + co.c[0]) * w[1] + co.b[0] * w[0] + kf * st.k2[0]);
    for i in 1..n - 1 {
        let cu = co.a[i] * u[i - 1] + co.b[i] * u[i] + co.c[i] * u[i + 1];
        let cw = co.a[i] * w[i - 1] + co.b[i] * w[i] + co.c[i] * w[i + 1];
        mu[i] = co.ei[i] * (cu + kf * st.k1[i]);
        mw[i] = co.ei[i] * (cw + kf * st.k2[i]);
    }
    let l = n - 1;
    mu[l] = co.ei[l] * ((co.a[l] + co.c[l]) * u[l - 1] + co.b[l] * u[l] + kf * st.k1[l]);
    mw[l] = co.ei[l] * ((co.a[l] + co.c[l]) * w[l - 1] + co.b[l] * w[l] + kf * st.k2[l]);

    let gs = if terms.geometric_stiffness { 1.0 } else { 0.0 };
    for i in 0..first_free.min(n) {
        dvu[i] = 0.0;
        dvw[i] = 0.0;
        du[i] = 0.0;
        dw[i] = 0.0;
    }
    for i in first_free.max(1)..n - 1 {
        let bend_u = co.a[i] * mu[i - 1] + co.b[i] * mu[i] + co.c[i] * mu[i + 1];
        let bend_w = co.a[i] * mw[i - 1] + co.b[i] * mw[i] + co.c[i] * mw[i + 1];
        let fp = st.force_half[i] * co.inv_h[i];
        let fm = st.force_half[i - 1] * co.inv_h[i - 1];
        let geo_u = co.alpha[i] * (fp * (u[i + 1] - u[i]) - fm * (u[i] - u[i - 1]));
        let geo_w = co.alpha[i] * (fp * (w[i + 1] - w[i]) - fm * (w[i] - w[i - 1]));
        let f = st.force[i];
        let fu =
            f * st.k1[i] + gs * geo_u - bend_u - damping * vu[i] + co.weight_pl[i] * st.down1[i];
        let fw =
            f * st.k2[i] + gs * geo_w - bend_w - damping * vw[i] + co.weight_pl[i] * st.down2[i];
        dvu[i] = fu * co.inv_mpl[i];
        dvw[i] = fw * co.inv_mpl[i];
    }
    dvu[l] = 0.0;
    dvw[l] = 0.0;
    du[l] = 0.0;
    dw[l] = 0.0;
}

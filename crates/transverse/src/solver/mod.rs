//! The transverse solver of one rod string, in files by role:
//!
//! - `problem`: the right-hand side of eqs. (9) / (17) / (19) in the Bishop frame, its
//!   coefficients, the terms each model keeps and the stage inputs;
//! - `integrator`: RK4 (section 4, eq. 31), the stability limit and sub-stepping
//!   ([`TransverseSolver::step`], [`TransverseSolver::advance_observed`]);
//! - `restraint`: the borehole restraint of section 3.4 applied after every step (wellhead
//!   clamp, projection onto the wall, impacts, contact force);
//! - [`TransverseParams`] (`params`).
//!
//! State: one flat `Vec<f64>` `[u_0..u_{N-1} | w_0..w_{N-1} | v_u | v_w]` (u along m1, w along
//! m2). No allocation inside [`TransverseSolver::step`]; the stencil loops run over plain
//! slices so the compiler can vectorise them.

mod integrator;
mod params;
mod problem;
mod restraint;

pub use crate::observer::{StepFrame, StepObserver};
pub use params::TransverseParams;

use crate::axial::NodalAxial;
use crate::error::TransverseError;
use crate::geometry::GeometryTable;
use crate::mesh::Mesh;

use integrator::Rk4;
use problem::{Problem, Stage};
use restraint::Contact;

/// The transverse model of one rod string: state, coefficients and work space.
#[derive(Debug, Clone)]
pub struct TransverseSolver {
    mesh: Mesh,
    params: TransverseParams,
    problem: Problem,
    n: usize,
    // State.
    time: f64,
    y: Vec<f64>,
    first_free: usize,
    axial_now: NodalAxial,
    axial_mid: NodalAxial,
    axial_sub: [NodalAxial; 2],
    // Stage inputs at the start, middle and end of the step.
    s0: Stage,
    sh: Stage,
    s1: Stage,
    rk: Rk4,
    contact: Contact,
    /// MD of each node now, m.
    md: Vec<f64>,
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
        let problem = Problem::new(&mesh, geometry, params.model, params.damping, params.stroke);
        let mut solver = TransverseSolver {
            problem,
            n,
            time: initial.time,
            y: vec![0.0; 4 * n],
            first_free: 1,
            axial_now: initial.clone(),
            axial_mid: initial.clone(),
            axial_sub: [initial.clone(), initial.clone()],
            s0: Stage::new(n),
            sh: Stage::new(n),
            s1: Stage::new(n),
            rk: Rk4::new(4 * n),
            contact: Contact::new(n),
            md: vec![0.0; n],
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
        self.problem.static_force = Some(force);
        self.rk.k1_valid = false;
        self.problem.fill_stage(&mut self.s0, &self.axial_now);
        Ok(())
    }

    /// Back to rest on the borehole axis (eq. 22) with loading `initial`.
    pub fn reset(&mut self, initial: &NodalAxial) {
        self.y.fill(0.0);
        self.time = initial.time;
        self.axial_now.copy_from(initial);
        self.contact.reset();
        self.rk.k1_valid = false;
        self.problem.fill_stage(&mut self.s0, initial);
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
        self.rk.k1_valid = false;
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
        self.contact.impacts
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
            x: &self.problem.co.x,
            md: &self.md,
            force_per_length: &self.contact.force_pl,
            angle_from_high_side: &self.contact.angle,
            in_contact: &self.contact.in_contact,
            distance_from_axis: &self.contact.distance,
            axial_velocity: &self.axial_now.axial_velocity,
            u: &self.y[..self.n],
            w: &self.y[self.n..2 * self.n],
        }
    }

    /// MD of each node with the polished rod at `u_s`: s_w = x - (S - u_s) (eq. 16).
    fn update_md(&mut self, u_s: f64) {
        let shift = self.params.stroke - u_s;
        for (md, &x) in self.md.iter_mut().zip(&self.problem.co.x) {
            *md = x - shift;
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
        let co = &self.problem.co;
        let mut e = 0.0;
        for k in 0..2 {
            let u = &self.y[k * n..(k + 1) * n];
            let v = &self.y[(2 + k) * n..(3 + k) * n];
            for i in 0..n {
                e += 0.5 * nodes[i].mass * v[i] * v[i];
                let um = if i == 0 { u[1] } else { u[i - 1] };
                let up = if i == n - 1 { u[n - 2] } else { u[i + 1] };
                let curv = co.a[i] * um + co.b[i] * u[i] + co.c[i] * up;
                e += 0.5 * nodes[i].tributary_length * co.ei[i] * curv * curv;
            }
            if self.problem.terms.geometric_stiffness {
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
        self.problem
            .rhs(&self.s0, self.first_free, &self.y, &mut out);
        let n = self.n;
        (out[2 * n..3 * n].to_vec(), out[3 * n..].to_vec())
    }
}

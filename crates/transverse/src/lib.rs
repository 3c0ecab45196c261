//! rodwear-transverse: the seed paper's transverse vibration models 1, 2 and 3 of a sucker-rod
//! string in a curved borehole, solved by RK4 as the paper does (section 4, eq. 31), with the
//! tubing as a constraint the rod strikes and leans on (section 3.4).
//!
//! Layout (problem / integrator / driver apart):
//! - [`mesh`]: the string cut into nodes (couplings on nodes, lumped coupling mass, guides);
//! - [`geometry`]: the borehole as a fine MD table of Bishop curvature and gravity components;
//! - [`axial`]: the effective axial force and u_s(t) on the nodes (from the longitudinal
//!   model's [`rodwear_longitudinal::AxialSnapshot`]);
//! - [`solver`]: right-hand side (eqs. 9, 13, 14 / 17, 18 / 19, 20), RK4 and the restraint
//!   (eqs. 23-30 with errata 3, 4, 7);
//! - [`stats`]: observers and the statistics of the seed's Tables 1-4.
//!
//! The loop that feeds axial loading and observers lives in rodwear-sim.
//!
//! # The equations in the Bishop frame (erratum 5)
//!
//! The seed writes the rod axis as `r_C = r_A(s_w) + u n_A + w b_A` (eq. 4) in the Frenet
//! frame, which is undefined where the hole is straight (k = 0: the top of every well). We use
//! the rotation-minimising (Bishop) frame of the hole axis instead: tangent `t`, normals
//! `m1, m2` with
//!
//! ```text
//! t' = k1 m1 + k2 m2,   m1' = -k1 t,   m2' = -k2 t          (' = d/ds)
//! ```
//!
//! and write `r_C = r_A + u m1 + w m2`. Linearised in u, w (as the seed does), the rod
//! tangent is `t + u' m1 + w' m2` and its curvature vector `(k1 + u'') m1 + (k2 + w'') m2`,
//! so the bending moment is `M = EI t x [(k1 + u'') m1 + (k2 + w'') m2]` (eq. 12) and the
//! moment balance (eq. 11) gives the shear force `F_1 = F u' - (EI (u'' + k1))'` along m1
//! (eq. 13), likewise along m2. The force balance (eqs. 7-8), with `F_e = F t + F_1 m1 +
//! F_2 m2` and `(F_e)' = (F' - k1 F_1 - k2 F_2) t + (F k1 + F_1') m1 + (F k2 + F_2') m2`,
//! gives model 1:
//!
//! ```text
//! rho A u_tt = F k1 + (F u')' - (EI (u'' + k1))'' + f1
//! rho A w_tt = F k2 + (F w')' - (EI (w'' + k2))'' + f2
//! f_i = -mu u_i,t + (rho - rho_l) g A (m_i . down)                    (eq. 15, erratum 2)
//! ```
//!
//! No torsion appears: it is hidden in the turning of (k1, k2). With `k1 m1 + k2 m2 = k n`
//! and `n = cos(phi) m1 + sin(phi) m2`, `phi' = T`, the normal-plane part of `(k n)''` is
//! `(k'' - T^2 k) n + (2 T k' + T' k) b`: exactly the seed's `EI (k_A)_ss`, `-EI T^2 k` and
//! `EI (T' k + 2 T k')` terms of eqs. (13)-(14) (physics.md section 2). So the Bishop form
//! is the Frenet form rotated; the test `bishop_form_equals_the_frenet_form_on_a_helix_and_a
//! _planar_curve` checks it to 3e-9 on a helix (constant k, T) and a planar curve. For the
//! displacement terms the Bishop form is the exact linearisation; the seed's Frenet form keeps
//! `-T F w'`, `T F u'` and the `EI T` products of eq. (14) but drops the `T u`, `T w` terms
//! inside the first derivatives (`(F (u' - T w))'` ...), differences of order `T u` that vanish
//! in planar wells (T = 0), where both forms coincide.
//!
//! Models (section 3.1):
//! - **Model 1** (eqs. 9, 13, 14, 16): the geometry under rod point x is taken at
//!   `s_w = x - (S - u_s(t))` (eq. 16), looked up at every RK stage in the MD table;
//!   `(F u')'` and `EI k''` kept.
//! - **Model 2** (eqs. 17, 18): geometry fixed at s = x (the bottom-of-stroke position); eq.
//!   (18) drops the `EI k` terms of (13), so the bending term is `-(EI u'')''`.
//! - **Model 3** (eqs. 19, 20): no `(F u')'` geometric stiffness, no `EI k` terms, `F k` kept,
//!   and a time-independent axial force: the driver passes the cycle mean of the effective
//!   force ([`TransverseSolver::set_static_force`]), the static load the older literature
//!   (Lukasiewicz, Xu) assumes.
//!
//! Boundary and initial conditions (eqs. 21, 22): nodes at or above the wellhead (`s_w <= 0`,
//! model 1; only the top node for models 2 and 3) are held on the axis (sliding clamp: two
//! held nodes give zero slope), the pump node is clamped with a mirror ghost (`u_{N} =
//! u_{N-2}`, zero slope); the string starts at rest on the axis at the top of the stroke.
//!
//! # Discretisation
//!
//! Second differences on the (possibly non-uniform) node spacing,
//! `u''_i = 2/(h_{i-1}+h_i) [(u_{i+1}-u_i)/h_i - (u_i-u_{i-1})/h_{i-1}]`, applied twice:
//! `M_i = EI_i (u''_i + k1_i)`, bending force `-M''_i`; the geometric stiffness in flux form
//! with mid-interval forces. Weighted by the tributary lengths this operator is symmetric, so
//! the semi-discrete energy `sum m v^2/2 + L EI u''^2/2 + h F u'^2/2` is conserved exactly
//! (tested). Second order in space (tested: order 2.00 on clamped-clamped frequencies), RK4
//! fourth order in time (tested: 3.93-4.00). At a taper change the node takes the
//! length-weighted harmonic mean of the two EIs (so its moment is the continuous one) and the
//! stencils are non-uniform: a stepped clamped-clamped beam converges at order 2.00 to the
//! exact transfer-matrix frequency (tested). Node masses: rod body over the tributary length
//! plus the coupling's excess mass; buoyant weight likewise. The `EI k''` term is the second
//! difference of the nodal `EI k1`, consistent with the bending operator (no separate
//! trajectory derivative needed, and the rod exactly following the hole is an exact discrete
//! equilibrium of the bending terms).
//!
//! Axial force: the longitudinal model's effective force (tension positive) interpolated to
//! the nodes, linear in time within a step for the RK stages; u_s by cubic Hermite
//! interpolation with the end velocities (smooth borehole excitation for model 1).
//!
//! Time step ([`TransverseSolver::stable_time_step`]): `omega_max^2 = EI/(rho A) (2/h)^4 +
//! F_max/(rho A) (2/h)^2` (the Gershgorin bound, exact for the uniform stencil), and
//! `dt = 0.9 * 2.8 / omega_max` (RK4's stability interval on the imaginary axis is 2 sqrt 2).
//! For the paper well (0.5 m nodes, 68 kN peak tension) that is 3.3 ms.
//!
//! Convergence in dt (paper-example, model 1, 2 cycles, `--time-step`; measured): the mean
//! contact force is 16.926 / 16.932 / 16.932 / 16.935 / 16.937 N/m at 2.5 / 1.25 / 0.625 /
//! 0.3125 / 0.156 ms (within 0.07 %: the contact impulse is the momentum the restraint
//! removes, whatever the step), the largest per-coupling mean side load 591.8 / 597.2 /
//! 598.4 / 598.6 / 598.7 N (second order: differences 5.4, 1.2, 0.29, 0.07 N), and the peak
//! contact force 2192 / 2228 / 2235 / 2239 / 2242 N/m, converging from below at about first
//! order at small dt (a sustained coupling load; the restraint is a projection after each
//! RK step, a first-order splitting, and the step-mean force filters the ~100 Hz span
//! vibration riding on it at large dt). The peak is a step mean: an impact's impulse is
//! spread over t_s, so with dt > t_s a step reports impulse / dt, below the impulse / t_s
//! of eq. (28). Wear reads the step means (force x dt is the booked impulse either way).
//!
//! # Errata of the seed (physics.md section 3) and what this crate does
//!
//! 1. Eq. (3) torsion garbled: not used here; the Bishop components come from the smooth
//!    trajectory of rodwear-well, which has the corrected formula.
//! 2. Eq. (15) gravity sign: `+(rho - rho_l) g A (m_i . down)`; tested: a straight 30 degree
//!    section rests on the low side (180 degrees from the high side) with
//!    `(rho - rho_l) g A sin a` per metre (error 1e-14).
//! 3. Eqs. (26)-(27) collision: the RADIAL velocity is reversed and scaled by gamma_s, the
//!    circumferential kept (tested to 1e-14).
//! 4. Eqs. (24)-(25): the contact direction is the node's own radial direction (atan2 of
//!    (w, u)), defined everywhere except on the axis, where nothing touches.
//! 5. Frenet frame undefined at k = 0: Bishop frame (above).
//! 6. Smooth trajectory: rodwear-well's C2 trajectory; the table here interpolates it every
//!    5 cm.
//! 7. Eq. (30) double counts: impacts (arrivals faster than `a_n+ max(t_s, 2 dt) + 1 mm/s`)
//!    carry the impulse `m (1 + gamma_s) v_r` spread over t_s (eq. 28); slower arrivals and
//!    nodes resting on the wall are held there with the radial speed removed, and the
//!    radial momentum removed is the contact impulse: `m v_r` spread over t_s for a first
//!    arrival, `m v_r / dt` in the step for a node resting on the wall (eq. 29: what the
//!    non-contact forces and the centripetal term push outwards in that step). Every
//!    velocity the restraint removes is booked, so the time-mean contact force balances the
//!    carried load exactly in a periodic state (tests/contact_balance.rs: couplings
//!    chattering 8000 times a cycle while pumping, error 2e-4; the former estimate
//!    `F_n = m a_r + m v_t^2/c` from end-of-step accelerations read +13 %). This is
//!    [`rodwear_well::ContactForceRule::Physical`], the default and what the wear model reads. The literal eq. (30) (every step
//!    on the wall a collision, plus F_n) is `ContactForceRule::Paper`; on the inclined-section
//!    test it gives 2.00x the load.
//!
//! # Units
//!
//! SI inside: m, s, kg, N; contact force per node tributary length in N/m (the seed's unit);
//! side load per node in N.

pub mod axial;
pub mod error;
pub mod geometry;
pub mod mesh;
pub mod observer;
pub mod solver;
pub mod stats;

pub use axial::NodalAxial;
pub use error::TransverseError;
pub use geometry::{GeometrySample, GeometryTable};
pub use mesh::{Mesh, TransverseNode, GRAVITY};
pub use observer::{StepFrame, StepObserver};
pub use solver::{TransverseParams, TransverseSolver};

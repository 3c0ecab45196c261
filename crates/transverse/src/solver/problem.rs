//! The transverse problem: the right-hand side of eqs. (9) / (17) / (19) in the Bishop frame,
//! its per-node coefficients, the terms each model keeps, and the stage inputs (axial force
//! and hole geometry at one Runge-Kutta stage time).

use rodwear_well::TransverseModel;

use crate::axial::NodalAxial;
use crate::geometry::{GeometrySample, GeometryTable};
use crate::mesh::Mesh;

/// Geometry and axial force at one RK stage time.
#[derive(Debug, Clone)]
pub(super) struct Stage {
    pub(super) u_s: f64,
    pub(super) force: Vec<f64>,
    /// Half-node forces (F_i + F_{i+1}) / 2.
    pub(super) force_half: Vec<f64>,
    pub(super) k1: Vec<f64>,
    pub(super) k2: Vec<f64>,
    pub(super) down1: Vec<f64>,
    pub(super) down2: Vec<f64>,
    /// Fixed geometry (models 2, 3) already tabulated.
    geometry_ready: bool,
}

impl Stage {
    pub(super) fn new(n: usize) -> Stage {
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
pub(super) struct Coeffs {
    pub(super) x: Vec<f64>,
    pub(super) ei: Vec<f64>,
    /// Tributary length / mass, 1/(kg/m).
    pub(super) inv_mpl: Vec<f64>,
    /// Buoyant weight per tributary length, N/m.
    weight_pl: Vec<f64>,
    /// Second-difference weights: u''_i = a_i u_{i-1} + b_i u_i + c_i u_{i+1}.
    pub(super) a: Vec<f64>,
    pub(super) b: Vec<f64>,
    pub(super) c: Vec<f64>,
    /// 2 / (h_{i-1} + h_i).
    alpha: Vec<f64>,
    inv_h: Vec<f64>,
}

impl Coeffs {
    /// The coefficients of a mesh of at least 2 nodes.
    pub(super) fn new(mesh: &Mesh) -> Coeffs {
        let n = mesh.len();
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
        Coeffs {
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
        }
    }
}

/// Which terms of the seed's equations a model keeps.
#[derive(Debug, Clone, Copy)]
pub(super) struct Terms {
    /// Geometry follows s_w(t) (eq. 16); otherwise fixed at s = x.
    pub(super) moving_geometry: bool,
    /// EI k'' (and the torsion products that make it up in the Frenet form) kept.
    pub(super) bending_of_hole: bool,
    /// (F u')' geometric stiffness kept.
    pub(super) geometric_stiffness: bool,
}

impl Terms {
    pub(super) fn of(model: TransverseModel) -> Terms {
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

/// The semi-discrete transverse problem `y' = f(t, y)` of one rod string: coefficients,
/// model terms, hole geometry, the model-3 static force, and the work space of `rhs`.
#[derive(Debug, Clone)]
pub(super) struct Problem {
    pub(super) co: Coeffs,
    pub(super) terms: Terms,
    geometry: GeometryTable,
    /// Viscous damping mu of eq. (15), N s/m2.
    damping: f64,
    /// Polished-rod stroke S, m (eq. 16).
    stroke: f64,
    /// Model 3 (eq. 19): the time-independent axial force used instead of the live one.
    pub(super) static_force: Option<Vec<f64>>,
    /// Bending moments along m1 and m2 (work space of `rhs`).
    mu: Vec<f64>,
    mw: Vec<f64>,
}

impl Problem {
    pub(super) fn new(
        mesh: &Mesh,
        geometry: GeometryTable,
        model: TransverseModel,
        damping: f64,
        stroke: f64,
    ) -> Problem {
        let n = mesh.len();
        Problem {
            co: Coeffs::new(mesh),
            terms: Terms::of(model),
            geometry,
            damping,
            stroke,
            static_force: None,
            mu: vec![0.0; n],
            mw: vec![0.0; n],
        }
    }

    /// The stage inputs at the loading `axial`: polished-rod position, axial force (the
    /// static one for model 3) and, for model 1, the geometry at each node's MD s_w(t)
    /// (models 2 and 3 tabulate their fixed geometry once).
    pub(super) fn fill_stage(&self, stage: &mut Stage, axial: &NodalAxial) {
        stage.u_s = axial.polished_rod_position;
        match &self.static_force {
            Some(f) => stage.force.copy_from_slice(f),
            None => stage.force.copy_from_slice(&axial.force),
        }
        for (i, fh) in stage.force_half.iter_mut().enumerate() {
            *fh = 0.5 * (stage.force[i] + stage.force[i + 1]);
        }
        let shift = if self.terms.moving_geometry {
            self.stroke - axial.polished_rod_position
        } else {
            0.0
        };
        if !self.terms.moving_geometry && stage.geometry_ready {
            return;
        }
        stage.geometry_ready = !self.terms.moving_geometry;
        for i in 0..self.co.x.len() {
            let g: GeometrySample = self.geometry.at(self.co.x[i] - shift);
            stage.k1[i] = g.k1;
            stage.k2[i] = g.k2;
            stage.down1[i] = g.down1;
            stage.down2[i] = g.down2;
        }
    }

    /// The right-hand side `dy = f(y)` with the stage inputs `st` (see [`rhs`]).
    pub(super) fn rhs(&mut self, st: &Stage, first_free: usize, y: &[f64], dy: &mut [f64]) {
        rhs(
            &self.co,
            self.terms,
            self.damping,
            st,
            first_free,
            y,
            dy,
            &mut self.mu,
            &mut self.mw,
        );
    }
}

/// The right-hand side of eq. (31) in the Bishop frame (see the crate docs for the
/// derivation): for each free node,
///
/// rho A u_tt = F k1 + (F u')' - (EI (u'' + k1))'' - mu u_t + (rho - rho_l) g A (m1 . down)
///
/// and the same for w with k2, m2. Models 2 and 3 drop the EI k terms (eqs. 18, 20), model 3
/// also the (F u')' term (eq. 20) and uses a static F. Lumped masses (coupling excess mass)
/// enter through `inv_mpl` (tributary length / node mass). Nodes above `first_free` (held
/// by the wellhead clamp) and the bottom node get zero derivatives. A free function of
/// slices (not a method) so that the compiler knows the outputs alias none of the inputs.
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

//! Polished-rod motion u_s(t): the suspension-point displacement of the seed's eq. (16),
//! positive DOWN from the top of the stroke, and its velocity.
//!
//! Three kinds (`[unit] kind` in well.toml):
//!
//! * **harmonic**: `u_s = S/2 (1 - cos(omega t))`, `omega = 2 pi N` (N strokes per second).
//! * **conventional**: exact four-bar kinematics of a crank-balanced unit from its API 11E
//!   geometry (A, C, I, P, H, G, R, rotation). The crank turns at the constant angular speed
//!   `2 pi N`. The horsehead is an arc of radius A about the saddle bearing, so the polished rod
//!   moves by exactly `A * d(psi)` where psi is the walking-beam angle. The stroke is the
//!   *geometric* stroke `A (psi_max - psi_min)`; the well.toml `stroke` must agree with it
//!   within [`STROKE_TOLERANCE`] (an input error otherwise), and the geometric value is used.
//! * **measured**: (time, position) samples. The period is `1 / speed` (the well.toml speed);
//!   the first period of samples, `t0 <= t < t0 + T`, is interpolated by a periodic cubic
//!   spline (C2, exact at the samples). Time is shifted so that t = 0 is the sample with the
//!   smallest position (top of the stroke) and positions are shifted so that this sample is 0.
//!   The stroke is the range of the samples and must agree with the well.toml stroke within
//!   [`STROKE_TOLERANCE`]. Samples after `t0 + T` are only used to check that the motion
//!   repeats (position at `t0 + T` within 5 % of the stroke of the position at `t0`).
//!
//! t = 0 is the top of the stroke for every kind.

use std::f64::consts::PI;
use std::path::Path;

use rodwear_well::{ConventionalGeometry, InputError, PumpingUnit, UnitKind};

use crate::error::LongitudinalError;

/// Largest relative difference allowed between the well.toml stroke and the stroke implied
/// by a conventional unit's geometry or a measured position file.
pub const STROKE_TOLERANCE: f64 = 0.05;

/// Polished-rod motion built once from a [`PumpingUnit`]; evaluate with [`Self::at`].
#[derive(Debug, Clone)]
pub struct PolishedRodMotion {
    kind: MotionKind,
    period: f64,
    stroke: f64,
}

#[derive(Debug, Clone)]
enum MotionKind {
    Harmonic {
        omega: f64,
    },
    Conventional {
        linkage: FourBar,
        omega: f64,
        /// Crank angle at the top of the stroke, rad.
        phi_top: f64,
        /// -1 for clockwise rotation (well to the right), +1 counter-clockwise.
        direction: f64,
        /// Beam angle at the top of the stroke, rad.
        psi_top: f64,
    },
    Measured {
        spline: PeriodicSpline,
        /// Time in the file's clock of the top of the stroke.
        t_top: f64,
        /// Position offset subtracted from the file's positions.
        offset: f64,
    },
}

/// `(position m, velocity m/s)` of the polished rod at time `t` for `unit`.
///
/// Convenience wrapper that builds a [`PolishedRodMotion`] on each call (for a conventional
/// unit that includes locating the top of the stroke); build the motion once where it is
/// evaluated often.
pub fn polished_rod_motion(unit: &PumpingUnit, t: f64) -> Result<(f64, f64), LongitudinalError> {
    Ok(PolishedRodMotion::new(unit, Path::new("well.toml"))?.at(t))
}

fn input(source: &Path, field: &str, msg: String) -> LongitudinalError {
    LongitudinalError::Input(InputError::new(source, msg).field(field))
}

impl PolishedRodMotion {
    /// Build the motion. `source` (the well.toml) is named in error messages.
    pub fn new(unit: &PumpingUnit, source: &Path) -> Result<Self, LongitudinalError> {
        if !(unit.speed.is_finite() && unit.speed > 0.0) {
            return Err(input(
                source,
                "unit.speed",
                format!(
                    "{} spm must be greater than zero (and finite)",
                    unit.speed * 60.0
                ),
            ));
        }
        if !(unit.stroke.is_finite() && unit.stroke > 0.0) {
            return Err(input(
                source,
                "unit.stroke",
                format!("{} m must be greater than zero (and finite)", unit.stroke),
            ));
        }
        let period = 1.0 / unit.speed;
        let omega = 2.0 * PI * unit.speed;
        match &unit.kind {
            UnitKind::Harmonic => Ok(PolishedRodMotion {
                kind: MotionKind::Harmonic { omega },
                period,
                stroke: unit.stroke,
            }),
            UnitKind::Conventional(g) => {
                let linkage = FourBar::new(g).map_err(|m| input(source, "unit", m))?;
                let (phi_top, psi_top, psi_bottom) = linkage.extremes();
                let stroke = g.a * (psi_top - psi_bottom);
                check_stroke(
                    source,
                    unit.stroke,
                    stroke,
                    "the conventional unit's geometry",
                )?;
                Ok(PolishedRodMotion {
                    kind: MotionKind::Conventional {
                        linkage,
                        omega,
                        phi_top,
                        direction: if g.clockwise { -1.0 } else { 1.0 },
                        psi_top,
                    },
                    period,
                    stroke,
                })
            }
            UnitKind::Measured {
                position_file,
                samples,
            } => {
                let file: &Path = position_file.as_path();
                let (spline, t_top, offset, stroke) = measured(samples, period, file)?;
                check_stroke(source, unit.stroke, stroke, "the measured position file")?;
                Ok(PolishedRodMotion {
                    kind: MotionKind::Measured {
                        spline,
                        t_top,
                        offset,
                    },
                    period,
                    stroke,
                })
            }
        }
    }

    /// Period of one stroke cycle, s.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Stroke length S, m (geometric for conventional, sample range for measured).
    pub fn stroke(&self) -> f64 {
        self.stroke
    }

    /// `(u_s m, du_s/dt m/s)` at time `t` s, positive down from the top of the stroke.
    pub fn at(&self, t: f64) -> (f64, f64) {
        match &self.kind {
            MotionKind::Harmonic { omega } => {
                let half = 0.5 * self.stroke;
                let (s, c) = (omega * t).sin_cos();
                (half * (1.0 - c), half * omega * s)
            }
            MotionKind::Conventional {
                linkage,
                omega,
                phi_top,
                direction,
                psi_top,
            } => {
                let phi = phi_top + direction * omega * t;
                let (psi, dpsi_dphi) = linkage.beam_angle(phi);
                let a = linkage.a;
                (a * (psi_top - psi), -a * dpsi_dphi * direction * omega)
            }
            MotionKind::Measured {
                spline,
                t_top,
                offset,
            } => {
                let (y, dy) = spline.eval(t + t_top);
                (y - offset, dy)
            }
        }
    }

    /// Polished-rod position u_s(t), m.
    pub fn position(&self, t: f64) -> f64 {
        self.at(t).0
    }

    /// Polished-rod velocity du_s/dt, m/s.
    pub fn velocity(&self, t: f64) -> f64 {
        self.at(t).1
    }
}

fn check_stroke(
    source: &Path,
    given: f64,
    implied: f64,
    from: &str,
) -> Result<(), LongitudinalError> {
    if ((given - implied) / implied).abs() > STROKE_TOLERANCE {
        return Err(input(
            source,
            "unit.stroke",
            format!(
                "stroke {given:.4} m disagrees with the {implied:.4} m implied by {from} (more than {:.0} %)",
                STROKE_TOLERANCE * 100.0
            ),
        ));
    }
    Ok(())
}

/// The four-bar linkage of a conventional (class I lever) unit, API 11E notation.
///
/// Coordinates in the plane of the unit, well to the right (+x), y up, saddle bearing B at
/// the origin, crankshaft O at `(-I, G - H)`. Walking-beam angle psi > 0 lifts the horsehead;
/// the equaliser bearing (rear end of the beam) is at `E = -C (cos psi, sin psi)`. Crank pin
/// `Q = O + R (cos phi, sin phi)`, phi counter-clockwise from +x. The pitman joins Q and E:
/// `|E - Q| = P`. E is the intersection of circle(B, C) and circle(Q, P) on the upper branch
/// (pitman hanging from the beam).
#[derive(Debug, Clone, PartialEq)]
pub struct FourBar {
    a: f64,
    c: f64,
    p: f64,
    r: f64,
    ox: f64,
    oy: f64,
}

impl FourBar {
    /// Check the geometry and that it assembles at every crank angle.
    pub fn new(g: &ConventionalGeometry) -> Result<Self, String> {
        for (name, v) in [
            ("A", g.a),
            ("C", g.c),
            ("I", g.i),
            ("P", g.p),
            ("H", g.h),
            ("R", g.r),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "{name} = {v} m must be greater than zero (and finite)"
                ));
            }
        }
        if !(g.g.is_finite() && g.g >= 0.0) {
            return Err(format!("G = {} m must not be negative (and finite)", g.g));
        }
        if g.h <= g.g {
            return Err(format!(
                "conventional geometry: saddle-bearing height H ({} m) must exceed the crankshaft height G ({} m)",
                g.h, g.g
            ));
        }
        let fb = FourBar {
            a: g.a,
            c: g.c,
            p: g.p,
            r: g.r,
            ox: -g.i,
            oy: g.g - g.h,
        };
        for k in 0..720 {
            let phi = 2.0 * PI * k as f64 / 720.0;
            if fb.try_beam_angle(phi).is_none() {
                return Err(format!(
                    "conventional geometry (A {} m, C {} m, I {} m, P {} m, H {} m, G {} m, R {} m) does not assemble at crank angle {:.1} deg",
                    g.a, g.c, g.i, g.p, g.h, g.g, g.r, phi.to_degrees()
                ));
            }
        }
        Ok(fb)
    }

    /// Walking-beam angle psi and d psi / d phi at crank angle phi, or None where the
    /// linkage does not close (or locks).
    pub fn try_beam_angle(&self, phi: f64) -> Option<(f64, f64)> {
        let (s, c) = phi.sin_cos();
        let qx = self.ox + self.r * c;
        let qy = self.oy + self.r * s;
        let d2 = qx * qx + qy * qy;
        let d = d2.sqrt();
        let along = (self.c * self.c - self.p * self.p + d2) / (2.0 * d);
        let h2 = self.c * self.c - along * along;
        if h2.is_nan() || h2 <= 0.0 {
            return None;
        }
        let h = h2.sqrt();
        let (mx, my) = (along * qx / d, along * qy / d);
        let (nx, ny) = (-qy / d, qx / d);
        let e1 = (mx + h * nx, my + h * ny);
        let e2 = (mx - h * nx, my - h * ny);
        let (ex, ey) = if e1.1 >= e2.1 { e1 } else { e2 };
        let psi = (-ey).atan2(-ex);
        // Velocity loop: (E - Q) . (dE - dQ) = 0, dE = dpsi * C (sin psi, -cos psi),
        // dQ = dphi * R (-sin phi, cos phi).
        let (sp, cp) = psi.sin_cos();
        let (wx, wy) = (ex - qx, ey - qy);
        let dqx = -self.r * s;
        let dqy = self.r * c;
        let denom = self.c * (wx * sp - wy * cp);
        if denom.abs() < 1e-9 * self.c * self.p {
            return None;
        }
        let dpsi = (wx * dqx + wy * dqy) / denom;
        if psi.abs() > 1.2 {
            return None;
        }
        Some((psi, dpsi))
    }

    /// Beam angle and its crank-angle derivative (the geometry is checked at construction).
    pub fn beam_angle(&self, phi: f64) -> (f64, f64) {
        self.try_beam_angle(phi).unwrap_or((0.0, 0.0))
    }

    /// Horsehead radius A, m.
    pub fn a(&self) -> f64 {
        self.a
    }

    /// (crank angle at the top of the stroke, psi_max, psi_min).
    pub fn extremes(&self) -> (f64, f64, f64) {
        let n = 1440;
        let psi_at = |phi: f64| self.beam_angle(phi).0;
        let mut imax = 0;
        let mut imin = 0;
        let mut vmax = f64::NEG_INFINITY;
        let mut vmin = f64::INFINITY;
        for k in 0..n {
            let v = psi_at(2.0 * PI * k as f64 / n as f64);
            if v > vmax {
                vmax = v;
                imax = k;
            }
            if v < vmin {
                vmin = v;
                imin = k;
            }
        }
        let step = 2.0 * PI / n as f64;
        let refine = |k: usize, sign: f64| {
            // Golden-section search for the extremum of sign * psi around sample k.
            let (mut lo, mut hi) = (k as f64 * step - step, k as f64 * step + step);
            let gr = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..60 {
                let m1 = hi - gr * (hi - lo);
                let m2 = lo + gr * (hi - lo);
                if sign * psi_at(m1) > sign * psi_at(m2) {
                    hi = m2;
                } else {
                    lo = m1;
                }
            }
            0.5 * (lo + hi)
        };
        let phi_top = refine(imax, 1.0);
        let phi_bottom = refine(imin, -1.0);
        (phi_top, psi_at(phi_top), psi_at(phi_bottom))
    }
}

/// Build the periodic spline of a measured motion: (spline, t_top, offset, stroke).
fn measured(
    samples: &[(f64, f64)],
    period: f64,
    file: &Path,
) -> Result<(PeriodicSpline, f64, f64, f64), LongitudinalError> {
    let err = |m: String| LongitudinalError::Input(InputError::new(file, m));
    if samples.len() < 4 {
        return Err(err(format!(
            "a measured polished-rod motion needs at least 4 (time, position) rows, found {}",
            samples.len()
        )));
    }
    for (k, w) in samples.windows(2).enumerate() {
        if w[1].0.is_nan() || w[1].0 <= w[0].0 {
            return Err(err(format!(
                "time must increase: row {} has t = {} s after t = {} s",
                k + 2,
                w[1].0,
                w[0].0
            )));
        }
    }
    if let Some((k, _)) = samples
        .iter()
        .enumerate()
        .find(|(_, s)| !(s.0.is_finite() && s.1.is_finite()))
    {
        return Err(err(format!("row {} is not a finite number", k + 1)));
    }
    let t0 = samples[0].0;
    let end = t0 + period * (1.0 - 1e-9);
    let used: Vec<(f64, f64)> = samples.iter().copied().filter(|s| s.0 < end).collect();
    if used.len() < 4 {
        return Err(err(format!(
            "only {} samples fall within the first period ({:.4} s from the speed): at least 4 are needed",
            used.len(),
            period
        )));
    }
    let mut max_gap = t0 + period - used[used.len() - 1].0;
    for w in used.windows(2) {
        max_gap = max_gap.max(w[1].0 - w[0].0);
    }
    if max_gap > 0.25 * period {
        return Err(err(format!(
            "the samples leave a gap of {:.4} s in the {:.4} s period (the period is 1/speed): the motion cannot be made periodic",
            max_gap, period
        )));
    }
    let (ymin, ymax) = used
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s.1), hi.max(s.1))
        });
    let stroke = ymax - ymin;
    if stroke.is_nan() || stroke <= 1e-3 {
        return Err(err(format!(
            "the measured positions span only {stroke:.2e} m: no stroke"
        )));
    }
    // Closure check where the file goes on past one period.
    if let Some(k) = samples.iter().position(|s| s.0 >= t0 + period) {
        if k > 0 {
            let (ta, ya) = samples[k - 1];
            let (tb, yb) = samples[k];
            let y_end = ya + (yb - ya) * (t0 + period - ta) / (tb - ta);
            if (y_end - samples[0].1).abs() > 0.05 * stroke {
                return Err(err(format!(
                    "the motion does not repeat with the period {:.4} s (1/speed): position {:.4} m at t = {:.4} s but {:.4} m at t = {:.4} s",
                    period, y_end, t0 + period, samples[0].1, t0
                )));
            }
        }
    }
    let spline = PeriodicSpline::new(&used, period);
    let (t_top, offset) =
        used.iter().copied().fold(
            (t0, f64::INFINITY),
            |(tb, yb), (t, y)| {
                if y < yb {
                    (t, y)
                } else {
                    (tb, yb)
                }
            },
        );
    Ok((spline, t_top, offset, stroke))
}

/// A periodic cubic spline through (t_k, y_k), period T (C2, second derivatives from the
/// cyclic tridiagonal system).
#[derive(Debug, Clone)]
pub struct PeriodicSpline {
    t: Vec<f64>,
    y: Vec<f64>,
    m: Vec<f64>,
    period: f64,
}

impl PeriodicSpline {
    /// `points`: strictly increasing times within one period (at least 3), `period` > span.
    pub fn new(points: &[(f64, f64)], period: f64) -> Self {
        let n = points.len();
        let t: Vec<f64> = points.iter().map(|p| p.0).collect();
        let y: Vec<f64> = points.iter().map(|p| p.1).collect();
        let h = |k: usize| {
            if k + 1 < n {
                t[k + 1] - t[k]
            } else {
                t[0] + period - t[n - 1]
            }
        };
        let mut sub = vec![0.0; n];
        let mut diag = vec![0.0; n];
        let mut sup = vec![0.0; n];
        let mut rhs = vec![0.0; n];
        for k in 0..n {
            let km = (k + n - 1) % n;
            let kp = (k + 1) % n;
            let (hm, hk) = (h(km), h(k));
            sub[k] = hm;
            diag[k] = 2.0 * (hm + hk);
            sup[k] = hk;
            rhs[k] = 6.0 * ((y[kp] - y[k]) / hk - (y[k] - y[km]) / hm);
        }
        let m = solve_cyclic(&sub, &diag, &sup, &rhs);
        PeriodicSpline { t, y, m, period }
    }

    /// (value, derivative) at time `x` (any real; wrapped into the period).
    pub fn eval(&self, x: f64) -> (f64, f64) {
        let n = self.t.len();
        let t0 = self.t[0];
        let xr = t0 + (x - t0).rem_euclid(self.period);
        // Interval k with t_k <= xr < t_{k+1} (or the wrap interval n-1).
        let k = match self.t.partition_point(|&tk| tk <= xr) {
            0 => n - 1,
            p => p - 1,
        };
        let (ta, tb, kb) = if k + 1 < n {
            (self.t[k], self.t[k + 1], k + 1)
        } else {
            (self.t[n - 1], t0 + self.period, 0)
        };
        let hk = tb - ta;
        let (ya, yb, ma, mb) = (self.y[k], self.y[kb], self.m[k], self.m[kb]);
        let a = (tb - xr) / hk;
        let b = (xr - ta) / hk;
        let v = a * ya + b * yb + ((a * a * a - a) * ma + (b * b * b - b) * mb) * hk * hk / 6.0;
        let d = (yb - ya) / hk + ((1.0 - 3.0 * a * a) * ma + (3.0 * b * b - 1.0) * mb) * hk / 6.0;
        (v, d)
    }
}

/// Solve a cyclic tridiagonal system: row k is `sub[k] x[k-1] + diag[k] x[k] + sup[k] x[k+1]`
/// with indices mod n (Sherman-Morrison on the Thomas algorithm). n >= 3, diagonally dominant.
fn solve_cyclic(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &[f64]) -> Vec<f64> {
    let n = diag.len();
    let beta = sub[0]; // row 0, column n-1
    let alpha = sup[n - 1]; // row n-1, column 0
    let gamma = -diag[0];
    let mut bb = diag.to_vec();
    bb[0] -= gamma;
    bb[n - 1] -= alpha * beta / gamma;
    let x = solve_tridiagonal(sub, &bb, sup, rhs);
    let mut u = vec![0.0; n];
    u[0] = gamma;
    u[n - 1] = alpha;
    let z = solve_tridiagonal(sub, &bb, sup, &u);
    let fact = (x[0] + beta * x[n - 1] / gamma) / (1.0 + z[0] + beta * z[n - 1] / gamma);
    x.iter().zip(&z).map(|(xi, zi)| xi - fact * zi).collect()
}

fn solve_tridiagonal(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &[f64]) -> Vec<f64> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    c[0] = sup[0] / diag[0];
    d[0] = rhs[0] / diag[0];
    for k in 1..n {
        let den = diag[k] - sub[k] * c[k - 1];
        c[k] = sup[k] / den;
        d[k] = (rhs[k] - sub[k] * d[k - 1]) / den;
    }
    let mut x = vec![0.0; n];
    x[n - 1] = d[n - 1];
    for k in (0..n - 1).rev() {
        x[k] = d[k] - c[k] * x[k + 1];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periodic_spline_reproduces_a_sine() {
        let period = 10.0;
        let n = 80;
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|k| {
                let t = period * k as f64 / n as f64 + 0.37;
                (t, (2.0 * PI * t / period).sin())
            })
            .collect();
        let s = PeriodicSpline::new(&pts, period);
        let mut err: f64 = 0.0;
        let mut derr: f64 = 0.0;
        for k in 0..1000 {
            let t = -7.0 + 0.0311 * k as f64;
            let (v, d) = s.eval(t);
            err = err.max((v - (2.0 * PI * t / period).sin()).abs());
            derr = derr.max((d - 2.0 * PI / period * (2.0 * PI * t / period).cos()).abs());
        }
        println!("periodic spline: max value error {err:.2e}, derivative error {derr:.2e}");
        // Cubic spline error ~ (5/384) h^4 max|f''''| = 5/384 * 0.125^4 * (2 pi/10)^4 ~ 5e-6.
        assert!(err < 1e-5, "{err}");
        assert!(derr < 1e-3, "{derr}");
    }
}

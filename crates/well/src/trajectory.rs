//! The borehole trajectory: minimum-curvature positions and a smooth curve with curvature,
//! torsion, their derivatives and a rotation-minimising frame.
//!
//! # Axes
//! North, east, down (NED), the only convention in rodwear. The unit tangent at inclination
//! `a` and azimuth `p` is `t = (sin a cos p, sin a sin p, cos a)` (seed paper, eq. (1)).
//!
//! # Minimum curvature
//! Between two stations with unit tangents `t1`, `t2`, the standard minimum-curvature method
//! joins them by a circular arc: dogleg `beta = angle(t1, t2)` (computed as
//! `2 atan2(|t2 - t1|, |t2 + t1|)`, accurate for small angles), ratio factor
//! `RF = tan(beta/2) / (beta/2)` (1 for a straight interval), displacement
//! `dMD / 2 * RF * (t1 + t2)`. Dogleg severity is `beta / dMD`.
//!
//! # The smooth curve (docs/physics.md, errata 5 and 6)
//! A minimum-curvature well has piecewise constant curvature and zero torsion with jumps at
//! the stations; the transverse model needs `k'`, `k''` and `T'`. rodwear therefore
//! interpolates the **unit tangent vector** through the stations:
//!
//! 1. Curvature steps. Each station interval has a minimum-curvature arc with a constant
//!    curvature vector. Where the arcs on either side of a station have curvature vectors
//!    differing by more than [`KINK_RELATIVE_STEP`] (15 %) of the larger, the station is a
//!    *curvature step* (kick-off, end of build, start of a turn, survey noise); elsewhere the
//!    data are smooth (a constant build, a helix, any smooth well surveyed densely enough).
//! 2. Segments. Between curvature steps the tangent is interpolated through the stations: its
//!    first and second derivatives by MD at each station are estimated from the polynomial
//!    through the 5 nearest stations of the segment (Fornberg finite-difference weights on the
//!    actual spacing; one-sided at the segment ends; the 3 nearest where the gaps in the five
//!    differ by more than a factor [`MAX_STENCIL_GAP_RATIO`], since a quartic through very
//!    uneven gaps oscillates; fewer stations in a short segment; a one-interval segment takes
//!    the exact derivatives of its arc). The estimates
//!    act on differences `t_k - t_i`, so a straight (e.g. vertical) run gives exactly zero
//!    derivatives: straight sections stay exactly straight, with k = 0 and no NaN. Between
//!    nodes each component is the quintic Hermite polynomial matching value, first and second
//!    derivative at both ends. On smooth data this is accurate to high order (a helix
//!    surveyed every 2 m gives k and T to 2e-7).
//! 3. Blends. A curvature step at station `s_j` cannot be interpolated through: any curve with
//!    continuous curvature that keeps the measured tangents at `s_j` and at the stations
//!    beside it must overshoot and ring (the tangent change over each interval is fixed, so
//!    the curvature must average the arc's on each side while being continuous). Instead the
//!    step `dk = k_R - k_L` (of the segment derivatives at `s_j`) is spread over
//!    `[s_j - L, s_j + L]`, `L` = [`BLEND_HALF_WIDTH`] (5 m) or half the shorter neighbouring
//!    interval: `v(s) = v_segment(s) + dk E(s)` with `E' = S(u) - H(s - s_j)`,
//!    `S(u) = 3u^2 - 2u^3`, `u = (s - s_j + L) / 2L`, `H` the unit step. The curvature vector
//!    then moves monotonically from the left arc's to the right arc's along the smoothstep
//!    `S` (no overshoot), `E` vanishes with its derivative outside the window, and the tangent
//!    at the station shifts by `0.1875 L dk` (0.09 deg for a 3 deg/30 m kick-off, below the
//!    resolution of a survey); the curve is offset by `0.1 L^2 dk` beyond the blend (4 mm for
//!    3 deg/30 m, opposite signs at the start and the end of a build). The blend is exactly a
//!    quintic in `s`, so it is carried by nodes at `s_j - L`, `s_j`, `s_j + L`.
//! 4. The tangent is `t = v / |v|` (exactly unit), differentiated three times exactly with a
//!    Taylor jet of the normalisation. So the tangent is C2 and the curve (the position) C3:
//!    k and k' are continuous, k'' is bounded with jumps at the nodes ([`Trajectory::node_md`]).
//!
//! Working on the tangent vector, not on inclination and azimuth, avoids the azimuth wrap at
//! 0/360 degrees and the meaningless azimuth of a vertical station, has no preferred axis (a
//! well in any plane gives torsion 0 to rounding) and no singularity anywhere.
//!
//! The position is the integral of the tangent (Gauss-Legendre, 5 points per knot interval of
//! at most [`KNOT_SPACING`]), interpolated between knots by quintic Hermite polynomials from
//! the position, tangent and tangent derivative at the knots. Against minimum curvature it
//! differs by the blends' offsets (millimetres) and, in 3-D sections, by minimum curvature's
//! own error: minimum curvature joins stations by planar arcs and misses the torsion of a
//! building-and-turning well (on the 3d-build-turn design surveyed every 30 m it is 14 cm off
//! the exact curve at TD, while this curve is 6 mm off; every 10 m, 1.6 cm).
//!
//! # Frames, curvature and torsion
//! The Frenet frame is undefined where k = 0 (erratum 5), so the primary frame is the
//! rotation-minimising (Bishop) frame `(t, m1, m2)`: `m1' = -k1 t`, `m2' = -k2 t`,
//! `t' = k1 m1 + k2 m2`. At the first station of a vertical top `m1` = north, `m2` = east
//! (`t x m1 = m2`); a survey starting inclined starts with north and east carried down to the
//! first tangent by the smallest rotation. The frame is integrated once with RK4 on knots at
//! most [`KNOT_SPACING`] apart and carried from the nearest knot (at most 0.5 m away) to any
//! MD by the double reflection method of Wang et al. (2008), whose local error is of fifth
//! order in the step. Then
//! `k1 = t'.m1`, `k1' = t''.m1`, `k1'' = t'''.m1 + k1 k^2` (and so for `k2`).
//!
//! Frenet quantities, for users and the paper's form of the model: `k = |t'|`,
//! `T = t.(t' x t'') / k^2` (this equals the corrected eq. (3) of erratum 1 for
//! `t(a, p)`), `k' = t'.t'' / k`, `k'' = (|t''|^2 + t'.t''') / k - (t'.t'')^2 / k^3`,
//! `T' = t.(t' x t''') / k^2 - 2 T (t'.t'') / k^2`. Where `k` < [`STRAIGHT_CURVATURE`],
//! `T`, `T'`, `k'` and `k''` are set to 0 (a straight section has no torsion; the
//! Bishop quantities stay exact there).

use nalgebra::Vector3;

use crate::csv_input::MAX_STATION_DOGLEG_DEG;
use crate::error::InputError;
use crate::survey::Survey;

/// Largest spacing of the knots that carry the integrated position and Bishop frame, m.
pub const KNOT_SPACING: f64 = 1.0;

/// Half-width of the blend that rounds off a curvature step at a station, m (at most half of
/// each neighbouring station interval). See the module docs.
pub const BLEND_HALF_WIDTH: f64 = 5.0;

/// Largest ratio of the longest to the shortest station gap in a 5-station derivative
/// stencil; beyond it the 3 nearest stations are used.
pub const MAX_STENCIL_GAP_RATIO: f64 = 2.0;

/// A station is a curvature step when the curvature vectors of the minimum-curvature arcs on
/// either side differ by more than this fraction of the larger one.
pub const KINK_RELATIVE_STEP: f64 = 0.15;

/// Curvature below which the Frenet torsion and the derivatives of |k| are reported as 0, 1/m
/// (a radius of curvature of 100 000 km).
pub const STRAIGHT_CURVATURE: f64 = 1e-8;

/// The trajectory at one MD. Vectors are in (north, east, down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryPoint {
    /// Measured depth, m.
    pub md: f64,
    /// Position (north, east, TVD), m, of the smooth curve.
    pub position: Vector3<f64>,
    /// Inclination, rad.
    pub inclination: f64,
    /// Azimuth, rad in [0, 2 pi). 0 where the hole is vertical.
    pub azimuth: f64,
    /// Unit tangent.
    pub tangent: Vector3<f64>,
    /// Rotation-minimising (Bishop) frame: m1, m2 orthonormal, tangent x m1 = m2. At the
    /// wellhead of a vertical top, m1 = north, m2 = east.
    pub m1: Vector3<f64>,
    pub m2: Vector3<f64>,
    /// Curvature vector in the Bishop frame: d tangent / ds = k1 m1 + k2 m2, 1/m.
    pub k1: f64,
    pub k2: f64,
    /// d k1/ds, d k2/ds, 1/m2.
    pub dk1: f64,
    pub dk2: f64,
    /// d2 k1/ds2, d2 k2/ds2, 1/m3.
    pub d2k1: f64,
    pub d2k2: f64,
    /// Frenet curvature k = |k1 m1 + k2 m2|, 1/m.
    pub curvature: f64,
    /// Frenet torsion T, 1/m (0 where the curvature vanishes).
    pub torsion: f64,
    /// dk/ds, 1/m2.
    pub dcurvature: f64,
    /// d2k/ds2, 1/m3.
    pub d2curvature: f64,
    /// dT/ds, 1/m2.
    pub dtorsion: f64,
}

/// Quintic polynomial of the tangent vector on one station interval, in x = (s - s0) / h.
#[derive(Debug, Clone)]
struct Piece {
    s0: f64,
    inv_h: f64,
    /// Coefficients of x^0 .. x^5.
    c: [Vector3<f64>; 6],
    /// Index of the first knot of this interval and the knot spacing in it.
    first_knot: usize,
    knot_step: f64,
    knots: usize,
}

/// A smooth borehole trajectory built from a survey.
#[derive(Debug, Clone)]
pub struct Trajectory {
    survey: Survey,
    /// Station MDs, m.
    md: Vec<f64>,
    /// MDs of the interpolation nodes (stations and points on the arcs between them), m.
    node_md: Vec<f64>,
    /// Station unit tangents.
    tangents: Vec<Vector3<f64>>,
    /// Minimum-curvature positions at the stations.
    mc: Vec<Vector3<f64>>,
    /// Minimum-curvature dogleg of interval i (stations i, i+1), rad.
    dogleg: Vec<f64>,
    pieces: Vec<Piece>,
    /// Knots: MD, position, tangent, tangent derivative, Bishop m1.
    knot_md: Vec<f64>,
    knot_pos: Vec<Vector3<f64>>,
    knot_t: Vec<Vector3<f64>>,
    knot_dt: Vec<Vector3<f64>>,
    knot_m1: Vec<Vector3<f64>>,
}

/// Tangent and its first three derivatives by MD.
#[derive(Debug, Clone, Copy)]
struct TangentJet {
    t: Vector3<f64>,
    d1: Vector3<f64>,
    d2: Vector3<f64>,
    d3: Vector3<f64>,
}

/// Unit tangent from inclination and azimuth, NED.
pub fn tangent(inclination: f64, azimuth: f64) -> Vector3<f64> {
    let (si, ci) = inclination.sin_cos();
    let (sa, ca) = azimuth.sin_cos();
    Vector3::new(si * ca, si * sa, ci)
}

/// Angle between two unit vectors, accurate for small and large angles.
fn angle_between(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    2.0 * (b - a).norm().atan2((b + a).norm())
}

/// Minimum-curvature displacement over an interval of length `dmd` between unit tangents.
fn mc_step(t1: &Vector3<f64>, t2: &Vector3<f64>, dmd: f64) -> (Vector3<f64>, f64) {
    let beta = angle_between(t1, t2);
    let half = 0.5 * beta;
    // tan(x)/x = 1 + x^2/3 + 2x^4/15 + ..., used below 1e-4 where the quotient loses digits.
    let rf = if half < 1e-4 {
        1.0 + half * half / 3.0
    } else {
        half.tan() / half
    };
    ((t1 + t2) * (0.5 * dmd * rf), beta)
}

/// Point at fraction `f` of the great-circle arc from unit `a` to unit `b` (angle `beta`
/// between them): the tangent of the minimum-curvature arc.
fn slerp(a: &Vector3<f64>, b: &Vector3<f64>, beta: f64, f: f64) -> Vector3<f64> {
    if f <= 0.0 {
        return *a;
    }
    if f >= 1.0 {
        return *b;
    }
    let v = if beta < 1e-9 {
        a * (1.0 - f) + b * f
    } else {
        (a * ((1.0 - f) * beta).sin() + b * (f * beta).sin()) / beta.sin()
    };
    v / v.norm()
}

/// Fornberg's weights for the first and second derivative at `z` from values at `x`.
fn fd_weights(z: f64, x: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    let m = 2usize;
    // c[j][k]: weight of x[j] for derivative k.
    let mut c = vec![[0.0f64; 3]; n];
    let mut c1 = 1.0;
    let mut c4 = x[0] - z;
    c[0][0] = 1.0;
    for i in 1..n {
        let mn = i.min(m);
        let mut c2 = 1.0;
        let c5 = c4;
        c4 = x[i] - z;
        for j in 0..i {
            let c3 = x[i] - x[j];
            c2 *= c3;
            if j == i - 1 {
                for k in (1..=mn).rev() {
                    c[i][k] = c1 * (k as f64 * c[i - 1][k - 1] - c5 * c[i - 1][k]) / c2;
                }
                c[i][0] = -c1 * c5 * c[i - 1][0] / c2;
            }
            for k in (1..=mn).rev() {
                c[j][k] = (c4 * c[j][k] - k as f64 * c[j][k - 1]) / c3;
            }
            c[j][0] = c4 * c[j][0] / c3;
        }
        c1 = c2;
    }
    (
        c.iter().map(|w| w[1]).collect(),
        c.iter().map(|w| w[2]).collect(),
    )
}

/// Reject what the smooth curve cannot take (parse_survey already rejects all of this with
/// line numbers; this guards surveys built in code).
fn check_survey(survey: &Survey) -> Result<(), InputError> {
    let err = |i: usize, msg: String| {
        Err(InputError::new(
            &survey.path,
            format!("station {}: {msg}", i + 1),
        ))
    };
    let st = &survey.stations;
    if st.len() < 2 {
        return Err(InputError::new(
            &survey.path,
            format!(
                "the survey has {} station(s); at least two are needed",
                st.len()
            ),
        ));
    }
    for (i, s) in st.iter().enumerate() {
        if !(s.md.is_finite() && s.inclination.is_finite() && s.azimuth.is_finite()) {
            return err(i, "non-finite MD, inclination or azimuth".into());
        }
        if !(0.0..=std::f64::consts::PI).contains(&s.inclination) {
            return err(
                i,
                format!("inclination {} rad is outside [0, pi]", s.inclination),
            );
        }
        if i > 0 {
            let p = &st[i - 1];
            if s.md <= p.md {
                return err(
                    i,
                    format!(
                        "MD {} m is not greater than the previous station ({} m)",
                        s.md, p.md
                    ),
                );
            }
            let beta = angle_between(
                &tangent(p.inclination, p.azimuth),
                &tangent(s.inclination, s.azimuth),
            );
            if beta.to_degrees() > MAX_STATION_DOGLEG_DEG {
                return err(i, format!("the direction changes by {:.1} degrees from the previous station (at most {MAX_STATION_DOGLEG_DEG})", beta.to_degrees()));
            }
        }
    }
    Ok(())
}

/// Smallest rotation taking unit `a` to unit `b`, applied to `x` perpendicular to `a`.
fn rotate_min(a: &Vector3<f64>, b: &Vector3<f64>, x: &Vector3<f64>) -> Vector3<f64> {
    let c = a.dot(b);
    if c <= -1.0 + 1e-12 {
        return *x;
    }
    x - (a + b) * (x.dot(b) / (1.0 + c))
}

/// Rotation-minimising frame vector carried from (position `x0`, tangent `t0`, frame vector
/// `r0`) to (`x1`, `t1`) by the double reflection method (Wang, Juttler, Zheng and Liu, ACM
/// Trans. Graphics 27(1), 2008): reflect in the bisector plane of the chord, then in the plane
/// that takes the reflected tangent to `t1`. Local error of fifth order in the step.
fn double_reflection(
    x0: &Vector3<f64>,
    t0: &Vector3<f64>,
    r0: &Vector3<f64>,
    x1: &Vector3<f64>,
    t1: &Vector3<f64>,
) -> Vector3<f64> {
    let v1 = x1 - x0;
    let c1 = v1.dot(&v1);
    if c1 < 1e-24 {
        return rotate_min(t0, t1, r0);
    }
    let rl = r0 - v1 * (2.0 / c1 * v1.dot(r0));
    let tl = t0 - v1 * (2.0 / c1 * v1.dot(t0));
    let v2 = t1 - tl;
    let c2 = v2.dot(&v2);
    if c2 < 1e-30 {
        return rl;
    }
    rl - v2 * (2.0 / c2 * v2.dot(&rl))
}

/// Orthonormal m1 perpendicular to t, close to `m`.
fn orthonormalise(t: &Vector3<f64>, m: &Vector3<f64>) -> Vector3<f64> {
    let p = m - t * t.dot(m);
    let n = p.norm();
    if n > 1e-12 {
        p / n
    } else {
        // Cannot happen for a frame carried along the curve; pick any perpendicular.
        let e = if t.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let q = e - t * t.dot(&e);
        q / q.norm()
    }
}

/// Gauss-Legendre nodes and weights on [-1, 1], 5 points.
const GL5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// Quintic Hermite coefficients (in x = (s - s0) / h) from value, first and second
/// derivative by s at both ends.
fn hermite(
    h: f64,
    (p0, d10, d20): (Vector3<f64>, Vector3<f64>, Vector3<f64>),
    (p1, d11, d21): (Vector3<f64>, Vector3<f64>, Vector3<f64>),
) -> [Vector3<f64>; 6] {
    let m0 = d10 * h;
    let m1 = d11 * h;
    let c0 = d20 * (h * h);
    let c1 = d21 * (h * h);
    let dp = p1 - p0;
    [
        p0,
        m0,
        c0 * 0.5,
        dp * 10.0 - m0 * 6.0 - m1 * 4.0 - c0 * 1.5 + c1 * 0.5,
        dp * -15.0 + m0 * 8.0 + m1 * 7.0 + c0 * 1.5 - c1,
        dp * 6.0 - m0 * 3.0 - m1 * 3.0 - c0 * 0.5 + c1 * 0.5,
    ]
}

/// Value and first two s-derivatives of a Hermite polynomial at x.
fn hermite_eval(
    c: &[Vector3<f64>; 6],
    inv_h: f64,
    x: f64,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let v = c[0] + (c[1] + (c[2] + (c[3] + (c[4] + c[5] * x) * x) * x) * x) * x;
    let v1 = c[1] + (c[2] * 2.0 + (c[3] * 3.0 + (c[4] * 4.0 + c[5] * (5.0 * x)) * x) * x) * x;
    let v2 = c[2] * 2.0 + (c[3] * 6.0 + (c[4] * 12.0 + c[5] * (20.0 * x)) * x) * x;
    (v, v1 * inv_h, v2 * (inv_h * inv_h))
}

/// Tangent derivative of the minimum-curvature arc of an interval at fraction f (0 or 1 here):
/// its curvature vector.
fn arc_curvature(a: &Vector3<f64>, b: &Vector3<f64>, beta: f64, h: f64, f: f64) -> Vector3<f64> {
    if beta < 1e-12 {
        return Vector3::zeros();
    }
    (b * (f * beta).cos() - a * ((1.0 - f) * beta).cos()) * (beta / (h * beta.sin()))
}

/// The interpolation nodes of the smooth curve (see the module docs): MD, tangent vector `v`
/// and its first two derivatives.
#[allow(clippy::type_complexity)]
fn interpolation_nodes(
    md: &[f64],
    t: &[Vector3<f64>],
    dogleg: &[f64],
) -> (
    Vec<f64>,
    Vec<Vector3<f64>>,
    Vec<Vector3<f64>>,
    Vec<Vector3<f64>>,
) {
    let n = md.len();
    let h = |i: usize| md[i + 1] - md[i];
    // Curvature vectors of the minimum-curvature arcs at both ends of each interval.
    let k_start: Vec<Vector3<f64>> = (0..n - 1)
        .map(|i| arc_curvature(&t[i], &t[i + 1], dogleg[i], h(i), 0.0))
        .collect();
    let k_end: Vec<Vector3<f64>> = (0..n - 1)
        .map(|i| arc_curvature(&t[i], &t[i + 1], dogleg[i], h(i), 1.0))
        .collect();
    // Curvature steps.
    let mut kink = vec![false; n];
    for j in 1..n - 1 {
        let (l, r) = (&k_end[j - 1], &k_start[j]);
        let jump = (r - l).norm();
        kink[j] = jump > 0.0 && jump > KINK_RELATIVE_STEP * l.norm().max(r.norm());
    }
    // Derivatives at the stations, per side: from the segment (run of stations between
    // curvature steps) on the left (ending at j) and on the right (starting at j).
    let zero = Vector3::zeros();
    let mut left = vec![(zero, zero); n];
    let mut right = vec![(zero, zero); n];
    let mut a = 0;
    while a < n - 1 {
        let mut b = a + 1;
        while b < n - 1 && !kink[b] {
            b += 1;
        }
        let m = b - a + 1;
        if m == 2 {
            // A single arc: its exact derivatives (t'' = -k^2 t on a great circle).
            let kk = (dogleg[a] / h(a)).powi(2);
            right[a] = (k_start[a], -t[a] * kk);
            left[b] = (k_end[a], -t[b] * kk);
        } else {
            for j in a..=b {
                // 5 stations where they are evenly spread (gaps within a factor 2), else 3:
                // a quartic through very uneven gaps oscillates.
                let window = |width: usize| {
                    let start = j.saturating_sub(width / 2).max(a).min(b + 1 - width);
                    let gaps = md[start..start + width].windows(2).map(|w| w[1] - w[0]);
                    let (lo, hi) = gaps.fold((f64::INFINITY, 0.0f64), |(lo, hi), g| {
                        (lo.min(g), hi.max(g))
                    });
                    (start, width, hi <= MAX_STENCIL_GAP_RATIO * lo)
                };
                let (start, width) = match window(m.min(5)) {
                    (s5, w5, true) => (s5, w5),
                    _ => {
                        let (s3, w3, _) = window(m.min(3));
                        (s3, w3)
                    }
                };
                let (w1, w2) = fd_weights(md[j], &md[start..start + width]);
                let mut d1 = Vector3::zeros();
                let mut d2 = Vector3::zeros();
                for (k, (w1k, w2k)) in w1.iter().zip(&w2).enumerate() {
                    let diff = t[start + k] - t[j];
                    d1 += diff * *w1k;
                    d2 += diff * *w2k;
                }
                if j > a {
                    left[j] = (d1, d2);
                }
                if j < b {
                    right[j] = (d1, d2);
                }
            }
        }
        a = b;
    }
    // Station-interval polynomials of the segments.
    let polys: Vec<[Vector3<f64>; 6]> = (0..n - 1)
        .map(|i| {
            hermite(
                h(i),
                (t[i], right[i].0, right[i].1),
                (t[i + 1], left[i + 1].0, left[i + 1].1),
            )
        })
        .collect();
    // Nodes: stations; at a curvature step, the station is replaced by the blend over
    // [s - L, s + L] (window edges on the segments, centre from the blend).
    let mut nodes: Vec<(f64, Vector3<f64>, Vector3<f64>, Vector3<f64>)> = Vec::with_capacity(n + 2);
    let mut push = |node: (f64, Vector3<f64>, Vector3<f64>, Vector3<f64>)| {
        if !matches!(nodes.last(), Some(l) if node.0 <= l.0 + 1e-9) {
            nodes.push(node);
        }
    };
    for j in 0..n {
        if j == 0 {
            push((md[0], t[0], right[0].0, right[0].1));
        } else if j == n - 1 || !kink[j] {
            push((md[j], t[j], left[j].0, left[j].1));
        } else {
            let l = BLEND_HALF_WIDTH.min(0.5 * h(j - 1)).min(0.5 * h(j));
            let (v, v1, v2) = hermite_eval(&polys[j - 1], 1.0 / h(j - 1), 1.0 - l / h(j - 1));
            push((md[j] - l, v, v1, v2));
            let step = right[j].0 - left[j].0;
            push((
                md[j],
                t[j] + step * (0.1875 * l),
                (left[j].0 + right[j].0) * 0.5,
                (left[j].1 + right[j].1) * 0.5 + step * (0.75 / l),
            ));
            let (v, v1, v2) = hermite_eval(&polys[j], 1.0 / h(j), l / h(j));
            push((md[j] + l, v, v1, v2));
        }
    }
    (
        nodes.iter().map(|x| x.0).collect(),
        nodes.iter().map(|x| x.1).collect(),
        nodes.iter().map(|x| x.2).collect(),
        nodes.iter().map(|x| x.3).collect(),
    )
}

impl Trajectory {
    /// Build from a survey (at least two stations, MD strictly increasing, inclination in
    /// [0, pi], finite values, at most 120 degrees between neighbouring stations). Positions
    /// are relative to the first station (north 0, east 0, TVD 0 there).
    pub fn from_survey(survey: &Survey) -> Result<Self, InputError> {
        check_survey(survey)?;
        let st = &survey.stations;
        let n = st.len();
        let md: Vec<f64> = st.iter().map(|s| s.md).collect();
        let tangents: Vec<Vector3<f64>> = st
            .iter()
            .map(|s| tangent(s.inclination, s.azimuth))
            .collect();

        // Minimum curvature.
        let mut mc = Vec::with_capacity(n);
        let mut dogleg = Vec::with_capacity(n - 1);
        mc.push(Vector3::zeros());
        for i in 0..n - 1 {
            let (d, beta) = mc_step(&tangents[i], &tangents[i + 1], md[i + 1] - md[i]);
            mc.push(mc[i] + d);
            dogleg.push(beta);
        }

        let (node_md, node_t, d1, d2) = interpolation_nodes(&md, &tangents, &dogleg);
        let nn = node_md.len();

        // Quintic Hermite pieces and their knots.
        let mut pieces = Vec::with_capacity(nn - 1);
        let mut knot_md = Vec::new();
        for i in 0..nn - 1 {
            let h = node_md[i + 1] - node_md[i];
            let c = hermite(
                h,
                (node_t[i], d1[i], d2[i]),
                (node_t[i + 1], d1[i + 1], d2[i + 1]),
            );
            let knots = (h / KNOT_SPACING).ceil().max(1.0) as usize;
            let knot_step = h / knots as f64;
            let first_knot = knot_md.len();
            for k in 0..knots {
                knot_md.push(node_md[i] + k as f64 * knot_step);
            }
            pieces.push(Piece {
                s0: node_md[i],
                inv_h: 1.0 / h,
                c,
                first_knot,
                knot_step,
                knots,
            });
        }
        knot_md.push(md[n - 1]);

        let mut traj = Trajectory {
            survey: survey.clone(),
            md,
            node_md,
            tangents,
            mc,
            dogleg,
            pieces,
            knot_md: Vec::new(),
            knot_pos: Vec::new(),
            knot_t: Vec::new(),
            knot_dt: Vec::new(),
            knot_m1: Vec::new(),
        };

        // Integrate position (Gauss-Legendre) and the Bishop frame (RK4) over the knots.
        let nk = knot_md.len();
        let mut pos = Vec::with_capacity(nk);
        let mut kt = Vec::with_capacity(nk);
        let mut kdt = Vec::with_capacity(nk);
        let mut km1 = Vec::with_capacity(nk);
        let j0 = traj.jet(knot_md[0]);
        let down = Vector3::z();
        let mut m1 = orthonormalise(&j0.t, &rotate_min(&down, &j0.t, &Vector3::x()));
        let mut p = Vector3::zeros();
        for k in 0..nk {
            let s = knot_md[k];
            let j = traj.jet(s);
            if k > 0 {
                let a = knot_md[k - 1];
                let h = s - a;
                // Position.
                let mut acc = Vector3::zeros();
                for (xi, wi) in GL5 {
                    acc += traj.jet(a + 0.5 * h * (1.0 + xi)).t * wi;
                }
                p += acc * (0.5 * h);
                // Frame, RK4 in two substeps.
                let sub = 2;
                let dh = h / sub as f64;
                for q in 0..sub {
                    let s0 = a + q as f64 * dh;
                    let f = |s: f64, m: &Vector3<f64>| {
                        let jj = traj.jet(s);
                        -jj.t * jj.d1.dot(m)
                    };
                    let r1 = f(s0, &m1);
                    let r2 = f(s0 + 0.5 * dh, &(m1 + r1 * (0.5 * dh)));
                    let r3 = f(s0 + 0.5 * dh, &(m1 + r2 * (0.5 * dh)));
                    let r4 = f(s0 + dh, &(m1 + r3 * dh));
                    m1 += (r1 + r2 * 2.0 + r3 * 2.0 + r4) * (dh / 6.0);
                }
                m1 = orthonormalise(&j.t, &m1);
            }
            pos.push(p);
            kt.push(j.t);
            kdt.push(j.d1);
            km1.push(m1);
        }
        traj.knot_md = knot_md;
        traj.knot_pos = pos;
        traj.knot_t = kt;
        traj.knot_dt = kdt;
        traj.knot_m1 = km1;
        Ok(traj)
    }

    /// The survey this was built from.
    pub fn survey(&self) -> &Survey {
        &self.survey
    }

    /// MD of the first station, m.
    pub fn start_md(&self) -> f64 {
        self.md[0]
    }

    /// MD of the last station, m.
    pub fn total_md(&self) -> f64 {
        self.md[self.md.len() - 1]
    }

    /// Station MDs, m.
    pub fn station_md(&self) -> &[f64] {
        &self.md
    }

    /// MDs of the interpolation nodes: the stations, and the ends of the blends at curvature
    /// steps (k'' may jump at these), m.
    pub fn node_md(&self) -> &[f64] {
        &self.node_md
    }

    /// Index of the interpolation piece containing `md` (clamped).
    fn piece_index(&self, md: f64) -> usize {
        let i = self.node_md.partition_point(|&m| m <= md);
        i.saturating_sub(1).min(self.pieces.len() - 1)
    }

    /// Index of the station interval containing `md` (clamped).
    fn station_index(&self, md: f64) -> usize {
        let i = self.md.partition_point(|&m| m <= md);
        i.saturating_sub(1).min(self.md.len() - 2)
    }

    /// Tangent jet at `md` (inside the survey range).
    fn jet(&self, md: f64) -> TangentJet {
        let piece = &self.pieces[self.piece_index(md)];
        self.jet_in(piece, md)
    }

    fn jet_in(&self, piece: &Piece, md: f64) -> TangentJet {
        let x = (md - piece.s0) * piece.inv_h;
        let c = &piece.c;
        let ih = piece.inv_h;
        // v and its x-derivatives by Horner.
        let v = c[0] + (c[1] + (c[2] + (c[3] + (c[4] + c[5] * x) * x) * x) * x) * x;
        let v1 = c[1] + (c[2] * 2.0 + (c[3] * 3.0 + (c[4] * 4.0 + c[5] * (5.0 * x)) * x) * x) * x;
        let v2 = c[2] * 2.0 + (c[3] * 6.0 + (c[4] * 12.0 + c[5] * (20.0 * x)) * x) * x;
        let v3 = c[3] * 6.0 + (c[4] * 24.0 + c[5] * (60.0 * x)) * x;
        let (v1, v2, v3) = (v1 * ih, v2 * (ih * ih), v3 * (ih * ih * ih));
        // q = v.v and g = q^(-1/2) as jets.
        let q0 = v.dot(&v);
        let q1 = 2.0 * v.dot(&v1);
        let q2 = 2.0 * (v1.dot(&v1) + v.dot(&v2));
        let q3 = 2.0 * (3.0 * v1.dot(&v2) + v.dot(&v3));
        let g0 = 1.0 / q0.sqrt();
        let g3_ = g0 * g0 * g0; // q^-3/2
        let g5_ = g3_ * g0 * g0; // q^-5/2
        let g7_ = g5_ * g0 * g0; // q^-7/2
        let g1 = -0.5 * g3_ * q1;
        let g2 = 0.75 * g5_ * q1 * q1 - 0.5 * g3_ * q2;
        let g3 = -1.875 * g7_ * q1 * q1 * q1 + 2.25 * g5_ * q1 * q2 - 0.5 * g3_ * q3;
        TangentJet {
            t: v * g0,
            d1: v * g1 + v1 * g0,
            d2: v * g2 + v1 * (2.0 * g1) + v2 * g0,
            d3: v * g3 + v1 * (3.0 * g2) + v2 * (3.0 * g1) + v3 * g0,
        }
    }

    /// The smooth trajectory at `md` (clamped to the survey's range).
    pub fn at(&self, md: f64) -> TrajectoryPoint {
        let md = if md.is_nan() {
            self.md[0]
        } else {
            md.clamp(self.md[0], self.total_md())
        };
        let pi = self.piece_index(md);
        let piece = &self.pieces[pi];
        let j = self.jet_in(piece, md);
        let t = j.t;

        // Knot interval.
        let local = ((md - piece.s0) / piece.knot_step).floor();
        let kl = (local.max(0.0) as usize).min(piece.knots - 1) + piece.first_knot;
        let kr = kl + 1;
        let (sl, sr) = (self.knot_md[kl], self.knot_md[kr]);

        // Position: quintic Hermite on the knot interval.
        let h = sr - sl;
        let x = (md - sl) / h;
        let p0 = self.knot_pos[kl];
        let p1 = self.knot_pos[kr];
        let a1 = self.knot_t[kl] * h;
        let b1 = self.knot_t[kr] * h;
        let a2 = self.knot_dt[kl] * (h * h);
        let b2 = self.knot_dt[kr] * (h * h);
        let x2 = x * x;
        let x3 = x2 * x;
        let (h0, h1, h2) = (
            1.0 - 10.0 * x3 + 15.0 * x3 * x - 6.0 * x3 * x2,
            x - 6.0 * x3 + 8.0 * x3 * x - 3.0 * x3 * x2,
            0.5 * x2 - 1.5 * x3 + 1.5 * x3 * x - 0.5 * x3 * x2,
        );
        let y = 1.0 - x;
        let y2 = y * y;
        let y3 = y2 * y;
        let (g0, g1, g2) = (
            1.0 - 10.0 * y3 + 15.0 * y3 * y - 6.0 * y3 * y2,
            y - 6.0 * y3 + 8.0 * y3 * y - 3.0 * y3 * y2,
            0.5 * y2 - 1.5 * y3 + 1.5 * y3 * y - 0.5 * y3 * y2,
        );
        let position = p0 * h0 + a1 * h1 + a2 * h2 + p1 * g0 - b1 * g1 + b2 * g2;

        // Bishop frame carried from the nearest knot by the double reflection method.
        let (kn, pk) = if md - sl <= sr - md {
            (kl, p0)
        } else {
            (kr, p1)
        };
        let m1 = orthonormalise(
            &t,
            &double_reflection(&pk, &self.knot_t[kn], &self.knot_m1[kn], &position, &t),
        );
        let m2 = t.cross(&m1);

        // Bishop curvature vector and derivatives.
        let k1 = j.d1.dot(&m1);
        let k2 = j.d1.dot(&m2);
        let kk = j.d1.norm_squared();
        let dk1 = j.d2.dot(&m1);
        let dk2 = j.d2.dot(&m2);
        let d2k1 = j.d3.dot(&m1) + k1 * kk;
        let d2k2 = j.d3.dot(&m2) + k2 * kk;

        // Frenet.
        let k = kk.sqrt();
        let (torsion, dcurvature, d2curvature, dtorsion) = if k < STRAIGHT_CURVATURE {
            (0.0, 0.0, 0.0, 0.0)
        } else {
            let n = t.dot(&j.d1.cross(&j.d2));
            let tt = n / kk;
            let k12 = j.d1.dot(&j.d2);
            let dk = k12 / k;
            let d2k = (j.d2.norm_squared() + j.d1.dot(&j.d3)) / k - k12 * k12 / (kk * k);
            let dn = t.dot(&j.d1.cross(&j.d3));
            let dt = dn / kk - 2.0 * tt * k12 / kk;
            (tt, dk, d2k, dt)
        };

        let horiz = (t.x * t.x + t.y * t.y).sqrt();
        let inclination = horiz.atan2(t.z);
        let azimuth = if horiz > 0.0 {
            crate::csv_input::normalise_azimuth(t.y.atan2(t.x))
        } else {
            0.0
        };
        TrajectoryPoint {
            md,
            position,
            inclination,
            azimuth,
            tangent: t,
            m1,
            m2,
            k1,
            k2,
            dk1,
            dk2,
            d2k1,
            d2k2,
            curvature: k,
            torsion,
            dcurvature,
            d2curvature,
            dtorsion,
        }
    }

    /// Minimum-curvature positions (north, east, TVD) at the survey stations, m, relative to
    /// the first station.
    pub fn minimum_curvature_positions(&self) -> Vec<Vector3<f64>> {
        self.mc.clone()
    }

    /// Minimum-curvature position at any MD (clamped to the survey), along the circular arc
    /// of its interval, m.
    pub fn minimum_curvature_at(&self, md: f64) -> Vector3<f64> {
        let md = if md.is_nan() {
            self.md[0]
        } else {
            md.clamp(self.md[0], self.total_md())
        };
        let i = self.station_index(md);
        let (t1, t2) = (&self.tangents[i], &self.tangents[i + 1]);
        let beta = self.dogleg[i];
        let f = (md - self.md[i]) / (self.md[i + 1] - self.md[i]);
        // Tangent at the fraction f of the arc (slerp), then the partial arc.
        let tf = slerp(t1, t2, beta, f);
        self.mc[i] + mc_step(t1, &tf, md - self.md[i]).0
    }

    /// Dogleg severity of the minimum-curvature interval containing `md`, rad/m. At a
    /// station, the interval above it (the first interval at the first station).
    pub fn dogleg_severity(&self, md: f64) -> f64 {
        let i = self.md.partition_point(|&m| m < md);
        let i = i.saturating_sub(1).min(self.dogleg.len() - 1);
        self.dogleg[i] / (self.md[i + 1] - self.md[i])
    }

    /// Minimum-curvature dogleg angle of each station interval, rad.
    pub fn doglegs(&self) -> &[f64] {
        &self.dogleg
    }
}

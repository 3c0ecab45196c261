//! Groove geometry: the crescent a round body of radius `r` cuts into a tubing bore of radius
//! `R` (R > r).
//!
//! A body (coupling, rod body or guide) pressed against the wall and worn into it by a depth
//! `d` has its centre at distance `e = R - r + d` from the bore centre. The groove is the part
//! of the body's disk that lies outside the bore disk: a crescent (lune) bounded by the body
//! circle outside and the original bore circle inside. Its area is
//!
//! ```text
//! A(d) = seg_body - seg_bore
//! seg_body = r^2 acos(p / r) - p sqrt(r^2 - p^2),   p = a - e
//! seg_bore = R^2 acos(a / R) - a sqrt(R^2 - a^2),
//! a = (e^2 + R^2 - r^2) / (2 e)                    (distance from the bore centre to the chord)
//! ```
//!
//! i.e. the circular segment of the body beyond the common chord minus the segment of the bore
//! beyond the same chord. This equals `pi r^2 - A_int(r, R, e)` with `A_int` the textbook
//! circle-circle intersection area (tested), but keeps its accuracy for shallow grooves where
//! `pi r^2 - A_int` cancels.
//!
//! Shallow-groove limit: near the contact point the bore is `y = R - x^2 / (2R)` and the worn
//! body `y = R + d - x^2 / (2r)`, so the groove is `h(x) = d - x^2 / (2 r_eff)` thick with
//! `1 / r_eff = 1/r - 1/R`, and
//!
//! ```text
//! A(d) -> (4/3) sqrt(2 r_eff) d^(3/2),   r_eff = r R / (R - r),   as d -> 0.
//! ```
//!
//! `dA/dd` is the length of the common chord `2 sqrt(R^2 - a^2)` (moving the body outward by
//! `dd` adds a strip of that width), which gives Newton's method for the inverse, safeguarded by
//! bisection.

use std::f64::consts::PI;

/// Distance from the bore centre to the common chord, and the half chord length.
fn chord(r: f64, bore_radius: f64, depth: f64) -> (f64, f64) {
    let big_r = bore_radius;
    let e = big_r - r + depth;
    let a = (e * e + big_r * big_r - r * r) / (2.0 * e);
    let h = (big_r * big_r - a * a).max(0.0).sqrt();
    (a, h)
}

/// Area of a circular segment of a circle of radius `radius` cut off by a line at signed
/// distance `p` from its centre (the part on the far side of the line), m2.
fn segment(radius: f64, p: f64) -> f64 {
    let p = p.clamp(-radius, radius);
    radius * radius * (p / radius).acos() - p * (radius * radius - p * p).max(0.0).sqrt()
}

/// Groove (crescent) cross-section area, m2, for a body of radius `r` worn a depth `depth` into
/// a bore of radius `bore_radius` (both m). Requires `0 < r < bore_radius`; `depth` is clamped
/// to `[0, 2 r]` (at `2 r` the whole body is outside the original bore).
pub fn groove_area(r: f64, bore_radius: f64, depth: f64) -> f64 {
    let depth = depth.clamp(0.0, 2.0 * r);
    if depth <= 0.0 {
        return 0.0;
    }
    let (a, _) = chord(r, bore_radius, depth);
    let e = bore_radius - r + depth;
    let area = segment(r, a - e) - segment(bore_radius, a);
    area.clamp(0.0, PI * r * r)
}

/// `dA/dd`: the common chord length, m.
pub fn groove_area_slope(r: f64, bore_radius: f64, depth: f64) -> f64 {
    let (_, h) = chord(r, bore_radius, depth.clamp(0.0, 2.0 * r));
    2.0 * h
}

/// Half the angle (rad, seen from the bore centre) that the groove of depth `depth` spans on
/// the bore circle.
pub fn groove_half_angle(r: f64, bore_radius: f64, depth: f64) -> f64 {
    let (a, h) = chord(r, bore_radius, depth.clamp(0.0, 2.0 * r));
    h.atan2(a)
}

/// Effective radius of the shallow-groove limit, `r R / (R - r)`, m.
pub fn effective_radius(r: f64, bore_radius: f64) -> f64 {
    r * bore_radius / (bore_radius - r)
}

/// Shallow-groove limit of [`groove_area`]: `(4/3) sqrt(2 r_eff) d^(3/2)`, m2.
pub fn groove_area_shallow(r: f64, bore_radius: f64, depth: f64) -> f64 {
    let r_eff = effective_radius(r, bore_radius);
    4.0 / 3.0 * (2.0 * r_eff).sqrt() * depth.max(0.0).powf(1.5)
}

/// Inverse of [`groove_area`]: the depth, m, at which the groove reaches `area` (m2). Newton's
/// method on `A(d) - area` with `dA/dd` = chord length, kept inside a shrinking bisection
/// bracket; converges to 1e-15 m or 200 iterations. Areas at or above `pi r^2` give `2 r`.
pub fn groove_depth(r: f64, bore_radius: f64, area: f64) -> f64 {
    if area <= 0.0 || area.is_nan() {
        return 0.0;
    }
    let max_depth = 2.0 * r;
    if area >= PI * r * r {
        return max_depth;
    }
    // Start from the shallow limit (exact as d -> 0), inverted.
    let r_eff = effective_radius(r, bore_radius);
    let mut d = (3.0 * area / (4.0 * (2.0 * r_eff).sqrt())).powf(2.0 / 3.0);
    let (mut lo, mut hi) = (0.0_f64, max_depth);
    d = d.clamp(lo, hi);
    for _ in 0..200 {
        let f = groove_area(r, bore_radius, d) - area;
        if f > 0.0 {
            hi = d;
        } else {
            lo = d;
        }
        let slope = groove_area_slope(r, bore_radius, d);
        let mut next = if slope > 0.0 {
            d - f / slope
        } else {
            0.5 * (lo + hi)
        };
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - d).abs() <= 1e-15 || hi - lo <= 1e-15 {
            return next;
        }
        d = next;
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Textbook area of intersection of two disks of radii r, R with centres e apart.
    fn intersection_area(r: f64, big_r: f64, e: f64) -> f64 {
        if e >= r + big_r {
            return 0.0;
        }
        if e <= (big_r - r).abs() {
            return PI * r.min(big_r).powi(2);
        }
        let t1 = r * r * ((e * e + r * r - big_r * big_r) / (2.0 * e * r)).acos();
        let t2 = big_r * big_r * ((e * e + big_r * big_r - r * r) / (2.0 * e * big_r)).acos();
        let t3 =
            0.5 * ((-e + r + big_r) * (e + r - big_r) * (e - r + big_r) * (e + r + big_r)).sqrt();
        t1 + t2 - t3
    }

    /// Independent quadrature: for each x across the body, the length of the body's vertical
    /// chord lying outside the bore.
    fn quadrature_area(r: f64, big_r: f64, d: f64) -> f64 {
        let e = big_r - r + d;
        let n = 200_000;
        let dx = 2.0 * r / n as f64;
        let mut sum = 0.0;
        for i in 0..n {
            let x = -r + (i as f64 + 0.5) * dx;
            let s = (r * r - x * x).max(0.0).sqrt();
            let top = e + s;
            let bottom = e - s;
            let bore = if x.abs() < big_r {
                (big_r * big_r - x * x).sqrt()
            } else {
                f64::NEG_INFINITY
            };
            sum += (top - bottom.max(bore)).max(0.0) * dx;
        }
        sum
    }

    const R_BORE: f64 = 0.031; // 62 mm ID
    const R_COUPLING: f64 = 0.023; // 46 mm coupling

    #[test]
    fn crescent_equals_circle_intersection_complement() {
        let (mut worst, mut worst_q) = (0.0_f64, 0.0_f64);
        for &r in &[0.011, R_COUPLING, 0.029] {
            for &d in &[1e-4, 5e-4, 1e-3, 2.75e-3, 5e-3, 1e-2, r, 1.5 * r] {
                let exact = PI * r * r - intersection_area(r, R_BORE, R_BORE - r + d);
                let ours = groove_area(r, R_BORE, d);
                let rel = (ours - exact).abs() / exact;
                assert!(rel < 1e-9, "r={r} d={d}: {ours} vs {exact} (rel {rel:e})");
                worst = worst.max(rel);
                let quad = quadrature_area(r, R_BORE, d);
                let relq = (ours - quad).abs() / quad;
                assert!(
                    relq < 1e-5,
                    "r={r} d={d}: {ours} vs quadrature {quad} (rel {relq:e})"
                );
                worst_q = worst_q.max(relq);
            }
        }
        eprintln!(
            "crescent vs circle intersection: max rel {worst:.2e}; vs quadrature: {worst_q:.2e}"
        );
    }

    #[test]
    fn shallow_limit_is_four_thirds_sqrt_two_reff_d_three_halves() {
        // Relative error of the limit must vanish linearly in d (next term O(d^{5/2})).
        let mut prev: Option<f64> = None;
        for k in 0..6 {
            let d = 1e-3 / 4f64.powi(k);
            let exact = groove_area(R_COUPLING, R_BORE, d);
            let lim = groove_area_shallow(R_COUPLING, R_BORE, d);
            let rel = (exact - lim).abs() / exact;
            eprintln!("shallow limit d = {d:.3e} m: rel error {rel:.3e}");
            if let Some(p) = prev {
                let ratio = p / rel;
                assert!(
                    (ratio - 4.0).abs() < 0.2,
                    "d={d}: error ratio {ratio}, want 4 (first order)"
                );
            }
            prev = Some(rel);
        }
        assert!(prev.is_some_and(|p| p < 1e-4));
    }

    #[test]
    fn depth_inverts_area() {
        for &r in &[0.011, R_COUPLING, 0.030] {
            for &d in &[1e-7, 1e-5, 1e-4, 1e-3, 2.755e-3, 8e-3, 0.02, 1.9 * r] {
                let a = groove_area(r, R_BORE, d);
                let back = groove_depth(r, R_BORE, a);
                assert!(
                    (back - d).abs() <= 1e-12 + 1e-9 * d,
                    "r={r} d={d} back={back}"
                );
            }
        }
        assert!(groove_depth(R_COUPLING, R_BORE, 0.0).abs() < 1e-300);
        assert!((groove_depth(R_COUPLING, R_BORE, 1.0) - 2.0 * R_COUPLING).abs() < 1e-15);
    }

    #[test]
    fn slope_is_chord_length_by_finite_difference() {
        for &d in &[1e-4, 1e-3, 4e-3, 0.02] {
            let h = 1e-8;
            let fd = (groove_area(R_COUPLING, R_BORE, d + h)
                - groove_area(R_COUPLING, R_BORE, d - h))
                / (2.0 * h);
            let s = groove_area_slope(R_COUPLING, R_BORE, d);
            assert!((fd - s).abs() / s < 1e-5, "d={d}: fd {fd} vs chord {s}");
        }
    }
}

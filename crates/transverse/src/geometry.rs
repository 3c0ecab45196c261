//! Borehole geometry as the transverse model reads it: a fine uniform MD table of the Bishop
//! curvature components (k1, k2) and the components of "down" on the Bishop normals m1, m2,
//! with O(1) linear-interpolation lookup (model 1 evaluates it at s_w(t) for every node at
//! every Runge-Kutta stage).

use rodwear_well::Trajectory;

use crate::error::TransverseError;

/// Geometry of the borehole axis at one MD, in the Bishop (rotation-minimising) frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GeometrySample {
    /// Curvature vector components: d tangent / ds = k1 m1 + k2 m2, 1/m.
    pub k1: f64,
    pub k2: f64,
    /// m1 . down and m2 . down: the gravity direction on the normal plane (erratum 2).
    pub down1: f64,
    pub down2: f64,
}

impl GeometrySample {
    /// Angle from the high side of the hole of the direction (cos theta m1 + sin theta m2),
    /// rad in [0, 2 pi), measured positive from the high side towards tangent x high side
    /// (clockwise looking down the hole, i.e. towards the right side). In a vertical section
    /// (no high side) the angle is measured from m1.
    pub fn angle_from_high_side(&self, theta: f64) -> f64 {
        let (h1, h2) = (-self.down1, -self.down2);
        let norm = h1.hypot(h2);
        let (h1, h2) = if norm > 1e-9 {
            (h1 / norm, h2 / norm)
        } else {
            (1.0, 0.0)
        };
        let (e1, e2) = (theta.cos(), theta.sin());
        let a = (h1 * e2 - h2 * e1).atan2(h1 * e1 + h2 * e2);
        if a < 0.0 {
            a + std::f64::consts::TAU
        } else {
            a
        }
    }
}

/// Uniform MD table of [`GeometrySample`]s: the hole in the Bishop frame. (The longitudinal
/// model reads TVD, tangent and curvature vector from its own table,
/// `rodwear_longitudinal::AxialGeometryTable`.)
#[derive(Debug, Clone)]
pub struct GeometryTable {
    md_start: f64,
    step: f64,
    inv_step: f64,
    samples: Vec<GeometrySample>,
}

impl GeometryTable {
    /// Tabulate `f` from `md_start` to `md_end` every `step` m (both ends included).
    pub fn from_fn(
        md_start: f64,
        md_end: f64,
        step: f64,
        mut f: impl FnMut(f64) -> GeometrySample,
    ) -> Result<GeometryTable, TransverseError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(TransverseError::BadParameter {
                name: "geometry table step",
                value: step,
                expected: "> 0 m",
            });
        }
        if !(md_end.is_finite() && md_start.is_finite() && md_end > md_start) {
            return Err(TransverseError::BadParameter {
                name: "geometry table end",
                value: md_end,
                expected: "> start",
            });
        }
        let n = ((md_end - md_start) / step).ceil() as usize + 1;
        let samples = (0..n).map(|i| f(md_start + i as f64 * step)).collect();
        Ok(GeometryTable {
            md_start,
            step,
            inv_step: 1.0 / step,
            samples,
        })
    }

    /// Tabulate a smooth trajectory from MD 0 to `md_end` every `step` m.
    pub fn from_trajectory(
        trajectory: &Trajectory,
        md_end: f64,
        step: f64,
    ) -> Result<GeometryTable, TransverseError> {
        Self::from_fn(0.0, md_end, step, |md| {
            let p = trajectory.at(md);
            GeometrySample {
                k1: p.k1,
                k2: p.k2,
                down1: p.m1[2],
                down2: p.m2[2],
            }
        })
    }

    /// A table of one constant sample (constant-curvature arc, straight inclined section).
    pub fn constant(md_end: f64, sample: GeometrySample) -> GeometryTable {
        GeometryTable {
            md_start: 0.0,
            step: md_end.max(1.0),
            inv_step: 1.0 / md_end.max(1.0),
            samples: vec![sample, sample],
        }
    }

    /// The geometry at `md`, linearly interpolated, clamped to the table's range.
    #[inline]
    pub fn at(&self, md: f64) -> GeometrySample {
        let last = self.samples.len() - 1;
        let pos = ((md - self.md_start) * self.inv_step).max(0.0);
        let i = (pos as usize).min(last.saturating_sub(1));
        let f = (pos - i as f64).min(1.0);
        let a = &self.samples[i];
        let b = &self.samples[(i + 1).min(last)];
        GeometrySample {
            k1: a.k1 + f * (b.k1 - a.k1),
            k2: a.k2 + f * (b.k2 - a.k2),
            down1: a.down1 + f * (b.down1 - a.down1),
            down2: a.down2 + f * (b.down2 - a.down2),
        }
    }

    /// Table spacing, m.
    pub fn step(&self) -> f64 {
        self.step
    }
    /// Largest |k| in the table, 1/m.
    pub fn max_curvature(&self) -> f64 {
        self.samples
            .iter()
            .map(|s| s.k1.hypot(s.k2))
            .fold(0.0, f64::max)
    }
}

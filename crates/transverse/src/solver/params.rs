//! Parameters of the transverse model and its restraint.

use rodwear_well::{ContactForceRule, TransverseModel, Well};

use crate::error::TransverseError;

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
    /// threshold, see [`TransverseSolver::step`](super::TransverseSolver::step)). Default 1 mm/s.
    pub impact_speed_floor: f64,
    /// A node found this many clearances from the axis in one step has diverged. Default 10.
    pub divergence_factor: f64,
    /// A transverse speed above this has diverged (the wall bounds real ones to well under
    /// 1 m/s; a blow-up kept inside the tubing by the restraint still shows here), m/s.
    /// Default 50 m/s.
    pub divergence_speed: f64,
    /// Smallest automatic time step accepted, s
    /// ([`TransverseSolver::checked_time_step`](super::TransverseSolver::checked_time_step)).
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

    pub(super) fn validate(&self) -> Result<(), TransverseError> {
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

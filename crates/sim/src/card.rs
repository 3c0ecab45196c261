//! A measured surface card as the axial loading of the transverse models: the diagnostic
//! analysis of `rodwear-card` (the damped wave equation marched down from the measured
//! polished-rod position and load) gives the displacement and effective force of every rod
//! node over one period, played back instead of the predictive longitudinal model's cycle.

use rodwear_card::{diagnose, CardError, DiagnosticOptions, DownholeCard, SurfaceCard};
use rodwear_longitudinal::AxialSnapshot;
use rodwear_well::{Trajectory, Well};

use crate::run::AxialCycle;

/// The diagnostic of a measured card, played back as an [`AxialCycle`].
#[derive(Debug, Clone)]
pub struct CardLoading {
    downhole: DownholeCard,
    /// Highest plunger position (up from the bottom) of the cycle, m: the pump position of
    /// a snapshot is measured down from it.
    pump_top: f64,
}

impl CardLoading {
    /// Diagnose `card` on `well`.
    pub fn new(
        well: &Well,
        trajectory: &Trajectory,
        card: &SurfaceCard,
    ) -> Result<Self, CardError> {
        let d = diagnose(well, trajectory, card, DiagnosticOptions::default())?;
        Ok(Self::from_downhole(d.downhole))
    }

    /// Play back a diagnostic already made.
    pub fn from_downhole(downhole: DownholeCard) -> Self {
        let pump_top = downhole
            .pump_position
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        CardLoading { downhole, pump_top }
    }

    /// The diagnostic's result.
    pub fn downhole(&self) -> &DownholeCard {
        &self.downhole
    }
}

impl AxialCycle for CardLoading {
    fn period(&self) -> f64 {
        self.downhole.period
    }

    /// The state at `t` from the card's first sample, linear between the diagnostic's time
    /// columns; velocities by central differences in time. The true force is not separated
    /// from the effective force here (the transverse models use the effective force only):
    /// `true_force` holds the effective force.
    fn snapshot(&self, t: f64) -> AxialSnapshot {
        let d = &self.downhole;
        let nt = d.n_t();
        let nx = d.x.len();
        let dt = d.period / nt as f64;
        let (n0, n1, f) = rodwear_card::diagnostic::periodic_columns(nt, d.period, t);
        let col = |v: &[f64], i: usize, n: usize| v[i * nt + n];
        let lerp = |v: &[f64], i: usize| (1.0 - f) * col(v, i, n0) + f * col(v, i, n1);
        // Central difference at a column, then linear between columns.
        let speed = |i: usize, n: usize| {
            let next = col(&d.displacement, i, (n + 1) % nt);
            let prev = col(&d.displacement, i, (n + nt - 1) % nt);
            (next - prev) / (2.0 * dt)
        };
        let mut displacement = Vec::with_capacity(nx);
        let mut effective_force = Vec::with_capacity(nx);
        let mut velocity = Vec::with_capacity(nx);
        for i in 0..nx {
            displacement.push(lerp(&d.displacement, i));
            effective_force.push(lerp(&d.effective_force, i));
            velocity.push((1.0 - f) * speed(i, n0) + f * speed(i, n1));
        }
        AxialSnapshot {
            time: t,
            polished_rod_position: displacement[0],
            polished_rod_velocity: velocity[0],
            polished_rod_load: effective_force[0],
            pump_position: self.pump_top - d.pump_position_at(t),
            pump_load: d.pump_load_at(t),
            x: d.x.clone(),
            true_force: effective_force.clone(),
            effective_force,
            displacement,
            velocity,
        }
    }
}

//! What the transverse solver shows after each step, and the observers that watch it.
//!
//! [`crate::TransverseSolver::advance_observed`] hands a [`StepFrame`] to a [`StepObserver`]
//! after every RK4 step; the statistics, contact map, snapshot and monitor recorders of
//! [`crate::stats`] are observers, and so is any `FnMut(&StepFrame)` closure. An observer
//! only reads: it cannot change the solution.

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

/// Something that watches the transverse solution step by step (statistics, tables, wear).
///
/// ```
/// use rodwear_transverse::{StepFrame, StepObserver};
///
/// /// Counts the steps and the simulated time it saw.
/// #[derive(Default)]
/// struct Count { steps: usize, time: f64 }
///
/// impl StepObserver for Count {
///     fn observe(&mut self, frame: &StepFrame<'_>) {
///         self.steps += 1;
///         self.time += frame.dt;
///     }
/// }
/// ```
pub trait StepObserver {
    /// Called once after every step with the state at its end.
    fn observe(&mut self, frame: &StepFrame<'_>);
}

/// Any closure taking a frame is an observer.
impl<F> StepObserver for F
where
    F: FnMut(&StepFrame<'_>) + ?Sized,
{
    fn observe(&mut self, frame: &StepFrame<'_>) {
        self(frame)
    }
}

/// An observer that may be absent (a recorder that was not asked for).
impl<T: StepObserver> StepObserver for Option<T> {
    fn observe(&mut self, frame: &StepFrame<'_>) {
        if let Some(o) = self {
            o.observe(frame);
        }
    }
}

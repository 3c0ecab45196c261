//! rodwear-longitudinal: polished-rod motion u_s(t) and the damped wave equation of a tapered
//! rod string in a deviated well. Produces the axial loading the transverse model reads.
//!
//! API CONTRACT (shared with rodwear-transverse and rodwear-sim; implementation to be completed).

/// The longitudinal state at one instant, on the longitudinal grid. This is what the
/// transverse model reads, whether it comes live from the solver (FMU) or is played back from
/// one periodic cycle (CLI).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AxialSnapshot {
    /// Time, s.
    pub time: f64,
    /// Polished-rod displacement u_s, m, positive down from the top of the stroke (eq. 16).
    pub polished_rod_position: f64,
    /// Polished-rod velocity du_s/dt, m/s, positive down.
    pub polished_rod_velocity: f64,
    /// Polished-rod load, N (tension positive).
    pub polished_rod_load: f64,
    /// Pump (plunger) displacement, m, positive down from its top position.
    pub pump_position: f64,
    /// Axial load on the bottom of the string P(t), N, tension positive.
    pub pump_load: f64,
    /// Rod material coordinate of each grid node: distance along the rod from its top
    /// (the polished-rod clamp end of the first taper), m. Increasing; last = string length.
    pub x: Vec<f64>,
    /// True axial force at each node, N, tension positive.
    pub true_force: Vec<f64>,
    /// Effective axial force (true force + fluid pressure x rod area), N, tension positive.
    /// The transverse model uses this one (buckling and side load are governed by it).
    pub effective_force: Vec<f64>,
    /// Axial displacement of each node from its static reference, m, positive down.
    pub displacement: Vec<f64>,
    /// Axial velocity of each node, m/s, positive down.
    pub velocity: Vec<f64>,
}

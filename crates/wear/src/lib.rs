//! rodwear-wear: contact work -> tubing wear (White-Dawson / Archard), groove depth from the
//! crescent geometry, wear life and remaining burst strength.
//!
//! API CONTRACT (shared with rodwear-sim, which feeds the accumulator every transverse step;
//! implementation to be completed).

pub use rodwear_well::ContactBody;

/// A transverse node as the wear model sees it (fixed for a run).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactNode {
    /// Rod material coordinate (distance along the rod from its top), m.
    pub x: f64,
    pub body: ContactBody,
    /// Length of rod this node stands for (tributary length), m; for a coupling or guide
    /// node, the length of the coupling or guide.
    pub length: f64,
    /// Radius of the body touching the tubing, m.
    pub radius: f64,
    /// Wear factor of the tubing against this body, 1/Pa.
    pub tubing_wear_factor: f64,
}

/// The contact state of every node over one transverse time step, in node order.
#[derive(Debug, Clone, Copy)]
pub struct ContactFrame<'a> {
    /// Time at the end of the step, s.
    pub time: f64,
    /// Step length, s.
    pub dt: f64,
    /// MD of each node at this time (s_w = x - (S - u_s(t))), m.
    pub md: &'a [f64],
    /// Contact force per length, N/m, averaged over the step (impulses spread over dt; the
    /// physical rule of physics.md erratum 7). Zero when not in contact.
    pub force_per_length: &'a [f64],
    /// Contact angle from the high side of the hole, rad, in [0, 2 pi).
    pub angle_from_high_side: &'a [f64],
    /// Axial sliding speed of each node against the tubing, m/s (signed, positive down).
    pub axial_velocity: &'a [f64],
}

//! The longitudinal crate's error.

use rodwear_well::InputError;

/// What can go wrong in the longitudinal model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LongitudinalError {
    /// Something in the well description the longitudinal model cannot use (a conventional
    /// geometry that does not assemble, a measured motion that cannot be made periodic, a
    /// fillage outside (0, 1], ...). The CLI reports it as bad input (exit status 2).
    #[error("{0}")]
    Input(#[from] InputError),
    /// The explicit wave-equation solution blew up.
    #[error(
        "longitudinal solution diverged at node {node} (rod coordinate {x_m:.2} m, MD {md_m:.2} m) at t = {time_s:.4} s: {what}"
    )]
    Diverged {
        node: usize,
        x_m: f64,
        md_m: f64,
        time_s: f64,
        what: String,
    },
    /// A step was asked for with a time step or boundary position that is not usable.
    #[error("invalid step request: {0}")]
    InvalidStep(String),
}

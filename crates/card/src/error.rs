//! The crate's one error type.

use rodwear_longitudinal::LongitudinalError;
use rodwear_well::InputError;

/// What can go wrong reading a card or running the diagnostic.
#[derive(Debug, thiserror::Error)]
pub enum CardError {
    /// Something the user wrote (card CSV or well.toml): file, line and field.
    #[error("{0}")]
    Input(#[from] InputError),
    /// The well could not be set up for the rod-string model.
    #[error("{0}")]
    Longitudinal(#[from] LongitudinalError),
    /// A file could not be read or written (not produced by [`crate::read_card`], which reports
    /// an unreadable card as [`CardError::Input`], the reason in words).
    #[error("{path}: {source}")]
    Io {
        path: std::path::PathBuf,
        source: std::io::Error,
    },
    /// The side-load (friction) iteration at one node and instant did not converge.
    #[error(
        "friction iteration did not converge at x = {x_m:.1} m, t = {time_s:.3} s after {iterations} iterations (last change {change_n:.3e} N)"
    )]
    FrictionNotConverged {
        x_m: f64,
        time_s: f64,
        iterations: usize,
        change_n: f64,
    },
    /// The optimiser of the card fit failed (its own message).
    #[error("card fit: {0}")]
    Fit(String),
    /// The downward march produced a non-finite value (the card is inconsistent with the
    /// string, e.g. a unit mix-up).
    #[error("diagnostic diverged at x = {x_m:.1} m, t = {time_s:.3} s: {what}")]
    Diverged { x_m: f64, time_s: f64, what: String },
}

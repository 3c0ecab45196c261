//! The driver's error: one variant per layer, wrapping theirs.

use rodwear_longitudinal::LongitudinalError;
use rodwear_transverse::TransverseError;
use rodwear_wear::WearError;
use rodwear_well::InputError;

impl From<rodwear_card::CardError> for SimError {
    fn from(e: rodwear_card::CardError) -> Self {
        match e {
            rodwear_card::CardError::Input(i) => SimError::Input(i),
            rodwear_card::CardError::Longitudinal(l) => SimError::Longitudinal(l),
            other => SimError::Card(other.to_string()),
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// An option of the run is out of range.
    #[error("option {name} = {value}: {expected}")]
    BadOption {
        name: &'static str,
        value: String,
        expected: &'static str,
    },
    /// A communication step that would take more internal steps than one call may run.
    #[error("a step of {step_s} s needs about {steps:.3e} internal steps of {internal_s:.3e} s; one step may take at most {max} ({max_step_s:.3} s): split it")]
    StepTooLong {
        step_s: f64,
        steps: f64,
        internal_s: f64,
        max: usize,
        max_step_s: f64,
    },
    /// An outside drive asked for a polished-rod speed beyond any pumping unit's.
    #[error("the polished-rod input moves at {speed_m_per_s:.3} m/s over the step ending at t = {time_s} s, faster than {max} m/s (pumping units reach some 5 m/s): a jump or a unit error in the input signal?")]
    InputTooFast {
        time_s: f64,
        speed_m_per_s: f64,
        max: f64,
    },
    /// Bad input found while building the run (e.g. the survey cannot make a trajectory).
    #[error("{0}")]
    Input(#[from] InputError),
    /// The longitudinal model failed (bad input it detected, or no periodic state).
    #[error("longitudinal model: {0}")]
    Longitudinal(#[from] LongitudinalError),
    /// The transverse model failed (bad mesh or parameters, divergence with node and time).
    #[error("transverse model: {0}")]
    Transverse(#[from] TransverseError),
    /// The measured card's diagnostic failed (other than by bad input, which is `Input`).
    #[error("card diagnostic: {0}")]
    Card(String),
    /// The wear model could not be set up.
    #[error("wear model: {0}")]
    Wear(#[from] WearError),
}

//! What the FMU steps: a [`CoSimModel`] built from the parameters at the end of
//! initialisation. The C API only talks to this trait.

use std::path::PathBuf;

use crate::variables::CONTACT_BINS;

/// Parameters as set through the FMI API, applied at `fmi2ExitInitializationMode`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelConfig {
    /// Well folder or well.toml, resolved (the default well already replaced by its path in
    /// the resources folder).
    pub well: PathBuf,
    /// Transverse model 1, 2 or 3 in place of well.toml's; `None`: well.toml's.
    pub model: Option<i32>,
    /// Target transverse node spacing, m, in place of well.toml's; `None`: well.toml's.
    pub node_spacing: Option<f64>,
    /// The well's pumping-unit model drives (true) or the input does (false).
    pub use_internal_unit: bool,
}

/// How the polished rod moves during one model step: the simulation's own type
/// (`Internal`: the well's pumping unit; `PolishedRod { position_m }`: reached at the end of
/// the step, m, positive down from the top of the stroke, at constant speed through it).
pub use rodwear_sim::Drive;

/// Outputs of the model at its current time.
#[derive(Debug, Clone, PartialEq)]
pub struct Outputs {
    pub polished_rod_displacement: f64,
    pub polished_rod_load: f64,
    pub pump_load: f64,
    pub max_contact_force: f64,
    pub max_contact_md: f64,
    pub couplings_in_contact: i32,
    pub tubing_wear_depth_max: f64,
    /// Length of each contact-force bin, m.
    pub contact_bin_length: f64,
    /// Bin-averaged contact force per length, N/m (see [`CONTACT_BINS`]).
    pub contact_force: [f64; CONTACT_BINS],
}

impl Default for Outputs {
    fn default() -> Self {
        Outputs {
            polished_rod_displacement: 0.0,
            polished_rod_load: 0.0,
            pump_load: 0.0,
            max_contact_force: 0.0,
            max_contact_md: 0.0,
            couplings_in_contact: 0,
            tubing_wear_depth_max: 0.0,
            contact_bin_length: 0.0,
            contact_force: [0.0; CONTACT_BINS],
        }
    }
}

/// Errors of building or stepping the model; the C layer logs them and returns fmi2Error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error("well folder not found: {}", .path.display())]
    WellNotFound { path: PathBuf },
    #[error("{0}")]
    Input(String),
    #[error("model {model} is not 1, 2 or 3")]
    BadModel { model: i32 },
    #[error("node_spacing {value} m must be positive and finite")]
    BadNodeSpacing { value: f64 },
    #[error("simulation failed: {0}")]
    Simulation(String),
}

/// A model the FMU can step with the master's communication steps.
pub trait CoSimModel: Send {
    /// Advance by `dt` > 0 seconds (any size; the model sub-steps as it needs).
    fn step(&mut self, dt: f64, drive: Drive) -> Result<(), ModelError>;
    /// Outputs at the current time, except `tubing_wear_depth_max` (left 0): cheap, read
    /// after a step only when the master reads an output.
    fn outputs(&self) -> Outputs;
    /// `tubing_wear_depth_max` at the current time (expensive: it finishes the wear
    /// accumulator), read only when the master reads that variable.
    fn tubing_wear_depth(&self) -> f64;
    /// A deep copy (for fmi2GetFMUstate).
    fn clone_box(&self) -> Box<dyn CoSimModel>;
    /// The transverse model and target node spacing the model runs with (the parameters'
    /// where set, else well.toml's).
    fn transverse(&self) -> Transverse;
}

/// The transverse settings a model was built with, and where each came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transverse {
    /// Transverse model 1, 2 or 3.
    pub model: i32,
    /// Target node spacing, m.
    pub node_spacing: f64,
    /// `model` is the FMU parameter's (true) or well.toml's (false).
    pub model_from_parameter: bool,
    /// `node_spacing` is the FMU parameter's (true) or well.toml's (false).
    pub node_spacing_from_parameter: bool,
}

/// Build the model for a configuration: [`crate::sim_model::SimModel`], the coupled
/// simulation of `rodwear-sim`.
pub fn build(config: &ModelConfig) -> Result<Box<dyn CoSimModel>, ModelError> {
    if let Some(model) = config.model.filter(|m| !(1..=3).contains(m)) {
        return Err(ModelError::BadModel { model });
    }
    if let Some(value) = config.node_spacing.filter(|x| !(x.is_finite() && *x > 0.0)) {
        return Err(ModelError::BadNodeSpacing { value });
    }
    if !config.well.exists() {
        return Err(ModelError::WellNotFound {
            path: config.well.clone(),
        });
    }
    Ok(Box::new(crate::sim_model::SimModel::build(config)?))
}

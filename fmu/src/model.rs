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
    /// Transverse model 1, 2 or 3.
    pub model: i32,
    /// Target transverse node spacing, m.
    pub node_spacing: f64,
    /// The well's pumping-unit model drives (true) or the input does (false).
    pub use_internal_unit: bool,
}

/// How the polished rod moves during one model step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// The well's own pumping-unit model.
    Internal,
    /// The polished rod reaches `position_m` (m, positive down from the top of the stroke) at
    /// the end of the step, moving at constant speed through the step.
    PolishedRod { position_m: f64 },
}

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
    /// Outputs at the current time.
    fn outputs(&self) -> Outputs;
    /// A deep copy (for fmi2GetFMUstate).
    fn clone_box(&self) -> Box<dyn CoSimModel>;
}

/// Build the model for a configuration.
pub fn build(config: &ModelConfig) -> Result<Box<dyn CoSimModel>, ModelError> {
    if !(1..=3).contains(&config.model) {
        return Err(ModelError::BadModel {
            model: config.model,
        });
    }
    if !(config.node_spacing.is_finite() && config.node_spacing > 0.0) {
        return Err(ModelError::BadNodeSpacing {
            value: config.node_spacing,
        });
    }
    if !config.well.exists() {
        return Err(ModelError::WellNotFound {
            path: config.well.clone(),
        });
    }
    Ok(Box::new(StandIn::new(config)))
}

/// A stand-in used until the coupled simulation lands: the pump as one mass on the rod's
/// spring, driven by a harmonic unit (6 m, 6 spm) or by the input.
#[derive(Debug, Clone)]
struct StandIn {
    time: f64,
    stroke: f64,
    omega: f64,
    rod_top: f64,
    pump: f64,
    pump_velocity: f64,
    stiffness: f64,
    mass: f64,
    damping: f64,
    weight: f64,
    wear: f64,
    length: f64,
    use_internal: bool,
}

impl StandIn {
    fn new(config: &ModelConfig) -> Self {
        StandIn {
            time: 0.0,
            stroke: 6.0,
            omega: 2.0 * std::f64::consts::PI * 0.1,
            rod_top: 0.0,
            pump: 0.0,
            pump_velocity: 0.0,
            stiffness: 2.0e4,
            mass: 3.9e3,
            damping: 2.0e3,
            weight: 3.0e4,
            wear: 0.0,
            length: 1305.0,
            use_internal: config.use_internal_unit,
        }
    }
}

impl CoSimModel for StandIn {
    fn step(&mut self, dt: f64, drive: Drive) -> Result<(), ModelError> {
        let n = (dt / 1e-3).ceil().max(1.0) as usize;
        let h = dt / n as f64;
        let start_top = self.rod_top;
        for i in 0..n {
            let t = self.time + h;
            self.rod_top = match (drive, self.use_internal) {
                (Drive::PolishedRod { position_m }, false) => {
                    start_top + (position_m - start_top) * (i + 1) as f64 / n as f64
                }
                _ => 0.5 * self.stroke * (1.0 - (self.omega * t).cos()),
            };
            let force =
                self.stiffness * (self.rod_top - self.pump) - self.damping * self.pump_velocity;
            self.pump_velocity += h * force / self.mass;
            self.pump += h * self.pump_velocity;
            self.wear += h * 1e-12 * force.abs();
            self.time = t;
        }
        Ok(())
    }

    fn outputs(&self) -> Outputs {
        let pump_load = self.stiffness * (self.rod_top - self.pump);
        let mut contact_force = [0.0; CONTACT_BINS];
        for (i, f) in contact_force.iter_mut().enumerate() {
            *f = (pump_load.abs() * 1e-3) * (1.0 + i as f64).recip();
        }
        Outputs {
            polished_rod_displacement: self.rod_top,
            polished_rod_load: self.weight + pump_load,
            pump_load,
            max_contact_force: contact_force[0],
            max_contact_md: 0.5 * self.length / CONTACT_BINS as f64,
            couplings_in_contact: (pump_load.abs() / 1e3) as i32,
            tubing_wear_depth_max: self.wear,
            contact_bin_length: self.length / CONTACT_BINS as f64,
            contact_force,
        }
    }

    fn clone_box(&self) -> Box<dyn CoSimModel> {
        Box::new(self.clone())
    }
}

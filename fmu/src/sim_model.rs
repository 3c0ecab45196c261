//! The FMU's model: `rodwear_sim::Simulation`, the same coupled longitudinal + transverse +
//! wear driver the CLI uses, behind [`CoSimModel`].

use rodwear_sim::{SimOptions, Simulation};
use rodwear_well::{load_well, TransverseModel};

use crate::model::{CoSimModel, Drive, ModelConfig, ModelError, Outputs};
use crate::variables::CONTACT_BINS;

/// `rodwear_sim::Simulation` stepped by the FMU.
#[derive(Clone)]
pub struct SimModel {
    sim: Simulation,
}

impl SimModel {
    /// Load the well, apply the FMU's parameters over well.toml's, and build the simulation.
    pub fn build(config: &ModelConfig) -> Result<SimModel, ModelError> {
        let model =
            TransverseModel::from_number(i64::from(config.model)).ok_or(ModelError::BadModel {
                model: config.model,
            })?;
        let mut well = load_well(&config.well).map_err(|e| ModelError::Input(e.to_string()))?;
        well.transverse.model = model;
        well.transverse.node_spacing = config.node_spacing;
        // The FMU's parameters replace well.toml's: the well must pass its checks again.
        well.validate().map_err(|e| {
            ModelError::Input(format!(
                "{e} (the FMU's parameters over {})",
                well.toml_path.display()
            ))
        })?;
        let opts = SimOptions {
            model: Some(model),
            depth_bins: CONTACT_BINS,
            ..SimOptions::default()
        };
        let sim =
            Simulation::new(&well, &opts).map_err(|e| ModelError::Simulation(e.to_string()))?;
        Ok(SimModel { sim })
    }
}

impl CoSimModel for SimModel {
    fn step(&mut self, dt: f64, drive: Drive) -> Result<(), ModelError> {
        self.sim
            .step(dt, drive)
            .map_err(|e| ModelError::Simulation(e.to_string()))
    }

    fn outputs(&self) -> Outputs {
        let o = self.sim.outputs_without_wear();
        let mut contact_force = [0.0; CONTACT_BINS];
        for (to, from) in contact_force.iter_mut().zip(&o.contact_force_bins_n_per_m) {
            *to = *from;
        }
        Outputs {
            polished_rod_displacement: o.polished_rod_position_m,
            polished_rod_load: o.polished_rod_load_n,
            pump_load: o.pump_load_n,
            max_contact_force: o.max_contact_force_n_per_m,
            max_contact_md: o.max_contact_md_m,
            couplings_in_contact: i32::try_from(o.couplings_in_contact).unwrap_or(i32::MAX),
            tubing_wear_depth_max: 0.0,
            contact_bin_length: o.bin_bottom_md_m.first().copied().unwrap_or(0.0),
            contact_force,
        }
    }

    fn tubing_wear_depth(&self) -> f64 {
        self.sim.tubing_wear_depth()
    }

    fn clone_box(&self) -> Box<dyn CoSimModel> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(node_spacing: f64) -> ModelConfig {
        ModelConfig {
            well: std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../wells/paper-example"),
            model: 1,
            node_spacing,
            use_internal_unit: true,
        }
    }

    #[test]
    fn a_node_spacing_longer_than_a_rod_is_refused_naming_the_field() {
        match SimModel::build(&config(100.0)) {
            Err(ModelError::Input(m)) => {
                assert!(
                    m.starts_with("transverse.node_spacing: 100 m is longer than a rod"),
                    "{m}"
                );
                assert!(m.contains("paper-example"), "{m}");
            }
            Err(e) => panic!("wrong error: {e}"),
            Ok(_) => panic!("accepted a node spacing of 100 m"),
        }
    }
}

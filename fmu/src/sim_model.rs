//! The FMU's model: `rodwear_sim::Simulation`, the same coupled longitudinal + transverse +
//! wear driver the CLI uses, behind [`CoSimModel`].

use rodwear_sim::{SimOptions, Simulation};
use rodwear_well::{load_well, TransverseModel};

use crate::model::{CoSimModel, Drive, ModelConfig, ModelError, Outputs, Transverse};
use crate::variables::CONTACT_BINS;

/// `rodwear_sim::Simulation` stepped by the FMU.
#[derive(Clone)]
pub struct SimModel {
    sim: Simulation,
    transverse: Transverse,
}

impl SimModel {
    /// Load the well and build the simulation. The FMU's `model` and `node_spacing` replace
    /// well.toml's only where the master set them (`Some`); otherwise the well's stand.
    pub fn build(config: &ModelConfig) -> Result<SimModel, ModelError> {
        let model = config
            .model
            .map(|m| {
                TransverseModel::from_number(i64::from(m)).ok_or(ModelError::BadModel { model: m })
            })
            .transpose()?;
        let mut well = load_well(&config.well).map_err(|e| ModelError::Input(e.to_string()))?;
        if let Some(model) = model {
            well.transverse.model = model;
        }
        if let Some(node_spacing) = config.node_spacing {
            well.transverse.node_spacing = node_spacing;
        }
        if model.is_some() || config.node_spacing.is_some() {
            // The FMU's parameters replace well.toml's: the well must pass its checks again.
            well.validate().map_err(|e| {
                ModelError::Input(format!(
                    "{e} (the FMU's parameters over {})",
                    well.toml_path.display()
                ))
            })?;
        }
        let transverse = Transverse {
            model: i32::from(well.transverse.model.number()),
            node_spacing: well.transverse.node_spacing,
            model_from_parameter: model.is_some(),
            node_spacing_from_parameter: config.node_spacing.is_some(),
        };
        let opts = SimOptions {
            model: Some(well.transverse.model),
            depth_bins: CONTACT_BINS,
            ..SimOptions::default()
        };
        let sim =
            Simulation::new(&well, &opts).map_err(|e| ModelError::Simulation(e.to_string()))?;
        Ok(SimModel { sim, transverse })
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

    fn transverse(&self) -> Transverse {
        self.transverse
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use std::path::{Path, PathBuf};

    fn wells() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../wells")
    }

    fn config(node_spacing: f64) -> ModelConfig {
        ModelConfig {
            well: wells().join("paper-example"),
            model: Some(1),
            node_spacing: Some(node_spacing),
            use_internal_unit: true,
        }
    }

    fn built(well: PathBuf, model: Option<i32>, node_spacing: Option<f64>) -> Transverse {
        let config = ModelConfig {
            well,
            model,
            node_spacing,
            use_internal_unit: true,
        };
        match SimModel::build(&config) {
            Ok(m) => m.transverse(),
            Err(e) => panic!("{e}"),
        }
    }

    /// wells/s-shaped: `node_spacing = "12.5 ft"` (3.81 m), not the FMU's old 0.5 m.
    #[test]
    fn issue_11_the_wells_node_spacing_stands_unless_the_parameter_is_set() {
        let s_shaped = wells().join("s-shaped");
        let t = built(s_shaped.clone(), None, None);
        assert!((t.node_spacing - 12.5 * 0.3048).abs() < 1e-12, "{t:?}");
        assert!(!t.node_spacing_from_parameter && !t.model_from_parameter);
        assert_eq!(t.model, 1);
        let t = built(s_shaped, None, Some(2.54));
        assert!((t.node_spacing - 2.54).abs() < 1e-15, "{t:?}");
        assert!(t.node_spacing_from_parameter && !t.model_from_parameter);
    }

    #[test]
    fn issue_11_the_wells_transverse_model_stands_unless_the_parameter_is_set() {
        let dir = std::env::temp_dir().join(format!("rodwear-fmu-model-2-{}", std::process::id()));
        let copy = || -> std::io::Result<()> {
            std::fs::create_dir_all(&dir)?;
            let source = wells().join("paper-example");
            let toml = std::fs::read_to_string(source.join("well.toml"))?;
            let toml = toml.replace("[transverse]\nmodel = 1", "[transverse]\nmodel = 2");
            assert!(
                toml.contains("model = 2"),
                "paper-example's [transverse] changed"
            );
            std::fs::write(dir.join("well.toml"), toml)?;
            std::fs::copy(source.join("survey.csv"), dir.join("survey.csv"))?;
            Ok(())
        };
        copy().unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        let own = built(dir.clone(), None, None);
        let set = built(dir.clone(), Some(3), None);
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!((own.model, own.model_from_parameter), (2, false));
        assert!((own.node_spacing - 0.5).abs() < 1e-15);
        assert_eq!((set.model, set.model_from_parameter), (3, true));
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

//! String options with a fixed set of values, parsed by clap (a bad value is a usage error,
//! exit 2, naming the option and the values it takes).

use rodwear_sim::{ContactForceRule, TransverseModel};

use crate::error::CliError;

/// `--model` of `rodwear simulate`: one of the seed's transverse models, or all three.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ModelChoice {
    #[value(name = "1")]
    One,
    #[value(name = "2")]
    Two,
    #[value(name = "3")]
    Three,
    All,
}

impl ModelChoice {
    /// The models to run, in order.
    pub fn models(self) -> Vec<TransverseModel> {
        match self {
            ModelChoice::One => vec![TransverseModel::One],
            ModelChoice::Two => vec![TransverseModel::Two],
            ModelChoice::Three => vec![TransverseModel::Three],
            ModelChoice::All => vec![
                TransverseModel::One,
                TransverseModel::Two,
                TransverseModel::Three,
            ],
        }
    }
}

/// `--model` of `rodwear report`: one of the seed's transverse models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Model {
    #[value(name = "1")]
    One,
    #[value(name = "2")]
    Two,
    #[value(name = "3")]
    Three,
}

impl From<Model> for TransverseModel {
    fn from(m: Model) -> TransverseModel {
        match m {
            Model::One => TransverseModel::One,
            Model::Two => TransverseModel::Two,
            Model::Three => TransverseModel::Three,
        }
    }
}

/// `--contact-rule`: how the contact force of a node on the wall is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ContactRule {
    /// The carried load plus the impact force of a collision only (erratum 7).
    Physical,
    /// The seed's eq. (30) as printed.
    Paper,
}

impl ContactRule {
    /// The value as written on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ContactRule::Physical => "physical",
            ContactRule::Paper => "paper",
        }
    }
}

impl From<ContactRule> for ContactForceRule {
    fn from(r: ContactRule) -> ContactForceRule {
        match r {
            ContactRule::Physical => ContactForceRule::Physical,
            ContactRule::Paper => ContactForceRule::Paper,
        }
    }
}

/// Repeated `--snapshot` / `--monitor` values that would name the same output file (equal to
/// 0.001, e.g. 1 and 1.0001) are bad input: the second would overwrite the first's files.
pub fn distinct_file_names(opt: &str, values: &[f64], unit: &str) -> Result<(), CliError> {
    match rodwear_output::table::colliding_labels(values) {
        Some((a, b)) => Err(CliError::Usage(format!(
            "{opt} {a} and {opt} {b}: both name the same output file (values are kept to \
             0.001 {unit}); give each once"
        ))),
        None => Ok(()),
    }
}

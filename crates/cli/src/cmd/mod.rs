//! One module per subcommand.

pub mod batch;
pub mod card;
pub mod longitudinal;
pub mod report;
pub mod simulate;
pub mod trajectory;

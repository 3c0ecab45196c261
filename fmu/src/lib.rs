//! rodwear as an FMI 2.0 Co-Simulation FMU.
//!
//! The shared library (`librodwear_fmu.so`, packaged as `binaries/linux64/rodwear.so` by
//! `scripts/build-fmu`) exports the whole FMI 2.0 Co-Simulation C API ([`api`]). What it
//! simulates is the coupled longitudinal + transverse + wear model of a well (the
//! `rodwear-sim` crate) behind the small [`model::CoSimModel`] trait, stepped with the master's
//! communication steps (any positive size, variable steps allowed).
//!
//! Variables ([`variables::VARIABLES`], the one table the C API and the modelDescription.xml
//! writer both read):
//!
//! | name | type | causality | unit | |
//! |---|---|---|---|---|
//! | `well` | String | parameter | | well folder; empty: `resources/paper-example` |
//! | `model` | Integer | parameter | | transverse model 1, 2 or 3 |
//! | `node_spacing` | Real | parameter | m | transverse node spacing |
//! | `use_internal_unit` | Boolean | parameter | | the well's pumping unit drives (else the input) |
//! | `polished_rod_position` | Real | input | m | positive down from the top of the stroke |
//! | `polished_rod_displacement` | Real | output | m | position the model used |
//! | `polished_rod_load`, `pump_load` | Real | output | N | tension positive |
//! | `max_contact_force` / `max_contact_md` | Real | output | N/m, m | largest contact force now, where |
//! | `couplings_in_contact` | Integer | output | | |
//! | `tubing_wear_depth_max` | Real | output | m | groove depth at its deepest point |
//! | `contact_bin_length` | Real | calculatedParameter | m | string length / 20 |
//! | `contact_force[1..20]` | Real | output | N/m | largest contact force per MD bin, see [`variables::CONTACT_BINS`] |
//!
//! Parameters are applied at `fmi2ExitInitializationMode` (a missing well folder is an
//! `fmi2Error` there, with a logged message naming the path). The internal pumping unit's
//! time starts at the experiment's start time. The input is held to first order over each
//! step ([`slave::InputHold`]).

pub mod api;
pub mod description;
pub mod ffi;
pub mod model;
pub mod sim_model;
pub mod slave;
pub mod variables;

pub use description::{guid, model_description_xml, MODEL_IDENTIFIER};

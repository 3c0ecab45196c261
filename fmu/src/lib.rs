//! rodwear as an FMI 2.0 Co-Simulation FMU.
//!
//! The shared library (`librodwear_fmu.so`, packaged as `binaries/linux64/rodwear.so` by
//! `scripts/build-fmu`) exports the whole FMI 2.0 Co-Simulation C API ([`api`]). What it
//! simulates is the coupled longitudinal + transverse + wear model of a well (the
//! `rodwear-sim` crate) behind the small [`model::CoSimModel`] trait, stepped with the master's
//! communication steps (any positive size, variable steps allowed).
//!
//! The variables are one table, [`variables::VARIABLES`], which both the C API and the
//! modelDescription.xml writer read; `fmu/README.md` lists them with their units and
//! describes the build, the parameters, the input hold ([`slave::InputHold`]) and the errors.
//!
//! # Example
//!
//! The modelDescription.xml carries the GUID of its own text, and the 20 contact-force bins
//! are scalar variables `contact_force[1]` to `contact_force[20]`:
//!
//! ```
//! use rodwear_fmu::variables::{scalar_variables, CONTACT_BINS};
//! let xml = rodwear_fmu::model_description_xml();
//! assert!(xml.contains(&rodwear_fmu::guid()));
//! assert!(xml.contains(rodwear_fmu::MODEL_IDENTIFIER));
//! let names: Vec<String> = scalar_variables().into_iter().map(|v| v.name).collect();
//! assert_eq!(CONTACT_BINS, 20);
//! assert!(names.iter().any(|n| n == "contact_force[20]"));
//! assert!(names.iter().any(|n| n == "polished_rod_load"));
//! ```

pub mod api;
pub mod description;
pub mod ffi;
pub mod model;
pub mod sim_model;
pub mod slave;
pub mod variables;

pub use description::{guid, model_description_xml, MODEL_IDENTIFIER};

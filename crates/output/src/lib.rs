//! What rodwear writes, in one place: the typed output tables (each table one type with its
//! columns and units, [`table`]), writing files whole or not at all ([`atomic`]), and
//! progress reporting ([`progress`]).
//!
//! Embedding rodwear: run a well and write its per-node table as `rodwear simulate` does
//! (here the bundled paper well on coarse nodes and one cycle, so the example takes seconds):
//!
//! ```
//! use rodwear_output::table::{NodesTable, Table};
//! use rodwear_sim::{simulate, SimOptions};
//!
//! let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../wells/paper-example");
//! let mut well = rodwear_well::load_well(std::path::Path::new(dir))?;
//! well.transverse.node_spacing = 2.0; // m
//! well.validate()?; // a well changed in code is checked like one read from a file
//! let result = simulate(&well, &SimOptions { cycles: 1, ..SimOptions::default() })?;
//!
//! let nodes = NodesTable(&result.node_stats);
//! let csv = nodes.to_csv();
//! assert!(csv.starts_with("node,md_m,kind,mean_contact_force_n_per_m,"));
//! assert_eq!(csv.lines().count(), 1 + result.node_stats.len());
//! let out = std::env::temp_dir().join(format!("rodwear-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&out)?;
//! rodwear_output::atomic::write_file(&out.join("nodes.csv"), &csv)?; // whole or not at all
//! let life = result.tubing_life_years().expect("the paper well wears its tubing");
//! assert!(life > 0.0 && life.is_finite());
//! # std::fs::remove_dir_all(&out)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod atomic;
pub mod progress;
pub mod table;

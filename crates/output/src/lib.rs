//! What rodwear writes, in one place: the typed output tables (each table one type with its
//! columns and units), writing files whole or not at all, and progress reporting.

pub mod atomic;
pub mod progress;
pub mod table;

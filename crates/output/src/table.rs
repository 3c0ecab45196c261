//! The output tables: one type per table, its columns (names carry units) and its writer.

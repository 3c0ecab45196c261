//! Files and output folders written whole or not at all.

//! rodwear-sim (to be written).

//! rodwear-batch (to be written).

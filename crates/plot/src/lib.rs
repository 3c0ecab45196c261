//! rodwear-plot (to be written).

//! rodwear-transverse (to be written).

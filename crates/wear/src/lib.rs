//! rodwear-wear (to be written).

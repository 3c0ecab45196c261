//! rodwear-report (to be written).

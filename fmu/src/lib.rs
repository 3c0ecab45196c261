//! rodwear-fmu: the FMI 2.0 Co-Simulation wrapper (to be written).

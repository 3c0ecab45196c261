//! Errors of the transverse model.

/// What can go wrong building or running the transverse model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TransverseError {
    /// The rod string has no taper or a taper with a non-positive length.
    #[error("rod string is empty or taper {taper} has a non-positive length ({length_m} m)")]
    EmptyString { taper: usize, length_m: f64 },
    /// A body (rod, coupling, guide) does not fit in the tubing.
    #[error("{body} of diameter {diameter_m} m at rod coordinate {x_m} m does not fit in tubing of inner diameter {tubing_id_m} m")]
    NoClearance {
        body: &'static str,
        diameter_m: f64,
        x_m: f64,
        tubing_id_m: f64,
    },
    /// A parameter is out of its physical range.
    #[error("transverse parameter {name} = {value} is out of range ({expected})")]
    BadParameter {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// The axial loading does not match the mesh.
    #[error("axial loading has {got} node values, the transverse mesh has {expected} nodes")]
    AxialMismatch { expected: usize, got: usize },
    /// A step of zero or negative length, or past a non-finite time.
    #[error("time step from t = {from_s} s to t = {to_s} s is not a forward step")]
    BadStep { from_s: f64, to_s: f64 },
    /// The requested step exceeds the stability limit of explicit RK4.
    #[error("time step {dt_s} s exceeds the RK4 stability limit {limit_s} s")]
    UnstableStep { dt_s: f64, limit_s: f64 },
    /// The stability limit is below the smallest accepted time step (a mesh interval far
    /// shorter than the node spacing, e.g. a very short taper).
    #[error("transverse time step {dt_s} s is below the smallest accepted {min_s} s: shortest mesh interval {interval_m} m at rod coordinate {x_m} m (check taper lengths and node_spacing)")]
    TimeStepTooSmall {
        dt_s: f64,
        min_s: f64,
        x_m: f64,
        interval_m: f64,
    },
    /// The solution blew up: non-finite values or a displacement far beyond the clearance.
    #[error("transverse solution diverged at node {node} (rod coordinate {x_m} m, MD {md_m} m) at t = {time_s} s: {what}")]
    Diverged {
        node: usize,
        x_m: f64,
        md_m: f64,
        time_s: f64,
        what: &'static str,
    },
}

//! The longitudinal crate's error.

use rodwear_well::InputError;

/// What can go wrong in the longitudinal model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LongitudinalError {
    /// Something in the well description the longitudinal model cannot use (a conventional
    /// geometry that does not assemble, a measured motion that cannot be made periodic, a
    /// fillage outside (0, 1], ...). The CLI reports it as bad input (exit status 2).
    #[error("{0}")]
    Input(#[from] InputError),
    /// The explicit wave-equation solution blew up. `x_m` is the node's place along the rod
    /// from its top, `md_m` where that rod point was in the hole (negative: above the wellhead,
    /// as the polished rod is at the top of the stroke).
    #[error(
        "longitudinal solution diverged at t = {time_s:.4} s, node {node}, {}: {what}",
        where_on_rod(*x_m, *md_m)
    )]
    Diverged {
        node: usize,
        x_m: f64,
        md_m: f64,
        time_s: f64,
        what: String,
    },
    /// A step was asked for with a time step or boundary position that is not usable.
    #[error("invalid step request: {0}")]
    InvalidStep(String),
}

/// Where a node of the rod was, in words: its distance along the rod from the top, and its
/// MD, or how far above the wellhead it was (a negative MD reads as a place below ground).
fn where_on_rod(x_m: f64, md_m: f64) -> String {
    let along = format!("x = {x_m:.2} m along the rod from its top");
    if !md_m.is_finite() {
        format!("{along} (its position is no longer a finite number)")
    } else if md_m < 0.0 {
        format!("{along}, {:.2} m above the wellhead", -md_m)
    } else {
        format!("{along}, at MD {md_m:.2} m")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diverged(x_m: f64, md_m: f64) -> String {
        LongitudinalError::Diverged {
            node: 3,
            x_m,
            md_m,
            time_s: 1.25,
            what: "strain 1e0".into(),
        }
        .to_string()
    }

    #[test]
    fn divergence_names_the_place_along_the_rod_and_in_the_hole() {
        assert_eq!(
            diverged(10.0, -1.0),
            "longitudinal solution diverged at t = 1.2500 s, node 3, x = 10.00 m along the rod \
             from its top, 1.00 m above the wellhead: strain 1e0"
        );
        let below = diverged(10.0, 11.5);
        assert!(
            below.contains("x = 10.00 m along the rod from its top, at MD 11.50 m"),
            "{below}"
        );
        let lost = diverged(10.0, f64::NAN);
        assert!(
            lost.contains("no longer a finite number") && !lost.contains("NaN"),
            "{lost}"
        );
        assert!(!diverged(0.0, -0.5).contains("MD -"));
    }
}

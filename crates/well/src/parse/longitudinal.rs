//! `[longitudinal]`: settings of the wave-equation solver.

use serde::Deserialize;
use toml::Spanned;

use super::ctx::{Ctx, Q};
use crate::defaults as d;
use crate::model::LongitudinalSettings;
use crate::units::Dimension;
use crate::InputError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLongitudinal {
    segment_length: Option<Q>,
    friction_coefficient: Option<Spanned<f64>>,
    max_cycles: Option<Spanned<i64>>,
    periodic_tolerance: Option<Spanned<f64>>,
}

pub(super) fn parse(
    cx: &Ctx<'_>,
    rl: Option<&RawLongitudinal>,
    string_length: f64,
) -> Result<LongitudinalSettings, InputError> {
    let seg = cx.q_or(
        &rl.and_then(|r| r.segment_length.clone()),
        "longitudinal.segment_length",
        Dimension::Length,
        d::SEGMENT_LENGTH,
        1,
    )?;
    let mu = cx.num_or(
        &rl.and_then(|r| r.friction_coefficient.clone()),
        "longitudinal.friction_coefficient",
        d::FRICTION_COEFFICIENT,
        1,
    )?;
    let tol = cx.num_or(
        &rl.and_then(|r| r.periodic_tolerance.clone()),
        "longitudinal.periodic_tolerance",
        d::PERIODIC_TOLERANCE,
        1,
    )?;
    let max_cycles = match rl.and_then(|r| r.max_cycles.as_ref()) {
        Some(m) => {
            let n = *m.get_ref();
            cx.record_int("longitudinal.max_cycles", n, &m.span());
            // Out of u32: 0, which the check refuses, showing the number as written.
            u32::try_from(n).unwrap_or(0)
        }
        None => d::MAX_CYCLES,
    };
    let longitudinal = LongitudinalSettings {
        segment_length: seg.si,
        friction_coefficient: mu.si,
        max_cycles,
        periodic_tolerance: tol.si,
    };
    cx.checker().longitudinal(&longitudinal, string_length)?;
    Ok(longitudinal)
}

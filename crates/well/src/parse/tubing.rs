//! `[tubing]`: the production tubing.

use serde::Deserialize;
use toml::Spanned;

use super::ctx::{Ctx, Q};
use crate::defaults as d;
use crate::model::Tubing;
use crate::units::Dimension;
use crate::InputError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTubing {
    inner_diameter: Q,
    outer_diameter: Q,
    yield_strength: Option<Q>,
    wellhead_pressure: Option<Q>,
}

pub(super) fn parse(cx: &Ctx<'_>, raw: &Spanned<RawTubing>) -> Result<Tubing, InputError> {
    let tl = cx.line(&raw.span());
    let rt = raw.get_ref();
    let tid = cx.q(
        &rt.inner_diameter,
        "tubing.inner_diameter",
        Dimension::Length,
    )?;
    let tod = cx.q(
        &rt.outer_diameter,
        "tubing.outer_diameter",
        Dimension::Length,
    )?;
    let ys = cx.q_or(
        &rt.yield_strength,
        "tubing.yield_strength",
        Dimension::Pressure,
        d::TUBING_YIELD_STRENGTH,
        tl,
    )?;
    let whp = cx.q_or(
        &rt.wellhead_pressure,
        "tubing.wellhead_pressure",
        Dimension::Pressure,
        d::WELLHEAD_PRESSURE,
        tl,
    )?;
    let tubing = Tubing {
        inner_diameter: tid.si,
        outer_diameter: tod.si,
        yield_strength: ys.si,
        wellhead_pressure: whp.si,
    };
    cx.checker().tubing(&tubing)?;
    Ok(tubing)
}

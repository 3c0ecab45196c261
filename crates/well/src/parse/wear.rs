//! `[wear]`: wear factors, running time and the end-of-life criterion.

use serde::Deserialize;
use toml::Spanned;

use super::ctx::{Ctx, Q};
use crate::defaults as d;
use crate::model::WearSettings;
use crate::units::Dimension;
use crate::InputError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawWear {
    tubing_wear_factor: Option<Q>,
    rod_body_wear_factor: Option<Q>,
    coupling_wear_factor: Option<Q>,
    runtime_fraction: Option<Spanned<f64>>,
    allowed_wall_loss: Option<Spanned<f64>>,
    guide_threshold: Option<Q>,
}

pub(super) fn parse(cx: &Ctx<'_>, rw: Option<&RawWear>) -> Result<WearSettings, InputError> {
    let twf = cx.q_or(
        &rw.and_then(|r| r.tubing_wear_factor.clone()),
        "wear.tubing_wear_factor",
        Dimension::InversePressure,
        d::TUBING_WEAR_FACTOR,
        1,
    )?;
    let rwf = cx.q_or(
        &rw.and_then(|r| r.rod_body_wear_factor.clone()),
        "wear.rod_body_wear_factor",
        Dimension::InversePressure,
        d::ROD_BODY_WEAR_FACTOR,
        1,
    )?;
    let cwf = cx.q_or(
        &rw.and_then(|r| r.coupling_wear_factor.clone()),
        "wear.coupling_wear_factor",
        Dimension::InversePressure,
        d::COUPLING_WEAR_FACTOR,
        1,
    )?;
    let run = cx.num_or(
        &rw.and_then(|r| r.runtime_fraction.clone()),
        "wear.runtime_fraction",
        d::RUNTIME_FRACTION,
        1,
    )?;
    let wall = cx.num_or(
        &rw.and_then(|r| r.allowed_wall_loss.clone()),
        "wear.allowed_wall_loss",
        d::ALLOWED_WALL_LOSS,
        1,
    )?;
    let gt = cx.q_or(
        &rw.and_then(|r| r.guide_threshold.clone()),
        "wear.guide_threshold",
        Dimension::Force,
        d::GUIDE_THRESHOLD,
        1,
    )?;
    let wear = WearSettings {
        tubing_wear_factor: twf.si,
        rod_body_wear_factor: rwf.si,
        coupling_wear_factor: cwf.si,
        runtime_fraction: run.si,
        allowed_wall_loss: wall.si,
        guide_threshold: gt.si,
    };
    cx.checker().wear(&wear)?;
    Ok(wear)
}

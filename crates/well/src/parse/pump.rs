//! `[pump]`: the downhole pump.

use serde::Deserialize;
use toml::Spanned;

use super::ctx::{Ctx, Q};
use crate::defaults as d;
use crate::model::{Pump, Tubing};
use crate::units::Dimension;
use crate::InputError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPump {
    plunger_diameter: Q,
    intake_pressure: Option<Q>,
    fillage: Option<Spanned<f64>>,
    friction: Option<Q>,
}

pub(super) fn parse(
    cx: &Ctx<'_>,
    raw: &Spanned<RawPump>,
    tubing: &Tubing,
) -> Result<Pump, InputError> {
    let pl = cx.line(&raw.span());
    let rp = raw.get_ref();
    let plunger = cx.q(
        &rp.plunger_diameter,
        "pump.plunger_diameter",
        Dimension::Length,
    )?;
    let intake = cx.q_or(
        &rp.intake_pressure,
        "pump.intake_pressure",
        Dimension::Pressure,
        d::PUMP_INTAKE_PRESSURE,
        pl,
    )?;
    let fill = cx.num_or(&rp.fillage, "pump.fillage", d::PUMP_FILLAGE, pl)?;
    let fric = cx.q_or(
        &rp.friction,
        "pump.friction",
        Dimension::Force,
        d::PUMP_FRICTION,
        pl,
    )?;
    let pump = Pump {
        plunger_diameter: plunger.si,
        intake_pressure: intake.si,
        fillage: fill.si,
        friction: fric.si,
    };
    cx.checker().pump(&pump, tubing)?;
    Ok(pump)
}

//! `[fluid]`: the produced fluid (the whole table may be left out).

use serde::Deserialize;
use toml::Spanned;

use super::ctx::{Ctx, Q};
use crate::defaults as d;
use crate::model::{Fluid, RodTaper};
use crate::units::Dimension;
use crate::InputError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFluid {
    density: Option<Q>,
    damping: Option<Spanned<f64>>,
}

pub(super) fn parse(
    cx: &Ctx<'_>,
    raw: Option<&RawFluid>,
    rods: &[RodTaper],
) -> Result<Fluid, InputError> {
    let no_fluid = RawFluid {
        density: None,
        damping: None,
    };
    let rf = raw.unwrap_or(&no_fluid);
    let fl = 1;
    let fd = cx.q_or(
        &rf.density,
        "fluid.density",
        Dimension::Density,
        d::FLUID_DENSITY,
        fl,
    )?;
    let fdamp = cx.num_or(&rf.damping, "fluid.damping", d::FLUID_DAMPING, fl)?;
    let fluid = Fluid {
        density: fd.si,
        damping: fdamp.si,
    };
    cx.checker().fluid(&fluid, rods)?;
    Ok(fluid)
}

//! `[transverse]`: the transverse model and its settings.

use serde::Deserialize;
use toml::Spanned;

use super::ctx::{Ctx, Q};
use crate::defaults as d;
use crate::model::{ContactForceRule, RodTaper, TransverseModel, TransverseSettings};
use crate::units::Dimension;
use crate::InputError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTransverse {
    model: Option<Spanned<i64>>,
    node_spacing: Option<Q>,
    restitution: Option<Spanned<f64>>,
    impact_duration: Option<Q>,
    damping: Option<Q>,
    time_step: Option<Q>,
    contact_rule: Option<Spanned<String>>,
}

pub(super) fn parse(
    cx: &Ctx<'_>,
    rtv: Option<&RawTransverse>,
    rods: &[RodTaper],
) -> Result<TransverseSettings, InputError> {
    let model = match rtv.and_then(|r| r.model.as_ref()) {
        Some(m) => TransverseModel::from_number(*m.get_ref()).ok_or_else(|| {
            cx.err(
                &m.span(),
                "transverse.model",
                format!("{} is not a model (use 1, 2 or 3)", m.get_ref()),
            )
        })?,
        None => d::TRANSVERSE_MODEL,
    };
    let ns = cx.q_or(
        &rtv.and_then(|r| r.node_spacing.clone()),
        "transverse.node_spacing",
        Dimension::Length,
        d::NODE_SPACING,
        1,
    )?;
    let rest = cx.num_or(
        &rtv.and_then(|r| r.restitution.clone()),
        "transverse.restitution",
        d::RESTITUTION,
        1,
    )?;
    let imp = cx.q_or(
        &rtv.and_then(|r| r.impact_duration.clone()),
        "transverse.impact_duration",
        Dimension::Time,
        d::IMPACT_DURATION,
        1,
    )?;
    let damp = cx.q_or(
        &rtv.and_then(|r| r.damping.clone()),
        "transverse.damping",
        Dimension::DampingPerLength,
        d::TRANSVERSE_DAMPING,
        1,
    )?;
    let time_step = match rtv.and_then(|r| r.time_step.as_ref()) {
        Some(q) => Some(cx.q(q, "transverse.time_step", Dimension::Time)?.si),
        None => None,
    };
    let contact_rule = match rtv.and_then(|r| r.contact_rule.as_ref()) {
        Some(c) => match c.get_ref().as_str() {
            "physical" => ContactForceRule::Physical,
            "paper" => ContactForceRule::Paper,
            other => {
                return Err(cx.err(
                    &c.span(),
                    "transverse.contact_rule",
                    format!(
                        "{} is not a contact rule (use \"physical\" or \"paper\")",
                        crate::error::quote(other)
                    ),
                ))
            }
        },
        None => d::CONTACT_RULE,
    };
    let transverse = TransverseSettings {
        model,
        node_spacing: ns.si,
        restitution: rest.si,
        impact_duration: imp.si,
        damping: damp.si,
        time_step,
        contact_rule,
    };
    cx.checker().transverse(&transverse, rods)?;
    Ok(transverse)
}

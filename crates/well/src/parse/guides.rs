//! `[[guides]]`: rod guides over MD ranges.

use serde::Deserialize;
use toml::Spanned;

use super::ctx::{Ctx, Q};
use crate::defaults as d;
use crate::model::{GuideSpec, RodTaper, Tubing};
use crate::units::Dimension;
use crate::InputError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawGuide {
    #[serde(alias = "from_md")]
    from: Q,
    #[serde(alias = "to_md")]
    to: Q,
    per_rod: Option<Spanned<i64>>,
    outer_diameter: Q,
    length: Option<Q>,
    wear_factor: Option<Q>,
}

/// All guides, each checked against the tubing and the string, then against the rods.
pub(super) fn parse(
    cx: &Ctx<'_>,
    raw: &[Spanned<RawGuide>],
    tubing: &Tubing,
    rods: &[RodTaper],
) -> Result<Vec<GuideSpec>, InputError> {
    let check = cx.checker();
    let string_length: f64 = rods.iter().map(|r| r.length).sum();
    let mut guides = Vec::with_capacity(raw.len());
    for (ix, g) in raw.iter().enumerate() {
        let gl = cx.line(&g.span());
        cx.record_table(&format!("guides[{ix}]"), gl);
        let f = |k: &str| format!("guides[{ix}].{k}");
        let g = g.get_ref();
        let from = cx.q(&g.from, &f("from"), Dimension::Length)?;
        let to = cx.q(&g.to, &f("to"), Dimension::Length)?;
        let per_rod = match &g.per_rod {
            Some(p) => {
                let n = *p.get_ref();
                cx.record_int(&f("per_rod"), n, &p.span());
                // Out of u32: 0, which the check refuses, showing the number as written.
                u32::try_from(n).unwrap_or(0)
            }
            None => d::GUIDES_PER_ROD,
        };
        let od = cx.q(&g.outer_diameter, &f("outer_diameter"), Dimension::Length)?;
        let len = cx.q_or(
            &g.length,
            &f("length"),
            Dimension::Length,
            d::GUIDE_LENGTH,
            gl,
        )?;
        let wf = cx.q_or(
            &g.wear_factor,
            &f("wear_factor"),
            Dimension::InversePressure,
            d::GUIDE_WEAR_FACTOR,
            gl,
        )?;
        let guide = GuideSpec {
            from_md: from.si,
            to_md: to.si,
            per_rod,
            outer_diameter: od.si,
            length: len.si,
            wear_factor: wf.si,
        };
        check.guide(ix, &guide, tubing, string_length)?;
        guides.push(guide);
    }
    check.guides_fit_rods(&guides, rods)?;
    Ok(guides)
}

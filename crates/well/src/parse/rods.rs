//! `[[rods]]`: the rod tapers, top to bottom.

use serde::Deserialize;
use toml::Spanned;

use super::ctx::{Ctx, Q};
use crate::defaults as d;
use crate::model::{RodGrade, RodKind, RodTaper, Tubing};
use crate::units::{Dimension, FOOT, POUND};
use crate::validate::Val;
use crate::{InputError, Survey};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRod {
    kind: Option<Spanned<String>>,
    diameter: Q,
    length: Option<Q>,
    count: Option<Spanned<i64>>,
    rod_length: Option<Q>,
    coupling_diameter: Option<Q>,
    coupling_length: Option<Q>,
    density: Option<Q>,
    weight_per_length: Option<Q>,
    elastic_modulus: Option<Q>,
    grade: Option<Spanned<String>>,
}

/// All tapers, each checked against the tubing, and the string against the survey.
pub(super) fn parse(
    cx: &Ctx<'_>,
    raw: &[Spanned<RawRod>],
    tubing: &Tubing,
    survey: &Survey,
) -> Result<Vec<RodTaper>, InputError> {
    let mut rods = Vec::with_capacity(raw.len());
    for (ix, r) in raw.iter().enumerate() {
        rods.push(parse_taper(cx, ix, r, tubing)?);
    }
    cx.checker().rod_string(&rods, survey)?;
    Ok(rods)
}

fn parse_taper(
    cx: &Ctx<'_>,
    ix: usize,
    r: &Spanned<RawRod>,
    tubing: &Tubing,
) -> Result<RodTaper, InputError> {
    let check = cx.checker();
    let rl = cx.line(&r.span());
    let f = |k: &str| format!("rods[{ix}].{k}");
    let r = r.get_ref();
    let kind = match &r.kind {
        None => RodKind::Rod,
        Some(k) => match k.get_ref().as_str() {
            "rod" => RodKind::Rod,
            "sinker_bar" => RodKind::SinkerBar,
            other => {
                return Err(cx.err(
                    &k.span(),
                    &f("kind"),
                    format!(
                        "{} is not a rod kind (use \"rod\" or \"sinker_bar\")",
                        crate::error::quote(other)
                    ),
                ))
            }
        },
    };
    // The diameter, joint and taper length are checked as soon as read: the defaults and
    // the consistency of what follows depend on them.
    let dia = cx.q(&r.diameter, &f("diameter"), Dimension::Length)?;
    check.positive(&dia)?;
    let rod_len = cx.q_or(
        &r.rod_length,
        &f("rod_length"),
        Dimension::Length,
        d::ROD_LENGTH,
        rl,
    )?;
    check.positive(&rod_len)?;
    let length = match (&r.length, &r.count) {
        (Some(l), None) => cx.q(l, &f("length"), Dimension::Length)?,
        (None, Some(c)) => {
            let n = *c.get_ref();
            if n < 1 {
                return Err(cx.err(
                    &c.span(),
                    &f("count"),
                    format!("{n} rods: the count must be at least 1"),
                ));
            }
            let v = Val {
                si: n as f64 * rod_len.si,
                line: Some(cx.line(&c.span())),
                field: f("count"),
                text: format!("{n} rods"),
            };
            // The taper's length, as the user gave it: by the count.
            cx.record(&f("length"), &v);
            v
        }
        (Some(l), Some(c)) => {
            let v = cx.q(l, &f("length"), Dimension::Length)?;
            let n = *c.get_ref();
            let from_count = n as f64 * rod_len.si;
            if n < 1 || (from_count - v.si).abs() > 1e-6 * v.si.abs().max(1.0) {
                return Err(cx.err(
                    &c.span(),
                    &f("count"),
                    format!(
                        "{n} rods of {} do not make the length {}; give one of length and count",
                        rod_len.text, v.text
                    ),
                ));
            }
            v
        }
        (None, None) => {
            return Err(cx.err_line(
                rl,
                &f("length"),
                "missing key `length` (or `count`, the number of rods)",
            ));
        }
    };
    check.positive(&length)?;
    // A joint written longer than its taper contradicts it. (A taper shorter than the
    // default joint, e.g. a pony rod, is one joint of the taper's length in the mesh.)
    if r.rod_length.is_some() && rod_len.si > length.si * (1.0 + 1e-9) {
        return Err(cx.err_at(
            &rod_len,
            format!(
                "{} is longer than the taper ({}): a taper holds at least one rod",
                rod_len.text, length.text
            ),
        ));
    }
    let cd = match &r.coupling_diameter {
        Some(q) => cx.q(q, &f("coupling_diameter"), Dimension::Length)?,
        None => match d::api_coupling_diameter(dia.si) {
            Some(c) => {
                let v = Val {
                    si: c,
                    line: Some(rl),
                    field: f("coupling_diameter"),
                    text: format!("the API default {:.1} mm", c * 1e3),
                };
                cx.record(&v.field, &v);
                v
            }
            None => {
                return Err(cx.err_line(
                    rl,
                    &f("coupling_diameter"),
                    format!(
                        "missing key `coupling_diameter`: {} is not an API rod size with a default coupling",
                        dia.text
                    ),
                ))
            }
        },
    };
    let cl = cx.q_or(
        &r.coupling_length,
        &f("coupling_length"),
        Dimension::Length,
        d::COUPLING_LENGTH,
        rl,
    )?;
    let mut dens = cx.q_or(
        &r.density,
        &f("density"),
        Dimension::Density,
        d::STEEL_DENSITY,
        rl,
    )?;
    // The mass per length: the given weight, or for an API rod size the RP 11L weight, spread
    // over the body and coupling volumes as an effective density (so the longitudinal model's
    // smeared mass, the transverse nodes' masses and the displaced volume all follow from it).
    let weight = match (&r.weight_per_length, &r.density) {
        (Some(q), Some(_)) => {
            let w = cx.q(q, &f("weight_per_length"), Dimension::LinearDensity)?;
            return Err(cx.err_at(
                &w,
                "give one of `density` and `weight_per_length`: the mass per length follows from either",
            ));
        }
        (Some(q), None) => {
            let w = cx.q(q, &f("weight_per_length"), Dimension::LinearDensity)?;
            check.positive(&w)?;
            Some(w)
        }
        (None, None) if kind == RodKind::Rod => d::api_rod_weight(dia.si).map(|w| {
            let v = Val {
                si: w,
                line: Some(rl),
                field: f("weight_per_length"),
                text: format!("the API RP 11L weight {:.3} lb/ft", w / (POUND / FOOT)),
            };
            cx.record(&v.field, &v);
            v
        }),
        _ => None,
    };
    if let Some(w) = &weight {
        let body = std::f64::consts::PI * dia.si * dia.si / 4.0;
        let coupling =
            std::f64::consts::PI * (cd.si * cd.si - dia.si * dia.si).max(0.0) / 4.0 * cl.si;
        let volume_per_length = body + coupling / rod_len.si;
        dens = Val {
            si: w.si / volume_per_length,
            line: w.line,
            field: f("density"),
            text: format!("{} over the rod and coupling volume", w.text),
        };
        cx.record(&dens.field, &dens);
    }
    let e = cx.q_or(
        &r.elastic_modulus,
        &f("elastic_modulus"),
        Dimension::Pressure,
        d::STEEL_ELASTIC_MODULUS,
        rl,
    )?;
    let grade = match &r.grade {
        None => d::ROD_GRADE,
        Some(g) => RodGrade::from_name(g.get_ref()).ok_or_else(|| {
            let names: Vec<String> = RodGrade::ALL
                .iter()
                .map(|(_, n)| format!("\"{n}\""))
                .collect();
            cx.err(
                &g.span(),
                &f("grade"),
                format!(
                    "{} is not a rod grade (use {})",
                    crate::error::quote(g.get_ref()),
                    names.join(", ")
                ),
            )
        })?,
    };
    let taper = RodTaper {
        kind,
        diameter: dia.si,
        length: length.si,
        rod_length: rod_len.si,
        coupling_diameter: cd.si,
        coupling_length: cl.si,
        density: dens.si,
        elastic_modulus: e.si,
        grade,
    };
    check.rod(ix, &taper, tubing)?;
    Ok(taper)
}

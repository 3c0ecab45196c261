//! Pump-card analysis: strokes, fluid load, fillage, intake pressure, and a fluid-pound /
//! gas-interference flag.
//!
//! Plunger position y up from the bottom of its stroke, pump load P (effective force on the
//! bottom of the string, tension positive). Upstroke: from the lowest to the highest
//! position in time order; downstroke: from the highest back to the lowest.
//!
//! * Gross stroke `S_g = max y - min y`.
//! * Load levels: `P_up` the median load of the upstroke samples with y in the upper half
//!   of the stroke (50-95 %): the travelling valve is closed there in every normal card,
//!   including late load pick-up; `P_down` the median load of the downstroke samples with y
//!   in 5-30 % of the stroke (the travelling valve is open there unless fillage is below
//!   about 0.3). Fluid load `F_o = P_up - P_down`.
//! * Net stroke: on the downstroke, the position where the load first falls below
//!   `P_down + F_o / 2` (the travelling valve opens: the plunger has reached the liquid),
//!   measured from the bottom; `S_n = y_open - min y`. Fillage `S_n / S_g`.
//! * Intake pressure: `p_i = p_d - (F_o - 2 F_pf) / A_p`, p_d the discharge pressure at the
//!   pump (wellhead pressure + fluid gradient x pump TVD), A_p the plunger area, F_pf the
//!   well's plunger friction (it adds to the upstroke load and subtracts on the downstroke,
//!   so the load difference holds it twice). A difference of levels: a load-cell offset
//!   shifts both levels alike and does not change it.
//! * Flag: fillage below [`INCOMPLETE_FILLAGE`] is incomplete filling. The load falling from
//!   90 % to 10 % of the fluid load over less than [`SHARP_DROP`] of the gross stroke is
//!   **fluid pound** (the plunger hits the liquid); a slower fall is **gas interference**
//!   (gas compresses gradually before the valve opens).

use serde::Serialize;

/// Fillage below which filling is incomplete: 0.95 (liquid compression alone costs about
/// 1 % of the stroke on a full pump).
pub const INCOMPLETE_FILLAGE: f64 = 0.95;
/// Largest travel of the 90 % to 10 % load fall, as a fraction of the gross stroke, that
/// counts as fluid pound: 0.1.
pub const SHARP_DROP: f64 = 0.1;

/// The filling condition read from the card.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PumpCondition {
    /// Fillage at or above [`INCOMPLETE_FILLAGE`].
    Full,
    /// Incomplete filling with a sharp load drop.
    FluidPound,
    /// Incomplete filling with a gradual load drop.
    GasInterference,
}

/// What the pump card says.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PumpCardAnalysis {
    pub gross_stroke_m: f64,
    pub net_stroke_m: f64,
    pub fillage: f64,
    /// Upstroke load level, N.
    pub upstroke_load_n: f64,
    /// Downstroke load level, N.
    pub downstroke_load_n: f64,
    /// Fluid load F_o = upstroke - downstroke level, N.
    pub fluid_load_n: f64,
    /// Estimated pump intake pressure, Pa.
    pub intake_pressure_pa: f64,
    /// Travel of the 90 % to 10 % load fall on the downstroke, m.
    pub load_drop_travel_m: f64,
    pub condition: PumpCondition,
}

/// Well data the intake-pressure estimate needs, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PumpData {
    /// Discharge pressure at the pump p_d, Pa.
    pub discharge_pressure: f64,
    /// Plunger area, m2.
    pub plunger_area: f64,
    /// Plunger-barrel friction, N.
    pub plunger_friction: f64,
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

/// Analyse one periodic pump card (position up from the bottom, m; load N). None when the
/// card has no stroke or too few samples to find the levels.
pub fn analyse_pump_card(
    position: &[f64],
    load: &[f64],
    pump: &PumpData,
) -> Option<PumpCardAnalysis> {
    let n = position.len().min(load.len());
    if n < 4 {
        return None;
    }
    let (mut imin, mut imax) = (0, 0);
    for k in 0..n {
        if position[k] < position[imin] {
            imin = k;
        }
        if position[k] > position[imax] {
            imax = k;
        }
    }
    let ymin = position[imin];
    let gross = position[imax] - ymin;
    if gross.is_nan() || gross <= 0.0 {
        return None;
    }
    let frac = |k: usize| (position[k] - ymin) / gross;
    // Upstroke: imin -> imax; downstroke imax -> imin (cyclic).
    let up: Vec<usize> = (0..n)
        .map(|j| (imin + j) % n)
        .take_while(|&k| k != imax)
        .collect();
    let down: Vec<usize> = (0..n)
        .map(|j| (imax + j) % n)
        .take_while(|&k| k != imin)
        .collect();
    let p_up = median(
        up.iter()
            .filter(|&&k| (0.5..=0.95).contains(&frac(k)))
            .map(|&k| load[k])
            .collect(),
    )?;
    let p_down = median(
        down.iter()
            .filter(|&&k| (0.05..=0.3).contains(&frac(k)))
            .map(|&k| load[k])
            .collect(),
    )?;
    let fo = p_up - p_down;
    // The opening: the first downstroke step whose load falls through P_down + F_o / 2.
    let lerp = |a: usize, b: usize, level: f64| {
        let f = (load[a] - level) / (load[a] - load[b]);
        position[a] + f * (position[b] - position[a])
    };
    let half = p_down + 0.5 * fo;
    let j_open = down
        .windows(2)
        .position(|w| load[w[0]] >= half && load[w[1]] < half);
    let (y_open, drop) = match j_open {
        Some(j) => {
            let y_open = lerp(down[j], down[j + 1], half);
            // The fall around it: back to the last sample still above 90 %, on to the
            // first below 10 % (local to the opening, so a transient earlier in the
            // downstroke does not count).
            let l90 = p_down + 0.9 * fo;
            let l10 = p_down + 0.1 * fo;
            let mut a = j;
            while a > 0 && load[down[a]] < l90 {
                a -= 1;
            }
            let y90 = if load[down[a]] >= l90 && a < j {
                lerp(down[a], down[a + 1], l90)
            } else {
                position[down[a]]
            };
            let mut b = j + 1;
            while b + 1 < down.len() && load[down[b]] > l10 {
                b += 1;
            }
            let y10 = if b > 0 && load[down[b]] <= l10 && load[down[b - 1]] > l10 {
                lerp(down[b - 1], down[b], l10)
            } else {
                position[down[b]]
            };
            (y_open, (y90 - y10).abs())
        }
        // No opening on the downstroke: the load stays up (or is down from the start).
        None if load[down[0]] < half => (position[imax], 0.0),
        None => (ymin, 0.0),
    };
    let net = (y_open - ymin).clamp(0.0, gross);
    let fillage = net / gross;
    let condition = if fillage >= INCOMPLETE_FILLAGE {
        PumpCondition::Full
    } else if drop < SHARP_DROP * gross {
        PumpCondition::FluidPound
    } else {
        PumpCondition::GasInterference
    };
    let intake = pump.discharge_pressure - (fo - 2.0 * pump.plunger_friction) / pump.plunger_area;
    Some(PumpCardAnalysis {
        gross_stroke_m: gross,
        net_stroke_m: net,
        fillage,
        upstroke_load_n: p_up,
        downstroke_load_n: p_down,
        fluid_load_n: fo,
        intake_pressure_pa: intake,
        load_drop_travel_m: drop,
        condition,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const PUMP: PumpData = PumpData {
        discharge_pressure: 12e6,
        plunger_area: 1e-3,
        plunger_friction: 500.0,
    };

    /// An ideal pump card of stroke 2 m, n samples, harmonic plunger motion (upstroke first),
    /// load 10 kN + friction on the upstroke, -friction on the downstroke once the plunger
    /// has travelled `gap` m down, the fall spread over `fall` m.
    fn card(gap: f64, fall: f64) -> (Vec<f64>, Vec<f64>) {
        let n = 400;
        let (mut y, mut p) = (Vec::new(), Vec::new());
        for k in 0..n {
            let ph = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            let pos = 1.0 - ph.cos();
            let up = ph < std::f64::consts::PI;
            let load = if up {
                10_500.0
            } else {
                let travelled = 2.0 - pos;
                let f = ((travelled - gap) / fall.max(1e-9)).clamp(0.0, 1.0);
                10_500.0 - f * 11_000.0
            };
            y.push(pos);
            p.push(load);
        }
        (y, p)
    }

    #[test]
    fn full_pump() {
        let (y, p) = card(0.0, 0.01);
        let a = analyse_pump_card(&y, &p, &PUMP).unwrap();
        assert!((a.gross_stroke_m - 2.0).abs() < 1e-9);
        assert!((a.fluid_load_n - 11_000.0).abs() < 1.0);
        assert!(a.fillage > 0.99);
        assert_eq!(a.condition, PumpCondition::Full);
        // p_i = p_d - (F_o - 2 F_pf) / A_p = 12 MPa - 10 kN / 1e-3 m2 = 2 MPa.
        assert!((a.intake_pressure_pa - 2e6).abs() < 2e3);
    }

    #[test]
    fn fluid_pound_and_gas_interference() {
        // 0.6 m of the 2 m downstroke in gas, a sharp fall: fillage 0.7 (fall midpoint).
        let (y, p) = card(0.6, 0.02);
        let a = analyse_pump_card(&y, &p, &PUMP).unwrap();
        assert!(
            (a.fillage - (2.0 - 0.61) / 2.0).abs() < 0.01,
            "{}",
            a.fillage
        );
        assert_eq!(a.condition, PumpCondition::FluidPound);
        // The same gap with the load falling over 0.5 m: gas interference.
        let (y, p) = card(0.4, 0.5);
        let a = analyse_pump_card(&y, &p, &PUMP).unwrap();
        assert!(
            (a.fillage - (2.0 - 0.65) / 2.0).abs() < 0.01,
            "{}",
            a.fillage
        );
        assert!(
            (a.load_drop_travel_m - 0.4).abs() < 0.02,
            "{}",
            a.load_drop_travel_m
        );
        assert_eq!(a.condition, PumpCondition::GasInterference);
    }

    #[test]
    fn offset_does_not_change_intake_pressure() {
        let (y, p) = card(0.0, 0.01);
        let shifted: Vec<f64> = p.iter().map(|v| v + 3_000.0).collect();
        let a = analyse_pump_card(&y, &p, &PUMP).unwrap();
        let b = analyse_pump_card(&y, &shifted, &PUMP).unwrap();
        assert!((a.intake_pressure_pa - b.intake_pressure_pa).abs() < 1e-6);
        assert!((b.upstroke_load_n - a.upstroke_load_n - 3_000.0).abs() < 1e-6);
    }
}

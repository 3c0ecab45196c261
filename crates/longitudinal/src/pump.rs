//! The downhole pump: plunger, standing valve (SV) and travelling valve (TV).
//!
//! The load the pump puts on the bottom of the rod string is an EFFECTIVE force (see the crate
//! docs): `P = (p_d - p_b) A_p`, where `p_d` is the tubing (discharge) pressure at pump depth,
//! `p_b` the pressure in the barrel below the plunger and `A_p` the plunger area. Derivation:
//! the true force at the bottom of the rods is `(p_d - p_b) A_p - p_d A_r` (pressure p_d on
//! the plunger's top annulus A_p - A_r, p_b below it); adding `p_d A_r` gives the effective
//! force. So with the TV closed and the SV open (upstroke, `p_b = p_i`) the rods carry the
//! fluid load `(p_d - p_i) A_p`, and with the TV open (downstroke, `p_b = p_d`) none.
//!
//! The barrel pressure is a state, so the valves open and close by themselves, with the
//! natural hysteresis of a real pump and no chattering near the stroke reversals:
//! * With both valves closed the liquid in the barrel is compressed or expanded by the
//!   plunger: `dp_b = K / L_c * dy` (y plunger displacement, down positive; K the liquid's
//!   bulk modulus, default 1.5 GPa; L_c the barrel chamber length, default the stroke).
//! * `p_b` is clamped to `[p_i, p_d]`: at `p_i` the SV is open (the barrel fills), at `p_d`
//!   the TV is open (liquid passes to the tubing).
//! * Incomplete fillage f < 1 (fluid pound): while the SV is open and the plunger rises by
//!   dy, only the fraction f of the swept volume is liquid; the rest is gas at the intake
//!   pressure, remembered as a gas length `g += (1 - f) |dy|`. On the downstroke the plunger
//!   first takes up the gas at `p_i` (`g -= dy`, no load change), so the load transfers only
//!   after the plunger has travelled `(1 - f)` of its stroke, then the liquid is compressed.
//!
//! Pump (plunger-barrel) friction `F_pf` opposes the plunger velocity and is applied by the
//! solver with the same smooth regularisation as the rod-tubing friction.

/// Pump parameters, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PumpParams {
    /// Plunger area, m2.
    pub plunger_area: f64,
    /// Intake pressure p_i, Pa.
    pub intake_pressure: f64,
    /// Discharge pressure p_d = wellhead pressure + rho_f g TVD(pump), Pa.
    pub discharge_pressure: f64,
    /// Barrel fillage f in (0, 1].
    pub fillage: f64,
    /// Plunger-barrel friction, N.
    pub friction: f64,
    /// Barrel pressure change per metre of plunger travel with both valves closed, Pa/m
    /// (K / L_c).
    pub compression_rate: f64,
}

impl PumpParams {
    /// Fluid load with the TV closed and the SV open, N: (p_d - p_i) A_p.
    pub fn fluid_load(&self) -> f64 {
        (self.discharge_pressure - self.intake_pressure) * self.plunger_area
    }
    /// Stiffness of the liquid column under the plunger with both valves closed, N/m.
    pub fn chamber_stiffness(&self) -> f64 {
        self.compression_rate * self.plunger_area
    }
}

/// The pump's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PumpState {
    /// Barrel pressure p_b, Pa.
    pub barrel_pressure: f64,
    /// Gas length in the barrel (plunger travel to take it up), m.
    pub gas_length: f64,
    /// Plunger travel with the TV open in the current cycle so far (liquid delivered / A_p), m.
    pub delivered_travel: f64,
}

impl PumpState {
    /// The state at the top of the stroke after a full upstroke: SV open, barrel at the
    /// intake pressure, gas `(1 - f) * upstroke` in the barrel.
    pub fn top_of_stroke(p: &PumpParams, upstroke: f64) -> Self {
        PumpState {
            barrel_pressure: p.intake_pressure,
            gas_length: (1.0 - p.fillage) * upstroke,
            delivered_travel: 0.0,
        }
    }

    /// Effective load of the barrel pressure on the rod bottom, N (tension positive).
    pub fn load(&self, p: &PumpParams) -> f64 {
        (p.discharge_pressure - self.barrel_pressure) * p.plunger_area
    }

    /// Advance by a plunger displacement `dy` (m, down positive).
    pub fn advance(&mut self, p: &PumpParams, dy: f64) {
        if dy > 0.0 {
            // Downstroke: take up the gas first, then compress the liquid.
            let mut rest = dy;
            if self.gas_length > 0.0 {
                let take = rest.min(self.gas_length);
                self.gas_length -= take;
                rest -= take;
            }
            if rest > 0.0 {
                let room = (p.discharge_pressure - self.barrel_pressure) / p.compression_rate;
                if rest > room {
                    self.delivered_travel += rest - room;
                    self.barrel_pressure = p.discharge_pressure;
                } else {
                    self.barrel_pressure += rest * p.compression_rate;
                }
            }
        } else if dy < 0.0 {
            // Upstroke: expand the liquid, then fill through the SV.
            let mut rest = -dy;
            let room = (self.barrel_pressure - p.intake_pressure) / p.compression_rate;
            if rest > room {
                rest -= room;
                self.barrel_pressure = p.intake_pressure;
                self.gas_length += (1.0 - p.fillage) * rest;
            } else {
                self.barrel_pressure -= rest * p.compression_rate;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(fillage: f64) -> PumpParams {
        PumpParams {
            plunger_area: 1e-3,
            intake_pressure: 1e6,
            discharge_pressure: 11e6,
            fillage,
            friction: 0.0,
            compression_rate: 1e9,
        }
    }

    #[test]
    fn fluid_pound_transfers_load_after_one_minus_fillage_of_the_downstroke() {
        let p = params(0.6);
        let stroke = 2.0;
        let mut s = PumpState {
            barrel_pressure: p.intake_pressure,
            gas_length: 0.0,
            delivered_travel: 0.0,
        };
        // Full upstroke in small steps.
        for _ in 0..2000 {
            s.advance(&p, -stroke / 2000.0);
        }
        assert!((s.gas_length - 0.4 * stroke).abs() < 1e-9);
        // Downstroke: load stays full until 0.8 m of travel, gone 1 cm later.
        let mut y = 0.0;
        let mut drop_at = f64::NAN;
        for _ in 0..2000 {
            s.advance(&p, stroke / 2000.0);
            y += stroke / 2000.0;
            if drop_at.is_nan() && s.load(&p) < 0.5 * p.fluid_load() {
                drop_at = y;
            }
        }
        println!("fluid pound: load halves after {drop_at:.4} m of a {stroke} m downstroke (expected 0.8 + 0.005)");
        assert!((drop_at - (0.8 + 0.005)).abs() < 2e-3, "{drop_at}");
        // Delivered liquid: stroke f minus the compression travel 10 MPa / 1 GPa/m = 1 cm.
        assert!((s.delivered_travel - (1.2 - 0.01)).abs() < 2e-3);
    }
}

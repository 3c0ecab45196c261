//! The physical and consistency checks of a [`Well`], apart from reading well.toml.
//!
//! [`Well::validate`] runs every check on a well however it was made: read from well.toml,
//! built in code (tests, [`crate::examples`]), or changed after loading (the FMU's parameters,
//! batch overrides). The parser runs the same checks, table by table as it reads them, so that
//! the first problem of a file is still the first one reported, named by its line and written
//! value (`wells/x/well.toml:12: rods[1].rod_length: "-1 m" must be greater than zero`). A well
//! built in code has no file: its messages name the field path and the SI value
//! (`rods[1].rod_length: -1 m must be greater than zero`).
//!
//! What the checks guarantee, and the stages rely on: every length, density, modulus, stroke
//! and speed is positive (pressures, friction and wear factors non-negative); the tubing's outer
//! diameter exceeds its inner; every coupling and guide fits in the tubing and is larger than
//! the rod it sits on; each coupling is shorter than its rod; the string fits in the survey and
//! is heavier than the fluid; the node spacing is no longer than any rod (couplings fall on
//! nodes) and the longitudinal segment no longer than the string; fractions are within their
//! ranges; a conventional unit's crank turns a full revolution; the survey builds a
//! trajectory. Physical limits: the plunger is narrower than the tubing's inner diameter and
//! the stroke no longer than the rod string.
//!
//! Bounded work: the two grid spacings have a floor, [`MIN_NODE_SPACING`] and
//! [`MIN_SEGMENT_LENGTH`], so that a mistyped spacing (`1 mm`, `1e-300 m`) is refused at once
//! instead of running for minutes or exhausting memory (docs/formats.md, "Limits").

use crate::csv_input::MIN_POSITION_SAMPLES;
use crate::model::*;
use crate::trajectory::Trajectory;
use crate::units::Dimension;
use crate::InputError;

/// Smallest accepted `transverse.node_spacing`: 0.05 m, a tenth of the seed paper's 0.5 m.
/// The explicit (RK4) step shrinks with the spacing squared, so 0.05 m already costs some
/// 1000 times the work of 0.5 m per cycle (ten times the nodes, a hundredth of the step);
/// below about 2.5 cm the step of the paper well's 22 mm rods falls under the solver's
/// 1e-5 s floor and the run fails anyway (1 mm took ~17 s to fail, 1e-300 m exhausted memory).
pub const MIN_NODE_SPACING: f64 = 0.05;

/// Smallest accepted `longitudinal.segment_length`: 0.5 m, a tenth of the default 5 m
/// ([`crate::defaults::SEGMENT_LENGTH`]). The wave-equation step is bound by the Courant
/// number, so 0.5 m already costs some 100 times the work of 5 m per cycle (ten times the
/// segments, a tenth of the step); the grid convergence test needs no finer than 2.5 m.
pub const MIN_SEGMENT_LENGTH: f64 = 0.5;

impl Well {
    /// Check the whole well (see the [module docs](crate::validate)). The error names the field
    /// path, e.g. `rods[1].rod_length: -1 m must be greater than zero`; it has no file or line
    /// (the file, if any, may no longer say what the well holds).
    pub fn validate(&self) -> Result<(), InputError> {
        let c = Checker { src: &InCode };
        c.tubing(&self.tubing)?;
        for (ix, r) in self.rods.iter().enumerate() {
            c.rod(ix, r, &self.tubing)?;
        }
        c.rod_string(&self.rods, &self.survey)?;
        let string_length = self.rod_string_length();
        for (ix, g) in self.guides.iter().enumerate() {
            c.guide(ix, g, &self.tubing, string_length)?;
        }
        c.guides_fit_rods(&self.guides, &self.rods)?;
        c.pump(&self.pump, &self.tubing)?;
        c.fluid(&self.fluid, &self.rods)?;
        c.unit(&self.unit, string_length)?;
        c.longitudinal(&self.longitudinal, string_length)?;
        c.transverse(&self.transverse, &self.rods)?;
        c.wear(&self.wear)?;
        c.survey(self)
    }
}

impl Tubing {
    /// The checks of `[tubing]` alone (for a stage given only the tubing).
    pub fn validate(&self) -> Result<(), InputError> {
        Checker { src: &InCode }.tubing(self)
    }
}

impl WearSettings {
    /// The checks of `[wear]` alone (for a stage given only the wear settings).
    pub fn validate(&self) -> Result<(), InputError> {
        Checker { src: &InCode }.wear(self)
    }
}

/// How a value was written, where it was written: what a message about it shows.
pub(crate) struct Written {
    pub line: usize,
    /// The key the user wrote (a taper's length given as `count` is named `rods[i].count`).
    pub field: String,
    /// The value as written (`"22 mm"`, `the default "0.5 m"`, `5 rods`).
    pub text: String,
}

/// Where the values of a well came from.
pub(crate) trait Source {
    /// How the value at `field` (a key path such as `rods[1].rod_length`, or a table such as
    /// `guides[0]`) was written; `None` for a value set in code.
    fn written(&self, field: &str) -> Option<Written>;
    /// An error at `line` (where known) and `field`.
    fn error(&self, line: Option<usize>, field: &str, message: String) -> InputError;
}

/// A well built or changed in code: no file, no line; values shown in SI.
struct InCode;

impl Source for InCode {
    fn written(&self, _field: &str) -> Option<Written> {
        None
    }
    fn error(&self, _line: Option<usize>, field: &str, message: String) -> InputError {
        InputError::in_code(message).field(field)
    }
}

/// A checked value: SI value, and how a message names it.
#[derive(Clone)]
pub(crate) struct Val {
    pub si: f64,
    pub line: Option<usize>,
    pub field: String,
    pub text: String,
}

/// The unit an SI value of a dimension is shown in (`None`: a plain number).
pub(crate) fn si_unit(dim: Dimension) -> &'static str {
    match dim {
        Dimension::Length => "m",
        Dimension::Mass => "kg",
        Dimension::Time => "s",
        Dimension::Density => "kg/m3",
        Dimension::Pressure => "Pa",
        Dimension::Force => "N",
        Dimension::StrokeRate => "1/s",
        Dimension::InversePressure => "1/Pa",
        Dimension::DampingPerLength => "N*s/m2",
        Dimension::LinearDensity => "kg/m",
        Dimension::Angle => "rad",
        Dimension::Velocity => "m/s",
        Dimension::Viscosity => "Pa*s",
    }
}

type R = Result<(), InputError>;

/// The checks, table by table, against a [`Source`] that names the values.
pub(crate) struct Checker<'a> {
    pub src: &'a dyn Source,
}

impl Checker<'_> {
    /// The value at `field` (`dim`: its dimension; `None` for a plain number).
    pub fn val(&self, field: &str, si: f64, dim: Option<Dimension>) -> Val {
        match self.src.written(field) {
            Some(w) => Val {
                si,
                line: Some(w.line),
                field: w.field,
                text: w.text,
            },
            None => Val {
                si,
                line: None,
                field: field.to_string(),
                text: match dim {
                    Some(d) => format!("{si} {}", si_unit(d)),
                    None => format!("{si}"),
                },
            },
        }
    }

    fn len(&self, field: &str, si: f64) -> Val {
        self.val(field, si, Some(Dimension::Length))
    }

    pub fn err(&self, v: &Val, message: String) -> InputError {
        self.src.error(v.line, &v.field, message)
    }

    /// A value set in code may be infinite or NaN; one read from a file cannot.
    fn finite(&self, v: &Val) -> R {
        if v.si.is_finite() {
            Ok(())
        } else {
            Err(self.err(v, format!("{} is not a finite number", v.text)))
        }
    }

    /// Greater than zero (and finite).
    pub fn positive(&self, v: &Val) -> R {
        if v.si <= 0.0 {
            Err(self.err(v, format!("{} must be greater than zero", v.text)))
        } else {
            self.finite(v)
        }
    }

    /// Zero or more (and finite).
    pub fn non_negative(&self, v: &Val) -> R {
        if v.si < 0.0 {
            Err(self.err(v, format!("{} must not be negative", v.text)))
        } else {
            self.finite(v)
        }
    }

    /// Within `lo..=hi` (SI), `why` saying where the bounds come from.
    pub fn within(&self, v: &Val, lo: f64, hi: f64, shown: &str, why: &str) -> R {
        self.finite(v)?;
        if v.si < lo || v.si > hi {
            return Err(self.err(
                v,
                format!("{} is outside {shown}, the range accepted ({why})", v.text),
            ));
        }
        Ok(())
    }

    /// `range` is the interval shown, `ok` the test.
    pub fn in_range(&self, v: &Val, range: &str, ok: bool) -> R {
        if ok && v.si.is_finite() {
            Ok(())
        } else {
            Err(self.err(v, format!("{} is outside {range}", v.text)))
        }
    }

    /// `a` must be larger than `b` (named `what`).
    pub fn larger(&self, a: &Val, b: &Val, what: &str) -> R {
        if a.si > b.si {
            self.finite(a)
        } else {
            Err(self.err(
                a,
                format!("{} must be larger than {what} ({})", a.text, b.text),
            ))
        }
    }

    pub fn tubing(&self, t: &Tubing) -> R {
        let id = self.len("tubing.inner_diameter", t.inner_diameter);
        let od = self.len("tubing.outer_diameter", t.outer_diameter);
        self.positive(&id)?;
        self.larger(&od, &id, "tubing.inner_diameter")?;
        let p = Some(Dimension::Pressure);
        self.positive(&self.val("tubing.yield_strength", t.yield_strength, p))?;
        self.non_negative(&self.val("tubing.wellhead_pressure", t.wellhead_pressure, p))
    }

    /// Taper `ix` on its own and against the tubing.
    pub fn rod(&self, ix: usize, r: &RodTaper, tubing: &Tubing) -> R {
        let f = |k: &str| format!("rods[{ix}].{k}");
        let dia = self.len(&f("diameter"), r.diameter);
        self.positive(&dia)?;
        let rod_len = self.len(&f("rod_length"), r.rod_length);
        self.positive(&rod_len)?;
        self.positive(&self.len(&f("length"), r.length))?;
        let cd = self.len(&f("coupling_diameter"), r.coupling_diameter);
        self.larger(&cd, &dia, "the rod diameter")?;
        if cd.si >= tubing.inner_diameter {
            let tid = self.len("tubing.inner_diameter", tubing.inner_diameter);
            return Err(self.err(
                &cd,
                format!("{} does not fit in the tubing: it must be smaller than tubing.inner_diameter ({})", cd.text, tid.text),
            ));
        }
        let cl = self.len(&f("coupling_length"), r.coupling_length);
        self.positive(&cl)?;
        if cl.si >= rod_len.si {
            return Err(self.err(
                &cl,
                format!(
                    "{} must be shorter than the rod ({})",
                    cl.text, rod_len.text
                ),
            ));
        }
        let dens = self.val(&f("density"), r.density, Some(Dimension::Density));
        self.positive(&dens)?;
        self.within(
            &dens,
            1000.0,
            20_000.0,
            "1,000 to 20,000 kg/m3",
            "fibreglass rods weigh some 2,000 kg/m3, steel 7,850",
        )?;
        let e = self.val(
            &f("elastic_modulus"),
            r.elastic_modulus,
            Some(Dimension::Pressure),
        );
        self.positive(&e)?;
        self.within(
            &e,
            1e9,
            1e12,
            "1 to 1,000 GPa",
            "fibreglass rods have some 50 GPa, steel 210 GPa",
        )
    }

    /// The string: at least one taper, and it fits in the survey.
    pub fn rod_string(&self, rods: &[RodTaper], survey: &crate::Survey) -> R {
        let Some(last) = rods.len().checked_sub(1) else {
            return Err(self.src.error(
                None,
                "rods",
                "no rod taper: add at least one [[rods]] table".to_string(),
            ));
        };
        let string_length: f64 = rods.iter().map(|r| r.length).sum();
        let survey_end = survey.stations.last().map(|s| s.md).unwrap_or(0.0);
        if string_length > survey_end + 1e-9 {
            let v = self.len(&format!("rods[{last}].length"), rods[last].length);
            return Err(self.err(
                &v,
                format!(
                    "the rod string is {} m long but the survey ({}) ends at {survey_end:.2} m MD",
                    metres(string_length),
                    survey.path.display()
                ),
            ));
        }
        Ok(())
    }

    /// Guide `ix` on its own, against the tubing and the length of the string.
    pub fn guide(&self, ix: usize, g: &GuideSpec, tubing: &Tubing, string_length: f64) -> R {
        let f = |k: &str| format!("guides[{ix}].{k}");
        let from = self.len(&f("from"), g.from_md);
        let to = self.len(&f("to"), g.to_md);
        self.non_negative(&from)?;
        self.larger(&to, &from, &f("from"))?;
        if to.si > string_length + 1e-9 {
            return Err(self.err(
                &to,
                format!(
                    "{} is below the bottom of the rod string ({string_length:.2} m)",
                    to.text
                ),
            ));
        }
        if !(1..=100).contains(&g.per_rod) {
            let v = self.val(&f("per_rod"), f64::from(g.per_rod), None);
            return Err(self.err(&v, format!("{} is outside [1, 100] guides per rod", v.text)));
        }
        let od = self.len(&f("outer_diameter"), g.outer_diameter);
        self.positive(&od)?;
        if od.si >= tubing.inner_diameter {
            let tid = self.len("tubing.inner_diameter", tubing.inner_diameter);
            return Err(self.err(
                &od,
                format!(
                    "{} does not fit in the tubing (inner diameter {})",
                    od.text, tid.text
                ),
            ));
        }
        self.positive(&self.len(&f("length"), g.length))?;
        self.non_negative(&self.val(
            &f("wear_factor"),
            g.wear_factor,
            Some(Dimension::InversePressure),
        ))
    }

    /// Each guide is larger than the rod body where it sits.
    pub fn guides_fit_rods(&self, guides: &[GuideSpec], rods: &[RodTaper]) -> R {
        for (ix, g) in guides.iter().enumerate() {
            let mut top = 0.0;
            for r in rods {
                let bottom = top + r.length;
                if g.from_md < bottom && g.to_md > top && g.outer_diameter <= r.diameter {
                    let line = self.src.written(&format!("guides[{ix}]")).map(|w| w.line);
                    return Err(self.src.error(
                        line,
                        &format!("guides[{ix}].outer_diameter"),
                        format!(
                            "{:.1} mm is not larger than the rod ({:.1} mm) it is fitted to",
                            g.outer_diameter * 1e3,
                            r.diameter * 1e3
                        ),
                    ));
                }
                top = bottom;
            }
        }
        Ok(())
    }

    /// The pump, and that its plunger fits in the tubing.
    pub fn pump(&self, p: &Pump, tubing: &Tubing) -> R {
        let pr = Some(Dimension::Pressure);
        let pd = self.len("pump.plunger_diameter", p.plunger_diameter);
        self.positive(&pd)?;
        if pd.si >= tubing.inner_diameter {
            let tid = self.len("tubing.inner_diameter", tubing.inner_diameter);
            return Err(self.err(
                &pd,
                format!(
                    "{} does not fit in the tubing: the plunger must be smaller than tubing.inner_diameter ({})",
                    pd.text, tid.text
                ),
            ));
        }
        self.non_negative(&self.val("pump.intake_pressure", p.intake_pressure, pr))?;
        let fill = self.val("pump.fillage", p.fillage, None);
        self.in_range(&fill, "(0, 1]", fill.si > 0.0 && fill.si <= 1.0)?;
        let fr = self.val("pump.friction", p.friction, Some(Dimension::Force));
        self.non_negative(&fr)?;
        self.within(
            &fr,
            0.0,
            1e5,
            "0 to 100 kN",
            "plunger friction is some hundreds of lbf, a few kN",
        )
    }

    /// The fluid, and that the string sinks in it.
    pub fn fluid(&self, fl: &Fluid, rods: &[RodTaper]) -> R {
        let fd = self.val("fluid.density", fl.density, Some(Dimension::Density));
        self.positive(&fd)?;
        let damp = self.val("fluid.damping", fl.damping, None);
        self.non_negative(&damp)?;
        self.within(
            &damp,
            0.0,
            1.0,
            "0 to 1",
            "the damping ratio of the fundamental mode: 1 is critical damping; field values are 0.05 to 0.5",
        )?;
        for (field, v) in [
            ("fluid.damping_up", fl.damping_up),
            ("fluid.damping_down", fl.damping_down),
        ] {
            if let Some(v) = v {
                let d = self.val(field, v, None);
                self.non_negative(&d)?;
                self.within(&d, 0.0, 1.0, "0 to 1", "as fluid.damping")?;
            }
        }
        if let Some(r) = rods.iter().find(|r| r.density <= fl.density) {
            return Err(self.err(
                &fd,
                format!(
                    "{} is not lighter than the rods ({} kg/m3): the string would float",
                    fd.text, r.density
                ),
            ));
        }
        Ok(())
    }

    /// Stroke and speed, the stroke against the rod string (`string_length`, m), and the
    /// unit's own data.
    pub fn unit(&self, u: &PumpingUnit, string_length: f64) -> R {
        let mut stroke = self.len("unit.stroke", u.stroke);
        if stroke.line.is_none() {
            // A stroke not written (a conventional unit's geometry, a position file): the
            // line of `[unit]`.
            stroke.line = self.src.written("unit").map(|w| w.line);
        }
        self.positive(&stroke)?;
        if stroke.si > string_length {
            return Err(self.err(
                &stroke,
                format!(
                    "{} is longer than the rod string ({string_length:.2} m): the stroke must not exceed the string it moves",
                    stroke.text
                ),
            ));
        }
        self.positive(&self.val("unit.speed", u.speed, Some(Dimension::StrokeRate)))?;
        self.unit_speed_limit(u)?;
        match &u.kind {
            UnitKind::Harmonic => Ok(()),
            UnitKind::Conventional(g) => self.conventional(g),
            UnitKind::Measured { samples, .. } => self.measured(samples),
        }
    }

    /// API 11E geometry: positive lengths (G may be zero), and a crank that turns fully.
    pub fn conventional(&self, g: &ConventionalGeometry) -> R {
        let vals = [
            ("A", g.a),
            ("C", g.c),
            ("I", g.i),
            ("P", g.p),
            ("H", g.h),
            ("G", g.g),
            ("R", g.r),
        ];
        for (k, si) in vals {
            let v = self.len(&format!("unit.{k}"), si);
            if k == "G" {
                self.non_negative(&v)?;
            } else {
                self.positive(&v)?;
            }
        }
        // Four-bar assembly: crank centre to saddle bearing K; the crank turns fully when
        // |P - C| <= K - R and K + R <= P + C.
        let k = crank_to_saddle(g);
        if !(g.r < k && (g.p - g.c).abs() <= k - g.r && k + g.r <= g.p + g.c) {
            // Blame the crank R when a shorter crank would turn; otherwise no crank turns with
            // this pitman P, beam C and frame (I, H, G), and the pitman is named.
            let r_max = (k - (g.p - g.c).abs()).min(g.p + g.c - k);
            let key = if r_max > 0.0 { "R" } else { "P" };
            let blamed = self.len(&format!("unit.{key}"), if key == "R" { g.r } else { g.p });
            return Err(self.src.error(
                blamed.line,
                &blamed.field,
                format!(
                    "the geometry cannot turn a full crank revolution (need |P - C| <= K - R and K + R <= P + C, with K = sqrt(I^2 + (H - G)^2) = {k:.3} m)"
                ),
            ));
        }
        Ok(())
    }

    /// Measured motion: at least [`MIN_POSITION_SAMPLES`] samples (the periodic spline needs
    /// four), finite, time strictly increasing. (The position file reader guarantees this for
    /// a file; this is for samples set in code.)
    fn measured(&self, samples: &[(f64, f64)]) -> R {
        let v = self.val("unit.position_file", samples.len() as f64, None);
        if samples.len() < MIN_POSITION_SAMPLES {
            return Err(self.err(
                &v,
                format!(
                    "{} samples: the measured motion needs at least four",
                    samples.len()
                ),
            ));
        }
        for (i, w) in samples.windows(2).enumerate() {
            let ok = w.iter().all(|s| s.0.is_finite() && s.1.is_finite()) && w[1].0 > w[0].0;
            if !ok {
                return Err(self.err(
                    &v,
                    format!(
                        "samples {i} and {}: time must increase and values be finite",
                        i + 1
                    ),
                ));
            }
        }
        Ok(())
    }

    pub fn longitudinal(&self, l: &LongitudinalSettings, string_length: f64) -> R {
        if !(1..=100_000).contains(&l.max_cycles) {
            let v = self.val("longitudinal.max_cycles", f64::from(l.max_cycles), None);
            return Err(self.err(&v, format!("{} is outside [1, 100000]", v.text)));
        }
        let seg = self.len("longitudinal.segment_length", l.segment_length);
        self.positive(&seg)?;
        if seg.si < MIN_SEGMENT_LENGTH {
            return Err(self.err(
                &seg,
                format!(
                    "{} is shorter than {MIN_SEGMENT_LENGTH} m, the smallest segment length accepted (a tenth of the default 5 m; finer grids cost over 100 times the work of 5 m per cycle)",
                    seg.text
                ),
            ));
        }
        if seg.si > string_length {
            return Err(self.err(
                &seg,
                format!(
                    "{} is longer than the rod string ({string_length:.2} m)",
                    seg.text
                ),
            ));
        }
        let mu = self.val(
            "longitudinal.friction_coefficient",
            l.friction_coefficient,
            None,
        );
        self.non_negative(&mu)?;
        self.within(
            &mu,
            0.0,
            1.0,
            "0 to 1",
            "steel on steel in produced fluid is some 0.1 to 0.4",
        )?;
        self.positive(&self.val(
            "longitudinal.periodic_tolerance",
            l.periodic_tolerance,
            None,
        ))
    }

    pub fn transverse(&self, t: &TransverseSettings, rods: &[RodTaper]) -> R {
        let ns = self.len("transverse.node_spacing", t.node_spacing);
        self.positive(&ns)?;
        if ns.si < MIN_NODE_SPACING {
            return Err(self.err(
                &ns,
                format!(
                    "{} is finer than {MIN_NODE_SPACING} m, the smallest node spacing accepted (a tenth of the paper's 0.5 m; the explicit step shrinks with the spacing squared, so finer meshes cost over 1000 times the work of 0.5 m per cycle, and below about 2.5 cm the step falls under the solver's 1e-5 s floor)",
                    ns.text
                ),
            ));
        }
        if let Some(r) = rods.iter().find(|r| ns.si > r.rod_length) {
            return Err(self.err(
                &ns,
                format!(
                    "{} is longer than a rod ({} m): couplings must fall on nodes",
                    ns.text, r.rod_length
                ),
            ));
        }
        let time = Some(Dimension::Time);
        if let Some(dt) = t.time_step {
            self.positive(&self.val("transverse.time_step", dt, time))?;
        }
        let rest = self.val("transverse.restitution", t.restitution, None);
        self.in_range(&rest, "[0, 1]", (0.0..=1.0).contains(&rest.si))?;
        self.positive(&self.val("transverse.impact_duration", t.impact_duration, time))?;
        let damp = self.val(
            "transverse.damping",
            t.damping,
            Some(Dimension::DampingPerLength),
        );
        self.non_negative(&damp)?;
        self.within(
            &damp,
            0.0,
            1000.0,
            "0 to 1,000 N*s/m2",
            "the default is 0.5 N*s/m2; beyond some 1,000 the explicit RK4 step is no longer stable",
        )
    }

    pub fn wear(&self, w: &WearSettings) -> R {
        let ip = Some(Dimension::InversePressure);
        self.non_negative(&self.val("wear.tubing_wear_factor", w.tubing_wear_factor, ip))?;
        self.non_negative(&self.val("wear.rod_body_wear_factor", w.rod_body_wear_factor, ip))?;
        self.non_negative(&self.val("wear.coupling_wear_factor", w.coupling_wear_factor, ip))?;
        let run = self.val("wear.runtime_fraction", w.runtime_fraction, None);
        self.in_range(&run, "(0, 1]", run.si > 0.0 && run.si <= 1.0)?;
        let wall = self.val("wear.allowed_wall_loss", w.allowed_wall_loss, None);
        self.in_range(&wall, "(0, 1)", wall.si > 0.0 && wall.si < 1.0)?;
        self.non_negative(&self.val(
            "wear.guide_threshold",
            w.guide_threshold,
            Some(Dimension::Force),
        ))
    }

    /// The survey builds a trajectory (its errors name the survey file, where it has one).
    pub fn survey(&self, well: &Well) -> R {
        Trajectory::from_survey(&well.survey).map(|_| ())
    }
}

/// A length in m for a message: two decimals, or three significant digits in exponent form
/// when it is absurdly large (`1e300 m` of rods must not print 300 digits).
fn metres(v: f64) -> String {
    if v.abs() < 1e7 {
        format!("{v:.2}")
    } else {
        format!("{v:.2e}")
    }
}

/// Distance K from the crankshaft to the saddle bearing of a conventional unit, m.
pub(crate) fn crank_to_saddle(g: &ConventionalGeometry) -> f64 {
    (g.i * g.i + (g.h - g.g) * (g.h - g.g)).sqrt()
}

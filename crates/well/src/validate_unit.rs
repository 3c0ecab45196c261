//! The pumping speed's physical limit, [`MAX_SPEED_SPM`]: a check of `[unit]` beside those of
//! [`crate::validate`], which calls it.
//!
//! Field units run at 1 to 20 strokes per minute; the fastest short-stroke units reach some
//! 30. A speed far beyond (`1e6 spm`, or `6 1/s` meant as 6 spm) is a typing
//! error: the wave equation then diverges after some work, with a message that does not name
//! the input. It is refused at once instead, naming `unit.speed` (docs/formats.md, "Limits").

use crate::units::Dimension;
use crate::validate::Checker;
use crate::PumpingUnit;

/// Largest accepted `unit.speed`, strokes per minute: twice the 20 spm of field practice.
pub const MAX_SPEED_SPM: f64 = 40.0;

impl Checker<'_> {
    /// `unit.speed` at most [`MAX_SPEED_SPM`] (for a measured unit, one over the file's time
    /// span, so a file spanning less than 1.5 s is refused too).
    pub(crate) fn unit_speed_limit(&self, u: &PumpingUnit) -> Result<(), crate::InputError> {
        let mut speed = self.val("unit.speed", u.speed, Some(Dimension::StrokeRate));
        if speed.line.is_none() {
            // A speed not written (a measured unit's file): the line of `[unit]`.
            speed.line = self.src.written("unit").map(|w| w.line);
        }
        let spm = u.speed * 60.0;
        if spm <= MAX_SPEED_SPM {
            return Ok(());
        }
        // Written in spm, the value speaks for itself; otherwise say what it is in spm.
        let as_spm = if speed.text.contains("spm") {
            String::new()
        } else {
            let n = format!("{spm:.4}");
            format!(" ({} spm)", n.trim_end_matches('0').trim_end_matches('.'))
        };
        Err(self.err(
            &speed,
            format!(
                "{}{as_spm} is above the limit of {MAX_SPEED_SPM} spm (field units run at 1 to \
                 20 spm)",
                speed.text
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use crate::examples;

    #[test]
    fn a_speed_above_the_limit_is_refused_naming_the_field() {
        let mut w = examples::j_shaped();
        w.unit.speed = 40.0 / 60.0;
        w.validate().unwrap();
        w.unit.speed = 40.1 / 60.0;
        let e = w.validate().unwrap_err().to_string();
        assert!(e.contains("unit.speed"), "{e}");
        assert!(e.contains("(40.1 spm) is above the limit of 40 spm"), "{e}");
        w.unit.speed = 1e6 / 60.0;
        let e = w.validate().unwrap_err().to_string();
        assert!(e.contains("above the limit of 40 spm"), "{e}");
    }

    #[test]
    fn a_written_speed_is_named_by_file_line_and_text() {
        let toml = examples::STRAIGHT_30_TOML;
        assert!(examples::straight_inclined_30().is_ok());
        let speed = toml
            .lines()
            .find(|l| l.trim_start().starts_with("speed"))
            .unwrap();
        let line = toml.lines().position(|l| l == speed).unwrap() + 1;
        let fast = toml.replace(speed, "speed = \"1e6 spm\"");
        let e = examples::from_text("fast", &fast, examples::STRAIGHT_30_SURVEY)
            .unwrap_err()
            .to_string();
        assert!(e.contains(&format!(":{line}: unit.speed")), "{e}");
        assert!(
            e.contains("\"1e6 spm\" is above the limit of 40 spm"),
            "{e}"
        );
    }
}

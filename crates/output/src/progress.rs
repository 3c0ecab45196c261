//! Progress of long runs: a bar with an ETA on a terminal, plain lines otherwise.
//!
//! One [`Progress`] reports one piece of work, either a count of items (a batch's runs:
//! [`Progress::item_done`]) or a fraction (a phase of a report: [`Progress::set_fraction`]).
//! Where it writes is chosen once:
//!
//! - stderr is a terminal ([`Progress::stderr`]): an `indicatif` bar with the percentage, a
//!   live ETA and the caller's line as its message; lines that must stay on screen (a failure,
//!   the last item) are printed above the bar.
//! - stderr is not a terminal (a log file, Slurm, Kubernetes), or [`Progress::lines`] with any
//!   writer: plain lines, one per completed item (one per `every` of the fraction), so a log can
//!   be followed with `tail -f` and grepped.
//!
//! Writing never fails the work: a closed stderr, `/dev/full` or a writer error is ignored.
//!
//! The ETA of items is the elapsed time per item that cost time (a reused item costs
//! nothing: [`Outcome::Reused`]) times the items left; with several workers it already
//! includes their speed-up.
//!
//! ```
//! use rodwear_output::progress::{Outcome, Progress};
//! use std::sync::{Arc, Mutex};
//!
//! #[derive(Clone, Default)]
//! struct Log(Arc<Mutex<Vec<u8>>>);
//! impl std::io::Write for Log {
//!     fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
//!         self.0.lock().unwrap().extend_from_slice(b);
//!         Ok(b.len())
//!     }
//!     fn flush(&mut self) -> std::io::Result<()> { Ok(()) }
//! }
//!
//! let log = Log::default();
//! let p = Progress::lines(2, log.clone());
//! for well in ["a", "b"] {
//!     p.item_done(Outcome::Done, |t| format!("[{}/{}] {well}", t.done, t.total));
//! }
//! p.finish();
//! assert_eq!(String::from_utf8(log.0.lock().unwrap().clone()).unwrap(), "[1/2] a\n[2/2] b\n");
//! ```

use std::fmt;
use std::io::{IsTerminal, Write};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};

/// How a completed item counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Computed: counts in the ETA.
    Done,
    /// Reused from an earlier run: costs nothing, does not count in the ETA.
    Reused,
    /// Computed and failed: counts in the ETA, and its line stays on a terminal.
    Failed,
}

/// Where the work stands, given to the caller's line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// Items completed (with this one).
    pub done: u64,
    /// Items in all.
    pub total: u64,
    /// Since the start ([`Progress::start`] or construction), s.
    pub elapsed_s: f64,
    /// Estimated time left, s; `None` before an item that cost time has completed.
    pub eta_s: Option<f64>,
    /// The line goes into a bar on a terminal (which shows the ETA itself), not a log.
    pub terminal: bool,
}

#[derive(Debug)]
struct State {
    total: u64,
    done: u64,
    costly: u64,
    started: Instant,
    /// The item ETA at the last completed item, and when that was.
    eta: Option<(f64, Instant)>,
    /// The last step of the fraction printed in plain mode.
    fraction_step: Option<i64>,
    /// The bar's message (kept on screen when a new phase starts).
    message: String,
}

impl State {
    fn new(total: u64) -> Self {
        State {
            total,
            done: 0,
            costly: 0,
            started: Instant::now(),
            eta: None,
            fraction_step: None,
            message: String::new(),
        }
    }
}

/// Progress of one piece of work, on a terminal bar or as plain lines. Shared by worker
/// threads (`Sync`); see the module documentation.
pub struct Progress {
    /// On a terminal.
    bar: Option<ProgressBar>,
    /// Plain lines (`None` on a terminal and when hidden).
    sink: Option<Mutex<Box<dyn Write + Send>>>,
    state: Arc<Mutex<State>>,
    /// Plain mode prints a fraction's line when it reaches a new multiple of this.
    every: f64,
}

/// How often the bar redraws (its ETA counts down between items).
const TICK: Duration = Duration::from_millis(250);

/// Bar positions per unit of fraction.
const FRACTION_STEPS: u64 = 1000;

impl Progress {
    /// On stderr: a bar if stderr is a terminal, plain lines if it is not.
    pub fn stderr(total: u64) -> Self {
        if std::io::stderr().is_terminal() {
            Self::bar(total, ProgressDrawTarget::stderr())
        } else {
            Self::lines(total, std::io::stderr())
        }
    }

    /// Plain lines into `sink` (a log file, a buffer in tests), whatever it is.
    pub fn lines(total: u64, sink: impl Write + Send + 'static) -> Self {
        Progress {
            bar: None,
            sink: Some(Mutex::new(Box::new(sink))),
            state: Arc::new(Mutex::new(State::new(total))),
            every: 0.25,
        }
    }

    /// Reports nothing.
    pub fn hidden(total: u64) -> Self {
        Progress {
            bar: None,
            sink: None,
            state: Arc::new(Mutex::new(State::new(total))),
            every: 0.25,
        }
    }

    fn bar(total: u64, target: ProgressDrawTarget) -> Self {
        let state = Arc::new(Mutex::new(State::new(total)));
        let for_eta = Arc::clone(&state);
        let eta = move |s: &ProgressState, w: &mut dyn fmt::Write| {
            let item_eta = lock(&for_eta).eta;
            let left = match item_eta {
                // Count down from the estimate at the last completed item.
                Some((eta, at)) => Some((eta - at.elapsed().as_secs_f64()).max(0.0)),
                None if s.pos() > 0 => Some(s.eta().as_secs_f64()),
                None => None,
            };
            let _ = match left {
                Some(t) => write!(w, "ETA {}", human_duration(t)),
                None => write!(w, "ETA ?"),
            };
        };
        let style = ProgressStyle::with_template("{bar:30} {percent:>3}% {eta_left} {wide_msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .with_key("eta_left", eta);
        let bar = ProgressBar::with_draw_target(Some(total), target).with_style(style);
        if total > 0 {
            // Otherwise from `start`: a bar of 0 items would show 100 % until then.
            bar.enable_steady_tick(TICK);
        }
        Progress {
            bar: Some(bar),
            sink: None,
            state,
            every: 0.25,
        }
    }

    /// In plain mode, print a fraction's line each time it reaches a new multiple of
    /// `every` (default 0.25: at 0, 25, 50, 75 and 100 %); on a terminal every change shows.
    pub fn line_every(mut self, every: f64) -> Self {
        if every.is_finite() && every > 0.0 {
            self.every = every;
        }
        self
    }

    /// Whether this reports to a terminal bar.
    pub fn is_terminal(&self) -> bool {
        self.bar.is_some()
    }

    /// Start (again) with `total` items: counts, clock and fraction reset. On a terminal the
    /// previous message stays on screen above the bar (one line per phase).
    pub fn start(&self, total: u64) {
        let kept = {
            let mut s = lock(&self.state);
            let kept = std::mem::take(&mut s.message);
            *s = State::new(total);
            kept
        };
        if let Some(bar) = &self.bar {
            if !kept.is_empty() {
                bar.println(kept);
            }
            bar.set_message("");
            bar.set_length(total);
            bar.reset();
            bar.enable_steady_tick(TICK);
        }
    }

    /// A line that stays: above the bar on a terminal, a plain line otherwise.
    pub fn println(&self, line: &str) {
        if let Some(bar) = &self.bar {
            bar.println(line);
        } else {
            self.write_line(line);
        }
    }

    /// One item completed. `line` (given the counts and ETA) is printed as one plain line
    /// when not on a terminal; on a terminal its first line becomes the bar's message, and
    /// the whole of it stays on screen when the item failed or was the last.
    pub fn item_done(&self, outcome: Outcome, line: impl FnOnce(&Tick) -> String) -> Tick {
        let tick = {
            let mut s = lock(&self.state);
            s.done += 1;
            if outcome != Outcome::Reused {
                s.costly += 1;
            }
            let elapsed = s.started.elapsed().as_secs_f64();
            let left = s.total.saturating_sub(s.done);
            let eta_s = (s.costly > 0).then(|| elapsed / s.costly as f64 * left as f64);
            s.eta = eta_s.map(|e| (e, Instant::now()));
            Tick {
                done: s.done,
                total: s.total,
                elapsed_s: elapsed,
                eta_s,
                terminal: self.bar.is_some(),
            }
        };
        let text = line(&tick);
        match &self.bar {
            Some(bar) => {
                let first = text.lines().next().unwrap_or("").to_string();
                lock(&self.state).message.clone_from(&first);
                bar.set_position(tick.done.min(tick.total));
                bar.set_message(first);
                if outcome == Outcome::Failed || tick.done >= tick.total {
                    bar.println(&text);
                    lock(&self.state).message.clear();
                }
                if tick.done >= tick.total {
                    bar.finish_and_clear();
                }
            }
            None => self.write_line(&text),
        }
        tick
    }

    /// The work is `fraction` (0 to 1) done. On a terminal the bar follows and `line` is its
    /// message; in plain mode `line` is printed the first time and each time the fraction
    /// reaches a new multiple of [`line_every`](Self::line_every).
    pub fn set_fraction(&self, fraction: f64, line: impl FnOnce(&Tick) -> String) {
        let f = if fraction.is_nan() {
            0.0
        } else {
            fraction.clamp(0.0, 1.0)
        };
        let (tick, print) = {
            let mut s = lock(&self.state);
            let step = (f / self.every + 1e-9).floor() as i64;
            let print = s.fraction_step != Some(step);
            if print {
                s.fraction_step = Some(step);
            }
            let elapsed = s.started.elapsed().as_secs_f64();
            let tick = Tick {
                done: (f * FRACTION_STEPS as f64).round() as u64,
                total: FRACTION_STEPS,
                elapsed_s: elapsed,
                eta_s: (f > 0.0).then(|| elapsed / f * (1.0 - f)),
                terminal: self.bar.is_some(),
            };
            (tick, print)
        };
        match &self.bar {
            Some(bar) => {
                let text = line(&tick);
                lock(&self.state).message.clone_from(&text);
                bar.set_length(FRACTION_STEPS);
                bar.set_position(tick.done);
                bar.set_message(text);
            }
            None if print => self.write_line(&line(&tick)),
            None => {}
        }
    }

    /// Done: the bar is cleared (what was printed above it stays); the last message of a
    /// fraction stays on screen.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            let kept = std::mem::take(&mut lock(&self.state).message);
            if !bar.is_finished() {
                if !kept.is_empty() {
                    bar.println(kept);
                }
                bar.finish_and_clear();
            }
        } else if let Some(sink) = &self.sink {
            let _ = lock(sink).flush();
        }
    }

    fn write_line(&self, line: &str) {
        if let Some(sink) = &self.sink {
            let mut w = lock(sink);
            let _ = writeln!(w, "{line}");
            let _ = w.flush();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.finish();
    }
}

/// Write `text` to stderr as is, ignoring failures: unlike `eprint!`, which panics when
/// stderr cannot be written (`2>/dev/full`). For messages around the progress (a summary,
/// "wrote …") that must not fail the work.
pub fn eprint_lossy(text: &str) {
    let mut err = std::io::stderr().lock();
    let _ = err.write_all(text.as_bytes());
    let _ = err.flush();
}

/// Write `text` to stdout as is, ignoring failures: unlike `print!`, which panics when stdout
/// is closed, full (`>/dev/full`) or a pipe whose reader went away (`| head -1`). For the
/// "wrote …" lines of a command whose files are already in place.
pub fn print_lossy(text: &str) {
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes());
    let _ = out.flush();
}

/// A lock that a panic elsewhere does not make unusable (progress is best effort).
fn lock<T: ?Sized>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// `4.2 s`, `5 min 12 s`, `3 h 05 min`; `?` for a negative or not finite time.
pub fn human_duration(s: f64) -> String {
    if !s.is_finite() || s < 0.0 {
        return "?".into();
    }
    let t = s.round() as u64;
    if s < 60.0 {
        format!("{s:.1} s")
    } else if t < 3600 {
        format!("{} min {:02} s", t / 60, t % 60)
    } else {
        format!("{} h {:02} min", t / 3600, (t % 3600) / 60)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[derive(Clone, Default)]
    struct Log(Arc<Mutex<Vec<u8>>>);
    impl Write for Log {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().extend_from_slice(b);
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    impl Log {
        fn text(&self) -> String {
            String::from_utf8(self.0.lock().unwrap().clone()).unwrap()
        }
    }

    /// Like /dev/full: every write fails.
    struct Full;
    impl Write for Full {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::from_raw_os_error(28))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Err(std::io::Error::from_raw_os_error(28))
        }
    }

    #[test]
    fn plain_lines_one_per_item_with_counts_and_eta() {
        let log = Log::default();
        let p = Progress::lines(3, log.clone());
        let fmt = |t: &Tick| format!("{}/{} eta={}", t.done, t.total, t.eta_s.is_some());
        let a = p.item_done(Outcome::Reused, fmt);
        assert_eq!((a.done, a.eta_s), (1, None), "a reused item gives no ETA");
        let b = p.item_done(Outcome::Done, fmt);
        assert!(b.eta_s.unwrap() >= 0.0 && !b.terminal);
        p.item_done(Outcome::Failed, fmt);
        p.finish();
        assert_eq!(log.text(), "1/3 eta=false\n2/3 eta=true\n3/3 eta=true\n");
    }

    #[test]
    fn the_eta_is_time_per_computed_item_times_items_left() {
        let p = Progress::hidden(4);
        std::thread::sleep(Duration::from_millis(40));
        p.item_done(Outcome::Reused, |_| String::new());
        let t = p.item_done(Outcome::Done, |_| String::new());
        // One computed item in >= 40 ms, two left: >= 80 ms.
        let eta = t.eta_s.unwrap();
        assert!(eta >= 0.08 && eta < 2.0 * t.elapsed_s + 0.1, "{eta} {t:?}");
    }

    #[test]
    fn fractions_print_at_each_quarter_in_plain_mode() {
        let log = Log::default();
        let p = Progress::lines(0, log.clone());
        for i in 0..=20 {
            let f = f64::from(i) / 20.0;
            p.set_fraction(f, |t| format!("{} %", t.done / 10));
        }
        assert_eq!(log.text(), "0 %\n25 %\n50 %\n75 %\n100 %\n");
        p.start(0);
        p.set_fraction(0.5, |_| "again".into());
        assert!(log.text().ends_with("100 %\nagain\n"));
    }

    #[test]
    fn failing_writes_do_not_panic() {
        let p = Progress::lines(2, Full);
        p.println("batch: 2 runs");
        p.item_done(Outcome::Done, |_| "x".into());
        p.set_fraction(0.5, |_| "y".into());
        p.item_done(Outcome::Failed, |_| "z\n    why".into());
        p.finish();
    }

    #[test]
    fn a_hidden_bar_still_counts() {
        let p = Progress::bar(2, ProgressDrawTarget::hidden());
        assert!(p.is_terminal());
        p.println("kept");
        let t = p.item_done(Outcome::Done, |t| format!("{}/{}", t.done, t.total));
        assert!(t.terminal && t.done == 1);
        p.item_done(Outcome::Failed, |_| "failed\n  why".into());
        p.start(5);
        p.set_fraction(0.3, |_| "phase".into());
        p.finish();
    }

    #[test]
    fn durations() {
        assert_eq!(human_duration(4.31), "4.3 s");
        assert_eq!(human_duration(312.0), "5 min 12 s");
        assert_eq!(human_duration(7300.0), "2 h 01 min");
        assert_eq!(human_duration(f64::NAN), "?");
    }
}

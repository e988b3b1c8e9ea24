//! One style of progress for every long stage of the command (the tension loading, the beams
//! of a study, the calibration tests): `[stage] k/N runs, elapsed 2m10s, ETA 6m`, drawn as an
//! indicatif bar on a terminal and printed as plain lines otherwise (a log file, a pipe), where
//! indicatif draws nothing.
//!
//! A stage's bar is scaled to its real end: the items of a stage weigh what they are expected
//! to cost (a beam's particles × steps), and a continuous stage (the tension loading) reports
//! the fraction of its own stop criterion that it has reached.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::fmt::Write as _;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Resolution of a bar: its length in ticks.
const TICKS: u64 = 10_000;

/// Least time between two plain lines of a continuous stage (s).
const PLAIN_INTERVAL_S: f64 = 20.0;

/// A duration as `45s`, `2m10s` or `1h05m`.
pub fn clock(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    match s {
        0..=59 => format!("{s}s"),
        60..=3599 => format!("{}m{:02}s", s / 60, s % 60),
        _ => format!("{}h{:02}m", s / 3600, (s % 3600) / 60),
    }
}

/// A remaining time, coarser: `40s`, `6m`, `1h05m`.
pub fn eta(s: f64) -> String {
    let s = s.max(0.0);
    if s < 60.0 {
        format!("{:.0}s", s.ceil())
    } else if s < 3600.0 {
        format!("{:.0}m", (s / 60.0).ceil())
    } else {
        let m = (s / 60.0).ceil() as u64;
        format!("{}h{:02}m", m / 60, m % 60)
    }
}

/// What the display of a stage needs, shared with the bar's template keys.
struct Shared {
    /// Items finished (a continuous stage has none).
    done: AtomicU64,
    /// Expected time of the whole stage before anything finished (s, `f64` bits; 0: unknown).
    expected_s: AtomicU64,
}

/// One long stage: `total` items of the given weights, or a continuous fraction.
pub struct Stage {
    name: String,
    unit: &'static str,
    /// Item weights (empty: a continuous stage).
    weights: Vec<f64>,
    total_weight: f64,
    /// Weight finished (ticks).
    ticks: AtomicU64,
    shared: Arc<Shared>,
    bar: ProgressBar,
    /// Plain lines instead of a bar (stderr is not a terminal).
    plain: bool,
    quiet: bool,
    start: Instant,
    last_line: Mutex<Instant>,
}

impl Stage {
    /// A stage of `weights.len()` items (`unit`: "runs", "beams", ...), each expected to cost its
    /// weight; hidden when `quiet`.
    pub fn items(name: &str, unit: &'static str, weights: Vec<f64>, quiet: bool) -> Stage {
        let total_weight = weights.iter().sum::<f64>().max(f64::MIN_POSITIVE);
        Stage::new(name, unit, weights, total_weight, quiet)
    }

    /// A continuous stage, whose fraction done is set by [`Stage::set_fraction`].
    pub fn continuous(name: &str, quiet: bool) -> Stage {
        Stage::new(name, "", vec![], 1.0, quiet)
    }

    fn new(name: &str, unit: &'static str, weights: Vec<f64>, total: f64, quiet: bool) -> Stage {
        let tty = std::io::stderr().is_terminal();
        let shared = Arc::new(Shared {
            done: AtomicU64::new(0),
            expected_s: AtomicU64::new(0),
        });
        let bar = if quiet || !tty {
            ProgressBar::with_draw_target(Some(TICKS), ProgressDrawTarget::hidden())
        } else {
            ProgressBar::new(TICKS)
        };
        let n = weights.len() as u64;
        let counts = shared.clone();
        let timing = shared.clone();
        let style = ProgressStyle::with_template("[{prefix}] {count}{times} [{bar:30}] {wide_msg}")
            .expect("template")
            .progress_chars("=> ")
            .with_key(
                "count",
                move |_: &ProgressState, w: &mut dyn std::fmt::Write| {
                    if n > 0 {
                        let _ = write!(w, "{}/{n} {unit}, ", counts.done.load(Ordering::Relaxed));
                    }
                },
            )
            .with_key(
                "times",
                move |s: &ProgressState, w: &mut dyn std::fmt::Write| {
                    let f = s.fraction() as f64;
                    let _ = w.write_str(&times(s.elapsed(), f, expected(&timing)));
                },
            );
        bar.set_style(style);
        bar.set_prefix(name.to_string());
        if !quiet && tty {
            bar.enable_steady_tick(Duration::from_secs(1));
        }
        Stage {
            name: name.to_string(),
            unit,
            weights,
            total_weight: total,
            ticks: AtomicU64::new(0),
            shared,
            bar,
            plain: !quiet && !tty,
            quiet,
            start: Instant::now(),
            last_line: Mutex::new(Instant::now()),
        }
    }

    /// Expect the whole stage to take `seconds` (the ETA until the first item finishes).
    pub fn expect(self, seconds: f64) -> Stage {
        self.shared
            .expected_s
            .store(seconds.max(0.0).to_bits(), Ordering::Relaxed);
        self
    }

    /// The stage's status: `[name] k/N unit, elapsed …, ETA …`.
    pub fn status(&self) -> String {
        let mut s = format!("[{}] ", self.name);
        if !self.weights.is_empty() {
            let done = self.shared.done.load(Ordering::Relaxed);
            let _ = write!(s, "{done}/{} {}, ", self.weights.len(), self.unit);
        }
        let f = (self.ticks.load(Ordering::Relaxed) as f64 / TICKS as f64).min(1.0);
        s + &times(self.start.elapsed(), f, expected(&self.shared))
    }

    /// Item `k` finished; `line` says how (printed above the bar, or with the status when plain).
    pub fn item_done(&self, k: usize, line: &str) {
        let w = self.weights.get(k).copied().unwrap_or(0.0) / self.total_weight;
        let add = (w * TICKS as f64).round() as u64;
        let ticks = self.ticks.fetch_add(add, Ordering::Relaxed) + add;
        let done = self.shared.done.fetch_add(1, Ordering::Relaxed) + 1;
        if done as usize >= self.weights.len() {
            self.ticks.store(TICKS, Ordering::Relaxed);
        }
        self.bar
            .set_position(match done as usize >= self.weights.len() {
                true => TICKS,
                false => ticks.min(TICKS),
            });
        if self.plain {
            eprintln!("dembond: {}: {line}", self.status());
        } else if !self.quiet && !line.is_empty() {
            self.bar.println(format!("dembond: {line}"));
        }
    }

    /// A continuous stage is this fraction (0 … 1) of the way to its end; `msg` says where.
    pub fn set_fraction(&self, fraction: f64, msg: &str) {
        let ticks = (fraction.clamp(0.0, 1.0) * TICKS as f64) as u64;
        self.ticks.fetch_max(ticks, Ordering::Relaxed);
        self.bar.set_position(self.ticks.load(Ordering::Relaxed));
        self.bar.set_message(msg.to_string());
        if self.plain {
            let mut last = self.last_line.lock().expect("lock");
            if last.elapsed().as_secs_f64() >= PLAIN_INTERVAL_S {
                *last = Instant::now();
                eprintln!("dembond: {}: {msg}", self.status());
            }
        }
    }

    /// Print a line (a warning, a note) above the bar, or alone when there is no bar; printed
    /// even when quiet if `always`.
    pub fn println(&self, line: &str, always: bool) {
        if self.bar.is_hidden() {
            if always || !self.quiet {
                eprintln!("{line}");
            }
        } else {
            self.bar.println(line);
        }
    }

    /// The stage is over: clear the bar; plain, say how long it took.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
        if self.plain {
            let n = self.weights.len();
            let count = match n {
                0 => String::new(),
                _ => format!(
                    "{}/{n} {}, ",
                    self.shared.done.load(Ordering::Relaxed),
                    self.unit
                ),
            };
            eprintln!(
                "dembond: [{}] {count}done in {}",
                self.name,
                clock(self.start.elapsed().as_secs_f64())
            );
        }
    }
}

/// The expected time of a stage (s), if one was given.
fn expected(shared: &Shared) -> Option<f64> {
    let e = f64::from_bits(shared.expected_s.load(Ordering::Relaxed));
    (e > 0.0).then_some(e)
}

/// `elapsed 2m10s, ETA 6m` for a stage `fraction` done after `elapsed`: the ETA from its rate
/// so far, or before any progress from the `expected` time of the whole stage.
fn times(elapsed: Duration, fraction: f64, expected: Option<f64>) -> String {
    let t = elapsed.as_secs_f64();
    let left = if fraction >= 1.0 {
        Some(0.0)
    } else if fraction > 0.0 {
        Some(t * (1.0 - fraction) / fraction)
    } else {
        expected.map(|e| (e - t).max(0.0))
    };
    match left {
        Some(s) => format!("elapsed {}, ETA {}", clock(t), eta(s)),
        None => format!("elapsed {}, ETA –", clock(t)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_a_clock() {
        assert_eq!(clock(45.2), "45s");
        assert_eq!(clock(130.0), "2m10s");
        assert_eq!(clock(3900.0), "1h05m");
        assert_eq!(eta(359.0), "6m");
        assert_eq!(eta(12.0), "12s");
        assert_eq!(eta(3700.0), "1h02m");
    }

    #[test]
    fn the_eta_comes_from_the_rate_or_the_estimate() {
        let t = Duration::from_secs(130);
        assert_eq!(times(t, 0.25, None), "elapsed 2m10s, ETA 7m");
        assert_eq!(times(t, 0.0, Some(490.0)), "elapsed 2m10s, ETA 6m");
        assert_eq!(times(t, 0.0, None), "elapsed 2m10s, ETA –");
        assert_eq!(times(t, 1.0, None), "elapsed 2m10s, ETA 0s");
    }

    #[test]
    fn a_stage_counts_its_items_by_weight() {
        let s = Stage::items("size_effect", "beams", vec![3.0, 1.0], true);
        s.item_done(0, "");
        assert!(s.status().starts_with("[size_effect] 1/2 beams, elapsed "));
        assert_eq!(s.ticks.load(Ordering::Relaxed), 7500);
        s.item_done(1, "");
        assert_eq!(s.ticks.load(Ordering::Relaxed), TICKS);
    }
}

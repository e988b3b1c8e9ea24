//! One style of progress for every long stage of the command (the tension loading, the beams
//! of a study, the calibration tests): `[stage] k/N runs, elapsed 2m10s, ETA 6m`, drawn as an
//! indicatif bar on a terminal and printed as plain lines otherwise (a log file, a pipe), where
//! indicatif draws nothing.
//!
//! A stage's bar is scaled to its real end. Its items weigh the seconds they are expected to
//! take (a beam's from its particles × steps), and a running item counts for the share of its
//! expected time it has run (at the pace the finished items kept, and never past 90 %), so that
//! one long run beside short ones does not stall the ETA. A continuous stage (the tension
//! loading) reports the fraction of its own stop criterion that it has reached.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::io::IsTerminal;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Resolution of a bar: its length in ticks.
const TICKS: u64 = 10_000;

/// Least time between two plain lines of a continuous stage (s).
const PLAIN_INTERVAL_S: f64 = 20.0;

/// The largest share of its expected time that a running item counts for.
const RUNNING_CAP: f64 = 0.9;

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

/// Where a stage stands: what its items weigh, which are done or running, or (a continuous
/// stage) its fraction.
#[derive(Debug, Default)]
struct Progress {
    /// Expected seconds of each item (empty: a continuous stage).
    weights: Vec<f64>,
    /// Items finished, and their expected and actual seconds.
    done: usize,
    done_expected_s: f64,
    done_actual_s: f64,
    /// Items running, since when.
    running: Vec<(usize, Instant)>,
    /// A continuous stage's fraction.
    fraction: f64,
    /// Expected time of the whole stage (s), for the ETA before anything has progressed.
    expected_s: Option<f64>,
}

impl Progress {
    /// The fraction of the stage done at `now`.
    fn fraction(&self, now: Instant) -> f64 {
        if self.weights.is_empty() {
            return self.fraction;
        }
        if self.done >= self.weights.len() {
            return 1.0;
        }
        let total: f64 = self.weights.iter().sum::<f64>().max(f64::MIN_POSITIVE);
        // The finished items' pace: actual over expected seconds.
        let pace = match self.done_expected_s > 0.0 {
            true => (self.done_actual_s / self.done_expected_s).max(1e-3),
            false => 1.0,
        };
        let running: f64 = self
            .running
            .iter()
            .map(|&(k, since)| {
                let w = self.weights[k];
                let ran = now.saturating_duration_since(since).as_secs_f64();
                let share = ran / (w * pace).max(f64::MIN_POSITIVE);
                w * share.min(RUNNING_CAP)
            })
            .sum();
        ((self.done_expected_s + running) / total).min(1.0)
    }

    /// `k/N unit, ` (nothing for a continuous stage).
    fn count(&self, unit: &str) -> String {
        match self.weights.len() {
            0 => String::new(),
            n => format!("{}/{n} {unit}, ", self.done),
        }
    }
}

/// One long stage: items of expected durations, or a continuous fraction.
pub struct Stage {
    name: String,
    unit: &'static str,
    progress: Arc<Mutex<Progress>>,
    bar: ProgressBar,
    /// Plain lines instead of a bar (stderr is not a terminal).
    plain: bool,
    quiet: bool,
    start: Instant,
    last_line: Mutex<Instant>,
}

impl Stage {
    /// A stage of `seconds.len()` items (`unit`: "runs", "beams", ...), each expected to take
    /// its `seconds` (only their ratios matter when `expect` is given); hidden when `quiet`.
    pub fn items(name: &str, unit: &'static str, seconds: Vec<f64>, quiet: bool) -> Stage {
        Stage::new(name, unit, seconds, quiet)
    }

    /// A continuous stage, whose fraction done is set by [`Stage::set_fraction`].
    pub fn continuous(name: &str, quiet: bool) -> Stage {
        Stage::new(name, "", vec![], quiet)
    }

    fn new(name: &str, unit: &'static str, weights: Vec<f64>, quiet: bool) -> Stage {
        let tty = std::io::stderr().is_terminal();
        let progress = Arc::new(Mutex::new(Progress {
            weights,
            ..Progress::default()
        }));
        let bar = if quiet || !tty {
            ProgressBar::with_draw_target(Some(TICKS), ProgressDrawTarget::hidden())
        } else {
            ProgressBar::new(TICKS)
        };
        let shared = progress.clone();
        let key = move |s: &ProgressState, w: &mut dyn std::fmt::Write| {
            let p = shared.lock().expect("lock");
            let f = p.fraction(Instant::now());
            let _ = write!(
                w,
                "{}{}",
                p.count(unit),
                times(s.elapsed(), f, p.expected_s)
            );
        };
        let style = ProgressStyle::with_template("[{prefix}] {status} [{bar:30}] {wide_msg}")
            .expect("template")
            .progress_chars("=> ")
            .with_key("status", key);
        bar.set_style(style);
        bar.set_prefix(name.to_string());
        if !quiet && tty {
            bar.enable_steady_tick(Duration::from_secs(1));
        }
        Stage {
            name: name.to_string(),
            unit,
            progress,
            bar,
            plain: !quiet && !tty,
            quiet,
            start: Instant::now(),
            last_line: Mutex::new(Instant::now()),
        }
    }

    /// Expect the whole stage to take `seconds` (the ETA until it has progressed).
    pub fn expect(self, seconds: f64) -> Stage {
        self.lock().expected_s = Some(seconds.max(0.0));
        self
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Progress> {
        self.progress.lock().expect("lock")
    }

    /// The stage's status: `[name] k/N unit, elapsed …, ETA …`.
    pub fn status(&self) -> String {
        let p = self.lock();
        let f = p.fraction(Instant::now());
        let t = times(self.start.elapsed(), f, p.expected_s);
        format!("[{}] {}{t}", self.name, p.count(self.unit))
    }

    /// Move the bar to the fraction done now.
    fn redraw(&self) {
        let f = self.lock().fraction(Instant::now());
        self.bar.set_position((f * TICKS as f64) as u64);
    }

    /// Item `k` has started.
    pub fn item_started(&self, k: usize) {
        self.lock().running.push((k, Instant::now()));
    }

    /// Item `k` finished; `line` says how (printed above the bar, or with the status when plain).
    pub fn item_done(&self, k: usize, line: &str) {
        {
            let mut p = self.lock();
            let since = p.running.iter().position(|r| r.0 == k);
            let started = since.map(|i| p.running.swap_remove(i).1);
            let w = p.weights.get(k).copied().unwrap_or(0.0);
            p.done += 1;
            if let Some(t) = started {
                // Only timed items tell the pace.
                p.done_actual_s += t.elapsed().as_secs_f64();
                p.done_expected_s += w;
            } else {
                p.done_actual_s += w;
                p.done_expected_s += w;
            }
        }
        self.redraw();
        if self.plain {
            eprintln!("dembond: {}: {line}", self.status());
        } else if !self.quiet && !line.is_empty() {
            self.bar.println(format!("dembond: {line}"));
        }
    }

    /// A continuous stage is this fraction (0 … 1) of the way to its end; `msg` says where.
    pub fn set_fraction(&self, fraction: f64, msg: &str) {
        {
            let mut p = self.lock();
            p.fraction = p.fraction.max(fraction.clamp(0.0, 1.0));
        }
        self.redraw();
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
            let count = self.lock().count(self.unit);
            eprintln!(
                "dembond: [{}] {count}done in {}",
                self.name,
                clock(self.start.elapsed().as_secs_f64())
            );
        }
    }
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
    fn a_stage_counts_its_items_by_weight_and_its_running_ones_by_time() {
        let s = Stage::items("size_effect", "beams", vec![3.0, 1.0], true);
        s.item_done(0, "");
        assert!(s.status().starts_with("[size_effect] 1/2 beams, elapsed "));
        let now = Instant::now();
        assert_eq!(s.lock().fraction(now), 0.75);
        s.item_done(1, "");
        assert_eq!(s.lock().fraction(now), 1.0);
        // A long item running beside finished short ones counts for its share of its time, at
        // the pace they kept (here twice as slow as expected), at most 90 %.
        let p = Progress {
            weights: vec![100.0, 10.0, 10.0],
            done: 2,
            done_expected_s: 20.0,
            done_actual_s: 40.0,
            running: vec![(0, now - Duration::from_secs(50))],
            ..Progress::default()
        };
        let f = p.fraction(now);
        assert!((f - (20.0 + 25.0) / 120.0).abs() < 1e-3, "{f}");
        let late = Progress {
            running: vec![(0, now - Duration::from_secs(1000))],
            ..p
        };
        assert!((late.fraction(now) - (20.0 + 90.0) / 120.0).abs() < 1e-9);
    }
}

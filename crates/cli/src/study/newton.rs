//! The Newton–Raphson study: methods, tolerances and caps of the inversion of Eq. (15) (κ from
//! the stored damage D_f of the exponential softening bond), the largest relative error in κ over
//! the softening branch against ns per inversion.

use super::{Point, Study};
use dembond::laws::curve::SofteningCurve;
use dembond::laws::exponential_softening::ExponentialCurve;
use dembond::laws::{InversionMethod, Newton};
use std::hint::black_box;
use std::time::Instant;

/// One setting: its label, its tolerance (m, the study's knob), the inversion options, and the
/// start of the force-based iterations as a multiple of the true κ (0: not used).
type Setting = (String, f64, Newton, f64);

/// The softening branch the inversions are measured on: the true κ of each call, the damage it
/// gives, and the exact inverse of each stored D_f.
struct Branch {
    curve: ExponentialCurve,
    truth: Vec<f64>,
    damages: Vec<f64>,
    refs: Vec<f64>,
}

impl Branch {
    /// Section 3.1, α = 0: S = 35 kN, K = 33 GN/m, A g_f = 0.25 J; `calls` damage values over the
    /// whole softening branch, x = (κ − u_e)/δ up to 13.8, where the bond breaks
    /// (S_sof = 1e-6 S).
    fn new(calls: usize) -> Branch {
        let curve = ExponentialCurve::new(35e3, 33e9, 2.0 * 5e-3 * 25.0);
        let truth: Vec<f64> = (0..calls)
            .map(|k| {
                let x = 13.8 * ((k as f64 + 0.5) / calls as f64).powi(2);
                curve.u_e + x * curve.delta
            })
            .collect();
        let damages: Vec<f64> = truth.iter().map(|k| curve.damage(*k)).collect();
        // The exact inverse of each stored D_f: Newton on the log form, polished from the true κ.
        let refs: Vec<f64> = damages
            .iter()
            .zip(&truth)
            .map(|(d, k)| {
                let c = curve.u_e / curve.delta;
                let t = c + c.ln() - (-d).ln_1p();
                let mut y = k / curve.delta;
                for _ in 0..8 {
                    y -= (y + y.ln() - t) / (1.0 + 1.0 / y);
                }
                y * curve.delta
            })
            .collect();
        Branch {
            curve,
            truth,
            damages,
            refs,
        }
    }

    /// The point of one setting: its largest relative error, its mean iterations and fallbacks,
    /// and its cost per inversion (one thread, best of 3).
    fn point(&self, (label, tol, newton, guess): Setting) -> Point {
        let calls = self.truth.len();
        let guesses: Vec<f64> = self.truth.iter().map(|k| guess * k).collect();
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let t = Instant::now();
            for (d, g) in self.damages.iter().zip(&guesses) {
                black_box(
                    self.curve
                        .kappa_from_damage_from(black_box(*d), &newton, *g),
                );
            }
            best = best.min(t.elapsed().as_secs_f64());
        }
        let (mut max_err, mut iters, mut fallbacks) = (0.0f64, 0u64, 0u64);
        for ((d, r), g) in self.damages.iter().zip(&self.refs).zip(&guesses) {
            let inv = self.curve.kappa_from_damage_from(*d, &newton, *g);
            max_err = max_err.max((inv.kappa - r).abs() / r);
            iters += inv.iterations as u64;
            fallbacks += inv.fallback as u64;
        }
        Point {
            label,
            setting: tol,
            error: max_err,
            cost: best * 1e9 / calls as f64,
            extra: vec![
                ("mean iterations".into(), iters as f64 / calls as f64),
                (
                    "fallbacks (%)".into(),
                    100.0 * fallbacks as f64 / calls as f64,
                ),
            ],
            failed: None,
        }
    }
}

/// The settings: the paper's iteration at several tolerances and caps, from the closed-form
/// estimate, the log form, the closed form (Lambert W), and the start from the force. The
/// study's knob is the absolute stop of the Newton step (m); [`Newton::tolerance`] is relative to
/// the elastic limit of the direction, `u_e` (m) here, so each setting passes tol/u_e.
fn settings(u_e: f64) -> Vec<Setting> {
    let mut settings: Vec<Setting> = vec![];
    for cap in [5u32, 20, 50] {
        for tol in [1e-6, 1e-8, 1e-10, 1e-12, 1e-14] {
            settings.push((
                format!("paper NR, tol {tol:.0e} m, cap {cap}"),
                tol,
                Newton {
                    tolerance: tol / u_e,
                    max_iterations: cap,
                    method: InversionMethod::Paper,
                },
                0.0,
            ));
        }
    }
    for tol in [1e-9, 1e-12] {
        settings.push((
            format!("paper NR from the closed-form estimate, tol {tol:.0e} m"),
            tol,
            Newton {
                tolerance: tol / u_e,
                max_iterations: 50,
                method: InversionMethod::PaperFromEstimate,
            },
            0.0,
        ));
    }
    for (label, method, guess) in [
        ("log-form Newton", InversionMethod::LogNewton, 0.0),
        ("Lambert W (closed form)", InversionMethod::LambertW, 0.0),
        (
            "paper NR from the force, bond on its surface",
            InversionMethod::PaperFromForce,
            1.0,
        ),
        (
            "paper NR from the force, start 1e-6 high (a packing's turning direction)",
            InversionMethod::PaperFromForce,
            1.0 + 1e-6,
        ),
        (
            "paper NR from the force, start 1e-3 high (a sharper turn)",
            InversionMethod::PaperFromForce,
            1.0 + 1e-3,
        ),
        (
            "paper NR from the force, start 10 % low (unloaded)",
            InversionMethod::PaperFromForce,
            0.9,
        ),
    ] {
        settings.push((
            label.into(),
            1e-12,
            Newton {
                method,
                ..Newton::default()
            },
            guess,
        ));
    }
    settings
}

/// The Newton–Raphson study: methods, tolerances and caps of the inversion of Eq. (15).
pub fn newton(quick: bool) -> Study {
    let calls = if quick { 20_000 } else { 200_000 };
    let branch = Branch::new(calls);
    let points = settings(branch.curve.u_e)
        .into_iter()
        .map(|s| branch.point(s))
        .collect();
    Study {
        key: "newton",
        title: "Inversion of Eq. (15): error in kappa against cost".into(),
        error_label: "max relative error in kappa".into(),
        cost_label: "ns per inversion".into(),
        points,
        notes: vec![
            format!(
                "Section 3.1 bond at alpha = 0 (S = 35 kN, K = 33 GN/m, A g_f = 0.25 J), {calls} \
                 damage values over the softening branch up to breakage; reference: the exact \
                 inverse of each stored D_f (log-form Newton polished from the true kappa). One \
                 thread, best of 3."
            ),
            "The paper's tolerance is 1e-6 um = 1e-12 m. Past the cap the paper's iteration \
             falls back to the log-form Newton (counted in 'fallbacks'). Its Newton step is \
             evaluated as ((1 - D_f)/a - 1) u delta/(u + delta) with 1/a = (u/u_e)exp(x), which \
             keeps the digits of 1 - D_f as D_f -> 1, so its error is that of its tolerance."
                .into(),
        ],
    }
}

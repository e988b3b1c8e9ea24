//! The size effect's optional calibrations (section 4.1, Table 2) on our packing: the
//! stiffnesses K_n and K_s to Table 2's E and ν (uniaxial compression), then the strengths σ_t
//! and σ_s to its Brazilian f_t. The paper calibrated Table 3 on its own packing.

use super::super::*;
use dembond_engine::calibration as cal;

/// The strengths of one law calibrated to Table 2's tensile strength on our packing.
#[derive(Clone, Debug, Serialize)]
pub struct StrengthCalibration {
    /// Factor on Table 3's σ_t and σ_s (their ratio kept; K_n, K_s, g_f unchanged).
    pub factor: f64,
    /// Secant rounds (Brazilian runs after the one with Table 3's strengths).
    pub rounds: usize,
    /// Brazilian f_t with Table 3's strengths (MPa).
    pub ft_table3_mpa: f64,
    /// Brazilian f_t with the calibrated strengths (MPa).
    pub ft_calibrated_mpa: f64,
    /// Table 2's f_t (MPa), the target.
    pub ft_paper_mpa: f64,
}

/// The stiffnesses of one law calibrated to Table 2's E and ν on our packing.
#[derive(Clone, Debug, Serialize)]
pub struct StiffnessCalibration {
    /// Calibrated K_n (N/m, per unit thickness).
    pub kn_n_per_m: f64,
    /// Calibrated K_s (N/m, per unit thickness).
    pub ks_n_per_m: f64,
    /// Compression runs after the one with Table 3's stiffnesses.
    pub rounds: usize,
    /// E (GPa) and ν with Table 3's K_n and K_s.
    pub e_table3_gpa: f64,
    /// See `e_table3_gpa`.
    pub nu_table3: f64,
    /// E (GPa) and ν with the calibrated ones (the last run).
    pub e_calibrated_gpa: f64,
    /// See `e_calibrated_gpa`.
    pub nu_calibrated: f64,
    /// Table 2's E (GPa) and ν, the targets.
    pub e_paper_gpa: f64,
    /// See `e_paper_gpa`.
    pub nu_paper: f64,
}

/// Tolerances of the stiffness calibration: relative on E, absolute on ν.
pub const STIFFNESS_TOLERANCE: (f64, f64) = (0.02, 0.005);

/// Most rounds of the stiffness calibration.
pub const STIFFNESS_ROUNDS: usize = 4;

/// The calibration test `test` (0: compression, 1: Brazilian) of `law` with the parameters `m`,
/// strengths times `factor`, on a specimen `size` m wide with R̄ = 0.5 mm (as Table 2's).
fn table2_spec(test: usize, law: LawKind, m: Micro, factor: f64, size: f64) -> cal::Spec {
    let micro = [factor * m.tensile, factor * m.shear, m.fracture_energy];
    let mut spec = table2_specs(law, micro, size, 0.5e-3).remove(test);
    if m.kn != spec.bond.kn_n_per_m {
        // One packing whatever the stiffness: the one of the scene's K_n.
        spec.packing.generation_stiffness_n_per_m = Some(spec.bond.kn_n_per_m);
    }
    spec.bond.kn_n_per_m = m.kn;
    spec.bond.ks_n_per_m = m.ks;
    spec
}

/// One round of [`calibrate_stiffness`]: from the parameters `m` that gave `got` = (E, ν) and the
/// previous (K_s/K_n, ν) `last`, the next parameters towards `target` = (E, ν) and this round's
/// (K_s/K_n, ν). The ratio moves by a secant on ν (without a previous point, as if ν ∝ K_n/K_s);
/// both stiffnesses scale by E's error.
fn stiffness_step(
    m: Micro,
    got: (f64, f64),
    target: (f64, f64),
    last: Option<(f64, f64)>,
) -> (Micro, Option<(f64, f64)>) {
    let ((e, nu), (e_t, nu_t)) = (got, target);
    let q = m.ks / m.kn;
    let q_next = match last {
        Some((q0, nu0)) if (nu - nu0).abs() > 1e-6 => q + (nu_t - nu) * (q - q0) / (nu - nu0),
        _ => q * nu / nu_t,
    };
    let kn = m.kn * e_t / e;
    let next = Micro {
        kn,
        ks: q_next * kn,
        ..m
    };
    (next, Some((q, nu)))
}

/// Set each law's K_n and K_s so that our packing's E and ν in uniaxial compression match
/// Table 2 within [`STIFFNESS_TOLERANCE`], from Table 3's. In a bonded packing ν depends on the
/// ratio K_s/K_n alone and E is proportional to K_n at a fixed ratio; each round moves the ratio
/// by a secant on ν (the first round assumes ν ∝ K_n/K_s, near what our packing shows) and
/// scales both by E's error. The paper calibrated Table 3 on its own packing, which gives
/// ν = 0.15 where ours gives 0.20 with the same ratio.
pub(super) fn calibrate_stiffness(
    opts: &StudyOptions,
    table3: &dyn Fn(LawKind) -> Micro,
    table2: &toml::Value,
) -> Result<BTreeMap<String, StiffnessCalibration>, String> {
    let size = if opts.quick { 0.025 } else { 0.05 };
    let laws = &opts.laws;
    let run = |ms: &[(LawKind, Micro)]| -> Result<Vec<(f64, f64)>, String> {
        ms.par_iter()
            .with_max_len(1)
            .map(|&(law, m)| {
                let o = cal::run(&table2_spec(0, law, m, 1.0, size))?;
                match (o.youngs_modulus_pa, o.poisson_ratio) {
                    (Some(e), Some(nu)) => Ok((e * 1e-9, nu)),
                    _ => Err(format!("{}: no elastic range in compression", law.key())),
                }
            })
            .collect()
    };
    if !opts.quiet {
        eprintln!("dembond: calibrating the stiffnesses to Table 2's E and ν (compression)");
    }
    let target: Vec<(f64, f64)> = laws
        .iter()
        .map(|l| {
            let t = &table2[l.key()];
            let e = t["e_gpa"].as_float().unwrap_or(15.3);
            (e, t["nu"].as_float().unwrap_or(0.15))
        })
        .collect();
    let mut micro: Vec<Micro> = laws.iter().map(|&l| table3(l)).collect();
    let mut got = run(&laws.iter().copied().zip(micro.clone()).collect::<Vec<_>>())?;
    let before = got.clone();
    // The last two (K_s/K_n, ν) of each law, for the secant.
    let mut last: Vec<Option<(f64, f64)>> = vec![None; laws.len()];
    let mut rounds = vec![0usize; laws.len()];
    for _ in 0..STIFFNESS_ROUNDS {
        let open: Vec<usize> = (0..laws.len())
            .filter(|&k| {
                let ((e, nu), (e_t, nu_t)) = (got[k], target[k]);
                (e - e_t).abs() > STIFFNESS_TOLERANCE.0 * e_t
                    || (nu - nu_t).abs() > STIFFNESS_TOLERANCE.1
            })
            .collect();
        if open.is_empty() {
            break;
        }
        for &k in &open {
            (micro[k], last[k]) = stiffness_step(micro[k], got[k], target[k], last[k]);
            rounds[k] += 1;
        }
        let again = run(&open
            .iter()
            .map(|&k| (laws[k], micro[k]))
            .collect::<Vec<_>>())?;
        for (&k, r) in open.iter().zip(again) {
            got[k] = r;
            if !opts.quiet {
                eprintln!(
                    "dembond: {}: K_n {:.3e} N/m, K_s/K_n {:.3}: E {:.2} GPa, ν {:.3}",
                    laws[k].key(),
                    micro[k].kn,
                    micro[k].ks / micro[k].kn,
                    r.0,
                    r.1
                );
            }
        }
    }
    Ok(laws
        .iter()
        .enumerate()
        .map(|(k, l)| {
            (
                l.key().to_string(),
                StiffnessCalibration {
                    kn_n_per_m: micro[k].kn,
                    ks_n_per_m: micro[k].ks,
                    rounds: rounds[k],
                    e_table3_gpa: before[k].0,
                    nu_table3: before[k].1,
                    e_calibrated_gpa: got[k].0,
                    nu_calibrated: got[k].1,
                    e_paper_gpa: target[k].0,
                    nu_paper: target[k].1,
                },
            )
        })
        .collect())
}

/// Relative tolerance on f_t of the strength calibration.
pub const CALIBRATION_TOLERANCE: f64 = 0.02;

/// Most secant rounds of the strength calibration by default.
pub const CALIBRATION_ROUNDS: usize = 4;

/// Scale each law's σ_t and σ_s so that the Brazilian f_t of our packing matches Table 2
/// within [`CALIBRATION_TOLERANCE`] (secant iterations from Table 3; the calibrated f_t is the
/// last one measured). The paper calibrated Table 3 on its own
/// packing, which splits 30–44 % stronger than ours with the same micro parameters.
pub(super) fn calibrate_strengths(
    opts: &StudyOptions,
    table3: &dyn Fn(LawKind) -> Micro,
    table2: &toml::Value,
) -> Result<BTreeMap<String, StrengthCalibration>, String> {
    let size = if opts.quick { 0.025 } else { 0.05 };
    let brazilian = |law: LawKind, factor: f64| table2_spec(1, law, table3(law), factor, size);
    let run = |specs: Vec<cal::Spec>| -> Result<Vec<f64>, String> {
        specs
            .par_iter()
            .with_max_len(1)
            .map(|s| cal::run(s).map(|o| o.strength_pa * 1e-6))
            .collect()
    };
    let laws = &opts.laws;
    if !opts.quiet {
        eprintln!("dembond: calibrating the strengths to Table 2's f_t (Brazilian disks)");
    }
    let before = run(laws.iter().map(|&l| brazilian(l, 1.0)).collect())?;
    let target: Vec<f64> = laws
        .iter()
        .map(|l| table2[l.key()]["ft_mpa"].as_float().unwrap_or(3.45))
        .collect();
    // Secant iterations on f_t(factor), from (0, 0) and (1, f_t of Table 3), until within
    // CALIBRATION_TOLERANCE (the softening laws' f_t grows less than in proportion: with g_f
    // fixed, a stronger bond is less ductile).
    let mut points: Vec<[(f64, f64); 2]> = before.iter().map(|&b| [(0.0, 0.0), (1.0, b)]).collect();
    let mut rounds = 0;
    let mut rounds_of = vec![0usize; laws.len()];
    loop {
        let open: Vec<usize> = (0..laws.len())
            .filter(|&k| (points[k][1].1 - target[k]).abs() > CALIBRATION_TOLERANCE * target[k])
            .collect();
        if open.is_empty() || rounds == opts.calibration_rounds {
            break;
        }
        let next: Vec<f64> = open
            .iter()
            .map(|&k| {
                let [(f0, t0), (f1, t1)] = points[k];
                f1 + (target[k] - t1) * (f1 - f0) / (t1 - t0)
            })
            .collect();
        let got = run(open
            .iter()
            .zip(&next)
            .map(|(&k, &f)| brazilian(laws[k], f))
            .collect())?;
        for ((&k, &f), &t) in open.iter().zip(&next).zip(&got) {
            points[k] = [points[k][1], (f, t)];
            rounds_of[k] += 1;
        }
        rounds += 1;
    }
    let factors: Vec<f64> = points.iter().map(|p| p[1].0).collect();
    let after: Vec<f64> = points.iter().map(|p| p[1].1).collect();
    Ok(laws
        .iter()
        .enumerate()
        .map(|(k, l)| {
            (
                l.key().to_string(),
                StrengthCalibration {
                    factor: factors[k],
                    rounds: rounds_of[k],
                    ft_table3_mpa: before[k],
                    ft_calibrated_mpa: after[k],
                    ft_paper_mpa: target[k],
                },
            )
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stiffness rounds converge on a packing whose ν and E follow the trend measured on ours
    /// (exponential law, 50 × 100 mm: K_s/K_n 0.714, 1.0, 1.3, 1.6 gave ν 0.202,
    /// 0.142, 0.098, 0.067 and E 15.10, 16.29, 17.15, 17.78 GPa at K_n = 19 GN/m), here a smooth
    /// fit of it.
    #[test]
    fn stiffness_rounds_converge_on_a_packing_like_ours() {
        let packing = |m: Micro| {
            let q = m.ks / m.kn;
            let e = 15.10 * (m.kn / 19e9) * (q / 0.714).powf(0.23);
            (e, 0.202 * (0.714 / q).powf(1.1))
        };
        let target = (15.21, 0.15);
        let mut m = Micro {
            kn: 19e9,
            ks: 13.57e9,
            tensile: 6e6,
            shear: 12e6,
            fracture_energy: 61.0,
        };
        let (mut last, mut rounds) = (None, 0);
        let mut got = packing(m);
        while (got.0 - target.0).abs() > STIFFNESS_TOLERANCE.0 * target.0
            || (got.1 - target.1).abs() > STIFFNESS_TOLERANCE.1
        {
            (m, last) = stiffness_step(m, got, target, last);
            got = packing(m);
            rounds += 1;
            assert!(rounds <= STIFFNESS_ROUNDS, "not converged: {got:?}");
        }
        assert!(
            (0.9..1.1).contains(&(m.ks / m.kn)),
            "K_s/K_n {}",
            m.ks / m.kn
        );
        assert_eq!((m.tensile, m.shear, m.fracture_energy), (6e6, 12e6, 61.0));
    }
}

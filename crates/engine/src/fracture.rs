//! Fracture-mechanics formulas of sections 3.3–4 used to read the three-point-bending results:
//! the handbook K_IC of a notched beam (Eq. (19)), the brittle-bond size dependence (Eq. (18)),
//! Bažant's size-effect law (Eq. (20)–(21)) and the paper's peak-load error metric (Table 4).

/// Mode I fracture toughness (Pa·√m) of a three-point-bending beam with span 4D from its peak
/// load, Eq. (19): K_IC = 6F√α/(t√D) · [1.99 − α(1−α)(2.15 − 3.93α + 2.7α²)] / ((1+2α)(1−α)^{3/2}),
/// α = a/D. `peak_load` in N, `thickness`, `depth` D and `notch` a in m.
pub fn kic_three_point_bending(peak_load: f64, thickness: f64, depth: f64, notch: f64) -> f64 {
    let a = notch / depth;
    let shape = (1.99 - a * (1.0 - a) * (2.15 - 3.93 * a + 2.7 * a * a))
        / ((1.0 + 2.0 * a) * (1.0 - a).powf(1.5));
    6.0 * peak_load * a.sqrt() / (thickness * depth.sqrt()) * shape
}

/// The factor α of Eq. (18), K_IC = σ_t √(π α R̄), fitted by least squares through the origin of
/// K_IC against √R̄: `points` are (R̄ in m, K_IC in Pa·√m), `tensile_strength` σ_t in Pa.
pub fn potyondy_cundall_alpha(points: &[(f64, f64)], tensile_strength: f64) -> f64 {
    let (num, den) = points
        .iter()
        .fold((0.0, 0.0), |(n, d), &(r, k)| (n + k * r.sqrt(), d + r));
    let slope = num / den; // K = slope·√R
    slope * slope / (std::f64::consts::PI * tensile_strength * tensile_strength)
}

/// Bažant's size-effect law, Eq. (20): σ_N = B f_t / √(1 + D/D_0) (Pa).
pub fn bazant_nominal_strength(b: f64, tensile_strength: f64, depth: f64, d0: f64) -> f64 {
    b * tensile_strength / (1.0 + depth / d0).sqrt()
}

/// Bažant's law fitted to tests: `points` are (D in m, σ_N in Pa), one per specimen. Eq. (20)
/// squared and inverted is straight in D, 1/σ_N² = (1 + D/D_0)/(B f_t)², so a least-squares line
/// through (D, 1/σ_N²) gives (B f_t in Pa, D_0 in m) (Bažant's linear regression). B f_t is the
/// small-size limit of σ_N (strength), and B f_t √D_0 sets σ_N ≈ B f_t √(D_0/D) of large sizes,
/// the linear-elastic limit (toughness). None for fewer than two heights, or where the line does
/// not give a positive B f_t and D_0 (no size effect of this law's shape).
pub fn fit_bazant(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let n = points.len() as f64;
    let (mean_d, mean_y) = points.iter().fold((0.0, 0.0), |(d, y), &(depth, sigma)| {
        (d + depth / n, y + 1.0 / (sigma * sigma * n))
    });
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(xy, xx), &(depth, sigma)| {
        let (x, y) = (depth - mean_d, 1.0 / (sigma * sigma) - mean_y);
        (xy + x * y, xx + x * x)
    });
    if sxx.is_nan() || sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = mean_y - slope * mean_d;
    (intercept > 0.0 && slope > 0.0).then(|| (1.0 / intercept.sqrt(), intercept / slope))
}

/// Nominal strength of a test, Eq. (21) with c_n = 1: σ_N = F_max/(D t) (Pa).
pub fn nominal_strength(peak_load: f64, depth: f64, thickness: f64) -> f64 {
    peak_load / (depth * thickness)
}

/// The paper's "average error" of Table 4 (N): the mean over the heights of
/// |mean simulated peak − mean experimental peak|, each mean over the specimens of one height.
pub fn average_peak_error(simulated: &[Vec<f64>], experiment: &[Vec<f64>]) -> f64 {
    let mean = |v: &Vec<f64>| v.iter().sum::<f64>() / v.len() as f64;
    let n = simulated.len().min(experiment.len());
    (0..n)
        .map(|h| (mean(&simulated[h]) - mean(&experiment[h])).abs())
        .sum::<f64>()
        / n as f64
}

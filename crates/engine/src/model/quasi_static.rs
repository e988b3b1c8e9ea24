//! The quasi-static check of a loading (sections 3.2–3.3): the kinetic energy must stay a small
//! part of the elastic one before the peak, or the peak load carries inertia.

/// Above this kinetic/elastic energy ratio before the peak a run is not quasi-static: its peak
/// load carries inertia (measured on the D = 50 mm beam: +6 % at 0.04 m/s, where K/U stays below
/// this; the tension tests hold it under 0.05 as well). Runs that pass it say so in their summary.
pub const QUASI_STATIC_KINETIC_RATIO: f64 = 0.05;

/// A curve row that records the energies of the quasi-static check (both cases' rows do).
pub trait EnergyRow {
    /// Elastic energy U of the bonds (J).
    fn elastic_energy_j(&self) -> f64;
    /// Kinetic energy K of the particles (J).
    fn kinetic_energy_j(&self) -> f64;
}

/// The largest kinetic/elastic energy ratio K/U over the rows before the peak (`before`) that
/// carry more than half of it (`loaded`): earlier, the start of the loading dominates K while U
/// is still small. When none does, the peak came within an output interval of the start, and
/// every row before it counts, so that too fast a loading is still caught.
pub fn kinetic_ratio_before_peak<R: EnergyRow>(
    rows: &[R],
    before: impl Fn(&R) -> bool,
    loaded: impl Fn(&R) -> bool,
) -> f64 {
    let over = |keep: &dyn Fn(&R) -> bool| {
        rows.iter()
            .filter(|r| r.elastic_energy_j() > 0.0 && before(r) && keep(r))
            .map(|r| r.kinetic_energy_j() / r.elastic_energy_j())
            .reduce(f64::max)
    };
    over(&loaded).or_else(|| over(&|_| true)).unwrap_or(0.0)
}

/// The warning for a kinetic/elastic ratio `ratio` before the peak, if it is too high.
pub fn loading_rate_warning(ratio: f64, velocity: f64) -> Option<String> {
    (ratio > QUASI_STATIC_KINETIC_RATIO).then(|| {
        format!(
            "loading too fast for a quasi-static result: the kinetic/elastic energy ratio reached \
             {ratio:.3} before the peak (quasi-static: below {QUASI_STATIC_KINETIC_RATIO}); lower \
             the loading velocity ({velocity} m/s)"
        )
    })
}

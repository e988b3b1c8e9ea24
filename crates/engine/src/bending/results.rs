//! What a bending run gives (sections 3.3–4.4): its curve rows, the figures of its peak
//! (K_IC by Eq. (19), σ_N by Eq. (21)), the crack and process zone there (Fig. 16), and whether
//! it lost its load to a mechanism rather than to fracture.

use super::Finished;
use crate::csv_row;
use crate::model::{EnergyRow, Model};
use dembond::state::STATE_LEN;
use serde::{Deserialize, Serialize};

csv_row! {
    /// One row of a bending run's curve (`curve.csv`): the platen's deflection, the CMOD and the
    /// load, then the energy balance W = U + G + friction + damping + K (J per m of thickness,
    /// U counted from the start of loading) and the failed bonds.
    #[derive(Clone, Copy, Debug, Default, PartialEq)]
    pub struct BendingRow {
        /// Loading steps done.
        pub step: u64,
        /// Platen deflection (m).
        pub deflection_m: f64,
        /// Crack mouth opening displacement (m).
        pub cmod_m: f64,
        /// Load for the report thickness (N): the mean over the output interval.
        pub load_n: f64,
        /// The same load per unit thickness of the 2D model (N/m).
        pub load_per_thickness_n_per_m: f64,
        /// External work W of the platen and supports (J).
        pub external_work_j: f64,
        /// Elastic energy of all bonds less that at the start of loading, U − U_0 (J).
        pub elastic_energy_j: f64,
        /// Fracture energy G_micro dissipated by all bonds (J).
        pub g_micro_j: f64,
        /// Friction work of all bonds (J).
        pub friction_work_j: f64,
        /// Local damping work (J).
        pub damping_work_j: f64,
        /// Kinetic energy K (J).
        pub kinetic_energy_j: f64,
        /// Broken bonds.
        pub broken_bonds: usize,
        /// Partially softened bonds.
        pub softened_bonds: usize,
    }
}

impl BendingRow {
    /// Whether any bond of the beam has softened or broken.
    pub fn failed(&self) -> bool {
        self.broken_bonds + self.softened_bonds > 0
    }
}

impl EnergyRow for BendingRow {
    fn elastic_energy_j(&self) -> f64 {
        self.elastic_energy_j
    }
    fn kinetic_energy_j(&self) -> f64 {
        self.kinetic_energy_j
    }
}

/// The crack and the fracture process zone above the notch tip (Fig. 16), relative to D.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct CrackExtent {
    /// Broken crack length above the notch tip / D (L_c/D).
    pub crack_over_depth: f64,
    /// Length of the band of softened, unbroken bonds beyond the broken crack / D (L_p/D).
    pub process_zone_over_depth: f64,
    /// Broken bonds.
    pub broken: usize,
    /// Softened, unbroken bonds.
    pub softened: usize,
    /// Fracture energy dissipated by the softened, unbroken bonds (J per m of thickness): the
    /// process zone's share of the work at the peak.
    #[serde(default)]
    pub process_zone_dissipated_j: f64,
    /// How far along their curves the softened, unbroken bonds are: the mean of each one's
    /// dissipated energy over its fracture work A·g_f (0 at the elastic limit, 1 when broken),
    /// weighted by the dissipated energy (so the bonds that carry the zone's work count most).
    #[serde(default)]
    pub process_zone_work_fraction: f64,
    /// The largest dissipated share of a softened, unbroken bond.
    #[serde(default)]
    pub process_zone_work_fraction_max: f64,
}

/// Result of one bending run.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct BendingResult {
    /// Law key.
    pub law: String,
    /// Depth D (m).
    pub depth_m: f64,
    /// Mean particle radius R̄ (m).
    pub mean_radius_m: f64,
    /// Packing seed.
    pub seed: u64,
    /// Peak load for the report thickness (N), from the load's mean over each output interval:
    /// for the contact bond the largest before the first bond of the ligament (within D/4 of
    /// mid-span) breaks; for the softening laws the largest value of its
    /// [`QuasiStaticEnvelope`](super::QuasiStaticEnvelope).
    pub peak_load_n: f64,
    /// Largest load of the whole run, dynamic transients after bond breaks included (N).
    pub max_load_n: f64,
    /// Platen deflection at the peak (m).
    pub peak_deflection_m: f64,
    /// CMOD at the peak (m).
    pub peak_cmod_m: f64,
    /// K_IC from the peak load, Eq. (19) (MPa·√m).
    pub kic_mpa_sqrt_m: f64,
    /// Nominal strength σ_N = F_max/(D t), Eq. (21) (MPa).
    pub nominal_strength_mpa: f64,
    /// Crack and process zone at the peak.
    pub at_peak: CrackExtent,
    /// External work of the platen (J per m of thickness).
    pub external_work_j: f64,
    /// Fracture energy dissipated by the bonds (J per m).
    pub g_micro_j: f64,
    /// Largest kinetic/elastic energy ratio before the peak, over the rows whose load is above
    /// half the peak (quasi-static check; earlier, the beam's steady motion dominates K).
    pub kinetic_over_elastic_max_prepeak: f64,
    /// What a user must know about the run (too fast a loading); empty when none.
    pub warnings: Vec<String>,
    /// Whether the load fell below the stop fraction of its peak.
    pub completed: bool,
    /// Why the run is a mechanism, not a fracture test ([`mechanism`]); `None` for a sound run.
    #[serde(default)]
    pub mechanism: Option<String>,
    /// Particles.
    pub n_particles: usize,
    /// Bonds.
    pub n_bonds: usize,
    /// Loading steps.
    pub steps: u64,
    /// Time step (s).
    pub dt_s: f64,
    /// Wall-clock time of generation and loading (s).
    pub wall_s: f64,
    /// The curve.
    #[serde(skip)]
    pub rows: Vec<BendingRow>,
}

/// The ligament band above the notch: within D/4 of mid-span and below 0.85D (clear of the
/// platen).
pub(super) fn in_ligament(c: [f64; 2], mid: f64, d: f64) -> bool {
    (c[0] - mid).abs() < 0.25 * d && c[1] < 0.85 * d
}

/// The load, as a fraction of the run's peak, above which a fall of the load with no bond
/// failed marks a mechanism ([`mechanism`]); below it the platen's start rings (the load dips
/// while the beam gathers speed, at a few per cent of the peak).
pub const MECHANISM_PEAK_FRACTION: f64 = 0.5;

/// Whether a run lost its load without fracture, from its curve `rows`:
/// before any bond of the beam softened or broke, the load fell below `stop_fraction` of the
/// largest load so far, once that had reached [`MECHANISM_PEAK_FRACTION`] of the peak `peak_n`
/// (N, for the report thickness). A fracture test loses load only as bonds fail; this one lost
/// it to a mechanism. Found once in 376 graded beams (R̄ = 0.5 mm, seed 24 of the size
/// dependency): the hinge support, a disk of the coarse part's bottom row held by two bonds in a
/// cluster of disks held by two or three, rolled out (0.97 mm sideways, 196 rad/s) and the
/// beam's end dropped; its "peak" was 135 N, K_IC 0.26 against 0.69 for the other beams (with
/// the support rule of [`HINGE_MIN_BONDS`](super::HINGE_MIN_BONDS) since, it loads soundly). Returns the reason, or `None`
/// for a sound run.
pub fn mechanism(rows: &[BendingRow], peak_n: f64, stop_fraction: f64) -> Option<String> {
    let mut largest = 0.0f64;
    for r in rows.iter().take_while(|r| !r.failed()) {
        largest = largest.max(r.load_n);
        if largest >= MECHANISM_PEAK_FRACTION * peak_n && r.load_n < stop_fraction * largest {
            return Some(format!(
                "mechanism: the load fell to {:.0} % of {largest:.1} N at step {} (deflection \
                 {:.4} mm) with no bond softened or broken (a loose disk, e.g. a support, gave \
                 way)",
                100.0 * r.load_n / largest,
                r.step,
                r.deflection_m * 1e3
            ));
        }
    }
    None
}

/// The crack extent of the bonds in `states` at the positions `x`.
pub fn crack_extent(
    model: &Model,
    x: &[[f64; 2]],
    states: &[[f64; STATE_LEN]],
    mid: f64,
    a: f64,
    d: f64,
) -> CrackExtent {
    let mut e = CrackExtent::default();
    let (mut top_broken, mut top_soft) = (a, a);
    let mut weighted = 0.0;
    let law = model
        .bonds
        .params
        .validate()
        .expect("validated at creation");
    for (k, block) in states.iter().enumerate() {
        let st = dembond::state::BondState::from_slice(block);
        if st.damage <= 0.0 {
            continue;
        }
        let (p, q) = (model.bonds.i[k] as usize, model.bonds.j[k] as usize);
        let c = [0.5 * (x[p][0] + x[q][0]), 0.5 * (x[p][1] + x[q][1])];
        let in_band = in_ligament(c, mid, d);
        if st.is_broken() {
            e.broken += 1;
            if in_band {
                top_broken = top_broken.max(c[1]);
            }
        } else {
            e.softened += 1;
            if in_band {
                top_soft = top_soft.max(c[1]);
            }
            let g = st.dissipated_normal + st.dissipated_shear;
            let work = law.fracture_work(st);
            let share = if work > 0.0 { g / work } else { 0.0 };
            e.process_zone_dissipated_j += g;
            weighted += g * share;
            e.process_zone_work_fraction_max = e.process_zone_work_fraction_max.max(share);
        }
    }
    if e.process_zone_dissipated_j > 0.0 {
        e.process_zone_work_fraction = weighted / e.process_zone_dissipated_j;
    }
    e.crack_over_depth = (top_broken - a) / d;
    e.process_zone_over_depth = (top_soft - top_broken).max(0.0) / d;
    e
}

/// The curve as CSV.
pub fn csv(rows: &[BendingRow]) -> String {
    crate::output::csv(rows)
}

/// The model with the particles and bonds of the snapshot at the peak (for pictures).
pub fn model_at_peak(f: &Finished) -> Model {
    let mut m = f.model.clone();
    if !f.at_peak.x.is_empty() {
        m.particles.x = f.at_peak.x.clone();
        m.bonds.states = f.at_peak.states.clone();
    }
    m
}

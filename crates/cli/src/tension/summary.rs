//! The summary of a tension run (`summary.json`, section 3.2): the energy balance
//! W = U + G + friction + damping + K at the end, G_macro = W − (U − U_0) against G_micro, the
//! quasi-static check, beside the paper's figures.

use crate::output;
use dembond::laws::LawKind;
use dembond_engine::packing::PackingReport;
use dembond_engine::scene::Scene;
use dembond_engine::tension::Run;
use serde::Serialize;
use std::time::Instant;

/// The summary of a tension run (`summary.json`).
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Case name.
    pub case: String,
    /// Where and when it ran (its wall time is the loading's, as `wall_s`).
    pub provenance: output::Provenance,
    /// Law key.
    pub law: String,
    /// External work W of the grips (J per thickness t).
    pub external_work_j: f64,
    /// Elastic energy U of all bonds at the end (J).
    pub elastic_energy_j: f64,
    /// Elastic energy locked in at the start of loading (J).
    pub elastic_energy_initial_j: f64,
    /// Fracture energy dissipated by all bonds G_micro (J).
    pub g_micro_j: f64,
    /// G_macro = W − (U − U_0) (J).
    pub g_macro_j: f64,
    /// |G_macro − G_micro| / G_macro.
    pub energy_balance_gap_rel: f64,
    /// |G_macro − (G_micro + friction)| / G_macro: the gap when the bonds' friction work (crack
    /// faces sliding under compression) is counted with their fracture energy.
    pub energy_balance_gap_with_friction_rel: f64,
    /// Friction work (J).
    pub friction_work_j: f64,
    /// Local damping work (J).
    pub damping_work_j: f64,
    /// Kinetic energy at the end (J).
    pub kinetic_energy_j: f64,
    /// (W + U_0 + K_0 − U − G − friction − damping − K) / W.
    pub full_balance_residual_rel: f64,
    /// Largest kinetic / elastic energy ratio over the pre-peak rows above half the peak force
    /// (quasi-static check).
    pub kinetic_over_elastic_max_prepeak: f64,
    /// What a user must know about the run (too fast a loading); empty when none.
    pub warnings: Vec<String>,
    /// What the run changes from the paper's setting (the quick variant's changes); empty for
    /// the paper's.
    pub differs_from_paper: Vec<String>,
    /// Peak stress F/(width·t) (Pa).
    pub peak_stress_pa: f64,
    /// Grip separation at the peak (m).
    pub peak_displacement_m: f64,
    /// Grip separation at the end (m).
    pub final_displacement_m: f64,
    /// Force at the end over the peak.
    pub final_force_fraction: f64,
    /// Particles.
    pub n_particles: usize,
    /// Bonds.
    pub n_bonds: usize,
    /// Broken bonds at the end.
    pub broken_bonds: usize,
    /// Partially softened bonds at the end.
    pub softened_bonds: usize,
    /// Time step (s).
    pub dt_s: f64,
    /// Estimated critical time step (s).
    pub critical_dt_s: f64,
    /// Grip velocity (m/s).
    pub velocity_m_per_s: f64,
    /// Loading steps.
    pub steps: u64,
    /// Wall-clock time of the loading (s).
    pub wall_s: f64,
    /// Bond updates per second of the loading loop.
    pub bond_updates_per_s: f64,
    /// Whether the stop criterion (force below the fraction of its peak) was reached.
    pub completed: bool,
    /// Packing generation report.
    pub packing: Option<PackingReport>,
    /// The paper's figures for comparison (W, U, G_macro, G_micro in N·m).
    pub paper: PaperTension,
}

/// The paper's section 3.2 figures.
#[derive(Clone, Debug, Serialize)]
pub struct PaperTension {
    /// W (N·m).
    pub external_work_j: f64,
    /// U (N·m).
    pub elastic_energy_j: f64,
    /// G_macro (N·m).
    pub g_macro_j: f64,
    /// G_micro (N·m).
    pub g_micro_j: f64,
}

impl Default for PaperTension {
    fn default() -> Self {
        PaperTension {
            external_work_j: 7.048,
            elastic_energy_j: 0.191,
            g_macro_j: 6.857,
            g_micro_j: 6.862,
        }
    }
}

/// How the loading went: whether it completed, its wall time (s) and steps, and when it began.
pub(super) struct Loading {
    pub(super) completed: bool,
    pub(super) wall_s: f64,
    pub(super) steps: u64,
    pub(super) start: Instant,
}

impl Summary {
    /// The summary of `run` at its end, a run of `scene` with law `law`.
    pub(super) fn of(
        scene: &Scene,
        law: LawKind,
        run: &Run,
        packing: Option<PackingReport>,
        loading: &Loading,
    ) -> Summary {
        let last = *run.rows.last().expect("rows");
        let (w, u, g) = (last.external_work_j, last.elastic_energy_j, last.g_micro_j);
        let (fr, damp, k) = (
            last.friction_work_j,
            last.damping_work_j,
            last.kinetic_energy_j,
        );
        let g_macro = w - (u - run.elastic0);
        let totals = run.model.bond_totals();
        // Over the rows before the peak that carry more than half of it (earlier, the start of
        // the loading's velocity field dominates K while U is still the small locked-in energy).
        let kinetic_ratio = dembond_engine::model::kinetic_ratio_before_peak(
            &run.rows,
            |r| r.displacement_m <= run.peak_displacement,
            |r| r.force_n > 0.5 * run.peak_force,
        );
        let wall = loading.wall_s;
        Summary {
            case: scene.case.clone(),
            law: law.key().into(),
            external_work_j: w,
            elastic_energy_j: u,
            elastic_energy_initial_j: run.elastic0,
            g_micro_j: g,
            g_macro_j: g_macro,
            energy_balance_gap_rel: (g_macro - g).abs() / g_macro.abs().max(f64::MIN_POSITIVE),
            energy_balance_gap_with_friction_rel: (g_macro - g - fr).abs()
                / g_macro.abs().max(f64::MIN_POSITIVE),
            friction_work_j: fr,
            damping_work_j: damp,
            kinetic_energy_j: k,
            full_balance_residual_rel: (w + run.elastic0 + run.kinetic0 - u - g - fr - damp - k)
                / w.abs().max(f64::MIN_POSITIVE),
            kinetic_over_elastic_max_prepeak: kinetic_ratio,
            warnings: dembond_engine::model::loading_rate_warning(kinetic_ratio, run.velocity)
                .into_iter()
                .collect(),
            differs_from_paper: vec![],
            peak_stress_pa: run.peak_force / (run.width * run.thickness),
            peak_displacement_m: run.peak_displacement,
            final_displacement_m: run.displacement(),
            final_force_fraction: last.force_n / run.peak_force.max(f64::MIN_POSITIVE),
            n_particles: run.model.particles.len(),
            n_bonds: run.model.bonds.len(),
            broken_bonds: totals.broken,
            softened_bonds: totals.softened,
            dt_s: run.model.dt,
            critical_dt_s: run.critical_dt,
            velocity_m_per_s: run.velocity,
            steps: run.model.step,
            wall_s: wall,
            bond_updates_per_s: (loading.steps as f64 * run.model.bonds.len() as f64)
                / wall.max(1e-9),
            completed: loading.completed,
            packing,
            paper: PaperTension::default(),
            provenance: output::Provenance::since(loading.start),
        }
    }
}

//! The paired beams of the graded-packing diagnostics (`graded_bias`, `graded_residual`): for one
//! seed, the uniform beam of the size dependency (exponential law, D = 100 mm, hinged supports)
//! and the graded beam whose fine band is cut from that same uniform packing.

use dembond::laws::LawKind;
use dembond_cli::paper::{self, StudyOptions};
use dembond_engine::bending::{self, BendingScene};
use dembond_engine::model::Particles;
use dembond_engine::packing::{self, PackingReport};

/// Both beams of one seed, with their packings (not yet bonded).
pub struct Pair {
    pub uniform: BendingScene,
    pub graded: BendingScene,
    pub fine: (Particles, PackingReport),
    pub graded_packing: (Particles, PackingReport),
}

/// The pair for mean radius `r` (m) and `seed`, with a band `band`·D wide and, if given, the
/// coarse mean radius `coarse` (m) in place of the study's D/50.
pub fn pair(band: f64, r: f64, seed: u64, coarse: Option<f64>) -> Pair {
    let opts = StudyOptions {
        graded: Some(band),
        quiet: true,
        ..StudyOptions::default()
    };
    let mut graded =
        paper::size_dependency_beam(&opts, LawKind::ExponentialSoftening, 0.1, r, seed);
    graded.specimen.supports = Some("hinge".into());
    if let (Some(c), Some(g)) = (coarse, graded.graded.as_mut()) {
        let ratio = g.coarse_radius_max_m / g.coarse_radius_min_m;
        g.coarse_radius_min_m = 2.0 * c / (1.0 + ratio);
        g.coarse_radius_max_m = ratio * g.coarse_radius_min_m;
    }
    // Optional, as DEMBOND_SEAM_GAP: `graded.seam_bond_gap`.
    if let (Ok(g), Some(gr)) = (std::env::var("DEMBOND_SEAM_GAP"), graded.graded.as_mut()) {
        gr.seam_bond_gap = Some(g.parse().expect("DEMBOND_SEAM_GAP"));
    }
    let mut uniform = graded.clone();
    uniform.graded = None;
    let quiet = &mut |_: &str| {};
    let fine = bending::generate_packing(&uniform, quiet);
    let pk = &graded.packing;
    let core = packing::band_of(
        &fine.0,
        graded.fine_band().expect("graded"),
        0.0,
        pk.density_kg_per_m3,
        graded.bond.thickness_m,
    );
    let graded_packing = bending::graded_packing(&graded, &core, quiet);
    Pair {
        uniform,
        graded,
        fine,
        graded_packing,
    }
}

impl Pair {
    /// Both beams bonded and relaxed, uniform first: (scene, beam or why it was rejected).
    #[allow(dead_code)] // each example compiles `common` on its own; not all of them assemble
    pub fn assemble(self) -> [(BendingScene, Result<bending::Beam2d, String>); 2] {
        let quiet = &mut |_: &str| {};
        let (fine, report) = self.fine;
        let (p, graded_report) = self.graded_packing;
        let u = bending::assemble(&self.uniform, fine, report, quiet);
        let g = bending::assemble(&self.graded, p, graded_report, quiet);
        [(self.uniform, u), (self.graded, g)]
    }
}

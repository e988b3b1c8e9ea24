//! The notched three-point-bending beam of sections 3.3 and 4 (Fig. 11): a bonded disk beam of
//! depth D, length 4.5D, span 4D and notch 0.4D, loaded at mid-span by a platen at constant
//! velocity. Measures the load, the platen deflection and the crack mouth opening (CMOD).
//!
//! Modelling choices (the paper does not give them):
//! - **Notch**: the bonds that cross the mid-span plane below the notch tip are deleted; no
//!   particle is removed. The notch then has zero width and the same length whatever the particle
//!   size, which is what a study of particle-size dependence needs (a slot of removed particles
//!   would be about 2R̄ wide and its tip radius would change with R̄).
//! - **Platen and supports**: the specimen's own boundary particles under (over) each load point,
//!   over a width `platen_width_over_depth`·D, have a prescribed vertical velocity (platen −v,
//!   supports 0) and free horizontal motion and rotation ([`Fixity::DrivenY`]): frictionless flat
//!   punches glued to the beam. No contact law beyond the bonds is needed, and the platen's work
//!   is counted like the tension grips'.
//! - **Loads** are per unit thickness in the 2D model (t = 1 m, like the stiffnesses) and are
//!   reported for the specimen thickness `report_thickness_m` (13 mm), the paper's convention.

use crate::csv_row;
use crate::fracture;
use crate::model::{Bonds, EnergyRow, Fixity, Model, Particles};
use crate::packing::{self, PackingReport, PackingSpec};
use crate::scene::{self, SceneError};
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

/// A run also stops once failed bonds exist and the deflection exceeds this multiple of the
/// deflection at the peak (the brittle contact bond's load rings about a mean after its first
/// break and need not fall below the stop fraction for a long while).
pub const POST_PEAK_DEFLECTION_FACTOR: f64 = 3.0;

/// A three-point-bending scene (`case = "three_point_bending"`).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BendingScene {
    /// `three_point_bending`.
    pub case: String,
    /// Beam geometry.
    pub specimen: Beam,
    /// Particle generation.
    pub packing: scene::Packing,
    /// Bond law and parameters.
    pub bond: scene::Bond,
    /// Platen loading.
    pub loading: BendingLoading,
    /// Time integration.
    pub integration: scene::Integration,
    /// A graded packing: the `[packing]` radii in a band around mid-span, coarser elsewhere.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub graded: Option<Graded>,
}

/// A graded packing (issue 6): fracture-energy regularization makes the bonds' energy per
/// unit crack area independent of the radius, so only the band the crack runs in needs fine
/// particles. The band spans the beam's depth, centred on mid-span; bonds between a fine and a
/// coarse disk take R̄ of the pair, like every bond.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Graded {
    /// Width of the fine band / D.
    pub band_width_over_depth: f64,
    /// Smallest radius outside the band (m).
    pub coarse_radius_min_m: f64,
    /// Largest radius outside the band (m).
    pub coarse_radius_max_m: f64,
    /// Also bond the pairs across the band's edges whose gap is below this fraction of the
    /// smaller radius ([`bond_seam`]). Absent: none, only touching pairs are bonded, as
    /// everywhere (the scene files written before this key).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seam_bond_gap: Option<f64>,
}

/// Beam geometry, in multiples of the depth D (Fig. 11(a)).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Beam {
    /// Depth (height) D (m).
    pub depth_m: f64,
    /// Length / D (4.5).
    pub length_over_depth: f64,
    /// Span between the supports / D (4.0).
    pub span_over_depth: f64,
    /// Notch length a / D (0.4).
    pub notch_over_depth: f64,
    /// Width of the platen and of each support / D.
    pub platen_width_over_depth: f64,
    /// Thickness the loads are reported for (m); the 2D model itself is per unit thickness.
    pub report_thickness_m: f64,
    /// `punch` (default): each support glues the surface particles of its window, like the
    /// platen; the glued window also resists the beam's rotation there, more so the wider it
    /// is (a partial clamp). `hinge`: each support holds only the bottom surface particle
    /// nearest its point, which rotates freely: a support whose restraint does not depend on
    /// the particle size (the platen stays a punch: at mid-span the beam does not rotate).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub supports: Option<String>,
    /// Hinged supports only: the fewest bonds that hold the support disk. Absent: 2, the rule of
    /// the scene files written before this key. [`Beam::hinge`] (the paper's studies) sets
    /// [`HINGE_MIN_BONDS`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hinge_min_bonds: Option<u32>,
}

/// The fewest bonds that hold a hinge support disk in the paper's studies. A disk held by one
/// bond is free to slide and rotate (a graded beam that carried no load hung from one); one held
/// by two, in a loose row of coarse bottom disks each held by two or three, rolled out from
/// under a beam of the size-dependency set (R̄ 0.5 mm, seed 24, band 1.0 D) before any bond had
/// failed ([`mechanism`]).
pub const HINGE_MIN_BONDS: u32 = 3;

impl Beam {
    /// Hinged supports (see [`Beam::supports`]) held by [`HINGE_MIN_BONDS`] bonds or more.
    pub fn hinge(&mut self) {
        self.supports = Some("hinge".into());
        self.hinge_min_bonds = Some(HINGE_MIN_BONDS);
    }
}

/// Platen loading and stop criteria.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BendingLoading {
    /// Platen velocity (m/s), downwards.
    pub velocity_m_per_s: f64,
    /// Steps over which the platen velocity ramps up smoothly from rest, v(1 − cos(πs/n))/2;
    /// 0 chooses two periods of the beam's first bending mode (estimated with E = K_n/t), which
    /// leaves little ringing.
    pub ramp_steps: u64,
    /// Stop once the load, past its peak, falls below this fraction of the peak.
    pub stop_force_fraction: f64,
    /// Stop at this platen deflection in any case (m).
    pub max_deflection_m: f64,
    /// For the softening laws: once the first bond of the ligament breaks, slow the platen by
    /// this factor (a half-cosine ramp over one period of the first bending mode). A linear
    /// softening beam can carry more load after its notch-tip bonds have broken (at zero force),
    /// and that branch, a growing crack, is rate-sensitive where the elastic one is not (see
    /// [`QuasiStaticEnvelope`]). 1 (the default) keeps the velocity.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub slow_after_break: f64,
}

fn one() -> f64 {
    1.0
}

fn is_one(x: &f64) -> bool {
    *x == 1.0
}

impl BendingScene {
    /// Parse and validate.
    pub fn parse(text: &str) -> Result<BendingScene, SceneError> {
        let s: BendingScene =
            toml::from_str(text).map_err(|e| SceneError(format!("scene: {e}")))?;
        s.validate()?;
        Ok(s)
    }

    /// The bond parameters for the ABI.
    pub fn law_params(&self) -> Result<dembond::api::LawParams, SceneError> {
        scene::bond_params(&self.bond)
    }

    /// Check every value.
    pub fn validate(&self) -> Result<(), SceneError> {
        scene::check(
            self.case == "three_point_bending",
            "case",
            "must be three_point_bending",
            &self.case,
        )?;
        let b = &self.specimen;
        scene::positive("specimen.depth_m", b.depth_m)?;
        scene::positive("specimen.report_thickness_m", b.report_thickness_m)?;
        scene::check(
            b.span_over_depth > 0.0 && b.span_over_depth < b.length_over_depth,
            "specimen.span_over_depth",
            "must be positive and less than specimen.length_over_depth",
            b.span_over_depth,
        )?;
        scene::check(
            b.notch_over_depth >= 0.0 && b.notch_over_depth < 0.8,
            "specimen.notch_over_depth",
            "must be within 0 and 0.8",
            b.notch_over_depth,
        )?;
        scene::check(
            b.platen_width_over_depth > 0.0 && b.platen_width_over_depth < 0.5,
            "specimen.platen_width_over_depth",
            "must be within 0 and 0.5",
            b.platen_width_over_depth,
        )?;
        scene::check(
            matches!(b.supports.as_deref(), None | Some("punch") | Some("hinge")),
            "specimen.supports",
            "must be punch or hinge",
            b.supports.as_deref().unwrap_or(""),
        )?;
        scene::check(
            b.hinge_min_bonds.is_none_or(|n| n >= 1),
            "specimen.hinge_min_bonds",
            "must be at least 1",
            b.hinge_min_bonds.unwrap_or(0),
        )?;
        scene::validate_packing(&self.packing, b.depth_m)?;
        scene::validate_bond(&self.bond, &self.packing)?;
        if let Some(g) = &self.graded {
            scene::check(
                g.band_width_over_depth > 0.0 && g.band_width_over_depth < b.span_over_depth,
                "graded.band_width_over_depth",
                "must be positive and less than specimen.span_over_depth",
                g.band_width_over_depth,
            )?;
            let gap = g.seam_bond_gap.unwrap_or(0.0);
            scene::check(
                (0.0..=MAX_SEAM_BOND_GAP).contains(&gap),
                "graded.seam_bond_gap",
                &format!(
                    "must be within 0 and {MAX_SEAM_BOND_GAP} (a fraction of the smaller radius)"
                ),
                gap,
            )?;
            // The coarse region is checked like a packing of its own (size, snap-back).
            let coarse = self.coarse_packing().expect("graded");
            scene::validate_packing(&coarse, b.depth_m)
                .and_then(|_| scene::validate_bond(&self.bond, &coarse))
                .map_err(|e| SceneError(e.0.replace("packing.radius_", "graded.coarse_radius_")))?;
        }
        let l = &self.loading;
        scene::positive("loading.velocity_m_per_s", l.velocity_m_per_s)?;
        scene::check(
            l.stop_force_fraction > 0.0 && l.stop_force_fraction < 1.0,
            "loading.stop_force_fraction",
            "must be within 0 and 1",
            l.stop_force_fraction,
        )?;
        scene::positive("loading.max_deflection_m", l.max_deflection_m)?;
        scene::check(
            l.slow_after_break >= 1.0,
            "loading.slow_after_break",
            "must be at least 1",
            l.slow_after_break,
        )?;
        scene::validate_integration(&self.integration)
    }

    /// Beam length (m).
    pub fn length(&self) -> f64 {
        self.specimen.length_over_depth * self.specimen.depth_m
    }

    /// Notch length a (m).
    pub fn notch(&self) -> f64 {
        self.specimen.notch_over_depth * self.specimen.depth_m
    }

    /// The `[packing]` table with the coarse radii, for a graded scene.
    pub fn coarse_packing(&self) -> Option<scene::Packing> {
        self.graded.as_ref().map(|g| scene::Packing {
            radius_min_m: g.coarse_radius_min_m,
            radius_max_m: g.coarse_radius_max_m,
            ..self.packing.clone()
        })
    }

    /// The fine band x ∈ [x0, x1] (m) of a graded scene.
    pub fn fine_band(&self) -> Option<[f64; 2]> {
        self.graded.as_ref().map(|g| {
            let (mid, half) = (
                0.5 * self.length(),
                0.5 * g.band_width_over_depth * self.specimen.depth_m,
            );
            [mid - half, mid + half]
        })
    }

    /// Radius range (m) of the packing at x (m).
    pub fn radii_at(&self, x: f64) -> (f64, f64) {
        match (self.fine_band(), self.coarse_packing()) {
            (Some([x0, x1]), Some(c)) if !(x0..x1).contains(&x) => (c.radius_min_m, c.radius_max_m),
            _ => (self.packing.radius_min_m, self.packing.radius_max_m),
        }
    }

    /// The largest radius anywhere (m).
    pub fn radius_max(&self) -> f64 {
        self.coarse_packing()
            .map_or(0.0, |c| c.radius_max_m)
            .max(self.packing.radius_max_m)
    }
}

/// The beam, ready for loading.
pub struct Beam2d {
    /// The model at the start of loading.
    pub model: Model,
    /// Generation report.
    pub packing: PackingReport,
    /// Estimated critical time step (s).
    pub critical_dt: f64,
    /// Platen particles.
    pub platen: Vec<usize>,
    /// Support particles (left, then right).
    pub supports: Vec<usize>,
    /// The two bottom particles either side of the notch mouth (left, right).
    pub mouth: [usize; 2],
    /// Bonds deleted to make the notch.
    pub notch_bonds_removed: usize,
}

/// The packing of a scene's beam (Potyondy–Cundall generation in the 4.5D × D vessel). A
/// graded scene's fine band is cut from a fine packing of a vessel a margin of four coarse
/// radii wider than the band on each side (clear of that vessel's side walls), then the coarse
/// particles fill the rest of the beam around it ([`graded_packing`]).
pub fn generate_packing(
    scene: &BendingScene,
    progress: &mut dyn FnMut(&str),
) -> (Particles, PackingReport) {
    let (Some([x0, x1]), Some(coarse)) = (scene.fine_band(), scene.coarse_packing()) else {
        return packing::generate(&packing_spec(scene, &scene.packing), progress);
    };
    let margin = 4.0 * coarse.radius_max_m;
    let (v0, v1) = ((x0 - margin).max(0.0), (x1 + margin).min(scene.length()));
    let mut fine_spec = packing_spec(scene, &scene.packing);
    fine_spec.size[0] = v1 - v0;
    let (fine, fine_report) = packing::generate(&fine_spec, &mut *progress);
    let pk = &scene.packing;
    let core = packing::band_of(
        &fine,
        [x0, x1],
        v0,
        pk.density_kg_per_m3,
        scene.bond.thickness_m,
    );
    let (p, mut report) = graded_packing(scene, &core, progress);
    report.placed += fine_report.placed;
    report.cycles += fine_report.cycles;
    report.floaters_removed += fine_report.floaters_removed;
    (p, report)
}

/// A graded scene's packing around the fine band `core` (particles with centres in
/// [`BendingScene::fine_band`], at their places in the beam): coarse particles generated
/// around it with the core fixed, then all relaxed together ([`packing::generate_around`]).
pub fn graded_packing(
    scene: &BendingScene,
    core: &Particles,
    progress: &mut dyn FnMut(&str),
) -> (Particles, PackingReport) {
    let coarse = scene.coarse_packing().expect("a graded scene");
    let spec = packing_spec(scene, &coarse);
    packing::generate_around(&spec, core, scene.fine_band(), progress)
}

fn packing_spec(scene: &BendingScene, pk: &scene::Packing) -> PackingSpec {
    PackingSpec {
        size: [scene.length(), scene.specimen.depth_m],
        radius_min: pk.radius_min_m,
        radius_max: pk.radius_max_m,
        porosity: pk.porosity,
        density: pk.density_kg_per_m3,
        thickness: scene.bond.thickness_m,
        stiffness: pk.generation_stiffness(scene.bond.kn_n_per_m),
        locked_in_stress: pk.locked_in_stress_pa,
        seed: pk.seed,
    }
}

/// A packing scaled by `factor` (positions and radii; masses follow from the density). With
/// linear contacts of a fixed stiffness the generation is scale-free (forces ∝ size, masses ∝
/// size², the locked-in stress unchanged), so this is the packing of the scaled vessel.
pub fn scale_packing(p: &Particles, factor: f64, density: f64, thickness: f64) -> Particles {
    let mut out = Particles::default();
    for (x, r) in p.x.iter().zip(&p.r) {
        out.push(
            [x[0] * factor, x[1] * factor],
            r * factor,
            density,
            thickness,
        );
    }
    out
}

/// Generate the beam: packing, bonds, notch, platen and supports, relaxation.
pub fn build(scene: &BendingScene, progress: &mut dyn FnMut(&str)) -> Result<Beam2d, String> {
    let (particles, report) = generate_packing(scene, &mut *progress);
    assemble(scene, particles, report, progress)
}

/// A graded packing's coarse parts must not have come loose: a compartment that unjams while its
/// locked-in stress is reduced loses its disks as floaters (seen: one side of a beam left empty).
/// A part below [`GRADED_MIN_SOLID_RATIO`] of the band's solid fraction rejects the specimen,
/// with the fractions in the message. A uniform packing passes (`None`); a graded one that
/// passes gives its solid fractions (left, band, right).
pub fn check_graded(scene: &BendingScene, p: &Particles) -> Result<Option<[f64; 3]>, String> {
    let Some([x0, x1]) = scene.fine_band() else {
        return Ok(None);
    };
    let (l, d) = (scene.length(), scene.specimen.depth_m);
    let mut solid = [0.0f64; 3]; // left, band, right: by the disks' centres
    for (x, r) in p.x.iter().zip(&p.r) {
        let k = if x[0] < x0 {
            0
        } else if x[0] < x1 {
            1
        } else {
            2
        };
        solid[k] += std::f64::consts::PI * r * r;
    }
    let fraction = [
        solid[0] / (x0 * d),
        solid[1] / ((x1 - x0) * d),
        solid[2] / ((l - x1) * d),
    ];
    for (side, k) in [("left", 0), ("right", 2)] {
        if fraction[k] < GRADED_MIN_SOLID_RATIO * fraction[1] {
            return Err(format!(
                "{REJECTED}: the {side} coarse part of the graded packing came loose \
                 (solid fraction {:.3} against the fine band's {:.3}); another seed gives \
                 another packing",
                fraction[k], fraction[1]
            ));
        }
    }
    Ok(Some(fraction))
}

/// How a build error that rejects a specimen (a defective packing) begins; a study leaves such a
/// specimen out and names it.
pub const REJECTED: &str = "rejected specimen";

/// Least solid fraction of a graded packing's coarse part relative to its fine band. A part that
/// came loose is left nearly empty (0.0 seen); a narrow coarse strip beside the vessel's wall is
/// legitimately less dense (0.80 of the band for a 0.3 D strip of 2 mm disks at D = 50 mm).
pub const GRADED_MIN_SOLID_RATIO: f64 = 0.5;

/// Whether the segment between the centres `xp` and `xq` crosses the mid-span plane x = `mid`
/// below the notch's tip at height `a` (m): such a pair is left unbonded, which makes the notch.
fn crosses_notch(xp: [f64; 2], xq: [f64; 2], mid: f64, a: f64) -> bool {
    // Height where the centre-to-centre segment crosses the mid-span plane.
    (xp[0] < mid) != (xq[0] < mid) && xp[1] + (mid - xp[0]) / (xq[0] - xp[0]) * (xq[1] - xp[1]) < a
}

/// Largest `graded.seam_bond_gap`: two smaller radii, beyond which a bond would span a disk.
pub const MAX_SEAM_BOND_GAP: f64 = 2.0;

/// Bond the pairs across a graded beam's band edges (one centre in the band, one outside) whose
/// gap is at least the touching tolerance and below `graded.seam_bond_gap` times the smaller
/// radius; returns how many. Each compartment beside the band is filled against it as against
/// a rough wall, so the edges are seams with fewer contacts than the packing on either side
/// (about 22 bonds cross one on a 0.1 m beam where 29–32 cross a line of the coarse part); their
/// compliance raises the stress at the notch tip for a given load, and the graded beam's peak
/// falls (README, "Graded packing"). A bond across a gap is installed stress-free, as every bond
/// is at its creation (`Geometry::overlap` is the negative gap).
pub fn bond_seam(
    scene: &BendingScene,
    particles: &Particles,
    bonds: &mut Bonds,
) -> Result<usize, String> {
    let (Some([x0, x1]), Some(g)) = (
        scene.fine_band(),
        scene.graded.as_ref().and_then(|g| g.seam_bond_gap),
    ) else {
        return Ok(0);
    };
    let touching = crate::tension::BOND_GAP_FRACTION * scene.packing.radius_min_m;
    let r_max = particles.r.iter().copied().fold(0.0, f64::max);
    let inside = |x: f64| (x0..x1).contains(&x);
    let (mid, a) = (0.5 * scene.length(), scene.notch());
    // Cells as wide as the farthest pair looked at, so that the neighbour search sees it.
    let reach = (2.0 + g) * r_max;
    let mut grid = packing::Grid::new([scene.length(), scene.specimen.depth_m], reach);
    let mut added = 0;
    for (p, q) in packing::contacts(particles, &mut grid, g * r_max) {
        let (xp, xq) = (particles.x[p], particles.x[q]);
        let gap = (xq[0] - xp[0]).hypot(xq[1] - xp[1]) - particles.r[p] - particles.r[q];
        let smaller = particles.r[p].min(particles.r[q]);
        // Never across the notch (a band narrower than a few disks).
        let notch = crosses_notch(xp, xq, mid, a);
        if inside(xp[0]) != inside(xq[0]) && gap >= touching && gap < g * smaller && !notch {
            bonds
                .add(particles, p, q, scene.bond.thickness_m)
                .map_err(|e| format!("seam bond {p}-{q}: {e}"))?;
            added += 1;
        }
    }
    Ok(added)
}

/// Make the beam from a packing of the scene's vessel: bonds, notch, platen and supports,
/// relaxation. A graded packing whose coarse part came loose is rejected ([`check_graded`]).
pub fn assemble(
    scene: &BendingScene,
    particles: Particles,
    report: PackingReport,
    progress: &mut dyn FnMut(&str),
) -> Result<Beam2d, String> {
    if let Some(f) = check_graded(scene, &particles)? {
        progress(&format!(
            "graded packing: solid fractions {:.3} / {:.3} / {:.3} (left, band, right)",
            f[0], f[1], f[2]
        ));
    }
    let (d, l) = (scene.specimen.depth_m, scene.length());
    let pk = &scene.packing;
    let b = &scene.bond;
    let spec = packing_spec(scene, pk);
    let params = scene.law_params().map_err(|e| e.to_string())?;
    let mut bonds = Bonds::new(params);
    let mut grid = packing::Grid::new(spec.size, 2.0 * scene.radius_max());
    let (mid, a) = (0.5 * l, scene.notch());
    let mut removed = 0;
    for (p, q) in packing::contacts(
        &particles,
        &mut grid,
        crate::tension::BOND_GAP_FRACTION * spec.radius_min,
    ) {
        if crosses_notch(particles.x[p], particles.x[q], mid, a) {
            removed += 1;
            continue;
        }
        bonds
            .add(&particles, p, q, b.thickness_m)
            .map_err(|e| format!("bond {p}-{q}: {e}"))?;
    }
    let seam = bond_seam(scene, &particles, &mut bonds)?;
    if seam > 0 {
        progress(&format!(
            "{seam} bonds across the fine band's edges (graded.seam_bond_gap)"
        ));
    }
    progress(&format!(
        "{} particles, {} bonds ({} removed for the notch)",
        particles.len(),
        bonds.len(),
        removed
    ));
    let mut model = Model::new(particles, bonds, 1.0, scene.integration.damping);
    let critical_dt = model.critical_timestep();
    model.dt = scene.integration.timestep_safety * critical_dt;
    for _ in 0..3000 {
        model.cycle().map_err(|e| e.to_string())?;
    }
    // Platen over mid-span on top, supports at mid ± span/2 below.
    let mut bond_count = vec![0u32; model.particles.len()];
    for (&i, &j) in model.bonds.i.iter().zip(&model.bonds.j) {
        bond_count[i as usize] += 1;
        bond_count[j as usize] += 1;
    }
    let p = &mut model.particles;
    // The surface particles of each window (the surface of a disk packing is rough; the punch is
    // glued to all of them).
    let glued = |centre: f64, upper: bool| {
        let dir = if upper { 1.0 } else { -1.0 };
        let (r_min, r_max) = scene.radii_at(centre);
        let half_w = (0.5 * scene.specimen.platen_width_over_depth * d).max(2.0 * r_max);
        packing::surface(p, 1, dir, centre - half_w, centre + half_w, r_min)
    };
    let bottom = (0..p.len())
        .map(|q| p.x[q][1] - p.r[q])
        .fold(f64::INFINITY, f64::min);
    let span = scene.specimen.span_over_depth * d;
    let platen = glued(mid, true);
    let min_bonds = scene.specimen.hinge_min_bonds.unwrap_or(2);
    let support = |centre: f64| {
        let window = glued(centre, false);
        match scene.specimen.supports.as_deref() {
            // The window's surface particle nearest the support's centre among those held by
            // `hinge_min_bonds` bonds or more ([`HINGE_MIN_BONDS`] in the paper's studies).
            Some("hinge") => window
                .into_iter()
                .filter(|&q| bond_count[q] >= min_bonds)
                .min_by(|&u, &v| {
                    (p.x[u][0] - centre)
                        .abs()
                        .total_cmp(&(p.x[v][0] - centre).abs())
                })
                .into_iter()
                .collect(),
            _ => window,
        }
    };
    let mut supports = support(mid - 0.5 * span);
    supports.extend(support(mid + 0.5 * span));
    let hinged = scene.specimen.supports.as_deref() == Some("hinge");
    if platen.len() < 2 || supports.len() < if hinged { 2 } else { 4 } {
        return Err(format!(
            "platen or supports too narrow for the particles: {} platen and {} support \
             particles (raise specimen.platen_width_over_depth)",
            platen.len(),
            supports.len()
        ));
    }
    for &q in platen.iter().chain(&supports) {
        p.fixity[q] = Fixity::DrivenY;
    }
    // Notch mouth: the bottom-layer particles nearest the mid-span plane on each side, among
    // those held by three bonds or more (the notch leaves some face particles hanging by one);
    // by two where a side has none with three (the bottom row of a graded packing's coarse
    // part, against the vessel's flat wall, is often held by two).
    let bottom_layer = |q: usize, bonds: u32| {
        p.x[q][1] - p.r[q] < bottom + 2.0 * pk.radius_max_m && bond_count[q] >= bonds
    };
    let nearest = |left: bool| {
        [3, 2].into_iter().find_map(|bonds| {
            (0..p.len())
                .filter(|&q| bottom_layer(q, bonds) && (p.x[q][0] < mid) == left)
                .min_by(|&u, &v| (p.x[u][0] - mid).abs().total_cmp(&(p.x[v][0] - mid).abs()))
        })
    };
    let mouth = match (nearest(true), nearest(false)) {
        (Some(u), Some(v)) => [u, v],
        _ => return Err("no particles beside the notch mouth".into()),
    };
    p.v.iter_mut().for_each(|v| *v = [0.0; 2]);
    p.omega.iter_mut().for_each(|w| *w = 0.0);
    model.reset_accounting();
    Ok(Beam2d {
        model,
        packing: report,
        critical_dt,
        platen,
        supports,
        mouth,
        notch_bonds_removed: removed,
    })
}

/// Period (s) of the first bending mode of the simply supported beam, T = 2π/ω₁ with
/// ω₁ = (π/S)²√(EI/(ρA)), estimated with E = K_n/t and the packing's solid density.
pub fn bending_period(scene: &BendingScene) -> f64 {
    let d = scene.specimen.depth_m;
    let span = scene.specimen.span_over_depth * d;
    let e = scene.bond.kn_n_per_m / scene.bond.thickness_m;
    let rho = scene.packing.density_kg_per_m3 * (1.0 - scene.packing.porosity);
    let omega = (std::f64::consts::PI / span).powi(2) * (e * d * d / (12.0 * rho)).sqrt();
    2.0 * std::f64::consts::PI / omega
}

/// Bond states and positions at one instant (for the picture at the peak).
#[derive(Clone, Debug, Default)]
pub struct Snapshot {
    /// Particle centres (m).
    pub x: Vec<[f64; 2]>,
    /// Bond state blocks.
    pub states: Vec<[f64; dembond::state::STATE_LEN]>,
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
    /// [`QuasiStaticEnvelope`].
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
fn in_ligament(c: [f64; 2], mid: f64, d: f64) -> bool {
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
/// the support rule of [`HINGE_MIN_BONDS`] since, it loads soundly). Returns the reason, or `None`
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

/// Whether a bond of the ligament band is broken.
fn broken_in_ligament(model: &Model, mid: f64, d: f64) -> bool {
    let x = &model.particles.x;
    (0..model.bonds.len()).any(|k| {
        let st = model.bonds.state(k);
        let (p, q) = (model.bonds.i[k] as usize, model.bonds.j[k] as usize);
        st.is_broken()
            && in_ligament(
                [0.5 * (x[p][0] + x[q][0]), 0.5 * (x[p][1] + x[q][1])],
                mid,
                d,
            )
    })
}

/// The crack extent of the bonds in `states` at the positions `x`.
pub fn crack_extent(
    model: &Model,
    x: &[[f64; 2]],
    states: &[[f64; 16]],
    mid: f64,
    a: f64,
    d: f64,
) -> CrackExtent {
    let mut e = CrackExtent::default();
    let (mut top_broken, mut top_soft) = (a, a);
    let mut weighted = 0.0;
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
            let share = if st.fracture_work > 0.0 {
                g / st.fracture_work
            } else {
                0.0
            };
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

/// The quasi-static envelope of a beam's load curve, whose largest value is the peak of a
/// softening law's beam. Before any bond has failed it is the load itself, and the last such row
/// gives the beam's elastic stiffness k₀ (its secant); after, q_i = min(F_i, q_{i−1} + k₀·(δ_i −
/// δ_{i−1})): the load of a softening structure cannot rise faster than its intact stiffness
/// allows, so a faster rise is the ringing that a break sets off (measured on the linear law's
/// 101.6 mm beam: at its fourth break the load rose 16 N in one output interval, 15× what k₀
/// gives, while the elastic energy fell; its height fell with the platen velocity, 484, 455 and
/// 424 N at 0.02, 0.01 and 0.005 m/s). Loads are per unit thickness (N/m), deflections in m.
#[derive(Clone, Copy, Debug, Default)]
pub struct QuasiStaticEnvelope {
    /// k₀ (N/m per m of thickness).
    stiffness: f64,
    /// The last row's deflection (m) and envelope value (N/m).
    last: Option<(f64, f64)>,
}

impl QuasiStaticEnvelope {
    /// The envelope at the next output row: platen deflection `deflection` (m), load `load`
    /// (N/m), `failed` once any bond of the beam has softened or broken.
    pub fn next(&mut self, deflection: f64, load: f64, failed: bool) -> f64 {
        let q = match self.last {
            Some((d0, q0)) if failed => load.min(q0 + self.stiffness * (deflection - d0).max(0.0)),
            _ => {
                if !failed && deflection > 0.0 {
                    self.stiffness = (load / deflection).max(0.0);
                }
                load
            }
        };
        self.last = Some((deflection, q));
        q
    }
}

/// The factor on the platen's velocity at loading step `step` (time step `dt`): 1 until
/// `break_step`, then down to 1/`scene.loading.slow_after_break` by a half-cosine ramp over one
/// period of the first bending mode.
fn slow_down(scene: &BendingScene, dt: f64, break_step: Option<u64>, step: u64) -> f64 {
    let f = scene.loading.slow_after_break;
    let Some(b) = break_step else { return 1.0 };
    if f <= 1.0 {
        return 1.0;
    }
    let s = ((step.saturating_sub(b)) as f64 * dt / bending_period(scene)).min(1.0);
    1.0 - (1.0 - 1.0 / f) * 0.5 * (1.0 - (std::f64::consts::PI * s).cos())
}

/// A finished run: the result, the model at the end and the snapshot at the peak.
pub struct Finished {
    /// Figures and curve.
    pub result: BendingResult,
    /// The model at the end.
    pub model: Model,
    /// Positions and bond states at the output row of the peak.
    pub at_peak: Snapshot,
}

/// Build and load a beam until the stop criterion. `progress` receives short status lines.
pub fn run(scene: &BendingScene, progress: &mut dyn FnMut(&str)) -> Result<Finished, String> {
    let start = std::time::Instant::now();
    let beam = build(scene, progress)?;
    load(scene, beam, start, progress)
}

/// The platen's vertical velocity (m/s, downwards negative) at loading step `step` (from 1) with
/// time step `dt`: the scene's velocity reached by a half-cosine ramp over `loading.ramp_steps`
/// (0: two periods of the first bending mode), so that the beam starts without a shock.
pub fn platen_velocity(scene: &BendingScene, dt: f64, step: u64) -> f64 {
    let l = &scene.loading;
    let ramp_steps = match l.ramp_steps {
        0 => (2.0 * bending_period(scene) / dt).ceil() as u64,
        n => n,
    };
    let s = (step as f64 / ramp_steps as f64).min(1.0);
    let ramp = 0.5 * (1.0 - (std::f64::consts::PI * s).cos());
    -l.velocity_m_per_s * ramp
}

/// Load a built beam until the stop criterion; `start` is when its generation began.
pub fn load(
    scene: &BendingScene,
    beam: Beam2d,
    start: std::time::Instant,
    progress: &mut dyn FnMut(&str),
) -> Result<Finished, String> {
    let mut model = beam.model;
    let d = scene.specimen.depth_m;
    let (mid, a) = (0.5 * scene.length(), scene.notch());
    let t_report = scene.specimen.report_thickness_m / scene.bond.thickness_m;
    let l = &scene.loading;
    let every = scene.integration.output_every;
    let x0 = [
        model.particles.x[beam.mouth[0]][0],
        model.particles.x[beam.mouth[1]][0],
    ];
    let elastic0 = model.bond_totals().elastic;
    let mut deflection = 0.0;
    let mut rows: Vec<BendingRow> = vec![];
    let (mut peak, mut peak_defl, mut peak_cmod) = (0.0f64, 0.0, 0.0);
    let mut snapshot = Snapshot::default();
    let (mut load_sum, mut load_count) = (0.0, 0u64);
    let mut max_load = 0.0f64;
    let mut ligament_broken = false;
    let mut break_step = None;
    let softening = scene::law_kind(&scene.bond).is_ok_and(|k| k.softens());
    let mut envelope = QuasiStaticEnvelope::default();
    let mut completed = false;
    let load_of = |m: &Model| {
        beam.platen
            .iter()
            .map(|&q| m.particles.force[q][1])
            .sum::<f64>()
    };
    let row = |m: &Model, deflection: f64, load: f64| -> BendingRow {
        let t = m.bond_totals();
        let p = &m.particles;
        let cmod = (p.x[beam.mouth[1]][0] - p.x[beam.mouth[0]][0]) - (x0[1] - x0[0]);
        BendingRow {
            step: m.step,
            deflection_m: deflection,
            cmod_m: cmod,
            load_n: load * t_report,
            load_per_thickness_n_per_m: load,
            external_work_j: m.energy.external_work,
            elastic_energy_j: t.elastic - elastic0,
            g_micro_j: t.fracture,
            friction_work_j: t.friction,
            damping_work_j: m.energy.damping_work,
            kinetic_energy_j: p.kinetic_energy(),
            broken_bonds: t.broken,
            softened_bonds: t.softened,
        }
    };
    rows.push(row(&model, 0.0, load_of(&model)));
    loop {
        let v = platen_velocity(scene, model.dt, model.step + 1)
            * if softening {
                slow_down(scene, model.dt, break_step, model.step + 1)
            } else {
                1.0
            };
        for &q in &beam.platen {
            model.particles.v[q][1] = v;
        }
        model
            .cycle()
            .map_err(|e| format!("step {}: {e}", model.step))?;
        deflection -= v * model.dt;
        // The load is the mean over each output interval (a load cell's bandwidth): single
        // steps carry the particle-scale vibrations that a brittle break sets off.
        load_sum += load_of(&model);
        load_count += 1;
        let too_far = deflection >= l.max_deflection_m;
        let mut done = false;
        if model.step.is_multiple_of(every) || too_far {
            model.check_stable(elastic0, beam.critical_dt)?;
            let load = load_sum / load_count as f64;
            (load_sum, load_count) = (0.0, 0);
            let r = row(&model, deflection, load);
            max_load = max_load.max(load);
            // The peak is that of the quasi-static branch. For the contact bond, the load before
            // the first bond of the ligament breaks: a break releases the bond's elastic energy,
            // which rings through the beam and loads the platen dynamically (the load doubles for
            // a few hundred steps at an unchanged elastic energy); this is the load at the first
            // crack-tip failure, the event of Eq. (18). Breaks elsewhere (at a punch edge) do not
            // end the branch. A softening bond breaks at (almost) zero force, and a linear
            // softening beam goes on loading after its notch-tip bonds have broken: its peak is
            // the largest value of the quasi-static envelope, and the platen slows after the
            // first break (`slow_after_break`).
            if !ligament_broken && r.broken_bonds > 0 {
                ligament_broken = broken_in_ligament(&model, mid, d);
                if ligament_broken {
                    break_step = Some(model.step);
                }
            }
            let candidate = if softening {
                envelope.next(deflection, load, r.failed())
            } else if ligament_broken {
                f64::NEG_INFINITY
            } else {
                load
            };
            if candidate > peak {
                peak = candidate;
                peak_defl = deflection;
                peak_cmod = r.cmod_m;
                snapshot = Snapshot {
                    x: model.particles.x.clone(),
                    states: model.bonds.states.clone(),
                };
            }
            // Past the peak and below the stop fraction, once bonds have failed (an early dip
            // of the load while the beam gathers speed is not a peak).
            let post = deflection > 1.2 * peak_defl && load < l.stop_force_fraction * peak;
            let far_past = peak > 0.0 && deflection > POST_PEAK_DEFLECTION_FACTOR * peak_defl;
            done = (post || far_past) && r.failed();
            rows.push(r);
            if model.step.is_multiple_of(20 * every) {
                progress(&format!(
                    "step {}: deflection {:.4} mm, load {:.1} N ({:.0} % of peak)",
                    model.step,
                    deflection * 1e3,
                    load * t_report,
                    100.0 * load / peak.max(f64::MIN_POSITIVE)
                ));
            }
        }
        if done {
            completed = true;
            break;
        }
        if too_far {
            break;
        }
    }
    let peak_load = peak * t_report;
    let report_t = scene.specimen.report_thickness_m;
    let kinetic_ratio = crate::model::kinetic_ratio_before_peak(
        &rows,
        |r| r.deflection_m <= peak_defl,
        |r| r.load_per_thickness_n_per_m > 0.5 * peak,
    );
    let last = *rows.last().expect("rows");
    let at_peak = crack_extent(&model, &snapshot.x, &snapshot.states, mid, a, d);
    let result = BendingResult {
        law: scene.bond.law.clone(),
        depth_m: d,
        mean_radius_m: 0.5 * (scene.packing.radius_min_m + scene.packing.radius_max_m),
        seed: scene.packing.seed,
        peak_load_n: peak_load,
        max_load_n: max_load * t_report,
        peak_deflection_m: peak_defl,
        peak_cmod_m: peak_cmod,
        kic_mpa_sqrt_m: 1e-6 * fracture::kic_three_point_bending(peak_load, report_t, d, a),
        nominal_strength_mpa: 1e-6 * fracture::nominal_strength(peak_load, d, report_t),
        at_peak,
        external_work_j: last.external_work_j,
        g_micro_j: last.g_micro_j,
        kinetic_over_elastic_max_prepeak: kinetic_ratio,
        warnings: crate::model::loading_rate_warning(kinetic_ratio, l.velocity_m_per_s)
            .into_iter()
            .collect(),
        completed,
        mechanism: mechanism(&rows, peak_load, l.stop_force_fraction),
        n_particles: model.particles.len(),
        n_bonds: model.bonds.len(),
        steps: model.step,
        dt_s: model.dt,
        wall_s: start.elapsed().as_secs_f64(),
        rows,
    };
    for w in result.warnings.iter().chain(&result.mechanism) {
        eprintln!("dembond: warning (D = {d} m, {}): {w}", scene.bond.law);
    }
    Ok(Finished {
        result,
        model,
        at_peak: snapshot,
    })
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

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
//!
//! This file holds the scene (the beam's geometry, packing, bond and loading, from TOML); the
//! beam is made in `specimen.rs` ([`build`], [`assemble`]), loaded in `loading.rs` ([`load`]),
//! its peak read in `peak.rs` ([`QuasiStaticEnvelope`]) and its curve and figures gathered in
//! `results.rs` ([`BendingResult`], [`mechanism`], [`crack_extent`]); all are re-exported here.
//!
//! [`Fixity::DrivenY`]: crate::model::Fixity::DrivenY

use crate::scene::{self, SceneError};
use serde::{Deserialize, Serialize};

mod loading;
mod peak;
mod results;
mod specimen;

pub use loading::*;
pub use peak::*;
pub use results::*;
pub use specimen::*;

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

//! Scene files: every parameter of a case, in TOML. Unknown, missing and inconsistent keys are
//! errors that name the key.

use dembond::api::{self, Geometry, LawParams};
use dembond::laws::{InversionMethod, LawKind};
use serde::{Deserialize, Serialize};

/// The embedded default scene of the paper's uniaxial tension case (section 3.2).
pub const UNIAXIAL_TENSION: &str = include_str!("../../../scenes/uniaxial_tension.toml");

/// The quick variant of the tension scene, for CI: the same material, law, particle sizes and
/// packing procedure on a specimen of 0.4 times the length and width (0.16 of the area), loaded at
/// the scene's rate. Everything the full case checks (stop criterion, energy balance) applies.
pub fn quick(text: &str) -> String {
    let mut scene: toml::Table = text.parse().expect("an embedded scene parses");
    if let Some(s) = scene.get_mut("specimen").and_then(|l| l.as_table_mut()) {
        for key in ["length_m", "width_m"] {
            let v = s[key].as_float().unwrap_or(0.0);
            s.insert(key.into(), toml::Value::Float(0.4 * v));
        }
        let end = s["loading_end_length_m"].as_float().unwrap_or(0.0);
        s.insert("loading_end_length_m".into(), toml::Value::Float(0.4 * end));
    }
    toml::to_string(&scene).expect("serializes")
}

/// A whole scene.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Which case: `uniaxial_tension`.
    pub case: String,
    /// Specimen dimensions.
    pub specimen: Specimen,
    /// Particle generation.
    pub packing: Packing,
    /// Bond law and parameters.
    pub bond: Bond,
    /// Boundary loading.
    pub loading: Loading,
    /// Time integration.
    pub integration: Integration,
}

/// Specimen dimensions (m).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Specimen {
    /// Length along x, loading ends included (m).
    pub length_m: f64,
    /// Width along y (m).
    pub width_m: f64,
    /// Length of each loading end (grip) (m).
    pub loading_end_length_m: f64,
}

/// Potyondy–Cundall generation parameters.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Packing {
    /// Smallest radius (m).
    pub radius_min_m: f64,
    /// Largest radius (m); radii are uniform in [min, max].
    pub radius_max_m: f64,
    /// Target 2D porosity.
    pub porosity: f64,
    /// Particle density (kg/m³).
    pub density_kg_per_m3: f64,
    /// Isotropic stress left locked in after the reduction step (Pa).
    pub locked_in_stress_pa: f64,
    /// RNG seed.
    pub seed: u64,
    /// Contact stiffness of the generation (N/m); absent: the bond's K_n. Set it to keep one
    /// packing while the bonds' stiffness changes (the generation's contacts are linear springs,
    /// so the packing depends on their stiffness: 4,842–4,894 disks in the calibration's
    /// compression specimen for K_n within ±5 %).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generation_stiffness_n_per_m: Option<f64>,
}

impl Packing {
    /// The contact stiffness of the generation (N/m) with bonds of normal stiffness `kn` (N/m).
    pub fn generation_stiffness(&self, kn: f64) -> f64 {
        self.generation_stiffness_n_per_m.unwrap_or(kn)
    }
}

/// Bond law and parameters (strengths as stresses, turned into forces by the area 2R̄t).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Bond {
    /// `contact_bond`, `linear_softening` or `exponential_softening`.
    pub law: String,
    /// Normal stiffness K_n (N/m).
    pub kn_n_per_m: f64,
    /// Shear stiffness K_s (N/m).
    pub ks_n_per_m: f64,
    /// Tensile strength σ_t (Pa).
    pub tensile_strength_pa: f64,
    /// Shear strength σ_s (Pa).
    pub shear_strength_pa: f64,
    /// Friction coefficient μ.
    pub friction: f64,
    /// Fracture energy g_f (N/m); softening laws only.
    #[serde(default)]
    pub fracture_energy_n_per_m: f64,
    /// Out-of-plane thickness t (m).
    pub thickness_m: f64,
    /// How the exponential law recovers κ from D_f (Eq. (15)): `paper_newton` (the paper's
    /// Newton–Raphson from u_e, the reference), `paper_newton_from_force` (the same iteration
    /// started from the κ the stored force implies: 1–2 iterations in a packing against 2–12),
    /// `paper_newton_from_estimate`, `log_newton` or `lambert_w`. Absent: `paper_newton`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inversion: Option<String>,
}

/// Boundary loading.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Loading {
    /// Velocity of each grip (m/s), away from the other.
    pub velocity_m_per_s: f64,
    /// Stop once the force falls below this fraction of its peak.
    pub stop_force_fraction: f64,
    /// Stop at this grip separation in any case (m).
    pub max_displacement_m: f64,
}

/// Time integration.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Integration {
    /// Local non-viscous damping coefficient (0 ≤ α < 1).
    pub damping: f64,
    /// Fraction of the estimated critical time step (0 < f ≤ 1, or up to 4 with
    /// `allow_above_critical`).
    pub timestep_safety: f64,
    /// Steps between curve rows.
    pub output_every: u64,
    /// Accept a time step above the estimated critical one (for stability studies; the run stops
    /// with an error when the integration becomes unstable). Default false.
    #[serde(default)]
    pub allow_above_critical: bool,
}

/// A scene error naming the key.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError(pub String);

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SceneError {}

pub(crate) fn check(
    ok: bool,
    key: &str,
    what: &str,
    value: impl std::fmt::Display,
) -> Result<(), SceneError> {
    if ok {
        Ok(())
    } else {
        Err(SceneError(format!("scene key `{key}` {what}, got {value}")))
    }
}

pub(crate) fn positive(key: &str, v: f64) -> Result<(), SceneError> {
    check(
        v.is_finite() && v > 0.0,
        key,
        "must be a positive number",
        v,
    )
}

impl Scene {
    /// Parse and validate a scene.
    pub fn parse(text: &str) -> Result<Scene, SceneError> {
        let scene: Scene = toml::from_str(text).map_err(|e| SceneError(format!("scene: {e}")))?;
        scene.validate()?;
        Ok(scene)
    }

    /// The paper's uniaxial tension scene.
    pub fn uniaxial_tension() -> Scene {
        Scene::parse(UNIAXIAL_TENSION).expect("the embedded scene is valid")
    }

    /// The law these bonds follow.
    pub fn law_kind(&self) -> Result<LawKind, SceneError> {
        law_kind(&self.bond)
    }

    /// The bond parameters for the ABI.
    pub fn law_params(&self) -> Result<LawParams, SceneError> {
        bond_params(&self.bond)
    }

    /// Check every value and the consistency between them.
    pub fn validate(&self) -> Result<(), SceneError> {
        check(
            self.case == "uniaxial_tension",
            "case",
            "must be uniaxial_tension",
            &self.case,
        )?;
        let s = &self.specimen;
        positive("specimen.length_m", s.length_m)?;
        positive("specimen.width_m", s.width_m)?;
        positive("specimen.loading_end_length_m", s.loading_end_length_m)?;
        check(
            2.0 * s.loading_end_length_m < s.length_m,
            "specimen.loading_end_length_m",
            "must be less than half of specimen.length_m",
            s.loading_end_length_m,
        )?;
        validate_packing(&self.packing, s.width_m)?;
        let p = &self.packing;
        check(
            2.0 * p.radius_max_m < s.loading_end_length_m,
            "packing.radius_max_m",
            "is too large for the specimen (need 2 R_max < loading end)",
            p.radius_max_m,
        )?;
        validate_bond(&self.bond, p)?;
        let l = &self.loading;
        positive("loading.velocity_m_per_s", l.velocity_m_per_s)?;
        check(
            l.stop_force_fraction > 0.0 && l.stop_force_fraction < 1.0,
            "loading.stop_force_fraction",
            "must be within 0 and 1",
            l.stop_force_fraction,
        )?;
        positive("loading.max_displacement_m", l.max_displacement_m)?;
        validate_integration(&self.integration)
    }
}

/// The law of a `[bond]` table.
pub fn law_kind(b: &Bond) -> Result<LawKind, SceneError> {
    LawKind::from_key(&b.law).ok_or_else(|| {
        SceneError(format!(
            "scene key `bond.law` must be {}, got {:?}",
            LawKind::key_list(),
            b.law
        ))
    })
}

/// The ABI parameters of a `[bond]` table (strengths as stresses).
pub fn bond_params(b: &Bond) -> Result<LawParams, SceneError> {
    let mut p = LawParams::new(
        law_kind(b)?,
        b.kn_n_per_m,
        b.ks_n_per_m,
        b.tensile_strength_pa,
        b.shear_strength_pa,
        b.friction,
        b.fracture_energy_n_per_m,
    )
    .with_stress_strengths();
    if let Some(key) = &b.inversion {
        let method = InversionMethod::from_key(key).ok_or_else(|| {
            SceneError(format!(
                "scene key `bond.inversion` must be one of {}, got {key:?}",
                InversionMethod::key_list()
            ))
        })?;
        p.inversion = method as u32;
    }
    Ok(p)
}

/// Check a `[packing]` table for a specimen whose smallest dimension is `min_dimension` (m).
pub fn validate_packing(p: &Packing, min_dimension: f64) -> Result<(), SceneError> {
    positive("packing.radius_min_m", p.radius_min_m)?;
    positive("packing.radius_max_m", p.radius_max_m)?;
    if let Some(k) = p.generation_stiffness_n_per_m {
        positive("packing.generation_stiffness_n_per_m", k)?;
    }
    check(
        p.radius_max_m >= p.radius_min_m,
        "packing.radius_max_m",
        "must be >= packing.radius_min_m",
        p.radius_max_m,
    )?;
    check(
        8.0 * p.radius_max_m < min_dimension,
        "packing.radius_max_m",
        "is too large for the specimen (need 8 R_max < its smallest dimension)",
        p.radius_max_m,
    )?;
    check(
        p.porosity > 0.08 && p.porosity < 0.5,
        "packing.porosity",
        "must be within 0.08 and 0.5 for 2D disks",
        p.porosity,
    )?;
    positive("packing.density_kg_per_m3", p.density_kg_per_m3)?;
    check(
        p.locked_in_stress_pa.is_finite() && p.locked_in_stress_pa >= 0.0,
        "packing.locked_in_stress_pa",
        "must be >= 0",
        p.locked_in_stress_pa,
    )
}

/// Check a `[bond]` table, including snap-back at the largest radius of the packing.
pub fn validate_bond(b: &Bond, p: &Packing) -> Result<(), SceneError> {
    let kind = law_kind(b)?;
    bond_params(b)?; // the inversion key
    positive("bond.kn_n_per_m", b.kn_n_per_m)?;
    positive("bond.ks_n_per_m", b.ks_n_per_m)?;
    positive("bond.tensile_strength_pa", b.tensile_strength_pa)?;
    positive("bond.shear_strength_pa", b.shear_strength_pa)?;
    check(
        b.friction.is_finite() && b.friction >= 0.0,
        "bond.friction",
        "must be >= 0",
        b.friction,
    )?;
    if kind.softens() {
        positive("bond.fracture_energy_n_per_m", b.fracture_energy_n_per_m)?;
    }
    positive("bond.thickness_m", b.thickness_m)?;
    // Snap-back: the largest bond radius is R_max.
    let params = bond_params(b)?;
    let geometry = Geometry::disk_2d(p.radius_max_m, p.radius_max_m, b.thickness_m);
    let (_, r_ok) =
        api::admissible_radius(&params, &geometry).map_err(|e| SceneError(e.message))?;
    check(
        p.radius_max_m < r_ok,
        "packing.radius_max_m",
        &format!(
            "snaps back with these bond parameters (the largest admissible bond radius is \
             {r_ok:.6e} m)"
        ),
        p.radius_max_m,
    )
}

/// Check an `[integration]` table.
pub fn validate_integration(i: &Integration) -> Result<(), SceneError> {
    check(
        i.damping.is_finite() && (0.0..1.0).contains(&i.damping),
        "integration.damping",
        "must be within 0 and 1",
        i.damping,
    )?;
    if i.allow_above_critical {
        check(
            i.timestep_safety > 0.0 && i.timestep_safety <= 4.0,
            "integration.timestep_safety",
            "must be within 0 and 4 with allow_above_critical",
            i.timestep_safety,
        )?;
    } else {
        check(
            i.timestep_safety > 0.0 && i.timestep_safety <= 1.0,
            "integration.timestep_safety",
            "must be a positive fraction of the critical time step (0 < f <= 1; above 1 \
             needs integration.allow_above_critical = true)",
            i.timestep_safety,
        )?;
    }
    check(
        i.output_every > 0,
        "integration.output_every",
        "must be positive",
        i.output_every,
    )
}

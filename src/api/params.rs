//! Validation of the ABI's inputs: law parameters into a [`laws::Law`], geometry into a bond
//! area, and both into a bond's strengths, with the snap-back check of section 2.3.

use super::types::{AreaKind, Error, Geometry, LawParams, Result, Status, StrengthUnit};
use crate::laws::{self, BondStrength, InversionMethod, LawKind, Newton};

impl LawParams {
    /// Check every value and return the validated law. Every entry validates its parameters, a
    /// host that calls once per bond and step the same ones each time: the common case, every
    /// value valid, is one expression of compares without branches (`all_valid`);
    /// only when it fails does `diagnose` check each value to name the fault.
    /// Both build the law by `law`, so it is the same to the bit.
    #[inline]
    pub fn validate(&self) -> Result<laws::Law> {
        match self.all_valid() {
            Some((kind, method)) => Ok(self.law(kind, method)),
            None => self.diagnose(),
        }
    }

    /// The law and the inversion method when every value passes the checks of
    /// [`LawParams::diagnose`], as one expression of non-short-circuit tests; None otherwise.
    #[inline(always)]
    fn all_valid(&self) -> Option<(LawKind, InversionMethod)> {
        use super::checks::positive_finite;
        let kind = LawKind::from_id(self.law)?;
        let method = InversionMethod::from_id(self.inversion)?;
        let t = self.newton_relative_tolerance;
        let ok = positive_finite(self.kn)
            & positive_finite(self.ks)
            & positive_finite(self.tensile_strength)
            & positive_finite(self.shear_strength)
            & self.friction.is_finite()
            & (self.friction >= 0.0)
            & (!kind.softens() | positive_finite(self.fracture_energy))
            & (self.strength_unit <= StrengthUnit::Stress as u32)
            & t.is_finite()
            & (0.0..=Newton::LOOSEST_TOLERANCE).contains(&t)
            & (self.newton_max_iterations <= Newton::MAX_ITERATIONS);
        ok.then_some((kind, method))
    }

    /// The slow path of [`LawParams::validate`]: each check in turn, the first that fails named.
    #[cold]
    #[inline(never)]
    fn diagnose(&self) -> Result<laws::Law> {
        let kind = self.kind()?;
        positive("kn", self.kn, "N/m")?;
        positive("ks", self.ks, "N/m")?;
        positive("tensile_strength", self.tensile_strength, "N or Pa")?;
        positive("shear_strength", self.shear_strength, "N or Pa")?;
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(param(format!(
                "friction must be finite and >= 0, got {}",
                self.friction
            )));
        }
        if kind.softens() {
            positive("fracture_energy", self.fracture_energy, "J/m^2")?;
        }
        if self.strength_unit > StrengthUnit::Stress as u32 {
            return Err(param(format!(
                "strength_unit: unknown value {}",
                self.strength_unit
            )));
        }
        let method = self.newton_method()?;
        Ok(self.law(kind, method))
    }

    /// The law of parameters that passed the checks.
    #[inline(always)]
    fn law(&self, kind: LawKind, method: InversionMethod) -> laws::Law {
        laws::Law {
            kind,
            kn: self.kn,
            ks: self.ks,
            friction: self.friction,
            newton: self.newton(method),
            compliance_normal: 1.0 / self.kn,
            compliance_shear: 1.0 / self.ks,
            fracture_energy: if kind.softens() {
                self.fracture_energy
            } else {
                0.0
            },
            state_tag: crate::state::tag(kind as u32, self.fingerprint(kind)),
        }
    }

    /// The checks of the inversion options (the tolerance, the cap and the method), in turn.
    fn newton_method(&self) -> Result<InversionMethod> {
        let tolerance = self.newton_relative_tolerance;
        if !(tolerance.is_finite() && (0.0..=Newton::LOOSEST_TOLERANCE).contains(&tolerance)) {
            return Err(param(format!(
                "newton_relative_tolerance must be within 0 and {} (relative to u_e; 0 = the \
                 default {}), got {tolerance}",
                Newton::LOOSEST_TOLERANCE,
                Newton::DEFAULT_TOLERANCE
            )));
        }
        if self.newton_max_iterations > Newton::MAX_ITERATIONS {
            return Err(param(format!(
                "newton_max_iterations must be at most {} (0 = the default {}), got {}",
                Newton::MAX_ITERATIONS,
                Newton::DEFAULT_MAX_ITERATIONS,
                self.newton_max_iterations
            )));
        }
        InversionMethod::from_id(self.inversion).ok_or_else(|| {
            param(format!(
                "inversion: unknown method {} ({})",
                self.inversion,
                InversionMethod::all()
                    .map(|m| format!("{} {}", m as u32, m.key()))
                    .join(", ")
            ))
        })
    }

    /// The inversion options of checked parameters: the method, and the tolerance and cap with
    /// their defaults for 0.
    #[inline(always)]
    fn newton(&self, method: InversionMethod) -> Newton {
        let default = Newton::default();
        Newton {
            tolerance: if self.newton_relative_tolerance > 0.0 {
                self.newton_relative_tolerance
            } else {
                default.tolerance
            },
            max_iterations: if self.newton_max_iterations > 0 {
                self.newton_max_iterations
            } else {
                default.max_iterations
            },
            method,
        }
    }

    /// The fingerprint that the tag of a state created with these parameters carries
    /// ([`crate::state::tag`]): of the values that give a state its meaning (the law, the strength
    /// unit, K_n, K_s, the strengths, μ and, for a softening law, g_f), not of the inversion
    /// options. Each value's bits rotated by its own amount and XORed, so that any one value that
    /// differs changes it, in a few instructions (every entry validates its parameters), then
    /// folded to the 44 bits a tag keeps.
    fn fingerprint(&self, kind: LawKind) -> u64 {
        let g_f = if kind.softens() {
            self.fracture_energy
        } else {
            0.0
        };
        let words = [
            kind as u64 | (self.strength_unit as u64) << 8,
            self.kn.to_bits(),
            self.ks.to_bits(),
            self.tensile_strength.to_bits(),
            self.shear_strength.to_bits(),
            self.friction.to_bits(),
            g_f.to_bits(),
        ];
        let mixed = words
            .iter()
            .zip(0u32..)
            .fold(0u64, |h, (w, k)| h ^ w.rotate_left(9 * k));
        mixed ^ (mixed >> 44)
    }
}

pub(crate) fn param(message: impl Into<String>) -> Error {
    Error::new(Status::InvalidParameter, message)
}

fn positive(key: &str, value: f64, unit: &str) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(param(format!(
            "{key} must be a positive finite value ({unit}), got {value}"
        )))
    }
}

/// Bond area A (m²) of a validated geometry.
pub fn bond_area(geometry: &Geometry) -> Result<f64> {
    let geo = |m: String| Error::new(Status::InvalidGeometry, m);
    for (key, r) in [
        ("radius_1", geometry.radius_1),
        ("radius_2", geometry.radius_2),
    ] {
        if !(r.is_finite() && r > 0.0) {
            return Err(geo(format!(
                "{key} must be a positive finite radius (m), got {r}"
            )));
        }
    }
    if !geometry.overlap.is_finite() {
        return Err(geo(format!(
            "overlap must be finite (m), got {}",
            geometry.overlap
        )));
    }
    if geometry.reserved != 0 {
        return Err(geo("reserved must be zero".into()));
    }
    let r = geometry.bond_radius();
    let area = match geometry.area_kind {
        k if k == AreaKind::Disk2d as u32 => {
            let t = geometry.thickness;
            if !(t.is_finite() && t > 0.0) {
                return Err(geo(format!(
                    "thickness must be a positive finite value (m), got {t}"
                )));
            }
            2.0 * r * t
        }
        k if k == AreaKind::Sphere as u32 => std::f64::consts::PI * r * r,
        k if k == AreaKind::Given as u32 => {
            let a = geometry.area;
            if !(a.is_finite() && a > 0.0) {
                return Err(geo(format!(
                    "area must be a positive finite value (m^2), got {a}"
                )));
            }
            a
        }
        k => return Err(geo(format!("area_kind: unknown value {k}"))),
    };
    if !(area.is_finite() && area > 0.0) {
        return Err(geo(format!(
            "the bond area {area:e} m^2 of the bond radius {r:e} m over- or underflows"
        )));
    }
    Ok(area)
}

/// Radius (m) that gives area `area` (m²) in this geometry's area kind, if the kind has one.
fn radius_of_area(geometry: &Geometry, area: f64) -> Option<f64> {
    match geometry.area_kind {
        k if k == AreaKind::Disk2d as u32 => Some(area / (2.0 * geometry.thickness)),
        k if k == AreaKind::Sphere as u32 => Some((area / std::f64::consts::PI).sqrt()),
        _ => None,
    }
}

/// The range of bond radii (m) for which these parameters do not snap back (the condition of
/// section 2.3, [`laws::snap_back_need`]), as `(min, max)`: with strengths as stresses the need
/// grows as A² and the work as A, so the limit is an upper one (min = 0); with strengths as
/// forces a lower one (max = ∞). The contact bond has no limit. For `AREA_KIND_GIVEN` the
/// bounds are areas (m²) instead.
pub fn admissible_radius(params: &LawParams, geometry: &Geometry) -> Result<(f64, f64)> {
    let law = params.validate()?;
    bond_area(geometry)?;
    if !law.kind.softens() {
        return Ok((0.0, f64::INFINITY));
    }
    let g_f = params.fracture_energy;
    let to_r = |a: f64| radius_of_area(geometry, a).unwrap_or(a);
    let need = laws::snap_back_need(&law, params.tensile_strength, params.shear_strength);
    if params.strength_unit == StrengthUnit::Stress as u32 {
        // A·g_f > A²·need(σ): A < g_f/need(σ).
        Ok((0.0, to_r(g_f / need)))
    } else {
        // A·g_f > need(S): A > need(S)/g_f.
        Ok((to_r(need / g_f), f64::INFINITY))
    }
}

/// The per-bond strengths and fracture work for this geometry, with the snap-back check.
pub fn bond_strength(params: &LawParams, geometry: &Geometry) -> Result<BondStrength> {
    let law = params.validate()?;
    let area = bond_area(geometry)?;
    let per_area = if params.strength_unit == StrengthUnit::Stress as u32 {
        area
    } else {
        1.0
    };
    let strength = BondStrength {
        normal: params.tensile_strength * per_area,
        shear: params.shear_strength * per_area,
        fracture_work: if law.kind.softens() {
            params.fracture_energy * area
        } else {
            0.0
        },
        area,
    };
    let finite = strength.normal.is_finite()
        && strength.shear.is_finite()
        && strength.fracture_work.is_finite();
    if !finite {
        return Err(Error::new(
            Status::InvalidGeometry,
            format!(
                "the bond's strengths S_n = {:e} N, S_s = {:e} N or fracture work {:e} J \
                 overflow for the area {area:e} m^2",
                strength.normal, strength.shear, strength.fracture_work
            ),
        ));
    }
    if law.kind.softens() && laws::snap_back_margin(&law, &strength) <= 1.0 {
        let (r_min, r_max) = admissible_radius(params, geometry)?;
        let radius = geometry.bond_radius();
        let unit = if radius_of_area(geometry, 1.0).is_some() {
            "m"
        } else {
            "m^2 (area)"
        };
        let bound = if r_max.is_finite() {
            format!("the largest admissible bond radius is {r_max:.6e} {unit}")
        } else {
            format!("the smallest admissible bond radius is {r_min:.6e} {unit}")
        };
        return Err(Error::new(
            Status::SnapBack,
            format!(
                "snap-back: bond radius {radius:.6e} m with area {area:.6e} m^2 gives a fracture \
                 work A*g_f = {:.6e} J that does not exceed max(S^2/(2K)) = {:.6e} J, so u_f <= u_e; \
                 {bound} for these strengths, stiffnesses and g_f",
                strength.fracture_work,
                strength.fracture_work / laws::snap_back_margin(&law, &strength),
            ),
        ));
    }
    Ok(strength)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The branch-free check accepts exactly what the value-by-value one accepts, and both give
    /// the same law to the bit: every field over its edge values (signed zeros, subnormals, the
    /// limits, infinities, NaN), one field at a time and in pairs.
    #[test]
    fn the_fast_check_accepts_what_the_slow_one_does() {
        let reals = [
            0.0,
            -0.0,
            f64::from_bits(1),
            -f64::from_bits(1),
            1e-3,
            1.0000000000000002e-3,
            0.5,
            1.0,
            -1.0,
            33e9,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let ids = [0, 1, 2, 3, 4, 5, 1000, 1001, u32::MAX];
        let base = LawParams::new(
            LawKind::ExponentialSoftening,
            33e9,
            16.5e9,
            35e3,
            35e3,
            0.5,
            25.0,
        );
        type Set = fn(&mut LawParams, f64, u32);
        let fields: [Set; 11] = [
            |p, _, i| p.law = i,
            |p, _, i| p.strength_unit = i,
            |p, x, _| p.kn = x,
            |p, x, _| p.ks = x,
            |p, x, _| p.tensile_strength = x,
            |p, x, _| p.shear_strength = x,
            |p, x, _| p.friction = x,
            |p, x, _| p.fracture_energy = x,
            |p, x, _| p.newton_relative_tolerance = x,
            |p, _, i| p.newton_max_iterations = i,
            |p, _, i| p.inversion = i,
        ];
        let compare = |p: &LawParams| {
            let slow = p.diagnose();
            let fast = p.all_valid().map(|(kind, method)| p.law(kind, method));
            assert_eq!(fast.is_some(), slow.is_ok(), "{p:?}: {slow:?}");
            if let (Some(f), Ok(s)) = (fast, slow) {
                assert_eq!(format!("{f:?}"), format!("{s:?}"), "{p:?}");
                assert_eq!(f.state_tag.to_bits(), s.state_tag.to_bits());
            }
        };
        let mut accepted = 0;
        for kind in LawKind::all() {
            let base = LawParams {
                law: kind as u32,
                ..base
            };
            for (a, set_a) in fields.iter().enumerate() {
                for (x, i) in reals.iter().zip(ids.iter().cycle()) {
                    let mut p = base;
                    set_a(&mut p, *x, *i);
                    compare(&p);
                    for set_b in &fields[a + 1..] {
                        for (y, j) in reals.iter().zip(ids.iter().rev().cycle()) {
                            let mut q = p;
                            set_b(&mut q, *y, *j);
                            compare(&q);
                            accepted += q.validate().is_ok() as u32;
                        }
                    }
                }
            }
        }
        assert!(accepted > 1000, "{accepted} accepted cases");
    }
}

//! Loading direction α and the direction-dependent stiffness and strength (section 2.1–2.2).
//!
//! α is the angle between the resultant force and the (tensile) normal: α = 0 is pure tension,
//! α = 90° pure shear. Only the tension side uses these (Eq. (7), F_n ≤ 0).

use super::curve::Spring;

/// A loading direction given by cos α and sin α (both ≥ 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Direction {
    /// cos α = |F_n| / F_α.
    pub cos: f64,
    /// sin α = |F_s| / F_α.
    pub sin: f64,
}

impl Direction {
    /// Direction of a force with tensile normal part `tension` = −F_n ≥ 0 and shear magnitude
    /// `shear` ≥ 0, whose resultant is `resultant` > 0.
    pub fn of_force(tension: f64, shear: f64, resultant: f64) -> Self {
        let inv = 1.0 / resultant;
        Direction {
            cos: tension * inv,
            sin: shear * inv,
        }
    }

    /// Direction from an angle in degrees.
    pub fn from_degrees(alpha_deg: f64) -> Self {
        let a = alpha_deg.to_radians();
        Direction {
            cos: a.cos(),
            sin: a.sin(),
        }
    }

    /// Equivalent stiffness K_α of Eq. (6) (N/m): 1 / (cos²α/K_n + sin²α/K_s).
    pub fn stiffness(&self, kn: f64, ks: f64) -> f64 {
        // = 1 / (cos²α/K_n + sin²α/K_s), with one division.
        kn * ks / (self.cos * self.cos * ks + self.sin * self.sin * kn)
    }

    /// Strength S_α on the elliptic yield surface, Eq. (8) (N).
    pub fn strength(&self, sn: f64, ss: f64) -> f64 {
        sn * ss / (sn * sn * self.sin * self.sin + ss * ss * self.cos * self.cos).sqrt()
    }
}

/// A loading direction given by the squares of the force components, F_n² and |F_s|². Eq. (6) and
/// (8) depend on α only through cos²α = F_n²/F_α² and sin²α = |F_s|²/F_α², so the update needs
/// neither the angle nor normalized components: no square root of |F_s|² and no division by F_α
/// before the stiffness and strength are known.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceSquares {
    /// F_n² (N²).
    pub normal: f64,
    /// |F_s|² (N²).
    pub shear: f64,
}

impl ForceSquares {
    /// F_α² of Eq. (1) (N²).
    pub fn resultant2(&self) -> f64 {
        self.normal + self.shear
    }

    /// The spring in this force's direction, for a force of magnitude `resultant` = F_α > 0: K_α of
    /// Eq. (6) = F_α² / (F_n²/K_n + |F_s|²/K_s) from the compliances 1/K_n, 1/K_s (m/N), and
    /// S_α of Eq. (8) = F_α / √(F_n²/S_n² + |F_s|²/S_s²) from the strengths `sn`, `ss` (N), with
    /// their reciprocals; the share of the resultant's elastic energy held by the normal
    /// spring, K_α cos²α/K_n = (F_n²/K_n)/(F_n²/K_n + |F_s|²/K_s) (the shear spring holds the
    /// rest; on the paper's single-contact path this is also g_n/g_α of Table 1, because the
    /// plastic displacement follows the elastic one); and 1/F_α, which the caller needs as well.
    ///
    /// Every division takes the squares, not a square root: 1/F_α², 1/(F_α²/K_α), 1/(F_α²/S_α²)
    /// and the softening stiffness run beside the square roots, and what follows them is
    /// multiplications only (the reciprocals 1/S² depend on the bond only).
    #[inline(always)]
    pub fn spring(
        &self,
        resultant: f64,
        (compliance_n, compliance_s): (f64, f64),
        (sn, ss): (f64, f64),
        work: f64,
    ) -> (Spring, f64, f64) {
        let resultant2 = self.resultant2();
        let inv_resultant2 = 1.0 / resultant2;
        let normal_weight = self.normal * compliance_n;
        let weight = normal_weight + self.shear * compliance_s; // F_α²/K_α
        let inv_weight = 1.0 / weight;
        let (inv_sn2, inv_ss2) = (1.0 / (sn * sn), 1.0 / (ss * ss));
        let root2 = self.normal * inv_sn2 + self.shear * inv_ss2; // F_α²/S_α²
        let inv_root2 = 1.0 / root2;
        let root = root2.sqrt(); // F_α/S_α
        let inv_resultant = resultant * inv_resultant2;
        let spring = Spring {
            s: resultant * root * inv_root2,
            inv_s: root * inv_resultant,
            k: resultant2 * inv_weight,
            compliance: weight * inv_resultant2,
            work,
            // 1/(2W/S_α² − 1/K_α) = F_α²/(2W·F_α²/S_α² − F_α²/K_α).
            softening_stiffness: resultant2 / (2.0 * work * root2 - weight),
        };
        (spring, normal_weight * inv_weight, inv_resultant)
    }
}

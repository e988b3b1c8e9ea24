//! Loading direction α and the direction-dependent stiffness and strength (section 2.1–2.2).
//!
//! α is the angle between the resultant force and the (tensile) normal: α = 0 is pure tension,
//! α = 90° pure shear. Only the tension side uses these (Eq. (7), F_n ≤ 0).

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

    /// Share of the resultant's elastic energy held by the normal spring,
    /// K_α cos²α / K_n (the shear spring holds the rest). On the paper's single-contact path this
    /// is also g_n / g_α of Table 1, because the plastic displacement follows the elastic one.
    pub fn normal_energy_share(&self, kn: f64, ks: f64) -> f64 {
        self.normal_energy_share_with(self.stiffness(kn, ks), kn)
    }

    /// [`Direction::normal_energy_share`] when K_α = `k` is already known.
    pub fn normal_energy_share_with(&self, k: f64, kn: f64) -> f64 {
        k * self.cos * self.cos / kn
    }
}

//! Disks, as structure of arrays, and how each one moves (free, or driven by a grip, platen or
//! support).

/// How a particle moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Fixity {
    /// Free: moved by its forces.
    Free = 0,
    /// Translation prescribed (velocity `v` kept), rotation fixed.
    Driven = 1,
    /// Vertical velocity `v[1]` prescribed; horizontal motion and rotation free: a particle of
    /// a frictionless flat platen or support glued to the specimen (three-point bending).
    DrivenY = 2,
}

impl Fixity {
    /// Whether degree of freedom `d` (0: x, 1: y) has a prescribed velocity.
    pub fn prescribes(self, d: usize) -> bool {
        match self {
            Fixity::Free => false,
            Fixity::Driven => true,
            Fixity::DrivenY => d == 1,
        }
    }

    /// The fixity stored as `code` (its discriminant), if any.
    pub fn from_code(code: f64) -> Option<Fixity> {
        [Fixity::Free, Fixity::Driven, Fixity::DrivenY]
            .into_iter()
            .find(|f| *f as u8 as f64 == code)
    }
}

/// Disks, as structure of arrays. Positions and velocities in m and m/s, per unit thickness
/// masses in kg (mass = ρπr²t).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Particles {
    /// Centre (m).
    pub x: Vec<[f64; 2]>,
    /// Velocity (m/s) at the half step.
    pub v: Vec<[f64; 2]>,
    /// Angular velocity (rad/s) at the half step.
    pub omega: Vec<f64>,
    /// Rotation (rad).
    pub theta: Vec<f64>,
    /// Radius (m).
    pub r: Vec<f64>,
    /// Mass (kg).
    pub mass: Vec<f64>,
    /// Moment of inertia (kg·m²).
    pub inertia: Vec<f64>,
    /// Force at the current step (N).
    pub force: Vec<[f64; 2]>,
    /// Torque at the current step (N·m).
    pub torque: Vec<f64>,
    /// Fixity of each particle.
    pub fixity: Vec<Fixity>,
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Add a free disk at rest.
    pub fn push(&mut self, x: [f64; 2], r: f64, density: f64, thickness: f64) {
        let m = density * std::f64::consts::PI * r * r * thickness;
        self.x.push(x);
        self.v.push([0.0; 2]);
        self.omega.push(0.0);
        self.theta.push(0.0);
        self.r.push(r);
        self.mass.push(m);
        self.inertia.push(0.5 * m * r * r);
        self.force.push([0.0; 2]);
        self.torque.push(0.0);
        self.fixity.push(Fixity::Free);
    }

    /// Keep only the particles for which `keep` is true; returns the old → new index map.
    pub fn retain(&mut self, keep: &[bool]) -> Vec<Option<usize>> {
        let mut map = vec![None; self.len()];
        let mut next = 0;
        for (i, k) in keep.iter().enumerate() {
            if *k {
                map[i] = Some(next);
                next += 1;
            }
        }
        macro_rules! filter {
            ($($f:ident),*) => {$(
                let old = std::mem::take(&mut self.$f);
                self.$f = old.into_iter().zip(keep).filter(|(_, k)| **k).map(|(v, _)| v).collect();
            )*};
        }
        filter!(x, v, omega, theta, r, mass, inertia, force, torque, fixity);
        map
    }

    /// Kinetic energy (J), translational and rotational, from the half-step velocities.
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .map(|i| {
                let [vx, vy] = self.v[i];
                0.5 * self.mass[i] * (vx * vx + vy * vy)
                    + 0.5 * self.inertia[i] * self.omega[i] * self.omega[i]
            })
            .sum()
    }
}

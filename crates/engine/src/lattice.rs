//! The side-by-side speed scene (issues 5–6): a hexagonal layer of equal disks, bonded to every
//! neighbour, pulled in tension. The same scene is built by the YADE and LAMMPS scripts under
//! `hosts/`, so that particle-steps per second compare like with like.
//!
//! `nx` disks per row and `ny` rows, radius `r`, touching; odd rows shifted by r. 100 × 100 gives
//! 10,000 disks and 29,601 bonds (99·100 in the rows, 99·199 between rows). The leftmost disk of
//! each row is held and the rightmost moves at `velocity` along x (grips of one disk).

use crate::model::{Bonds, Fixity, Model, Particles};
use dembond::api::{self, LawParams};

/// Geometry and loading of the side-by-side scene.
#[derive(Clone, Copy, Debug)]
pub struct HexLayer {
    /// Disks per row.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// Disk radius (m).
    pub radius: f64,
    /// Density (kg/m³).
    pub density: f64,
    /// Out-of-plane thickness (m).
    pub thickness: f64,
    /// Pull velocity of the right grip (m/s).
    pub velocity: f64,
    /// Local damping coefficient.
    pub damping: f64,
    /// Fraction of the critical time step.
    pub timestep_safety: f64,
}

impl Default for HexLayer {
    /// 100 × 100 disks of 1 mm, limestone-like density, 1 m thick, pulled at 0.1 m/s: with the
    /// side-by-side bond (K_n = 32 GN/m, S_n = 4.2 kN) the nominal strain reaches about twice
    /// the crack-onset strain S_n/(K_n·2R) at step 2,000, as in the YADE scene (whose grip
    /// velocity is set so) and the LAMMPS one (±0.05 m/s), so that every code's timed run
    /// loads the bonds up to and past their peak: a third of them soften by the end (at
    /// 0.01 m/s every bond stays elastic, which would time elastic updates only against YADE and
    /// LAMMPS runs that soften).
    fn default() -> Self {
        HexLayer {
            nx: 100,
            ny: 100,
            radius: 1e-3,
            density: 2650.0,
            thickness: 1.0,
            velocity: 0.1,
            damping: 0.7,
            timestep_safety: 0.8,
        }
    }
}

impl HexLayer {
    /// Build the bonded layer with the law `params` (one bond per touching pair).
    pub fn build(&self, params: &LawParams) -> api::Result<Model> {
        let (nx, ny, r) = (self.nx, self.ny, self.radius);
        let dy = r * 3f64.sqrt();
        let mut p = Particles::default();
        for row in 0..ny {
            let shift = if row % 2 == 1 { r } else { 0.0 };
            for col in 0..nx {
                p.push(
                    [shift + 2.0 * r * col as f64, dy * row as f64],
                    r,
                    self.density,
                    self.thickness,
                );
                if col == 0 {
                    p.fixity[row * nx + col] = Fixity::Driven;
                } else if col == nx - 1 {
                    p.fixity[row * nx + col] = Fixity::Driven;
                    p.v[row * nx + col] = [self.velocity, 0.0];
                }
            }
        }
        let mut bonds = Bonds::new(*params);
        let id = |row: usize, col: usize| row * nx + col;
        for row in 0..ny {
            for col in 0..nx {
                if col + 1 < nx {
                    bonds.add(&p, id(row, col), id(row, col + 1), self.thickness)?;
                }
                if row + 1 < ny {
                    // Upper neighbours: columns col − 1 and col above an even row (the odd rows
                    // are shifted right by r), col and col + 1 above an odd one.
                    let (a, b) = if row % 2 == 0 {
                        (col as isize - 1, col as isize)
                    } else {
                        (col as isize, col as isize + 1)
                    };
                    for c in [a, b] {
                        if (0..nx as isize).contains(&c) {
                            bonds.add(&p, id(row, col), id(row + 1, c as usize), self.thickness)?;
                        }
                    }
                }
            }
        }
        let mut model = Model::new(p, bonds, 1.0, self.damping);
        model.dt = self.timestep_safety * model.critical_timestep();
        Ok(model)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dembond::laws::LawKind;

    #[test]
    fn the_default_layer_has_the_side_by_side_counts() {
        let params = LawParams::new(LawKind::ContactBond, 1e10, 5e9, 1e6, 1e6, 0.5, 0.0)
            .with_stress_strengths();
        let m = HexLayer::default().build(&params).unwrap();
        assert_eq!(m.particles.len(), 10_000);
        assert_eq!(m.bonds.len(), 29_601);
        // Every bond joins touching disks.
        for k in 0..m.bonds.len() {
            let (a, b) = (m.bonds.i[k] as usize, m.bonds.j[k] as usize);
            let [dx, dy] = [
                m.particles.x[b][0] - m.particles.x[a][0],
                m.particles.x[b][1] - m.particles.x[a][1],
            ];
            assert!((dx.hypot(dy) - 2e-3).abs() < 1e-12, "bond {k}");
        }
    }
}

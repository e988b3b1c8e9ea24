//! Bonds between particles: the pairs, their caller-owned state blocks (the C ABI's layout), and
//! the work arrays of the bond pass.

use super::Particles;
use dembond::api::{self, Geometry, LawParams};
use dembond::laws::LawKind;
use dembond::state::{BondState, STATE_LEN};

/// Bonds between particles: pairs and their caller-owned state blocks.
#[derive(Clone, Debug, PartialEq)]
pub struct Bonds {
    /// The law parameters shared by all bonds (one bond type).
    pub params: LawParams,
    /// First particle of each bond.
    pub i: Vec<u32>,
    /// Second particle of each bond.
    pub j: Vec<u32>,
    /// One state block per bond.
    pub states: Vec<[f64; STATE_LEN]>,
    pub(super) du_n: Vec<f64>,
    pub(super) du_s: Vec<f64>,
    /// One per bond, for the gather: the force (x, y) on its second particle and the shear force
    /// (the force on the first is the opposite one). One entry, not one per particle: the
    /// gather's sign flip costs less than the memory traffic of a second entry.
    pub(super) contrib: Vec<[f64; 3]>,
}

impl Bonds {
    /// No bonds yet, of one type.
    pub fn new(params: LawParams) -> Self {
        Bonds {
            params,
            i: vec![],
            j: vec![],
            states: vec![],
            du_n: vec![],
            du_s: vec![],
            contrib: vec![],
        }
    }

    /// Number of bonds.
    pub fn len(&self) -> usize {
        self.i.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.i.is_empty()
    }

    /// Create a bond between particles `a` and `b` of `p` (2D disks of thickness `t`).
    pub fn add(&mut self, p: &Particles, a: usize, b: usize, t: f64) -> api::Result<()> {
        let [dx, dy] = [p.x[b][0] - p.x[a][0], p.x[b][1] - p.x[a][1]];
        let mut geometry = Geometry::disk_2d(p.r[a], p.r[b], t);
        geometry.overlap = p.r[a] + p.r[b] - dx.hypot(dy);
        let state = api::create(&self.params, &geometry)?;
        self.push_raw(a as u32, b as u32, state);
        Ok(())
    }

    /// Append a bond with an existing state block (from a checkpoint or an export).
    pub fn push_raw(&mut self, a: u32, b: u32, state: [f64; STATE_LEN]) {
        self.i.push(a);
        self.j.push(b);
        self.states.push(state);
        self.du_n.push(0.0);
        self.du_s.push(0.0);
        self.contrib.push([0.0; 3]);
    }

    /// Law of these bonds.
    pub fn law(&self) -> LawKind {
        self.params.kind().expect("validated at creation")
    }

    /// The typed view of bond `k`'s state.
    pub fn state(&self, k: usize) -> &BondState {
        BondState::from_slice(&self.states[k])
    }
}

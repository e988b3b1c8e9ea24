//! The peak load of a bending run, read from its output rows as they come (section 3.3): for
//! the contact bond the load at the first failure of a crack-tip bond, the event of Eq. (18);
//! for the softening laws the largest value of the load's quasi-static envelope. With the peak,
//! the positions and bond states there, for the crack extent of Fig. 16.

use super::results::in_ligament;
use super::BendingRow;
use crate::model::Model;
use dembond::state::STATE_LEN;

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

/// Bond states and positions at one instant (for the picture at the peak).
#[derive(Clone, Debug, Default)]
pub struct Snapshot {
    /// Particle centres (m).
    pub x: Vec<[f64; 2]>,
    /// Bond state blocks.
    pub states: Vec<[f64; STATE_LEN]>,
}

/// The peak of the quasi-static branch so far. For the contact bond, the load before the first
/// bond of the ligament breaks: a break releases the bond's elastic energy, which rings through
/// the beam and loads the platen dynamically (the load doubles for a few hundred steps at an
/// unchanged elastic energy); this is the load at the first crack-tip failure, the event of
/// Eq. (18). Breaks elsewhere (at a punch edge) do not end the branch. A softening bond breaks
/// at (almost) zero force, and a linear softening beam goes on loading after its notch-tip bonds
/// have broken: its peak is the largest value of the [`QuasiStaticEnvelope`], and the platen
/// slows after the first break (`loading.slow_after_break`). Loads per unit thickness (N/m).
#[derive(Debug, Default)]
pub(super) struct Peak {
    /// Whether the law softens.
    softening: bool,
    envelope: QuasiStaticEnvelope,
    /// Whether a bond of the ligament band has broken, and at which step it first did.
    ligament_broken: bool,
    pub(super) break_step: Option<u64>,
    /// The peak (N/m), the platen deflection (m) and the CMOD (m) there.
    pub(super) load: f64,
    pub(super) deflection: f64,
    pub(super) cmod: f64,
    /// The largest load of the whole run, dynamic transients included (N/m).
    pub(super) max_load: f64,
    /// Positions and bond states at the peak.
    pub(super) snapshot: Snapshot,
}

impl Peak {
    /// Before the first row, for a law that softens or not.
    pub(super) fn new(softening: bool) -> Self {
        Peak {
            softening,
            ..Peak::default()
        }
    }

    /// Take the output row `r` of `model`, whose mean load is `load` (N/m); `mid` and `d` (m)
    /// place the ligament band.
    pub(super) fn observe(&mut self, model: &Model, r: &BendingRow, load: f64, mid: f64, d: f64) {
        self.max_load = self.max_load.max(load);
        if !self.ligament_broken && r.broken_bonds > 0 {
            self.ligament_broken = broken_in_ligament(model, mid, d);
            if self.ligament_broken {
                self.break_step = Some(model.step);
            }
        }
        let candidate = if self.softening {
            self.envelope.next(r.deflection_m, load, r.failed())
        } else if self.ligament_broken {
            f64::NEG_INFINITY
        } else {
            load
        };
        if candidate > self.load {
            self.load = candidate;
            self.deflection = r.deflection_m;
            self.cmod = r.cmod_m;
            self.snapshot = Snapshot {
                x: model.particles.x.clone(),
                states: model.bonds.states.clone(),
            };
        }
    }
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

//! Export of a model for other hosts (the C harness reads it): particles, bonds with their full
//! state blocks, the law parameters and the integration settings, every number as the 16-digit hex
//! of its IEEE-754 bits so that nothing is lost.
//!
//! ```text
//! dembond-model 1
//! params <law> <strength_unit> <kn> <ks> <tensile> <shear> <friction> <g_f>
//! tension <x of the mid-plane between the grips> <grip velocity>
//! model <dt> <damping> <n_particles> <n_bonds>
//! p <x> <y> <vx> <vy> <omega> <r> <mass> <inertia> <driven 0|1>     (n_particles lines)
//! b <i> <j> <state[0]> ... <state[15]>                              (n_bonds lines)
//! ```

use crate::model::{Fixity, Model};
use std::fmt::Write;
use std::path::Path;

fn hex(v: f64) -> String {
    format!("{:016x}", v.to_bits())
}

/// Write `model` to `path`, with the tension case's mid-plane `mid` (m) and grip `velocity` (m/s).
pub fn write(path: &Path, model: &Model, mid: f64, velocity: f64) -> std::io::Result<()> {
    let mut s = String::from("dembond-model 1\n");
    let q = &model.bonds.params;
    let _ = writeln!(
        s,
        "params {} {} {} {} {} {} {} {}",
        q.law,
        q.strength_unit,
        hex(q.kn),
        hex(q.ks),
        hex(q.tensile_strength),
        hex(q.shear_strength),
        hex(q.friction),
        hex(q.fracture_energy)
    );
    let _ = writeln!(s, "tension {} {}", hex(mid), hex(velocity));
    let p = &model.particles;
    let _ = writeln!(
        s,
        "model {} {} {} {}",
        hex(model.dt),
        hex(model.damping),
        p.len(),
        model.bonds.len()
    );
    for k in 0..p.len() {
        let _ = writeln!(
            s,
            "p {} {} {} {} {} {} {} {} {}",
            hex(p.x[k][0]),
            hex(p.x[k][1]),
            hex(p.v[k][0]),
            hex(p.v[k][1]),
            hex(p.omega[k]),
            hex(p.r[k]),
            hex(p.mass[k]),
            hex(p.inertia[k]),
            (p.fixity[k] == Fixity::Driven) as u8
        );
    }
    let b = &model.bonds;
    for k in 0..b.len() {
        let _ = write!(s, "b {} {}", b.i[k], b.j[k]);
        for v in &b.states[k] {
            let _ = write!(s, " {}", hex(*v));
        }
        s.push('\n');
    }
    crate::output::write_atomic(path, s.as_bytes())
}

//! Checkpoints: the full state of a run in a small binary file, so that a resumed run continues
//! bit-identically. Layout: magic, format version, then length-prefixed little-endian arrays, and
//! a trailing FNV-1a checksum of everything before it. Written to a temporary file and renamed, so
//! a crash never leaves a half-written checkpoint; a truncated or corrupt file is refused.
//!
//! The case's scalars and curve rows are typed records ([`CsvRow`]); the file holds them as
//! floats, the scalars as one array and the rows flattened after their length, so that a record
//! of other columns is refused rather than misread.

use crate::model::{Bonds, Energy, Fixity, Model, Particles};
use crate::output::CsvRow;
use dembond::api::LawParams;
use dembond::state::STATE_LEN;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The JSON form of [`LawParams`] in a checkpoint: serde's remote derive, field for field, so that
/// the root crate's plain-data type needs no serde (the library a host links has no dependency).
#[derive(Serialize, Deserialize)]
#[serde(remote = "LawParams")]
struct LawParamsDef {
    law: u32,
    strength_unit: u32,
    kn: f64,
    ks: f64,
    tensile_strength: f64,
    shear_strength: f64,
    friction: f64,
    fracture_energy: f64,
    newton_relative_tolerance: f64,
    newton_max_iterations: u32,
    inversion: u32,
}

/// A [`LawParams`] as the checkpoint writes and reads it.
#[derive(Serialize, Deserialize)]
struct ParamsWire(#[serde(with = "LawParamsDef")] LawParams);

const MAGIC: &[u8; 8] = b"DEMBCKP1";

/// Everything a run needs to continue: the scene, the model, the case's scalars `S` (peak
/// force, baselines, ...) and the curve rows `R` written so far.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint<S, R> {
    /// The scene text the run was started from (a resume must use the same scene).
    pub scene: String,
    /// The model.
    pub model: Model,
    /// Run-level scalars of the case.
    pub scalars: S,
    /// Curve rows written so far.
    pub rows: Vec<R>,
}

struct Writer(Vec<u8>);

impl Writer {
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64s(&mut self, v: impl ExactSizeIterator<Item = f64>) {
        self.u64(v.len() as u64);
        for x in v {
            self.0.extend_from_slice(&x.to_le_bytes());
        }
    }
    fn bytes(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.0.extend_from_slice(b);
    }
}

struct Reader<'a> {
    data: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.data.len());
        let end = end.ok_or("checkpoint is truncated")?;
        let s = &self.data[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn len(&mut self, max: usize) -> Result<usize, String> {
        let n = self.u64()? as usize;
        if n > max {
            return Err(format!("checkpoint array length {n} is implausible"));
        }
        Ok(n)
    }
    fn f64s(&mut self) -> Result<Vec<f64>, String> {
        let n = self.len((self.data.len() - self.at) / 8)?;
        let raw = self.take(n * 8)?;
        Ok(raw
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8")))
            .collect())
    }
    fn bytes(&mut self) -> Result<Vec<u8>, String> {
        let n = self.len(self.data.len() - self.at)?;
        Ok(self.take(n)?.to_vec())
    }
}

fn fnv1a(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ *b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

fn pairs(v: Vec<f64>) -> Result<Vec<[f64; 2]>, String> {
    if !v.len().is_multiple_of(2) {
        return Err("checkpoint: odd length of a 2D array".into());
    }
    Ok(v.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
}

impl<S: CsvRow, R: CsvRow> Checkpoint<S, R> {
    /// Serialize.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer(MAGIC.to_vec());
        w.bytes(self.scene.as_bytes());
        write_model(&mut w, &self.model);
        w.f64s(self.scalars.to_floats().into_iter());
        w.u64(R::COLUMNS.len() as u64);
        w.f64s(
            self.rows
                .iter()
                .flat_map(|r| r.to_floats())
                .collect::<Vec<_>>()
                .into_iter(),
        );
        let sum = fnv1a(&w.0);
        w.u64(sum);
        w.0
    }

    /// Deserialize, checking the magic, the lengths and the checksum.
    pub fn from_bytes(data: &[u8]) -> Result<Self, String> {
        if data.len() < MAGIC.len() + 8 || &data[..8] != MAGIC {
            return Err("not a dembond checkpoint (bad magic)".into());
        }
        let (body, tail) = data.split_at(data.len() - 8);
        if fnv1a(body) != u64::from_le_bytes(tail.try_into().expect("8")) {
            return Err("checkpoint checksum mismatch (truncated or corrupt)".into());
        }
        let mut r = Reader { data: body, at: 8 };
        let scene = String::from_utf8(r.bytes()?).map_err(|_| "checkpoint scene is not UTF-8")?;
        let model = read_model(&mut r)?;
        let scalars =
            S::from_floats(&r.f64s()?).ok_or("checkpoint scalars have the wrong length")?;
        let row_len = r.u64()?;
        let flat = r.f64s()?;
        if row_len != R::COLUMNS.len() as u64 || !flat.len().is_multiple_of(R::COLUMNS.len()) {
            return Err(format!(
                "checkpoint rows have {row_len} values, this case's have {}",
                R::COLUMNS.len()
            ));
        }
        let rows = flat
            .chunks_exact(R::COLUMNS.len())
            .map(|c| R::from_floats(c).expect("the row length was checked"))
            .collect();
        Ok(Checkpoint {
            scene,
            model,
            scalars,
            rows,
        })
    }

    /// Write atomically (temporary file, then rename).
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        crate::output::write_atomic(path, &self.to_bytes())
    }

    /// Read and check.
    pub fn read(path: &Path) -> Result<Self, String> {
        let data = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Self::from_bytes(&data).map_err(|e| format!("{}: {e}", path.display()))
    }
}

/// The model: time step, damping, step and energies, the particles, then the bonds and their
/// shared parameters.
fn write_model(w: &mut Writer, m: &Model) {
    let p = &m.particles;
    w.f64s(
        [
            m.dt,
            m.damping,
            m.step as f64,
            m.energy.external_work,
            m.energy.damping_work,
        ]
        .into_iter(),
    );
    w.f64s(
        p.x.iter()
            .flatten()
            .copied()
            .collect::<Vec<_>>()
            .into_iter(),
    );
    w.f64s(
        p.v.iter()
            .flatten()
            .copied()
            .collect::<Vec<_>>()
            .into_iter(),
    );
    w.f64s(p.omega.iter().copied());
    w.f64s(p.theta.iter().copied());
    w.f64s(p.r.iter().copied());
    w.f64s(p.mass.iter().copied());
    w.f64s(p.inertia.iter().copied());
    w.f64s(p.fixity.iter().map(|f| *f as u8 as f64));
    w.f64s(
        m.driven_force_prev()
            .iter()
            .flatten()
            .copied()
            .collect::<Vec<_>>()
            .into_iter(),
    );
    let b = &m.bonds;
    w.f64s(b.i.iter().map(|&i| i as f64));
    w.f64s(b.j.iter().map(|&j| j as f64));
    w.f64s(
        b.states
            .iter()
            .flatten()
            .copied()
            .collect::<Vec<_>>()
            .into_iter(),
    );
    // JSON is exact here: serde_json writes floats that round-trip.
    let params = serde_json::to_vec(&ParamsWire(b.params)).expect("params serialize");
    w.bytes(&params);
}

/// The model that [`write_model`] wrote.
fn read_model(r: &mut Reader) -> Result<Model, String> {
    let head = r.f64s()?;
    if head.len() != 5 {
        return Err("checkpoint header has the wrong length".into());
    }
    let x = pairs(r.f64s()?)?;
    let v = pairs(r.f64s()?)?;
    let (omega, theta, radius, mass, inertia) =
        (r.f64s()?, r.f64s()?, r.f64s()?, r.f64s()?, r.f64s()?);
    let fixity = r
        .f64s()?
        .into_iter()
        .map(|f| Fixity::from_code(f).ok_or_else(|| format!("checkpoint: unknown fixity code {f}")))
        .collect::<Result<Vec<_>, _>>()?;
    let driven_prev = pairs(r.f64s()?)?;
    let bi: Vec<u32> = r.f64s()?.into_iter().map(|v| v as u32).collect();
    let bj: Vec<u32> = r.f64s()?.into_iter().map(|v| v as u32).collect();
    let flat = r.f64s()?;
    let ParamsWire(params) =
        serde_json::from_slice(&r.bytes()?).map_err(|e| format!("checkpoint params: {e}"))?;
    let n = x.len();
    let consistent = [
        v.len(),
        omega.len(),
        theta.len(),
        radius.len(),
        mass.len(),
        inertia.len(),
        driven_prev.len(),
    ]
    .iter()
    .all(|&l| l == n)
        && bi.len() == bj.len()
        && flat.len() == bi.len() * STATE_LEN
        && bi.iter().chain(&bj).all(|&q| (q as usize) < n);
    if !consistent {
        return Err("checkpoint arrays have inconsistent lengths".into());
    }
    let particles = Particles {
        x,
        v,
        omega,
        theta,
        r: radius,
        mass,
        inertia,
        force: vec![[0.0; 2]; n],
        torque: vec![0.0; n],
        fixity,
    };
    let mut bonds = Bonds::new(params);
    for (k, (&a, &b)) in bi.iter().zip(&bj).enumerate() {
        let mut s = [0.0; STATE_LEN];
        s.copy_from_slice(&flat[k * STATE_LEN..(k + 1) * STATE_LEN]);
        bonds.push_raw(a, b, s);
    }
    let mut model = Model::new(particles, bonds, head[0], head[1]);
    model.step = head[2] as u64;
    model.energy = Energy {
        external_work: head[3],
        damping_work: head[4],
    };
    model.set_driven_force_prev(driven_prev);
    Ok(model)
}

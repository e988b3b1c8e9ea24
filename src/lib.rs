//! # dembond
//!
//! Bond (contact) laws for the discrete element method, made to be linked into C/C++ DEM codes
//! through a stable C ABI (`include/dembond.h`). Reference: T. Wang, H.-Z. Liu et al.,
//! *Improvement of size effect simulation based on an energy-balanced exponential softening bond
//! model and fracture energy regularization* (equation numbers in the docs are that paper's).
//!
//! Layers, each knowing only the one below:
//! - [`laws`]: the physics, pure functions over a caller-owned [`state::BondState`];
//! - [`api`]: the Rust face of the ABI (plain-data parameters, validation, status codes);
//! - [`ffi`]: the C ABI, a thin guarded layer over [`api`].
//!
//! The bundled 2D DEM engine (`crates/engine`) and the `dembond` command with the paper's cases
//! (`crates/cli`) are members of this workspace that use this crate's public API.
//!
//! Conventions, stated once: SI units everywhere; the normal force and the normal displacement
//! count **compression positive** (Eq. (7)); α is the angle of the resultant force from the
//! tensile normal; in 2D the bond area is 2R̄t with the out-of-plane thickness t (t = 1 m gives the
//! paper's per-unit-thickness stiffnesses, strengths and energies).

pub mod api;
pub mod ffi;
pub mod laws;
pub mod state;

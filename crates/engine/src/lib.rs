//! # dembond-engine
//!
//! The minimal 2D DEM engine bundled with dembond: bonded disks in the plane, PFC-like explicit
//! integration, and the paper's specimens. It uses the bond laws only through the root crate's
//! public face [`dembond::api`], as a host code does.
//!
//! - [`scene`]: every parameter of a case, from a TOML file;
//! - [`packing`]: Potyondy–Cundall specimen generation and the neighbour grid;
//! - [`model`]: particles, bonds, the central-difference cycle with local damping, energies;
//! - [`tension`]: the uniaxial tension specimen (section 3.2);
//! - [`bending`]: the notched three-point-bending beam (sections 3.3–4);
//! - [`calibration`]: uniaxial compression and Brazilian tests (section 4.1);
//! - [`lattice`]: the hexagonal side-by-side speed scene;
//! - [`fracture`]: the fracture-mechanics formulas that read the bending results;
//! - [`checkpoint`], [`export`], [`output`]: restart files, model export, CSV and atomic writes.

pub mod bending;
pub mod calibration;
pub mod checkpoint;
pub mod export;
pub mod fracture;
pub mod lattice;
pub mod model;
pub mod output;
pub mod packing;
pub mod scene;
pub mod tension;

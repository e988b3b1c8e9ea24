//! A minimal bundled 2D DEM driver: bonded disks in the plane, PFC-like explicit integration, and
//! the paper's cases. It uses the bond laws only through [`crate::api`], as a host code does.
//!
//! - [`scene`]: every parameter of a case, from a TOML file;
//! - [`packing`]: Potyondy–Cundall specimen generation and the neighbour grid;
//! - [`model`]: particles, bonds, the central-difference cycle with local damping, energies;
//! - [`tension`]: the uniaxial tension case (section 3.2);
//! - [`bending`]: the notched three-point-bending beam (sections 3.3–4);
//! - [`calibration`]: uniaxial compression and Brazilian tests (section 4.1);
//! - [`lattice`]: the hexagonal side-by-side speed scene;
//! - [`paper`]: the studies of sections 3.3–4, spread over the cores, and their reports;
//! - [`study`]: accuracy against cost (Pareto charts) of the driver's and the laws' settings;
//! - [`checkpoint`], [`export`], [`output`]: restart files, model export, charts.

pub mod bending;
pub mod calibration;
pub mod checkpoint;
pub mod export;
pub mod lattice;
pub mod model;
pub mod output;
pub mod packing;
pub mod paper;
pub mod scene;
pub mod study;
pub mod tension;

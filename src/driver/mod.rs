//! A minimal bundled 2D DEM driver: bonded disks in the plane, PFC-like explicit integration, and
//! the paper's cases. It uses the bond laws only through [`crate::api`], as a host code does.
//!
//! - [`scene`](crate::driver::scene): every parameter of a case, from a TOML file;
//! - [`packing`](crate::driver::packing): Potyondy–Cundall specimen generation and the neighbour grid;
//! - [`model`](crate::driver::model): particles, bonds, the central-difference cycle with local damping, energies;
//! - [`tension`](crate::driver::tension): the uniaxial tension case (section 3.2);
//! - [`bending`](crate::driver::bending): the notched three-point-bending beam (sections 3.3–4);
//! - [`calibration`](crate::driver::calibration): uniaxial compression and Brazilian tests (section 4.1);
//! - [`lattice`](crate::driver::lattice): the hexagonal side-by-side speed scene;
//! - [`paper`](crate::driver::paper): the studies of sections 3.3–4, spread over the cores, and their reports;
//! - [`study`](crate::driver::study): accuracy against cost (Pareto charts) of the driver's and the laws' settings;
//! - [`report`](crate::driver::report): the one report that gathers every result of a folder;
//! - [`checkpoint`](crate::driver::checkpoint), [`export`](crate::driver::export), [`output`](crate::driver::output): restart files, model export, charts.

pub mod bending;
pub mod calibration;
pub mod checkpoint;
pub mod export;
pub mod lattice;
pub mod model;
pub mod output;
pub mod packing;
pub mod paper;
pub mod report;
pub mod scene;
pub mod study;
pub mod tension;

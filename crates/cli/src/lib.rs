//! # dembond-cli
//!
//! The `dembond` command's library: the paper's cases (the single contact of section 3.1, the
//! uniaxial tension of 3.2, the bending studies of 3.3–4 and the calibration of 4.1), the
//! accuracy-against-cost studies, the report that gathers them, and their charts. The specimens
//! and the DEM cycle are [`dembond_engine`]'s; the laws are [`dembond`]'s.

pub mod bending_output;
pub mod contact;
pub mod output;
pub mod paper;
pub mod plot;
pub mod progress;
pub mod report;
pub mod study;
pub mod tension;

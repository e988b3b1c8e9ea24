//! The workspace's shared test helpers (`tests/common/mod.rs` at the root).
#![allow(dead_code, unused_imports)]

#[path = "../../../../tests/common/mod.rs"]
mod shared;

pub use shared::*;

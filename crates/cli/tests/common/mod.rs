//! The workspace's shared test helpers (`tests/common/mod.rs` at the root).
#![allow(dead_code, unused_imports)]

#[path = "../../../../tests/common/mod.rs"]
mod shared;

pub use shared::*;

/// The number `key` of a run's `summary.json` value; panics, naming the key, where there is none.
pub fn num(s: &serde_json::Value, key: &str) -> f64 {
    s[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} in summary"))
}

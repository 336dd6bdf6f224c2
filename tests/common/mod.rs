#![allow(dead_code)]
//! Helpers shared by the integration tests.

use remous::case::{Case, Overrides};
use std::path::{Path, PathBuf};

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn case_path(name: &str) -> PathBuf {
    root().join("cases").join(format!("{name}.toml"))
}

pub fn load(name: &str, ov: Overrides) -> Case {
    Case::load(&case_path(name), &ov).unwrap_or_else(|e| panic!("{e}"))
}

pub fn load_path(p: &Path) -> Case {
    Case::load(p, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"))
}

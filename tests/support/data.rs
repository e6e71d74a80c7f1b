//! The repository's `data/` folder (tyres, roads, tracks; provenance and licences in
//! data/README.md). Tests read it from the checkout, never from outside the repository, and a
//! missing file fails the test: it never skips.
#![allow(dead_code)]

use std::path::PathBuf;

/// `data/<relative>` of the repository (a file or a folder); panics naming it when absent.
pub fn data_path(relative: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join(relative);
    assert!(
        path.exists(),
        "{} is missing: the repository's data/ folder is incomplete (see data/README.md)",
        path.display()
    );
    path
}

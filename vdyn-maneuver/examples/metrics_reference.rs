//! Writes `docs/metrics.md` (the unit of every number of the metrics JSON) from
//! `vdyn_maneuver::units`, which its test checks is fresh:
//! `cargo run --release -p vdyn-maneuver --example metrics_reference`.

use std::path::Path;

use vdyn_maneuver::units;

fn main() -> std::io::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    std::fs::write(root.join(units::MARKDOWN_PATH), units::markdown())?;
    println!("wrote {}", units::MARKDOWN_PATH);
    Ok(())
}

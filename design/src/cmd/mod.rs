//! The subcommands: each reads parameters, runs one analysis and writes its files.

pub mod ceiling;
pub mod cycle;
pub mod drive;
pub mod optimize;
pub mod simulate;
pub mod sweep;
pub mod trim;

use std::path::Path;

/// Creates the output folder.
pub fn ensure_dir(out: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(out)
        .map_err(|e| anyhow::anyhow!("creating output folder {}: {e}", out.display()))
}

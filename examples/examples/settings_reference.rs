//! Writes the reference of every coordinator setting (`SETTINGS.md`) and the JSON Schema
//! of a settings file (`coordinator-settings.schema.json`) into `--out` (default `docs`),
//! both generated from the settings types; `push-coordinator/tests/settings_reference.rs`
//! checks the committed files against them.
//!
//! `cargo run -p push-examples --example settings_reference -- --out docs`

use clap::Parser;
use std::path::PathBuf;

/// Writes the settings reference and schema.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    /// Folder to write the two files into.
    #[arg(long, default_value = "docs")]
    out: PathBuf,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cli = Cli::parse();
    std::fs::create_dir_all(&cli.out)?;
    let reference = cli.out.join("SETTINGS.md");
    let schema = cli.out.join("coordinator-settings.schema.json");
    std::fs::write(&reference, push_coordinator::settings_reference())?;
    std::fs::write(&schema, push_coordinator::settings_schema())?;
    println!("wrote {} and {}", reference.display(), schema.display());
    Ok(())
}

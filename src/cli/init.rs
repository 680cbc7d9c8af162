//! `sphdem init`: write a built-in example case.

use super::Failure;
use clap::Args;
use sphdem::examples;
use std::path::PathBuf;

#[derive(Args)]
pub struct InitArgs {
    /// Example name (see --list).
    example: Option<String>,
    /// Folder to write it into (default: current folder).
    dir: Option<PathBuf>,
    /// List the examples with a line on each, and write nothing.
    #[arg(long)]
    list: bool,
}

pub fn init(a: InitArgs) -> Result<(), Failure> {
    let InitArgs { example, dir, list } = a;
    if list || example.is_none() {
        for (name, about, _) in examples::EXAMPLES {
            println!("{name:16} {about}");
        }
        return Ok(());
    }
    let name = example.expect("checked above");
    let text = examples::find(&name).ok_or_else(|| {
        let names: Vec<_> = examples::EXAMPLES.iter().map(|e| e.0).collect();
        Failure::BadInput(format!(
            "unknown example `{name}` (examples: {})",
            names.join(", ")
        ))
    })?;
    let dir = dir.unwrap_or_else(|| PathBuf::from("."));
    std::fs::create_dir_all(&dir).map_err(|e| Failure::Other(format!("{}: {e}", dir.display())))?;
    let path = dir.join(format!("{name}.toml"));
    sphdem::io::write_atomic(&path, |w| std::io::Write::write_all(w, text.as_bytes()))
        .map_err(|e| Failure::Other(e.to_string()))?;
    println!("{}", path.display());
    Ok(())
}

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
    /// Overwrite a case file of that name that differs from the example
    /// (an edited copy).
    #[arg(long)]
    force: bool,
}

pub fn init(a: InitArgs) -> Result<(), Failure> {
    let InitArgs {
        example,
        dir,
        list,
        force,
    } = a;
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
    if path.is_dir() {
        return Err(Failure::BadInput(format!(
            "{}: is a folder; choose another DIR",
            path.display()
        )));
    }
    if !force && std::fs::read(&path).is_ok_and(|old| old != text.as_bytes()) {
        return Err(Failure::BadInput(format!(
            "{}: exists and differs from the example (edited?); pass --force to overwrite it",
            path.display()
        )));
    }
    sphdem::io::write_atomic(&path, |w| std::io::Write::write_all(w, text.as_bytes()))
        .map_err(|e| Failure::Other(e.to_string()))?;
    println!("{}", path.display());
    Ok(())
}

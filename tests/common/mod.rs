#![allow(dead_code)]
pub mod vtu;
use sphdem::config::{self, Case, Override};

/// A built-in example with overrides applied.
pub fn example(name: &str, sets: &[&str]) -> Case {
    let text = sphdem::examples::find(name).expect("example exists");
    let overrides: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    config::parse(name, text, &overrides).unwrap()
}

pub fn case(text: &str) -> Case {
    config::parse("test.toml", text, &[]).unwrap()
}

#![allow(dead_code)]
pub mod vtu;
use sphdem::case::{self, Case, Override};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A built-in example with overrides applied.
pub fn example(name: &str, sets: &[&str]) -> Case {
    let text = sphdem::examples::find(name).expect("example exists");
    let overrides: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    case::parse(name, text, &overrides).unwrap()
}

pub fn case(text: &str) -> Case {
    case::parse("test.toml", text, &[]).unwrap()
}

/// Runs the sphdem binary in `dir`.
pub fn sphdem(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sphdem"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// An empty folder of its own for a test.
pub fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphdem-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Water in a small open box under a three-nozzle gas jet: DEM contact
/// sub-steps, buoyancy and seeding with its random spread all in play.
/// `simulation` holds the [simulation] keys besides the scheme.
pub fn jet_case(scheme: &str, simulation: &str) -> String {
    format!(
        r#"
[simulation]
scheme = "{scheme}"
{simulation}
[kernel]
h = 0.0375
[domain]
min = [-0.09, -0.09, 0.0]
max = [0.09, 0.09, 0.3]
[[phase]]
name = "water"
kind = "liquid"
rest_density = 998.0
spacing = 0.015
sound_speed = 15.0
viscosity = 1.0e-3
[[phase]]
name = "gas"
kind = "gas"
rest_density = 10.0
spacing = 0.015
eos = "ideal-gas"
stiffness = 400.0
[dem]
stiffness = 5.0e4
damping = 2.0
[[fill]]
phase = "water"
height = 0.06
[boundary]
shape = "box"
min = [-0.09, -0.09, 0.0]
max = [0.09, 0.09, 0.3]
open_top = true
[[lance]]
phase = "gas"
height = 0.03
nozzles = 3
nozzle_circle_radius = 0.02
nozzle_diameter = 0.015
speed = 15.0
speed_spread = 2.0
"#
    )
}

/// A full drum of glycerol (1260 kg/m^3, 1.41 Pa s; Segur & Oberstar 1951)
/// of radius 0.05 m, periodic along its y axis, turning at 1 rev/s from
/// t = 0 (`tests/drum.rs`'s spin-up).
pub const DRUM: &str = r#"
[simulation]
scheme = "wcsph"
end_time = 1.0
output_interval = 0.1
dt = "auto"
cfl = 0.25
clamp_negative_pressure = false
gravity = [0.0, 0.0, 0.0]
[kernel]
h = 0.01
[domain]
min = [-0.06, -0.015, -0.06]
max = [0.06, 0.015, 0.06]
periodic = ["y"]
[[phase]]
name = "glycerol"
kind = "liquid"
rest_density = 1260.0
spacing = 0.004
eos = "tait"
sound_speed = 5.0
viscosity = 1.41
[[fill]]
phase = "glycerol"
height = 1.0
[boundary]
shape = "drum"
spacing = 0.002
[boundary.drum]
centre = [0.0, 0.0, 0.0]
axis = "y"
radius = 0.05
length = 0.03
end_caps = false
angular_velocity = 6.283185307179586
"#;

/// Every file of the run folder `one` (one process) against the run folder
/// `many` (several ranks), but the checkpoints: byte for byte, except that
/// a VTU snapshot over several ranks is a `.pvtu` of pieces holding the
/// same particles with the same bits, which its `.pvd` names (one rank
/// writes one process's files). Returns the files compared.
pub fn same_run_files(one: &Path, many: &Path) -> Result<usize, String> {
    let mut files = 0;
    for entry in std::fs::read_dir(one).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let other = many.join(&name);
        let in_vtu = one.file_name().is_some_and(|d| d == "vtu");
        if path.is_dir() {
            files += same_run_files(&path, &other)?;
        } else if name.starts_with("checkpoint") {
            continue;
        } else if in_vtu && name.ends_with(".vtu") && !other.exists() {
            vtu::pieces_hold(&other.with_extension("pvtu"), &path)?;
            files += 1;
        } else {
            let (x, y) = (std::fs::read(&path).unwrap(), std::fs::read(&other));
            let y = match (in_vtu && name.ends_with(".pvd"), y) {
                (true, Ok(y)) => Ok(String::from_utf8(y)
                    .unwrap()
                    .replace(".pvtu", ".vtu")
                    .into_bytes()),
                (_, y) => y,
            };
            if y.as_ref().ok() != Some(&x) {
                return Err(format!("{} differs or is missing", other.display()));
            }
            files += 1;
        }
    }
    Ok(files)
}

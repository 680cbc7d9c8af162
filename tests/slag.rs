//! A slag layer (issue 15, item 6): a second liquid over the steel, summed
//! with it by SPH and meeting the gas above by DEM contact, as the
//! interaction table's SPH-DEM coupling puts it. At rest the two liquids
//! stay in their layers.

mod common;
use sphdem::simulation::Simulation;

const SPACING: f64 = 0.01;
/// The steel's top face and the slag's (m).
const INTERFACE: f64 = 0.12;
const SLAG_TOP: f64 = 0.16;

/// A column periodic across (8 x 8 particles), closed at the bottom and top:
/// 0.12 m of liquid steel (7000 kg/m^3, 6.5 mPa s), 0.04 m of slag (3000
/// kg/m^3, 0.1 Pa s, a basic converter slag's order: Mills & Keene 1987),
/// and oxygen over it starting one contact distance up. Sound speeds 20 m/s
/// (over 10 sqrt(2 g H)).
fn column(end: f64) -> String {
    format!(
        r#"
[simulation]
scheme = "wcsph"
coupling = "sph-dem"
end_time = {end}
output_interval = 0.1
dt = "auto"
cfl = 0.25
gravity = [0.0, 0.0, -9.81]
[kernel]
h = 0.025
[domain]
min = [-0.04, -0.04, 0.0]
max = [0.04, 0.04, 0.3]
periodic = ["x", "y"]
[[phase]]
name = "steel"
kind = "liquid"
rest_density = 7000.0
spacing = {SPACING}
eos = "tait"
sound_speed = 20.0
viscosity = 6.5e-3
[[phase]]
name = "slag"
kind = "liquid"
rest_density = 3000.0
spacing = {SPACING}
eos = "tait"
sound_speed = 20.0
viscosity = 0.1
[[phase]]
name = "oxygen"
kind = "gas"
rest_density = 1.3
spacing = {SPACING}
eos = "ideal-gas"
stiffness = 400.0
viscosity = 2.0e-5
[dem]
stiffness = 5.0e4
damping = 2.0
friction = 0.5
[[block]]
phase = "steel"
min = [-0.04, -0.04, 0.0]
max = [0.04, 0.04, {INTERFACE}]
[[block]]
phase = "slag"
min = [-0.04, -0.04, {INTERFACE}]
max = [0.04, 0.04, {SLAG_TOP}]
[[block]]
phase = "oxygen"
min = [-0.04, -0.04, 0.1625]
max = [0.04, 0.04, 0.2425]
[boundary]
shape = "box"
min = [-0.04, -0.04, 0.0]
max = [0.04, 0.04, 0.3]
spacing = 0.005
"#
    )
}

#[test]
fn a_slag_layer_over_steel_stays_in_place_at_rest() {
    let mut sim = Simulation::new(common::case(&column(1.0)));
    let counts: Vec<usize> = sim.state.fluid.iter().map(|f| f.len()).collect();
    let calm = (2.0 * 9.81 * SPACING).sqrt();
    let (mut fastest, mut crossed) = (0.0f64, (0, 0));
    while sim.state.time < 1.0 - 1e-9 {
        sim.step().unwrap();
        for a in 0..2 {
            let f = &sim.state.fluid[a];
            for i in 0..f.len() {
                let v = f.vel.get(i);
                fastest = fastest.max((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt());
            }
        }
        let [steel, slag] = [0, 1].map(|a| &sim.state.fluid[a].pos.z);
        // More than a spacing across the interface.
        crossed.0 = crossed
            .0
            .max(steel.iter().filter(|&&z| z > INTERFACE + SPACING).count());
        crossed.1 = crossed
            .1
            .max(slag.iter().filter(|&&z| z < INTERFACE - SPACING).count());
    }
    let now: Vec<usize> = sim.state.fluid.iter().map(|f| f.len()).collect();
    println!(
        "after 1 s: largest liquid speed {fastest:.3} m/s (calm below {calm:.3}), steel above the interface {}, slag below it {}",
        crossed.0, crossed.1
    );
    assert_eq!(now, counts, "nothing lost");
    assert_eq!(crossed, (0, 0), "the layers stay apart");
    assert!(fastest < calm, "at rest: {fastest} m/s");
}

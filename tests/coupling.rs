//! The SPH-DEM interface: contact mechanics, buoyancy, and pure SPH against
//! SPH-DEM at the steel-oxygen density ratio.

mod common;
use sphdem::simulation::Simulation;

// The head-on steel-oxygen pair (momentum, restitution against dem.damping)
// is a validation case: tests/validate.rs, sphdem::validate::cases::head_on_pair.

/// A steel layer at rest on a floor (periodic sideways), the thesis'
/// steel and oxygen; `extra` adds the oxygen.
fn bath_case(scheme: &str, coupling: &str, extra: &str) -> String {
    let steel_eos = if scheme == "thesis" {
        "eos = \"ideal-gas\"\nstiffness = 12.0\nviscosity = 28.0"
    } else {
        "eos = \"tait\"\nsound_speed = 15.0\nviscosity = 1.0"
    };
    format!(
        r#"
[simulation]
scheme = "{scheme}"
coupling = "{coupling}"
end_time = 1.0
output_interval = 1.0
dt = {dt}
[kernel]
h = 0.05
[domain]
min = [0.0, 0.0, 0.0]
max = [0.21, 0.21, 0.6]
periodic = ["x", "y"]
[[phase]]
name = "steel"
kind = "liquid"
rest_density = 7050.0
spacing = 0.0175
mass = 0.038
{steel_eos}
[[phase]]
name = "oxygen"
kind = "gas"
rest_density = 10.0
spacing = 0.0336
mass = 0.00038
eos = "ideal-gas"
stiffness = 12.0
viscosity = 1.0
[[block]]
phase = "steel"
min = [0.0, 0.0, 0.0]
max = [0.21, 0.21, 0.105]
[boundary]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [0.21, 0.21, 0.6]
open_top = true
{extra}
"#,
        dt = if scheme == "thesis" {
            "5.0e-4"
        } else {
            "\"auto\""
        }
    )
}

/// Highest steel particle centre (the top layer).
fn steel_top(sim: &Simulation) -> f64 {
    sim.state.fluid[0]
        .pos
        .z
        .iter()
        .cloned()
        .fold(f64::MIN, f64::max)
}

#[test]
fn a_gas_particle_fired_at_the_bath_does_not_pass_through() {
    for scheme in ["wcsph", "thesis"] {
        let one = r#"
[[block]]
phase = "oxygen"
min = [0.0882, 0.0882, 0.1882]
max = [0.1218, 0.1218, 0.2218]
velocity = [0.0, 0.0, -7.0]
"#;
        let mut sim = Simulation::new(common::case(&bath_case(scheme, "sph-dem", one)));
        assert_eq!(sim.state.fluid[1].len(), 1);
        let top0 = steel_top(&sim);
        let mut lowest = f64::INFINITY;
        while sim.state.time < 0.05 {
            sim.step().unwrap();
            lowest = lowest.min(sim.state.fluid[1].pos.z[0]);
        }
        println!(
            "{scheme}: steel top {top0:.4} m, lowest oxygen {lowest:.4} m, final vz {:.3} m/s",
            sim.state.fluid[1].vel.z[0]
        );
        assert!(
            lowest > top0,
            "{scheme}: the oxygen particle entered the steel"
        );
        assert_eq!(sim.state.fluid[1].len(), 1);
    }
}

/// Oxygen fired down onto steel as a 3 x 3 x 4 block at 7 m/s, the thesis'
/// thesis scheme: with pure SPH the oxygen passes into the steel or the run
/// blows up (thesis chapter 4); with SPH-DEM it stays above the surface.
#[test]
fn pure_sph_lets_oxygen_into_steel_where_sph_dem_does_not() {
    let jet = r#"
[[block]]
phase = "oxygen"
min = [0.0546, 0.0546, 0.15]
max = [0.1554, 0.1554, 0.2844]
velocity = [0.0, 0.0, -7.0]
"#;
    let mut inside = Vec::new();
    for coupling in ["sph-dem", "pure-sph"] {
        let mut sim = Simulation::new(common::case(&bath_case("thesis", coupling, jet)));
        let n = sim.state.fluid[1].len();
        assert_eq!(n, 36);
        let top0 = steel_top(&sim);
        let mut worst: f64 = 0.0;
        let mut blew_up = false;
        while sim.state.time < 0.08 {
            if sim.step().is_err() {
                blew_up = true;
                break;
            }
            // Oxygen deeper than one steel spacing under the surface.
            let below = sim.state.fluid[1]
                .pos
                .z
                .iter()
                .filter(|&&z| z < top0 - 0.0175)
                .count();
            worst = worst.max(below as f64 / n as f64);
        }
        println!(
            "{coupling}: max fraction of oxygen inside the steel {:.1} %, blew up: {blew_up}, deleted {}",
            100.0 * worst,
            sim.state.deleted[1]
        );
        inside.push((worst, blew_up || sim.state.deleted[1] > 0));
    }
    assert!(
        inside[0].0 < 0.05 && !inside[0].1,
        "SPH-DEM keeps the oxygen out"
    );
    assert!(
        inside[1].0 > 0.2 || inside[1].1,
        "pure SPH lets the oxygen in"
    );
}

/// A 4 x 4 cm air pocket (2D: periodic across y) released near the bottom
/// of a 12 cm water column rises to the surface with buoyancy (thesis
/// 5.2.5), and barely moves in the same time without it (DEM contact
/// alone). The gas must be stiff against the load: rho_g k = 4800 Pa over
/// a hydrostatic 800 Pa (with k = 400 the pocket is crushed and creeps up).
#[test]
fn a_gas_pocket_rises_through_a_water_column() {
    let dir = std::env::temp_dir().join(format!("sphdem-pocket-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let dx = 0.01;
    let mut water = String::from("x,y,z\n");
    for k in 0..12 {
        for j in 0..8 {
            for i in 0..12 {
                let p = [
                    (i as f64 + 0.5) * dx,
                    (j as f64 + 0.5) * dx,
                    (k as f64 + 0.5) * dx,
                ];
                let in_pocket = (0.04..0.08).contains(&p[0]) && (0.02..0.06).contains(&p[2]);
                if !in_pocket {
                    water.push_str(&format!("{},{},{}\n", p[0], p[1], p[2]));
                }
            }
        }
    }
    std::fs::write(dir.join("water.csv"), water).unwrap();
    let text = |buoyancy: bool| {
        format!(
            r#"
[simulation]
end_time = 1.0
output_interval = 1.0
artificial_viscosity = 0.05
[kernel]
h = 0.025
[domain]
min = [0.0, 0.0, 0.0]
max = [0.12, 0.08, 0.3]
periodic = ["y"]
[[phase]]
name = "water"
kind = "liquid"
rest_density = 1000.0
spacing = 0.01
sound_speed = 20.0
viscosity = 1.0e-3
[[phase]]
name = "air"
kind = "gas"
rest_density = 1.2
spacing = 0.02
eos = "ideal-gas"
stiffness = 4000.0
viscosity = 1.8e-5
[dem]
stiffness = 6600.0
damping = 0.1
friction = 0.0
buoyancy = {buoyancy}
[[initial]]
phase = "water"
file = "water.csv"
[[block]]
phase = "air"
min = [0.04, 0.0, 0.02]
max = [0.08, 0.08, 0.06]
[boundary]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [0.12, 0.08, 0.3]
open_top = true
"#
        )
    };
    let surface = 0.12;
    let mut risen = Vec::new();
    let mut until = 1.0;
    for buoyancy in [true, false] {
        let case = sphdem::case::parse(
            dir.join("pocket.toml").to_str().unwrap(),
            &text(buoyancy),
            &[],
        )
        .unwrap();
        let mut sim = Simulation::new(case);
        assert_eq!(
            (sim.state.fluid[0].len(), sim.state.fluid[1].len()),
            (1024, 16)
        );
        let mean_z = |sim: &Simulation| {
            let z = &sim.state.fluid[1].pos.z;
            z.iter().sum::<f64>() / z.len() as f64
        };
        let z0 = mean_z(&sim);
        // Arrived: the pocket's centre within one gas spacing of the surface.
        let arrived = surface - 0.02;
        while sim.state.time < until && mean_z(&sim) < arrived {
            sim.step().unwrap();
        }
        until = sim.state.time;
        println!(
            "buoyancy {buoyancy}: mean air height {z0:.3} m -> {:.3} m at t = {:.3} s (surface {surface} m), air deleted {}",
            mean_z(&sim),
            sim.state.time,
            sim.state.deleted[1]
        );
        assert_eq!(sim.state.deleted[1], 0, "no air particle leaks");
        risen.push((mean_z(&sim) - z0) / (arrived - z0));
    }
    std::fs::remove_dir_all(&dir).ok();
    assert!(
        risen[0] >= 1.0,
        "with buoyancy the pocket reaches the surface"
    );
    assert!(
        risen[1] < 0.5,
        "without it, DEM contact alone does not lift it"
    );
}

/// Gas rebounding from the bath at jet speed meets the walls: it must not
/// cross them (its own pressure scale rho c^2 is a few hundred Pa).
#[test]
fn gas_at_jet_speed_does_not_cross_a_wall() {
    for v in [10.0, 20.0, 30.0] {
        let text = format!(
            r#"
[simulation]
end_time = 1.0
output_interval = 1.0
cfl = 0.25
gravity = [0.0, 0.0, 0.0]
[kernel]
h = 0.0625
[domain]
min = [-0.5, -0.5, -0.5]
max = [0.5, 0.5, 0.5]
[[phase]]
name = "water"
kind = "liquid"
rest_density = 998.0
spacing = 0.025
sound_speed = 25.0
[[phase]]
name = "air"
kind = "gas"
rest_density = 1.2
spacing = 0.05
eos = "ideal-gas"
stiffness = 400.0
[[block]]
phase = "air"
min = [0.0, -0.025, -0.025]
max = [0.05, 0.025, 0.025]
velocity = [{v}, 0.0, 0.0]
[boundary]
shape = "box"
min = [-0.3, -0.3, -0.3]
max = [0.3, 0.3, 0.3]
spacing = 0.0125
# A lance at 20 m/s that never blows: the walls are sized for its jet.
[[lance]]
phase = "air"
tip_z = 0.2
nozzles = 1
nozzle_circle_radius = 0.0
nozzle_diameter = 0.05
speed = 20.0
speed_spread = 2.5
start_time = 100.0
"#
        );
        let mut sim = Simulation::new(common::case(&text));
        let mut deepest: f64 = 0.0;
        while sim.state.time < 0.03 && sim.state.fluid[1].len() == 1 {
            sim.step().unwrap();
            if let Some(&x) = sim.state.fluid[1].pos.x.first() {
                deepest = deepest.max(x);
            }
        }
        println!("air at {v} m/s: deepest x {deepest:.4} m (wall face 0.3 m)");
        assert_eq!(sim.state.leaked[1], 0, "{v} m/s: crossed the wall");
        assert!(sim.state.fluid[1].vel.x[0] < 0.0, "{v} m/s: rebounds");
    }
}

/// Thesis 5.3: any number of fluids. A slag layer sums SPH with the steel
/// (both liquids) and meets the oxygen by DEM; pure SPH sums everything;
/// `[[interaction]]` overrides one pair.
#[test]
fn the_interaction_table_takes_any_number_of_fluids() {
    use sphdem::case::PairModel::{self, Dem, Sph};
    let phases = r#"
[simulation]
end_time = 1.0
output_interval = 1.0
coupling = "COUPLING"
[kernel]
h = 0.05
[domain]
min = [0.0, 0.0, 0.0]
max = [1.0, 1.0, 1.0]
[[phase]]
name = "steel"
kind = "liquid"
rest_density = 7050.0
spacing = 0.0175
sound_speed = 20.0
[[phase]]
name = "slag"
kind = "liquid"
rest_density = 3000.0
spacing = 0.0175
sound_speed = 20.0
[[phase]]
name = "oxygen"
kind = "gas"
rest_density = 10.0
spacing = 0.0336
sound_speed = 20.0
"#;
    let table = |coupling: &str, extra: &str| {
        let case = common::case(&format!("{}{extra}", phases.replace("COUPLING", coupling)));
        sphdem::interaction::Interactions::of(&case).table
    };
    let t = table("sph-dem", "");
    assert_eq!(t[0], vec![Sph, Sph, Dem]);
    assert_eq!(t[1], vec![Sph, Sph, Dem]);
    assert_eq!(t[2], vec![Dem, Dem, Sph]);
    assert!(table("pure-sph", "").iter().flatten().all(|m| *m == Sph));
    // A dispersed gas is dragged by its liquid, from the gas's side only.
    let case = common::case(&format!(
        "{}[[interaction]]\nphases = [\"steel\", \"oxygen\"]\nmodel = \"dispersed\"\n",
        phases.replace("COUPLING", "sph-dem")
    ));
    let i = sphdem::interaction::Interactions::of(&case);
    assert_eq!(i.drag, vec![vec![], vec![], vec![0]]);
    assert_eq!(i.buoyancy[2], vec![0, 1]);
    assert!(i.dem[2] == vec![1]);
    let t = table(
        "sph-dem",
        "[[interaction]]\nphases = [\"oxygen\", \"slag\"]\nmodel = \"none\"\n",
    );
    assert_eq!(
        (t[1][2], t[2][1], t[0][2]),
        (PairModel::None, PairModel::None, Dem)
    );
}

/// Each DEM pair of phases may set its own contact constants
/// (`[[interaction]]` stiffness, damping, friction over `[dem]`'s). Two
/// head-on steel-gas pairs in one run, 0.5 m apart: oxygen meets the steel
/// with `[dem]`'s damping 0, argon (the same particle) with its pair's 5;
/// each rebounds with the restitution of its own law integrated finely
/// (1.000 and 0.628), within the 0.03 of the head-on validation case.
#[test]
fn each_dem_pair_rebounds_by_its_own_contact_law() {
    use sphdem::validate::cases::{contact_restitution, pair_case};
    let pairs = r#"
[[phase]]
name = "argon"
kind = "gas"
rest_density = 10.0
spacing = 0.0336
mass = 0.00038
eos = "ideal-gas"
stiffness = 12.0
[[block]]
phase = "steel"
min = [-0.00875, -0.00875, -0.00875]
max = [0.00875, 0.00875, 0.00875]
[[block]]
phase = "steel"
min = [0.49125, -0.00875, -0.00875]
max = [0.50875, 0.00875, 0.00875]
[[block]]
phase = "oxygen"
min = [-0.0168, -0.0168, 0.0232]
max = [0.0168, 0.0168, 0.0568]
velocity = [0.0, 0.0, -7.0]
[[block]]
phase = "argon"
min = [0.4832, -0.0168, 0.0232]
max = [0.5168, 0.0168, 0.0568]
velocity = [0.0, 0.0, -7.0]
[dem]
damping = 0.0
[[interaction]]
phases = ["argon", "steel"]
model = "dem"
damping = 5.0
"#;
    let case = common::case(&pair_case("wcsph", pairs));
    let mut sim = Simulation::new(case);
    assert_eq!(sim.state.fluid[0].len(), 2);
    for _ in 0..60 {
        sim.step().unwrap();
    }
    let f = &sim.state.fluid;
    // Steel sorted by cell: the one at x = 0 first.
    let steel = |x: f64| (0..2).find(|&i| (f[0].pos.x[i] - x).abs() < 0.1).unwrap();
    for (gas, x, damping) in [(1, 0.0, 0.0), (2, 0.5, 5.0)] {
        let rebound = f[gas].vel.z[0] - f[0].vel.z[steel(x)];
        let (e, law) = (rebound / 7.0, contact_restitution(damping, true));
        println!(
            "{}: restitution {e:.3}, its law {law:.3}",
            sim.case.phases[gas].name
        );
        assert!((e - law).abs() < 0.03, "{gas}: {e} against {law}");
    }
}

/// A gas dispersed in water (`"dispersed"`): one bubble of a particle's
/// volume (10 mm cube, d = 12.4 mm) released 30 mm above the floor of a
/// 0.2 m column rises at its terminal speed, Davies & Taylor's (1950)
/// 0.71 sqrt(g d) = 0.247 m/s, within 15 % (mean over 0.06-0.16 m), and
/// leaves at the surface. Met by the DEM contact instead, the same bubble
/// must push the water's particles aside one by one and stalls (0.04 ->
/// 0.064 m in 0.5 s, rising at 0.01-0.02 m/s by then).
#[test]
fn a_dispersed_bubble_rises_at_its_terminal_speed() {
    let extra = "[[interaction]]\nphases = [\"water\", \"gas\"]\nmodel = \"dispersed\"\n[[tuyere]]\nphase = \"gas\"\nposition = [0.05, 0.05, 0.03]\ndiameter = 0.005\nspeed = 0.1\nrate = 9.0\nend_time = 0.15\n";
    let case = common::case(&water_and_gas(0.1, 0.2, true, extra));
    let mut sim = Simulation::new(case);
    let (mut low, mut high) = (None, None);
    while sim.state.time < 1.2 && high.is_none() {
        sim.step().unwrap();
        let g = &sim.state.fluid[1];
        if g.len() == 1 {
            let (z, t) = (g.pos.z[0], sim.state.time);
            if low.is_none() && z > 0.06 {
                low = Some((z, t));
            }
            if z > 0.16 {
                high = Some((z, t));
            }
        }
    }
    assert_eq!(sim.state.seeded[1], 1, "one bubble: {:?}", sim.state.seeded);
    let ((z0, t0), (z1, t1)) = (
        low.expect("rises past 0.06 m"),
        high.expect("rises past 0.16 m"),
    );
    let speed = (z1 - z0) / (t1 - t0);
    let d = (6.0e-6 / std::f64::consts::PI).cbrt();
    let davies_taylor = 0.71 * (9.81 * d).sqrt();
    println!("rise {speed:.3} m/s against {davies_taylor:.3} (Davies & Taylor)");
    assert!((speed / davies_taylor - 1.0).abs() < 0.15, "{speed}");
    assert_eq!(sim.state.leaked, [0, 0]);
}

/// The drag between a dispersed gas and its liquid is an exchange: in a
/// periodic box of water at zero gravity, buoyancy (and so the added mass)
/// off, a bubble fired at 10 m/s slows to the water's speed within 0.2 s,
/// and the momentum of the water and the bubble stays what the tuyere
/// gave it, to round-off.
#[test]
fn a_dispersed_bubbles_drag_hands_its_momentum_to_the_liquid() {
    let extra = "[[interaction]]\nphases = [\"water\", \"gas\"]\nmodel = \"dispersed\"\n[[tuyere]]\nphase = \"gas\"\nposition = [0.05, 0.05, 0.03]\ndiameter = 0.005\nspeed = 10.0\nrate = 900.0\nend_time = 0.0015\n";
    // Periodic on every axis, no walls: nothing outside exchanges
    // momentum with the water, and its pressure is uniform.
    let text = water_and_gas(0.1, 0.1, false, extra)
        .replace(
            "[simulation]\n",
            "[simulation]\ngravity = [0.0, 0.0, 0.0]\n",
        )
        .replace("friction = 0.0\n", "friction = 0.0\nbuoyancy = false\n")
        .replace(
            "max = [0.1, 0.1, 0.3]\n[[phase]]",
            "max = [0.1, 0.1, 0.1]\nperiodic = [\"x\", \"y\", \"z\"]\n[[phase]]",
        );
    let text = text[..text.find("[boundary]").unwrap()].to_string()
        + &text[text.find("[[interaction]]").unwrap()..];
    let case = common::case(&text);
    let mut sim = Simulation::new(case);
    let momentum = |sim: &Simulation| {
        let mut p = [0.0; 3];
        for (a, f) in sim.state.fluid.iter().enumerate() {
            let m = sim.setup.props[a].mass;
            for i in 0..f.len() {
                let v = f.vel.get(i);
                let k = m * (f.inertia[i] + f.added_mass[i]);
                for c in 0..3 {
                    p[c] += k * v[c];
                }
            }
        }
        p
    };
    while sim.state.fluid[1].is_empty() {
        sim.step().unwrap();
    }
    sim.step().unwrap();
    let (p0, v0) = (momentum(&sim), sim.state.fluid[1].vel.z[0]);
    let m_gas = sim.setup.props[1].mass * (1.0 + sim.state.fluid[1].added_mass[0]);
    while sim.state.time < 0.2 {
        sim.step().unwrap();
    }
    let (p1, v1) = (momentum(&sim), sim.state.fluid[1].vel.z[0]);
    let drift = (0..3).map(|c| (p1[c] - p0[c]).abs()).fold(0.0, f64::max) / (m_gas * v0);
    println!("bubble {v0:.3} -> {v1:.4} m/s; momentum drift {drift:.2e} of its own");
    assert!(
        v0 > 0.01 && v1.abs() < 0.1 * v0,
        "the drag slows the bubble"
    );
    assert!(drift < 1e-9, "{drift}");
}

/// A tuyere under a bath makes room for its gas (`world::room`): each
/// particle it seeds starts with no water inside the DEM reach, the water
/// moved out of it stays in the vessel, nothing leaks, and every particle
/// due is seeded or still waiting (the phase's count is the emitter's).
/// Before, every seed point in a bath was skipped and nothing was seeded.
/// The gas degasses, but not while under the surface.
#[test]
fn a_tuyere_under_a_bath_makes_room_for_its_gas() {
    let tuyere = "[[tuyere]]\nphase = \"gas\"\nposition = [0.06, 0.06, 0.025]\ndiameter = 0.005\nspeed = 1.0\nmass_rate = 3.6e-4\n";
    let text = water_and_gas(0.12, 0.1, true, tuyere);
    let case = sphdem::case::parse("tuyere.toml", &text, &[]).unwrap();
    let mut sim = Simulation::new(case);
    let reach = sim
        .setup
        .contact
        .as_ref()
        .expect("water and gas meet by DEM")
        .reach;
    let water = sim.state.fluid[0].len();
    let mut closest = f64::INFINITY;
    while sim.state.time < 0.15 {
        let before = sim.state.fluid[1].len();
        sim.step().unwrap();
        let (w, g) = (&sim.state.fluid[0], &sim.state.fluid[1]);
        for i in before..g.len() {
            let p = g.pos.get(i);
            for j in 0..w.len() {
                let q = w.pos.get(j);
                let r = (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>().sqrt();
                closest = closest.min(r / reach);
            }
        }
        let due: u64 = sim.state.emitters.iter().map(|(_, e)| e.seeded()).sum();
        assert_eq!(sim.state.seeded[1], due, "seeded or waiting, never lost");
        assert_eq!(sim.state.deleted, [0, 0], "nothing leaves or leaks");
    }
    let seeded = sim.state.seeded[1];
    println!(
        "seeded {seeded} of {:.1} due in 0.15 s; the nearest water to a new gas particle at {closest:.3} reaches",
        30.0 * 0.15
    );
    assert!(seeded >= 1, "a tuyere under a bath seeds");
    assert!(closest >= 1.0, "no new gas particle starts in contact");
    assert_eq!(sim.state.fluid[0].len(), water);
}

/// A degassing gas (`degas`) leaves once it lies above the still level with
/// no liquid over it: a layer resting on a bath goes at the first step,
/// counted as an expected loss; without the key it stays.
#[test]
fn a_degassing_gas_leaves_at_the_bath_surface() {
    for degas in [true, false] {
        let layer = "[[block]]\nphase = \"gas\"\nmin = [0.0, 0.0, 0.09]\nmax = [0.1, 0.1, 0.11]\n";
        let text = water_and_gas(0.1, 0.08, degas, layer);
        let case = sphdem::case::parse("degas.toml", &text, &[]).unwrap();
        let mut sim = Simulation::new(case);
        let gas = sim.state.fluid[1].len() as u64;
        assert_eq!(gas, 200);
        sim.step().unwrap();
        let gone = if degas { gas } else { 0 };
        assert_eq!(sim.state.deleted, [0, gone], "degas = {degas}");
        assert_eq!(sim.state.unexpected, [0, 0], "an expected loss");
    }
}

/// Water (10 mm, c = 15 m/s) up to `water_top` in an open box `side` wide,
/// and a gas of 12 kg/m^3 (k = 400) meeting it by DEM without friction;
/// `extra` adds the gas's particles or its source.
fn water_and_gas(side: f64, water_top: f64, degas: bool, extra: &str) -> String {
    format!(
        r#"
[simulation]
end_time = 1.0
output_interval = 1.0
artificial_viscosity = 0.01
[kernel]
h = 0.025
[domain]
min = [0.0, 0.0, 0.0]
max = [{side}, {side}, 0.3]
[[phase]]
name = "water"
kind = "liquid"
rest_density = 998.0
spacing = 0.01
sound_speed = 15.0
viscosity = 1.0e-3
[[phase]]
name = "gas"
kind = "gas"
rest_density = 12.0
spacing = 0.01
eos = "ideal-gas"
stiffness = 400.0
viscosity = 1.8e-5
degas = {degas}
[dem]
stiffness = 1.0e5
friction = 0.0
[[block]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [{side}, {side}, {water_top}]
[boundary]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [{side}, {side}, 0.3]
open_top = true
{extra}"#
    )
}

#[test]
fn the_thesis_star_of_touching_nozzles_delivers_every_batch() {
    // Six 0.1 m exit discs on a 0.1 m circle: neighbouring discs touch, so
    // seeds of two nozzles lie closer than half a spacing every batch. A
    // batch waiting for room from its neighbour's seeds waited forever:
    // the star seeded nothing. 54 particles a batch (9 a disc), one batch
    // every spacing / speed = 5 ms from 2 ms: six by 30 ms.
    let case = common::example(
        "converter-steel-coarse",
        &["settling.until=0.002", "lance.0.start_time=0.002"],
    );
    let mut sim = Simulation::new(case);
    let oxygen = sim.case.phase_index("oxygen").unwrap();
    while sim.state.time < 0.03 {
        sim.step().unwrap();
    }
    assert_eq!(sim.state.seeded[oxygen], 6 * 54, "at {} s", sim.state.time);
}

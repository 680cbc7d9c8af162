use super::*;
use std::f64::consts::LN_2;

const S: Real = 0.003;
const RHO_G: Real = 1.2;

fn mass() -> Real {
    RHO_G * S.powi(3)
}

fn lance_cfg(extra: &str) -> LanceCfg {
    toml::from_str(&format!("phase = \"oxygen\"\n{extra}")).expect("valid lance table")
}

fn lance(extra: &str, spacing: Real, seed: u64) -> Emitter {
    Emitter::lance(&lance_cfg(extra), mass(), spacing, 0.0, seed, 0).expect("feasible lance")
}

/// Steps from 0 to `until` (the last step shortened); each particle comes
/// with the end time of its step, when its position holds.
fn run(e: &mut Emitter, dt: Real, until: Real) -> Vec<(Real, [Real; 3], [Real; 3])> {
    let (mut out, mut all) = (Vec::new(), Vec::new());
    for i in 0u64.. {
        let t = i as Real * dt;
        if t >= until {
            break;
        }
        let step = dt.min(until - t);
        e.emit(t, step, &mut out, |_, _| true);
        all.extend(out.drain(..).map(|(x, v)| (t + step, x, v)));
    }
    all
}

fn sub(a: [Real; 3], b: [Real; 3]) -> [Real; 3] {
    add(a, scale(b, -1.0))
}

fn norm(a: [Real; 3]) -> Real {
    dot(a, a).sqrt()
}

/// The nozzle a particle came from (nearest exit line) and its emission time.
fn origin(e: &Emitter, x: [Real; 3]) -> (usize, Real) {
    let (k, _) = e
        .nozzles()
        .iter()
        .map(|nz| {
            let r = sub(x, nz.exit);
            norm(sub(r, scale(nz.axis, dot(r, nz.axis))))
        })
        .enumerate()
        .fold(
            (0, Real::INFINITY),
            |b, (i, d)| if d < b.1 { (i, d) } else { b },
        );
    let nz = &e.nozzles()[k];
    (k, dot(sub(x, nz.exit), nz.axis) / e.exit_speed())
}

#[test]
fn star_exits_are_equally_spaced_on_the_circle_at_tip_z() {
    let e = lance(
        "tip_z = 1.2\naxis = [0.1, -0.2]\ninclination_deg = 15.0\nspeed = 7.0",
        0.01,
        1,
    );
    assert_eq!(e.tip_z(), 1.2);
    let inc = 15.0_f64.to_radians();
    for (k, nz) in e.nozzles().iter().enumerate() {
        let phi = 2.0 * PI * k as Real / 6.0;
        let want = [0.1 + 0.035 * phi.cos(), -0.2 + 0.035 * phi.sin(), 1.2];
        assert!(
            norm(sub(nz.exit, want)) < 1e-12,
            "nozzle {k}: {:?}",
            nz.exit
        );
        let axis = [inc.sin() * phi.cos(), inc.sin() * phi.sin(), -inc.cos()];
        assert!(
            norm(sub(nz.axis, axis)) < 1e-12,
            "nozzle {k}: {:?}",
            nz.axis
        );
    }
    // The spacing exceeds the 7 mm exit: one particle per nozzle, at its
    // centre, once moved back by its age.
    let mut e = e;
    let tau = 0.01 / 7.0;
    let mut out = Vec::new();
    e.emit(0.0, 0.5 * tau, &mut out, |_, _| true);
    assert_eq!(out.len(), 6);
    for (k, (x, v)) in out.iter().enumerate() {
        let back = sub(*x, scale(*v, 0.5 * tau));
        assert!(norm(sub(back, e.nozzles()[k].exit)) < 1e-12);
    }
}

#[test]
fn mean_velocity_of_each_nozzle_follows_its_inclined_axis() {
    let mut e = lance(
        "tip_z = 1.0\ninclination_deg = 12.0\nspeed = 7.0\nspeed_spread = 0.08",
        0.01,
        3,
    );
    let all = run(&mut e, 0.3 * 0.01 / 7.0, 3.0);
    let inc = 12.0_f64.to_radians();
    let spread = 0.08;
    for (k, nz) in e.nozzles().iter().enumerate() {
        let vs: Vec<[Real; 3]> = all
            .iter()
            .filter(|(_, x, _)| origin(&e, *x).0 == k)
            .map(|p| p.2)
            .collect();
        let n = vs.len() as Real;
        assert!(n > 2000.0, "nozzle {k}: only {n} particles");
        let mean = scale(vs.iter().fold([0.0; 3], |s, v| add(s, *v)), 1.0 / n);
        assert!((dot(mean, nz.axis) - 7.0).abs() < 1e-9);
        // Each transverse mean is uniform noise of sd spread / sqrt(3 n).
        let tol = 4.0 * spread / (3.0 * n).sqrt();
        let transverse = sub(mean, scale(nz.axis, dot(mean, nz.axis)));
        assert!(
            norm(transverse) < 2.0_f64.sqrt() * tol,
            "nozzle {k}: {transverse:?}"
        );
        let angle = (-mean[2] / norm(mean)).acos();
        assert!((angle - inc).abs() < tol / 7.0 * 2.0, "nozzle {k}: {angle}");
        let phi = 2.0 * PI * k as Real / 6.0;
        let outwards = mean[0] * phi.cos() + mean[1] * phi.sin();
        assert!(outwards > 0.9 * 7.0 * inc.sin());
        // The spread is really there: sd of a transverse component spread / sqrt(3).
        let var = vs
            .iter()
            .map(|v| dot(sub(*v, mean), nz.e1).powi(2))
            .sum::<Real>()
            / n;
        let sd = var.sqrt() * 3.0_f64.sqrt();
        assert!((sd - spread).abs() < 0.1 * spread, "nozzle {k}: sd {sd}");
    }
}

/// The default jet: transverse velocities normal (kurtosis 3, a uniform
/// spread's is 1.8) with the standard deviation per axis of a free round
/// jet of spreading rate 0.094: 0.0565 of the speed.
#[test]
fn the_default_jet_spreads_its_particles_as_a_free_round_jet() {
    let mut e = lance("tip_z = 1.0\ninclination_deg = 12.0\nspeed = 7.0", 0.01, 5);
    let all = run(&mut e, 0.3 * 0.01 / 7.0, 3.0);
    let want = 7.0 * 0.094 / (2.0 * LN_2.sqrt());
    assert!((want / 7.0 - 0.05645).abs() < 1e-4);
    for (k, nz) in e.nozzles().iter().enumerate() {
        let t: Vec<Real> = all
            .iter()
            .filter(|(_, x, _)| origin(&e, *x).0 == k)
            .flat_map(|p| [dot(p.2, nz.e1), dot(p.2, nz.e2)])
            .collect();
        let n = t.len() as Real;
        let var = t.iter().map(|u| u * u).sum::<Real>() / n;
        let kurtosis = t.iter().map(|u| u.powi(4)).sum::<Real>() / n / (var * var);
        assert!(
            (var.sqrt() - want).abs() < 0.05 * want,
            "nozzle {k}: sd {}",
            var.sqrt()
        );
        assert!(
            (kurtosis - 3.0).abs() < 0.3,
            "nozzle {k}: kurtosis {kurtosis}"
        );
        for p in all.iter().filter(|(_, x, _)| origin(&e, *x).0 == k) {
            assert!((dot(p.2, nz.axis) - 7.0).abs() < 1e-9);
        }
    }
    // Up to rounding: the particles drawn at the cut reach the limit itself.
    let fastest = all.iter().map(|p| norm(p.2)).fold(0.0, Real::max);
    assert!(e.speed_limit() * (1.0 + 1e-12) >= fastest);
}

#[test]
fn long_run_rate_matches_every_spec_for_any_step() {
    let m = mass();
    let specs = [
        ("speed = 7.0", 5.0 * 6.0 * 7.0 / S),
        ("speed = 7.0\nrate = 25000.0", 25000.0),
        ("speed = 7.0\nmass_rate = 1e-3", 1e-3 / m),
        ("flow_rate = 1.5e-3\ngas_density = 1.2", 1.5e-3 * 1.2 / m),
    ];
    for (spec, rate) in specs {
        let probe = lance(&format!("tip_z = 1.0\n{spec}"), S, 1);
        let rel = (probe.particle_rate() - rate).abs() / rate;
        assert!(rel < 1e-12, "{spec}: rate {}", probe.particle_rate());
        let tau = S / probe.exit_speed();
        let batch = (rate * tau).ceil();
        for dt in [0.25 * tau, 0.37 * tau, 2.3 * tau] {
            let mut e = lance(&format!("tip_z = 1.0\n{spec}"), S, 1);
            let count = run(&mut e, dt, 1.0).len() as Real;
            assert!(
                (count - rate).abs() <= batch,
                "{spec}, dt {dt}: {count} particles in 1 s, want {rate}"
            );
            assert_eq!(e.seeded() as Real, count);
        }
    }
}

#[test]
fn batches_never_overlap_the_previous_batch_of_their_nozzle() {
    let s = 0.002;
    for spec in ["", "rate = 40000.0"] {
        for dt in [0.37 * s / 7.0, 2.3 * s / 7.0] {
            let cfg = format!(
                "tip_z = 1.0\ninclination_deg = 15.0\nspeed = 7.0\nspeed_spread = 0.3\n{spec}"
            );
            let mut e = lance(&cfg, s, 5);
            let tau = s / 7.0;
            let all = run(&mut e, dt, 40.0 * tau);
            let mut batches: std::collections::BTreeMap<(usize, i64), Vec<_>> = Default::default();
            for &(t_end, x, v) in &all {
                let (k, age) = origin(&e, x);
                let b = ((t_end - age) / tau).round() as i64;
                batches.entry((k, b)).or_default().push((t_end, x, v));
            }
            assert!(batches.len() > 6 * 30);
            let at = |p: &(Real, [Real; 3], [Real; 3]), t: Real| add(p.1, scale(p.2, t - p.0));
            for ((k, b), this) in &batches {
                let Some(prev) = batches.get(&(*k, b - 1)) else {
                    continue;
                };
                for later in [0.0, 5.0, 50.0] {
                    let t = (*b as Real + later) * tau;
                    for p in this {
                        for q in prev {
                            let d = norm(sub(at(p, t), at(q, t)));
                            assert!(d >= 0.9 * s, "{spec} dt {dt}: batches {b}-1, {b}: {d}");
                        }
                    }
                }
                // At emission the batch itself sits on the lattice of the spacing.
                let t = *b as Real * tau;
                for (i, p) in this.iter().enumerate() {
                    for q in &this[i + 1..] {
                        assert!(norm(sub(at(p, t), at(q, t))) >= 0.999 * s);
                    }
                }
            }
        }
    }
}

#[test]
fn physical_spec_matches_the_real_momentum_flow() {
    // Water-air validation case: one vertical 4 mm nozzle, 60 L/min.
    let base = "height = 0.1\nnozzles = 1\nnozzle_circle_radius = 0.0\n\
                nozzle_diameter = 0.004\nflow_rate = 1e-3\ngas_density = 1.204";
    let (q, rho) = (1e-3, 1.204);
    let s: Real = 0.002;
    let m = rho * s.powi(3);
    let e = Emitter::lance(&lance_cfg(base), m, s, 0.25, 1, 0).unwrap();
    assert!((e.tip_z() - 0.35).abs() < 1e-12);
    let u0 = e.exit_speed();
    assert!((u0 - q / (PI * 0.004_f64.powi(2) / 4.0)).abs() < 1e-9);
    assert!((u0 - 79.6).abs() < 0.05, "u0 = {u0}");
    let big_m = rho * q * u0;
    assert!((e.momentum_flow() - big_m).abs() < 1e-12 * big_m);
    assert!((e.momentum_flow() - 0.0958).abs() < 1e-4);

    // A slower simulated jet carries the same momentum flow in more mass.
    let cfg = lance_cfg(&format!("{base}\nspeed = 7.0"));
    let heavy = 1e-6;
    let mut e = Emitter::lance(&cfg, heavy, s, 0.25, 1, 0).unwrap();
    assert_eq!(e.exit_speed(), 7.0);
    assert!((e.particle_rate() * heavy * 7.0 - big_m).abs() < 1e-12 * big_m);
    let axis = e.nozzles()[0].axis;
    let span = 0.5;
    let seeded: Real = run(&mut e, 1e-4, span)
        .iter()
        .map(|p| heavy * dot(p.2, axis))
        .sum::<Real>()
        / span;
    let one_batch = (e.particle_rate() * s / 7.0).ceil() * heavy * 7.0 / span;
    assert!((seeded - big_m).abs() <= one_batch, "{seeded} vs {big_m}");
    // With the gas's own light particles that mass does not fit the disc.
    let err = Emitter::lance(&cfg, m, s, 0.25, 1, 0).unwrap_err();
    assert!(err.contains("holds only"), "{err}");
}

#[test]
fn same_seed_same_particles_bit_for_bit() {
    let cfg = "tip_z = 1.0\ninclination_deg = 14.0\nspeed = 7.0\nrate = 30000.0";
    let bits = |seed: u64, index: u64| -> Vec<u64> {
        let mut e = Emitter::lance(&lance_cfg(cfg), mass(), S, 0.0, seed, index).unwrap();
        run(&mut e, 1.7e-4, 0.05)
            .iter()
            .flat_map(|p| p.1.into_iter().chain(p.2))
            .map(Real::to_bits)
            .collect()
    };
    let a = bits(42, 0);
    assert!(!a.is_empty());
    assert_eq!(a, bits(42, 0));
    assert_ne!(a, bits(43, 0));
    assert_ne!(a, bits(42, 1));
    // Saved and read back mid-run, as a checkpoint would (taking the
    // spread's law from the emitter its case builds), it continues identically.
    let built = Emitter::lance(&lance_cfg(cfg), mass(), S, 0.0, 7, 0).unwrap();
    let mut e = built.clone();
    run(&mut e, 1e-4, 0.01);
    let saved = toml::to_string(&e).unwrap();
    let mut copy = toml::from_str::<Emitter>(&saved)
        .unwrap()
        .with_spread_of(&built);
    let (mut x, mut y) = (Vec::new(), Vec::new());
    e.emit(0.01, 1e-3, &mut x, |_, _| true);
    copy.emit(0.01, 1e-3, &mut y, |_, _| true);
    assert!(!x.is_empty());
    assert_eq!(x, y);
}

#[test]
fn nothing_is_seeded_outside_the_blowing_window() {
    let mut e = lance(
        "tip_z = 1.0\nspeed = 7.0\nstart_time = 0.1\nend_time = 0.2",
        S,
        1,
    );
    let all = run(&mut e, 1e-4, 0.5);
    let tau = S / 7.0;
    let first = all.first().unwrap().0;
    assert!(first > 0.1 && first <= 0.1 + 1e-4 + 1e-12);
    for (t_end, x, _) in &all {
        let born = t_end - origin(&e, *x).1;
        assert!((0.1 - 1e-12..0.2).contains(&born), "born at {born}");
    }
    let batches = ((0.2 - 0.1) / tau).ceil();
    assert_eq!(all.len() as Real, batches * 30.0);
}

#[test]
fn no_particle_exceeds_the_speed_limit() {
    let mut e = lance("tip_z = 1.0\nspeed = 7.0\nspeed_spread = 0.5", S, 9);
    let limit = e.speed_limit();
    assert!(limit > 7.0 && limit < 7.0 + 0.5 * 2.0_f64.sqrt());
    let all = run(&mut e, 1e-4, 0.1);
    let fastest = all.iter().map(|p| norm(p.2)).fold(0.0, Real::max);
    assert!(fastest <= limit);
    assert!(fastest > 7.0 + 0.5 * (limit - 7.0));
}

#[test]
fn tuyere_blows_along_its_direction_from_a_perpendicular_disc() {
    let cfg: TuyereCfg = toml::from_str(
        "phase = \"air\"\nposition = [0.1, 0.0, 0.0]\ndirection = [1.0, 0.0, 1.0]\n\
         diameter = 0.01\nspeed = 2.0\nrate = 5000.0",
    )
    .unwrap();
    let mut e = Emitter::tuyere(&cfg, cfg.diameter, mass(), S, 1, 0).unwrap();
    assert!((e.particle_rate() - 5000.0).abs() < 1e-9);
    let axis = [0.5_f64.sqrt(), 0.0, 0.5_f64.sqrt()];
    assert!(norm(sub(e.nozzles()[0].axis, axis)) < 1e-12);
    let dt = 1e-4;
    let all = run(&mut e, dt, 0.2);
    let tau = S / 2.0;
    for (t_end, x, v) in &all {
        // Back at its emission time the particle lies on the exit disc.
        let age = t_end - ((t_end / tau).floor() * tau).min(*t_end);
        let back = sub(sub(*x, scale(*v, age)), cfg.position);
        assert!(dot(back, axis).abs() < 1e-9);
        assert!(norm(back) <= 0.005 + 1e-9);
    }
    let n = all.len() as Real;
    let mean = scale(all.iter().fold([0.0; 3], |s, p| add(s, p.2)), 1.0 / n);
    assert!(norm(sub(mean, scale(axis, 2.0))) < 0.01);
}

fn rejects(extra: &str, key: &str) {
    let cfg = lance_cfg(extra);
    let (path, message) = cfg.check().expect_err(extra);
    assert_eq!(path, vec![key.to_string()], "{extra}: {message}");
    let err = Emitter::lance(&cfg, mass(), S, 0.0, 1, 0).unwrap_err();
    assert!(err.contains(key), "{err}");
}

#[test]
fn validation_rejects_bad_lances() {
    lance_cfg("tip_z = 1.0\nspeed = 7.0").check().unwrap();
    rejects("tip_z = 1.0\nheight = 0.5\nspeed = 7.0", "height");
    rejects("speed = 7.0", "height");
    rejects("tip_z = 1.0", "speed");
    rejects(
        "tip_z = 1.0\nspeed = 7.0\nrate = 1e4\nmass_rate = 1e-3",
        "mass_rate",
    );
    rejects(
        "tip_z = 1.0\nrate = 1e4\nflow_rate = 1e-3\ngas_density = 1.2",
        "flow_rate",
    );
    rejects("tip_z = 1.0\nflow_rate = 1e-3", "gas_density");
    rejects("tip_z = 1.0\nspeed = 7.0\ngas_density = 1.2", "flow_rate");
    rejects("tip_z = 1.0\nspeed = 7.0\nnozzles = 0", "nozzles");
    rejects("tip_z = 1.0\nspeed = -7.0", "speed");
    rejects(
        "tip_z = 1.0\nspeed = 7.0\ninclination_deg = 90.0",
        "inclination_deg",
    );
    rejects("height = -0.1\nspeed = 7.0", "height");
    rejects(
        "tip_z = 1.0\nspeed = 7.0\nnozzle_diameter = 0.0",
        "nozzle_diameter",
    );
    rejects("tip_z = 1.0\nspeed = 7.0\nend_time = 0.0", "end_time");
    rejects(
        "tip_z = 1.0\nspeed = 7.0\nspeed_spread = 0.1\nspreading_rate = 0.094",
        "spreading_rate",
    );
    rejects(
        "tip_z = 1.0\nspeed = 7.0\nspreading_rate = 0.0",
        "spreading_rate",
    );
    rejects(
        "tip_z = 1.0\nspeed = 7.0\nspeed_spread = -0.1",
        "speed_spread",
    );
    assert!(toml::from_str::<LanceCfg>("phase = \"o\"\nspeeed = 7.0").is_err());
}

#[test]
fn validation_rejects_bad_tuyeres() {
    let tuyere = |extra: &str| -> TuyereCfg {
        toml::from_str(&format!(
            "phase = \"air\"\nposition = [0.0, 0.0, 0.0]\ndiameter = 0.01\n{extra}"
        ))
        .unwrap()
    };
    tuyere("speed = 1.0").check().unwrap();
    let key = |extra: &str| tuyere(extra).check().unwrap_err().0;
    assert_eq!(key("speed = 0.0"), vec!["speed"]);
    assert_eq!(
        key("speed = 1.0\ndirection = [0.0, 0.0, 0.0]"),
        vec!["direction"]
    );
    assert_eq!(
        key("speed = 1.0\nrate = 1.0\nmass_rate = 1.0"),
        vec!["mass_rate"]
    );
    assert_eq!(
        key("speed = 1.0\nspeed_spread = -1.0"),
        vec!["speed_spread"]
    );
}

/// An inclined nozzle's axis lands at the nozzle circle radius plus
/// h tan(theta), after a path h / cos(theta); one at or below the bath, or
/// blowing upwards, never lands.
#[test]
fn an_inclined_nozzle_lands_at_the_circle_radius_plus_h_tan_theta() {
    let e = lance(
        "tip_z = 1.0\nnozzles = 4\ninclination_deg = 12.0\nnozzle_circle_radius = 0.05\nspeed = 7.0",
        S,
        1,
    );
    let (h, theta) = (0.4, 12.0_f64.to_radians());
    for nz in e.nozzles() {
        let l = nz.landing(1.0 - h).expect("lands");
        let r = l.point[0].hypot(l.point[1]);
        assert!((r - (0.05 + h * theta.tan())).abs() < 1e-12, "r {r}");
        assert!((l.path - h / theta.cos()).abs() < 1e-12);
        assert!((l.cos - theta.cos()).abs() < 1e-12);
        assert!((l.point[2] - (1.0 - h)).abs() < 1e-12);
        assert_eq!(nz.landing(1.0), None);
        assert_eq!(nz.landing(1.2), None);
    }
}

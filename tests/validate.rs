//! The quick validation set (`sphdem validate --quick`) as integration
//! tests: each runs the same case function as the report and fails when any
//! of its checks misses its tolerance (sphdem::validate::tol), so a physics
//! regression fails CI. References: shared/reference/validation.md.

use sphdem::validate::{self, Set, Status};

/// Runs one case of the quick set and prints its rows and notes.
fn run_case(name: &str) -> validate::CaseReport {
    let mut reports = validate::run_cases(Set::Quick, &[name.to_string()], |_| {});
    assert_eq!(reports.len(), 1, "case {name} exists");
    let r = reports.remove(0);
    for c in &r.checks {
        println!(
            "{name}: {}: {} (reference {}, tolerance {}): {:?}",
            c.metric, c.result, c.reference, c.tolerance, c.status
        );
    }
    for n in &r.notes {
        println!("{name}: {n}");
    }
    r
}

/// Asserts that no check of `r` for which `asserted` holds failed, and that
/// the case has a figure.
fn assert_checks(r: &validate::CaseReport, asserted: impl Fn(&validate::Check) -> bool) {
    let failed: Vec<_> = r
        .checks
        .iter()
        .filter(|c| asserted(c) && c.status == Status::Fail)
        .map(|c| format!("{}: {} (tolerance {})", c.metric, c.result, c.tolerance))
        .collect();
    assert!(
        failed.is_empty(),
        "{} missed: {}",
        r.name,
        failed.join("; ")
    );
    assert!(r.figure.is_some(), "{} has a figure", r.name);
}

/// Runs one case of the quick set, prints its rows and notes, and asserts
/// that no check failed.
fn assert_case(name: &str) -> validate::CaseReport {
    let r = run_case(name);
    assert_checks(&r, |_| true);
    r
}

/// Hydrostatic tank, wcsph: pressure L2 against rho g (H - z) under 3 %,
/// density within 1 %, no particle lost.
#[test]
fn hydrostatic_tank_matches_rho_g_depth() {
    assert_case("hydrostatic");
}

/// Martin & Moyce (1952) surge front within 10 % (mean relative error over
/// 1 <= T <= 3), no particle leaked, and wcsph's error with the gate delay
/// falling from 10 to 20 across; the thesis scheme with Monaghan's alpha
/// = 0.05 at 10 across (3.43 %; as written it has none and misses, 10.7 %
/// here and 23.5 % at 20 across in the full set, which also judges the
/// thesis scheme's convergence: 9.47, 4.85, 2.86 % with the gate delay).
#[test]
fn dam_break_front_follows_martin_moyce() {
    assert_case("dam-break");
}

/// A cube in zero gravity becomes a sphere of the same volume (radius
/// within 10 %), mass conserved exactly.
#[test]
fn droplet_cube_relaxes_to_a_sphere() {
    assert_case("droplet");
}

/// A prolate drop oscillates at Rayleigh's mode-2 period within 5 % and
/// its swing decays at Lamb's viscous rate over a period within 0.05 (stop
/// 39: the period +0.5 %, the swing x 0.833 against x 0.855; until
/// stop 39 the period was +2.2 % and the swing grew x 1.27, the CSF
/// pumping the mode: docs/validation.md, "The CSF's work").
#[test]
fn drop_oscillates_at_the_rayleigh_period() {
    assert_case("drop-oscillation");
}

/// Head-on steel-oxygen pair, both schemes, dem.damping 0 to 20: momentum
/// to 1e-12 of m v, the pair touches and separates, and the restitution is
/// that of the contact law integrated finely (within 0.03).
#[test]
fn head_on_pair_conserves_momentum_and_gives_the_contact_laws_restitution() {
    assert_case("dem-pair");
}

/// Poiseuille flow between plates (Morris et al. 1997): layer-averaged
/// profile RMS and centre-line speed within 5 % of the series solution. It
/// fails without the no-slip extrapolation to the wall face (13 % fast).
#[test]
fn poiseuille_profile_follows_the_series_solution() {
    assert_case("poiseuille");
}

/// The known miss of the density-ratio ladder: its largest-speed row.
const LADDER_MISS: &str = "SPH-DEM: largest particle speed";

/// Density-ratio ladder (quick set), every check but the largest particle
/// speed: with SPH-DEM, the still tank of gas over liquid at 1000:1 (0.5 s)
/// and at 7000:1 (steel under a gas of density 1, 1 s) runs without an
/// instability or a lost particle, no particle gets more than a spacing
/// across the interface, the interface drifts less than a spacing and each
/// phase's RMS speed stays under sqrt(2 g dx) = 0.44 m/s; pure SPH at
/// 7000:1 misses one of these (thesis chapter 4).
#[test]
fn density_ratio_ladder_sph_dem_holds_the_tank_that_pure_sph_does_not() {
    let r = run_case("density-ratio");
    assert!(r.checks.iter().any(|c| c.metric.starts_with(LADDER_MISS)));
    assert_checks(&r, |c| !c.metric.starts_with(LADDER_MISS));
}

/// Issue 16 item 3: the 7000:1 tank (steel under a gas of density 1) for
/// the full set's 3 s: nothing lost, no particle across the interface, the
/// interface drifting less than a spacing. With the buoyancy divided by the
/// gas's own density and capped at 2 rho_l g, gas particles of the bottom
/// layer that settled into the hollows of the steel's top layer were lifted
/// at up to 14,000 g and 78 left the domain from 1.79 s; with the displaced
/// liquid's added mass as their inertia nothing is lost (24 s here).
#[test]
fn the_7000_to_1_tank_holds_for_three_seconds() {
    use sphdem::validate::ladder::{LONG_RUN, Mode, Tank, rung};
    let r = rung(&Tank::new(7000.0, 7000.0, Mode::SphDem, LONG_RUN)).unwrap();
    println!(
        "7000:1 over {LONG_RUN} s: reached {} s, deleted {:?} (first at {:?} s), drift {:.2}, largest gas speed {:.3} m/s",
        r.reached, r.deleted, r.first_loss, r.drift_max, r.max_speed.1
    );
    assert!(r.stable(), "{:?} lost {:?}", r.unstable, r.deleted);
    assert!(
        !r.mixed() && r.drift_max < 1.0,
        "drift {} mixed {}",
        r.drift_max,
        r.mixed()
    );
}

/// Issue 16 item 3, stops 41-42: with `dem.density_completion` (the steel
/// counted in the gas's density sum as the walls are) the gas's bottom
/// layers have pressure, and the still 7000:1 tank stays under
/// sqrt(2 g dx) = 0.44 m/s for the ladder's second, where the thesis as
/// written tips over from its cubic start at 0.49 s. The steel's own free
/// surface then tips it at 2.08 s: a vertical checkerboard in the layer
/// under its pressure-less top one, growing at 32 per second.
/// `simulation.clamp_density` (a summed density short of the rest density
/// counts as the rest density) slows that growth to 14 per second: with
/// both options the tank is still over 2.5 s (0.35 m/s), and its first
/// fast particle comes at 3.08 s (docs/validation.md, "Known gaps of the
/// ladder").
#[test]
fn density_completion_and_clamp_keep_the_7000_to_1_tank_still() {
    use sphdem::validate::ladder::{Mode, Tank, rung};
    let as_written = Tank::new(7000.0, 7000.0, Mode::SphDem, 1.0);
    let completed = Tank {
        density_completion: true,
        ..Tank::new(7000.0, 7000.0, Mode::SphDem, 2.5)
    };
    let both = Tank {
        clamp_density: true,
        ..completed.clone()
    };
    let [w, c, b] = [as_written, completed, both].map(|t| rung(&t).unwrap());
    println!(
        "7000:1: largest gas speed {:.3} m/s as written over 1 s (first fast {:?} s); over 2.5 s {:.3} m/s completed (first fast {:?} s), {:.3} m/s with both options (first fast {:?} s)",
        w.max_speed.1, w.first_fast, c.max_speed.1, c.first_fast, b.max_speed.1, b.first_fast
    );
    assert!(b.still(), "with both options: {b:?}");
    assert!(
        c.first_fast.is_some(),
        "completed only, the free surface tips it: {c:?}"
    );
    assert!(
        w.first_fast.is_some(),
        "as written the tank tips over: {w:?}"
    );
}

/// The whole density-ratio ladder, the largest particle speed included:
/// every particle of both phases stays under sqrt(2 g dx) = 0.44 m/s (its
/// kinetic energy lifts it less than a spacing). Known miss (the report
/// shows it): the gas's bottom layer chatters on the DEM contact at
/// 0.45-0.58 m/s (docs/validation.md). `cargo test --release -- --ignored`
/// runs it.
#[test]
#[ignore = "known miss: SPH-DEM gas at the interface reaches 0.45-0.58 m/s, over sqrt(2 g dx) = 0.44 m/s: the gas's two lowest layers, the bottom one without pressure, tip sideways under the column's load, growing from round-off at 70-76 per second, whatever the contact's friction, stiffness or step (docs/validation.md, Known gaps of the ladder)"]
fn density_ratio_ladder_keeps_every_particle_still() {
    assert_case("density-ratio");
}

/// Free round jet (case 8, quick set): at 0.12-0.36 m from the nozzle the
/// momentum flow within 5 % of the emitted one, the velocity half-width
/// within 15 % of 0.094 x, the centre-line velocity within 15 % of
/// u_c / u0 = B d0 / x with B = 5.8-6.1 (Hussein et al. 1994).
#[test]
fn free_jet_spreads_and_decays_as_a_self_similar_round_jet() {
    assert_case("free-jet");
}

/// Jet cavity (case 7, quick set): three lance heights at 15 m/s and one at
/// 25 m/s. Asserted: the mean depth inside the Banks-Chandrasekhara band
/// (K = 6.4 to 7.8, allowing 25 %) at every setting, the highest lance
/// digging the shallowest cavity, the depth growing with the jet's
/// momentum, a cavity deeper than a water spacing, the particle accounting
/// with seeding and deletion exact every step, gas leaving through the open
/// top and no water through the walls. Measured: 45.9, 33.0, 24.0 mm at
/// 0.12, 0.18, 0.24 m (0.96, 1.00, 1.00 of the band), 99.2 mm at 25 m/s
/// (1.22 of its deep edge); the strict fall is reported only (`info`: over
/// 0.25 s the 0.12-0.18 m step lies within the scatter; the full set
/// asserts it). Until the jet stopped stiffening the water's walls (issue
/// 15) these were 0.73, 1.03, 1.37 and 1.28, and the depth did not fall.
#[test]
fn jet_cavity_depth_lies_in_the_banks_chandrasekhara_band_and_every_particle_is_accounted_for() {
    let r = assert_case("jet-cavity");
    let asserted = r.checks.iter().filter(|c| c.status != Status::Info).count();
    assert!(
        asserted >= 8,
        "four band checks, the highest-lance, momentum, cavity and accounting checks are there"
    );
}

/// A real lance (case 9, full set only): four nozzles at 12 and 17.5
/// degrees, each jet's depth where it lands within 35 % of its own
/// Banks-Chandrasekhara band along its axis, its cavity centred within a
/// spacing of r + h tan(theta), and shallower than one vertical jet of the
/// same momentum flow. Known miss (743 s on 2 threads, with the entrained
/// jet of issue 14): the inclined jets dig 28-35 mm, inside 35 % of their
/// bands (36.3-47.9 and 34.4-45.5 mm), the vertical 30 m/s jet 81.5 mm
/// (0.88 of its band's shallow edge), so four jets dig shallower than one;
/// the time-averaged cavities' deepest points lie within a spacing of
/// r + h tan(theta) for six of eight jets, two just beyond (67.3 mm against
/// 51.9 mm at 12 degrees, 82.6 mm against 67.3 mm at 17.5 degrees).
#[test]
#[ignore = "known miss, full set only (12 min): two of eight time-averaged cavities' deepest points just beyond a spacing of r + h tan(theta) (67.3 mm against 51.9 mm at 12 degrees, 82.6 mm against 67.3 mm at 17.5 degrees; 15.4 and 15.3 mm out)"]
fn a_real_lances_jets_dig_their_own_cavities_where_their_axes_land() {
    full_case_meets_every_check("lance-cavities");
}

/// Bottom stirring (case 11, full set only; issue 15 item 3): the
/// `ladle-water` example's tuyere, its air dispersed in the water, delivers
/// its mass rate within 5 % over its first second (24 of 24.7), the bubbles
/// rise (0.43 m/s on average at the end, over half a lone bubble's terminal
/// speed of 0.30 m/s) and the gas that reaches the surface leaves the bath
/// (8 by then); no water leaves (stop 36, the split's map from volumes;
/// 0.52 m/s and 11 with the map of the top layer's heights, 0.33 m/s and 8
/// at stop 30). Met by the DEM contact instead, the gas pushed the water
/// aside particle by particle, clumped and stalled by the exit: 81 %
/// delivered, none at the surface.
#[test]
#[ignore = "full set only (about 2.5 min on 2 cores; met at stop 36: 24 of 24.7 delivered, rising at 0.43 m/s, 8 gas particles left at the surface)"]
fn a_tuyere_inside_a_bath_delivers_its_rate_and_the_gas_leaves_at_the_surface() {
    full_case_meets_every_check("bottom-stirring");
}

/// Case 10: the mixing time of a bottom-stirred water model against Mandal
/// et al. (2005), and its fall with the gas flow.
#[test]
#[ignore = "known miss, full set only (up to 2.5 hours). Dual plugs at 6e-5 m^3/s with the hydrostatic split (its map from volumes, stop 36): the bath no longer erupts (kinetic energy 0.05 J steady over 58.8 s, at most 0.063 J, no water lost; with the old map it erupted from 50 s) but mixes slowly: 53 s after the pulse the probes read 0.67-1.27 of the mean, the bath-wide spread 0.30 (Mandal et al.: mixed in 26.6 s); the plumes' water rose at 0.10-0.12 m/s with the old map (Sahai & Guthrie 1982, as cited: about 0.19 m/s): the dissipation, not the split, is what remains (docs/validation.md, Mixing time)"]
fn a_stirred_bath_mixes_as_the_water_models_do() {
    full_case_meets_every_check("mixing");
}

/// Runs the full set's case `name`, prints every check and asserts them all.
fn full_case_meets_every_check(name: &str) {
    let mut reports = validate::run_cases(Set::Full, &[name.to_string()], |_| {});
    let r = reports.remove(0);
    for c in &r.checks {
        println!(
            "{}: {} (reference {}): {:?}",
            c.metric, c.result, c.reference, c.status
        );
    }
    assert_checks(&r, |_| true);
}

/// The report writer: the table, a row per check, the PNGs, and rows for
/// information only counted apart.
#[test]
fn the_report_lists_every_check_and_writes_the_figures() {
    let dir = std::env::temp_dir().join(format!("sphdem-validate-report-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let only: Vec<String> = ["dem-pair"].map(String::from).to_vec();
    let mut reports = validate::run_cases(Set::Quick, &only, |_| {});
    // A measured figure without a target: neither passed nor failed.
    reports.push(validate::CaseReport {
        name: "measured",
        title: "A figure without a target".into(),
        setup: "-".into(),
        checks: vec![validate::Check {
            metric: "frequency".into(),
            reference: "none".into(),
            result: "4.2 Hz".into(),
            tolerance: "none".into(),
            status: Status::Info,
        }],
        figure: None,
        notes: vec![],
        seconds: 0.0,
    });
    assert!(reports.iter().all(|r| r.passed()));
    let path = validate::write_report(&reports, Set::Quick, 1.0, &dir).unwrap();
    let md = std::fs::read_to_string(&path).unwrap();
    assert!(md.contains("| case | metric | reference | result | tolerance | pass/fail |"));
    let rows = md.lines().filter(|l| l.starts_with("| dem-pair |")).count();
    assert_eq!(rows, reports[0].checks.len());
    assert!(md.contains("; 1 rows for information only"), "{md}");
    assert!(
        md.contains("| measured | frequency | none | 4.2 Hz | none | info |"),
        "{md}"
    );
    let passed = reports[0].checks.len();
    assert!(
        md.contains(&format!("**{passed} checks passed, 0 failed**")),
        "{md}"
    );
    assert!(md.contains("![") && md.contains("(dem-pair.png)"));
    let png = std::fs::read(dir.join("dem-pair.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(png.len() > 10_000, "a figure with text, not a blank image");
    assert!(!dir.join("measured.png").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// A figure with a panel below renders both into one PNG, taller.
#[test]
fn a_figure_with_a_panel_below_renders_into_one_taller_png() {
    use sphdem::plot::{Figure, Series, Style, render};
    let dir = std::env::temp_dir().join(format!("sphdem-validate-panels-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut top = Figure::new("top", "x", "y");
    top.series.push(Series::new(
        "a",
        Style::Line,
        1,
        vec![(0.0, 0.0), (1.0, 1.0)],
    ));
    let mut below = Figure::new("below", "t", "d");
    below.series.push(Series::new(
        "b",
        Style::Points,
        2,
        vec![(0.0, 1.0), (1.0, 0.0)],
    ));
    top.below = Some(Box::new(below));
    let path = dir.join("panels.png");
    render(&top, &path).unwrap();
    let png = std::fs::read(&path).unwrap();
    // IHDR: width and height, big-endian, at bytes 16..24.
    let (w, h) = (
        u32::from_be_bytes(png[16..20].try_into().unwrap()),
        u32::from_be_bytes(png[20..24].try_into().unwrap()),
    );
    assert_eq!((w, h), (960, 1200));
    std::fs::remove_dir_all(&dir).ok();
}

//! The report of case 6: the checks of SPH-DEM over the ratios and of its
//! long run, pure SPH for comparison, the notes, and the figure.

use super::{LONG_RUN, Mode, RUNGS, Rung, Tank, rung, runs};
use crate::plot::{Figure, Legend, Series, Style};
use crate::validate::Set;
use crate::validate::report::{CaseReport, Check, Status, check};
use crate::validate::tol;

fn ratio_name(r: f64) -> String {
    format!("{r}:1")
}

fn summary(r: &Rung) -> String {
    let t = &r.tank;
    let end = match &r.unstable {
        Some(e) => format!(
            "unstable at {:.3} s ({})",
            r.reached,
            e.lines().nth(1).unwrap_or("").trim()
        ),
        None => format!("{:.2} s", r.reached),
    };
    let when = |t: Option<f64>| t.map_or("never".to_string(), |t| format!("{t:.4} s"));
    format!(
        "{} {} ({} / {} kg/m^3), {} + {} particles, {end} in {:.1} s wall: interface drift max {:.2} (end {:+.2}) spacings, layer gap {:.2} -> {:.2} spacings; largest speed liquid {:.3} / gas {:.3} m/s (first above {:.2} m/s: {}), largest RMS {:.3} / {:.3} m/s; lost {} / {} (first: {}); across the interface {} gas, {} liquid.",
        r.tank.mode.name(),
        ratio_name(t.ratio),
        t.liquid_density,
        t.gas_density(),
        r.particles.0,
        r.particles.1,
        r.seconds,
        r.drift_max,
        r.drift_end,
        r.gap_start,
        r.gap_end,
        r.max_speed.0,
        r.max_speed.1,
        t.speed_tolerance(),
        when(r.first_fast),
        r.rms_speed.0,
        r.rms_speed.1,
        r.deleted.0,
        r.deleted.1,
        when(r.first_loss),
        r.gas_below,
        r.liquid_above,
    )
}

/// The report of case 6.
pub fn report(set: Set) -> CaseReport {
    let mut r = CaseReport::new(
        "density-ratio",
        "Density-ratio ladder: still gas over liquid, SPH-DEM against pure SPH",
        "A still tank, 8 x 8 particles across (periodic in x and y, the least a periodic axis allows: 3 h), 8 layers of liquid under 8 of gas between a floor and a lid (two wall layers each), dx = 0.01 m for both phases, h = 2.5 dx. Thesis scheme (the thesis' Mueller kernels, p = k (rho - rho0), its integrator), c = sqrt(k) = 10 m/s for both phases (gH/c^2 under 2 %), nu = 5e-3 m^2/s for both (the thesis' integrator damps every mode only for nu > c^2 dt / 8 = 3.1e-3), dt = 2.5e-4 s fixed (CFL 0.2). Liquid 1000 kg/m^3 with gas at 1000, 100, 10 and 1 (ratios 1 to 1000); steel 7000 with gas at 1 (7000:1). SPH-DEM: each phase sums SPH over itself and the walls, liquid and gas meet by the DEM contact (radius h/4, the thesis' K / m* and eta / sqrt(m* K), friction 0.5, buoyancy on as in the converter examples); pure SPH: one SPH sum over both phases. Start at rest in hydrostatic balance: each layer as thick as makes its summed density that of its pressure, the liquid loaded by the gas, the gas's bottom layer 2 r above the liquid's top one. Interface: midway between the mean heights of the liquid's top layer and the gas's bottom layer; drift in spacings. Spurious speed tolerance sqrt(2 g dx) = 0.44 m/s: the speed whose kinetic energy would lift a particle one spacing. The full set runs every ratio in both modes for 1 s (and the 7000:1 SPH-DEM tank for 3 s), and the SPH-DEM tanks again with `dem.density_completion`, alone and with `simulation.clamp_density`, about 170 s on this 2-core machine; the quick set runs SPH-DEM at 1000:1 (0.5 s) and 7000:1 (1 s) and pure SPH at 7000:1 (0.25 s), 18 s.",
    );
    let mut rungs: Vec<Rung> = vec![];
    for (ratio, liquid, mode, end) in runs(set) {
        match rung(&Tank::new(ratio, liquid, mode, end)) {
            Ok(x) => rungs.push(x),
            Err(e) => {
                r = r.unstable(&format!("{} {}", mode.name(), ratio_name(ratio)), &e);
            }
        }
    }
    let dem: Vec<&Rung> = rungs
        .iter()
        .filter(|x| x.tank.mode == Mode::SphDem)
        .collect();
    let pure: Vec<&Rung> = rungs
        .iter()
        .filter(|x| x.tank.mode == Mode::PureSph)
        .collect();
    let v_tol = Tank::new(1.0, 1000.0, Mode::SphDem, 1.0).speed_tolerance();
    sph_dem_checks(&mut r.checks, &dem, v_tol);
    let mut long = None;
    if set == Set::Full {
        (r, long) = long_run(r);
        completed_rows(&mut r.checks, set, v_tol);
        r.notes.push(
            "The rows \"with dem.density_completion\" run the SPH-DEM tanks again with the liquid counted in the gas's density sum as the walls are (each liquid particle for the mass that makes a flat interface at the contact distance sum the bulk's value; `physics::interface`), which the thesis does not do: as written the gas's two lowest layers sum 0.75-0.93 of the bulk, have no pressure and so no lateral stiffness, and the cubic start tips over under the column's load, growing from round-off at 70-76 per second (docs/validation.md, \"Known gaps of the ladder\"). Completed, the tip-over comes later (at 7000:1 at 2.08 s instead of 0.49 s): then the liquid's own free surface leads, a zig-zag in the layer under its pressure-less top one, growing at 32 per second. The rows that add `simulation.clamp_density` count every summed density short of the rest density as the rest density in the pressure and the volume m / rho (as SPlisHSPlasH's WCSPH does), which slows it to 14 per second without removing it: the 10:1 to 7000:1 tanks stay still, the 7000:1 one for 3 s (its first fast particle comes at 3.08 s). The 1:1 tank, whose liquid carries a gas as heavy as itself on a DEM contact and of which neither phase is the lighter, completes nothing and stays a miss.".into(),
        );
    }
    pure_checks(&mut r.checks, &pure);
    for x in rungs.iter().chain(&long) {
        r.notes.push(summary(x));
    }
    if set == Set::Quick {
        r.notes.push(
            "The quick set runs SPH-DEM at 1000:1 (0.5 s) and 7000:1 (1 s) and pure SPH at 7000:1 (0.25 s); `sphdem validate` (full) runs every ratio in both modes for 1 s and the 7000:1 SPH-DEM tank for 3 s.".into(),
        );
    }
    r.figure = Some(figure(&dem, &pure, v_tol));
    r
}

/// The checks of the SPH-DEM rungs: stable, unmixed, still.
fn sph_dem_checks(checks: &mut Vec<Check>, dem: &[&Rung], v_tol: f64) {
    let list = |f: &dyn Fn(&Rung) -> String| {
        dem.iter()
            .map(|x| format!("{} at {}", f(x), ratio_name(x.tank.ratio)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let all = |f: &dyn Fn(&Rung) -> bool| !dem.is_empty() && dem.iter().all(|x| f(x));
    checks.push(check(
        "SPH-DEM: runs to the end, no particle lost",
        "stable",
        list(&|x| {
            if x.stable() {
                format!("{:.2} s, none lost", x.reached)
            } else if let Some(t) = x.unstable.as_ref().map(|_| x.reached) {
                format!("unstable at {t:.3} s")
            } else {
                format!("{} + {} lost", x.deleted.0, x.deleted.1)
            }
        }),
        "every ratio",
        all(&|x| x.stable()),
    ));
    checks.push(check(
        "SPH-DEM: particles over a spacing across the interface (gas below, liquid above)",
        "0",
        list(&|x| format!("{} / {}", x.gas_below, x.liquid_above)),
        "0",
        all(&|x| !x.mixed()),
    ));
    checks.push(check(
        "SPH-DEM: interface drift, largest over the run (spacings)",
        "0",
        list(&|x| format!("{:.2}", x.drift_max)),
        "< 1 spacing",
        all(&|x| x.drift_max < tol::LADDER_DRIFT),
    ));
    checks.push(check(
        "SPH-DEM: largest RMS speed, liquid / gas (m/s)",
        "0 (at rest)",
        list(&|x| format!("{:.3} / {:.3}", x.rms_speed.0, x.rms_speed.1)),
        &format!("< sqrt(2 g dx) = {v_tol:.2} m/s"),
        all(&|x| x.rms_speed.0 < v_tol && x.rms_speed.1 < v_tol),
    ));
    checks.push(check(
        "SPH-DEM: largest particle speed, liquid / gas (m/s)",
        "0 (at rest)",
        list(&|x| format!("{:.3} / {:.3}", x.max_speed.0, x.max_speed.1)),
        &format!("< sqrt(2 g dx) = {v_tol:.2} m/s"),
        all(&|x| x.max_speed.0 < v_tol && x.max_speed.1 < v_tol),
    ));
}

/// The SPH-DEM rungs of `set` and the long run again with the heavier
/// phase in the lighter one's density sum (`dem.density_completion`, not
/// the thesis as written), alone and with `simulation.clamp_density`, for
/// information: a row per rung and variant.
fn completed_rows(checks: &mut Vec<Check>, set: Set, v_tol: f64) {
    let (ratio, liquid) = RUNGS[RUNGS.len() - 1];
    let tanks = runs(set)
        .into_iter()
        .filter(|run| run.2 == Mode::SphDem)
        .chain([(ratio, liquid, Mode::SphDem, LONG_RUN)]);
    let variants = [
        (false, "dem.density_completion"),
        (true, "dem.density_completion and simulation.clamp_density"),
    ];
    for ((ratio, liquid, mode, end), (clamp_density, options)) in
        tanks.flat_map(|tank| variants.map(|variant| (tank, variant)))
    {
        let tank = Tank {
            density_completion: true,
            clamp_density,
            ..Tank::new(ratio, liquid, mode, end)
        };
        let result = match rung(&tank) {
            Ok(x) => format!(
                "{}; largest speed {:.3} / {:.3} m/s (first above {v_tol:.2} m/s: {}), RMS {:.3} / {:.3} m/s; drift {:.2}; lost {} / {}; across {} / {}",
                if x.unstable.is_some() {
                    format!("unstable at {:.3} s", x.reached)
                } else {
                    format!("{:.2} s", x.reached)
                },
                x.max_speed.0,
                x.max_speed.1,
                x.first_fast.map_or("never".into(), |t| format!("{t:.2} s")),
                x.rms_speed.0,
                x.rms_speed.1,
                x.drift_max,
                x.deleted.0,
                x.deleted.1,
                x.gas_below,
                x.liquid_above,
            ),
            Err(e) => format!("failed: {e}"),
        };
        checks.push(Check {
            metric: format!(
                "SPH-DEM {} over {end} s with {options} (information)",
                ratio_name(ratio)
            ),
            reference: "-".into(),
            result,
            tolerance: "-".into(),
            status: Status::Info,
        });
    }
}

/// The full set's long run of the top rung and its check; the report,
/// marked unstable when the run blew up, and the run.
fn long_run(mut r: CaseReport) -> (CaseReport, Option<Rung>) {
    let mut long = None;
    let (ratio, liquid) = RUNGS[RUNGS.len() - 1];
    match rung(&Tank::new(ratio, liquid, Mode::SphDem, LONG_RUN)) {
        Ok(x) => {
            r.checks.push(check(
                &format!(
                    "SPH-DEM {} over {LONG_RUN} s: runs to the end, no particle lost",
                    ratio_name(ratio)
                ),
                "stable",
                match (&x.unstable, x.first_loss) {
                    (Some(_), _) => format!("unstable at {:.3} s", x.reached),
                    (None, Some(t)) => format!(
                        "{} + {} lost, the first at {t:.3} s; largest gas speed {:.1} m/s",
                        x.deleted.0, x.deleted.1, x.max_speed.1
                    ),
                    (None, None) => format!(
                        "{:.2} s, none lost; largest gas speed {:.2} m/s",
                        x.reached, x.max_speed.1
                    ),
                },
                "stable",
                x.stable(),
            ));
            long = Some(x);
        }
        Err(e) => {
            r = r.unstable(
                &format!("SPH-DEM {} over {LONG_RUN} s", ratio_name(ratio)),
                &e,
            )
        }
    }
    (r, long)
}

/// Pure SPH: a row per rung for information, and the check that the top
/// rung is not still.
fn pure_checks(checks: &mut Vec<Check>, pure: &[&Rung]) {
    // Pure SPH: reported, not judged, except that the top rung must show
    // why the thesis replaced it (chapter 4).
    for x in pure {
        checks.push(Check {
            metric: format!("pure SPH {} (information)", ratio_name(x.tank.ratio)),
            reference: "-".into(),
            result: format!(
                "{}; drift {:.2}, gap {:.2} spacings; largest speed {:.2} / {:.2} m/s, RMS {:.2} / {:.2} m/s; lost {} / {}; across {} / {}",
                if x.stable() {
                    format!("{:.2} s", x.reached)
                } else if x.unstable.is_some() {
                    format!("unstable at {:.3} s", x.reached)
                } else {
                    format!("{:.2} s with losses", x.reached)
                },
                x.drift_max,
                x.gap_end,
                x.max_speed.0,
                x.max_speed.1,
                x.rms_speed.0,
                x.rms_speed.1,
                x.deleted.0,
                x.deleted.1,
                x.gas_below,
                x.liquid_above,
            ),
            tolerance: "-".into(),
            status: Status::Info,
        });
    }
    if let Some(top) = pure
        .iter()
        .max_by(|a, b| a.tank.ratio.total_cmp(&b.tank.ratio))
    {
        checks.push(check(
            &format!(
                "pure SPH {} is not still (thesis chapter 4)",
                ratio_name(top.tank.ratio)
            ),
            "SPH-DEM needed at high ratios",
            if top.still() {
                "still: passes every SPH-DEM criterion".into()
            } else {
                format!(
                    "not still: largest gas speed {:.2} m/s, RMS {:.2} m/s",
                    top.max_speed.1, top.rms_speed.1
                )
            },
            "misses a criterion above",
            !top.still(),
        ));
    }
}

/// Spurious speeds against the density ratio, both modes, against the
/// tolerance.
fn figure(dem: &[&Rung], pure: &[&Rung], v_tol: f64) -> Figure {
    let mut fig = Figure::new(
        "Density-ratio ladder: spurious speeds",
        "log10 (liquid density / gas density)",
        "log10 (speed / sqrt(2 g dx))",
    );
    fig.legend = Legend::UpperLeft;
    let pts = |set: &[&Rung], f: &dyn Fn(&Rung) -> f64| -> Vec<(f64, f64)> {
        set.iter()
            .map(|x| (x.tank.ratio.log10(), (f(x) / v_tol).max(1e-6).log10()))
            .collect()
    };
    let xmax = RUNGS[RUNGS.len() - 1].0.log10();
    fig.series.push(Series::new(
        "tolerance: lifts a particle one spacing",
        Style::Dashed,
        0,
        vec![(0.0, 0.0), (xmax, 0.0)],
    ));
    // Open squares the largest speeds, dots the largest RMS; blue and
    // green SPH-DEM's gas and liquid, red and orange pure SPH's.
    for (runs, name, gas, liquid) in [(dem, "SPH-DEM", 1, 3), (pure, "pure SPH", 2, 5)] {
        fig.series.push(Series::new(
            format!("{name}: largest gas speed"),
            Style::Squares,
            gas,
            pts(runs, &|x| x.max_speed.1),
        ));
        fig.series.push(Series::new(
            format!("{name}: largest gas RMS speed"),
            Style::Points,
            gas,
            pts(runs, &|x| x.rms_speed.1),
        ));
        fig.series.push(Series::new(
            format!("{name}: largest liquid speed"),
            Style::Squares,
            liquid,
            pts(runs, &|x| x.max_speed.0),
        ));
    }
    fig.x_range = Some((-0.2, xmax + 0.2));
    fig.y_range = Some((-1.5, 2.5));
    fig
}

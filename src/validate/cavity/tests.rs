use super::report::report;
use super::*;
use crate::signal::{dominant_frequency, spectrum, window_stats};
use crate::validate::Set;
use crate::validate::report::{CaseReport, Status};
use std::f64::consts::PI;

fn sampled(f: impl Fn(f64) -> f64, dt: f64, t_end: f64) -> Vec<(f64, f64)> {
    let n = (t_end / dt).round() as usize;
    (0..=n)
        .map(|k| {
            // Uneven steps, as a CFL-limited run takes.
            let t = k as f64 * dt * (1.0 + 0.2 * (k as f64 * 0.37).sin() / n as f64);
            (t, f(t))
        })
        .collect()
}

#[test]
fn dominant_frequency_finds_a_sine_under_noise_and_a_mean() {
    for f0 in [3.0, 7.3, 12.0, 16.0] {
        let s = sampled(
            |t| 0.02 + 0.005 * (2.0 * PI * f0 * t).sin() + 0.002 * (2.0 * PI * 97.0 * t).sin(),
            6e-4,
            1.0,
        );
        let f = dominant_frequency(&s, F_SEARCH_MAX).unwrap();
        assert!((f - f0).abs() < 0.1, "{f0} Hz found as {f}");
    }
}

#[test]
fn a_drift_reports_a_low_frequency_not_the_first_whole_period() {
    let s = sampled(|t| 0.01 + 0.02 * t, 6e-4, 0.3);
    let f = dominant_frequency(&s, F_SEARCH_MAX).unwrap();
    assert!(f < 1.0 / 0.3, "a drift over 0.3 s found as {f} Hz");
}

#[test]
fn a_constant_series_has_no_frequency() {
    let s = sampled(|_| 0.015, 6e-4, 0.3);
    assert_eq!(dominant_frequency(&s, F_SEARCH_MAX), None);
}

#[test]
fn window_mean_weights_uneven_steps_by_their_length() {
    // 0.1 s at 1 in steps of 0.05, then 0.1 s at 3 in one step.
    let s = vec![(0.0, 0.0), (0.05, 1.0), (0.1, 1.0), (0.2, 3.0)];
    let w = window_stats(&s, (0.0, 0.2));
    assert!((w.mean - 2.0).abs() < 1e-12, "{}", w.mean);
}

fn synthetic(height: f64, speed: f64, depth: f64, window: (f64, f64)) -> Blow {
    Blow {
        height,
        speed,
        momentum_flow: 0.5,
        momentum_number: 0.009,
        band: (0.030, 0.040),
        mean_depth: depth,
        depth_error: 0.0,
        depth_rms: 0.001,
        frequency: Some(5.0),
        spectrum: vec![(5.0, 0.002)],
        series: vec![(0.0, 0.0), (window.1, depth)],
        window,
        accounting: true,
        gas_seeded: 10,
        gas_deleted: 5,
        water_leaked: 0,
        water_particles: 100,
        steps: 10,
        blowing_number: 10.0,
        splash_mass: 0.0,
        ejection_rate: 0.0,
    }
}

#[test]
fn band_ratio_is_one_inside_and_the_edge_ratio_outside() {
    let mut b = synthetic(0.18, 15.0, 0.035, (0.3, 0.6));
    assert_eq!(b.band_ratio(), 1.0);
    assert!(b.in_band());
    b.mean_depth = 0.015;
    assert!((b.band_ratio() - 0.5).abs() < 1e-12);
    assert!(!b.in_band());
    b.mean_depth = 0.0226;
    assert!(b.in_band(), "25 % below K = 6.4's depth is allowed");
    b.mean_depth = 0.0224;
    assert!(!b.in_band());
    b.mean_depth = 0.0499;
    assert!(b.in_band());
    b.mean_depth = 0.0501;
    assert!(!b.in_band());
    assert!((b.band_ratio() - 0.0501 / 0.040).abs() < 1e-12);
}

fn statuses(depths: [f64; 4], window: (f64, f64)) -> Vec<(String, Status)> {
    let blows: Vec<Blow> = SWEEP
        .iter()
        .zip(depths)
        .map(|(&(h, u), d)| synthetic(h, u, d, window))
        .collect();
    let r = report(CaseReport::new("jet-cavity", "t", "s"), &blows, Set::Quick);
    r.checks.into_iter().map(|c| (c.metric, c.status)).collect()
}

fn status(rows: &[(String, Status)], prefix: &str) -> Status {
    rows.iter()
        .find(|r| r.0.starts_with(prefix))
        .unwrap_or_else(|| panic!("no row {prefix}"))
        .1
}

#[test]
fn the_trend_checks_fail_on_depths_that_break_the_trends() {
    let (short, long) = ((0.25, 0.5), (1.0, 2.0));
    let good = statuses([0.020, 0.017, 0.010, 0.035], short);
    assert_eq!(status(&good, "the highest lance"), Status::Pass);
    assert_eq!(status(&good, "depth grows with jet momentum"), Status::Pass);
    assert_eq!(status(&good, "the jet digs a cavity"), Status::Pass);
    assert_eq!(status(&good, "depth falls strictly"), Status::Info);
    assert_eq!(status(&good, FREQUENCY_METRIC), Status::Info);
    assert_eq!(status(&good, BAND_METRIC), Status::Fail);
    let flat = statuses([0.012, 0.017, 0.013, 0.016], short);
    assert_eq!(status(&flat, "the highest lance"), Status::Fail);
    assert_eq!(status(&flat, "depth grows with jet momentum"), Status::Fail);
    let shallow = statuses([0.005, 0.004, 0.003, 0.012], short);
    assert_eq!(status(&shallow, "the jet digs a cavity"), Status::Fail);
    // Over a long window the strict fall and the frequency are checks.
    let swapped = statuses([0.016, 0.017, 0.010, 0.035], long);
    assert_eq!(status(&swapped, "depth falls strictly"), Status::Fail);
    assert_eq!(status(&swapped, "the highest lance"), Status::Pass);
    assert_eq!(status(&swapped, FREQUENCY_METRIC), Status::Pass);
    let inside = statuses([0.035, 0.035, 0.035, 0.035], long);
    assert_eq!(status(&inside, BAND_METRIC), Status::Pass);
}

#[test]
fn the_case_blows_at_the_height_and_speed_asked() {
    let case = parse(&jet_case(0.18, 25.0, 0.6));
    let l = &case.lances[0];
    assert_eq!((l.height, l.speed), (Some(0.18), Some(25.0)));
    assert_eq!(case.simulation.end_time, 0.6);
}

/// The spectrum of a sine gives its amplitude at its frequency.
#[test]
fn a_sines_spectrum_peaks_at_its_frequency_with_its_amplitude() {
    let s: Vec<(f64, f64)> = (0..=2000)
        .map(|i| {
            let t = i as f64 * 1e-3;
            (
                t,
                0.1 + 0.003 * (2.0 * std::f64::consts::PI * 5.0 * t).sin(),
            )
        })
        .collect();
    let sp = spectrum(&s, 40.0);
    let peak = sp.iter().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    assert!((peak.0 - 5.0).abs() < 0.1, "{peak:?}");
    assert!((peak.1 - 0.003).abs() < 0.0003, "{peak:?}");
}

/// The report's figure has three panels: the depths against the band, the
/// depth over time, and the spectrum with a line per sloshing mode; it
/// renders.
#[test]
fn the_report_figure_ends_with_the_spectrum_and_the_sloshing_modes() {
    let mut b = synthetic(0.18, 15.0, 0.035, (0.3, 0.6));
    b.spectrum = (1..80).map(|k| (0.5 * k as f64, 1e-3 / k as f64)).collect();
    let r = report(CaseReport::new("jet-cavity", "t", "s"), &[b], Set::Quick);
    let fig = r.figure.expect("a figure");
    let spectrum = fig
        .below
        .as_ref()
        .and_then(|f| f.below.as_ref())
        .expect("three panels");
    let modes = spectrum
        .series
        .iter()
        .filter(|s| s.label.starts_with("sloshing"))
        .count();
    assert_eq!(modes, 4);
    assert!(spectrum.series.iter().any(|s| s.points.len() == 79));
    let dir = std::env::temp_dir().join(format!("sphdem-cavity-fig-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    crate::plot::render(&fig, &dir.join("jet-cavity.png")).unwrap();
    assert!(dir.join("jet-cavity.png").metadata().unwrap().len() > 1000);
}

/// Air at 20 m/s on water: N_B = 1.2 x 400 / (2 sqrt(0.0728 x 9.81 x 998))
/// = 8.99; it grows with the square of the speed.
#[test]
fn the_blowing_number_is_the_jets_dynamic_pressure_over_the_capillary_one() {
    let nb = blowing_number(1.2, 20.0, SIGMA_WATER, 9.81, 998.0);
    assert!((nb - 8.99).abs() < 0.01, "{nb}");
    let twice = blowing_number(1.2, 40.0, SIGMA_WATER, 9.81, 998.0);
    assert!((twice / nb - 4.0).abs() < 1e-12);
}

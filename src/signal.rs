//! Statistics of a series sampled at uneven steps (sphdem's steps follow
//! the CFL limit): windowed time means, their error, the amplitude
//! spectrum and the dominant frequency.

use std::f64::consts::PI;

/// The samples with window.0 < t <= window.1.
pub fn windowed(series: &[(f64, f64)], window: (f64, f64)) -> Vec<(f64, f64)> {
    series
        .iter()
        .filter(|p| p.0 > window.0 && p.0 <= window.1 + 1e-12)
        .copied()
        .collect()
}

/// Time average of a sampled series: each sample holds for the step that
/// ended at it (sphdem's steps vary with the CFL limit).
fn time_mean(samples: &[(f64, f64)], t_before: f64) -> f64 {
    let (mut sum, mut span, mut t0) = (0.0, 0.0, t_before);
    for &(t, v) in samples {
        sum += v * (t - t0);
        span += t - t0;
        t0 = t;
    }
    if span > 0.0 { sum / span } else { 0.0 }
}

pub struct WindowStats {
    pub mean: f64,
    pub error: f64,
    pub rms: f64,
}

/// Time-averaged mean over `window`, its standard error from the means of
/// the window's four quarters (correlated samples within a quarter count
/// once), and the RMS about the mean.
pub fn window_stats(series: &[(f64, f64)], window: (f64, f64)) -> WindowStats {
    let all = windowed(series, window);
    let mean = time_mean(&all, window.0);
    let quarter = (window.1 - window.0) / 4.0;
    let q: Vec<f64> = (0..4)
        .map(|k| {
            let w = (
                window.0 + k as f64 * quarter,
                window.0 + (k + 1) as f64 * quarter,
            );
            time_mean(&windowed(series, w), w.0)
        })
        .collect();
    let qm = q.iter().sum::<f64>() / 4.0;
    let var = q.iter().map(|x| (x - qm).powi(2)).sum::<f64>() / 3.0;
    let rms =
        (all.iter().map(|p| (p.1 - mean).powi(2)).sum::<f64>() / all.len().max(1) as f64).sqrt();
    WindowStats {
        mean,
        error: (var / 4.0).sqrt(),
        rms,
    }
}

/// Power of the mean-removed series at frequency `f` (Hz): the squared
/// magnitude of sum (v_i - mean) e^(-2 pi i f t_i) dt_i, which the uneven
/// steps of the run allow (a uniform DFT would need resampling).
fn power(samples: &[(f64, f64)], mean: f64, f: f64) -> f64 {
    let (mut re, mut im) = (0.0, 0.0);
    let mut t0 = samples.first().map_or(0.0, |p| p.0);
    for (k, &(t, v)) in samples.iter().enumerate() {
        let dt = if k == 0 {
            samples.get(1).map_or(0.0, |p| p.0 - t)
        } else {
            t - t0
        };
        t0 = t;
        let (s, c) = (2.0 * PI * f * t).sin_cos();
        re += (v - mean) * c * dt;
        im -= (v - mean) * s * dt;
    }
    re * re + im * im
}

/// The periodogram of a sampled series with its mean removed, on a grid
/// from 1/(8 T) to `f_max` in steps of 1/(8 T) (zero-padded eight times, T
/// the series' duration): (the grid step, the power at each frequency).
/// `None` for a constant or too short series.
fn periodogram(samples: &[(f64, f64)], f_max: f64) -> Option<(f64, Vec<f64>)> {
    if samples.len() < 4 {
        return None;
    }
    let span = samples[samples.len() - 1].0 - samples[0].0;
    if span <= 0.0 {
        return None;
    }
    let (lo, hi) = samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    let range = hi - lo;
    if range.is_nan() || range <= 1e-12 * hi.abs().max(lo.abs()) {
        return None;
    }
    let mean = time_mean(&samples[1..], samples[0].0);
    let df = 1.0 / (8.0 * span);
    let n = (f_max / df).floor() as usize;
    let p = (1..=n)
        .map(|k| power(samples, mean, k as f64 * df))
        .collect();
    Some((df, p))
}

/// The amplitude spectrum of a sampled series, mean removed: (f in Hz,
/// 2 |X(f)| / T), which is a sinusoid's amplitude at its own frequency.
/// Empty for a constant or too short series.
pub fn spectrum(samples: &[(f64, f64)], f_max: f64) -> Vec<(f64, f64)> {
    let Some((df, p)) = periodogram(samples, f_max) else {
        return Vec::new();
    };
    let span = 1.0 / (8.0 * df);
    p.iter()
        .enumerate()
        .map(|(k, &pk)| ((k + 1) as f64 * df, 2.0 * pk.sqrt() / span))
        .collect()
}

/// The dominant frequency of a sampled series with its mean removed: the
/// peak of its periodogram, refined by a parabola through the peak and its
/// neighbours. A slow drift shows up as a peak below 1/T, so a series too
/// short for its oscillation reports a low frequency rather than the lowest
/// whole period. `None` for a constant or too short series.
pub fn dominant_frequency(samples: &[(f64, f64)], f_max: f64) -> Option<f64> {
    let (df, p) = periodogram(samples, f_max)?;
    let (k, &best) = p.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))?;
    if best <= 0.0 {
        return None;
    }
    let mut f = (k + 1) as f64 * df;
    if k > 0 && k + 1 < p.len() {
        let (a, b, c) = (p[k - 1], p[k], p[k + 1]);
        let d = a - 2.0 * b + c;
        if d < 0.0 {
            f += 0.5 * df * (a - c) / d;
        }
    }
    Some(f)
}

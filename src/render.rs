//! Pictures of a run without scripts: `sphdem render` draws snapshot frames
//! (and an animated GIF) from the CSV snapshots, `sphdem plot` draws the
//! diagnostics time series, and `run` leaves a preview of its last snapshot.

use crate::Real;
use crate::io::{ParticleRow, read_particle_csv};
use crate::plot::{self, FAMILY, Figure, Legend, Series, Style};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Which projection a frame shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum View {
    /// Every particle, seen along y (x across, z up).
    Side,
    /// Every particle, seen from above (x across, y up).
    Top,
    /// A slab through the vessel axis (|y - y_axis| below one spacing), seen
    /// along y: bath, cavity and jet without the particles in front.
    Cut,
}

/// What the particle colour shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Colour {
    /// One colour per phase.
    Phase,
    /// |v|, on a colour bar.
    Speed,
    /// Pressure, on a colour bar.
    Pressure,
}

#[derive(Clone, Copy, Debug)]
pub struct Options {
    pub view: View,
    pub colour: Colour,
    /// Width of a frame in pixels (the height follows the domain).
    pub width: u32,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            view: View::Cut,
            colour: Colour::Phase,
            width: 900,
        }
    }
}

/// One snapshot: its step and every phase's file, in the case's phase order.
pub struct Snapshot {
    pub step: u64,
    pub files: Vec<(String, PathBuf)>,
}

/// What a run folder holds for pictures: the phase names (case order), the
/// largest particle spacing (the cut's half-width), the time of each step,
/// the snapshots and the walls.
pub struct RunFiles {
    pub phases: Vec<String>,
    pub spacing: Real,
    /// Simulated time of each step, from diagnostics.csv.
    pub times: BTreeMap<u64, f64>,
    pub snapshots: Vec<Snapshot>,
    pub walls: Option<PathBuf>,
}

/// Finds the CSV snapshots of a run folder (written with `output.format`
/// containing "csv").
pub fn scan(run: &Path) -> Result<RunFiles, String> {
    let settings = run.join("settings.toml");
    let case = crate::case::load(&settings, &[]).map_err(|e| e.to_string())?;
    let phases: Vec<String> = case.phases.iter().map(|p| p.name.clone()).collect();
    let spacing = case.phases.iter().map(|p| p.spacing).fold(0.0, Real::max);
    let csv = run.join("csv");
    let entries = std::fs::read_dir(&csv).map_err(|e| {
        format!(
            "{}: {e} (pictures are drawn from the CSV snapshots: add \"csv\" to output.format)",
            csv.display()
        )
    })?;
    let mut by_step: BTreeMap<u64, Vec<(String, PathBuf)>> = BTreeMap::new();
    for entry in entries.flatten() {
        let path = entry.path();
        let Some(stem) = path.file_stem().and_then(|s| s.to_str()) else {
            continue;
        };
        let Some((phase, step)) = stem.rsplit_once('_') else {
            continue;
        };
        if path.extension().is_none_or(|e| e != "csv") || !phases.iter().any(|p| p == phase) {
            continue;
        }
        if let Ok(step) = step.parse::<u64>() {
            by_step
                .entry(step)
                .or_default()
                .push((phase.to_string(), path));
        }
    }
    let order = |name: &str| phases.iter().position(|p| p == name).unwrap_or(usize::MAX);
    let snapshots = by_step
        .into_iter()
        .map(|(step, mut files)| {
            files.sort_by_key(|(p, _)| order(p));
            Snapshot { step, files }
        })
        .collect::<Vec<_>>();
    if snapshots.is_empty() {
        return Err(format!("{}: no snapshots found", csv.display()));
    }
    let walls = Some(csv.join("boundary.csv")).filter(|p| p.exists());
    let mut times = BTreeMap::new();
    if let Ok(text) = std::fs::read_to_string(run.join("diagnostics.csv")) {
        for line in text.lines().skip(1) {
            let mut f = line.split(',');
            if let (Some(Ok(step)), Some(Ok(t))) =
                (f.next().map(str::parse), f.next().map(str::parse))
            {
                times.insert(step, t);
            }
        }
    }
    Ok(RunFiles {
        phases,
        spacing,
        times,
        snapshots,
        walls,
    })
}

/// Particles of one frame, projected: (phase index or usize::MAX for walls,
/// 2-D point, the coloured quantity).
struct Frame {
    points: Vec<(usize, (f64, f64), f64)>,
    range: ((f64, f64), (f64, f64)),
}

fn project(
    files: &RunFiles,
    snap: &Snapshot,
    walls: &[ParticleRow],
    opts: &Options,
) -> Result<Frame, String> {
    let mut rows: Vec<(usize, ParticleRow)> = Vec::new();
    for (phase, path) in &snap.files {
        let index = files.phases.iter().position(|p| p == phase).unwrap_or(0);
        rows.extend(read_particle_csv(path)?.into_iter().map(|r| (index, r)));
    }
    rows.extend(walls.iter().map(|r| (usize::MAX, *r)));
    // The vessel axis: the middle of the walls in y (of everything without walls).
    let (y_lo, y_hi) = rows
        .iter()
        .filter(|(i, _)| walls.is_empty() || *i == usize::MAX)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (_, r)| {
            (a.min(r.pos[1]), b.max(r.pos[1]))
        });
    let y_axis = 0.5 * (y_lo + y_hi);
    let half = files.spacing.max(1e-12);
    let mut points = Vec::with_capacity(rows.len());
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for (index, r) in &rows {
        let p = match opts.view {
            View::Top => (r.pos[0], r.pos[1]),
            View::Side | View::Cut => (r.pos[0], r.pos[2]),
        };
        for (k, v) in [p.0, p.1].into_iter().enumerate() {
            lo[k] = lo[k].min(v);
            hi[k] = hi[k].max(v);
        }
        if opts.view == View::Cut && (r.pos[1] - y_axis).abs() > half {
            continue;
        }
        let value = match opts.colour {
            Colour::Phase => 0.0,
            Colour::Speed => (r.vel[0].powi(2) + r.vel[1].powi(2) + r.vel[2].powi(2)).sqrt(),
            Colour::Pressure => r.pressure.unwrap_or(0.0),
        };
        points.push((*index, p, value));
    }
    if !lo[0].is_finite() {
        return Err(format!("step {}: no particles to draw", snap.step));
    }
    let pad = 0.03 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
    Ok(Frame {
        points,
        range: ((lo[0] - pad, hi[0] + pad), (lo[1] - pad, hi[1] + pad)),
    })
}

/// A colour map from dark blue through green to yellow (after viridis).
fn ramp(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    } * (STOPS.len() - 1) as f64;
    let k = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |x: f64, y: f64| (x + f * (y - x)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

const WALL: RGBColor = RGBColor(170, 170, 170);

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    files: &RunFiles,
    snap: &Snapshot,
    frame: &Frame,
    opts: &Options,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let (chart_area, bar_area) = if opts.colour == Colour::Phase {
        (root.clone(), None)
    } else {
        let (a, b) = root.split_horizontally(root.dim_in_pixel().0 - 110);
        (a, Some(b))
    };
    let ((x0, x1), (y0, y1)) = frame.range;
    let caption = caption(files, snap, opts);
    let mut chart = ChartBuilder::on(&chart_area)
        .caption(caption, (FAMILY, 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|x| e(&x))?;
    let y_name = if opts.view == View::Top {
        "y (m)"
    } else {
        "z (m)"
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc(y_name)
        .label_style((FAMILY, 15))
        .axis_desc_style((FAMILY, 17))
        .draw()
        .map_err(|x| e(&x))?;
    // Pixel radius of one spacing, at least a pixel.
    let px = chart_area.dim_in_pixel().0 as f64 / (x1 - x0);
    let radius = ((0.5 * files.spacing * px).round() as i32).clamp(1, 6);
    let (min, max) = value_range(frame);
    let scale = |v: f64| {
        if max > min {
            (v - min) / (max - min)
        } else {
            0.0
        }
    };
    let walls = frame.points.iter().filter(|p| p.0 == usize::MAX);
    chart
        .draw_series(walls.map(|p| Circle::new(p.1, radius, WALL.filled())))
        .map_err(|x| e(&x))?
        .label("walls")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, WALL.filled()));
    for (index, name) in files.phases.iter().enumerate() {
        let colour = plot::color(index + 1);
        let mine = frame.points.iter().filter(|p| p.0 == index);
        let series = chart
            .draw_series(mine.map(|p| {
                let c = match opts.colour {
                    Colour::Phase => colour,
                    _ => ramp(scale(p.2)),
                };
                Circle::new(p.1, radius, c.filled())
            }))
            .map_err(|x| e(&x))?;
        if opts.colour == Colour::Phase {
            series
                .label(name.as_str())
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font((FAMILY, 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|x| e(&x))?;
    if let Some(bar) = bar_area {
        draw_colour_bar(&bar, opts, min, max)?;
    }
    Ok(())
}

/// The frame's caption: the step, its time when known, and the view.
fn caption(files: &RunFiles, snap: &Snapshot, opts: &Options) -> String {
    let time = files.times.get(&snap.step);
    let view = match opts.view {
        View::Side => "side",
        View::Top => "top",
        View::Cut => "cut through the axis",
    };
    match time {
        Some(t) => format!("step {}, t = {t:.4} s ({view})", snap.step),
        None => format!("step {} ({view})", snap.step),
    }
}

/// The smallest and largest coloured value of the particles (walls left out).
fn value_range(frame: &Frame) -> (f64, f64) {
    let max = frame
        .points
        .iter()
        .filter(|p| p.0 != usize::MAX)
        .map(|p| p.2)
        .fold(0.0, f64::max);
    let min = frame
        .points
        .iter()
        .filter(|p| p.0 != usize::MAX)
        .map(|p| p.2)
        .fold(max, f64::min);
    (min, max)
}

/// The colour bar: the ramp from `min` (bottom) to `max` (top), the
/// quantity and its unit.
fn draw_colour_bar<DB: DrawingBackend>(
    bar: &DrawingArea<DB, Shift>,
    opts: &Options,
    min: f64,
    max: f64,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let (unit, name) = match opts.colour {
        Colour::Speed => ("m/s", "speed"),
        _ => ("Pa", "pressure"),
    };
    let h = bar.dim_in_pixel().1;
    let (top, bottom) = (60, h as i32 - 60);
    for y in top..bottom {
        let t = (bottom - y) as f64 / (bottom - top) as f64;
        bar.draw(&Rectangle::new([(15, y), (40, y + 1)], ramp(t).filled()))
            .map_err(|x| e(&x))?;
    }
    let label = |v: f64| {
        if v.abs() >= 1e4 || (v != 0.0 && v.abs() < 1e-2) {
            format!("{v:.2e}")
        } else {
            format!("{v:.3}")
        }
    };
    let style = (FAMILY, 14).into_font();
    bar.draw(&Text::new(
        format!("{name} ({unit})"),
        (5, 30),
        style.clone(),
    ))
    .map_err(|x| e(&x))?;
    bar.draw(&Text::new(label(max), (44, top - 6), style.clone()))
        .map_err(|x| e(&x))?;
    bar.draw(&Text::new(label(min), (44, bottom - 6), style))
        .map_err(|x| e(&x))?;
    Ok(())
}

/// The frame widths `sphdem render --width` takes, in pixels.
pub const WIDTHS: std::ops::RangeInclusive<i64> = 200..=4000;

/// Frame size for a domain range: `width` across, the height to match (within limits).
fn frame_size(range: ((f64, f64), (f64, f64)), opts: &Options) -> (u32, u32) {
    let ((x0, x1), (y0, y1)) = range;
    let aspect = ((y1 - y0) / (x1 - x0)).clamp(0.3, 2.5);
    let extra = if opts.colour == Colour::Phase { 0 } else { 110 };
    let plot_w = opts.width.saturating_sub(extra).max(200);
    (plot_w + extra, ((plot_w - 80) as f64 * aspect) as u32 + 100)
}

/// The walls of a run (drawn in every frame), none without boundary.csv.
fn read_walls(files: &RunFiles) -> Result<Vec<ParticleRow>, String> {
    match &files.walls {
        Some(p) => read_particle_csv(p),
        None => Ok(Vec::new()),
    }
}

/// Runs `draw` on a temporary file next to `out` (with `out`'s extension,
/// which picks the encoder) and renames it to `out`: a picture is whole or
/// absent.
fn write_via_temp(
    out: &Path,
    draw: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), String> {
    let ext = out.extension().and_then(|e| e.to_str()).unwrap_or("png");
    let tmp = out.with_extension(format!("tmp.{ext}"));
    let result = draw(&tmp).and_then(|()| std::fs::rename(&tmp, out).map_err(|x| x.to_string()));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(|m| format!("{}: {m}", out.display()))
}

/// Draws one snapshot to `out` (PNG).
pub fn render_png(
    files: &RunFiles,
    snap: &Snapshot,
    opts: &Options,
    out: &Path,
) -> Result<(), String> {
    plot::register()?;
    let frame = project(files, snap, &read_walls(files)?, opts)?;
    let size = frame_size(frame.range, opts);
    write_via_temp(out, |tmp| {
        let root = BitMapBackend::new(tmp, size).into_drawing_area();
        draw(&root, files, snap, &frame, opts)?;
        root.present().map_err(|x| x.to_string())
    })
}

/// Draws every snapshot into one animated GIF at `out` (`delay_ms` per frame).
pub fn render_gif(
    files: &RunFiles,
    opts: &Options,
    delay_ms: u32,
    out: &Path,
) -> Result<(), String> {
    plot::register()?;
    let walls = read_walls(files)?;
    let first = project(files, &files.snapshots[0], &walls, opts)?;
    let size = frame_size(first.range, opts);
    write_via_temp(out, |tmp| {
        let root = BitMapBackend::gif(tmp, size, delay_ms)
            .map_err(|x| x.to_string())?
            .into_drawing_area();
        for snap in &files.snapshots {
            let mut frame = project(files, snap, &walls, opts)?;
            // One frame of reference for the whole film: the first frame's.
            frame.range = first.range;
            draw(&root, files, snap, &frame, opts)?;
            root.present().map_err(|x| x.to_string())?;
        }
        Ok(())
    })
}

/// The diagnostics time series of a run, as PNGs next to diagnostics.csv:
/// particle counts, kinetic energy and (with a lance) the cavity. Returns
/// the files written.
pub fn plot_diagnostics(run: &Path) -> Result<Vec<PathBuf>, String> {
    let path = run.join("diagnostics.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let (header, rows) = csv_fields(&path, &text)?;
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for fields in rows {
        for (c, f) in columns.iter_mut().zip(fields) {
            c.push(f.trim().parse().unwrap_or(f64::NAN));
        }
    }
    let col = |name: &str| header.iter().position(|h| *h == name).map(|i| &columns[i]);
    let time = col("time").ok_or_else(|| format!("{}:1: no `time` column", path.display()))?;
    let series = |names: &[&str]| -> Vec<Series> {
        names
            .iter()
            .enumerate()
            .filter_map(|(k, name)| {
                col(name).map(|v| {
                    Series::new(
                        *name,
                        Style::Line,
                        k + 1,
                        time.iter().copied().zip(v.iter().copied()).collect(),
                    )
                })
            })
            .collect()
    };
    let mut written = Vec::new();
    let mut figure = |file: &str, title: &str, y: &str, names: Vec<&str>| -> Result<(), String> {
        let s = series(&names);
        if s.is_empty() {
            return Ok(());
        }
        let mut fig = Figure::new(title, "time (s)", y);
        fig.series = s;
        fig.legend = Legend::UpperRight;
        let out = run.join(file);
        plot::render(&fig, &out)?;
        written.push(out);
        Ok(())
    };
    let counts: Vec<&str> = header
        .iter()
        .copied()
        .filter(|h| {
            h.starts_with("n_")
                && !h.starts_with("n_deleted")
                && !h.starts_with("n_seeded")
                && !h.starts_with("n_leaked")
        })
        .collect();
    figure(
        "plot_particles.png",
        "Particles per phase",
        "particles",
        counts,
    )?;
    let energy: Vec<&str> = header
        .iter()
        .copied()
        .filter(|h| h.starts_with("kinetic_energy"))
        .collect();
    figure(
        "plot_kinetic_energy.png",
        "Kinetic energy",
        "kinetic energy (J)",
        energy,
    )?;
    if col("cavity_depth").is_some() {
        figure(
            "plot_cavity.png",
            "Cavity under the lance",
            "length (m)",
            vec!["cavity_depth", "cavity_radius", "splash"],
        )?;
    }
    let bands = nozzle_bands(run)?;
    let mut fig = Figure::new(
        "Cavity depth where each nozzle lands, and its Banks-Chandrasekhara band",
        "time (s)",
        "cavity depth (m)",
    );
    fig.legend = Legend::UpperRight;
    let t_end = time.iter().copied().fold(0.0, f64::max);
    let mut drawn: Vec<(f64, f64)> = Vec::new();
    for (k, (name, band)) in bands.iter().enumerate() {
        let Some(depth) = col(name) else { continue };
        let color = k + 1;
        fig.series.push(Series::new(
            nozzle_label(name),
            Style::Line,
            color,
            time.iter().copied().zip(depth.iter().copied()).collect(),
        ));
        // Nozzles of one lance share a band: draw each band once.
        if let Some((lo, hi)) = *band
            && !drawn.contains(&(lo, hi))
        {
            drawn.push((lo, hi));
            for (kk, d) in [("6.4", lo), ("7.8", hi)] {
                fig.series.push(Series::new(
                    format!("B-C K = {kk}"),
                    Style::Dashed,
                    color,
                    vec![(0.0, d), (t_end, d)],
                ));
            }
        }
    }
    if !fig.series.is_empty() {
        let out = run.join("plot_nozzle_depths.png");
        plot::render(&fig, &out)?;
        written.push(out);
    }
    if let Some(fig) = profile_figure(run)? {
        let out = run.join("plot_cavity_profile.png");
        plot::render(&fig, &out)?;
        written.push(out);
    }
    let depths: Vec<(String, Vec<f64>)> = bands
        .iter()
        .filter_map(|(name, _)| Some((name.clone(), col(name)?.clone())))
        .collect();
    let still = col("still_level").and_then(|v| v.iter().copied().find(|x| x.is_finite()));
    if let Some(level) = still
        && let Some(fig) = spectrum_figure(run, time, &depths, level)?
    {
        let out = run.join("plot_cavity_spectrum.png");
        plot::render(&fig, &out)?;
        written.push(out);
    }
    if let Some(fig) = mixing_figure(run, time, &header, &columns)? {
        let out = run.join("plot_mixing.png");
        plot::render(&fig, &out)?;
        written.push(out);
    }
    Ok(written)
}

/// Each probe's reading over the probed phase's mean tracer against time,
/// with the mixing time's band about 1 (`[mixing]` of the run's
/// settings). `None` for a run without probes.
fn mixing_figure(
    run: &Path,
    time: &[f64],
    header: &[&str],
    columns: &[Vec<f64>],
) -> Result<Option<Figure>, String> {
    // A folder without settings (or of an sphdem older than the tracer)
    // has no probes.
    let path = run.join("settings.toml");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(None);
    };
    let Some(m) = crate::case::parse_settings("settings.toml", &text, &[])
        .ok()
        .and_then(|c| c.mixing)
    else {
        return Ok(None);
    };
    let col = |name: &str| header.iter().position(|h| *h == name).map(|i| &columns[i]);
    let Some(mean) = col(&format!("tracer_mean_{}", m.phase)) else {
        return Ok(None);
    };
    let mut fig = Figure::new(
        format!(
            "Tracer of `{}` at the probes, over the bath's mean",
            m.phase
        ),
        "time (s)",
        "probe reading / mean",
    );
    fig.legend = Legend::UpperRight;
    for k in 0..m.probes.len() {
        let Some(reading) = col(&format!("probe_{k}")) else {
            continue;
        };
        let points = time
            .iter()
            .zip(reading.iter().zip(mean))
            .map(|(&t, (&c, &mean))| (t, c / mean))
            .collect();
        fig.series.push(Series::new(
            format!("probe {k}"),
            Style::Line,
            k + 1,
            points,
        ));
    }
    let t_end = time.iter().copied().fold(0.0, f64::max);
    for edge in [1.0 - m.band, 1.0 + m.band] {
        fig.series.push(Series::new(
            format!("{edge:.2}"),
            Style::Dashed,
            0,
            vec![(0.0, edge), (t_end, edge)],
        ));
    }
    Ok(Some(fig))
}

/// A nozzle's depth column as a legend label: "lance0 nozzle1".
fn nozzle_label(column: &str) -> String {
    column.trim_start_matches("cavity_depth_").replace('_', " ")
}

/// Highest frequency of the cavity spectrum (Hz): above the 3-16 Hz of
/// published water models.
const SPECTRUM_F_MAX: f64 = 20.0;

/// Sloshing modes marked on the cavity spectrum, at most.
const MODES_MARKED: usize = 6;

/// The amplitude spectrum of each nozzle's cavity depth over the second
/// half of the run, up to the snapshots' Nyquist frequency, with the
/// vessel's sloshing modes (the bath's surface at `level`) marked, so that
/// the cavity's own oscillation can be told from the bath's sloshing.
/// `None` with fewer than four snapshots in that half.
fn spectrum_figure(
    run: &Path,
    time: &[f64],
    depths: &[(String, Vec<f64>)],
    level: f64,
) -> Result<Option<Figure>, String> {
    let t_end = time.iter().copied().fold(0.0, f64::max);
    let from = time.partition_point(|&t| t <= 0.5 * t_end);
    let window = &time[from..];
    if window.len() < 4 {
        return Ok(None);
    }
    let step = (window[window.len() - 1] - window[0]) / (window.len() - 1) as f64;
    let f_max = SPECTRUM_F_MAX.min(0.5 / step);
    let spectra: Vec<(String, Vec<(f64, f64)>)> = depths
        .iter()
        .map(|(name, depth)| {
            let samples: Vec<(f64, f64)> = window
                .iter()
                .zip(&depth[from..])
                .filter(|p| p.1.is_finite())
                .map(|(&t, &d)| (t, 1e3 * d))
                .collect();
            (nozzle_label(name), crate::signal::spectrum(&samples, f_max))
        })
        .filter(|s| !s.1.is_empty())
        .collect();
    if spectra.is_empty() {
        return Ok(None);
    }
    let case = crate::case::load(&run.join("settings.toml"), &[]).map_err(|e| e.to_string())?;
    let g = case.simulation.gravity_norm();
    let (tank, modes) = crate::vessel::Vessel::of(&case)
        .sloshing_modes(level, g, f_max)
        .unwrap_or_else(|| ("no vessel with a free surface".into(), Vec::new()));
    let marks: Vec<(String, f64)> = modes
        .into_iter()
        .take(MODES_MARKED)
        .map(|((m, n), f)| (format!("sloshing ({m}, {n}) {f:.2} Hz"), f))
        .collect();
    let mut fig = Figure::spectra(
        format!("Cavity depth spectrum, {:.2}-{t_end:.2} s", window[0]),
        "amplitude (mm)",
        spectra,
        &marks,
    );
    fig.x_label = format!("frequency (Hz); dashed: sloshing of {tank}");
    Ok(Some(fig))
}

/// Snapshots drawn in the profile figure, at most.
const PROFILES_DRAWN: usize = 6;

/// The surface about where lance 0's nozzle 0 lands, relative to the still
/// level, at up to `PROFILES_DRAWN` snapshots spread over the run (from
/// `cavity/profile_<step>.csv`); `None` without them.
fn profile_figure(run: &Path) -> Result<Option<Figure>, String> {
    let Ok(dir) = std::fs::read_dir(run.join(crate::run::PROFILE_DIR)) else {
        return Ok(None);
    };
    let mut files: Vec<PathBuf> = dir
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    if files.is_empty() {
        return Ok(None);
    }
    files.sort();
    let stride = files.len().div_ceil(PROFILES_DRAWN);
    let mut fig = Figure::new(
        "Cavity profile where lance 0, nozzle 0 lands",
        "distance from the landing point (m)",
        "surface height over the still level (m)",
    );
    fig.legend = Legend::LowerRight;
    for (k, path) in files.iter().rev().step_by(stride).rev().enumerate() {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let (header, rows) = csv_fields(path, &text)?;
        let at = |name: &str| {
            header
                .iter()
                .position(|h| *h == name)
                .ok_or_else(|| format!("{}:1: no `{name}` column", path.display()))
        };
        let (l, n, t, r, d) = (
            at("lance")?,
            at("nozzle")?,
            at("time")?,
            at("distance")?,
            at("depth")?,
        );
        let first = rows.iter().filter(|f| f[l] == "0" && f[n] == "0");
        let time: f64 = first
            .clone()
            .next()
            .and_then(|f| f[t].parse().ok())
            .unwrap_or(f64::NAN);
        let points = first
            .filter_map(|f| Some((f[r].parse::<f64>().ok()?, -f[d].parse::<f64>().ok()?)))
            .collect();
        fig.series.push(Series::new(
            format!("t = {time:.2} s"),
            Style::Line,
            k + 1,
            points,
        ));
    }
    Ok(Some(fig))
}

/// The header and the rows of a CSV file's `text`, split at commas; a row
/// whose field count differs from the header's is an error naming its line.
type Fields<'a> = (Vec<&'a str>, Vec<Vec<&'a str>>);

fn csv_fields<'a>(path: &Path, text: &'a str) -> Result<Fields<'a>, String> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| format!("{}:1: empty file", path.display()))?
        .split(',')
        .collect();
    let mut rows = Vec::new();
    for (ln, line) in lines.enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != header.len() {
            return Err(format!(
                "{}:{}: {} fields, the header has {}",
                path.display(),
                ln + 2,
                fields.len(),
                header.len()
            ));
        }
        rows.push(fields);
    }
    Ok((header, rows))
}

/// A nozzle's depth column in diagnostics.csv and its Banks-Chandrasekhara
/// band (K = 6.4, K = 7.8), if it lands.
type NozzleBand = (String, Option<(f64, f64)>);

/// Every nozzle's of `nozzles.csv`; empty without the file.
fn nozzle_bands(run: &Path) -> Result<Vec<NozzleBand>, String> {
    let path = run.join(crate::run::NOZZLES_FILE);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(Vec::new());
    };
    let (header, rows) = csv_fields(&path, &text)?;
    let at = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("{}:1: no `{name}` column", path.display()))
    };
    let (l, n, lo, hi) = (
        at("lance")?,
        at("nozzle")?,
        at("depth_k6.4")?,
        at("depth_k7.8")?,
    );
    let mut out = Vec::new();
    for f in rows {
        let band = f[lo].parse().ok().zip(f[hi].parse().ok());
        out.push((format!("cavity_depth_lance{}_nozzle{}", f[l], f[n]), band));
    }
    Ok(out)
}

//! Pictures: the preview `run` leaves, `render` frames and films, `plot`.

mod common;

use common::{sphdem, tempdir};
use std::path::{Path, PathBuf};

/// Pixels of exactly this colour.
fn count(path: &Path, rgb: [u8; 3]) -> usize {
    let img = image::open(path).unwrap().to_rgb8();
    img.pixels().filter(|p| p.0 == rgb).count()
}

/// A short dam break: 6,400 water particles in a box, three snapshots.
fn short_run(dir: &Path, extra: &[&str]) -> PathBuf {
    assert!(sphdem(&["init", "dam-break", "."], dir).status.success());
    let mut args = vec![
        "run",
        "dam-break.toml",
        "--set",
        "simulation.end_time=0.002",
        "--set",
        "simulation.output_interval=0.001",
        "--quiet",
    ];
    args.extend_from_slice(extra);
    let o = sphdem(&args, dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    dir.join("runs/dam-break")
}

const WATER: [u8; 3] = [31, 119, 180];
const WALL: [u8; 3] = [170, 170, 170];

#[test]
fn run_leaves_a_preview_of_the_water_column_and_render_draws_every_snapshot() {
    let dir = tempdir("render-frames");
    let out = short_run(&dir, &[]);
    let preview = out.join("preview.png");
    // The cut through the tank shows the water column and the walls.
    let water = count(&preview, WATER);
    assert!(water > 5_000, "water pixels in the preview: {water}");
    assert!(count(&preview, WALL) > 1_000);

    let o = sphdem(
        &[
            "render",
            "runs/dam-break",
            "--view",
            "side",
            "--color",
            "speed",
            "--movie",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let frames: Vec<_> = std::fs::read_dir(out.join("render"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    assert_eq!(frames.len(), 3, "one frame per snapshot: {frames:?}");
    // Coloured by speed, the frames use the ramp, not the phase colour.
    // At t = 0 the column is at rest: all of it at the bottom of the ramp.
    let first = frames.iter().min().unwrap();
    assert_eq!(count(first, WATER), 0);
    let dark = count(first, [68, 1, 84]);
    assert!(
        dark > 5_000,
        "water at rest: {dark} pixels at the bottom of the ramp"
    );
    // Once it falls, the speeds spread over the ramp.
    let last = image::open(frames.iter().max().unwrap()).unwrap().to_rgb8();
    let shades: std::collections::BTreeSet<[u8; 3]> = last
        .pixels()
        .map(|p| p.0)
        .filter(|c| c[0] != c[1] || c[1] != c[2])
        .collect();
    assert!(
        shades.len() > 20,
        "{} colours in the falling column",
        shades.len()
    );
    let gif = std::fs::read(out.join("render/movie.gif")).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");

    let o = sphdem(&["plot", "runs/dam-break"], &dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for name in ["plot_particles.png", "plot_kinetic_energy.png"] {
        let img = image::open(out.join(name)).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), (960, 640));
    }
}

/// An image too large to allocate, or too small to hold a plot, is refused
/// before anything is read or drawn (issue 17: 1e8 px panicked inside the
/// plotting library, 1e6 px asked for 9.7 GB, 0 and 1 px gave 200 px).
#[test]
fn render_refuses_a_frame_width_out_of_range() {
    let dir = tempdir("render-width");
    let out = short_run(&dir, &["--no-preview"]);
    for width in ["100000000", "1000000", "4001", "0", "1", "199"] {
        let o = sphdem(&["render", "runs/dam-break", "--width", width], &dir);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "--width {width}: {err}");
        assert!(
            err.contains("--width") && err.contains("200..=4000"),
            "--width {width}: {err}"
        );
        assert!(
            !out.join("render").exists(),
            "--width {width} drew something"
        );
    }
    let o = sphdem(
        &["render", "runs/dam-break", "--width", "200", "--step", "0"],
        &dir,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn render_without_csv_snapshots_says_what_to_turn_on() {
    let dir = tempdir("render-nocsv");
    let out = short_run(&dir, &["--set", "output.format=[\"vtu\"]", "--no-preview"]);
    assert!(!out.join("preview.png").exists());
    let o = sphdem(&["render", "runs/dam-break"], &dir);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("csv") && err.contains("output.format"),
        "{err}"
    );
}

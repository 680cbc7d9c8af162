//! `sphdem render` and `sphdem plot`: pictures of a run.

use super::Failure;
use clap::Args;
use sphdem::render;
use std::path::PathBuf;

#[derive(Args)]
pub struct RenderArgs {
    /// The run folder (holding settings.toml and csv/).
    run_dir: PathBuf,
    /// What the frame shows.
    #[arg(long, value_enum, default_value = "cut")]
    view: render::View,
    /// What colours the particles.
    #[arg(long = "color", value_enum, default_value = "phase")]
    colour: render::Colour,
    /// Only this step (default: every snapshot).
    #[arg(long)]
    step: Option<u64>,
    /// Also write RUN_DIR/render/movie.gif of every snapshot.
    #[arg(long)]
    movie: bool,
    /// Frame width in pixels, 200 to 4000 (a frame is at most 2.5 times as
    /// high: 4000 px wide is 120 MB of pixels).
    #[arg(long, default_value_t = 900,
          value_parser = clap::value_parser!(u32).range(render::WIDTHS))]
    width: u32,
}

#[derive(Args)]
pub struct PlotArgs {
    /// The run folder (holding diagnostics.csv).
    run_dir: PathBuf,
}

pub fn render(a: RenderArgs) -> Result<(), Failure> {
    let RenderArgs {
        run_dir,
        view,
        colour,
        step,
        movie,
        width,
    } = a;
    let files = render::scan(&run_dir).map_err(Failure::BadInput)?;
    let opts = render::Options {
        view,
        colour,
        width,
    };
    let dir = run_dir.join("render");
    std::fs::create_dir_all(&dir).map_err(|e| Failure::Other(format!("{}: {e}", dir.display())))?;
    let chosen: Vec<&render::Snapshot> = files
        .snapshots
        .iter()
        .filter(|s| step.is_none_or(|n| n == s.step))
        .collect();
    if chosen.is_empty() {
        return Err(Failure::BadInput(format!(
            "{}: no snapshot at step {}",
            run_dir.display(),
            step.unwrap_or_default()
        )));
    }
    for snap in &chosen {
        let path = dir.join(format!("frame_{:06}.png", snap.step));
        render::render_png(&files, snap, &opts, &path).map_err(Failure::Other)?;
        println!("{}", path.display());
    }
    if movie {
        let path = dir.join("movie.gif");
        render::render_gif(&files, &opts, 150, &path).map_err(Failure::Other)?;
        println!("{}", path.display());
    }
    Ok(())
}

pub fn plot(a: PlotArgs) -> Result<(), Failure> {
    for path in render::plot_diagnostics(&a.run_dir).map_err(Failure::BadInput)? {
        println!("{}", path.display());
    }
    Ok(())
}

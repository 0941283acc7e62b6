//! `wakesim render`: the cockpit exactly as the pilot saw it at a moment of a recorded run,
//! rendered offscreen (no window), to PNG.

use crate::configs::read_text;
use crate::fly::parse_size;
use crate::timeseries::{NearestRows, TimeseriesRows};
use crate::view::{CockpitColumns, ViewSetup};
use anyhow::{Context, Result, bail};
use cockpit::{HeadlessRenderer, RenderConfig};
use sim::Scenario;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct RenderArgs {
    /// A run directory (from `wakesim run`, `fly` or `replay`).
    pub run_dir: PathBuf,
    /// The moment to render, s from the start of the run.
    #[arg(long)]
    pub at_s: Option<f64>,
    /// Output PNG for a single frame.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Render a frame every S seconds into --out-dir instead (a progress bar on the terminal).
    #[arg(long)]
    pub every_s: Option<f64>,
    /// Directory for --every-s frames (frame_00000.png, ...).
    #[arg(long)]
    pub out_dir: Option<PathBuf>,
    /// Image size, WIDTHxHEIGHT pixels.
    #[arg(long, default_value = "1280x720")]
    pub size: String,
    /// Instrument conditions (cloud outside).
    #[arg(long)]
    pub ifr: bool,
    /// Show smoke-marked vortex cores.
    #[arg(long)]
    pub smoke: bool,
}

fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    crate::outdir::write_file_atomic(path, bytes)
}

/// A time option (`--at-s`, `--every-s`): finite and not negative (`--every-s` positive);
/// whether `--at-s` lies within the recording is known once the stream reaches it.
fn check_time(opt: &str, t: f64, positive: bool) -> Result<()> {
    if !t.is_finite() || t < 0.0 || (positive && t <= 0.0) {
        bail!(
            "{opt} {t}: expected {}",
            if positive {
                "a positive number of seconds"
            } else {
                "a time within the recording, s from its start"
            }
        );
    }
    Ok(())
}

pub fn render(args: RenderArgs) -> Result<()> {
    let (w, h) = parse_size(&args.size)?;
    match (args.every_s, args.at_s) {
        (Some(every), _) => check_time("--every-s", every, true)?,
        (None, Some(at)) => check_time("--at-s", at, false)?,
        (None, None) => bail!("give --at-s SECONDS --out FILE.png, or --every-s S --out-dir DIR"),
    }
    let sc_path = args.run_dir.join("scenario.toml");
    let sc = Scenario::from_toml(&read_text(&sc_path)?, &sc_path.display().to_string())?;
    let ts_path = args.run_dir.join("timeseries.csv");
    let ts_origin = ts_path.display().to_string();
    // Streamed: the rows pass by once, and only the row nearest each frame time is rendered.
    let mut rows = TimeseriesRows::open(&ts_path)?;
    let total_bytes = std::fs::metadata(&ts_path).map(|m| m.len()).unwrap_or(0);
    let cols = CockpitColumns::resolve(rows.names(), &ts_origin)?;
    let view = ViewSetup::new(
        &sc,
        args.ifr,
        args.smoke,
        crate::configs::flight_director()?,
    );
    let cfg = RenderConfig::default().with_size(w, h);
    let mut renderer = HeadlessRenderer::new(&cfg).context(
        "cannot start the cockpit renderer (`wakesim run`, `plot` and `wake-map` need no graphics driver)",
    )?;
    let status = |t: f64| format!("replay of {} at {t:.2} s", args.run_dir.display());
    let adapter = renderer.adapter_description().to_string();
    let mut frame = |row: &[f64]| -> Result<Vec<u8>> {
        let state = view.state(&cols.tick(row), status(row[0]));
        Ok(renderer.render_rgba(&state)?.to_png()?)
    };
    let mut near = NearestRows::new();
    match (args.every_s, args.at_s) {
        (Some(every), _) => {
            let dir = args.out_dir.context("--every-s needs --out-dir DIR")?;
            // The frames go into a hidden sibling, renamed into place when all are written; an
            // earlier frame directory is replaced, a directory holding anything else refused.
            let pending = crate::outdir::PendingDir::create_replacing(&dir, |n| {
                n.starts_with("frame_") && n.ends_with(".png")
            })?;
            // Frames at 0, every, 2 every, ... up to the last row; the bar follows the bytes read.
            let bar = indicatif::ProgressBar::new(total_bytes);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:40}] {bytes}/{total_bytes} of the recording, {msg}, ETA {eta}",
                )
                .context("the progress bar's template")?
                .progress_chars("=> "),
            );
            let mut k = 0u64;
            let write =
                |k: u64, png: &[u8]| write_atomic(&pending.path(&format!("frame_{k:05}.png")), png);
            while let Some(r) = rows.next_row()? {
                while let Some(row) = near.nearest(k as f64 * every, r) {
                    write(k, &frame(row)?)?;
                    k += 1;
                }
                near.passed(r);
                bar.set_position(rows.bytes_read());
                bar.set_message(format!("{k} frames"));
            }
            // A frame time within rounding of the last row still gets it.
            if let Some(last) = near.last() {
                while k as f64 * every <= last[0] + 1e-9 {
                    write(k, &frame(last)?)?;
                    k += 1;
                }
            }
            bar.finish_and_clear();
            pending.commit()?;
            outln!("wrote {k} frames to {}", dir.display());
        }
        (None, at) => {
            let Some(at) = at else {
                bail!("give --at-s SECONDS --out FILE.png, or --every-s S --out-dir DIR");
            };
            let out = args.out.context("--at-s needs --out FILE.png")?;
            let mut found: Option<(f64, Vec<u8>)> = None;
            while let Some(r) = rows.next_row()? {
                if let Some(row) = near.nearest(at, r) {
                    found = Some((row[0], frame(row)?));
                    break;
                }
                near.passed(r);
            }
            let (t, png) = match (found, near.last()) {
                (Some(f), _) => f,
                (None, Some(last)) if at <= last[0] + 1e-9 => (last[0], frame(last)?),
                (None, last) => bail!(
                    "--at-s {at}: beyond the recording, which ends at {} s; expected a time within it",
                    last.map(|r| r[0]).unwrap_or(0.0)
                ),
            };
            write_atomic(&out, &png)?;
            outln!(
                "wrote {} (t = {:.3} s, {}x{}, {})",
                out.display(),
                t,
                w,
                h,
                adapter
            );
        }
    }
    Ok(())
}

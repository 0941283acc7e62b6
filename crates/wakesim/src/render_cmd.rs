//! `wakesim render`: the cockpit exactly as the pilot saw it at a moment of a recorded run,
//! rendered offscreen (no window), to PNG.

use crate::configs::read_text;
use crate::fly::parse_size;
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

/// A parsed `timeseries.csv`: column names and rows of numbers.
pub struct Timeseries {
    pub names: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Timeseries {
    pub fn parse(text: &str, origin: &str) -> Result<Timeseries> {
        let mut lines = text.lines().enumerate();
        let (_, header) = lines
            .next()
            .with_context(|| format!("{origin}:1: empty file: expected a header line"))?;
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        if names.first().map(String::as_str) != Some("t_s") {
            bail!("{origin}:1: header: expected `t_s` as the first column of a timeseries.csv");
        }
        let mut rows = Vec::new();
        for (i, l) in lines {
            if l.trim().is_empty() {
                continue;
            }
            let f: Vec<&str> = l.split(',').collect();
            if f.len() != names.len() {
                bail!(
                    "{origin}:{}: row: {} fields where the header has {}; expected one value per column (a truncated or damaged line)",
                    i + 1,
                    f.len(),
                    names.len()
                );
            }
            let mut row = Vec::with_capacity(f.len());
            for (k, v) in f.iter().enumerate() {
                let x = sim::record::parse_cell(v).ok_or_else(|| {
                    anyhow::anyhow!(
                        "{origin}:{}: {}: `{}` is not a number; expected a number or an empty cell",
                        i + 1,
                        names[k],
                        v.trim()
                    )
                })?;
                row.push(x);
            }
            rows.push(row);
        }
        if rows.is_empty() {
            bail!("{origin}: no rows after the header");
        }
        Ok(Timeseries { names, rows })
    }

    /// The row nearest a time.
    pub fn row_at(&self, t_s: f64) -> usize {
        let mut best = 0;
        for (i, r) in self.rows.iter().enumerate() {
            if (r[0] - t_s).abs() < (self.rows[best][0] - t_s).abs() {
                best = i;
            }
        }
        best
    }
}

fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    crate::outdir::write_file_atomic(path, bytes)
}

/// A time option (`--at-s`, `--every-s`) checked against the recording: finite, and for
/// `--at-s` within the recorded span (a moment after the end used to render the last row, NaN
/// the first).
fn check_time(opt: &str, t: f64, end_s: f64, within: bool) -> Result<()> {
    if !t.is_finite() || t < 0.0 || (within && t > end_s + 1e-9) || (!within && t <= 0.0) {
        bail!(
            "{opt} {t}: expected {} (the recording spans 0 to {end_s} s)",
            if within {
                "a time within the recording"
            } else {
                "a positive number of seconds"
            }
        );
    }
    Ok(())
}

pub fn render(args: RenderArgs) -> Result<()> {
    let (w, h) = parse_size(&args.size)?;
    let sc_path = args.run_dir.join("scenario.toml");
    let sc = Scenario::from_toml(&read_text(&sc_path)?, &sc_path.display().to_string())?;
    let ts_path = args.run_dir.join("timeseries.csv");
    let ts_origin = ts_path.display().to_string();
    let ts = Timeseries::parse(&read_text(&ts_path)?, &ts_origin)?;
    let cols = CockpitColumns::resolve(&ts.names, &ts_origin)?;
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
    let end = ts.rows.last().map(|r| r[0]).unwrap_or(0.0);
    match (args.every_s, args.at_s) {
        (Some(every), _) => {
            check_time("--every-s", every, end, false)?;
            let dir = args.out_dir.context("--every-s needs --out-dir DIR")?;
            // The frames go into a hidden sibling, renamed into place when all are written; an
            // earlier frame directory is replaced, a directory holding anything else refused.
            let pending = crate::outdir::PendingDir::create_replacing(&dir, |n| {
                n.starts_with("frame_") && n.ends_with(".png")
            })?;
            // Frames at 0, every, 2 every, ... up to the last row (the loop's own test decides;
            // the count only sizes the progress bar).
            let frames = (end.max(0.0) / every + 1e-9).floor() as u64 + 1;
            let bar = indicatif::ProgressBar::new(frames);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:40}] {pos}/{len} frames, {per_sec}, ETA {eta}",
                )
                .context("the progress bar's template")?
                .progress_chars("=> "),
            );
            let mut k = 0u64;
            loop {
                let t = k as f64 * every;
                if t > end + 1e-9 {
                    break;
                }
                let i = ts.row_at(t);
                let state = view.state(&cols.tick(&ts.rows[i]), status(ts.rows[i][0]));
                let png = renderer.render_rgba(&state)?.to_png()?;
                write_atomic(&pending.path(&format!("frame_{k:05}.png")), &png)?;
                k += 1;
                bar.set_position(k);
            }
            bar.finish_and_clear();
            pending.commit()?;
            outln!("wrote {k} frames to {}", dir.display());
        }
        (None, Some(at)) => {
            let out = args.out.context("--at-s needs --out FILE.png")?;
            check_time("--at-s", at, end, true)?;
            let i = ts.row_at(at);
            let state = view.state(&cols.tick(&ts.rows[i]), status(ts.rows[i][0]));
            let png = renderer.render_rgba(&state)?.to_png()?;
            write_atomic(&out, &png)?;
            outln!(
                "wrote {} (t = {:.3} s, {}x{}, {})",
                out.display(),
                ts.rows[i][0],
                w,
                h,
                renderer.adapter_description()
            );
        }
        (None, None) => bail!("give --at-s SECONDS --out FILE.png, or --every-s S --out-dir DIR"),
    }
    Ok(())
}

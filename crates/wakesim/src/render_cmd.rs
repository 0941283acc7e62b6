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
    let tmp = path.with_extension("png.partial");
    std::fs::write(&tmp, bytes).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))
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
    let mut renderer = HeadlessRenderer::new(&cfg)?;
    let status = |t: f64| format!("replay of {} at {t:.2} s", args.run_dir.display());
    match (args.every_s, args.at_s) {
        (Some(every), _) => {
            if !(every.is_finite() && every > 0.0) {
                bail!("--every-s {every}: expected a positive number of seconds");
            }
            let dir = args.out_dir.context("--every-s needs --out-dir DIR")?;
            std::fs::create_dir_all(&dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
            let end = ts.rows.last().map(|r| r[0]).unwrap_or(0.0);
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
                write_atomic(&dir.join(format!("frame_{k:05}.png")), &png)?;
                k += 1;
                bar.set_position(k);
            }
            bar.finish_and_clear();
            println!("wrote {k} frames to {}", dir.display());
        }
        (None, Some(at)) => {
            let out = args.out.context("--at-s needs --out FILE.png")?;
            let i = ts.row_at(at);
            let state = view.state(&cols.tick(&ts.rows[i]), status(ts.rows[i][0]));
            let png = renderer.render_rgba(&state)?.to_png()?;
            write_atomic(&out, &png)?;
            println!(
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

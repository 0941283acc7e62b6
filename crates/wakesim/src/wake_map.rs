//! `wakesim wake-map`: the wake's induced loads over the c.g.'s lateral and vertical offset from
//! the chosen vortex (the physics is `sim::wake_map`); this writes the CSV and the heat map.

use crate::configs::load_scenario;
use crate::motion_cmd::write_atomic;
use anyhow::{Context, Result};
use std::path::Path;

pub struct WakeMapArgs<'a> {
    pub scenario: Option<&'a Path>,
    pub out: &'a Path,
    pub half_width_m: f64,
    pub points: usize,
}

pub fn wake_map(a: WakeMapArgs) -> Result<()> {
    let sc = load_scenario(a.scenario)?;
    let name = sc.name.clone();
    let mut mapper = sim::wake_map::WakeMapper::new(sc).with_context(|| {
        format!("wake map of `{name}` (give a scenario with an [encounter] with --scenario, e.g. table5-g1500-r15-300ft)")
    })?;
    let started = std::time::Instant::now();
    let map = mapper
        .map(a.half_width_m, a.points)
        .context("--half-width-m / --points")?;
    let elapsed = started.elapsed();
    std::fs::create_dir_all(a.out).with_context(|| format!("cannot create {}", a.out.display()))?;
    write_atomic(&a.out.join("wake_map.csv"), map.csv().as_bytes())?;
    let side = map.side;
    // Heat map axes: the c.g.'s offset; the chosen core is at (0, 0), the other one where the
    // c.g. would sit on it.
    let hm = plot::HeatMap {
        canvas: plot::Canvas::new(960, 720).title(format!(
            "Induced rolling moment coefficient, {} ({:?} vortex, Gamma0 {:.1} m^2/s)",
            map.scenario_name, side, map.gamma_m2ps
        )),
        x_label: "c.g. offset right of the core, dy (m)".into(),
        y_label: "c.g. height above the core, -dz (m)".into(),
        x_range: (-a.half_width_m, a.half_width_m),
        y_range: (-a.half_width_m, a.half_width_m),
        z: map.cl_rows(),
        z_label: "Cl (roll)".into(),
        marks: vec![
            plot::Mark::new(0.0, 0.0, format!("{side:?} core")),
            plot::Mark::new(map.other_core_dy_m(), 0.0, "other core"),
        ],
        ..Default::default()
    };
    let png = hm.render().context("heat map")?.png;
    write_atomic(&a.out.join("wake_map.png"), &png)?;
    outln!(
        "{n} x {n} wake map in {:.3} s: wrote {}/wake_map.csv and wake_map.png",
        elapsed.as_secs_f64(),
        a.out.display(),
        n = map.points
    );
    Ok(())
}

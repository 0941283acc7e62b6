//! `wakesim wake-map`: the wake's induced loads over the c.g.'s lateral and vertical offset from
//! the chosen vortex (the physics is `sim::wake_map`); this writes the CSV and one heat map per
//! moment: rolling (`wake_map_cl.png`), pitching (`wake_map_cm.png`) and yawing
//! (`wake_map_cn.png`).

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

/// The maps written: file name, what the coefficient is, its colour bar label, its rows.
type MapOf = fn(&sim::wake_map::WakeMap) -> Vec<Vec<f64>>;
const MAPS: [(&str, &str, &str, MapOf); 3] = [
    (
        "wake_map_cl.png",
        "Induced rolling moment coefficient",
        "wake_cl (roll, q S b)",
        sim::wake_map::WakeMap::cl_rows,
    ),
    (
        "wake_map_cm.png",
        "Induced pitching moment coefficient",
        "wake_cm (pitch, q S c-bar)",
        sim::wake_map::WakeMap::cm_rows,
    ),
    (
        "wake_map_cn.png",
        "Induced yawing moment coefficient",
        "wake_cn (yaw, q S b)",
        sim::wake_map::WakeMap::cn_rows,
    ),
];

pub fn wake_map(a: WakeMapArgs) -> Result<()> {
    let sc = load_scenario(a.scenario)?;
    let name = sc.name.clone();
    let (aircraft, ias_kt) = (sc.aircraft.clone(), sc.initial.ias_kt);
    let mut mapper = sim::wake_map::WakeMapper::new(sc).with_context(|| {
        format!("wake map of `{name}` (give a scenario with an [encounter] with --scenario, e.g. table5-g1500-r15-300ft)")
    })?;
    let started = std::time::Instant::now();
    let map = mapper
        .map(a.half_width_m, a.points)
        .context("--half-width-m / --points")?;
    let elapsed = started.elapsed();
    // Written whole into a hidden sibling and renamed at the end; an earlier map in the same
    // place is replaced, a directory holding anything else refused.
    let pending = crate::outdir::PendingDir::create_replacing(a.out, |n| {
        n == "wake_map.csv" || (n.starts_with("wake_map_") && n.ends_with(".png"))
    })?;
    write_atomic(&pending.path("wake_map.csv"), map.csv().as_bytes())?;
    let side = match map.side {
        wake::VortexSide::Left => "left",
        wake::VortexSide::Right => "right",
    };
    // The map holds the scenario's trim state (no random draw), so the condition is the trim,
    // the vortex and its strength.
    let condition = format!(
        "{aircraft} trimmed at {ias_kt:.0} kt IAS, wings level along the vortex axis; {side} vortex, \
         Γ0 {:.1} m²/s, cores {:.1} m apart",
        map.gamma_m2ps, map.spacing_m
    );
    // Heat map axes: the c.g.'s offset; the chosen core is at (0, 0), the other one where the
    // c.g. would sit on it.
    for (file, what, z_label, rows) in MAPS {
        let hm = plot::HeatMap {
            canvas: plot::Canvas::new(960, 720)
                .title(format!("{what}: {}", map.scenario_name))
                .subtitle(condition.clone()),
            x_label: "c.g. offset right of the core, dy (m)".into(),
            y_label: "c.g. height above the core, -dz (m)".into(),
            x_range: (-a.half_width_m, a.half_width_m),
            y_range: (-a.half_width_m, a.half_width_m),
            z: rows(&map),
            z_label: z_label.into(),
            marks: vec![
                plot::Mark::new(0.0, 0.0, format!("{side} core")),
                plot::Mark::new(map.other_core_dy_m(), 0.0, "other core"),
            ],
            ..Default::default()
        };
        let png = hm.render().with_context(|| format!("heat map {file}"))?.png;
        write_atomic(&pending.path(file), &png)?;
    }
    pending.commit()?;
    outln!(
        "{n} x {n} wake map in {:.3} s: wrote {}/wake_map.csv, wake_map_cl.png, wake_map_cm.png and wake_map_cn.png",
        elapsed.as_secs_f64(),
        a.out.display(),
        n = map.points
    );
    Ok(())
}

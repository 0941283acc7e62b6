//! Renders one headless frame of a chosen scene and writes it as PNG.
//!
//! `cargo run -p cockpit --release --example screenshot -- OUT.png [approach|bank100|fd|ifr|smoke|short]
//! [WIDTH HEIGHT]`

use std::process::ExitCode;

use cockpit::{CockpitState, GearPosition, HeadlessRenderer, RenderConfig, VortexCore};
use glam::DVec3;

fn scene(name: &str) -> Option<CockpitState> {
    let mut s = CockpitState {
        status_text: "SIM 200 Hz x1.00 | slips 0 | motion S.01 washout | REC run-0001".into(),
        sim_time_s: 754.3,
        ..CockpitState::default()
    };
    match name {
        "approach" => {}
        "bank100" => {
            s.set_euler(100f64.to_radians(), 5f64.to_radians(), 0.0);
            s.turn_rate_radps = 0.1;
            s.lateral_specific_force_g = 0.15;
        }
        "bank30" => {
            s.set_euler(30f64.to_radians(), 2f64.to_radians(), 10f64.to_radians());
            s.heading_rad = 10f64.to_radians();
            s.turn_rate_radps = 3f64.to_radians();
            s.loc_dev_dots = 1.0;
            s.gs_dev_dots = -0.5;
        }
        "fd" => {
            // Flight-director bars: fly up and right (below the path, left of the localizer).
            s.ifr = true;
            s.loc_dev_dots = -0.6;
            s.gs_dev_dots = -0.8;
            s.flight_director = cockpit::FdBars {
                pitch_rad: Some(3f64.to_radians()),
                bank_rad: Some(12f64.to_radians()),
            };
        }
        "ifr" => {
            s.ifr = true;
            s.set_euler(-20f64.to_radians(), 2f64.to_radians(), 0.0);
        }
        "smoke" => {
            s.smoke = true;
            let gen_height = 90.0;
            for side in [-1.0, 1.0] {
                s.vortex_cores.push(VortexCore {
                    point_ned_m: s.eye_ned_m + DVec3::new(900.0, side * 14.0 + 6.0, gen_height),
                    direction_ned: DVec3::new(1.0, 0.02, -0.05),
                });
            }
        }
        "short" => {
            // 0.5 NM final, 200 ft.
            let d = 926.0;
            let h = (d + 300.0) * 3f64.to_radians().tan();
            s.eye_ned_m = DVec3::new(-d, 0.0, -h);
            s.baro_altitude_ft = h / 0.3048;
            s.gear = GearPosition::Down;
        }
        "doc" => {
            // Runway 28 of the approach scenario, 1.3 NM final on the glide path, light left
            // bank, the generator's smoke-marked vortex pair ahead and below the path.
            s.runway.heading_rad = 280f64.to_radians();
            s.runway.length_m = 2500.0;
            let d = 1.3 * 1852.0;
            let h = (d + 300.0) * 3f64.to_radians().tan();
            let along =
                glam::DVec3::new(s.runway.heading_rad.cos(), s.runway.heading_rad.sin(), 0.0);
            let right =
                glam::DVec3::new(-s.runway.heading_rad.sin(), s.runway.heading_rad.cos(), 0.0);
            s.eye_ned_m = -along * d - DVec3::Z * h + right * 6.0;
            s.set_euler(
                -7f64.to_radians(),
                1.5f64.to_radians(),
                s.runway.heading_rad - 1f64.to_radians(),
            );
            s.heading_rad = s.runway.heading_rad - 1f64.to_radians();
            s.course_rad = s.runway.heading_rad;
            s.baro_altitude_ft = h / 0.3048;
            s.loc_dev_dots = 0.3;
            s.gs_dev_dots = -0.2;
            s.turn_rate_radps = -1.2f64.to_radians();
            s.lateral_specific_force_g = -0.03;
            s.ias_ind_kt = 118.0;
            s.nz_g = 1.1;
            s.smoke = true;
            for side in [-1.0, 1.0] {
                s.vortex_cores.push(VortexCore {
                    point_ned_m: s.eye_ned_m
                        + along * 700.0
                        + right * (side * 13.0 - 10.0)
                        + DVec3::Z * 25.0,
                    direction_ned: along + right * 0.12 - DVec3::Z * 0.01,
                });
            }
        }
        "flare" => {
            s.eye_ned_m = DVec3::new(250.0, 3.0, -8.0);
            s.set_euler(0.0, 3f64.to_radians(), 0.0);
            s.baro_altitude_ft = 26.0;
        }
        _ => return None,
    }
    Some(s)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let out = args.get(1).cloned().unwrap_or_else(|| "cockpit.png".into());
    let name = args.get(2).cloned().unwrap_or_else(|| "approach".into());
    let width = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1280);
    let height = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(720);
    let Some(state) = scene(&name) else {
        eprintln!("unknown scene {name}");
        return ExitCode::FAILURE;
    };
    let config = RenderConfig {
        width_px: width,
        height_px: height,
        msaa_samples: if std::env::var_os("COCKPIT_MSAA1").is_some() {
            1
        } else {
            4
        },
        ..RenderConfig::default()
    };
    let result = HeadlessRenderer::new(&config).and_then(|mut r| {
        eprintln!("adapter: {}", r.adapter_description());
        r.render_rgba(&state)
    });
    // Optional zoom for inspection: CROP_X CROP_Y CROP_W CROP_H SCALE (nearest neighbour).
    let crop: Vec<u32> = args.iter().skip(5).filter_map(|s| s.parse().ok()).collect();
    let result = result.map(|img| {
        if crop.len() == 5 {
            zoom(&img, &crop)
        } else {
            img
        }
    });
    match result.and_then(|img| img.to_png()) {
        Ok(png) => {
            if let Err(e) = std::fs::write(&out, png) {
                eprintln!("cannot write {out}: {e}");
                return ExitCode::FAILURE;
            }
            eprintln!("wrote {out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}

fn zoom(img: &cockpit::Image, c: &[u32]) -> cockpit::Image {
    let (x0, y0, w, h, k) = (c[0], c[1], c[2], c[3], c[4].max(1));
    let mut rgba8 = Vec::with_capacity((w * h * k * k * 4) as usize);
    for y in 0..h * k {
        for x in 0..w * k {
            let p = img.pixel(x0 + x / k, y0 + y / k).unwrap_or([0, 0, 0, 255]);
            rgba8.extend_from_slice(&p);
        }
    }
    cockpit::Image {
        width: w * k,
        height: h * k,
        rgba8,
    }
}

//! `sim::wake_map` gives the numbers the binary's own wake map gave before the physics moved
//! into the library: the old computation (a `VortexPair` behind its own `WindField` adapter,
//! sampled point by point in NED, the trait's default) is kept here verbatim and compared cell
//! by cell with the library, which samples through the simulation's adapter (the rigid-body
//! query the strip model uses in flight).

use flight::model::InteractionInput;
use flight::strip::StripModel;
use flight::{WakeInteraction, WindField};
use glam::DVec3;
use sim::wake_map::{WakeMapError, WakeMapper};
use wake::{VortexPair, WakeFrame};

struct PairField<'a>(&'a VortexPair);

impl WindField for PairField<'_> {
    fn wind_ned_mps(&self, p: &[DVec3], out: &mut [DVec3]) {
        self.0.wind_ned_mps(p, out);
    }
    fn reaches(&self, c: DVec3, r: f64) -> bool {
        self.0.reaches(c, r)
    }
}

/// The pre-move `wakesim wake-map` loop (crates/wakesim/src/wake_map.rs at 223042e): cl, cm, cn,
/// cx, cy, cz per cell, rows from the largest dz.
fn old_map(sc: sim::Scenario, half_width_m: f64, n: usize) -> Vec<[f64; 8]> {
    let enc = sc.encounter.clone().unwrap();
    let side = enc.vortex;
    let sim = sim::Sim::new(sc).unwrap();
    let p = sim.params.clone();
    let t = &sim.trim;
    let st = sim.aircraft.state;
    let air = flight::atmosphere::isa(sim.scenario.runway.elevation_m + st.height_m());
    let spec = enc
        .pair_spec(sim.scenario.generators.as_ref(), air.density_kgpm3)
        .unwrap()
        .unwrap();
    let vel = st.vel_ned_mps();
    let frame = WakeFrame::from_axis(vel).unwrap();
    let mut pair = VortexPair::new(spec, st.pos_ned_m, vel).unwrap();
    let mut strips = StripModel::new(&p).unwrap();
    strips.set_flaps_deg(t.systems.flaps_deg);
    let input = InteractionInput {
        pos_ned_m: st.pos_ned_m,
        ned_from_body: st.ned_from_body,
        air_vel_body_mps: st.vel_body_mps,
        omega_body_radps: DVec3::ZERO,
        air,
    };
    let qs = 0.5 * air.density_kgpm3 * t.tas_mps * t.tas_mps * p.wing_area_m2;
    let step = 2.0 * half_width_m / (n - 1) as f64;
    let mut out = Vec::new();
    for iz in 0..n {
        let dz = half_width_m - iz as f64 * step;
        for iy in 0..n {
            let dy = -half_width_m + iy as f64 * step;
            let core = st.pos_ned_m - frame.right_ned * dy - frame.down_ned * dz;
            pair.place_core(side, core, frame);
            let l = strips.increments(&input, &PairField(&pair));
            let f = l.force_body_n / qs;
            let m = l.moment_body_nm;
            out.push([
                dy,
                dz,
                m.x / (qs * p.span_m),
                m.y / (qs * p.mac_m),
                m.z / (qs * p.span_m),
                f.x,
                f.y,
                f.z,
            ]);
        }
    }
    out
}

#[test]
fn the_library_map_gives_the_old_binary_numbers() {
    let name = "table5-g1500-r15-300ft";
    let (half, n) = (20.0, 9);
    let old = old_map(sim::presets::scenario(name).unwrap(), half, n);
    let mut mapper = WakeMapper::new(sim::presets::scenario(name).unwrap()).unwrap();
    let map = mapper.map(half, n).unwrap();
    assert_eq!(map.cells.len(), old.len());
    // Per column, the largest magnitude sets the scale: the two adapters sum the same terms in
    // another order, so they agree to rounding, not to the bit.
    for k in 2..8 {
        let scale = old.iter().map(|o| o[k].abs()).fold(0.0, f64::max);
        assert!(scale > 0.0, "column {k} is zero everywhere");
        for (o, c) in old.iter().zip(&map.cells) {
            let x = c.c;
            let new = [
                c.dy_m, c.dz_m, x.cl_roll, x.cm_pitch, x.cn_yaw, x.cx, x.cy, x.cz,
            ];
            assert_eq!((o[0], o[1]), (new[0], new[1]), "grid");
            assert!(
                (o[k] - new[k]).abs() <= 1e-9 * scale,
                "column {k} at dy {} dz {}: old {} new {}",
                o[0],
                o[1],
                o[k],
                new[k]
            );
        }
    }
    let csv = map.csv();
    assert!(csv.starts_with("dy_m,dz_m,cl_roll,cm_pitch,cn_yaw,cx,cy,cz\n"));
    assert_eq!(csv.lines().count(), n * n + 1);
    // Centred on the right core the map rolls left (wake-physics.md).
    let centre = mapper.at(0.0, 0.0);
    assert!(centre.cl_roll < 0.0, "{centre:?}");
}

#[test]
fn bad_requests_are_typed_errors() {
    let mut sc = sim::presets::scenario("approach").unwrap();
    sc.encounter = None;
    assert!(matches!(
        WakeMapper::new(sc),
        Err(WakeMapError::NoEncounter { .. })
    ));
    let mut m = WakeMapper::new(sim::presets::scenario("table5-g1500-r15-300ft").unwrap()).unwrap();
    assert!(matches!(
        m.map(10.0, 2),
        Err(WakeMapError::Points { points: 2 })
    ));
    assert!(matches!(
        m.map(f64::NAN, 5),
        Err(WakeMapError::HalfWidth { .. })
    ));
}

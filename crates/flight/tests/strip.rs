//! Strip theory and box method against closed forms and the project's sign conventions, with
//! analytic wind fields written here (the flight crate never depends on the wake crate).

use flight::atmosphere::{Air, isa};
use flight::boxes::{BOX_KINDS, BoxKind, BoxModel};
use flight::model::InteractionInput;
use flight::params::FT_M;
use flight::strip::{StripModel, Surface};
use flight::{AircraftData, Loads, NoWind, Params, WakeInteraction, WindField};
use glam::{DQuat, DVec3};
use std::cell::Cell;
use std::f64::consts::PI;

const LEARJET_TOML: &str = include_str!("../../../config/aircraft/learjet23.toml");

fn learjet_data() -> AircraftData {
    toml::from_str(LEARJET_TOML).expect("shipped aircraft file parses")
}

fn params(data: AircraftData) -> Params {
    Params::new(data).expect("aircraft data validates")
}

/// Rectangular wing (taper 1, no sweep, no dihedral) on the c.g. plane, no section drag or
/// camber: the wing of the closed forms in docs/interaction.md.
fn rectangular(mut d: AircraftData, strips: usize) -> AircraftData {
    d.geometry.taper_ratio = 1.0;
    d.geometry.quarter_chord_sweep_deg = 0.0;
    d.geometry.dihedral_deg = 0.0;
    d.geometry.wing_root_quarter_chord_z_ft = 0.0;
    d.interaction.wing_strips_per_semispan = strips;
    d.interaction.section_cd0 = 0.0;
    d.interaction.wing_section_cl0 = 0.0;
    d
}

/// Wings level, heading north at `speed` through the air, sea level, no rotation.
fn level_input(speed_mps: f64) -> InteractionInput {
    InteractionInput {
        pos_ned_m: DVec3::new(0.0, 0.0, -300.0),
        ned_from_body: DQuat::IDENTITY,
        air_vel_body_mps: DVec3::new(speed_mps, 0.0, 0.0),
        omega_body_radps: DVec3::ZERO,
        air: isa(300.0),
    }
}

fn pg(input: &InteractionInput) -> f64 {
    let m = input.air_vel_body_mps.length() / input.air.speed_of_sound_mps;
    1.0 / (1.0 - m * m).sqrt()
}

struct Uniform(DVec3);
impl WindField for Uniform {
    fn wind_ned_mps(&self, p: &[DVec3], out: &mut [DVec3]) {
        assert_eq!(p.len(), out.len());
        out.fill(self.0);
    }
}

/// Upwash growing linearly east of `origin`: w_up = k (y - y0).
struct LinearUpwash {
    origin_ned_m: DVec3,
    k_per_s: f64,
}
impl WindField for LinearUpwash {
    fn wind_ned_mps(&self, p: &[DVec3], out: &mut [DVec3]) {
        for (o, q) in out.iter_mut().zip(p) {
            *o = DVec3::new(0.0, 0.0, -self.k_per_s * (q.y - self.origin_ned_m.y));
        }
    }
}

/// Straight Burnham-Hallock vortices with axes along north. `gamma_ccw_m2ps` > 0 turns
/// counter-clockwise seen from behind (looking north): the generator's right vortex.
#[derive(Clone)]
struct Vortices {
    /// (east y, down z, circulation counter-clockwise seen from behind, core radius)
    cores: Vec<(f64, f64, f64, f64)>,
    calls: Cell<usize>,
    /// Velocity is set to zero beyond this distance from every axis (a truncated field).
    cutoff_m: f64,
}

impl Vortices {
    fn new(cores: Vec<(f64, f64, f64, f64)>) -> Vortices {
        Vortices {
            cores,
            calls: Cell::new(0),
            cutoff_m: f64::INFINITY,
        }
    }
    /// The generator's pair: right vortex counter-clockwise at `y_right`, left one `spacing` west.
    fn pair(y_right: f64, z: f64, spacing: f64, gamma: f64, core: f64) -> Vortices {
        Vortices::new(vec![
            (y_right, z, gamma, core),
            (y_right - spacing, z, -gamma, core),
        ])
    }
    fn at(&self, p: DVec3) -> DVec3 {
        let mut v = DVec3::ZERO;
        for &(y, z, g, rc) in &self.cores {
            let dy = p.y - y;
            let dh = -(p.z - z);
            let r2 = dy * dy + dh * dh;
            if r2.sqrt() > self.cutoff_m {
                continue;
            }
            let k = g / (2.0 * PI * (rc * rc + r2));
            // Counter-clockwise in the (east, up) plane: (v_east, v_up) = k (-dh, dy).
            v += DVec3::new(0.0, -k * dh, -k * dy);
        }
        v
    }
}

impl WindField for Vortices {
    fn wind_ned_mps(&self, p: &[DVec3], out: &mut [DVec3]) {
        self.calls.set(self.calls.get() + 1);
        for (o, q) in out.iter_mut().zip(p) {
            *o = self.at(*q);
        }
    }
    fn reaches(&self, c: DVec3, radius_m: f64) -> bool {
        self.cores.iter().any(|&(y, z, _, _)| {
            let d = ((c.y - y).powi(2) + (c.z - z).powi(2)).sqrt();
            d - radius_m <= self.cutoff_m
        })
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn models_can_move_into_worker_threads() {
    fn send<T: Send>() {}
    send::<StripModel>();
    send::<BoxModel>();
}

#[test]
fn strip_layout_matches_the_geometry() {
    let p = params(learjet_data());
    let m = StripModel::new(&p).unwrap();
    let g = &p.data.geometry;
    let count = |s: Surface| m.strips().iter().filter(|x| x.surface == s).count();
    assert_eq!(count(Surface::LeftWing), 20);
    assert_eq!(count(Surface::RightWing), 20);
    assert_eq!(count(Surface::LeftHtail), 6);
    assert_eq!(count(Surface::RightHtail), 6);
    assert_eq!(count(Surface::Vtail), 6);
    assert_eq!(m.strips().len(), 58);

    // Exposed wing area: the trapezoid outboard of the fuselage, slanted by the dihedral.
    let ft2 = FT_M * FT_M;
    let b = g.span_ft * FT_M;
    let s = 0.5 * b;
    let lam = g.taper_ratio;
    let c_r = 2.0 * g.wing_area_ft2 * ft2 / (b * (1.0 + lam));
    let y_r = 0.5 * g.fuselage_width_ft * FT_M;
    let chord = |y: f64| c_r * (1.0 - (1.0 - lam) * y / s);
    let exposed =
        (s - y_r) * 0.5 * (chord(y_r) + chord(s)) * 2.0 / g.dihedral_deg.to_radians().cos();
    let area = |f: &dyn Fn(Surface) -> bool| {
        m.strips()
            .iter()
            .filter(|x| f(x.surface))
            .map(|x| x.area_m2)
            .sum::<f64>()
    };
    let wing = area(&|s| matches!(s, Surface::LeftWing | Surface::RightWing));
    assert!(rel(wing, exposed) < 1e-12, "{wing} vs {exposed}");
    let htail = area(&|s| matches!(s, Surface::LeftHtail | Surface::RightHtail));
    assert!(rel(htail, g.htail_area_ft2 * ft2) < 1e-12);
    assert!(rel(area(&|s| s == Surface::Vtail), g.vtail_area_ft2 * ft2) < 1e-12);

    for st in m.strips() {
        // Streamwise chords: the normal is square to x and to the span; control points lie
        // half a chord behind the force points.
        assert!(st.normal_body.x.abs() < 1e-15);
        assert!(st.normal_body.dot(st.span_unit_body).abs() < 1e-15);
        assert!((st.normal_body.length() - 1.0).abs() < 1e-15);
        let d = st.force_point_body_m - st.control_point_body_m;
        assert!((d - DVec3::X * 0.5 * st.chord_m).length() < 1e-12);
        match st.surface {
            Surface::LeftWing | Surface::RightWing => {
                assert!(st.normal_body.z > 0.99);
                // Dihedral: the tip is above the root (smaller body z).
                assert!(st.force_point_body_m.z < g.wing_root_quarter_chord_z_ft * FT_M);
                assert!(st.force_point_body_m.y.abs() > y_r);
            }
            Surface::LeftHtail | Surface::RightHtail => {
                assert!((st.force_point_body_m.z + g.htail_height_ft * FT_M).abs() < 1e-12);
            }
            Surface::Vtail => {
                assert_eq!(st.normal_body, DVec3::Y);
                assert!(st.force_point_body_m.z < -g.vtail_root_height_ft * FT_M);
            }
        }
    }
    // Every surface's strips put their lift centroid (force points weighted by lift slope x
    // area: where a uniform change of angle of attack acts) at the aerodynamic centre the data
    // file gives: the wing's MAC quarter chord ahead of the c.g. (its exposed panels, outboard
    // of the fuselage), the tails' arms behind it.
    for (surfaces, want_x_ft) in [
        (
            [Surface::LeftWing, Surface::RightWing],
            g.wing_mac_quarter_chord_x_ft,
        ),
        ([Surface::LeftHtail, Surface::RightHtail], -g.htail_arm_ft),
        ([Surface::Vtail, Surface::Vtail], -g.vtail_arm_ft),
    ] {
        let (sx, sw) = m
            .strips()
            .iter()
            .filter(|x| surfaces.contains(&x.surface))
            .fold((0.0, 0.0), |(sx, sw), x| {
                let w = x.lift_slope_per_rad * x.area_m2;
                (sx + x.force_point_body_m.x * w, sw + w)
            });
        assert!(
            (sx / sw - want_x_ft * FT_M).abs() < 1e-12,
            "{surfaces:?}: {} m vs {} m",
            sx / sw,
            want_x_ft * FT_M
        );
    }
    // The downwash lag runs from the wing's lift centroid to the tail's.
    let lag = m.layout().downwash_lag_m;
    assert!((lag - (g.wing_mac_quarter_chord_x_ft + g.htail_arm_ft) * FT_M).abs() < 1e-12);
}

#[test]
fn zero_field_gives_exactly_zero_increments() {
    struct ZeroThatReaches(Cell<usize>);
    impl WindField for ZeroThatReaches {
        fn wind_ned_mps(&self, _p: &[DVec3], out: &mut [DVec3]) {
            self.0.set(self.0.get() + 1);
            out.fill(DVec3::ZERO);
        }
    }
    let p = params(learjet_data());
    let strip = StripModel::new(&p).unwrap();
    let boxes = BoxModel::new(&p).unwrap();
    let mut input = level_input(62.0);
    input.ned_from_body = DQuat::from_euler(glam::EulerRot::ZYX, 0.3, 0.07, -0.4);
    input.air_vel_body_mps = DVec3::new(61.0, 2.0, 5.0);
    input.omega_body_radps = DVec3::new(0.5, -0.1, 0.2);
    let field = ZeroThatReaches(Cell::new(0));
    for m in [&strip as &dyn WakeInteraction, &boxes] {
        assert_eq!(m.increments(&input, &field), Loads::default());
        assert_eq!(m.increments(&input, &NoWind), Loads::default());
    }
    // Both models sampled the field once each (NoWind never: it does not reach).
    assert_eq!(field.0.get(), 2);
}

#[test]
fn early_out_skips_sampling_and_is_exact() {
    let p = params(learjet_data());
    let strip = StripModel::new(&p).unwrap();
    let mut field = Vortices::pair(0.0, -300.0, 25.6, 139.4, 1.0);
    field.cutoff_m = 21.34;
    let mut input = level_input(60.0);
    // The sample points' radius for this flow (the downwash lag points move with it).
    let reach = strip.reach_radius_for_m(input.air_vel_body_mps);
    assert!(reach <= strip.reach_radius_m());
    // Far from both cores: the truncated field is zero over the whole airframe.
    input.pos_ned_m = DVec3::new(0.0, 0.0, -300.0 - 21.34 - reach - 0.5);
    let far = strip.increments(&input, &field);
    assert_eq!(far, Loads::default());
    assert_eq!(field.calls.get(), 0);
    // Just inside the reach the model samples (and the field may still be zero there).
    input.pos_ned_m.z += 1.0;
    let _ = strip.increments(&input, &field);
    assert_eq!(field.calls.get(), 1);
    // The reach radius holds every sample point: the farthest is a wing tip or the nose.
    let far_pt = strip
        .strips()
        .iter()
        .map(|s| s.control_point_body_m.length())
        .fold(0.0, f64::max);
    assert!(strip.reach_radius_m() >= far_pt);
}

#[test]
fn uniform_upwash_on_a_rectangular_wing_matches_the_closed_form() {
    let p = params(rectangular(learjet_data(), 20));
    let m = StripModel::new(&p).unwrap();
    let input = level_input(60.0);
    let v = 60.0;
    for w_up in [0.3, 3.0, 6.0] {
        let br = m.increments_breakdown(&input, &Uniform(DVec3::new(0.0, 0.0, -w_up)));
        let g = &p.data.geometry;
        let c = g.wing_area_ft2 / g.span_ft * FT_M;
        let s_exp = c * (g.span_ft - g.fuselage_width_ft) * FT_M;
        let a = p.data.interaction.wing_section_lift_slope_per_rad * pg(&input);
        let rho = input.air.density_kgpm3;
        // Exact: every strip at alpha = atan(w/V) on the in-plane dynamic pressure.
        let alpha = (w_up / v).atan();
        let lift = 0.5 * rho * (v * v + w_up * w_up) * s_exp * a * alpha;
        let f = br.wing.force_body_n;
        // Exact to the fast arctangent's 1.5e-7 rad.
        assert!(
            rel(-f.z, lift * alpha.cos()) < 1e-5,
            "{} vs {}",
            -f.z,
            lift * alpha.cos()
        );
        assert!(rel(f.x, lift * alpha.sin()) < 1e-5);
        assert!(f.y.abs() < 1e-9 * lift);
        // Symmetric: no roll or yaw. Force at the quarter chord, x_r ahead of the c.g.
        let mo = br.wing.moment_body_nm;
        assert!(mo.x.abs() < 1e-9 * lift * p.span_m && mo.z.abs() < 1e-9 * lift * p.span_m);
        // Unswept and untapered: every strip's quarter chord is at the lift centroid.
        let x_r = g.wing_mac_quarter_chord_x_ft * FT_M;
        assert!(rel(mo.y, -x_r * f.z) < 1e-9);
        // Linearized form q S a w/V, good to (w/V)^2.
        let lin = 0.5 * rho * v * v * s_exp * a * w_up / v;
        assert!(rel(-f.z, lin) < 2.0 * (w_up / v).powi(2) + 1e-9);
    }
}

/// Rolling moment of a wing in w_up = k y: -rho V (a + cd0) k * integral of c (y^2/cos G - z_r
/// sin G y) over the exposed semispan; the section drag, along the in-plane flow, tilts with the
/// normal velocity like the lift does (docs/interaction.md).
fn gradient_roll_closed_form(p: &Params, input: &InteractionInput, k: f64) -> f64 {
    let g = &p.data.geometry;
    let b = g.span_ft * FT_M;
    let s = 0.5 * b;
    let lam = g.taper_ratio;
    let c_r = 2.0 * g.wing_area_ft2 * FT_M * FT_M / (b * (1.0 + lam));
    let y_r = 0.5 * g.fuselage_width_ft * FT_M;
    let dih = g.dihedral_deg.to_radians();
    let z_r = g.wing_root_quarter_chord_z_ft * FT_M;
    let e = (1.0 - lam) / s;
    // c(y) = c_r (1 - e y); integrals of c y^2 and c y.
    let i2 = c_r * ((s.powi(3) - y_r.powi(3)) / 3.0 - e * (s.powi(4) - y_r.powi(4)) / 4.0);
    let i1 = c_r * ((s.powi(2) - y_r.powi(2)) / 2.0 - e * (s.powi(3) - y_r.powi(3)) / 3.0);
    let a = p.data.interaction.wing_section_lift_slope_per_rad * pg(input);
    let v = input.air_vel_body_mps.x;
    let cd0 = p.data.interaction.section_cd0;
    -input.air.density_kgpm3 * v * (a + cd0) * k * (i2 / dih.cos() - z_r * dih.sin() * i1)
}

#[test]
fn linear_upwash_gradient_rolls_as_the_integral_says() {
    let input = level_input(60.0);
    // k s / V = 1e-3: linear range, so the strip sum must equal the integral up to the
    // midpoint rule's error.
    let k = 1e-3 * 60.0 / 5.2;
    let field = LinearUpwash {
        origin_ned_m: input.pos_ned_m,
        k_per_s: k,
    };
    // Rectangular wing: integral -rho V a c k (s^3 - y_r^3)/3 (times 2 wings / 2).
    let p = params(rectangular(learjet_data(), 20));
    let m = StripModel::new(&p).unwrap();
    let roll = m.increments_breakdown(&input, &field).wing.moment_body_nm.x;
    let exact = gradient_roll_closed_form(&p, &input, k);
    assert!(roll < 0.0, "upwash on the right wing rolls left");
    assert!(rel(roll, exact) < 1e-3, "{roll} vs {exact}");
    // The midpoint sum itself: integral minus N h^3/12 per wing of y^2 (exact for a quadratic).
    let g = &p.data.geometry;
    let (s, y_r) = (0.5 * g.span_ft * FT_M, 0.5 * g.fuselage_width_ft * FT_M);
    let h = (s - y_r) / 20.0;
    let midpoint = exact * (1.0 - 20.0 * h.powi(3) / 12.0 / ((s.powi(3) - y_r.powi(3)) / 3.0));
    assert!(rel(roll, midpoint) < 1e-5, "{roll} vs {midpoint}");

    // The shipped wing: taper, sweep (no effect on roll), dihedral and a low root.
    let p = params(learjet_data());
    let m = StripModel::new(&p).unwrap();
    let roll = m.increments_breakdown(&input, &field).wing.moment_body_nm.x;
    let exact = gradient_roll_closed_form(&p, &input, k);
    assert!(rel(roll, exact) < 1e-3, "{roll} vs {exact}");
}

#[test]
fn potential_vortex_on_the_wing_centre_rolls_as_the_closed_form() {
    // A vortex on the aircraft's axis puts y w(y) = Gamma/(2 pi) y^2/(rc^2 + y^2) on every strip:
    // L = -rho V a c Gamma/(2 pi) [(s - y_r) - rc (atan(s/rc) - atan(y_r/rc))].
    let p = params(rectangular(learjet_data(), 20));
    let m = StripModel::new(&p).unwrap();
    let input = level_input(60.0);
    let (gamma, rc) = (1.0, 0.3);
    let field = Vortices::new(vec![(0.0, input.pos_ned_m.z, gamma, rc)]);
    let roll = m.increments_breakdown(&input, &field).wing.moment_body_nm.x;
    let g = &p.data.geometry;
    let (s, y_r) = (0.5 * g.span_ft * FT_M, 0.5 * g.fuselage_width_ft * FT_M);
    let c = g.wing_area_ft2 / g.span_ft * FT_M;
    let a = p.data.interaction.wing_section_lift_slope_per_rad * pg(&input);
    let integral = (s - y_r) - rc * ((s / rc).atan() - (y_r / rc).atan());
    let exact = -input.air.density_kgpm3 * 60.0 * a * c * gamma / (2.0 * PI) * integral;
    assert!(rel(roll, exact) < 1e-3, "{roll} vs {exact}");
}

#[test]
fn rolling_moment_converges_with_strip_count() {
    let input = level_input(60.0);
    // A weak vortex under the right wing's mid-span, off the wing plane: no strip stalls.
    let field = Vortices::new(vec![(2.5, input.pos_ned_m.z + 0.8, 20.0, 0.8)]);
    let roll = |n: usize| {
        let mut d = learjet_data();
        d.interaction.wing_strips_per_semispan = n;
        let m = StripModel::new(&params(d)).unwrap();
        m.increments_breakdown(&input, &field).wing.moment_body_nm.x
    };
    let r: Vec<f64> = [10, 20, 40, 80, 160].iter().map(|&n| roll(n)).collect();
    let diffs: Vec<f64> = r.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    assert!(
        diffs.windows(2).all(|d| d[1] < 0.5 * d[0]),
        "not converging: {r:?}"
    );
    // 20 strips (the seed's count) are within 1 % of the converged value.
    assert!(rel(r[1], r[4]) < 0.01, "{r:?}");
    assert!(r[4] < 0.0);
}

#[test]
fn vortex_senses_follow_the_project_convention() {
    let p = params(learjet_data());
    let strip = StripModel::new(&p).unwrap();
    let boxes = BoxModel::new(&p).unwrap();
    let input = level_input(60.0);
    let z = input.pos_ned_m.z;
    // Seed 001's B-727 spacing and the middle strength, 1500 ft^2/s; core 1 m.
    let spacing = 25.6;
    let gamma = 1500.0 * FT_M * FT_M;
    let on_right = Vortices::pair(0.0, z, spacing, gamma, 1.0);
    let on_left = Vortices::pair(spacing, z, spacing, gamma, 1.0);
    let midway = Vortices::pair(0.5 * spacing, z, spacing, gamma, 1.0);
    for m in [&strip as &dyn WakeInteraction, &boxes] {
        let r = m.increments(&input, &on_right);
        assert!(
            r.moment_body_nm.x < 0.0,
            "on the right vortex: roll left, {r:?}"
        );
        let l = m.increments(&input, &on_left);
        assert!(
            l.moment_body_nm.x > 0.0,
            "on the left vortex: roll right, {l:?}"
        );
        // Mirror images: equal and opposite roll.
        assert!(rel(-l.moment_body_nm.x, r.moment_body_nm.x) < 1e-9);
        let mid = m.increments(&input, &midway);
        assert!(
            mid.force_body_n.z > 0.0,
            "between the cores: pushed down, {mid:?}"
        );
        assert!(mid.moment_body_nm.x.abs() < 1e-6 * mid.force_body_n.z * p.span_m);
    }
    // Seed 001 chose its strengths to upset the airplane: the rolling moment of a core
    // encounter exceeds the full-aileron rolling moment (Cl_da x 18 deg).
    let q_s_b = 0.5 * input.air.density_kgpm3 * 3600.0 * p.wing_area_m2 * p.span_m;
    let cl_wake = strip.increments(&input, &on_right).moment_body_nm.x / q_s_b;
    let cl_aileron = p.data.aero.as_ref().unwrap().cl_roll_da_per_rad
        * p.data.controls.aileron_limit_deg.to_radians();
    assert!(cl_wake.abs() > cl_aileron, "{cl_wake} vs {cl_aileron}");
}

#[test]
fn wake_sampled_in_ned_and_turned_into_body_axes() {
    // Banked 90 deg right (right wing down), body z points west: a wind blowing west moves the
    // air along body +z, a downwash, the same as a downward wind on a wings-level aircraft.
    let p = params(rectangular(learjet_data(), 20));
    let m = StripModel::new(&p).unwrap();
    let mut input = level_input(60.0);
    input.ned_from_body = DQuat::from_rotation_x(PI / 2.0);
    let west = m.increments_breakdown(&input, &Uniform(DVec3::new(0.0, -2.0, 0.0)));
    input.ned_from_body = DQuat::IDENTITY;
    let down = m.increments_breakdown(&input, &Uniform(DVec3::new(0.0, 0.0, 2.0)));
    assert!((west.wing.force_body_n - down.wing.force_body_n).length() < 1e-9);
    assert!(down.wing.force_body_n.z > 0.0);
    // An unnormalized RK4-stage quaternion gives the same loads.
    input.ned_from_body = DQuat::from_rotation_x(PI / 2.0) * 1.01;
    let west2 = m.increments_breakdown(&input, &Uniform(DVec3::new(0.0, -2.0, 0.0)));
    assert!((west2.wing.force_body_n - down.wing.force_body_n).length() < 1e-9);
}

#[test]
fn local_stall_limits_the_increment() {
    let p = params(learjet_data());
    let m = StripModel::new(&p).unwrap();
    let input = level_input(60.0);
    let ic = &p.data.interaction;
    // Upwash of 30 deg: every wing strip at its cl_max.
    let w = 60.0 * 30f64.to_radians().tan();
    let br = m.increments_breakdown(&input, &Uniform(DVec3::new(0.0, 0.0, -w)));
    let flow = m.local_flow(&input, &Uniform(DVec3::new(0.0, 0.0, -w)));
    let mut expected = 0.0;
    for (st, fl) in m.strips().iter().zip(&flow) {
        if matches!(st.surface, Surface::LeftWing | Surface::RightWing) {
            assert!(
                ic.wing_section_cl0 + st.lift_slope_per_rad * fl.alpha_rad > ic.wing_section_cl_max
            );
            let n = st.normal_body;
            let l1 = fl.qbar_pa * st.area_m2 * st.cl_max;
            let l0 = fl.qbar_no_wake_pa * st.area_m2 * st.cl0;
            // Lift normal to the in-plane flow: body-z part -L cos(alpha) n.z.
            expected += -(l1 * fl.alpha_rad.cos() - l0 * fl.alpha_no_wake_rad.cos()) * n.z;
        }
    }
    // Section drag along the in-plane flow adds to z as well: subtract it to compare the lift.
    // Its z part is -q S cd0 sin(alpha) n.z (zero without the wake).
    let cd = ic.section_cd0;
    let drag_z: f64 = m
        .strips()
        .iter()
        .zip(&flow)
        .filter(|(s, _)| matches!(s.surface, Surface::LeftWing | Surface::RightWing))
        .map(|(s, fl)| -fl.qbar_pa * s.area_m2 * cd * fl.alpha_rad.sin() * s.normal_body.z)
        .sum();
    let got = br.wing.force_body_n.z;
    assert!(
        rel(got - drag_z, expected) < 1e-6,
        "{got} {drag_z} {expected}"
    );
}

#[test]
fn flaps_raise_the_stall_limit_of_the_flapped_strips() {
    let p = params(learjet_data());
    let mut m = StripModel::new(&p).unwrap();
    let input = level_input(60.0);
    let w = 60.0 * 20f64.to_radians().tan();
    let field = Uniform(DVec3::new(0.0, 0.0, -w));
    let clean = m.increments(&input, &field).force_body_n.z;
    m.set_flaps_deg(p.data.aero.as_ref().unwrap().flaps.reference_deg);
    let ic = &p.data.interaction;
    let y_flap = ic.flap_span_semispan_fraction * 0.5 * p.span_m;
    for st in m
        .strips()
        .iter()
        .filter(|s| s.surface == Surface::RightWing)
    {
        let flapped = st.force_point_body_m.y < y_flap;
        let want = ic.wing_section_cl_max
            + if flapped {
                ic.wing_section_cl_max_flaps_increment
            } else {
                0.0
            };
        assert_eq!(st.cl_max, want);
    }
    let flapped = m.increments(&input, &field).force_body_n.z;
    // Stalled strips: the increment is (cl_max - cl0) bounded; flaps raise cl_max more than
    // cl0 here, so the wake's extra lift grows.
    assert!(flapped < clean, "{flapped} vs {clean}");
}

#[test]
fn box_and_strip_models_agree_on_a_weak_smooth_field() {
    let p = params(learjet_data());
    let strip = StripModel::new(&p).unwrap();
    let boxes = BoxModel::new(&p).unwrap();
    let input = level_input(60.0);
    let z = input.pos_ned_m.z;
    // Large-core vortices (core 6 m, about the wing's semispan): smooth over each box.
    for (y, dz, gamma) in [(4.0, -1.0, 40.0), (-3.0, 2.0, -40.0), (9.0, 0.5, 60.0)] {
        let field = Vortices::new(vec![(y, z + dz, gamma, 6.0)]);
        let s = strip.increments(&input, &field);
        let b = boxes.increments(&input, &field);
        for (name, sv, bv) in [
            ("roll", s.moment_body_nm.x, b.moment_body_nm.x),
            ("Z", s.force_body_n.z, b.force_body_n.z),
        ] {
            assert_eq!(sv.signum(), bv.signum(), "{name}: {sv} vs {bv}");
            let ratio = bv / sv;
            assert!((0.75..1.33).contains(&ratio), "{name}: box/strip {ratio}");
        }
    }
}

#[test]
fn box_model_rolls_the_same_way_in_a_linear_gradient() {
    let p = params(learjet_data());
    let strip = StripModel::new(&p).unwrap();
    let boxes = BoxModel::new(&p).unwrap();
    let input = level_input(60.0);
    for k in [0.05, -0.05] {
        let field = LinearUpwash {
            origin_ned_m: input.pos_ned_m,
            k_per_s: k,
        };
        let s = strip.increments(&input, &field).moment_body_nm.x;
        let b = boxes.increments(&input, &field).moment_body_nm.x;
        assert_eq!(s.signum(), -k.signum());
        assert_eq!(b.signum(), s.signum());
        // One sample per box under-weights the outboard strips (Cauchy-Schwarz): the box roll is
        // a little smaller in magnitude than the strip roll.
        let ratio = b / s;
        assert!((0.85..=1.0).contains(&ratio), "box/strip {ratio}");
    }
}

#[test]
fn box_model_in_a_uniform_field_is_the_strip_model_at_free_stream_dynamic_pressure() {
    // Uniform wake: every strip and every box sees the same local flow, so the models differ
    // only by the local dynamic pressure seed 000 leaves out: a relative (w/V)^2.
    let p = params(learjet_data());
    let strip = StripModel::new(&p).unwrap();
    let boxes = BoxModel::new(&p).unwrap();
    let input = level_input(60.0);
    let w = 0.6;
    let field = Uniform(DVec3::new(0.0, 0.0, -w));
    let s = strip.increments(&input, &field);
    let b = boxes.increments(&input, &field);
    let tol = 3.0 * (w / 60.0f64).powi(2);
    assert!(rel(b.force_body_n.z, s.force_body_n.z) < tol);
    assert!(rel(b.moment_body_nm.y, s.moment_body_nm.y) < tol);
}

#[test]
fn box_coefficients_sum_to_the_whole_airframe() {
    let p = params(learjet_data());
    let boxes = BoxModel::new(&p).unwrap();
    let (alpha, beta) = (0.05, 0.02);
    // Every strip and station belongs to exactly one box.
    let strips: usize = boxes.boxes().iter().map(|b| b.strips.len()).sum();
    let stations: usize = boxes.boxes().iter().map(|b| b.stations.len()).sum();
    assert_eq!(strips, boxes.layout().strips.len());
    assert_eq!(stations, boxes.layout().fuselage.len());
    for b in boxes.boxes() {
        assert!(
            !b.strips.is_empty() || !b.stations.is_empty(),
            "{:?} is empty",
            b.kind
        );
    }
    // The wing boxes mirror each other; the right wing lifts (cz < 0) and rolls left.
    let li = boxes.box_coefficients(BoxKind::LeftInboardWing, alpha, 0.0, 0.2);
    let ri = boxes.box_coefficients(BoxKind::RightInboardWing, alpha, 0.0, 0.2);
    assert!(rel(li.cz, ri.cz) < 1e-12 && rel(li.cl_roll, -ri.cl_roll) < 1e-12);
    assert!(ri.cz < 0.0 && ri.cl_roll < 0.0);
    // Sideslip: the fin pushes left and yaws the nose into the wind (weathercock).
    let fin = boxes.box_coefficients(BoxKind::Fin, 0.0, beta, 0.2);
    let fin0 = boxes.box_coefficients(BoxKind::Fin, 0.0, 0.0, 0.2);
    assert!(fin.cy < fin0.cy && fin.cn > fin0.cn);
    // Compressibility raises the lift slope by the Prandtl-Glauert factor.
    let lo = boxes.box_coefficients(BoxKind::RightOutboardWing, 0.02, 0.0, 0.0)
        - boxes.box_coefficients(BoxKind::RightOutboardWing, 0.0, 0.0, 0.0);
    let hi = boxes.box_coefficients(BoxKind::RightOutboardWing, 0.02, 0.0, 0.6)
        - boxes.box_coefficients(BoxKind::RightOutboardWing, 0.0, 0.0, 0.6);
    assert!(rel(hi.cz / lo.cz, 1.0 / (1.0f64 - 0.36).sqrt()) < 1e-3);
    assert_eq!(BOX_KINDS.len(), 7);
}

#[test]
fn box_local_flow_sees_the_wake_at_the_control_points() {
    let p = params(learjet_data());
    let boxes = BoxModel::new(&p).unwrap();
    let input = level_input(60.0);
    let w = 3.0;
    let flow = boxes.local_flow(&input, &Uniform(DVec3::new(0.0, 0.0, -w)));
    for f in flow {
        assert!((f.alpha_rad - (w / 60.0f64).atan()).abs() < 1e-8);
        assert!(f.alpha_ref_rad.abs() < 1e-12);
        assert!((f.mach - (3600.0 + w * w).sqrt() / input.air.speed_of_sound_mps).abs() < 1e-12);
    }
}

#[test]
fn bad_interaction_data_is_rejected_by_name() {
    let mut d = learjet_data();
    d.interaction.wing_strips_per_semispan = 0;
    // Loading the aircraft refuses it (the models would too), naming the field.
    let e = Params::new(d).unwrap_err();
    assert_eq!(e.field, "interaction.wing_strips_per_semispan");
    let mut d = learjet_data();
    d.interaction.compressibility_mach_limit = 1.0;
    assert_eq!(
        Params::new(d).unwrap_err().field,
        "interaction.compressibility_mach_limit"
    );
    let mut d = learjet_data();
    d.interaction.wing_section_cl_max = f64::NAN;
    assert_eq!(
        d.interaction.validate().unwrap_err().field,
        "interaction.wing_section_cl_max"
    );
    let mut d = learjet_data();
    d.geometry.fuselage_width_ft = d.geometry.span_ft;
    assert_eq!(
        StripModel::new(&params(d)).unwrap_err().field,
        "geometry.fuselage_width_ft"
    );
}

#[test]
fn non_finite_state_never_panics() {
    let p = params(learjet_data());
    let strip = StripModel::new(&p).unwrap();
    let boxes = BoxModel::new(&p).unwrap();
    let field = Vortices::pair(0.0, -300.0, 25.6, 139.4, 1.0);
    let mut input = level_input(60.0);
    input.air_vel_body_mps = DVec3::new(f64::NAN, 0.0, 0.0);
    input.ned_from_body = DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0);
    let _ = strip.increments(&input, &field);
    let _ = boxes.increments(&input, &field);
    input.air_vel_body_mps = DVec3::ZERO;
    input.air = Air {
        speed_of_sound_mps: 0.0,
        ..input.air
    };
    let _ = strip.increments(&input, &field);
    let _ = boxes.increments(&input, &field);
}

/// The box model's batched kernel (flows set one by one, both flows of every element in one
/// padded loop, sums in a fixed order) gives the same increment as evaluating each box's
/// coefficients on its own from its local angles and Mach numbers, `sum C_box(new) - C_box(ref)`.
#[test]
fn box_kernel_increment_equals_the_per_box_sum() {
    let p = params(learjet_data());
    let boxes = BoxModel::new(&p).unwrap();
    let field = Vortices::pair(0.8, -300.5, 25.6, 139.4, 1.0);
    let mut input = level_input(62.0);
    input.ned_from_body = DQuat::from_euler(glam::EulerRot::ZYX, 0.05, 0.07, -0.2);
    input.omega_body_radps = DVec3::new(-0.3, 0.02, 0.04);
    input.air_vel_body_mps = DVec3::new(61.0, 0.5, 4.3);
    let got = boxes.coefficient_increment(&input, &field);
    let flows = boxes.local_flow(&input, &field);
    // The field moves the wing's mean angle: the tail's lagged downwash is in the comparison.
    assert!(
        flows[6].htail_downwash_rad.abs() > 1e-4,
        "{}",
        flows[6].htail_downwash_rad
    );
    let mut want = flight::boxes::BoxCoefficients::default();
    for (b, f) in boxes.boxes().iter().zip(flows) {
        want += boxes.box_coefficients_with_downwash(
            b.kind,
            f.alpha_rad,
            f.beta_rad,
            f.mach,
            f.htail_downwash_rad,
        ) - boxes.box_coefficients(b.kind, f.alpha_ref_rad, f.beta_ref_rad, f.mach_ref);
    }
    assert!(
        got.cl_roll.abs() > 1e-3,
        "the field should roll the aircraft: {got:?}"
    );
    for (g, w) in [
        (got.cx, want.cx),
        (got.cy, want.cy),
        (got.cz, want.cz),
        (got.cl_roll, want.cl_roll),
        (got.cm, want.cm),
        (got.cn, want.cn),
    ] {
        // The per-box path goes through `local_flow`'s angles (`atan2_fast`, 2e-7 rad) and back
        // to a direction, so it agrees to about 1e-7; a wrong element or flow would be O(0.01).
        assert!((g - w).abs() < 1e-6, "{got:?} vs {want:?}");
    }
}

/// Upwash `w_up` (m/s) at the points (wings level, heading north: body axes along NED from
/// the c.g.) where `inside` holds, none elsewhere.
struct UpwashWhere<F: Fn(DVec3) -> bool> {
    cg_ned_m: DVec3,
    inside: F,
    w_up_mps: f64,
}
impl<F: Fn(DVec3) -> bool> WindField for UpwashWhere<F> {
    fn wind_ned_mps(&self, p: &[DVec3], out: &mut [DVec3]) {
        for (o, q) in out.iter_mut().zip(p) {
            let w = if (self.inside)(*q - self.cg_ned_m) {
                -self.w_up_mps
            } else {
                0.0
            };
            *o = DVec3::new(0.0, 0.0, w);
        }
    }
}

fn with_downwash_gradient(g: f64) -> Params {
    let mut d = learjet_data();
    d.geometry.htail_downwash_gradient = g;
    params(d)
}

#[test]
fn tail_feels_one_minus_the_downwash_gradient_of_a_uniform_field() {
    // Etkin & Reid: the tail's angle changes by (1 - d(epsilon)/d(alpha)) of the wing's. In a
    // uniform field the lag points see what the tail sees, so the tail's increment is that share
    // of its increment without downwash (to second order in w/V and the dihedral's cosine).
    let input = level_input(60.0);
    let field = Uniform(DVec3::new(0.0, 0.0, -0.3));
    let htail = |g: f64| {
        let m = StripModel::new(&with_downwash_gradient(g)).unwrap();
        m.increments_breakdown(&input, &field).htail
    };
    let (free, lagged) = (htail(0.0), htail(0.35));
    let ratio = lagged.force_body_n.z / free.force_body_n.z;
    assert!((ratio - 0.65).abs() < 2e-3, "{ratio}");
    let ratio_m = lagged.moment_body_nm.y / free.moment_body_nm.y;
    assert!((ratio_m - 0.65).abs() < 5e-3, "{ratio_m}");
    // The box model does the same with its wing boxes.
    let box_m = |g: f64| {
        let m = BoxModel::new(&with_downwash_gradient(g)).unwrap();
        m.increments(&input, &field).moment_body_nm.y
    };
    let strip_m = |g: f64| {
        let m = StripModel::new(&with_downwash_gradient(g)).unwrap();
        m.increments(&input, &field).moment_body_nm.y
    };
    // The pitching moments differ by the tail's share only: the same change in both models.
    let (db, ds) = (box_m(0.35) - box_m(0.0), strip_m(0.35) - strip_m(0.0));
    assert!(rel(db, ds) < 0.01, "box {db} vs strip {ds}");
    // Less tail lift behind the c.g.: less nose-down moment.
    assert!(ds > 0.0, "{ds}");
}

#[test]
fn tail_downwash_arrives_one_tail_arm_later() {
    let p = with_downwash_gradient(0.35);
    let m = StripModel::new(&p).unwrap();
    let input = level_input(60.0);
    let lag = m.layout().downwash_lag_m;
    let groups = &m.layout().downwash_groups;
    // Upwash behind the wing (x < -3 m) and outboard of the tail's span: the tail and the wing
    // see no wake themselves, but the wing's outer groups were in it one tail arm earlier.
    let y_edge = 0.5 * p.data.geometry.htail_span_ft * FT_M + 0.3;
    let outside = move |q: DVec3| q.x < -3.0 && q.y.abs() > y_edge;
    let behind = UpwashWhere {
        cg_ned_m: input.pos_ned_m,
        inside: outside,
        w_up_mps: 0.3,
    };
    let br = m.increments_breakdown(&input, &behind);
    assert_eq!(br.wing, Loads::default());
    // The extra downwash the wing shed then reaches the tail now: it loses lift (body z force
    // down, +z) and pitches the nose up.
    let t = br.htail;
    assert!(t.force_body_n.z > 0.0 && t.moment_body_nm.y > 0.0, "{t:?}");
    // Its size: d(eps)/d(alpha) x the lift-weighted share of the wing that was in the upwash x
    // its angle change there; a uniform downwash of that angle on the tail alone, without
    // lag, gives the same tail load.
    let share: f64 = groups
        .iter()
        .filter(|g| outside(g.point_body_m - DVec3::X * lag))
        .map(|g| g.lift_share)
        .sum();
    assert!(share > 0.1 && share < 0.9, "{share}");
    let wing_cos = p.data.geometry.dihedral_deg.to_radians().cos();
    let delta = 0.35 * share * (0.3 * wing_cos / 60.0f64).atan();
    let m0 = StripModel::new(&with_downwash_gradient(0.0)).unwrap();
    let tail_only = UpwashWhere {
        cg_ned_m: input.pos_ned_m,
        inside: |q: DVec3| q.x < -3.0,
        w_up_mps: -60.0 * delta.tan(),
    };
    let want = m0.increments_breakdown(&input, &tail_only).htail;
    // They differ by the section drag: a real downwash velocity tilts it with the flow, the
    // lagged angle does not (cd0 / a of the normal force).
    let cd0_over_a = p.data.interaction.section_cd0 / p.data.geometry.htail_lift_slope_per_rad;
    assert!(
        rel(t.force_body_n.z, want.force_body_n.z) < cd0_over_a + 2e-4,
        "{t:?} vs {want:?}"
    );
    // Upwash on the wing alone, now: the tail feels nothing yet (no instantaneous downwash).
    let ahead = UpwashWhere {
        cg_ned_m: input.pos_ned_m,
        inside: |q: DVec3| q.x > -3.0,
        w_up_mps: 0.3,
    };
    let br = m.increments_breakdown(&input, &ahead);
    assert!(br.wing.force_body_n.z < 0.0);
    assert_eq!(br.htail, Loads::default());
}

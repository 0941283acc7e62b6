//! The instrument panel of seed 001 Table II: layout (pure, public, for tests and tools) and the
//! drawing of all thirteen instruments as triangles and atlas text.

use std::f32::consts::{PI, TAU};

use glam::{DVec2, Vec2};

use crate::camera::PixelRect;
use crate::color::{Rgba, palette};
use crate::config::RenderConfig;
use crate::mesh::{Align, UiMesh, clock_dir};
use crate::state::{CockpitState, GearPosition, Overlay, finite_or_zero};
use crate::text::{FontKind, GlyphAtlas};

/// The thirteen instruments of seed 001 Table II, numbered as there.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Instrument {
    /// 1: indicated angle of attack.
    AngleOfAttack,
    /// 2: indicated airspeed, kt.
    Airspeed,
    /// 3: turn and bank (turn needle and slip ball).
    TurnBank,
    /// 4: attitude director indicator.
    Adi,
    /// 5: horizontal situation indicator, glideslope on the right, localizer at the bottom.
    Hsi,
    /// 6: control surface (trim) status: stabilizer and aileron trim.
    Trim,
    /// 7: altimeter.
    Altimeter,
    /// 8: instantaneous vertical speed indicator.
    VerticalSpeed,
    /// 9: normal acceleration, g.
    NormalAcceleration,
    /// 10: clock.
    Clock,
    /// 11: engine rpm, both engines.
    EngineRpm,
    /// 12: flap deflection.
    Flaps,
    /// 13: gear status lights UP, DOWN.
    Gear,
}

impl Instrument {
    /// All instruments in Table II order.
    pub const ALL: [Instrument; 13] = [
        Instrument::AngleOfAttack,
        Instrument::Airspeed,
        Instrument::TurnBank,
        Instrument::Adi,
        Instrument::Hsi,
        Instrument::Trim,
        Instrument::Altimeter,
        Instrument::VerticalSpeed,
        Instrument::NormalAcceleration,
        Instrument::Clock,
        Instrument::EngineRpm,
        Instrument::Flaps,
        Instrument::Gear,
    ];

    /// Item number in seed 001 Table II.
    pub fn table_ii_number(self) -> u8 {
        self as u8 + 1
    }

    /// Short placard name.
    pub fn placard(self) -> &'static str {
        match self {
            Instrument::AngleOfAttack => "AOA",
            Instrument::Airspeed => "IAS",
            Instrument::TurnBank => "TURN/BANK",
            Instrument::Adi => "ADI",
            Instrument::Hsi => "HSI",
            Instrument::Trim => "TRIM",
            Instrument::Altimeter => "ALT",
            Instrument::VerticalSpeed => "IVSI",
            Instrument::NormalAcceleration => "G",
            Instrument::Clock => "CLOCK",
            Instrument::EngineRpm => "RPM",
            Instrument::Flaps => "FLAPS",
            Instrument::Gear => "GEAR",
        }
    }

    /// Panel slot `(row, column)` in the 2 x 7 grid: a "basic T" with the ADI top centre,
    /// airspeed left of it, altimeter right, HSI below, turn/bank and vertical speed either side.
    fn slot(self) -> (usize, usize) {
        match self {
            Instrument::Clock => (0, 0),
            Instrument::AngleOfAttack => (0, 1),
            Instrument::Airspeed => (0, 2),
            Instrument::Adi => (0, 3),
            Instrument::Altimeter => (0, 4),
            Instrument::NormalAcceleration => (0, 5),
            Instrument::EngineRpm => (0, 6),
            Instrument::Gear => (1, 0),
            Instrument::Trim => (1, 1),
            Instrument::TurnBank => (1, 2),
            Instrument::Hsi => (1, 3),
            Instrument::VerticalSpeed => (1, 4),
            Instrument::Flaps => (1, 5),
        }
    }

    /// The linear dial of a single-needle instrument: value range and needle angles
    /// (clockwise from 12 o'clock). `None` for instruments without one.
    pub fn dial_scale(self) -> Option<DialScale> {
        let deg = |d: f64| d.to_radians();
        match self {
            Instrument::AngleOfAttack => Some(DialScale::new(-5.0, 30.0, deg(-135.0), deg(135.0))),
            Instrument::Airspeed => Some(DialScale::new(40.0, 260.0, deg(15.0), deg(345.0))),
            Instrument::NormalAcceleration => {
                Some(DialScale::new(-2.0, 5.0, deg(-180.0), deg(135.0)))
            }
            Instrument::Flaps => Some(DialScale::new(0.0, 40.0, deg(-30.0), deg(150.0))),
            Instrument::EngineRpm => Some(DialScale::new(0.0, 110.0, deg(-120.0), deg(120.0))),
            _ => None,
        }
    }
}

/// A linear dial: `min..max` maps onto needle angles `angle_min_rad..angle_max_rad`, measured
/// clockwise from 12 o'clock; values outside are pinned at the stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DialScale {
    /// Value at the lower stop.
    pub min: f64,
    /// Value at the upper stop.
    pub max: f64,
    /// Needle angle at `min`, rad clockwise from 12 o'clock.
    pub angle_min_rad: f64,
    /// Needle angle at `max`, rad clockwise from 12 o'clock.
    pub angle_max_rad: f64,
}

impl DialScale {
    const fn new(min: f64, max: f64, angle_min_rad: f64, angle_max_rad: f64) -> Self {
        Self {
            min,
            max,
            angle_min_rad,
            angle_max_rad,
        }
    }
}

/// Needle angle of `value` on `scale`, rad clockwise from 12 o'clock (non-finite reads `min`).
pub fn dial_angle_rad(scale: &DialScale, value: f64) -> f64 {
    let v = if value.is_finite() { value } else { scale.min };
    let t = ((v - scale.min) / (scale.max - scale.min)).clamp(0.0, 1.0);
    scale.angle_min_rad + t * (scale.angle_max_rad - scale.angle_min_rad)
}

/// IVSI needle angle, rad clockwise from 12 o'clock: zero at 9 o'clock, climb clockwise, descent
/// anticlockwise, 170 deg at the 6,000 ft/min stop; expanded near zero like real IVSIs (half the
/// travel for the first 1,000 ft/min, a quarter for the next 1,000, a quarter for 2,000-6,000).
pub fn ivsi_angle_rad(vertical_speed_fpm: f64) -> f64 {
    let v = finite_or_zero(vertical_speed_fpm);
    let a = v.abs().min(6000.0);
    let t = if a <= 1000.0 {
        0.5 * a / 1000.0
    } else if a <= 2000.0 {
        0.5 + 0.25 * (a - 1000.0) / 1000.0
    } else {
        0.75 + 0.25 * (a - 2000.0) / 4000.0
    };
    -std::f64::consts::FRAC_PI_2 + v.signum() * t * 170f64.to_radians()
}

/// Where one instrument sits: its face centre and radius (square instruments: half the side).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaugeGeometry {
    /// Face centre, frame px.
    pub center_px: DVec2,
    /// Face radius, px (inside the bezel).
    pub radius_px: f64,
}

/// The frame's split into outside view, panel and status line, and the instrument positions.
#[derive(Clone, Debug, PartialEq)]
pub struct PanelLayout {
    /// The outside view (top of the frame).
    pub outside: PixelRect,
    /// The instrument panel, status line included.
    pub panel: PixelRect,
    /// The status line strip at the bottom.
    pub status: PixelRect,
    /// Grid pitch, px.
    pub pitch_px: f64,
    gauges: Vec<GaugeGeometry>,
    spare: GaugeGeometry,
}

impl PanelLayout {
    /// The layout for a frame size and panel fraction.
    pub fn new(config: &RenderConfig) -> Self {
        let w = f64::from(config.width_px);
        let h = f64::from(config.height_px);
        let outside_h = f64::from(config.outside_height_px());
        let panel_h = h - outside_h;
        let status_h = if panel_h >= 40.0 {
            (panel_h * 0.065).round().clamp(10.0, 22.0)
        } else {
            0.0
        };
        let glare_h = (panel_h * 0.03).round();
        let area_top = outside_h + glare_h;
        let area_h = (panel_h - status_h - glare_h).max(0.0);
        let row_h = area_h / 2.0;
        let pitch = row_h.min(w / 7.0);
        let radius = 0.41 * pitch;
        let at = |row: usize, col: usize| GaugeGeometry {
            center_px: DVec2::new(
                0.5 * w + (col as f64 - 3.0) * pitch,
                area_top + (row as f64 + 0.5) * row_h - 0.055 * pitch,
            ),
            radius_px: radius,
        };
        let gauges = Instrument::ALL
            .iter()
            .map(|i| {
                let (row, col) = i.slot();
                at(row, col)
            })
            .collect();
        Self {
            outside: PixelRect {
                x_px: 0.0,
                y_px: 0.0,
                width_px: w,
                height_px: outside_h,
            },
            panel: PixelRect {
                x_px: 0.0,
                y_px: outside_h,
                width_px: w,
                height_px: panel_h,
            },
            status: PixelRect {
                x_px: 0.0,
                y_px: h - status_h,
                width_px: w,
                height_px: status_h,
            },
            pitch_px: pitch,
            gauges,
            spare: at(1, 6),
        }
    }

    /// Where `instrument` is drawn.
    pub fn gauge(&self, instrument: Instrument) -> GaugeGeometry {
        self.gauges[instrument as usize]
    }

    /// Centre of the glideslope pointer on the HSI's right-hand scale (item 5), px.
    pub fn glideslope_pointer_px(&self, gs_dev_dots: f64) -> DVec2 {
        let g = self.gauge(Instrument::Hsi);
        hsi_gs_pointer(g.center_px, g.radius_px, gs_dev_dots)
    }

    /// Centre of the localizer pointer on the HSI's bottom scale (item 5), px.
    pub fn localizer_pointer_px(&self, loc_dev_dots: f64) -> DVec2 {
        let g = self.gauge(Instrument::Hsi);
        hsi_loc_pointer(g.center_px, g.radius_px, loc_dev_dots)
    }

    /// Row of the flight director's pitch bar on the ADI (item 4) for a commanded pitch change,
    /// px: on the ball's own pitch scale, so the bar sits where the commanded attitude is.
    pub fn fd_pitch_bar_y_px(&self, pitch_change_rad: f64) -> f64 {
        let g = self.gauge(Instrument::Adi);
        fd_pitch_bar_y(g.center_px.y, g.radius_px, pitch_change_rad)
    }

    /// Column of the flight director's bank bar on the ADI (item 4) for a commanded bank
    /// change, px.
    pub fn fd_bank_bar_x_px(&self, bank_change_rad: f64) -> f64 {
        let g = self.gauge(Instrument::Adi);
        fd_bank_bar_x(g.center_px.x, g.radius_px, bank_change_rad)
    }

    /// Centre of a gear status light (item 13): `Up`, `Down` or `Transit`, px.
    pub fn gear_light_px(&self, light: GearPosition) -> DVec2 {
        let g = self.gauge(Instrument::Gear);
        gear_light(g.center_px, g.radius_px, light)
    }

    /// Centre of the slip ball (item 3) for a lateral specific force and load factor, px.
    pub fn slip_ball_px(&self, lateral_specific_force_g: f64, nz_g: f64) -> DVec2 {
        let g = self.gauge(Instrument::TurnBank);
        slip_ball(g.center_px, g.radius_px, lateral_specific_force_g, nz_g)
    }
}

/// ADI ball: radius per gauge radius, and degrees of pitch per ball radius.
const ADI_BALL_RADIUS: f64 = 0.86;
const ADI_DEG_PER_BALL_RADIUS: f64 = 28.0;
/// The pitch bar's travel, deg of pitch change (it stays inside the ball; the law's own limit,
/// `config/cockpit/flight_director.toml`, is smaller).
const FD_PITCH_TRAVEL_DEG: f64 = 10.0;
/// The bank bar's travel: `FD_BANK_TRAVEL` gauge radii at `FD_BANK_FULL_DEG` of bank change.
const FD_BANK_FULL_DEG: f64 = 20.0;
const FD_BANK_TRAVEL: f64 = 0.6;
/// Half length of a command bar, gauge radii.
const FD_BAR_HALF: f64 = 0.5;

fn fd_pitch_bar_y(cy: f64, r: f64, pitch_change_rad: f64) -> f64 {
    let deg = finite_or_zero(pitch_change_rad)
        .to_degrees()
        .clamp(-FD_PITCH_TRAVEL_DEG, FD_PITCH_TRAVEL_DEG);
    // Pull up: the bar above the symbol (y grows downwards).
    cy - deg * ADI_BALL_RADIUS * r / ADI_DEG_PER_BALL_RADIUS
}

fn fd_bank_bar_x(cx: f64, r: f64, bank_change_rad: f64) -> f64 {
    let frac = (finite_or_zero(bank_change_rad).to_degrees() / FD_BANK_FULL_DEG).clamp(-1.0, 1.0);
    // Roll right: the bar right of centre.
    cx + frac * FD_BANK_TRAVEL * r
}

/// HSI rose centre and radius: shifted up-left to leave room for the deviation scales.
fn hsi_rose(c: DVec2, r: f64) -> (DVec2, f64) {
    (c + DVec2::new(-0.1 * r, -0.1 * r), 0.8 * r)
}

/// Spacing of the deviation dots on the HSI side scales, per gauge radius.
const HSI_DOT_SPACING: f64 = 0.2;

fn hsi_gs_pointer(c: DVec2, r: f64, gs_dev_dots: f64) -> DVec2 {
    let (rose_c, _) = hsi_rose(c, r);
    let gs = finite_or_zero(gs_dev_dots).clamp(-2.5, 2.5);
    // Above the path (positive) the path lies below: the pointer sits below centre.
    DVec2::new(c.x + 0.86 * r, rose_c.y + gs * HSI_DOT_SPACING * r)
}

fn hsi_loc_pointer(c: DVec2, r: f64, loc_dev_dots: f64) -> DVec2 {
    let (rose_c, _) = hsi_rose(c, r);
    let loc = finite_or_zero(loc_dev_dots).clamp(-2.5, 2.5);
    // Right of course (positive) the course lies left: the pointer sits left of centre.
    DVec2::new(rose_c.x - loc * HSI_DOT_SPACING * r, c.y + 0.86 * r)
}

fn gear_light(c: DVec2, r: f64, light: GearPosition) -> DVec2 {
    let dy = match light {
        GearPosition::Up => -0.42,
        GearPosition::Down => 0.08,
        GearPosition::Transit => 0.58,
    };
    c + DVec2::new(0.0, dy * r)
}

/// Slip tube: an arc of radius 1.6 r whose lowest point is 0.7 r below the gauge centre,
/// spanning +-16 deg.
const SLIP_TUBE_RADIUS: f64 = 1.6;
const SLIP_TUBE_BOTTOM: f64 = 0.7;
const SLIP_HALF_ARC_DEG: f64 = 16.0;

fn slip_ball(c: DVec2, r: f64, ny_g: f64, nz_g: f64) -> DVec2 {
    let tube_r = SLIP_TUBE_RADIUS * r;
    let tube_c = c + DVec2::new(0.0, SLIP_TUBE_BOTTOM * r - tube_r);
    let ny = finite_or_zero(ny_g);
    let nz = finite_or_zero(nz_g).max(0.2);
    // The ball settles along the apparent gravity, opposite to the specific force.
    let limit = SLIP_HALF_ARC_DEG.to_radians() - 0.03;
    let a = (-ny).atan2(nz).clamp(-limit, limit);
    tube_c + DVec2::new(tube_r * a.sin(), tube_r * a.cos())
}

// ---------------------------------------------------------------------------------------------
// Drawing

/// Drawing context: `s` collects the static layer (faces, scales, legends, drawn once into a
/// cached texture), `d` the dynamic layer (needles, moving cards, readouts, drawn every frame).
struct Ctx<'a> {
    s: &'a mut UiMesh,
    d: &'a mut UiMesh,
    atlas: &'a mut GlyphAtlas,
}

impl Ctx<'_> {
    /// Static text.
    fn text(
        &mut self,
        kind: FontKind,
        px: f32,
        pos: Vec2,
        align: Align,
        color: Rgba,
        s: &str,
    ) -> f32 {
        self.s.text(self.atlas, kind, px, pos, align, color, s)
    }

    /// Dynamic text.
    fn text_d(
        &mut self,
        kind: FontKind,
        px: f32,
        pos: Vec2,
        align: Align,
        color: Rgba,
        s: &str,
    ) -> f32 {
        self.d.text(self.atlas, kind, px, pos, align, color, s)
    }
}

fn v2(p: DVec2) -> Vec2 {
    p.as_vec2()
}

/// Draws the panel for `state`: the static layer into `stat`, the moving parts into `dynamic`.
/// The static layer depends only on the layout.
pub(crate) fn draw_panel(
    stat: &mut UiMesh,
    dynamic: &mut UiMesh,
    atlas: &mut GlyphAtlas,
    layout: &PanelLayout,
    state: &CockpitState,
) {
    let mut cx = Ctx {
        s: stat,
        d: dynamic,
        atlas,
    };
    let p = layout.panel;
    if p.height_px < 1.0 {
        return;
    }
    cx.s.rect(
        p.x_px as f32,
        p.y_px as f32,
        p.width_px as f32,
        p.height_px as f32,
        palette::panel(),
    );
    let glare = (p.height_px * 0.03).round() as f32;
    cx.s.rect(
        p.x_px as f32,
        p.y_px as f32,
        p.width_px as f32,
        glare,
        palette::glare_shield(),
    );
    if let Some(o) = &state.overlay {
        draw_overlay(&mut cx, layout, o);
    }
    if layout.pitch_px < 8.0 {
        draw_status(&mut cx, layout, &state.status_text);
        return;
    }
    for inst in Instrument::ALL {
        let g = layout.gauge(inst);
        let c = v2(g.center_px);
        let r = g.radius_px as f32;
        match inst {
            Instrument::AngleOfAttack => draw_aoa(&mut cx, c, r, state),
            Instrument::Airspeed => draw_ias(&mut cx, c, r, state),
            Instrument::TurnBank => draw_turn_bank(&mut cx, c, r, state),
            Instrument::Adi => draw_adi(&mut cx, c, r, state),
            Instrument::Hsi => draw_hsi(&mut cx, c, r, state),
            Instrument::Trim => draw_trim(&mut cx, c, r, state),
            Instrument::Altimeter => draw_altimeter(&mut cx, c, r, state),
            Instrument::VerticalSpeed => draw_ivsi(&mut cx, c, r, state),
            Instrument::NormalAcceleration => draw_g(&mut cx, c, r, state),
            Instrument::Clock => draw_clock(&mut cx, c, r, state),
            Instrument::EngineRpm => draw_rpm(&mut cx, c, r, state),
            Instrument::Flaps => draw_flaps(&mut cx, c, r, state),
            Instrument::Gear => draw_gear(&mut cx, c, r, state),
        }
        let label = format!("{}  {}", inst.table_ii_number(), inst.placard());
        let px = (0.15 * r).max(7.0);
        cx.text(
            FontKind::Sans,
            px,
            c + Vec2::new(0.0, 1.13 * r + 0.5 * px),
            Align::Center,
            palette::placard(),
            &label,
        );
    }
    let s = layout.spare;
    let (c, r) = (v2(s.center_px), s.radius_px as f32);
    cx.text(
        FontKind::Sans,
        0.2 * r,
        c - Vec2::new(0.0, 0.25 * r),
        Align::Center,
        palette::legend(),
        "WAKESIM",
    );
    cx.text(
        FontKind::Sans,
        0.13 * r,
        c + Vec2::new(0.0, 0.05 * r),
        Align::Center,
        palette::legend(),
        "LEARJET 23",
    );
    cx.text(
        FontKind::Sans,
        0.13 * r,
        c + Vec2::new(0.0, 0.3 * r),
        Align::Center,
        palette::legend(),
        "S.01 CAB",
    );
    draw_status(&mut cx, layout, &state.status_text);
}

/// Where the overlay's panel and its answer rows lie, px: (x, y, width, height) of the panel,
/// and the top of the first answer row with the rows' pitch. For tests and the drawing alike.
pub fn overlay_geometry(layout: &PanelLayout, overlay: &Overlay) -> OverlayGeometry {
    let o = layout.outside;
    let margin = (0.04 * o.width_px.min(o.height_px)).round();
    let (x, y) = (o.x_px + margin, o.y_px + margin);
    let (w, h) = (o.width_px - 2.0 * margin, o.height_px - 2.0 * margin);
    let field = usize::from(overlay.text_field.is_some());
    // Text size: as large as fits the lines (title, the question wrapped to as many lines as it
    // takes at that size, up to `MAX_QUESTION_LINES`, the text field, the answers, the help),
    // from 9 px on a tiny window to 22 px on a big one. The wrap depends on the size and the
    // size on the wrap: two rounds settle it.
    let size = |question_lines: usize| {
        let lines = 3 + question_lines + overlay.options.len() + field;
        (h / (1.6 * lines as f64 + 1.0)).clamp(9.0, 22.0)
    };
    let mut px = size(1);
    let mut question_lines = 1;
    for _ in 0..2 {
        question_lines = wrap_words(&overlay.question, chars_per_line(w, px)).len();
        px = size(question_lines);
    }
    let pitch = 1.6 * px;
    let rows_top = y + 0.6 * px + pitch * ((1 + question_lines + field) as f64);
    OverlayGeometry {
        rect: PixelRect {
            x_px: x,
            y_px: y,
            width_px: w.max(0.0),
            height_px: h.max(0.0),
        },
        text_px: px,
        rows_top_px: rows_top,
        row_pitch_px: pitch,
        question_lines,
    }
}

/// The most lines a question wraps to; a longer one ends in "...".
const MAX_QUESTION_LINES: usize = 3;

/// How many characters of the sans font fit a line of the overlay at a text size (its glyphs
/// are about half as wide as tall on average).
fn chars_per_line(width_px: f64, text_px: f64) -> usize {
    ((width_px - 2.0 * text_px) / (0.5 * text_px)).max(8.0) as usize
}

/// Break a question into lines of at most `max_chars` at spaces (a word longer than a line is
/// cut), at most `MAX_QUESTION_LINES`, the last clipped.
fn wrap_words(s: &str, max_chars: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for word in s.split_whitespace() {
        let n = cur.chars().count();
        if n > 0 && n + 1 + word.chars().count() > max_chars {
            lines.push(std::mem::take(&mut cur));
        }
        if !cur.is_empty() {
            cur.push(' ');
        }
        cur.push_str(word);
    }
    if !cur.is_empty() || lines.is_empty() {
        lines.push(cur);
    }
    if lines.len() > MAX_QUESTION_LINES {
        let rest = lines[MAX_QUESTION_LINES - 1..].join(" ");
        lines.truncate(MAX_QUESTION_LINES - 1);
        lines.push(rest);
    }
    lines
        .into_iter()
        .map(|l| clip_chars(&l, max_chars))
        .collect()
}

/// The overlay's layout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OverlayGeometry {
    pub rect: PixelRect,
    pub text_px: f64,
    /// Top of answer row 0.
    pub rows_top_px: f64,
    pub row_pitch_px: f64,
    /// Lines the question wraps to.
    pub question_lines: usize,
}

impl OverlayGeometry {
    /// Answer row `k`: (top, height), px.
    pub fn row(&self, k: usize) -> (f64, f64) {
        (
            self.rows_top_px + k as f64 * self.row_pitch_px,
            self.row_pitch_px,
        )
    }
}

/// Clip a line to about `max_chars` characters (the overlay has no wrapping of its own).
fn clip_chars(s: &str, max_chars: usize) -> String {
    let clean: String = s
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    if clean.chars().count() <= max_chars {
        clean
    } else {
        let mut t: String = clean.chars().take(max_chars.saturating_sub(3)).collect();
        t.push_str("...");
        t
    }
}

fn draw_overlay(cx: &mut Ctx<'_>, layout: &PanelLayout, o: &Overlay) {
    let g = overlay_geometry(layout, o);
    let r = g.rect;
    if r.width_px < 8.0 || r.height_px < 8.0 {
        return;
    }
    let (x, w) = (r.x_px as f32, r.width_px as f32);
    cx.d.rect(
        x,
        r.y_px as f32,
        w,
        r.height_px as f32,
        palette::overlay_bg(),
    );
    cx.d.rect_outline(
        x,
        r.y_px as f32,
        w,
        r.height_px as f32,
        2.0,
        palette::overlay_text(),
    );
    let px = g.text_px as f32;
    let max_chars = chars_per_line(r.width_px, g.text_px);
    let left = x + px;
    let line = |k: f32| r.y_px as f32 + 0.6 * px + (k + 0.5) * 1.6 * px;
    cx.text_d(
        FontKind::Sans,
        0.8 * px,
        Vec2::new(left, line(0.0)),
        Align::Left,
        palette::overlay_dim(),
        &clip_chars(&o.title, max_chars + max_chars / 4),
    );
    let question = wrap_words(&o.question, max_chars);
    for (k, q) in question.iter().enumerate() {
        cx.text_d(
            FontKind::Sans,
            px,
            Vec2::new(left, line(1.0 + k as f32)),
            Align::Left,
            palette::overlay_text(),
            q,
        );
    }
    let field_line = 1.0 + question.len() as f32;
    if let Some(t) = &o.text_field {
        let (top, h) = (line(field_line) - 0.7 * px, 1.4 * px);
        cx.d.rect(left, top, w - 2.0 * px, h, palette::overlay_field());
        // The end of what is typed shows, with a cursor.
        let n = t.chars().count();
        let shown: String = t
            .chars()
            .skip(n.saturating_sub(max_chars.saturating_sub(2)))
            .collect();
        cx.text_d(
            FontKind::Mono,
            0.9 * px,
            Vec2::new(left + 0.3 * px, line(field_line)),
            Align::Left,
            palette::overlay_text(),
            &format!("{}_", clip_chars(&shown, max_chars)),
        );
    }
    for (k, opt) in o.options.iter().enumerate() {
        let (top, h) = g.row(k);
        let on = k == o.highlighted;
        if on {
            cx.d.rect(
                left,
                top as f32,
                w - 2.0 * px,
                h as f32,
                palette::overlay_highlight(),
            );
        }
        cx.text_d(
            FontKind::Sans,
            px,
            Vec2::new(left + 0.4 * px, (top + 0.5 * h) as f32),
            Align::Left,
            if on {
                palette::overlay_highlight_text()
            } else {
                palette::overlay_text()
            },
            &clip_chars(&format!("{} {opt}", if on { ">" } else { " " }), max_chars),
        );
    }
    let (top, h) = g.row(o.options.len());
    cx.text_d(
        FontKind::Sans,
        0.75 * px,
        Vec2::new(left, (top + 0.6 * h) as f32),
        Align::Left,
        palette::overlay_dim(),
        &clip_chars(&o.help, max_chars + max_chars / 3),
    );
}

fn draw_status(cx: &mut Ctx<'_>, layout: &PanelLayout, text: &str) {
    let s = layout.status;
    if s.height_px < 1.0 {
        return;
    }
    cx.d.rect(
        s.x_px as f32,
        s.y_px as f32,
        s.width_px as f32,
        s.height_px as f32,
        palette::status_bg(),
    );
    let clean: String = text
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .take(240)
        .collect();
    let px = (s.height_px * 0.68) as f32;
    cx.text_d(
        FontKind::Mono,
        px,
        Vec2::new(
            s.x_px as f32 + 0.6 * px,
            (s.y_px + 0.5 * s.height_px) as f32,
        ),
        Align::Left,
        palette::status_text(),
        &clean,
    );
}

/// Round bezel and black face of radius `r`.
fn round_face(cx: &mut Ctx<'_>, c: Vec2, r: f32) {
    cx.s.disc(c, r * 1.08, palette::bezel_rim());
    cx.s.disc(c, r * 1.04, palette::bezel());
    cx.s.disc(c, r, palette::face());
}

/// Square bezel and face with half-side `r`.
fn square_face(cx: &mut Ctx<'_>, c: Vec2, r: f32) {
    let o = r * 1.08;
    cx.s.rect(c.x - o, c.y - o, 2.0 * o, 2.0 * o, palette::bezel_rim());
    let o = r * 1.04;
    cx.s.rect(c.x - o, c.y - o, 2.0 * o, 2.0 * o, palette::bezel());
    cx.s.rect(c.x - r, c.y - r, 2.0 * r, 2.0 * r, palette::face());
}

fn hub(cx: &mut Ctx<'_>, c: Vec2, r: f32) {
    cx.d.disc(c, 0.09 * r, palette::white());
    cx.d.disc(c, 0.05 * r, palette::bezel());
}

/// Ticks along a linear dial, every `step`, major every `major_every` steps.
fn dial_ticks(cx: &mut Ctx<'_>, c: Vec2, r: f32, scale: &DialScale, step: f64, major_every: u32) {
    let n = ((scale.max - scale.min) / step).round() as i64;
    for i in 0..=n {
        let v = scale.min + i as f64 * step;
        let a = dial_angle_rad(scale, v) as f32;
        let major = (i as u32).is_multiple_of(major_every);
        let (len, w) = if major { (0.16, 0.035) } else { (0.08, 0.02) };
        cx.s.tick(
            c,
            a,
            r * (0.97 - len),
            r * 0.97,
            (r * w).max(1.0),
            palette::white(),
        );
    }
}

/// Numerals on a linear dial at `radius` (fraction of r).
fn dial_labels(
    cx: &mut Ctx<'_>,
    c: Vec2,
    r: f32,
    scale: &DialScale,
    values: &[(f64, &str)],
    radius: f32,
    px: f32,
) {
    for (v, s) in values {
        let a = dial_angle_rad(scale, *v) as f32;
        cx.text(
            FontKind::Sans,
            px,
            c + clock_dir(a) * (r * radius),
            Align::Center,
            palette::white(),
            s,
        );
    }
}

fn main_needle(cx: &mut Ctx<'_>, c: Vec2, r: f32, angle: f64) {
    cx.d.needle(
        c,
        angle as f32,
        0.86 * r,
        0.18 * r,
        (0.07 * r).max(2.0),
        palette::white(),
    );
    hub(cx, c, r);
}

fn draw_aoa(cx: &mut Ctx<'_>, c: Vec2, r: f32, s: &CockpitState) {
    let Some(scale) = Instrument::AngleOfAttack.dial_scale() else {
        return;
    };
    round_face(cx, c, r);
    dial_ticks(cx, c, r, &scale, 1.0, 5);
    let labels = [
        (-5.0, "-5"),
        (0.0, "0"),
        (5.0, "5"),
        (10.0, "10"),
        (15.0, "15"),
        (20.0, "20"),
        (25.0, "25"),
        (30.0, "30"),
    ];
    dial_labels(cx, c, r, &scale, &labels, 0.64, 0.19 * r);
    cx.text(
        FontKind::Sans,
        0.14 * r,
        c + Vec2::new(0.0, 0.62 * r),
        Align::Center,
        palette::legend(),
        "AOA DEG",
    );
    main_needle(
        cx,
        c,
        r,
        dial_angle_rad(&scale, finite_or_zero(s.alpha_ind_rad).to_degrees()),
    );
}

fn draw_ias(cx: &mut Ctx<'_>, c: Vec2, r: f32, s: &CockpitState) {
    let Some(scale) = Instrument::Airspeed.dial_scale() else {
        return;
    };
    round_face(cx, c, r);
    dial_ticks(cx, c, r, &scale, 10.0, 2);
    let labels = [
        (40.0, "40"),
        (80.0, "80"),
        (120.0, "120"),
        (160.0, "160"),
        (200.0, "200"),
        (240.0, "240"),
    ];
    dial_labels(cx, c, r, &scale, &labels, 0.62, 0.18 * r);
    cx.text(
        FontKind::Sans,
        0.14 * r,
        c + Vec2::new(0.0, -0.3 * r),
        Align::Center,
        palette::legend(),
        "KNOTS",
    );
    cx.text(
        FontKind::Sans,
        0.13 * r,
        c + Vec2::new(0.0, 0.3 * r),
        Align::Center,
        palette::legend(),
        "IAS",
    );
    main_needle(cx, c, r, dial_angle_rad(&scale, s.ias_ind_kt));
}

fn draw_g(cx: &mut Ctx<'_>, c: Vec2, r: f32, s: &CockpitState) {
    let Some(scale) = Instrument::NormalAcceleration.dial_scale() else {
        return;
    };
    round_face(cx, c, r);
    dial_ticks(cx, c, r, &scale, 0.5, 2);
    let labels = [
        (-2.0, "-2"),
        (-1.0, "-1"),
        (0.0, "0"),
        (1.0, "1"),
        (2.0, "2"),
        (3.0, "3"),
        (4.0, "4"),
        (5.0, "5"),
    ];
    dial_labels(cx, c, r, &scale, &labels, 0.64, 0.19 * r);
    cx.text(
        FontKind::Sans,
        0.16 * r,
        c + Vec2::new(0.32 * r, 0.34 * r),
        Align::Center,
        palette::legend(),
        "G",
    );
    main_needle(cx, c, r, dial_angle_rad(&scale, s.nz_g));
}

fn draw_flaps(cx: &mut Ctx<'_>, c: Vec2, r: f32, s: &CockpitState) {
    let Some(scale) = Instrument::Flaps.dial_scale() else {
        return;
    };
    round_face(cx, c, r);
    dial_ticks(cx, c, r, &scale, 2.0, 5);
    let labels = [
        (0.0, "0"),
        (10.0, "10"),
        (20.0, "20"),
        (30.0, "30"),
        (40.0, "40"),
    ];
    dial_labels(cx, c, r, &scale, &labels, 0.63, 0.19 * r);
    cx.text(
        FontKind::Sans,
        0.14 * r,
        c + Vec2::new(-0.4 * r, 0.42 * r),
        Align::Center,
        palette::legend(),
        "FLAPS",
    );
    cx.text(
        FontKind::Sans,
        0.13 * r,
        c + Vec2::new(-0.4 * r, 0.6 * r),
        Align::Center,
        palette::legend(),
        "DEG",
    );
    main_needle(cx, c, r, dial_angle_rad(&scale, s.flaps_deg));
}

fn draw_rpm(cx: &mut Ctx<'_>, c: Vec2, r: f32, s: &CockpitState) {
    let Some(scale) = Instrument::EngineRpm.dial_scale() else {
        return;
    };
    // One dial, two needles (engine 1 white, engine 2 amber) and a digital readout for each,
    // as on a dual tachometer.
    round_face(cx, c, r);
    dial_ticks(cx, c, r, &scale, 5.0, 2);
    let labels = [
        (0.0, "0"),
        (20.0, "2"),
        (40.0, "4"),
        (60.0, "6"),
        (80.0, "8"),
        (100.0, "10"),
    ];
    dial_labels(cx, c, r, &scale, &labels, 0.64, 0.19 * r);
    cx.text(
        FontKind::Sans,
        0.12 * r,
        c + Vec2::new(0.0, -0.36 * r),
        Align::Center,
        palette::legend(),
        "% RPM x10",
    );
    let engines = [
        (s.rpm_left_pct, "L", palette::white(), -1.0f32),
        (s.rpm_right_pct, "R", palette::symbol(), 1.0),
    ];
    for (value, name, color, side) in engines {
        let bc = c + Vec2::new(side * 0.29 * r, 0.68 * r);
        let (bw, bh) = (0.54 * r, 0.22 * r);
        cx.s.rect(bc.x - 0.5 * bw, bc.y - 0.5 * bh, bw, bh, palette::bezel());
        let v = finite_or_zero(value).clamp(-99.9, 199.9);
        cx.text_d(
            FontKind::Mono,
            0.16 * r,
            bc,
            Align::Center,
            color,
            &format!("{name}{v:4.0}"),
        );
    }
    for (value, _, color, _) in engines {
        cx.d.needle(
            c,
            dial_angle_rad(&scale, value) as f32,
            0.84 * r,
            0.16 * r,
            (0.065 * r).max(2.0),
            color,
        );
    }
    hub(cx, c, r);
}

fn draw_altimeter(cx: &mut Ctx<'_>, c: Vec2, r: f32, s: &CockpitState) {
    round_face(cx, c, r);
    for i in 0..50 {
        let a = i as f32 / 50.0 * TAU;
        let major = i % 5 == 0;
        let (len, w) = if major { (0.16, 0.035) } else { (0.08, 0.02) };
        cx.s.tick(
            c,
            a,
            r * (0.97 - len),
            r * 0.97,
            (r * w).max(1.0),
            palette::white(),
        );
    }
    for d in 0..10 {
        let a = d as f32 / 10.0 * TAU;
        cx.text(
            FontKind::Sans,
            0.2 * r,
            c + clock_dir(a) * (0.64 * r),
            Align::Center,
            palette::white(),
            &d.to_string(),
        );
    }
    cx.text(
        FontKind::Sans,
        0.13 * r,
        c + Vec2::new(0.0, -0.34 * r),
        Align::Center,
        palette::legend(),
        "ALT",
    );
    let alt = finite_or_zero(s.baro_altitude_ft).clamp(-99_999.0, 99_999.0);
    // Drum counter below the hub: the exact reading, as on a counter-drum-pointer altimeter.
    let (bw, bh) = (0.78 * r, 0.24 * r);
    let bc = c + Vec2::new(0.0, 0.4 * r);
    cx.s.rect(bc.x - 0.5 * bw, bc.y - 0.5 * bh, bw, bh, palette::bezel());
    cx.s.rect_outline(
        bc.x - 0.5 * bw,
        bc.y - 0.5 * bh,
        bw,
        bh,
        1.0,
        palette::bezel_rim(),
    );
    cx.text_d(
        FontKind::Mono,
        0.19 * r,
        bc,
        Align::Center,
        palette::white(),
        &format!("{:>6}", alt.round() as i64),
    );
    let a100 = (alt.rem_euclid(1000.0) / 1000.0 * std::f64::consts::TAU) as f32;
    let a1000 = (alt.rem_euclid(10_000.0) / 10_000.0 * std::f64::consts::TAU) as f32;
    cx.d.needle(
        c,
        a1000,
        0.52 * r,
        0.12 * r,
        (0.12 * r).max(3.0),
        palette::white(),
    );
    cx.d.needle(
        c,
        a100,
        0.88 * r,
        0.18 * r,
        (0.065 * r).max(2.0),
        palette::white(),
    );
    hub(cx, c, r);
}

fn draw_ivsi(cx: &mut Ctx<'_>, c: Vec2, r: f32, s: &CockpitState) {
    round_face(cx, c, r);
    let mut fpm = -6000.0;
    while fpm <= 6000.0 {
        let a = ivsi_angle_rad(fpm) as f32;
        let major = (fpm as i64).abs() % 1000 == 0 || fpm.abs() == 500.0;
        let (len, w) = if major { (0.16, 0.035) } else { (0.08, 0.02) };
        let small = fpm.abs() < 2000.0;
        if small || (fpm as i64) % 500 == 0 {
            cx.s.tick(
                c,
                a,
                r * (0.97 - len),
                r * 0.97,
                (r * w).max(1.0),
                palette::white(),
            );
        }
        fpm += if fpm.abs() < 2000.0 { 100.0 } else { 500.0 };
    }
    for (v, label) in [
        (0.0, "0"),
        (500.0, ".5"),
        (1000.0, "1"),
        (2000.0, "2"),
        (4000.0, "4"),
        (6000.0, "6"),
    ] {
        for sign in [1.0, -1.0] {
            if v == 0.0 && sign < 0.0 {
                continue;
            }
            let a = ivsi_angle_rad(sign * v) as f32;
            cx.text(
                FontKind::Sans,
                0.18 * r,
                c + clock_dir(a) * (0.64 * r),
                Align::Center,
                palette::white(),
                label,
            );
        }
    }
    cx.text(
        FontKind::Sans,
        0.13 * r,
        c + Vec2::new(-0.38 * r, -0.28 * r),
        Align::Center,
        palette::legend(),
        "UP",
    );
    cx.text(
        FontKind::Sans,
        0.13 * r,
        c + Vec2::new(-0.38 * r, 0.28 * r),
        Align::Center,
        palette::legend(),
        "DN",
    );
    cx.text(
        FontKind::Sans,
        0.11 * r,
        c + Vec2::new(0.25 * r, -0.3 * r),
        Align::Center,
        palette::legend(),
        "VERT SPEED",
    );
    cx.text(
        FontKind::Sans,
        0.11 * r,
        c + Vec2::new(0.25 * r, 0.3 * r),
        Align::Center,
        palette::legend(),
        "1000 FT/MIN",
    );
    main_needle(cx, c, r, ivsi_angle_rad(s.vertical_speed_fpm));
}

fn draw_clock(cx: &mut Ctx<'_>, c: Vec2, r: f32, s: &CockpitState) {
    round_face(cx, c, r);
    for i in 0..60 {
        let a = i as f32 / 60.0 * TAU;
        let major = i % 5 == 0;
        let (len, w) = if major { (0.14, 0.035) } else { (0.06, 0.018) };
        cx.s.tick(
            c,
            a,
            r * (0.97 - len),
            r * 0.97,
            (r * w).max(1.0),
            palette::white(),
        );
    }
    for (h, label) in [(0, "12"), (3, "3"), (6, "6"), (9, "9")] {
        let a = h as f32 / 12.0 * TAU;
        cx.text(
            FontKind::Sans,
            0.2 * r,
            c + clock_dir(a) * (0.68 * r),
            Align::Center,
            palette::white(),
            label,
        );
    }
    let t = finite_or_zero(s.sim_time_s).rem_euclid(43_200.0);
    let hours = (t / 3600.0) as f32;
    let minutes = ((t / 60.0) % 60.0) as f32;
    let seconds = (t % 60.0) as f32;
    let whole = t.floor() as i64;
    let stamp = format!(
        "{:02}:{:02}:{:02}",
        whole / 3600,
        whole / 60 % 60,
        whole % 60
    );
    let bc = c + Vec2::new(0.0, 0.36 * r);
    cx.text_d(
        FontKind::Mono,
        0.15 * r,
        bc,
        Align::Center,
        palette::legend(),
        &stamp,
    );
    cx.text(
        FontKind::Sans,
        0.11 * r,
        c + Vec2::new(0.0, -0.36 * r),
        Align::Center,
        palette::legend(),
        "SIM TIME",
    );
    cx.d.needle(
        c,
        hours / 12.0 * TAU,
        0.5 * r,
        0.1 * r,
        (0.09 * r).max(2.0),
        palette::white(),
    );
    cx.d.needle(
        c,
        minutes / 60.0 * TAU,
        0.78 * r,
        0.12 * r,
        (0.06 * r).max(2.0),
        palette::white(),
    );
    cx.d.needle(
        c,
        seconds / 60.0 * TAU,
        0.9 * r,
        0.2 * r,
        (0.025 * r).max(1.0),
        palette::symbol(),
    );
    hub(cx, c, r);
}

fn draw_turn_bank(cx: &mut Ctx<'_>, c: Vec2, r: f32, s: &CockpitState) {
    round_face(cx, c, r);
    // Turn needle: one needle width at standard rate (3 deg/s, a 2-minute turn) is marked by the
    // "doghouse" index at 20 deg of needle travel.
    let standard_rate_radps = 3f64.to_radians();
    let pivot = c + Vec2::new(0.0, 0.1 * r);
    let needle_a =
        (finite_or_zero(s.turn_rate_radps) / standard_rate_radps * 20.0).clamp(-42.0, 42.0);
    for mark in [-20.0f32, 0.0, 20.0] {
        let a = mark.to_radians();
        let d = clock_dir(a);
        let base = pivot + d * (0.7 * r);
        let n = Vec2::new(-d.y, d.x) * (0.07 * r);
        if mark == 0.0 {
            cx.s.line(
                base,
                pivot + d * (0.84 * r),
                (0.05 * r).max(1.5),
                palette::white(),
            );
        } else {
            cx.s.quad(
                base + n,
                base + n + d * (0.1 * r),
                base - n + d * (0.1 * r),
                base - n,
                palette::white(),
            );
            cx.s.tri(
                base + n + d * (0.1 * r),
                pivot + d * (0.88 * r),
                base - n + d * (0.1 * r),
                palette::white(),
            );
        }
    }
    cx.text(
        FontKind::Sans,
        0.17 * r,
        c + Vec2::new(-0.58 * r, -0.38 * r),
        Align::Center,
        palette::white(),
        "L",
    );
    cx.text(
        FontKind::Sans,
        0.17 * r,
        c + Vec2::new(0.58 * r, -0.38 * r),
        Align::Center,
        palette::white(),
        "R",
    );
    cx.text(
        FontKind::Sans,
        0.11 * r,
        c + Vec2::new(0.0, 0.32 * r),
        Align::Center,
        palette::legend(),
        "2 MIN TURN",
    );
    cx.d.needle(
        pivot,
        needle_a.to_radians() as f32,
        0.66 * r,
        0.0,
        (0.07 * r).max(2.0),
        palette::white(),
    );
    cx.d.disc(pivot, 0.08 * r, palette::white());
    // Slip ball in a curved tube whose centre of curvature lies above: it settles where the
    // apparent gravity points, i.e. opposite to the lateral specific force.
    let tube_r = SLIP_TUBE_RADIUS as f32 * r;
    let tube_c = c + Vec2::new(0.0, SLIP_TUBE_BOTTOM as f32 * r - tube_r);
    let half_arc = (SLIP_HALF_ARC_DEG as f32).to_radians();
    let ball_r = 0.085 * r;
    // Tube: a band centred on the ball path (angles about the tube centre, 6 o'clock = PI).
    cx.s.arc_band(
        tube_c,
        tube_r - 1.25 * ball_r,
        tube_r + 1.25 * ball_r,
        PI - half_arc,
        PI + half_arc,
        palette::placard(),
    );
    cx.s.arc_band(
        tube_c,
        tube_r - 1.05 * ball_r,
        tube_r + 1.05 * ball_r,
        PI - half_arc + 0.01,
        PI + half_arc - 0.01,
        palette::bezel(),
    );
    for side in [-1.0f32, 1.0] {
        let a = PI - side * (ball_r * 1.15 / tube_r);
        cx.s.tick(
            tube_c,
            a,
            tube_r - 1.25 * ball_r,
            tube_r + 1.25 * ball_r,
            (0.025 * r).max(1.0),
            palette::white(),
        );
    }
    let ball_c = slip_ball(
        c.as_dvec2(),
        f64::from(r),
        s.lateral_specific_force_g,
        s.nz_g,
    )
    .as_vec2();
    cx.d.disc(ball_c, ball_r, palette::white());
}

/// Keeps the part of a convex polygon where `n . (p - p0) <= 0`.
fn clip_half_plane(poly: &[Vec2], p0: Vec2, n: Vec2) -> Vec<Vec2> {
    let mut out = Vec::with_capacity(poly.len() + 2);
    for i in 0..poly.len() {
        let a = poly[i];
        let b = poly[(i + 1) % poly.len()];
        let da = n.dot(a - p0);
        let db = n.dot(b - p0);
        if da <= 0.0 {
            out.push(a);
        }
        if (da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0) {
            let t = da / (da - db);
            out.push(a + (b - a) * t);
        }
    }
    out
}

/// The part of segment `a..b` inside the circle `(c, r)`.
fn clip_segment_to_circle(a: Vec2, b: Vec2, c: Vec2, r: f32) -> Option<(Vec2, Vec2)> {
    let d = b - a;
    let f = a - c;
    let qa = d.dot(d);
    if qa < 1e-9 {
        return None;
    }
    let qb = 2.0 * f.dot(d);
    let qc = f.dot(f) - r * r;
    let disc = qb * qb - 4.0 * qa * qc;
    if disc <= 0.0 {
        return None;
    }
    let sq = disc.sqrt();
    let t0 = ((-qb - sq) / (2.0 * qa)).max(0.0);
    let t1 = ((-qb + sq) / (2.0 * qa)).min(1.0);
    (t1 > t0).then(|| (a + d * t0, a + d * t1))
}

fn circle_poly(c: Vec2, r: f32, n: usize) -> Vec<Vec2> {
    (0..n)
        .map(|i| c + clock_dir(i as f32 / n as f32 * TAU) * r)
        .collect()
}

fn draw_adi(cx: &mut Ctx<'_>, c: Vec2, r: f32, s: &CockpitState) {
    round_face(cx, c, r);
    let (phi, theta, _) = s.euler_rad();
    let (phi, theta) = (phi as f32, theta as f32);
    let ball_r = ADI_BALL_RADIUS as f32 * r;
    let px_per_deg = ball_r / ADI_DEG_PER_BALL_RADIUS as f32;
    // World "down" as seen on the ball (y down): the horizon moves that way as the nose rises.
    let down = Vec2::new(phi.sin(), phi.cos());
    let along = Vec2::new(phi.cos(), -phi.sin());
    let pitch_deg = theta.to_degrees();
    let horizon_c = c + down * (px_per_deg * pitch_deg.clamp(-120.0, 120.0));
    let disc = circle_poly(c, ball_r, 96);
    let sky = clip_half_plane(&disc, horizon_c, down);
    let ground = clip_half_plane(&disc, horizon_c, -down);
    cx.d.convex(&sky, palette::adi_sky());
    cx.d.convex(&ground, palette::adi_ground());
    if let Some((a, b)) = clip_segment_to_circle(
        horizon_c - along * (2.0 * r),
        horizon_c + along * (2.0 * r),
        c,
        ball_r,
    ) {
        cx.d.line(a, b, (0.025 * r).max(1.5), palette::white());
    }
    // Pitch ladder, every 2.5 deg, labelled every 10 deg, clipped to the inner window.
    let ladder_r = 0.64 * r;
    let first = ((pitch_deg - 40.0) / 2.5).ceil() as i32;
    let last = ((pitch_deg + 40.0) / 2.5).floor() as i32;
    for k in first..=last {
        let p = k as f32 * 2.5;
        if k == 0 || p.abs() > 90.0 {
            continue;
        }
        let half = if k % 4 == 0 {
            0.3
        } else if k % 2 == 0 {
            0.16
        } else {
            0.08
        } * r;
        let mid = c + down * (px_per_deg * (pitch_deg - p));
        if let Some((a, b)) =
            clip_segment_to_circle(mid - along * half, mid + along * half, c, ladder_r)
        {
            cx.d.line(a, b, (0.02 * r).max(1.2), palette::white());
        }
        if k % 4 == 0 {
            let label = format!("{}", p.abs() as i32);
            for side in [-1.0f32, 1.0] {
                let at = mid + along * (side * (half + 0.13 * r));
                if (at - c).length() < ladder_r - 0.05 * r {
                    cx.text_d(
                        FontKind::Sans,
                        0.13 * r,
                        at,
                        Align::Center,
                        palette::white(),
                        &label,
                    );
                }
            }
        }
    }
    // Fixed bank scale on the case; the sky pointer on the ball turns with the horizon.
    for (deg, len) in [
        (0.0, 0.12),
        (10.0, 0.07),
        (20.0, 0.07),
        (30.0, 0.12),
        (45.0, 0.07),
        (60.0, 0.12),
        (90.0, 0.12),
    ] {
        for side in [-1.0f32, 1.0] {
            if deg == 0.0 && side < 0.0 {
                continue;
            }
            let a = (side * deg as f32).to_radians();
            if deg == 0.0 {
                let d = clock_dir(a);
                let n = Vec2::new(-d.y, d.x) * (0.06 * r);
                cx.s.tri(
                    c + d * r + n,
                    c + d * r - n,
                    c + d * (r * 0.88),
                    palette::white(),
                );
            } else {
                cx.s.tick(
                    c,
                    a,
                    r * (1.0 - len),
                    r,
                    (0.025 * r).max(1.2),
                    palette::white(),
                );
            }
        }
    }
    let pa = -phi;
    let d = clock_dir(pa);
    let n = Vec2::new(-d.y, d.x) * (0.055 * r);
    cx.d.tri(
        c + d * (ball_r - 0.01 * r),
        c + d * (ball_r - 0.13 * r) + n,
        c + d * (ball_r - 0.13 * r) - n,
        palette::symbol(),
    );
    // Flight-director command bars (cross-pointer style: a horizontal pitch bar, a vertical bank
    // bar; fly the symbol to where they cross), under the aircraft symbol.
    let bar_w = (0.04 * r).max(2.0);
    let half = FD_BAR_HALF as f32 * r;
    let (cd, rd) = (c.as_dvec2(), f64::from(r));
    if let Some(p) = s.flight_director.pitch_rad.filter(|v| v.is_finite()) {
        let y = fd_pitch_bar_y(cd.y, rd, p) as f32;
        cx.d.line(
            Vec2::new(c.x - half, y),
            Vec2::new(c.x + half, y),
            bar_w,
            palette::fd_bar(),
        );
    }
    if let Some(b) = s.flight_director.bank_rad.filter(|v| v.is_finite()) {
        let x = fd_bank_bar_x(cd.x, rd, b) as f32;
        cx.d.line(
            Vec2::new(x, c.y - half),
            Vec2::new(x, c.y + half),
            bar_w,
            palette::fd_bar(),
        );
    }
    // Fixed aircraft symbol.
    let w = (0.045 * r).max(2.0);
    for side in [-1.0f32, 1.0] {
        let inner = c + Vec2::new(side * 0.16 * r, 0.0);
        let outer = c + Vec2::new(side * 0.55 * r, 0.0);
        cx.d.line(outer, inner, w, palette::symbol());
        cx.d.line(
            inner - Vec2::new(0.0, 0.5 * w),
            inner + Vec2::new(0.0, 0.09 * r),
            w,
            palette::symbol(),
        );
    }
    cx.d.disc(c, 0.035 * r, palette::symbol());
}

fn draw_hsi(cx: &mut Ctx<'_>, c: Vec2, r: f32, s: &CockpitState) {
    square_face(cx, c, r);
    let (rose_c, rose_r) = hsi_rose(c.as_dvec2(), f64::from(r));
    let (rose_c, rose_r) = (rose_c.as_vec2(), rose_r as f32);
    let heading = finite_or_zero(s.heading_rad) as f32;
    let course = finite_or_zero(s.course_rad) as f32;
    cx.s.disc(rose_c, rose_r, palette::bezel());
    for i in 0..72 {
        let bearing = i as f32 * 5f32.to_radians();
        let a = bearing - heading;
        let (len, w) = if i % 2 == 0 {
            (0.14, 0.025)
        } else {
            (0.07, 0.018)
        };
        cx.d.tick(
            rose_c,
            a,
            rose_r * (1.0 - len),
            rose_r,
            (r * w).max(1.0),
            palette::white(),
        );
    }
    for (deg, label) in [
        (0, "N"),
        (30, "3"),
        (60, "6"),
        (90, "E"),
        (120, "12"),
        (150, "15"),
        (180, "S"),
        (210, "21"),
        (240, "24"),
        (270, "W"),
        (300, "30"),
        (330, "33"),
    ] {
        let a = (deg as f32).to_radians() - heading;
        cx.text_d(
            FontKind::Sans,
            0.15 * r,
            rose_c + clock_dir(a) * (0.66 * rose_r),
            Align::Center,
            palette::white(),
            label,
        );
    }
    // Course pointer with the deviation bar (localizer, 0.16 rose radii per dot).
    let dot_in_rose = 0.16 * rose_r;
    let ca = course - heading;
    let d = clock_dir(ca);
    let n = Vec2::new(-d.y, d.x);
    let w = (0.05 * r).max(2.0);
    let loc = finite_or_zero(s.loc_dev_dots).clamp(-2.5, 2.5) as f32;
    for k in [-2.0f32, -1.0, 1.0, 2.0] {
        cx.d.ring(
            rose_c + n * (k * dot_in_rose),
            0.025 * r,
            0.045 * r,
            palette::white(),
        );
    }
    cx.d.line(
        rose_c + d * (0.5 * rose_r),
        rose_c + d * (0.82 * rose_r),
        w,
        palette::course(),
    );
    let head = rose_c + d * (0.95 * rose_r);
    cx.d.tri(
        head,
        rose_c + d * (0.78 * rose_r) + n * (0.09 * r),
        rose_c + d * (0.78 * rose_r) - n * (0.09 * r),
        palette::course(),
    );
    cx.d.line(
        rose_c - d * (0.5 * rose_r),
        rose_c - d * (0.9 * rose_r),
        w,
        palette::course(),
    );
    // Right of course: the course (bar) lies to the left, i.e. -n.
    let bar_off = n * (-loc * dot_in_rose);
    cx.d.line(
        rose_c + bar_off + d * (0.45 * rose_r),
        rose_c + bar_off - d * (0.45 * rose_r),
        w,
        palette::course(),
    );
    // Lubber line and aircraft symbol.
    let top = rose_c - Vec2::new(0.0, rose_r);
    cx.d.tri(
        top + Vec2::new(-0.06 * r, -0.08 * r),
        top + Vec2::new(0.06 * r, -0.08 * r),
        top + Vec2::new(0.0, 0.05 * r),
        palette::symbol(),
    );
    let sw = (0.035 * r).max(1.5);
    cx.d.line(
        rose_c + Vec2::new(0.0, -0.16 * r),
        rose_c + Vec2::new(0.0, 0.14 * r),
        sw,
        palette::symbol(),
    );
    cx.d.line(
        rose_c + Vec2::new(-0.14 * r, -0.03 * r),
        rose_c + Vec2::new(0.14 * r, -0.03 * r),
        sw,
        palette::symbol(),
    );
    cx.d.line(
        rose_c + Vec2::new(-0.06 * r, 0.12 * r),
        rose_c + Vec2::new(0.06 * r, 0.12 * r),
        sw,
        palette::symbol(),
    );
    // Digital heading, top right corner.
    let hdg_deg = (heading.to_degrees().rem_euclid(360.0)).round() as i32 % 360;
    let hdg_deg = if hdg_deg == 0 { 360 } else { hdg_deg };
    cx.text_d(
        FontKind::Mono,
        0.15 * r,
        c + Vec2::new(0.84 * r, -0.9 * r),
        Align::Right,
        palette::white(),
        &format!("{hdg_deg:03}"),
    );
    // Glideslope scale on the right (seed 001 Table II item 5): pointer below centre when above
    // the path.
    let spacing = HSI_DOT_SPACING as f32 * r;
    let gx = c.x + 0.86 * r;
    let gs_c = Vec2::new(gx, rose_c.y);
    for k in [-2.0f32, -1.0, 1.0, 2.0] {
        cx.s.ring(
            gs_c + Vec2::new(0.0, k * spacing),
            0.025 * r,
            0.045 * r,
            palette::white(),
        );
    }
    cx.s.line(
        gs_c - Vec2::new(0.07 * r, 0.0),
        gs_c + Vec2::new(0.07 * r, 0.0),
        (0.025 * r).max(1.2),
        palette::white(),
    );
    let gp = hsi_gs_pointer(c.as_dvec2(), f64::from(r), s.gs_dev_dots).as_vec2();
    cx.d.convex(
        &[
            gp + Vec2::new(0.0, -0.07 * r),
            gp + Vec2::new(0.07 * r, 0.0),
            gp + Vec2::new(0.0, 0.07 * r),
            gp + Vec2::new(-0.07 * r, 0.0),
        ],
        palette::gs_pointer(),
    );
    cx.text(
        FontKind::Sans,
        0.11 * r,
        Vec2::new(gx, rose_c.y - 2.65 * spacing),
        Align::Center,
        palette::legend(),
        "GS",
    );
    // Localizer scale at the bottom: pointer left of centre when right of course.
    let ly = c.y + 0.86 * r;
    let loc_c = Vec2::new(rose_c.x, ly);
    for k in [-2.0f32, -1.0, 1.0, 2.0] {
        cx.s.ring(
            loc_c + Vec2::new(k * spacing, 0.0),
            0.025 * r,
            0.045 * r,
            palette::white(),
        );
    }
    cx.s.line(
        loc_c - Vec2::new(0.0, 0.07 * r),
        loc_c + Vec2::new(0.0, 0.07 * r),
        (0.025 * r).max(1.2),
        palette::white(),
    );
    let lp = hsi_loc_pointer(c.as_dvec2(), f64::from(r), s.loc_dev_dots).as_vec2();
    cx.d.convex(
        &[
            lp + Vec2::new(0.0, -0.07 * r),
            lp + Vec2::new(0.07 * r, 0.0),
            lp + Vec2::new(0.0, 0.07 * r),
            lp + Vec2::new(-0.07 * r, 0.0),
        ],
        palette::course(),
    );
    cx.text(
        FontKind::Sans,
        0.11 * r,
        Vec2::new(rose_c.x + 2.7 * spacing, ly),
        Align::Center,
        palette::legend(),
        "LOC",
    );
}

fn draw_trim(cx: &mut Ctx<'_>, c: Vec2, r: f32, s: &CockpitState) {
    square_face(cx, c, r);
    // Stabilizer: vertical scale +2 (top, leading edge up = nose down) to -8 deg (bottom).
    let (top_deg, bottom_deg) = (2.0f32, -8.0f32);
    let (y_top, y_bottom) = (c.y - 0.62 * r, c.y + 0.3 * r);
    let sx = c.x - 0.28 * r;
    let y_of = |deg: f32| y_top + (top_deg - deg) / (top_deg - bottom_deg) * (y_bottom - y_top);
    cx.s.line(
        Vec2::new(sx, y_top),
        Vec2::new(sx, y_bottom),
        (0.025 * r).max(1.2),
        palette::white(),
    );
    for k in 0..=10 {
        let deg = top_deg - k as f32;
        let len = if k % 2 == 0 { 0.12 } else { 0.06 } * r;
        cx.s.line(
            Vec2::new(sx - len, y_of(deg)),
            Vec2::new(sx, y_of(deg)),
            (0.02 * r).max(1.0),
            palette::white(),
        );
        if k % 2 == 0 {
            cx.text(
                FontKind::Sans,
                0.13 * r,
                Vec2::new(sx - 0.3 * r, y_of(deg)),
                Align::Center,
                palette::white(),
                &format!("{}", deg as i32),
            );
        }
    }
    let stab = (finite_or_zero(s.stabilizer_deg) as f32).clamp(bottom_deg, top_deg);
    let py = y_of(stab);
    cx.d.tri(
        Vec2::new(sx + 0.02 * r, py),
        Vec2::new(sx + 0.16 * r, py - 0.07 * r),
        Vec2::new(sx + 0.16 * r, py + 0.07 * r),
        palette::symbol(),
    );
    cx.text(
        FontKind::Sans,
        0.12 * r,
        Vec2::new(c.x + 0.42 * r, y_top),
        Align::Center,
        palette::legend(),
        "NOSE DN",
    );
    cx.text(
        FontKind::Sans,
        0.12 * r,
        Vec2::new(c.x + 0.42 * r, y_bottom),
        Align::Center,
        palette::legend(),
        "NOSE UP",
    );
    cx.text(
        FontKind::Sans,
        0.12 * r,
        Vec2::new(c.x + 0.42 * r, c.y - 0.32 * r),
        Align::Center,
        palette::legend(),
        "STAB DEG",
    );
    let v = finite_or_zero(s.stabilizer_deg).clamp(-99.9, 99.9);
    cx.text_d(
        FontKind::Mono,
        0.17 * r,
        Vec2::new(c.x + 0.42 * r, c.y - 0.12 * r),
        Align::Center,
        palette::white(),
        &format!("{v:+.1}"),
    );
    // Aileron trim: horizontal scale, -1 (left wing down) to +1.
    let ay = c.y + 0.62 * r;
    let half = 0.62 * r;
    cx.s.line(
        Vec2::new(c.x - half, ay),
        Vec2::new(c.x + half, ay),
        (0.025 * r).max(1.2),
        palette::white(),
    );
    for k in -2..=2 {
        let x = c.x + half * k as f32 / 2.0;
        let len = if k % 2 == 0 { 0.1 } else { 0.06 } * r;
        cx.s.line(
            Vec2::new(x, ay - len),
            Vec2::new(x, ay),
            (0.02 * r).max(1.0),
            palette::white(),
        );
    }
    let ail = (finite_or_zero(s.aileron_trim_norm) as f32).clamp(-1.0, 1.0);
    let ax = c.x + half * ail;
    cx.d.tri(
        Vec2::new(ax, ay + 0.02 * r),
        Vec2::new(ax - 0.07 * r, ay + 0.16 * r),
        Vec2::new(ax + 0.07 * r, ay + 0.16 * r),
        palette::symbol(),
    );
    cx.text(
        FontKind::Sans,
        0.13 * r,
        Vec2::new(c.x - half - 0.12 * r, ay),
        Align::Center,
        palette::white(),
        "L",
    );
    cx.text(
        FontKind::Sans,
        0.13 * r,
        Vec2::new(c.x + half + 0.12 * r, ay),
        Align::Center,
        palette::white(),
        "R",
    );
    cx.text(
        FontKind::Sans,
        0.11 * r,
        Vec2::new(c.x, ay - 0.2 * r),
        Align::Center,
        palette::legend(),
        "AIL TRIM",
    );
}

fn draw_gear(cx: &mut Ctx<'_>, c: Vec2, r: f32, s: &CockpitState) {
    square_face(cx, c, r);
    cx.text(
        FontKind::Sans,
        0.15 * r,
        c + Vec2::new(0.0, -0.78 * r),
        Align::Center,
        palette::legend(),
        "GEAR",
    );
    let lights = [
        ("UP", GearPosition::Up, palette::white()),
        ("DOWN", GearPosition::Down, palette::green_light()),
        ("TRANSIT", GearPosition::Transit, palette::amber_light()),
    ];
    let (bw, bh) = (1.3 * r, 0.36 * r);
    for (label, which, color) in lights {
        let lit = s.gear == which;
        let bc = gear_light(c.as_dvec2(), f64::from(r), which).as_vec2();
        cx.s.rect(
            bc.x - 0.5 * bw - 2.0,
            bc.y - 0.5 * bh - 2.0,
            bw + 4.0,
            bh + 4.0,
            palette::bezel_rim(),
        );
        let (fill, ink) = if lit {
            (color, palette::face())
        } else {
            (palette::dark_light(), palette::legend())
        };
        cx.d.rect(bc.x - 0.5 * bw, bc.y - 0.5 * bh, bw, bh, fill);
        cx.text_d(FontKind::Sans, 0.17 * r, bc, Align::Center, ink, label);
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn a_long_question_wraps_at_spaces_and_a_too_long_one_ends_clipped() {
        let q = "(2) Would you have continued on normal flight or aborted the task if this encounter occurred in flight?";
        let lines = wrap_words(q, 40);
        assert!(
            lines.len() > 1 && lines.len() <= MAX_QUESTION_LINES,
            "{lines:?}"
        );
        assert!(lines.iter().all(|l| l.chars().count() <= 40), "{lines:?}");
        assert_eq!(
            lines.join(" "),
            q,
            "nothing lost when it fits in three lines"
        );
        let short = wrap_words(q, 20);
        assert_eq!(short.len(), MAX_QUESTION_LINES);
        assert!(short[2].ends_with("..."), "{short:?}");
        assert_eq!(wrap_words("", 10), vec![String::new()]);
    }

    use super::*;

    #[test]
    fn thirteen_instruments_numbered_like_table_ii() {
        let numbers: Vec<u8> = Instrument::ALL
            .iter()
            .map(|i| i.table_ii_number())
            .collect();
        assert_eq!(numbers, (1..=13).collect::<Vec<u8>>());
        assert_eq!(Instrument::Hsi.table_ii_number(), 5);
        assert_eq!(Instrument::Gear.table_ii_number(), 13);
    }

    #[test]
    fn gauges_do_not_overlap_and_stay_in_the_panel() {
        for (w, h) in [(1280, 720), (640, 400), (1920, 1080), (800, 800)] {
            let cfg = RenderConfig {
                width_px: w,
                height_px: h,
                ..RenderConfig::default()
            };
            let l = PanelLayout::new(&cfg);
            for (i, a) in Instrument::ALL.iter().enumerate() {
                let ga = l.gauge(*a);
                let bezel = ga.radius_px * 1.08;
                assert!(
                    ga.center_px.x - bezel >= 0.0 && ga.center_px.x + bezel <= f64::from(w),
                    "{a:?} at {w}x{h}"
                );
                assert!(
                    ga.center_px.y - bezel >= l.panel.y_px,
                    "{a:?} top at {w}x{h}"
                );
                assert!(
                    ga.center_px.y + 1.3 * ga.radius_px <= l.status.y_px + 1.0,
                    "{a:?} bottom at {w}x{h}"
                );
                for b in &Instrument::ALL[i + 1..] {
                    let gb = l.gauge(*b);
                    let gap = (ga.center_px - gb.center_px).length() - 2.0 * bezel;
                    assert!(gap > 0.0, "{a:?} overlaps {b:?}");
                }
            }
        }
    }

    #[test]
    fn dial_mapping_is_linear_and_clamped() {
        let s = Instrument::Airspeed.dial_scale().expect("scale");
        let a = dial_angle_rad(&s, 150.0);
        let expected = s.angle_min_rad
            + (150.0 - s.min) / (s.max - s.min) * (s.angle_max_rad - s.angle_min_rad);
        assert!((a - expected).abs() < 1e-12);
        assert_eq!(dial_angle_rad(&s, 1e6), s.angle_max_rad);
        assert_eq!(dial_angle_rad(&s, -5.0), s.angle_min_rad);
        assert_eq!(dial_angle_rad(&s, f64::NAN), s.angle_min_rad);
    }

    #[test]
    fn ivsi_is_continuous_odd_and_monotonic() {
        let nine = -std::f64::consts::FRAC_PI_2;
        assert!((ivsi_angle_rad(0.0) - nine).abs() < 1e-12);
        let mut prev = ivsi_angle_rad(-7000.0);
        let mut v = -7000.0;
        while v <= 7000.0 {
            let a = ivsi_angle_rad(v);
            assert!(a >= prev - 1e-12, "not monotonic at {v}");
            assert!((a - prev).abs() < 0.02, "jump at {v}");
            assert!(((a - nine) + (ivsi_angle_rad(-v) - nine)).abs() < 1e-12);
            prev = a;
            v += 10.0;
        }
        assert!((ivsi_angle_rad(6000.0) - nine - 170f64.to_radians()).abs() < 1e-12);
        assert!((ivsi_angle_rad(1000.0) - nine - 85f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn half_plane_clip_splits_a_square_in_two() {
        let sq = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        let left = clip_half_plane(&sq, Vec2::new(0.5, 0.0), Vec2::X);
        let xs: Vec<f32> = left.iter().map(|p| p.x).collect();
        assert!(xs.iter().all(|&x| x <= 0.5 + 1e-6));
        assert_eq!(left.len(), 4);
        assert!(clip_half_plane(&sq, Vec2::new(-1.0, 0.0), Vec2::X).is_empty());
    }

    #[test]
    fn segment_circle_clip() {
        let (a, b) =
            clip_segment_to_circle(Vec2::new(-5.0, 0.0), Vec2::new(5.0, 0.0), Vec2::ZERO, 2.0)
                .expect("hit");
        assert!((a.x + 2.0).abs() < 1e-5 && (b.x - 2.0).abs() < 1e-5);
        assert!(
            clip_segment_to_circle(Vec2::new(-5.0, 3.0), Vec2::new(5.0, 3.0), Vec2::ZERO, 2.0)
                .is_none()
        );
    }

    #[test]
    fn whole_panel_builds_for_odd_values_without_panicking() {
        let mut atlas = GlyphAtlas::new().expect("fonts");
        let mut mesh = UiMesh::new(atlas.white_uv());
        let mut dynamic = UiMesh::new(atlas.white_uv());
        let layout = PanelLayout::new(&RenderConfig::default());
        let mut s = CockpitState {
            ias_ind_kt: f64::NAN,
            baro_altitude_ft: f64::INFINITY,
            vertical_speed_fpm: -1e9,
            heading_rad: f64::NEG_INFINITY,
            status_text: "rate 1.00x\tslips 0\u{7}".into(),
            gear: GearPosition::Transit,
            ..CockpitState::default()
        };
        s.set_euler(3.0, 1.5, -2.0);
        draw_panel(&mut mesh, &mut dynamic, &mut atlas, &layout, &s);
        assert!(mesh.verts.len() > 3000);
        assert!(dynamic.verts.len() > 1000);
        assert!(
            mesh.verts
                .iter()
                .chain(dynamic.verts.iter())
                .all(|v| v.pos_px.iter().all(|x| x.is_finite()))
        );
    }
}

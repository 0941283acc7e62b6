//! Colours, line styles and marker shapes shared by every plot kind.

/// An opaque 8-bit sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// Pure black: frames, text, and the default mark colour.
    pub const BLACK: Rgb = Rgb(0, 0, 0);
    /// Pure white: the background.
    pub const WHITE: Rgb = Rgb(255, 255, 255);
    /// Tableau blue (palette entry 0).
    pub const BLUE: Rgb = Rgb(0x1f, 0x77, 0xb4);
    /// Tableau orange (palette entry 1).
    pub const ORANGE: Rgb = Rgb(0xff, 0x7f, 0x0e);
    /// Tableau green (palette entry 2).
    pub const GREEN: Rgb = Rgb(0x2c, 0xa0, 0x2c);
    /// Tableau red (palette entry 3).
    pub const RED: Rgb = Rgb(0xd6, 0x27, 0x28);
    /// Tableau purple (palette entry 4).
    pub const PURPLE: Rgb = Rgb(0x94, 0x67, 0xbd);
    /// Tableau brown (palette entry 5).
    pub const BROWN: Rgb = Rgb(0x8c, 0x56, 0x4b);
    /// Tableau pink (palette entry 6).
    pub const PINK: Rgb = Rgb(0xe3, 0x77, 0xc2);
    /// Tableau grey (palette entry 7).
    pub const GRAY: Rgb = Rgb(0x7f, 0x7f, 0x7f);
    /// Tableau olive (palette entry 8).
    pub const OLIVE: Rgb = Rgb(0xbc, 0xbd, 0x22);
    /// Tableau cyan (palette entry 9).
    pub const CYAN: Rgb = Rgb(0x17, 0xbe, 0xcf);

    /// Linear blend `self*(1-t) + other*t` in sRGB space, `t` clamped to 0..=1.
    pub fn mix(self, other: Rgb, t: f64) -> Rgb {
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let m = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * t).round() as u8;
        Rgb(m(self.0, other.0), m(self.1, other.1), m(self.2, other.2))
    }
}

/// Colours given to series and groups that leave theirs unset, in order (Tableau 10: distinct,
/// colour-blind tolerant, and what readers of matplotlib figures expect).
pub const PALETTE: [Rgb; 10] = [
    Rgb::BLUE,
    Rgb::ORANGE,
    Rgb::GREEN,
    Rgb::RED,
    Rgb::PURPLE,
    Rgb::BROWN,
    Rgb::PINK,
    Rgb::GRAY,
    Rgb::OLIVE,
    Rgb::CYAN,
];

/// The palette colour for item `index` (wraps around).
pub fn palette_color(index: usize) -> Rgb {
    PALETTE[index % PALETTE.len()]
}

/// ColorBrewer RdBu (11 classes) from negative (dark blue) through white to positive (dark red):
/// diverging, so the sign of a rolling moment reads at a glance and zero is neutral.
const DIVERGING: [Rgb; 11] = [
    Rgb(0x05, 0x30, 0x61),
    Rgb(0x21, 0x66, 0xac),
    Rgb(0x43, 0x93, 0xc3),
    Rgb(0x92, 0xc5, 0xde),
    Rgb(0xd1, 0xe5, 0xf0),
    Rgb(0xf7, 0xf7, 0xf7),
    Rgb(0xfd, 0xdb, 0xc7),
    Rgb(0xf4, 0xa5, 0x82),
    Rgb(0xd6, 0x60, 0x4d),
    Rgb(0xb2, 0x18, 0x2b),
    Rgb(0x67, 0x00, 0x1f),
];

/// Colour of cells whose value is NaN or infinite.
pub const NO_DATA_COLOR: Rgb = Rgb(0xbd, 0xbd, 0xbd);

/// Diverging colour for `t` in -1..=1 (clamped): -1 dark blue, 0 near-white, +1 dark red.
/// Non-finite `t` gives [`NO_DATA_COLOR`].
pub fn diverging_color(t: f64) -> Rgb {
    if !t.is_finite() {
        return NO_DATA_COLOR;
    }
    let u = (t.clamp(-1.0, 1.0) + 1.0) * 0.5 * (DIVERGING.len() - 1) as f64;
    let i = (u.floor() as usize).min(DIVERGING.len() - 2);
    DIVERGING[i].mix(DIVERGING[i + 1], u - i as f64)
}

/// How a series' line is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// Continuous line.
    #[default]
    Solid,
    /// Long dashes (analytic or reference curves).
    Dashed,
    /// Short dots.
    Dotted,
    /// No line: only markers (if any) are drawn.
    None,
}

/// Marker shapes, distinguishable in print without colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MarkerShape {
    /// ○ / ●
    #[default]
    Circle,
    /// □ / ■
    Square,
    /// ◇ / ◆
    Diamond,
    /// △ / ▲
    TriangleUp,
    /// ▽ / ▼
    TriangleDown,
    /// × (line-only: `filled` only thickens it)
    Cross,
    /// + (line-only: `filled` only thickens it)
    Plus,
}

/// A marker drawn at every point of a series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Marker {
    /// Shape.
    pub shape: MarkerShape,
    /// Overall diameter in logical pixels.
    pub size_px: f64,
    /// Filled (solid) or hollow (outline only).
    pub filled: bool,
}

impl Default for Marker {
    fn default() -> Self {
        Marker {
            shape: MarkerShape::Circle,
            size_px: 7.0,
            filled: true,
        }
    }
}

impl Marker {
    /// A filled marker of `shape` with the default size.
    pub fn filled(shape: MarkerShape) -> Self {
        Marker {
            shape,
            ..Marker::default()
        }
    }

    /// A hollow marker of `shape` with the default size.
    pub fn hollow(shape: MarkerShape) -> Self {
        Marker {
            shape,
            filled: false,
            ..Marker::default()
        }
    }
}

/// Where a legend box goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPosition {
    /// Inside the plot area, in the first corner it covers no drawn data in (upper right,
    /// upper left, lower right, lower left); outside at the right when every corner would
    /// (and left out when the canvas has no room for it there).
    #[default]
    Auto,
    /// Upper right corner.
    UpperRight,
    /// Upper left corner.
    UpperLeft,
    /// Lower right corner.
    LowerRight,
    /// Lower left corner.
    LowerLeft,
    /// Right of the plot area, outside it: never covers data (the plot area narrows to make
    /// room; stacked panels all narrow alike, so they keep one x axis).
    Outside,
    /// No legend.
    Hidden,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diverging_is_white_at_zero_and_saturated_at_ends() {
        assert_eq!(diverging_color(0.0), DIVERGING[5]);
        assert_eq!(diverging_color(-1.0), DIVERGING[0]);
        assert_eq!(diverging_color(1.0), DIVERGING[10]);
        assert_eq!(diverging_color(7.0), DIVERGING[10]);
        assert_eq!(diverging_color(f64::NAN), NO_DATA_COLOR);
        let warm = diverging_color(0.5);
        assert!(
            warm.0 > warm.2,
            "positive values are red-dominant: {warm:?}"
        );
        let cool = diverging_color(-0.5);
        assert!(
            cool.2 > cool.0,
            "negative values are blue-dominant: {cool:?}"
        );
    }

    #[test]
    fn mix_interpolates_linearly() {
        assert_eq!(Rgb::BLACK.mix(Rgb::WHITE, 0.5), Rgb(128, 128, 128));
        assert_eq!(Rgb::BLACK.mix(Rgb::WHITE, 2.0), Rgb::WHITE);
        assert_eq!(Rgb::RED.mix(Rgb::WHITE, f64::NAN), Rgb::RED);
    }
}

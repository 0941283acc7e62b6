//! Answering the cockpit's questionnaire with the stick: a deflection past a threshold is one
//! step, and the stick must come back inside a smaller deflection (re-arm) before the next, so
//! one push moves the highlight once however long it is held. Pure: calibrated column and wheel
//! in, steps out.

use crate::config::MenuConfig;

/// A step of the questionnaire from a stick move or a button.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MenuMove {
    Up,
    Down,
    Left,
    Right,
    Select,
    Back,
}

/// The stick's step detector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MenuStick {
    threshold: f64,
    rearm: f64,
    armed: bool,
}

impl MenuStick {
    /// Starts disarmed: a stick still deflected when a flight ends (or a keyboard axis still
    /// centring) moves nothing until it has come back to centre.
    pub fn new(cfg: &MenuConfig) -> Self {
        Self {
            threshold: cfg.stick_threshold,
            rearm: cfg.stick_rearm,
            armed: false,
        }
    }

    /// Disarm again (a flight began or ended).
    pub fn disarm(&mut self) {
        self.armed = false;
    }

    /// One reading of the calibrated column (+1 pulled back) and wheel (+1 right). Pushing the
    /// stick forward is Up. The larger deflection decides the direction.
    pub fn update(&mut self, column: f64, wheel: f64) -> Option<MenuMove> {
        let (c, w) = (
            if column.is_finite() { column } else { 0.0 },
            if wheel.is_finite() { wheel } else { 0.0 },
        );
        let big = c.abs().max(w.abs());
        if !self.armed {
            if big <= self.rearm {
                self.armed = true;
            }
            return None;
        }
        if big < self.threshold {
            return None;
        }
        self.armed = false;
        Some(if c.abs() >= w.abs() {
            if c < 0.0 {
                MenuMove::Up
            } else {
                MenuMove::Down
            }
        } else if w < 0.0 {
            MenuMove::Left
        } else {
            MenuMove::Right
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stick() -> MenuStick {
        MenuStick::new(&MenuConfig {
            stick_threshold: 0.6,
            stick_rearm: 0.3,
            select: None,
            back: None,
        })
    }

    #[test]
    fn one_push_is_one_step_and_the_stick_rearms_at_centre() {
        let mut s = stick();
        // Deflected at the start: nothing until centred.
        assert_eq!(s.update(-0.9, 0.0), None);
        assert_eq!(s.update(0.1, 0.0), None);
        // Push forward and hold: one Up.
        let steps: Vec<_> = [-0.4, -0.7, -0.9, -0.9, -0.5, -0.35]
            .iter()
            .filter_map(|&c| s.update(c, 0.0))
            .collect();
        assert_eq!(steps, vec![MenuMove::Up]);
        // Back inside the re-arm band, then right, then pulled back.
        assert_eq!(s.update(-0.2, 0.0), None);
        assert_eq!(s.update(0.1, 0.65), Some(MenuMove::Right));
        assert_eq!(s.update(0.0, 0.0), None);
        assert_eq!(s.update(0.0, -0.8), Some(MenuMove::Left));
        assert_eq!(s.update(0.0, 0.0), None);
        assert_eq!(s.update(0.8, 0.2), Some(MenuMove::Down));
        s.update(0.0, 0.0);
        s.disarm();
        assert_eq!(s.update(f64::NAN, 0.9), None, "disarmed");
    }
}

//! The questionnaire and the run prompt in the cockpit: pure state machines driven by abstract
//! inputs (stick moves, a select button, a back button, keys typed), so a pilot answers seed 001
//! Appendix B without reaching for a keyboard between runs. The questions are the terminal's
//! (`questionnaire::Question`); what to show is a [`CabView`], and the result is the same
//! [`Answers`]. No I/O: the binary feeds inputs and draws the view.
//!
//! Navigation: Up/Left move the highlight to the previous answer, Down/Right to the next (a
//! move past either end is ignored); Select answers with the highlighted one; a typed key that
//! is an answer's key (c/a, y/n, g/v/r, 1-5) answers at once; Back goes to the previous question
//! (its answer highlighted). The free-text questions take typed text when a keyboard is there
//! and are optional: "no comment / tell the experimenter" stores an empty answer; Back with text
//! typed erases its last character. After the last scale column a last screen stores the answers
//! or goes back.

use crate::questionnaire::{Answers, Draft, Question, Who};

/// One input from the pilot, whichever device gave it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CabInput {
    Up,
    Down,
    Left,
    Right,
    Select,
    Back,
    /// A character typed (free text, or an answer's key).
    Text(char),
}

/// What the cockpit shows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CabView {
    /// Heading line: pilot, run, progress ("question 3 of 9").
    pub title: String,
    pub question: String,
    /// The free-text answer typed so far (free-text questions only).
    pub text: Option<String>,
    pub options: Vec<String>,
    pub highlighted: usize,
}

/// Longest free-text answer, characters (a sentence or two; the rest goes to the experimenter).
pub const MAX_TEXT_CHARS: usize = 400;

/// The two options of a free-text question.
const TEXT_OPTIONS: [&str; 2] = [
    "done: store the text typed",
    "no comment / tell the experimenter",
];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Screen {
    Ask(Question),
    Confirm,
}

/// The questionnaire of one run, one screen at a time.
#[derive(Debug, Clone, PartialEq)]
pub struct CabQuestionnaire {
    pilot: String,
    run_index: u64,
    run_number: u64,
    draft: Draft,
    screen: Screen,
    /// Screens answered, for Back.
    history: Vec<Question>,
    highlighted: usize,
    typing: String,
}

impl CabQuestionnaire {
    pub fn new(pilot: &str, run_index: u64, run_number: u64) -> Self {
        let mut q = Self {
            pilot: pilot.to_string(),
            run_index,
            run_number,
            draft: Draft::default(),
            screen: Screen::Ask(Question::Description),
            history: Vec::new(),
            highlighted: 0,
            typing: String::new(),
        };
        q.enter(Screen::Ask(Question::Description));
        q
    }

    /// The question on screen (None on the last, storing, screen).
    pub fn question(&self) -> Option<Question> {
        match self.screen {
            Screen::Ask(q) => Some(q),
            Screen::Confirm => None,
        }
    }

    fn options(&self) -> Vec<String> {
        match self.screen {
            Screen::Ask(q) if q.is_free_text() => {
                TEXT_OPTIONS.iter().map(|s| s.to_string()).collect()
            }
            Screen::Ask(q) => q
                .choices()
                .iter()
                .map(|c| match q {
                    Question::Scale(k) => {
                        let (_, _, lo, hi) = crate::questionnaire::SCALE[k.min(3)];
                        match c.label {
                            "1" => format!("1  {lo}"),
                            "5" => format!("5  {hi}"),
                            l => l.to_string(),
                        }
                    }
                    _ => format!("{}  ({})", c.label, c.keys[0]),
                })
                .collect(),
            Screen::Confirm => vec!["store the answers".into(), "go back".into()],
        }
    }

    /// Screens in this run's questionnaire so far (9 or 10 with question 4, and the last one).
    fn count(&self) -> (usize, usize) {
        let total = if self.draft.hazardous() { 10 } else { 9 };
        (self.history.len() + 1, total)
    }

    pub fn view(&self) -> CabView {
        let (n, total) = self.count();
        let question = match self.screen {
            Screen::Ask(q) => q.text(),
            Screen::Confirm => format!(
                "Store the answers of run {}? (hazardous: {})",
                self.run_number,
                if self.draft.hazardous() { "yes" } else { "no" }
            ),
        };
        CabView {
            title: format!(
                "PILOT {}    RUN NUMBER {}    screen {n} of {total}",
                self.pilot, self.run_number
            ),
            question,
            text: match self.screen {
                Screen::Ask(q) if q.is_free_text() => Some(self.typing.clone()),
                _ => None,
            },
            options: self.options(),
            highlighted: self.highlighted,
        }
    }

    /// Show `screen`, its answer so far highlighted.
    fn enter(&mut self, screen: Screen) {
        self.screen = screen;
        match screen {
            Screen::Ask(q) if q.is_free_text() => {
                self.typing = self.draft.text(q).to_string();
                self.highlighted = if self.typing.is_empty() { 1 } else { 0 };
            }
            Screen::Ask(q) => {
                self.typing.clear();
                self.highlighted = self.draft.choice(q).unwrap_or(0);
            }
            Screen::Confirm => {
                self.typing.clear();
                self.highlighted = 0;
            }
        }
    }

    fn answer(&mut self, k: usize, who: &CabWho<'_>) -> Option<Answers> {
        match self.screen {
            Screen::Ask(q) => {
                if q.is_free_text() {
                    let text = if k == 0 {
                        self.typing.trim().to_string()
                    } else {
                        String::new()
                    };
                    self.draft.set_text(q, text);
                } else {
                    self.draft.set_choice(q, k);
                }
                if q == Question::Hazardous && !self.draft.hazardous() {
                    self.draft.primary_hazard = None;
                }
                self.history.push(q);
                let next = match q.next(self.draft.hazardous()) {
                    Some(n) => Screen::Ask(n),
                    None => Screen::Confirm,
                };
                self.enter(next);
                None
            }
            Screen::Confirm if k == 0 => self.draft.finish(&Who {
                pilot: &self.pilot,
                run_index: self.run_index,
                run_number: self.run_number,
                flown_by: who.flown_by,
                answered_by: crate::questionnaire::ANSWERED_BY_PILOT,
                answered_utc: who.answered_utc,
            }),
            Screen::Confirm => {
                self.back();
                None
            }
        }
    }

    fn back(&mut self) {
        if let Some(q) = self.history.pop() {
            self.enter(Screen::Ask(q));
        }
    }

    /// Apply one input; `Some` once the answers are stored (the last screen's "store").
    /// Answers given in the cockpit are the pilot's (`answered_by = "pilot"`).
    pub fn input(&mut self, input: CabInput, who: &CabWho<'_>) -> Option<Answers> {
        let n = self.options().len();
        let free_text = self.question().is_some_and(Question::is_free_text);
        match input {
            CabInput::Up | CabInput::Left => {
                self.highlighted = self.highlighted.saturating_sub(1);
                None
            }
            CabInput::Down | CabInput::Right => {
                if self.highlighted + 1 < n {
                    self.highlighted += 1;
                }
                None
            }
            CabInput::Select => self.answer(self.highlighted, who),
            CabInput::Back if free_text && !self.typing.is_empty() => {
                self.typing.pop();
                if self.typing.is_empty() {
                    self.highlighted = 1;
                }
                None
            }
            CabInput::Back => {
                self.back();
                None
            }
            CabInput::Text(c) if free_text => {
                if !c.is_control() && self.typing.chars().count() < MAX_TEXT_CHARS {
                    self.typing.push(c);
                    self.highlighted = 0;
                }
                None
            }
            CabInput::Text(c) => {
                let key = c.to_lowercase().to_string();
                let k = match self.screen {
                    Screen::Ask(q) => q.choices().iter().position(|ch| ch.keys[0] == key),
                    Screen::Confirm => None,
                }?;
                self.highlighted = k;
                self.answer(k, who)
            }
        }
    }
}

/// Stored with cockpit answers besides the pilot and run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CabWho<'a> {
    pub flown_by: &'a str,
    pub answered_utc: &'a str,
}

/// "Run N of M: fly it / stop here".
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunPrompt {
    pub number: u64,
    pub total: usize,
    highlighted: usize,
}

/// The pilot's choice at the run prompt.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunChoice {
    Fly,
    Stop,
}

impl RunPrompt {
    pub fn new(number: u64, total: usize) -> Self {
        Self {
            number,
            total,
            highlighted: 0,
        }
    }

    pub fn view(&self) -> CabView {
        CabView {
            title: format!("RUN {} OF {}", self.number, self.total),
            question: format!(
                "Run {} of {}: fly it, or stop here?",
                self.number, self.total
            ),
            text: None,
            options: vec![
                "fly it".into(),
                "stop here (resume later with the same command)".into(),
            ],
            highlighted: self.highlighted,
        }
    }

    /// Apply one input; `Some` once chosen (Select, or the key f / s). Back is ignored: there is
    /// nothing before the prompt.
    pub fn input(&mut self, input: CabInput) -> Option<RunChoice> {
        let choose = |k: usize| {
            Some(if k == 0 {
                RunChoice::Fly
            } else {
                RunChoice::Stop
            })
        };
        match input {
            CabInput::Up | CabInput::Left => {
                self.highlighted = 0;
                None
            }
            CabInput::Down | CabInput::Right => {
                self.highlighted = 1;
                None
            }
            CabInput::Select => choose(self.highlighted),
            CabInput::Back => None,
            CabInput::Text(c) => match c.to_ascii_lowercase() {
                'f' => choose(0),
                's' => choose(1),
                _ => None,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::questionnaire::{ContinueOrAbort, PrimaryHazard, Rating};
    use CabInput::*;

    const WHO: CabWho<'static> = CabWho {
        flown_by: "pilot",
        answered_utc: "2026-01-01T00:00:00Z",
    };

    fn feed(q: &mut CabQuestionnaire, inputs: &[CabInput]) -> Option<Answers> {
        let mut out = None;
        for (i, &x) in inputs.iter().enumerate() {
            if let Some(a) = q.input(x, &WHO) {
                assert_eq!(i + 1, inputs.len(), "answers before the last input");
                out = Some(a);
            }
        }
        out
    }

    #[test]
    fn a_full_walk_with_the_stick_gives_the_answers() {
        let mut q = CabQuestionnaire::new("A", 7, 8);
        assert_eq!(q.question(), Some(Question::Description));
        assert_eq!(
            q.view().highlighted,
            1,
            "no text typed: no comment highlighted"
        );
        let a = feed(
            &mut q,
            &[
                Select, // (1) no comment
                Down, Select, // (2) aborted
                Select, // (3) yes
                Down, Select, // (4) vortex
                Select, // (5) no comment
                Right, Right, Select, // aircraft control 3
                Right, Select, // demands 2
                Right, Right, Right, Select, // excursions 4
                Right, Right, Select, // hazard 3
                Select, // store
            ],
        )
        .expect("complete");
        assert_eq!(
            (a.pilot.as_str(), a.run_index, a.answered_by.as_str()),
            ("A", 7, "pilot")
        );
        assert_eq!(a.description, "");
        assert_eq!(a.continue_or_abort, ContinueOrAbort::Aborted);
        assert!(a.hazardous);
        assert_eq!(
            a.primary_hazard,
            Some(PrimaryHazard::StructuralFailureDueToVortex)
        );
        assert_eq!(
            a.rating,
            Rating {
                aircraft_control: 3,
                demands_on_pilot: 2,
                aircraft_excursions: 4,
                hazard: 3
            }
        );
    }

    #[test]
    fn question_4_only_when_question_3_is_yes_and_changing_3_drops_4() {
        let mut q = CabQuestionnaire::new("A", 0, 1);
        feed(&mut q, &[Select, Select, Text('n')]);
        assert_eq!(q.question(), Some(Question::Comments));
        // Back to question 3, answer yes: question 4 comes, then answer no again.
        feed(&mut q, &[Back]);
        assert_eq!(q.question(), Some(Question::Hazardous));
        assert_eq!(q.view().highlighted, 1, "the answer given is highlighted");
        feed(&mut q, &[Text('y')]);
        assert_eq!(q.question(), Some(Question::PrimaryHazard));
        feed(&mut q, &[Text('g'), Back, Back, Text('n')]);
        assert_eq!(q.question(), Some(Question::Comments));
        let a = feed(
            &mut q,
            &[Select, Text('1'), Text('1'), Text('2'), Text('1'), Select],
        )
        .unwrap();
        assert!(!a.hazardous);
        assert_eq!(a.primary_hazard, None);
        assert_eq!(a.rating.aircraft_excursions, 2);
    }

    #[test]
    fn back_revisits_and_invalid_moves_are_ignored() {
        let mut q = CabQuestionnaire::new("A", 0, 1);
        // Back on the first screen, moves past the ends and keys that are no answer: nothing.
        let before = q.clone();
        feed(&mut q, &[Back]);
        assert_eq!(q, before);
        feed(&mut q, &[Select]);
        let at_2 = q.clone();
        feed(&mut q, &[Up, Up, Left]);
        assert_eq!(q.view().highlighted, 0);
        feed(&mut q, &[Down, Down, Down, Right]);
        assert_eq!(q.view().highlighted, 1);
        feed(&mut q, &[Up, Text('x'), Text('7')]);
        assert_eq!(q, at_2);
        // Back from the last screen's "go back" and from a scale column.
        feed(&mut q, &[Text('c'), Text('n'), Select]);
        feed(&mut q, &[Text('5'), Text('4')]);
        assert_eq!(q.question(), Some(Question::Scale(2)));
        feed(&mut q, &[Back]);
        assert_eq!(q.question(), Some(Question::Scale(1)));
        assert_eq!(q.view().highlighted, 3, "4 highlighted");
        feed(&mut q, &[Select, Text('3'), Text('2')]);
        assert_eq!(q.question(), None, "the storing screen");
        feed(&mut q, &[Down, Select]);
        assert_eq!(q.question(), Some(Question::Scale(3)));
        let a = feed(&mut q, &[Select, Select]).unwrap();
        assert_eq!(
            a.rating,
            Rating {
                aircraft_control: 5,
                demands_on_pilot: 4,
                aircraft_excursions: 3,
                hazard: 2
            }
        );
    }

    #[test]
    fn free_text_by_keys_with_backspace_and_no_comment() {
        let mut q = CabQuestionnaire::new("A", 0, 1);
        for c in "rolled lefx".chars() {
            feed(&mut q, &[Text(c)]);
        }
        assert_eq!(q.view().text.as_deref(), Some("rolled lefx"));
        assert_eq!(q.view().highlighted, 0, "typing highlights done");
        feed(&mut q, &[Back, Text('t'), Text('\u{8}')]);
        feed(&mut q, &[Select]);
        // Answer keys are text in a free-text question, not answers.
        assert_eq!(q.question(), Some(Question::ContinueOrAbort));
        feed(&mut q, &[Text('c'), Text('n')]);
        for c in "y 5v".chars() {
            feed(&mut q, &[Text(c)]);
        }
        assert_eq!(q.question(), Some(Question::Comments));
        // Text typed, then "no comment" chosen: empty.
        let a = feed(
            &mut q,
            &[
                Text('x'),
                Down,
                Select,
                Text('1'),
                Text('1'),
                Text('1'),
                Text('1'),
                Select,
            ],
        )
        .unwrap();
        assert_eq!(
            (a.description.as_str(), a.comments.as_str()),
            ("rolled left", "")
        );
        // Back into a free-text question shows its text again.
        let mut q = CabQuestionnaire::new("A", 0, 1);
        feed(&mut q, &[Text('m'), Select, Back]);
        assert_eq!(q.view().text.as_deref(), Some("m"));
    }

    #[test]
    fn the_run_prompt_flies_or_stops() {
        let mut p = RunPrompt::new(3, 8);
        assert!(p.view().question.contains("Run 3 of 8"));
        assert_eq!(p.input(Back), None);
        assert_eq!(p.input(Select), Some(RunChoice::Fly));
        assert_eq!(p.input(Down), None);
        assert_eq!(p.view().highlighted, 1);
        assert_eq!(p.input(Down), None);
        assert_eq!(p.input(Select), Some(RunChoice::Stop));
        assert_eq!(p.input(Text('f')), Some(RunChoice::Fly));
    }
}

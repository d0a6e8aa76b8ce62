//! The key map: one table gives the keyboard's actions, and the shortcut shown beside a button
//! or in its hover text is read from the same table ([`shortcut`]), so a key is named in one
//! place only.
//!
//! Policy: a binding fires on the key's press (`just_pressed`). Its modifiers are "must be
//! held", "must not be held" or "either" ([`Held`]); Ctrl stands for Ctrl or ⌘ (Super). Bindings
//! that write files ([`Binding::files`]) do nothing in the kiosk, where "Make my card" is the
//! only way a file is written. The arrow keys are not here: held, they turn the card; with a
//! feature selected they nudge it ([`super::input`]).

use super::doc::{Action, ToolKind};
use bevy::prelude::KeyCode;

/// Whether a modifier must be held for a binding.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Held {
    Yes,
    No,
    Either,
}

impl Held {
    fn matches(self, down: bool) -> bool {
        match self {
            Held::Yes => down,
            Held::No => !down,
            Held::Either => true,
        }
    }
}

/// One key of the key map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Binding {
    pub key: KeyCode,
    pub ctrl: Held,
    pub shift: Held,
    pub action: Action,
    /// It writes or opens files: not in the kiosk.
    pub files: bool,
}

const fn bind(key: KeyCode, ctrl: Held, shift: Held, action: Action) -> Binding {
    Binding { key, ctrl, shift, action, files: false }
}

const fn file(key: KeyCode, ctrl: Held, shift: Held, action: Action) -> Binding {
    Binding { key, ctrl, shift, action, files: true }
}

use Held::{Either, No, Yes};

/// Every key binding. Where an action has several, the first is the one shown as its shortcut.
pub const BINDINGS: &[Binding] = &[
    bind(KeyCode::KeyZ, Yes, No, Action::Undo),
    bind(KeyCode::KeyZ, Yes, Yes, Action::Redo),
    bind(KeyCode::KeyY, Yes, Either, Action::Redo),
    bind(KeyCode::Delete, Either, Either, Action::DeleteSelected),
    bind(KeyCode::Backspace, Either, Either, Action::DeleteSelected),
    bind(KeyCode::Tab, Either, Either, Action::TogglePreview),
    file(KeyCode::KeyE, Yes, No, Action::ExportSvg),
    file(KeyCode::KeyE, Yes, Yes, Action::ExportFold),
    file(KeyCode::KeyI, Yes, Either, Action::ExportPng),
    file(KeyCode::KeyG, No, Either, Action::OpenGallery),
    bind(KeyCode::KeyS, No, Either, Action::Tool(ToolKind::Select)),
    bind(KeyCode::Escape, No, Either, Action::Tool(ToolKind::Select)),
    bind(KeyCode::KeyB, No, Either, Action::Tool(ToolKind::Box)),
    bind(KeyCode::KeyF, No, Either, Action::Tool(ToolKind::Freeform)),
    bind(KeyCode::KeyP, No, Either, Action::Tool(ToolKind::Polygon)),
    bind(KeyCode::KeyV, No, Either, Action::Tool(ToolKind::Vfold)),
    bind(KeyCode::KeyM, No, Either, Action::ToggleMirror),
    bind(KeyCode::Home, No, Either, Action::FitSketch),
    bind(KeyCode::Digit0, No, Either, Action::FitSketch),
    bind(KeyCode::Space, Either, Either, Action::ToggleOpen),
];

/// The actions of the keys pressed this frame, in table order (`ctrl`, `shift`: held now;
/// `kiosk`: file bindings are off).
pub fn pressed(just: impl Fn(KeyCode) -> bool, ctrl: bool, shift: bool, kiosk: bool) -> Vec<Action> {
    BINDINGS
        .iter()
        .filter(|b| just(b.key) && b.ctrl.matches(ctrl) && b.shift.matches(shift) && !(b.files && kiosk))
        .map(|b| b.action)
        .collect()
}

/// The shortcut of an action as a person reads it ("Ctrl+Shift+E", "B"), from its first binding.
pub fn shortcut(action: Action) -> Option<String> {
    let b = BINDINGS.iter().find(|b| b.action == action)?;
    let mut s = String::new();
    if b.ctrl == Yes {
        s.push_str("Ctrl+");
    }
    if b.shift == Yes {
        s.push_str("Shift+");
    }
    s.push_str(key_name(b.key));
    Some(s)
}

impl ToolKind {
    /// Its name with its key from the key map ("Box (B)").
    pub fn label(self) -> String {
        match shortcut(Action::Tool(self)) {
            Some(k) => format!("{} ({k})", self.name()),
            None => self.name().to_string(),
        }
    }
}

/// A key's name on the keyboard.
fn key_name(k: KeyCode) -> &'static str {
    match k {
        KeyCode::KeyB => "B",
        KeyCode::KeyE => "E",
        KeyCode::KeyF => "F",
        KeyCode::KeyG => "G",
        KeyCode::KeyI => "I",
        KeyCode::KeyM => "M",
        KeyCode::KeyP => "P",
        KeyCode::KeyS => "S",
        KeyCode::KeyV => "V",
        KeyCode::KeyY => "Y",
        KeyCode::KeyZ => "Z",
        KeyCode::Delete => "Delete",
        KeyCode::Backspace => "Backspace",
        KeyCode::Tab => "Tab",
        KeyCode::Escape => "Esc",
        KeyCode::Home => "Home",
        KeyCode::Digit0 => "0",
        KeyCode::Space => "Space",
        _ => "?",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_has_a_name_and_shortcuts_read_as_people_write_them() {
        for b in BINDINGS {
            assert_ne!(key_name(b.key), "?", "{:?} has a name to show", b.key);
        }
        assert_eq!(shortcut(Action::Undo).as_deref(), Some("Ctrl+Z"), "undo");
        assert_eq!(shortcut(Action::Redo).as_deref(), Some("Ctrl+Shift+Z"), "redo: its first binding");
        assert_eq!(shortcut(Action::ExportFold).as_deref(), Some("Ctrl+Shift+E"), "FOLD export");
        assert_eq!(shortcut(Action::Tool(ToolKind::Select)).as_deref(), Some("S"), "select: S before Esc");
        assert_eq!(ToolKind::Vfold.label(), "V-fold (V)", "a tool's label comes from the table");
        assert_eq!(shortcut(Action::ZoomPreview(2.0)), None, "no key zooms");
    }

    #[test]
    fn modifiers_choose_between_bindings_of_one_key_and_the_kiosk_writes_no_files() {
        let only = |k: KeyCode| move |x: KeyCode| x == k;
        assert_eq!(pressed(only(KeyCode::KeyZ), true, false, false), vec![Action::Undo], "Ctrl+Z");
        assert_eq!(pressed(only(KeyCode::KeyZ), true, true, false), vec![Action::Redo], "Ctrl+Shift+Z");
        assert!(pressed(only(KeyCode::KeyZ), false, false, false).is_empty(), "Z alone does nothing");
        assert_eq!(
            pressed(only(KeyCode::KeyB), false, true, false),
            vec![Action::Tool(ToolKind::Box)],
            "Shift+B is still Box"
        );
        assert!(pressed(only(KeyCode::KeyB), true, false, false).is_empty(), "Ctrl+B is not Box");
        assert_eq!(pressed(only(KeyCode::KeyE), true, false, false), vec![Action::ExportSvg], "Ctrl+E");
        assert!(pressed(only(KeyCode::KeyE), true, false, true).is_empty(), "no export in the kiosk");
        assert!(pressed(only(KeyCode::KeyG), false, false, true).is_empty(), "no gallery in the kiosk");
        assert_eq!(
            pressed(only(KeyCode::Space), true, true, true),
            vec![Action::ToggleOpen],
            "Space with anything held"
        );
        // No two bindings fire for one key and one set of modifiers.
        for b in BINDINGS {
            for (ctrl, shift) in [(false, false), (false, true), (true, false), (true, true)] {
                let n = pressed(only(b.key), ctrl, shift, false).len();
                assert!(n <= 1, "{:?} with ctrl {ctrl} shift {shift} fires {n} actions", b.key);
            }
        }
    }
}

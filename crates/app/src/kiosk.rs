//! Exhibition kiosk mode (`foldlings --kiosk`): one visitor after another designs a card on a
//! fullscreen touch screen; "Make my card" writes the cutter file and the design under a short
//! ticket number into the export folder; after some minutes without input the design is queued
//! and an attract screen (the examples opening and closing) invites the next visitor. Nothing
//! leaves the kiosk without the operator's key chord ([`CHORD`]), which opens the operator
//! screen (queue, re-export, delete, profile and flavour, quit).
//!
//! The file side (tickets, safe names, the queue, the operator's settings) is plain Rust in
//! `foldlings_export::tickets`, tested there without Bevy, and re-exported here.
//!
//! The world side ([`KioskPlugin`]): an [`Idle`] timer fed by every input message, the visitor's
//! screens as the [`Screen`] state (attract → design → ticket, [`crate::mode`]) and the
//! operator's as the [`Operator`] state, with [`KioskState`] holding what they show,
//! [`KioskCmd`] messages from the screens, and an exit guard that drops every [`AppExit`] unless
//! the operator asked to quit.

use super::doc::{self, Doc, EXAMPLES, Edit, LastExport};
use super::input::{Layout, Views};
pub use super::mode::{Operator, Screen};
use super::opening::Opening;
use super::schedule::AppSet;
use bevy::app::MainScheduleOrder;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::input::ButtonState;
use bevy::input::keyboard::KeyboardInput;
use bevy::input::touch::TouchPhase;
use bevy::prelude::*;
use bevy::window::WindowEvent;
use foldlings_core::design::Design;
pub use foldlings_export::tickets::*;
use std::path::PathBuf;
use std::time::Duration;

// ---------------------------------------------------------------------------------------------
// The operator's key chord

/// The operator's key chord, as shown in the docs.
pub const CHORD: &str = "Ctrl+Alt+Shift+O";

/// Modifier keys held.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Mods {
    pub ctrl: bool,
    pub alt: bool,
    pub shift: bool,
}

/// Follows the modifier keys through key events *in order* (a quick chord can press and
/// release every key within one slow frame, so the frame's `ButtonInput` would show none of them
/// held) and says when the operator's chord is struck.
#[derive(Resource, Clone, Debug, Default, PartialEq, Eq)]
pub struct ChordTracker {
    held: Vec<KeyCode>,
}

impl ChordTracker {
    pub fn mods(&self) -> Mods {
        let any = |a: KeyCode, b: KeyCode| self.held.contains(&a) || self.held.contains(&b);
        Mods {
            ctrl: any(KeyCode::ControlLeft, KeyCode::ControlRight),
            alt: any(KeyCode::AltLeft, KeyCode::AltRight),
            shift: any(KeyCode::ShiftLeft, KeyCode::ShiftRight),
        }
    }

    /// One key event; true when it strikes the chord.
    pub fn feed(&mut self, key: KeyCode, pressed: bool) -> bool {
        let modifier = matches!(
            key,
            KeyCode::ControlLeft
                | KeyCode::ControlRight
                | KeyCode::AltLeft
                | KeyCode::AltRight
                | KeyCode::ShiftLeft
                | KeyCode::ShiftRight
        );
        if modifier {
            self.held.retain(|&k| k != key);
            if pressed {
                self.held.push(key);
            }
            return false;
        }
        pressed && is_operator_chord(self.mods(), key)
    }
}

/// Whether pressing `key` with `mods` held is the operator's chord: O with Ctrl, Alt and Shift
/// all held (a combination no visitor hits by accident and no desktop binds).
pub fn is_operator_chord(mods: Mods, key: KeyCode) -> bool {
    mods.ctrl && mods.alt && mods.shift && key == KeyCode::KeyO
}

// ---------------------------------------------------------------------------------------------
// Attract screen

/// Seconds each example is shown on the attract screen.
pub const ATTRACT_PERIOD: f32 = 10.0;
/// Highest opening angle of the attract animation.
pub const ATTRACT_OPEN: f32 = 100.0;

fn smoothstep(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// The attract screen `t` seconds in: which example is shown and at what opening angle. Each
/// example arrives closed, opens over 2.5 s, stays open, closes again and makes way for the
/// next.
pub fn attract_frame(t: f32) -> (usize, f32) {
    let t = t.max(0.0);
    let i = (t / ATTRACT_PERIOD) as usize % EXAMPLES.len();
    let p = t % ATTRACT_PERIOD;
    let open = smoothstep((p - 0.8) / 2.5) * (1.0 - smoothstep((p - 6.8) / 2.5));
    (i, open * ATTRACT_OPEN)
}

// ---------------------------------------------------------------------------------------------
// The kiosk in the world

/// How the kiosk was started (command line).
#[derive(Clone, Debug, PartialEq)]
pub struct KioskOptions {
    pub export_dir: PathBuf,
    /// Time without input after which the design is queued and the attract screen shown.
    pub idle: Duration,
}

/// Default `--idle-minutes`.
pub const DEFAULT_IDLE_MINUTES: u32 = 3;

/// Parse `--idle-minutes`: a whole number of minutes above zero (at most a day).
pub fn parse_idle_minutes(s: &str) -> Result<u32, String> {
    match s.trim().parse::<u32>() {
        Ok(n) if (1..=1440).contains(&n) => Ok(n),
        Ok(n) => Err(format!("--idle-minutes must be between 1 and 1440, got {n}")),
        Err(_) => Err(format!("--idle-minutes must be a whole number of minutes above 0, got {s:?}")),
    }
}

/// The kiosk's configuration and the operator's settings.
#[derive(Resource, Clone, Debug)]
pub struct Kiosk {
    pub export_dir: PathBuf,
    pub idle: Duration,
    pub settings: Settings,
}

/// When input last arrived (seconds of `Time::elapsed`).
#[derive(Resource, Default, Clone, Copy, Debug, PartialEq)]
pub struct Idle {
    pub last_input: f64,
}

impl Idle {
    pub fn expired(&self, now: f64, limit: Duration) -> bool {
        now - self.last_input >= limit.as_secs_f64()
    }
}

/// The attract screen's clock: since when it shows (seconds of `Time::elapsed`), and the
/// example loaded.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Attract {
    pub since: f64,
    pub shown: Option<usize>,
}

/// What the kiosk's screens show (which screen is on is the [`Screen`] state).
#[derive(Resource, Clone, Debug, Default)]
pub struct KioskState {
    pub attract: Attract,
    /// The last ticket, shown large on [`Screen::Ticket`].
    pub ticket: Option<Ticket>,
    /// Set by the operator's Quit: only then does an [`AppExit`] get through.
    pub exit_allowed: bool,
    /// A problem to show the visitor (an unwritable export folder); the design is kept.
    pub problem: Option<String>,
    /// News for the operator screen.
    pub operator_message: Option<String>,
    /// Revision of the design last written to the queue (no second copy of the same design).
    pub queued_revision: Option<u64>,
    /// Tickets written since start.
    pub tickets: u32,
}

/// Commands from the kiosk's screens (and tests).
#[derive(Message, Clone, Debug, PartialEq)]
pub enum KioskCmd {
    /// The visitor's "Make my card".
    MakeCard,
    /// A fresh blank card (a tap on the attract screen, "Next visitor" after the ticket).
    NewVisitor,
    /// From the ticket (or a problem shown) back to the design.
    BackToCard,
    /// Operator screen: close it.
    CloseOperator,
    /// Operator screen: quit the app.
    Quit,
    /// Operator screen: a new cutter file for a queued design.
    Reexport(PathBuf),
    /// Operator screen: delete a queued design.
    Delete(PathBuf),
    /// Operator screen: change the profile and flavour (saved in `kiosk.json`).
    SetSettings(Settings),
}

/// The blank card every visitor starts on.
pub fn blank() -> Design {
    Design::new(148.0, 210.0)
}

/// Runs after [`Last`]: drops every [`AppExit`] the operator did not ask for.
#[derive(ScheduleLabel, Debug, Clone, PartialEq, Eq, Hash)]
pub struct ExitGuard;

pub struct KioskPlugin(pub KioskOptions);

impl Plugin for KioskPlugin {
    fn build(&self, app: &mut App) {
        let o = &self.0;
        let (settings, warning) = load_settings(&o.export_dir);
        let mut state = KioskState::default();
        let mut problems = vec![];
        problems.extend(warning);
        if let Err(e) = std::fs::create_dir_all(o.export_dir.join(TICKETS)) {
            problems.push(folder_error(&o.export_dir, e));
        }
        if !problems.is_empty() {
            state.operator_message = Some(problems.join("; "));
        }
        if !app.world().contains_resource::<State<Screen>>() {
            super::mode::plugin(app);
        }
        app.insert_resource(super::mode::Exhibition);
        app.insert_resource(Kiosk { export_dir: o.export_dir.clone(), idle: o.idle, settings })
            .insert_resource(state)
            // Every kiosk starts on the attract screen.
            .insert_state(Screen::Attract)
            .add_systems(OnEnter(Screen::Attract), start_attract)
            .init_resource::<Idle>()
            .init_resource::<ChordTracker>()
            .add_message::<KioskCmd>()
            .add_message::<KeyboardInput>()
            .add_message::<bevy::window::WindowCloseRequested>()
            .add_systems(Startup, recover)
            .add_systems(Update, watch_input.in_set(AppSet::Input))
            .add_systems(
                Update,
                (
                    commands,
                    super::mode::apply_transitions,
                    idle_reset.run_if(not(in_state(Screen::Attract)).and_then(in_state(Operator::Closed))),
                    attract.run_if(in_state(Screen::Attract)),
                )
                    .chain()
                    .in_set(AppSet::Tools),
            )
            .init_schedule(ExitGuard)
            .add_systems(ExitGuard, guard_exit);
        app.world_mut().resource_mut::<MainScheduleOrder>().insert_after(Last, ExitGuard);
    }
}

/// A design the kiosk was working on when it stopped (the autosave in its data folder, not an
/// example) goes into the queue, so no visitor's work is lost.
fn recover(dir: Option<Res<doc::DataDir>>, kiosk: Res<Kiosk>, mut state: ResMut<KioskState>) {
    let Some(dir) = dir else { return };
    let Ok(d) = Design::load(&doc::autosave_path(&dir.0)) else { return };
    let example = EXAMPLES.iter().any(|(_, j)| Design::from_json(j).is_ok_and(|e| e == d));
    if d.features.is_empty() || example {
        return;
    }
    match write_ticket(&kiosk.export_dir, &d, &kiosk.settings, false) {
        Ok(t) => {
            state.operator_message =
                Some(format!("the design left on screen at the last stop is queued as ticket {}", label(t.number)));
            let _ = std::fs::remove_file(doc::autosave_path(&dir.0));
        }
        Err(e) => state.operator_message = Some(e.to_string()),
    }
}

/// Any input resets the idle timer; the chord toggles the operator screen; a tap on the
/// attract screen starts a fresh card.
#[allow(clippy::too_many_arguments)]
fn watch_input(
    mut window: MessageReader<WindowEvent>,
    mut keyboard: MessageReader<KeyboardInput>,
    mut tracker: ResMut<ChordTracker>,
    time: Res<Time>,
    mut idle: ResMut<Idle>,
    mut state: ResMut<KioskState>,
    screen: Res<State<Screen>>,
    operator: Res<State<Operator>>,
    mut next_operator: ResMut<NextState<Operator>>,
    mut cmds: MessageWriter<KioskCmd>,
) {
    let mut input = false;
    let mut tap = false;
    for ev in window.read() {
        match ev {
            WindowEvent::MouseButtonInput(b) => {
                input = true;
                tap |= b.state == ButtonState::Pressed;
            }
            WindowEvent::TouchInput(t) => {
                input = true;
                tap |= t.phase == TouchPhase::Started;
            }
            WindowEvent::CursorMoved(_) | WindowEvent::MouseWheel(_) | WindowEvent::KeyboardInput(_) => input = true,
            _ => {}
        }
    }
    let mut struck = false;
    for k in keyboard.read() {
        input = true;
        // Held-key repeats are not new presses.
        struck |= tracker.feed(k.key_code, k.state == ButtonState::Pressed && !k.repeat);
    }
    if input {
        idle.last_input = time.elapsed_secs_f64();
    }
    let operating = *operator.get() == Operator::Open;
    if struck {
        next_operator.set(if operating { Operator::Closed } else { Operator::Open });
        if !operating {
            state.operator_message = None;
        }
        return;
    }
    if tap && !operating && *screen.get() == Screen::Attract {
        cmds.write(KioskCmd::NewVisitor);
    }
}

#[allow(clippy::too_many_arguments)]
fn commands(
    mut cmds: MessageReader<KioskCmd>,
    mut state: ResMut<KioskState>,
    (screen, mut next_screen): (Res<State<Screen>>, ResMut<NextState<Screen>>),
    (operator, mut next_operator): (Res<State<Operator>>, ResMut<NextState<Operator>>),
    mut kiosk: ResMut<Kiosk>,
    doc: Res<Doc>,
    mut edits: MessageWriter<Edit>,
    mut exit: MessageWriter<AppExit>,
    mut layout: ResMut<Layout>,
    mut opening: ResMut<Opening>,
    mut guide: ResMut<super::guide::Guide>,
    mut last_export: ResMut<LastExport>,
) {
    let operating = *operator.get() == Operator::Open;
    for c in cmds.read() {
        match c {
            KioskCmd::MakeCard => {
                if doc.design.features.is_empty() {
                    state.problem = Some("Draw something on your card first!".into());
                    continue;
                }
                match write_ticket(&kiosk.export_dir, &doc.design, &kiosk.settings, true) {
                    Ok(t) => {
                        state.problem = None;
                        state.queued_revision = Some(doc.revision);
                        state.tickets += 1;
                        last_export.0 = t.cutter.clone();
                        state.ticket = Some(t);
                        next_screen.set(Screen::Ticket);
                    }
                    Err(e) => {
                        state.problem = Some(format!(
                            "Sorry, your card could not be saved — please ask a member of staff. Your design is still here. ({e})"
                        ))
                    }
                }
            }
            KioskCmd::NewVisitor => {
                edits.write(Edit::Open { design: blank(), file: None });
                next_screen.set(Screen::Design);
                state.problem = None;
                state.queued_revision = None;
                layout.views = Views::Both;
                layout.zoom = 1.0;
                layout.pan = Vec2::ZERO;
                opening.set(super::opening::OPEN, true);
                guide.restart();
            }
            KioskCmd::BackToCard => {
                state.problem = None;
                if *screen.get() == Screen::Ticket {
                    next_screen.set(Screen::Design);
                }
            }
            KioskCmd::CloseOperator => next_operator.set(Operator::Closed),
            KioskCmd::Quit => {
                if operating {
                    state.exit_allowed = true;
                    exit.write(AppExit::Success);
                }
            }
            KioskCmd::Reexport(p) if operating => {
                state.operator_message = Some(match reexport(&kiosk.export_dir, p, &kiosk.settings) {
                    Ok(out) => format!("wrote {}", out.display()),
                    Err(e) => e.to_string(),
                });
            }
            KioskCmd::Delete(p) if operating => {
                state.operator_message = Some(match delete(&kiosk.export_dir, p) {
                    Ok(n) => format!("deleted {} ({n} files)", p.display()),
                    Err(e) => e.to_string(),
                });
            }
            KioskCmd::SetSettings(s) if operating => {
                kiosk.settings = *s;
                state.operator_message = Some(match save_settings(&kiosk.export_dir, &kiosk.settings) {
                    Ok(()) => format!(
                        "profile {}, flavour {} saved in {}",
                        kiosk.settings.profile, kiosk.settings.flavor, SETTINGS_FILE
                    ),
                    Err(e) => {
                        format!("the settings apply now but could not be saved: {}", folder_error(&kiosk.export_dir, e))
                    }
                });
            }
            KioskCmd::Reexport(_) | KioskCmd::Delete(_) | KioskCmd::SetSettings(_) => {}
        }
    }
}

/// After the idle time (not on the attract screen, not while the operator's screen is open):
/// the visitor's design goes into the queue (unless it is empty or already
/// there) and the attract screen starts. If it cannot be saved it stays on screen with the
/// reason, and the kiosk tries again after another idle period.
#[allow(clippy::too_many_arguments)]
fn idle_reset(
    time: Res<Time>,
    mut idle: ResMut<Idle>,
    mut state: ResMut<KioskState>,
    kiosk: Res<Kiosk>,
    doc: Res<Doc>,
    mut next_screen: ResMut<NextState<Screen>>,
) {
    let now = time.elapsed_secs_f64();
    if !idle.expired(now, kiosk.idle) {
        return;
    }
    let fresh = doc.design.features.is_empty() || state.queued_revision == Some(doc.revision);
    if !fresh {
        match write_ticket(&kiosk.export_dir, &doc.design, &kiosk.settings, false) {
            Ok(t) => {
                state.tickets += 1;
                info!("idle: the design is queued as ticket {}", label(t.number));
            }
            Err(e) => {
                state.problem =
                    Some(format!("Your card could not be saved ({e}); it stays here — please ask a member of staff."));
                idle.last_input = now;
                return;
            }
        }
    }
    state.problem = None;
    state.queued_revision = None;
    next_screen.set(Screen::Attract);
}

/// On the attract screen: its clock starts, and the guide waits for the next visitor.
fn start_attract(time: Res<Time>, mut state: ResMut<KioskState>, mut guide: ResMut<super::guide::Guide>) {
    state.attract = Attract { since: time.elapsed_secs_f64(), shown: None };
    guide.hide();
}

/// The attract screen: the examples in turn, opening and closing, in the preview alone.
fn attract(
    time: Res<Time>,
    mut state: ResMut<KioskState>,
    mut edits: MessageWriter<Edit>,
    mut opening: ResMut<Opening>,
    mut layout: ResMut<Layout>,
) {
    let Attract { since, shown } = &mut state.attract;
    let (i, angle) = attract_frame((time.elapsed_secs_f64() - *since) as f32);
    if *shown != Some(i) {
        *shown = Some(i);
        if let Ok(d) = Design::from_json(EXAMPLES[i].1) {
            edits.write(Edit::Open { design: d, file: None });
        }
    }
    if layout.views != Views::Preview {
        layout.views = Views::Preview;
    }
    if opening.angle != angle {
        opening.set(angle, true);
    }
}

/// Every [`AppExit`] is dropped unless the operator chose Quit.
fn guard_exit(state: Res<KioskState>, exits: Option<ResMut<Messages<AppExit>>>) {
    if let Some(mut exits) = exits
        && !state.exit_allowed
        && !exits.is_empty()
    {
        warn!("kiosk: ignoring a request to quit (the operator's {CHORD} opens the operator screen)");
        exits.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chord_needs_all_three_modifiers_and_o() {
        let all = Mods { ctrl: true, alt: true, shift: true };
        assert!(is_operator_chord(all, KeyCode::KeyO), "Ctrl+Alt+Shift+O is the chord");
        for m in
            [Mods { ctrl: false, ..all }, Mods { alt: false, ..all }, Mods { shift: false, ..all }, Mods::default()]
        {
            assert!(!is_operator_chord(m, KeyCode::KeyO), "{m:?}+O is not the chord");
        }
        for k in [KeyCode::KeyQ, KeyCode::Escape, KeyCode::F4, KeyCode::KeyW, KeyCode::Delete] {
            assert!(!is_operator_chord(all, k), "Ctrl+Alt+Shift+{k:?} is not the chord");
        }
    }

    #[test]
    fn the_chord_is_followed_through_key_events_in_order() {
        use KeyCode::*;
        let strike = |events: &[(KeyCode, bool)]| {
            let mut t = ChordTracker::default();
            events.iter().map(|&(k, p)| t.feed(k, p)).filter(|&s| s).count()
        };
        // All of it within one frame, as xdotool or a fast hand sends it.
        let quick = [
            (ControlLeft, true),
            (AltLeft, true),
            (ShiftLeft, true),
            (KeyO, true),
            (KeyO, false),
            (ShiftLeft, false),
            (AltLeft, false),
            (ControlLeft, false),
        ];
        assert_eq!(strike(&quick), 1, "a quick chord counts once");
        assert_eq!(
            strike(&[(ControlRight, true), (AltRight, true), (ShiftRight, true), (KeyO, true)]),
            1,
            "right-hand modifiers"
        );
        assert_eq!(
            strike(&[(ControlLeft, true), (AltLeft, true), (ShiftLeft, true), (ShiftLeft, false), (KeyO, true)]),
            0,
            "Shift let go before O"
        );
        assert_eq!(
            strike(&[(KeyO, true), (ControlLeft, true), (AltLeft, true), (ShiftLeft, true), (KeyO, false)]),
            0,
            "O before the modifiers"
        );
        assert_eq!(
            strike(&[(ControlLeft, true), (AltLeft, true), (KeyQ, true), (F4, true), (Escape, true), (KeyO, true)]),
            0,
            "no shift: no chord"
        );
        // Left Shift let go while right Shift is still held: still held.
        assert_eq!(
            strike(&[
                (ControlLeft, true),
                (AltLeft, true),
                (ShiftLeft, true),
                (ShiftRight, true),
                (ShiftLeft, false),
                (KeyO, true)
            ]),
            1
        );
    }

    #[test]
    fn attract_cycles_the_examples_opening_and_closing() {
        let (i0, a0) = attract_frame(0.0);
        assert_eq!((i0, a0), (0, 0.0), "arrives closed");
        let (_, mid) = attract_frame(5.0);
        assert!((mid - ATTRACT_OPEN).abs() < 0.01, "open in the middle: {mid}");
        let (_, late) = attract_frame(ATTRACT_PERIOD - 0.3);
        assert!(late < 1.0, "closed again before the next: {late}");
        assert_eq!(attract_frame(ATTRACT_PERIOD + 0.1).0, 1);
        assert_eq!(attract_frame(ATTRACT_PERIOD * EXAMPLES.len() as f32 + 0.1).0, 0, "and round again");
        let mut prev = 0.0;
        for k in 0..50 {
            let (_, a) = attract_frame(k as f32 * 0.1);
            assert!((a - prev).abs() < 10.0, "smooth: {prev} → {a}");
            prev = a;
        }
    }

    #[test]
    fn idle_minutes_must_be_positive() {
        assert_eq!(parse_idle_minutes("3"), Ok(3));
        for bad in ["0", "-1", "abc", "", "1.5", "99999"] {
            assert!(parse_idle_minutes(bad).is_err(), "{bad:?} refused");
        }
    }
}

//! Headless tests of kiosk mode and the first-run guide: `MinimalPlugins` + the app's logic +
//! the kiosk plugin, synthetic input as winit would send it, time stepped by hand.

use bevy::input::ButtonState;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy::window::WindowCloseRequested;
use foldlings_app::doc::{Action, DataDir, Doc, Edit, LastRefusal};
use foldlings_app::guide::{self, Guide, GuideCmd, Step};
use foldlings_app::kiosk::{self, Idle, KioskCmd, KioskOptions, KioskPlugin, KioskState, Operator, Screen, Settings};
use foldlings_app::opening::Opening;
use foldlings_core::design::{Design, FeatureSpec, ProfileName};
use foldlings_export::Flavor;
use std::path::Path;
use std::time::Duration;

// Input helpers shared with the app tests (this file is a module of tests/app.rs).
use super::{W, button, cursor, drag_mm, key};
/// Each frame is a quarter second (the most `Time<Virtual>` advances in one frame).
const FRAME: Duration = Duration::from_millis(250);

struct Kiosk {
    app: App,
    _data: tempfile::TempDir,
}

fn base_app(data: &Path, design: Design) -> App {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, bevy::input::InputPlugin, TransformPlugin));
    app.insert_resource(TimeUpdateStrategy::ManualDuration(FRAME));
    app.insert_resource(Doc::new(design).expect("test design folds"));
    app.insert_resource(DataDir(data.to_path_buf()));
    app.add_plugins(foldlings_app::logic_plugin);
    app
}

fn kiosk_app(export_dir: &Path, idle_minutes: u64) -> Kiosk {
    let data = tempfile::tempdir().expect("temp dir");
    let mut app = base_app(data.path(), kiosk::blank());
    app.insert_resource(Guide::at_start(data.path(), true));
    app.add_plugins(KioskPlugin(KioskOptions {
        export_dir: export_dir.to_path_buf(),
        idle: Duration::from_secs(idle_minutes * 60),
    }));
    app.update();
    Kiosk { app, _data: data }
}

fn frames(app: &mut App, n: usize) {
    for _ in 0..n {
        app.update();
    }
}

fn seconds(app: &mut App, s: f32) {
    frames(app, (s / FRAME.as_secs_f32()).round() as usize);
}

fn tap(app: &mut App, pos: Vec2) {
    cursor(app, pos);
    button(app, ButtonState::Pressed);
    app.update();
    button(app, ButtonState::Released);
    app.update();
}

/// Hold `mods`, tap `code`, let go.
fn chord(app: &mut App, mods: &[KeyCode], code: KeyCode) {
    for &m in mods {
        key(app, m, ButtonState::Pressed);
    }
    app.update();
    key(app, code, ButtonState::Pressed);
    app.update();
    key(app, code, ButtonState::Released);
    for &m in mods {
        key(app, m, ButtonState::Released);
    }
    app.update();
}

fn screen(app: &App) -> Screen {
    *app.world().resource::<State<Screen>>().get()
}

fn operator(app: &App) -> Operator {
    *app.world().resource::<State<Operator>>().get()
}

fn state(app: &App) -> &KioskState {
    app.world().resource::<KioskState>()
}

fn design(app: &App) -> &Design {
    &app.world().resource::<Doc>().design
}

fn add(app: &mut App, spec: FeatureSpec) {
    app.world_mut().write_message(Edit::Add { specs: vec![spec], at: [0.0, 0.0], mirror: false });
    app.update();
}

fn across_fold() -> FeatureSpec {
    FeatureSpec::Box { from: [24.0, 80.0], to: [64.0, 130.0] }
}

/// A round freeform shape across the fold, right of the box.
fn blob() -> FeatureSpec {
    let points = (0..24)
        .map(|k| {
            let a = k as f64 / 24.0 * std::f64::consts::TAU;
            [108.0 + 14.0 * a.cos(), 105.0 + 18.0 * a.sin()]
        })
        .collect();
    FeatureSpec::Freeform { points }
}

fn start_visitor(app: &mut App) {
    assert_eq!(screen(app), Screen::Attract, "waiting on the attract screen");
    tap(app, Vec2::new(640.0, 400.0));
    assert_eq!(screen(app), Screen::Design, "a tap starts a card");
    assert!(design(app).features.is_empty(), "a fresh blank card: {:?}", design(app).name);
}

#[test]
fn the_kiosk_starts_on_the_attract_screen_cycling_the_examples() {
    let out = tempfile::tempdir().unwrap();
    let Kiosk { mut app, .. } = kiosk_app(out.path(), 3);
    frames(&mut app, 2);
    assert_eq!(screen(&app), Screen::Attract, "on the attract screen");
    let first = design(&app).name.clone();
    assert!(first.is_some() && !design(&app).features.is_empty(), "an example is shown: {first:?}");
    let mut angles = vec![];
    for _ in 0..(kiosk::ATTRACT_PERIOD / FRAME.as_secs_f32()) as usize {
        app.update();
        angles.push(app.world().resource::<Opening>().angle);
    }
    let (lo, hi) = angles.iter().fold((f32::MAX, f32::MIN), |(l, h), &a| (l.min(a), h.max(a)));
    assert!(lo < 5.0 && hi > 90.0, "the card opens and closes: {lo}..{hi}");
    frames(&mut app, 2);
    assert_ne!(design(&app).name, first, "then the next example");
    assert!(kiosk::queue(out.path()).is_empty(), "the examples are never queued");
}

#[test]
fn idle_timeout_queues_the_design_clears_the_card_and_a_tap_starts_afresh() {
    let out = tempfile::tempdir().unwrap();
    let Kiosk { mut app, .. } = kiosk_app(out.path(), 1);
    start_visitor(&mut app);
    assert_eq!(app.world().resource::<Guide>().step, Some(Step::DrawBox), "every visitor gets the guide");
    drag_mm(&mut app, [44.0, 80.0], [104.0, 130.0]);
    assert_eq!(
        design(&app).features.len(),
        1,
        "the visitor drew a box ({:?})",
        app.world().resource::<LastRefusal>().0
    );
    let drawn = design(&app).clone();
    // Input keeps the card: 50 s, a touch of the mouse, 50 s more.
    seconds(&mut app, 50.0);
    cursor(&mut app, Vec2::new(300.0, 300.0));
    app.update();
    seconds(&mut app, 50.0);
    assert_eq!(screen(&app), Screen::Design, "still designing: input came 50 s ago");
    assert!(kiosk::queue(out.path()).is_empty(), "nothing queued yet");
    seconds(&mut app, 15.0);
    assert_eq!(screen(&app), Screen::Attract, "a minute without input: the attract screen");
    let q = kiosk::queue(out.path());
    assert_eq!(q.len(), 1, "the design is in the queue: {q:?}");
    let saved = q[0].design.as_ref().expect("the queued design loads");
    assert_eq!(saved.features, drawn.features, "the visitor's design was queued");
    assert!(q[0].cutters.is_empty(), "no cutter file: the visitor did not ask for one");
    assert_ne!(design(&app).features, drawn.features, "the card no longer shows the visitor's design");
    assert_eq!(app.world().resource::<Guide>().step, None, "no guide over the attract screen");
    start_visitor(&mut app);
    assert!(app.world().resource::<Doc>().undo.is_empty(), "no way back to the last visitor's design by undo");
    // An untouched card is not queued.
    seconds(&mut app, 61.0);
    assert_eq!(screen(&app), Screen::Attract, "on the attract screen");
    assert_eq!(kiosk::queue(out.path()).len(), 1, "an empty card is not queued");
}

#[test]
fn make_my_card_writes_a_ticket_with_the_operators_flavour_and_never_overwrites() {
    let out = tempfile::tempdir().unwrap();
    kiosk::save_settings(out.path(), &Settings { profile: ProfileName::Laser, flavor: Flavor::Laser }).unwrap();
    std::fs::write(out.path().join("001-card.json"), "someone else's").unwrap();
    let Kiosk { mut app, .. } = kiosk_app(out.path(), 3);
    start_visitor(&mut app);
    add(&mut app, across_fold());
    app.world_mut().write_message(KioskCmd::MakeCard);
    app.update();
    assert_eq!(screen(&app), Screen::Ticket, "the ticket is shown: {:?}", state(&app).problem);
    let t = state(&app).ticket.clone().expect("the ticket is kept for its screen");
    assert_eq!(t.number, 2, "ticket 1 has a file already");
    assert_eq!(std::fs::read_to_string(out.path().join("001-card.json")).unwrap(), "someone else's", "not overwritten");
    let svg = std::fs::read_to_string(t.cutter.as_ref().expect("a cutter file")).unwrap();
    assert!(svg.contains(foldlings_export::LASER_CUT), "the operator's laser flavour");
    assert_eq!(
        Design::load(&t.design).unwrap().profile,
        ProfileName::Laser.into(),
        "the design file names the operator's profile"
    );
    // Back to the card, change it, make it again: a new ticket.
    app.world_mut().write_message(KioskCmd::BackToCard);
    app.update();
    add(&mut app, FeatureSpec::Box { from: [90.0, 90.0], to: [120.0, 125.0] });
    app.world_mut().write_message(KioskCmd::MakeCard);
    app.update();
    assert_eq!(screen(&app), Screen::Ticket, "second ticket");
    let t2 = state(&app).ticket.clone().expect("second ticket");
    assert_eq!(t2.number, 3);
    // The visitor leaves: the design already has its ticket, so it is not queued a second time.
    seconds(&mut app, 181.0);
    assert_eq!(screen(&app), Screen::Attract, "on the attract screen");
    assert_eq!(kiosk::queue(out.path()).len(), 3, "two tickets plus the foreign file, no duplicate");
}

#[test]
fn an_unwritable_export_folder_is_a_message_and_the_design_stays() {
    let root = tempfile::tempdir().unwrap();
    let file = root.path().join("a-file-not-a-folder");
    std::fs::write(&file, "x").unwrap();
    let Kiosk { mut app, .. } = kiosk_app(&file, 1);
    start_visitor(&mut app);
    add(&mut app, across_fold());
    app.world_mut().write_message(KioskCmd::MakeCard);
    app.update();
    assert_eq!(screen(&app), Screen::Design, "no ticket");
    let p = state(&app).problem.clone().expect("a message for the visitor");
    assert!(p.contains("could not be saved") && p.contains("still here"), "{p}");
    assert_eq!(design(&app).features.len(), 1, "the design is kept");
    seconds(&mut app, 61.0);
    assert_eq!(screen(&app), Screen::Design, "the idle reset does not throw away what it cannot save");
    assert_eq!(design(&app).features.len(), 1, "the design is kept");
    assert!(state(&app).problem.is_some());
}

/// Stands in for the desktop: a system that quits the app on Escape, Ctrl+Q, Alt+F4 and a
/// window close request, as a careless app or a window manager would.
fn desktop_quits(
    keys: Res<ButtonInput<KeyCode>>,
    mut closed: MessageReader<WindowCloseRequested>,
    mut exit: MessageWriter<AppExit>,
) {
    let ctrl = keys.pressed(KeyCode::ControlLeft);
    let alt = keys.pressed(KeyCode::AltLeft);
    if keys.just_pressed(KeyCode::Escape)
        || (ctrl && keys.just_pressed(KeyCode::KeyQ))
        || (alt && keys.just_pressed(KeyCode::F4))
        || closed.read().count() > 0
    {
        exit.write(AppExit::Success);
    }
}

#[test]
fn only_the_key_chord_opens_the_operator_screen_and_lets_the_kiosk_quit() {
    let out = tempfile::tempdir().unwrap();
    let Kiosk { mut app, .. } = kiosk_app(out.path(), 3);
    app.add_systems(Update, desktop_quits);
    use KeyCode::*;
    let tries: [(&str, &[KeyCode], KeyCode); 7] = [
        ("Escape", &[], Escape),
        ("Ctrl+Q", &[ControlLeft], KeyQ),
        ("Alt+F4", &[AltLeft], F4),
        ("Ctrl+Alt+O", &[ControlLeft, AltLeft], KeyO),
        ("Ctrl+Shift+O", &[ControlLeft, ShiftLeft], KeyO),
        ("Ctrl+Alt+Shift+P", &[ControlLeft, AltLeft, ShiftLeft], KeyP),
        ("O", &[], KeyO),
    ];
    for (name, mods, k) in tries {
        chord(&mut app, mods, k);
        assert_eq!(app.should_exit(), None, "{name} does not quit the kiosk");
        assert_eq!(operator(&app), Operator::Closed, "{name} does not open the operator screen");
    }
    app.world_mut().write_message(WindowCloseRequested { window: W });
    app.update();
    assert_eq!(app.should_exit(), None, "closing the window does not quit the kiosk");
    app.world_mut().write_message(KioskCmd::Quit);
    app.update();
    assert_eq!(app.should_exit(), None, "Quit needs the operator screen");
    chord(&mut app, &[ControlLeft, AltLeft, ShiftLeft], KeyO);
    assert_eq!(operator(&app), Operator::Open, "the chord opens the operator screen");
    chord(&mut app, &[ControlRight, AltRight, ShiftRight], KeyO);
    assert_eq!(operator(&app), Operator::Closed, "and closes it (either side's modifiers)");
    chord(&mut app, &[ControlLeft, AltLeft, ShiftLeft], KeyO);
    app.world_mut().write_message(KioskCmd::Quit);
    app.update();
    assert_eq!(app.should_exit(), Some(AppExit::Success), "the operator's Quit quits");
}

#[test]
fn the_operator_screen_changes_the_profile_re_exports_and_deletes() {
    let out = tempfile::tempdir().unwrap();
    let Kiosk { mut app, .. } = kiosk_app(out.path(), 3);
    start_visitor(&mut app);
    add(&mut app, across_fold());
    app.world_mut().write_message(KioskCmd::MakeCard);
    app.update();
    let laser = Settings { profile: ProfileName::Laser, flavor: Flavor::Laser };
    app.world_mut().write_message(KioskCmd::SetSettings(laser));
    app.update();
    assert_ne!(app.world().resource::<kiosk::Kiosk>().settings, laser, "settings need the operator screen");
    chord(&mut app, &[KeyCode::ControlLeft, KeyCode::AltLeft, KeyCode::ShiftLeft], KeyCode::KeyO);
    app.world_mut().write_message(KioskCmd::SetSettings(laser));
    app.update();
    assert_eq!(kiosk::load_settings(out.path()).0, laser, "saved in kiosk.json");
    let q = kiosk::queue(out.path());
    assert_eq!(q.len(), 1);
    app.world_mut().write_message(KioskCmd::Reexport(q[0].design_path.clone()));
    app.update();
    let q = kiosk::queue(out.path());
    assert_eq!(q[0].cutters.len(), 2, "a second cutter file: {:?} ({:?})", q[0].cutters, state(&app).operator_message);
    assert!(
        q[0].cutters.iter().any(|c| c.to_string_lossy().contains(".laser")),
        "in the new flavour: {:?}",
        q[0].cutters
    );
    app.world_mut().write_message(KioskCmd::Delete(q[0].design_path.clone()));
    app.update();
    assert!(kiosk::queue(out.path()).is_empty(), "deleted: {:?}", state(&app).operator_message);
    // The idle timer waits while the operator works.
    seconds(&mut app, 200.0);
    assert_eq!(screen(&app), Screen::Ticket, "no reset under the operator's hands");
    let idle = *app.world().resource::<Idle>();
    assert!(idle.last_input > 0.0);
}

#[test]
fn the_guide_follows_the_user_through_its_steps_and_is_not_shown_again() {
    let data = tempfile::tempdir().unwrap();
    let mut app = base_app(data.path(), kiosk::blank());
    app.insert_resource(Guide::at_start(data.path(), false));
    app.update();
    let step = |app: &App| app.world().resource::<Guide>().step;
    assert_eq!(step(&app), Some(Step::DrawBox), "first run: the guide is shown");
    add(&mut app, FeatureSpec::Box { from: [20.0, 20.0], to: [60.0, 50.0] });
    assert_eq!(step(&app), Some(Step::DrawBox), "a box away from the fold does not count");
    add(&mut app, across_fold());
    assert_eq!(
        step(&app),
        Some(Step::OpenCard),
        "a box across the fold: next step ({:?})",
        app.world().resource::<LastRefusal>().0
    );
    app.world_mut().write_message(Action::ToggleOpen);
    frames(&mut app, 2);
    assert_eq!(step(&app), Some(Step::Freeform), "closing the card counts as opening and closing it");
    add(&mut app, blob());
    assert_eq!(step(&app), Some(Step::Export), "a freeform shape ({:?})", app.world().resource::<LastRefusal>().0);
    assert!(!guide::seen(data.path()), "not done yet");
    app.world_mut().write_message(Action::ExportSvg);
    frames(&mut app, 2);
    assert_eq!(step(&app), Some(Step::Done), "an export: done");
    assert!(guide::seen(data.path()), "remembered");
    app.world_mut().write_message(GuideCmd::Close);
    app.update();
    assert_eq!(step(&app), None, "closed");
    assert_eq!(Guide::at_start(data.path(), false).step, None, "not shown at the next start");
    assert_eq!(Guide::at_start(data.path(), true).step, None, "the kiosk waits for a visitor...");
}

#[test]
fn a_skipped_guide_stays_away_but_every_kiosk_visitor_gets_it() {
    let data = tempfile::tempdir().unwrap();
    let mut app = base_app(data.path(), kiosk::blank());
    app.insert_resource(Guide::at_start(data.path(), false));
    app.update();
    app.world_mut().write_message(GuideCmd::Skip);
    app.update();
    assert_eq!(app.world().resource::<Guide>().step, None, "skipped");
    assert!(guide::seen(data.path()), "remembered");
    drop(app);
    let mut again = base_app(data.path(), kiosk::blank());
    again.insert_resource(Guide::at_start(data.path(), false));
    frames(&mut again, 2);
    assert_eq!(again.world().resource::<Guide>().step, None, "not shown again after a skip");

    // The kiosk: each visitor, from the first step, through to "Make my card".
    let out = tempfile::tempdir().unwrap();
    let Kiosk { mut app, _data } = kiosk_app(out.path(), 1);
    std::fs::write(guide::flag_path(_data.path()), "skipped").unwrap();
    for visitor in 0..2 {
        start_visitor(&mut app);
        let step = |app: &App| app.world().resource::<Guide>().step;
        assert_eq!(step(&app), Some(Step::DrawBox), "visitor {visitor} gets the guide");
        app.world_mut().write_message(GuideCmd::Skip);
        app.update();
        assert_eq!(step(&app), None, "visitor {visitor} skipped it");
        seconds(&mut app, 61.0);
    }
    start_visitor(&mut app);
    let step = |app: &App| app.world().resource::<Guide>().step;
    add(&mut app, across_fold());
    app.world_mut().write_message(Action::ToggleOpen);
    frames(&mut app, 2);
    add(&mut app, blob());
    assert_eq!(step(&app), Some(Step::Export), "{:?}", app.world().resource::<LastRefusal>().0);
    app.world_mut().write_message(KioskCmd::MakeCard);
    frames(&mut app, 2);
    assert_eq!(step(&app), Some(Step::Done), "Make my card is the kiosk's export");
    assert_eq!(
        std::fs::read_to_string(guide::flag_path(_data.path())).unwrap(),
        "skipped",
        "the kiosk does not touch the flag"
    );
}

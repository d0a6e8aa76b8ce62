//! Headless tests of the app's ECS logic: `MinimalPlugins` + input + transforms + the app's
//! logic plugin, no window or renderer. Input is synthetic: cursor, mouse button, key and touch
//! messages, as winit would send them.

use bevy::input::ButtonState;
use bevy::input::keyboard::{Key, KeyboardInput};
use bevy::input::mouse::MouseButtonInput;
use bevy::input::touch::{TouchInput, TouchPhase};
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy::window::{CursorMoved, WindowEvent};
use foldlings_app::doc::{self, Action, DataDir, Doc, Edit, LastExport, LastRefusal, Notice, Selection};
use foldlings_app::entities::{CardRoot, DrawnOn, EdgeNode, Facing, FeatureNode, Joint, Parts, PlaneNode};
use foldlings_app::input::{Layout, SketchView, pinch_angle};
use foldlings_app::opening::Opening;
use foldlings_app::tools::{Tool, ToolKind};
use foldlings_core::design::{Design, DesignProfile, FeatureSpec, ProfileName};
use foldlings_core::kinematics;
use std::time::Duration;

const W: Entity = Entity::PLACEHOLDER;

/// Kiosk mode and the first-run guide (in this binary: one link of Bevy fewer).
#[path = "app/kiosk.rs"]
mod kiosk;
/// Opening design links.
#[path = "app/share.rs"]
mod share;

fn app_with(design: Design) -> (App, tempfile::TempDir) {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, bevy::input::InputPlugin, TransformPlugin));
    app.insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(16)));
    app.insert_resource(Doc::new(design).expect("test design folds"));
    app.insert_resource(DataDir(dir.path().to_path_buf()));
    app.add_plugins(foldlings_app::logic_plugin);
    app.update();
    (app, dir)
}

fn empty() -> Design {
    Design::new(148.0, 210.0)
}

fn city() -> Design {
    Design::from_json(doc::EXAMPLES[0].1).unwrap()
}

fn screen(app: &App, mm: [f64; 2]) -> Vec2 {
    let view =
        SketchView::of(app.world().resource::<Layout>(), app.world().resource::<Doc>()).expect("sketch is shown");
    view.to_screen(mm)
}

// Winit sends every input both as its own message and, in order, as a `WindowEvent`.
fn cursor(app: &mut App, pos: Vec2) {
    let m = CursorMoved { window: W, position: pos, delta: None };
    app.world_mut().write_message(WindowEvent::CursorMoved(m));
}

fn button(app: &mut App, state: ButtonState) {
    let m = MouseButtonInput { button: MouseButton::Left, state, window: W };
    app.world_mut().write_message(m);
    app.world_mut().write_message(WindowEvent::MouseButtonInput(m));
}

/// A mouse drag between two sheet points, one frame per step.
fn drag_mm(app: &mut App, from: [f64; 2], to: [f64; 2]) {
    let (a, b) = (screen(app, from), screen(app, to));
    cursor(app, a);
    app.update();
    button(app, ButtonState::Pressed);
    app.update();
    for i in 1..=5 {
        cursor(app, a.lerp(b, i as f32 / 5.0));
        app.update();
    }
    button(app, ButtonState::Released);
    app.update();
    app.update();
}

fn key(app: &mut App, code: KeyCode, state: ButtonState) {
    let logical_key = Key::Character(format!("{code:?}").into());
    app.world_mut().write_message(KeyboardInput {
        key_code: code,
        logical_key,
        state,
        text: None,
        repeat: false,
        window: W,
    });
}

fn tap_key(app: &mut App, code: KeyCode) {
    key(app, code, ButtonState::Pressed);
    app.update();
    key(app, code, ButtonState::Released);
    app.update();
}

fn touch(app: &mut App, id: u64, phase: TouchPhase, pos: Vec2) {
    let m = TouchInput { phase, position: pos, window: W, force: None, id };
    app.world_mut().write_message(m);
    app.world_mut().write_message(WindowEvent::TouchInput(m));
}

fn count<C: Component>(app: &mut App) -> usize {
    app.world_mut().query::<&C>().iter(app.world()).count()
}

fn doc(app: &App) -> &Doc {
    app.world().resource::<Doc>()
}

#[test]
fn dragging_a_box_adds_a_feature_its_entities_an_undo_step_and_an_autosave() {
    let (mut app, dir) = app_with(empty());
    assert_eq!(app.world().resource::<Tool>().kind(), ToolKind::Box, "the box tool is the default");
    let solves = doc(&app).solves;
    drag_mm(&mut app, [44.0, 80.0], [104.0, 130.0]);
    let d = doc(&app);
    assert_eq!(d.design.features.len(), 1, "one feature after the drag");
    let FeatureSpec::Box { from, to } = d.design.features[0].clone() else { panic!("a box: {:?}", d.design.features) };
    for (got, want) in [(from[0], 44.0), (from[1], 80.0), (to[0], 104.0), (to[1], 130.0)] {
        assert!((got - want).abs() < 0.5, "box corner {got} ≈ {want} mm");
    }
    assert_eq!(d.solves, solves + 1, "the solver ran once, for the one edit");
    assert_eq!(d.undo.len(), 1, "one undo step");
    let (planes, edges) = (d.model.planes.len(), d.model.graph.edges.len());
    assert_eq!(count::<FeatureNode>(&mut app), 1);
    assert_eq!(count::<PlaneNode>(&mut app), planes, "one entity per plane");
    assert_eq!(count::<EdgeNode>(&mut app), edges, "one entity per edge");
    // The feature's parts are its planes and edges.
    let mut q = app.world_mut().query::<(&FeatureNode, &Parts)>();
    let (_, parts) = q.single(app.world()).expect("the feature owns parts");
    let owned = doc(&app).model.planes.iter().filter(|p| p.feature == Some(0)).count()
        + doc(&app).model.graph.edges.iter().filter(|e| e.tag.owner == Some(0)).count();
    assert_eq!(parts.entities().len(), owned, "planes and edges of feature 0 belong to it");
    // Autosaved atomically, reopened at start.
    let saved = Design::load(&doc::autosave_path(dir.path())).expect("autosave is a design");
    assert_eq!(saved.features.len(), 1, "autosave holds the box");
    assert_eq!(saved.to_json(), doc(&app).design.to_json(), "autosave is the design");
    let (reopened, notice) = Doc::open(None, dir.path()).expect("reopens");
    assert_eq!(reopened.design.to_json(), saved.to_json());
    assert!(notice.is_none());
    // A file given that does not load is an error naming it (the command line prints it).
    let broken = dir.path().join("broken.json");
    std::fs::write(&broken, "{ nope").unwrap();
    let e = Doc::open(Some(&broken), dir.path()).err().expect("a broken file is refused");
    assert!(
        matches!(&e, doc::OpenError::Load(Some(p), foldlings_core::design::DesignError::Syntax(_)) if *p == broken),
        "{e:?}"
    );
    assert!(e.to_string().starts_with(&format!("{}: not a valid design file", broken.display())), "{e}");
}

#[test]
fn a_whole_drag_within_one_slow_frame_keeps_its_order() {
    let (mut app, _dir) = app_with(empty());
    let (a, b) = (screen(&app, [44.0, 80.0]), screen(&app, [104.0, 130.0]));
    cursor(&mut app, Vec2::new(5.0, 5.0));
    cursor(&mut app, a);
    button(&mut app, ButtonState::Pressed);
    cursor(&mut app, a.lerp(b, 0.5));
    cursor(&mut app, b);
    button(&mut app, ButtonState::Released);
    cursor(&mut app, b + Vec2::new(50.0, 50.0));
    app.update();
    app.update();
    let f = &doc(&app).design.features;
    let Some(FeatureSpec::Box { from, to }) = f.first() else { panic!("one box: {f:?}") };
    assert!(
        (from[0] - 44.0).abs() < 0.5 && (from[1] - 80.0).abs() < 0.5,
        "starts where the button went down: {from:?}"
    );
    assert!((to[0] - 104.0).abs() < 0.5 && (to[1] - 130.0).abs() < 0.5, "ends where it came up: {to:?}");
}

#[test]
fn idle_frames_and_pointer_moves_do_not_solve() {
    let (mut app, _dir) = app_with(city());
    let solves = doc(&app).solves;
    for i in 0..10 {
        cursor(&mut app, Vec2::new(100.0 + i as f32, 300.0));
        app.update();
    }
    assert_eq!(doc(&app).solves, solves, "no edit, no solve");
}

#[test]
fn a_refused_box_leaves_the_design_and_says_why() {
    let (mut app, _dir) = app_with(city());
    let before = doc(&app).design.clone();
    let rev = doc(&app).revision;
    // Crosses the card's left edge.
    app.world_mut().write_message(Edit::Add {
        specs: vec![FeatureSpec::Box { from: [-10.0, 50.0], to: [60.0, 150.0] }],
        at: [0.0, 50.0],
        mirror: false,
    });
    app.update();
    assert_eq!(doc(&app).design, before, "refused: design unchanged");
    assert_eq!(doc(&app).revision, rev);
    assert!(doc(&app).undo.is_empty(), "no undo step for a refusal");
    let why = app.world().resource::<LastRefusal>().0.clone().expect("a refusal is reported");
    assert!(why.contains("refused"), "reason shown: {why}");
    let notice = app.world().resource::<Notice>();
    assert!(notice.visible(app.world().resource::<Time>().elapsed_secs()), "shown now");
    assert_eq!(notice.at, Some([0.0, 50.0]), "beside the shape");
    assert!(!notice.shape.is_empty(), "the refused shape is kept for drawing");
}

#[test]
fn undo_and_redo_keep_more_than_200_steps() {
    // Laser limits: the 0.05 mm steps pass through folds 1.95 mm apart, which the hand profile
    // (2 mm) refuses.
    let mut d = empty();
    d.profile = ProfileName::Laser.into();
    let (mut app, _dir) = app_with(d);
    let mut y = 80.0;
    app.world_mut().write_message(Edit::Add {
        specs: vec![FeatureSpec::Box { from: [40.0, y], to: [100.0, 130.0] }],
        at: [40.0, y],
        mirror: false,
    });
    app.update();
    let first = doc(&app).design.clone();
    for _ in 0..250 {
        y = if y > 90.0 { 80.0 } else { y + 0.05 };
        app.world_mut()
            .write_message(Edit::Replace { index: 0, spec: FeatureSpec::Box { from: [40.0, y], to: [100.0, 130.0] } });
        app.update();
    }
    let n = doc(&app).undo.len();
    assert!(n > 200, "more than 200 undo steps kept: {n} ({:?})", app.world().resource::<LastRefusal>().0);
    let last = doc(&app).design.clone();
    for _ in 1..n {
        app.world_mut().write_message(Action::Undo);
        app.update();
    }
    assert_eq!(doc(&app).design, first, "{n} undos go back to the first box");
    for _ in 1..n {
        app.world_mut().write_message(Action::Redo);
        app.update();
    }
    assert_eq!(doc(&app).design, last, "and as many redos forward again");
}

#[test]
fn keyboard_shortcuts_undo_redo_and_switch_tools() {
    let (mut app, _dir) = app_with(empty());
    drag_mm(&mut app, [44.0, 80.0], [104.0, 130.0]);
    assert_eq!(doc(&app).design.features.len(), 1);
    key(&mut app, KeyCode::ControlLeft, ButtonState::Pressed);
    tap_key(&mut app, KeyCode::KeyZ);
    assert_eq!(doc(&app).design.features.len(), 0, "Ctrl+Z undoes");
    key(&mut app, KeyCode::ShiftLeft, ButtonState::Pressed);
    tap_key(&mut app, KeyCode::KeyZ);
    assert_eq!(doc(&app).design.features.len(), 1, "Ctrl+Shift+Z redoes");
    key(&mut app, KeyCode::ShiftLeft, ButtonState::Released);
    key(&mut app, KeyCode::ControlLeft, ButtonState::Released);
    app.update();
    for (k, t) in [
        (KeyCode::KeyP, ToolKind::Polygon),
        (KeyCode::KeyF, ToolKind::Freeform),
        (KeyCode::KeyV, ToolKind::Vfold),
        (KeyCode::KeyB, ToolKind::Box),
    ] {
        tap_key(&mut app, k);
        assert_eq!(app.world().resource::<Tool>().kind(), t, "{k:?} picks {t:?}");
    }
}

#[test]
fn keyboard_shortcuts_for_preview_exports_and_gallery() {
    let (mut app, dir) = app_with(city());
    app.insert_resource(foldlings_app::gallery::Gallery::default());
    let views = app.world().resource::<Layout>().views;
    tap_key(&mut app, KeyCode::Tab);
    let hidden = app.world().resource::<Layout>().views;
    assert_ne!(hidden, views, "Tab hides the preview");
    assert!(app.world().resource::<Layout>().preview().is_none(), "no preview after Tab: {hidden:?}");
    tap_key(&mut app, KeyCode::Tab);
    assert_eq!(app.world().resource::<Layout>().views, views, "a second Tab shows it again");

    key(&mut app, KeyCode::ControlLeft, ButtonState::Pressed);
    tap_key(&mut app, KeyCode::KeyE);
    let svg = app.world().resource::<LastExport>().0.clone().expect("Ctrl+E exports");
    assert_eq!(svg.extension().and_then(|e| e.to_str()), Some("svg"), "Ctrl+E writes the SVG: {svg:?}");
    assert!(svg.starts_with(dir.path()), "into the export folder: {svg:?}");
    assert!(std::fs::read_to_string(&svg).expect("the SVG is on disk").contains("<svg"), "{svg:?} is an SVG");
    key(&mut app, KeyCode::ShiftLeft, ButtonState::Pressed);
    tap_key(&mut app, KeyCode::KeyE);
    let fold = app.world().resource::<LastExport>().0.clone().expect("Ctrl+Shift+E exports");
    assert_eq!(fold.extension().and_then(|e| e.to_str()), Some("fold"), "Ctrl+Shift+E writes the FOLD file: {fold:?}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&fold).expect("the FOLD file is on disk")).expect("FOLD is JSON");
    assert!(v["vertices_coords"].as_array().is_some_and(|a| a.len() > 10), "the FOLD file holds the card's vertices");
    key(&mut app, KeyCode::ShiftLeft, ButtonState::Released);
    key(&mut app, KeyCode::ControlLeft, ButtonState::Released);
    app.update();

    use foldlings_app::mode::Screen;
    let screen = |app: &App| *app.world().resource::<State<Screen>>().get();
    assert_eq!(screen(&app), Screen::Design, "the gallery starts closed here");
    tap_key(&mut app, KeyCode::KeyG);
    assert_eq!(screen(&app), Screen::Gallery, "G opens the gallery");
    assert_eq!(doc(&app).design.features.len(), city().features.len(), "no shortcut changed the design");
}

#[test]
fn tap_selects_and_delete_removes_the_feature_with_its_descendants() {
    let (mut app, _dir) = app_with(city());
    app.world_mut().write_message(Action::Tool(ToolKind::Select));
    app.update();
    // Feature 3 (62,70)-(86,100) sits on feature 0 and holds nothing... tap inside feature 0 but
    // outside its children: near its lower-left corner.
    let p = screen(&app, [56.0, 132.0]);
    cursor(&mut app, p);
    app.update();
    button(&mut app, ButtonState::Pressed);
    app.update();
    button(&mut app, ButtonState::Released);
    app.update();
    assert_eq!(app.world().resource::<Selection>().0, Some(0), "tap selects the big box");
    let gone = doc(&app).with_descendants(0);
    assert!(gone.len() > 1, "feature 0 carries other features: {gone:?}");
    // Feature hierarchy follows the driving folds.
    let mut q = app.world_mut().query::<(&FeatureNode, Option<&DrawnOn>)>();
    let drawn: Vec<(usize, bool)> = q.iter(app.world()).map(|(f, d)| (f.index, d.is_some())).collect();
    for (i, has_parent) in drawn {
        assert_eq!(
            has_parent,
            doc(&app).model.features()[i].parent.is_some(),
            "feature {i}'s DrawnOn matches the model"
        );
    }
    let n = doc(&app).design.features.len();
    tap_key(&mut app, KeyCode::Delete);
    assert_eq!(doc(&app).design.features.len(), n - gone.len(), "deleted with descendants");
    assert_eq!(count::<FeatureNode>(&mut app), n - gone.len(), "entities follow");
    assert_eq!(app.world().resource::<Selection>().0, None);
}

#[test]
fn joints_fold_the_planes_like_the_core_kinematics() {
    let (mut app, _dir) = app_with(city());
    for theta in [90.0f32, 45.0, 150.0] {
        app.world_mut().resource_mut::<Opening>().set(theta, true);
        app.update();
        let pose = kinematics::pose(&doc(&app).model, f64::from(theta));
        let model = doc(&app).model.clone();
        let mut q = app.world_mut().query::<(&PlaneNode, &GlobalTransform, &Facing)>();
        let mut n = 0;
        for (p, gt, facing) in q.iter(app.world()) {
            let pl = &model.planes[p.index];
            let flat = pose.lift(pl.interior).as_vec3();
            let got = gt.transform_point(flat);
            let want = pose.world(p.index, pl.interior).as_vec3();
            assert!(got.distance(want) < 0.05, "θ {theta}: plane {} at {got} vs core {want}", p.index);
            if !pl.hole {
                assert_eq!(facing.0, pl.orientation, "plane {} orientation propagated", p.index);
            }
            n += 1;
        }
        assert_eq!(n, model.planes.len());
    }
    // The hierarchy is the plane tree: plane → its joint → the parent plane.
    let model = doc(&app).model.clone();
    let mut q = app.world_mut().query::<(Entity, &PlaneNode)>();
    let by_index: std::collections::HashMap<usize, Entity> = q.iter(app.world()).map(|(e, p)| (p.index, e)).collect();
    for &p in &model.order {
        let Some(parent) = model.planes[p].parent else { continue };
        if p == model.base {
            continue;
        }
        let e = by_index[&p];
        let joint = app.world().get::<ChildOf>(e).expect("a plane has a parent entity").parent();
        assert!(app.world().get::<Joint>(joint).is_some(), "plane {p} hangs from a joint");
        let up = app.world().get::<ChildOf>(joint).expect("a joint has a parent").parent();
        assert_eq!(up, by_index[&parent], "plane {p}'s joint belongs to its parent plane {parent}");
    }
    // Every non-base paper plane hangs from a joint.
    let joints = count::<Joint>(&mut app);
    assert_eq!(joints, doc(&app).model.paper().count() - 1, "one joint per paper plane except the base");
    assert_eq!(count::<CardRoot>(&mut app), 1);
}

#[test]
fn space_opens_and_closes_smoothly_and_arrows_turn() {
    let (mut app, _dir) = app_with(city());
    assert_eq!(app.world().resource::<Opening>().angle, 90.0);
    tap_key(&mut app, KeyCode::Space);
    let a = app.world().resource::<Opening>().angle;
    assert!(a < 90.0 && a > 0.0, "animating, not jumping: {a}");
    for _ in 0..120 {
        app.update();
    }
    assert_eq!(app.world().resource::<Opening>().angle, 0.0, "closed after two seconds");
    tap_key(&mut app, KeyCode::Space);
    for _ in 0..120 {
        app.update();
    }
    assert_eq!(app.world().resource::<Opening>().angle, 90.0, "open again");
    key(&mut app, KeyCode::ArrowUp, ButtonState::Pressed);
    for _ in 0..10 {
        app.update();
    }
    key(&mut app, KeyCode::ArrowUp, ButtonState::Released);
    app.update();
    assert!(app.world().resource::<Opening>().target > 95.0, "up arrow opens further");
}

#[test]
fn two_finger_pinch_sets_the_angle_and_cancels_the_drawing() {
    let (mut app, _dir) = app_with(empty());
    let a = screen(&app, [40.0, 80.0]);
    // One finger starts a box...
    touch(&mut app, 1, TouchPhase::Started, a);
    app.update();
    touch(&mut app, 1, TouchPhase::Moved, a + Vec2::new(30.0, 30.0));
    app.update();
    // ...a second finger makes it a pinch.
    let b = a + Vec2::new(100.0, 0.0);
    touch(&mut app, 2, TouchPhase::Started, b);
    app.update();
    let d0 = (a + Vec2::new(30.0, 30.0)).distance(b);
    let got = app.world().resource::<Opening>().angle;
    assert!((got - pinch_angle(d0)).abs() < 0.01, "angle {got} from distance {d0}");
    let far = b + Vec2::new(200.0, 0.0);
    touch(&mut app, 2, TouchPhase::Moved, far);
    app.update();
    let d1 = (a + Vec2::new(30.0, 30.0)).distance(far);
    let got1 = app.world().resource::<Opening>().angle;
    assert!((got1 - pinch_angle(d1)).abs() < 0.01 && got1 > got + 10.0, "spreading opens: {got} → {got1}");
    touch(&mut app, 1, TouchPhase::Ended, a + Vec2::new(60.0, 90.0));
    touch(&mut app, 2, TouchPhase::Ended, far);
    app.update();
    app.update();
    assert!(doc(&app).design.features.is_empty(), "the pinch drew no box");
    // A single finger afterwards draws again.
    let (p, q) = (screen(&app, [44.0, 80.0]), screen(&app, [104.0, 130.0]));
    touch(&mut app, 3, TouchPhase::Started, p);
    app.update();
    touch(&mut app, 3, TouchPhase::Moved, q);
    app.update();
    touch(&mut app, 3, TouchPhase::Ended, q);
    app.update();
    assert_eq!(doc(&app).design.features.len(), 1, "a one-finger drag draws a box");
}

#[test]
fn mirror_adds_both_halves_in_one_undo_step_and_exports_name_the_file() {
    let (mut app, dir) = app_with(empty());
    app.world_mut().write_message(Action::ToggleMirror);
    app.update();
    drag_mm(&mut app, [20.0, 80.0], [50.0, 130.0]);
    let d = doc(&app);
    assert_eq!(d.design.features.len(), 1, "one feature...");
    assert!(d.design.options(0).mirror, "...kept mirrored by the core");
    assert_eq!(d.model.features().len(), 2, "the box and its twin are solved");
    assert_eq!(d.solved_of(0).len(), 2);
    assert_eq!(d.undo.len(), 1, "one step");
    assert_eq!(count::<FeatureNode>(&mut app), 2, "an entity for the twin too");
    // Tapping the twin selects the mirrored feature.
    app.world_mut().write_message(Action::Tool(ToolKind::Select));
    app.update();
    click_mm(&mut app, [148.0 - 35.0, 100.0]);
    assert_eq!(app.world().resource::<Selection>().0, Some(0), "the twin belongs to feature 0");
    app.world_mut().write_message(Action::ExportSvg);
    app.update();
    let p = app.world().resource::<LastExport>().0.clone().expect("exported");
    assert!(p.starts_with(dir.path()) && p.extension().is_some_and(|e| e == "svg"), "{}", p.display());
    let svg = std::fs::read_to_string(&p).unwrap();
    assert!(svg.contains("<svg"), "an SVG file");
    assert!(app.world().resource::<Notice>().text.contains("card.svg"), "file name shown");
}

#[test]
fn export_dxf_writes_the_cutter_file_with_folds_as_the_designs_profile_makes_them() {
    use foldlings_export::Flavor;
    for (profile, flavor) in [
        (ProfileName::Hand, Flavor::Print),
        (ProfileName::Laser, Flavor::Laser),
        (ProfileName::Plotter, Flavor::Plotter),
    ] {
        let mut d = city();
        d.profile = profile.into();
        let (mut app, dir) = app_with(d);
        app.world_mut().write_message(Action::ExportDxf);
        app.update();
        let p = app.world().resource::<LastExport>().0.clone().expect("exported");
        assert!(p.starts_with(dir.path()) && p.extension().is_some_and(|e| e == "dxf"), "{profile}: {}", p.display());
        let text = std::fs::read_to_string(&p).unwrap();
        let want = foldlings_export::dxf::dxf(&app.world().resource::<Doc>().model, flavor);
        assert!(
            text == want && text.contains("AC1009"),
            "{profile}: the R12 DXF `export --dxf --svg-flavor {}` writes",
            flavor.name()
        );
        assert!(app.world().resource::<Notice>().text.contains(".dxf"), "{profile}: file name shown");
    }
}

#[test]
fn gallery_new_open_rename_duplicate_delete_and_autosave_to_the_gallery_file() {
    use foldlings_app::gallery;
    let (mut app, dir) = app_with(city());
    let entries = gallery::list(dir.path());
    assert!(entries.iter().any(|e| e.path.is_none() && e.name == "Little city"), "built-in examples listed");
    assert!(entries.iter().all(|e| e.design.is_ok() && !e.thumb.is_empty()), "every example has a thumbnail");
    let (p, d) = gallery::new_design(dir.path()).expect("new design");
    app.world_mut().write_message(Edit::Open { design: d, file: Some(p.clone()) });
    app.update();
    assert!(doc(&app).design.features.is_empty(), "the new card is empty");
    assert_eq!(doc(&app).file.as_ref(), Some(&p));
    assert!(doc(&app).undo.is_empty(), "a new design starts its own history");
    drag_mm(&mut app, [44.0, 80.0], [104.0, 130.0]);
    assert_eq!(Design::load(&p).unwrap().features.len(), 1, "edits autosave to the gallery file");
    // Reopened at start with its gallery file.
    let (again, _) = Doc::open(None, dir.path()).unwrap();
    assert_eq!(again.file.as_ref(), Some(&p));
    gallery::rename(&p, "My tower").unwrap();
    let copy = gallery::duplicate(dir.path(), &p).unwrap();
    let names: Vec<String> =
        gallery::list(dir.path()).into_iter().filter(|e| e.path.is_some()).map(|e| e.name).collect();
    assert_eq!(names.len(), 2, "{names:?}");
    assert!(names.contains(&"My tower".to_string()) && names.contains(&"My tower copy".to_string()), "{names:?}");
    gallery::delete(&copy).unwrap();
    assert_eq!(gallery::list(dir.path()).iter().filter(|e| e.path.is_some()).count(), 1);
    let e = gallery::delete(&copy).unwrap_err();
    assert!(matches!(&e, gallery::GalleryError::Delete(p, _) if *p == copy), "{e:?}");
    assert!(e.to_string().contains("cannot delete"), "a clear message, no panic");
    std::fs::write(gallery::designs_dir(dir.path()).join("broken.json"), "{ not json").unwrap();
    let broken = gallery::list(dir.path()).into_iter().find(|e| e.name == "broken").expect("listed");
    assert!(broken.design.is_err(), "a broken file is shown as broken, not a crash");
}

fn click_mm(app: &mut App, p: [f64; 2]) {
    let s = screen(app, p);
    cursor(app, s);
    button(app, ButtonState::Pressed);
    app.update();
    button(app, ButtonState::Released);
    app.update();
}

#[test]
fn polygon_taps_and_vfold_cut_then_point_become_features() {
    let (mut app, _dir) = app_with(empty());
    tap_key(&mut app, KeyCode::KeyP);
    for p in [[30.0, 80.0], [60.0, 80.0], [60.0, 130.0], [30.0, 130.0]] {
        click_mm(&mut app, p);
    }
    assert!(doc(&app).design.features.is_empty(), "not closed yet");
    match app.world().resource::<Tool>() {
        Tool::Polygon(t) => assert_eq!(t.points.len(), 4, "four vertices placed"),
        t => panic!("polygon tool expected, got {t:?}"),
    }
    click_mm(&mut app, [30.5, 80.5]);
    let f = &doc(&app).design.features;
    assert!(
        matches!(f.as_slice(), [FeatureSpec::Polygon { points }] if points.len() == 4),
        "closed by tapping the first point: {f:?}"
    );
    tap_key(&mut app, KeyCode::KeyV);
    drag_mm(&mut app, [90.0, 70.0], [90.0, 140.0]);
    assert_eq!(doc(&app).design.features.len(), 1, "the cut alone adds nothing");
    click_mm(&mut app, [120.0, 105.0]);
    let f = &doc(&app).design.features;
    assert!(
        matches!(f.last(), Some(FeatureSpec::Vfold { .. })),
        "cut then point: a V-fold, or refused with a reason: {f:?} {:?}",
        app.world().resource::<LastRefusal>().0
    );
    assert_eq!(count::<FeatureNode>(&mut app), 2);
}

#[test]
fn dragging_a_selected_leaf_box_by_its_top_fold_moves_that_fold_in_one_undo_step() {
    let (mut app, _dir) = app_with(empty());
    drag_mm(&mut app, [44.0, 80.0], [104.0, 130.0]);
    tap_key(&mut app, KeyCode::KeyS);
    click_mm(&mut app, [70.0, 110.0]);
    assert_eq!(app.world().resource::<Selection>().0, Some(0));
    let undo = doc(&app).undo.len();
    drag_mm(&mut app, [70.0, 80.5], [70.0, 70.0]);
    let f = &doc(&app).design.features;
    let Some(FeatureSpec::Box { from, to }) = f.first() else { panic!("{f:?}") };
    assert!((from[1] - 69.5).abs() < 0.6, "the top fold moved up about 10 mm: {from:?}");
    assert!((to[1] - 130.0).abs() < 0.01, "the bottom stayed: {to:?}");
    assert_eq!(doc(&app).undo.len(), undo + 1, "one step for the drag");
}

#[test]
fn dragging_a_polygons_bottom_fold_stores_it_and_the_solved_fold_follows() {
    let mut d = empty();
    d.features.push(FeatureSpec::Polygon { points: vec![[40., 60.], [100., 60.], [110., 150.], [30., 150.]] });
    let (mut app, _dir) = app_with(d);
    let bottom = |app: &App| {
        let m = &doc(app).model;
        let f = &m.features()[0];
        f.folds
            .iter()
            .map(|&k| &m.sketch.folds[k])
            .find(|fl| fl.role == foldlings_core::sketch::FoldRole::Bottom)
            .map(|fl| fl.line.p0.y)
            .expect("a bottom fold")
    };
    let before = bottom(&app);
    tap_key(&mut app, KeyCode::KeyS);
    click_mm(&mut app, [70.0, 110.0]);
    assert_eq!(app.world().resource::<Selection>().0, Some(0), "the polygon is selected");
    let undo = doc(&app).undo.len();
    drag_mm(&mut app, [70.0, before - 0.5], [70.0, before - 10.5]);
    let after = bottom(&app);
    assert!(
        (after - (before - 10.0)).abs() < 0.6,
        "the bottom fold moved up about 10 mm: {before} -> {after} ({:?})",
        app.world().resource::<LastRefusal>().0
    );
    let o = doc(&app).design.options(0);
    assert!(
        o.bottom_fold.is_some_and(|y| (y - after).abs() < 1e-6) && o.top_fold.is_none(),
        "stored in the design as bottom_fold: {o:?}"
    );
    assert!(
        matches!(&doc(&app).design.features[0], FeatureSpec::Polygon { points } if points[0] == [40., 60.]),
        "the outline stays"
    );
    assert_eq!(doc(&app).undo.len(), undo + 1, "one undo step for the drag");
}

#[test]
fn a_box_drawn_sloppily_where_the_solver_refuses_it_is_nudged_into_place() {
    let mut d = empty();
    d.features.push(FeatureSpec::Box { from: [20., 60.], to: [50., 150.] });
    let (mut app, _dir) = app_with(d);
    // 0.5 mm right of box 0's cut: the solver refuses that as drawn (closer than 1 mm).
    drag_mm(&mut app, [50.5, 70.0], [80.0, 140.0]);
    let f = &doc(&app).design.features;
    let Some(FeatureSpec::Box { from, .. }) = f.get(1) else {
        panic!("the box is kept, nudged: {f:?} {:?}", app.world().resource::<LastRefusal>().0)
    };
    assert!((from[0] - 50.0).abs() < 1e-6, "moved 0.5 mm left, onto box 0's cut: {from:?}");
    let n = app.world().resource::<Notice>();
    assert!(n.text.contains("moved 0.50 mm"), "the notice says how far it moved: {}", n.text);
}

#[test]
fn a_box_drawn_too_close_for_the_profile_is_nudged_and_says_so() {
    let mut d = empty();
    d.features.push(FeatureSpec::Box { from: [20., 60.], to: [50., 150.] });
    let (mut app, _dir) = app_with(d);
    // 1.5 mm right of box 0: the solver would take it, the hand profile (2 mm) does not.
    drag_mm(&mut app, [51.5, 70.0], [80.0, 140.0]);
    let f = &doc(&app).design.features;
    let Some(FeatureSpec::Box { from, .. }) = f.get(1) else {
        panic!("the box is kept, nudged: {f:?} {:?}", app.world().resource::<LastRefusal>().0)
    };
    assert!(from[0] >= 52.0 - 0.05 && from[0] <= 53.0, "nudged right to about 2 mm from box 0: {from:?}");
    let n = app.world().resource::<Notice>();
    assert!(n.text.contains("moved") && n.text.contains("hand"), "the notice says it moved and why: {}", n.text);
    // On a laser profile the same stroke stays where it was drawn.
    let mut d = empty();
    d.features.push(FeatureSpec::Box { from: [20., 60.], to: [50., 150.] });
    d.profile = ProfileName::Laser.into();
    let (mut app, _dir) = app_with(d);
    drag_mm(&mut app, [51.5, 70.0], [80.0, 140.0]);
    let f = &doc(&app).design.features;
    assert!(
        matches!(f.get(1), Some(FeatureSpec::Box { from, .. }) if (from[0] - 51.5).abs() < 0.2),
        "laser cuts 1.5 mm apart: {f:?}"
    );
}

#[test]
fn resizing_the_card_keeps_features_about_the_fold_and_a_refused_size_changes_nothing() {
    let mut d = empty();
    d.features.push(FeatureSpec::Box { from: [44., 80.], to: [104., 130.] });
    let (mut app, _dir) = app_with(d);
    let undo = doc(&app).undo.len();
    app.world_mut().write_message(Edit::Resize { width: 210.0, height: 297.0 });
    app.update();
    let d = &doc(&app).design;
    assert_eq!((d.card.width, d.card.height), (210.0, 297.0), "resized: {:?}", app.world().resource::<LastRefusal>().0);
    let Some(FeatureSpec::Box { from, to }) = d.features.first() else { panic!("{:?}", d.features) };
    assert!(
        (from[0] - 75.0).abs() < 1e-9 && (from[1] - 123.5).abs() < 1e-9 && (to[1] - 173.5).abs() < 1e-9,
        "moved by half the change: {from:?} {to:?}"
    );
    assert_eq!(doc(&app).undo.len(), undo + 1, "one undo step");
    let before = doc(&app).design.clone();
    app.world_mut().write_message(Edit::Resize { width: 60.0, height: 297.0 });
    app.update();
    assert_eq!(doc(&app).design, before, "a card too narrow for the box is refused");
    let why = app.world().resource::<LastRefusal>().0.clone().unwrap_or_default();
    assert!(why.contains("cannot resize") && why.contains("feature 0"), "names the feature: {why}");
    app.world_mut().write_message(Edit::Resize { width: f64::NAN, height: 297.0 });
    app.update();
    assert_eq!(doc(&app).design, before, "not a number: nothing changes");
}

#[test]
fn choosing_a_profile_is_stored_in_the_design() {
    let (mut app, _dir) = app_with(empty());
    app.world_mut().write_message(Edit::SetProfile(ProfileName::Laser));
    app.update();
    assert_eq!(doc(&app).design.profile, DesignProfile::Known(ProfileName::Laser), "stored in the design");
    assert_eq!(doc(&app).undo.len(), 1, "one undo step");
    app.world_mut().write_message(Edit::SetProfile(ProfileName::Hand));
    app.update();
    assert_eq!(doc(&app).design.profile, DesignProfile::default(), "back to the default");
    assert!(!doc(&app).design.to_json().contains("profile"), "which is not written");
}

#[test]
fn trackpad_pinch_and_zoom_buttons_zoom_the_preview_and_a_trackpad_pinch_zooms_the_sketch() {
    use bevy::input::gestures::PinchGesture;
    use foldlings_app::input::Orbit;
    let (mut app, _dir) = app_with(empty());
    let d0 = app.world().resource::<Orbit>().distance;
    cursor(&mut app, Vec2::new(1000.0, 400.0));
    app.update();
    app.world_mut().write_message(PinchGesture(0.25));
    app.update();
    let d1 = app.world().resource::<Orbit>().distance;
    assert!((d1 - d0 / 1.25).abs() < 1e-3, "a pinch out over the preview comes 1.25x closer: {d0} -> {d1}");
    app.world_mut().write_message(Action::ZoomPreview(0.8));
    app.update();
    let d2 = app.world().resource::<Orbit>().distance;
    assert!((d2 - d1 / 0.8).abs() < 1e-3, "the minus button steps back: {d1} -> {d2}");
    app.world_mut().write_message(Action::ZoomPreview(f32::NAN));
    app.update();
    assert_eq!(app.world().resource::<Orbit>().distance, d2, "a bad factor changes nothing");
    assert_eq!(app.world().resource::<Opening>().target, 90.0, "zooming leaves the opening angle");
    let p = screen(&app, [40.0, 60.0]);
    cursor(&mut app, p);
    app.update();
    app.world_mut().write_message(PinchGesture(0.5));
    app.update();
    let layout = *app.world().resource::<Layout>();
    assert!((layout.zoom - 1.5).abs() < 1e-3, "over the sketch the pinch zooms the sketch: {}", layout.zoom);
}

#[test]
fn wheel_over_the_sketch_zooms_about_the_cursor_and_wheel_over_the_preview_turns_the_card() {
    use bevy::input::mouse::{MouseScrollUnit, MouseWheel};
    let (mut app, _dir) = app_with(empty());
    let wheel = |app: &mut App, y: f32| {
        let m = MouseWheel { unit: MouseScrollUnit::Line, x: 0.0, y, window: W, phase: TouchPhase::Moved };
        app.world_mut().write_message(WindowEvent::MouseWheel(m));
        app.update();
    };
    let p = screen(&app, [40.0, 60.0]);
    cursor(&mut app, p);
    for _ in 0..5 {
        wheel(&mut app, 1.0);
    }
    let layout = *app.world().resource::<Layout>();
    assert!(layout.zoom > 1.9, "zoomed in: {}", layout.zoom);
    let back = SketchView::of(&layout, doc(&app)).unwrap().to_sheet(p);
    assert!(
        (back[0] - 40.0).abs() < 0.05 && (back[1] - 60.0).abs() < 0.05,
        "the point under the cursor stays: {back:?}"
    );
    drag_mm(&mut app, [44.0, 80.0], [104.0, 130.0]);
    let f = &doc(&app).design.features;
    assert!(
        matches!(f.as_slice(), [FeatureSpec::Box { from, to }] if (from[0] - 44.0).abs() < 0.2 && (to[1] - 130.0).abs() < 0.2),
        "drawn in sheet mm while zoomed: {f:?}"
    );
    tap_key(&mut app, KeyCode::Home);
    assert_eq!(app.world().resource::<Layout>().zoom, 1.0, "Home fits the card again");
    // Over the preview (right half) the wheel closes the card by 5° a line.
    cursor(&mut app, Vec2::new(1000.0, 400.0));
    wheel(&mut app, -2.0);
    assert_eq!(app.world().resource::<Opening>().target, 80.0);
}

/// A freehand stroke through the pointer: down at the first sample, one frame per move, up at
/// the last.
fn stroke_mm(app: &mut App, points: &[[f64; 2]]) {
    let Some((first, rest)) = points.split_first() else { return };
    let p = screen(app, *first);
    cursor(app, p);
    app.update();
    button(app, ButtonState::Pressed);
    app.update();
    for q in rest {
        let p = screen(app, *q);
        cursor(app, p);
        app.update();
    }
    button(app, ButtonState::Released);
    app.update();
    app.update();
}

/// The ellipse: 20 × 30 mm across the card's fold at (74, 105), `n` samples, each off the
/// outline by up to `tremor` mm in a random direction.
fn trembling_ellipse(rng: &mut foldlings_core::testing::Rng, n: usize, tremor: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            let (r, turn) = (tremor * rng.unit(), rng.range(0.0, std::f64::consts::TAU));
            [74.0 + 10.0 * a.cos() + r * turn.cos(), 105.0 + 15.0 * a.sin() + r * turn.sin()]
        })
        .collect()
}

#[test]
fn a_trembling_ellipse_drawn_with_the_freeform_tool_is_accepted_with_hinges_that_hold() {
    use foldlings_core::sketch::FoldRole;
    let mut rng = foldlings_core::testing::Rng::new(14);
    for n in [60, 85, 110, 130, 150] {
        let (mut app, _dir) = app_with(empty());
        app.world_mut().write_message(Action::Tool(ToolKind::Freeform));
        app.update();
        let points = trembling_ellipse(&mut rng, n, 0.3);
        stroke_mm(&mut app, &points);
        let why = app.world().resource::<LastRefusal>().0.clone();
        assert!(why.is_none(), "{n} samples: accepted, not refused: {why:?}");
        let d = doc(&app);
        assert!(
            matches!(d.design.features.as_slice(), [FeatureSpec::Freeform { .. }]),
            "{n} samples: one freeform feature from the stroke: {:?}",
            d.design.features.len()
        );
        let f = &d.model.features()[0];
        let folds = &d.model.sketch.folds;
        let length =
            |role: FoldRole| f.folds.iter().map(|&k| &folds[k]).find(|x| x.role == role).map(|x| x.line.length());
        let (top, bottom) = (length(FoldRole::Top), length(FoldRole::Bottom));
        assert!(top.is_some_and(|l| l >= 5.0), "{n} samples: the top fold is at least 5 mm long: {top:?}");
        assert!(bottom.is_some_and(|l| l >= 5.0), "{n} samples: the bottom fold is at least 5 mm long: {bottom:?}");
    }
}

/// A hole in the backdrop (x 20..40, y 20..40) and, drawn with the Freeform tool, a round
/// stroke whose left side comes about 0.7 mm from the hole's right cut: refused. Returns the
/// app, its data folder and the design (the hole alone, unchanged by the refusal).
fn stroke_refused_beside_a_hole() -> (App, tempfile::TempDir, Design) {
    let mut d = empty();
    d.features.push(FeatureSpec::Box { from: [20.0, 20.0], to: [40.0, 40.0] });
    let (mut app, dir) = app_with(d.clone());
    app.world_mut().write_message(Action::Tool(ToolKind::Freeform));
    app.update();
    let circle: Vec<[f64; 2]> = (0..=60)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 60.0;
            [48.7 - 8.0 * a.cos(), 30.0 + 8.0 * a.sin()]
        })
        .collect();
    stroke_mm(&mut app, &circle);
    assert_eq!(doc(&app).design, d, "refused: the design is unchanged");
    (app, dir, d)
}

#[test]
fn a_refused_stroke_rings_the_places_of_the_refusal_on_the_sketch_in_plain_words() {
    let (mut app, _dir, d) = stroke_refused_beside_a_hole();
    let full = app.world().resource::<LastRefusal>().0.clone().unwrap_or_default();
    assert!(full.contains("feature 1 (freeform) refused: a cut of feature 1 comes"), "the refusal in full: {full}");
    let notice = app.world().resource::<Notice>().clone();
    assert!(notice.visible(app.world().resource::<Time>().elapsed_secs()), "shown now: {notice:?}");
    assert!(
        notice.text.starts_with("these two cuts are 0.") && notice.text.ends_with("mm apart; paper needs 1 mm"),
        "plain words: {:?}",
        notice.text
    );
    assert!(!notice.text.contains("feature"), "no internal numbers: {:?}", notice.text);
    // The places are the solver's: the refused design solved again gives the same spots.
    let mut refused = d.clone();
    refused.features.push(FeatureSpec::Freeform { points: notice.shape.clone() });
    let r = foldlings_core::Model::solve(&refused).expect_err("the refused shape is refused");
    let want: Vec<[f64; 2]> = r.at.iter().map(|p| [p.x, p.y]).collect();
    assert_eq!(notice.places, want, "the notice's places are the refusal's");
    assert_eq!(notice.places.len(), 2, "both places of the clearance refusal: {:?}", notice.places);
    let [p, q] = [notice.places[0], notice.places[1]];
    assert!((q[0] - 40.0).abs() < 1e-6 && (20.0..=40.0).contains(&q[1]), "one on the hole's right cut: {q:?}");
    let gap = (p[0] - q[0]).hypot(p[1] - q[1]);
    assert!(gap > 0.3 && gap < 1.0 && p[0] > 40.0, "the other on the stroke, the gap away: {p:?} ({gap:.3} mm)");
    // Marked on the sketch: a ring a tap wide round each place.
    let view = SketchView::of(app.world().resource::<Layout>(), doc(&app)).expect("sketch is shown");
    let rings = foldlings_app::sketch::refusal_rings(&notice.places, &view);
    assert_eq!(rings.len(), 2, "one ring a place: {rings:?}");
    for ((centre, radius), place) in rings.iter().zip(&notice.places) {
        // The sketch's world is sheet mm, y up, the card's centre at the origin.
        let at = [f64::from(centre.x + view.card.x / 2.0), f64::from(view.card.y / 2.0 - centre.y)];
        assert!(
            (at[0] - place[0]).abs() < 1e-3 && (at[1] - place[1]).abs() < 1e-3,
            "the ring is centred on the place: {at:?} {place:?}"
        );
        let px = radius / view.mm_per_px;
        assert!((px - foldlings_app::input::TAP_PX / 2.0).abs() < 1e-3, "as wide as a tap on screen: {px} px");
    }
    // Cleared with the refusal: an accepted edit takes the rings away.
    app.world_mut().write_message(Action::Tool(ToolKind::Box));
    app.update();
    drag_mm(&mut app, [44.0, 80.0], [104.0, 130.0]);
    assert_eq!(
        doc(&app).design.features.len(),
        2,
        "the box is accepted: {:?}",
        app.world().resource::<LastRefusal>().0
    );
    let notice = app.world().resource::<Notice>();
    assert!(notice.places.is_empty() && notice.shape.is_empty(), "no rings once the design changed: {notice:?}");
}

#[test]
fn a_stroke_refused_for_a_spot_offers_the_smallest_move_that_folds_in_one_tap() {
    let (mut app, _dir, _) = stroke_refused_beside_a_hole();
    let notice = app.world().resource::<Notice>().clone();
    let fix = notice.fix.clone().expect("a fix is offered beside the refusal");
    assert!(fix.label.starts_with("move it ") && fix.label.ends_with(" mm"), "the fix in words: {}", fix.label);
    let Edit::Add { specs, .. } = &fix.edit else { panic!("the fix adds the moved shape: {:?}", fix.edit) };
    let FeatureSpec::Freeform { points } = &specs[0] else { panic!("the moved stroke: {specs:?}") };
    let dx = points[0][0] - notice.shape[0][0];
    // Clear of the hole by the hand profile's 2 mm between cuts: about 1.3 mm right.
    assert!(dx > 1.0 && dx <= 3.0 + 1e-9, "moved right, away from the hole, within the nudges' reach: {dx}");
    // The tap: the fix's edit is accepted as one undo step.
    let undo = doc(&app).undo.len();
    app.world_mut().write_message(fix.edit.clone());
    app.update();
    assert_eq!(
        doc(&app).design.features.len(),
        2,
        "the moved stroke is accepted: {:?}",
        app.world().resource::<LastRefusal>().0
    );
    assert_eq!(doc(&app).undo.len(), undo + 1, "one undo step");
    let m = foldlings_core::Model::solve(&doc(&app).design).expect("the fixed design folds");
    for theta in foldlings_core::model::CHECK_ANGLES {
        let v = foldlings_core::check::invariants(&m, theta);
        assert!(v.is_empty(), "the fixed design passes the invariants at {theta}°: {v:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// Editing in place: live drags (issue 15). Each checks the design, its solve and the 3D preview
// during the drag, one frame per pointer move, not only after release.
// ---------------------------------------------------------------------------------------------

/// The 3D preview shows the design as solved now: one plane entity per plane of the current
/// model, each where the core's kinematics puts it at the opening angle.
fn preview_matches(app: &mut App, what: &str) {
    let theta = f64::from(app.world().resource::<Opening>().angle);
    let model = doc(app).model.clone();
    let pose = kinematics::pose(&model, theta);
    let mut q = app.world_mut().query::<(&PlaneNode, &GlobalTransform)>();
    let mut n = 0;
    for (p, gt) in q.iter(app.world()) {
        let pl = &model.planes[p.index];
        let got = gt.transform_point(pose.lift(pl.interior).as_vec3());
        let want = pose.world(p.index, pl.interior).as_vec3();
        assert!(got.distance(want) < 0.05, "{what}: plane {} at {got} vs core {want}", p.index);
        n += 1;
    }
    assert_eq!(n, model.planes.len(), "{what}: the preview shows the current model's planes");
}

/// The design shown folds cleanly (`check::invariants` at the check angles).
fn invariants_hold(app: &App, what: &str) {
    let m = &doc(app).model;
    for theta in foldlings_core::model::CHECK_ANGLES {
        let v = foldlings_core::check::invariants(m, theta);
        assert!(v.is_empty(), "{what} at {theta}°: {v:?}");
    }
}

/// A mouse drag through sheet points, one frame per point after the press; `during(app, k)`
/// runs after the frame of point `k` (1..), before the release.
fn drag_path(app: &mut App, path: &[[f64; 2]], mut during: impl FnMut(&mut App, usize)) {
    let a = screen(app, path[0]);
    cursor(app, a);
    app.update();
    button(app, ButtonState::Pressed);
    app.update();
    for (k, p) in path.iter().enumerate().skip(1) {
        let s = screen(app, *p);
        cursor(app, s);
        app.update();
        during(app, k);
    }
    button(app, ButtonState::Released);
    app.update();
    app.update();
}

fn the_box(app: &App, i: usize) -> ([f64; 2], [f64; 2]) {
    match &doc(app).design.features[i] {
        FeatureSpec::Box { from, to } => (*from, *to),
        f => panic!("feature {i} is a box: {f:?}"),
    }
}

fn select(app: &mut App, at: [f64; 2], index: usize) {
    tap_key(app, KeyCode::KeyS);
    click_mm(app, at);
    assert_eq!(app.world().resource::<Selection>().0, Some(index), "feature {index} selected by a tap at {at:?}");
}

/// The pointer's sheet position after the round trip through screen pixels (0.01 mm).
fn mm_step(app: &App, p: [f64; 2]) -> [f64; 2] {
    let view =
        SketchView::of(app.world().resource::<Layout>(), app.world().resource::<Doc>()).expect("sketch is shown");
    view.to_sheet(view.to_screen(p))
}

#[test]
fn a_box_fold_follows_the_pointer_every_frame_and_the_release_is_one_undo_step() {
    let mut d = empty();
    d.features.push(FeatureSpec::Box { from: [44., 80.], to: [104., 130.] });
    let (mut app, _dir) = app_with(d);
    select(&mut app, [70., 110.], 0);
    let (undo, solves) = (doc(&app).undo.len(), doc(&app).solves);
    let path: Vec<[f64; 2]> = (0..=8).map(|k| [70.0, 80.5 - 1.5 * k as f64]).collect();
    let start = mm_step(&app, path[0]);
    drag_path(&mut app, &path, |app, k| {
        let want = 80.0 + (mm_step(app, path[k])[1] - start[1]);
        if k == 1 {
            // Not yet past the tap radius: a tap, not a drag.
            return;
        }
        let (from, to) = the_box(app, 0);
        assert!((from[1] - want).abs() < 0.02, "move {k}: the top fold is under the pointer, {} vs {want}", from[1]);
        assert!((to[1] - 130.0).abs() < 1e-9, "move {k}: the bottom stays");
        assert_eq!(doc(app).undo.len(), undo, "move {k}: no undo step while dragging");
        let top = doc(app).model.features()[0]
            .folds
            .iter()
            .map(|&f| &doc(app).model.sketch.folds[f])
            .find(|f| f.role == foldlings_core::sketch::FoldRole::Top)
            .map(|f| f.line.p0.y);
        assert!(top.is_some_and(|y| (y - want).abs() < 0.02), "move {k}: the solved top fold too: {top:?}");
        preview_matches(app, &format!("move {k}"));
        invariants_hold(app, &format!("move {k}"));
    });
    let (from, _) = the_box(&app, 0);
    assert!((from[1] - 68.0).abs() < 0.05, "released 12 mm higher: {from:?}");
    assert_eq!(doc(&app).undo.len(), undo + 1, "one undo step for the whole drag");
    assert!(doc(&app).solves >= solves + 6, "solved on each pointer move: {} solves", doc(&app).solves - solves);
    app.world_mut().write_message(Edit::Undo);
    app.update();
    assert_eq!(the_box(&app, 0).0, [44., 80.], "one undo goes back to before the drag");
}

#[test]
fn a_feature_moves_in_x_and_y_with_what_is_drawn_on_it_and_stops_where_it_cannot_fold() {
    let mut d = empty();
    d.features.push(FeatureSpec::Box { from: [30., 60.], to: [90., 140.] });
    d.features.push(FeatureSpec::Box { from: [45., 85.], to: [75., 110.] });
    let (mut app, _dir) = app_with(d);
    assert_eq!(doc(&app).model.features()[1].parent, Some(0), "box 1 stands on box 0");
    select(&mut app, [35., 125.], 0);
    let undo = doc(&app).undo.len();
    // Right and down 8 mm, then on towards the card's right edge (refused there), and back.
    let mut path: Vec<[f64; 2]> = (0..=8).map(|k| [35.0 + k as f64, 125.0 + k as f64]).collect();
    path.extend((1..=6).map(|k| [43.0 + 12.0 * k as f64, 133.0]));
    path.extend((1..=3).map(|k| [115.0 - 20.0 * k as f64, 133.0]));
    let start = mm_step(&app, path[0]);
    let mut refused_seen = false;
    let mut last_good = the_box(&app, 0);
    drag_path(&mut app, &path, |app, k| {
        let p = mm_step(app, path[k]);
        let by = [p[0] - start[0], p[1] - start[1]];
        if k == 1 {
            return;
        }
        let (from, _) = the_box(app, 0);
        let (child, _) = the_box(app, 1);
        let followed = (from[0] - (30.0 + by[0])).abs() < 0.02 && (from[1] - (60.0 + by[1])).abs() < 0.02;
        if followed {
            assert!(
                (child[0] - from[0] - 15.0).abs() < 1e-6 && (child[1] - from[1] - 25.0).abs() < 1e-6,
                "move {k}: box 1 moves with it: {child:?}"
            );
            last_good = the_box(app, 0);
        } else {
            refused_seen = true;
            assert_eq!(
                the_box(app, 0),
                last_good,
                "move {k}: where it cannot fold, box 0 stays at the last place that folds"
            );
            let n = app.world().resource::<Notice>();
            assert!(!n.text.is_empty() && n.at.is_some(), "move {k}: says why at the spot: {n:?}");
        }
        if k <= 8 || 90.0 + by[0] <= 135.0 {
            assert!(followed, "move {k}: well inside the card it follows the pointer: {from:?} for {by:?}");
        }
        if 90.0 + by[0] >= 148.0 {
            assert!(!followed, "move {k}: past the card's edge it cannot follow: {from:?}");
        }
        assert_eq!(doc(app).undo.len(), undo, "move {k}: no undo step while dragging");
        preview_matches(app, &format!("move {k}"));
        invariants_hold(app, &format!("move {k}"));
    });
    assert!(refused_seen, "the path crossed the card's edge");
    let (from, _) = the_box(&app, 0);
    let end = mm_step(&app, *path.last().unwrap());
    assert!((from[0] - (30.0 + end[0] - start[0])).abs() < 0.02, "back where it folds, it followed again: {from:?}");
    assert_eq!(doc(&app).undo.len(), undo + 1, "one undo step");
    assert_eq!(doc(&app).model.features()[1].parent, Some(0), "box 1 still on box 0");
}

#[test]
fn a_feature_dragged_onto_another_fold_stands_on_it() {
    let mut d = empty();
    d.features.push(FeatureSpec::Box { from: [20., 50.], to: [128., 150.] });
    d.features.push(FeatureSpec::Box { from: [5., 95.], to: [15., 115.] });
    let (mut app, _dir) = app_with(d);
    assert_eq!(doc(&app).model.features()[1].parent, None);
    tap_key(&mut app, KeyCode::KeyS);
    // Unselected: a press on box 1 grabs it whole (and selects it).
    let path: Vec<[f64; 2]> = (0..=7).map(|k| [10.0 + 5.0 * k as f64, 105.0 - 10.0 * k as f64 / 7.0]).collect();
    drag_path(&mut app, &path, |app, k| {
        if k >= 2 {
            preview_matches(app, &format!("move {k}"));
            invariants_hold(app, &format!("move {k}"));
        }
    });
    assert_eq!(app.world().resource::<Selection>().0, Some(1), "the dragged feature is selected");
    let (from, to) = the_box(&app, 1);
    assert!((from[0] - 40.0).abs() < 0.05 && (to[1] - 105.0).abs() < 0.05, "dropped at 40, 85: {from:?} {to:?}");
    assert_eq!(doc(&app).model.features()[1].parent, Some(0), "now driven by box 0's middle fold");
}

#[test]
fn a_closed_polygons_corners_drag_live_and_taps_add_and_remove_corners() {
    let mut d = empty();
    d.features.push(FeatureSpec::Polygon { points: vec![[40., 60.], [100., 60.], [110., 150.], [30., 150.]] });
    let (mut app, _dir) = app_with(d);
    let corners = |app: &App| match &doc(app).design.features[0] {
        FeatureSpec::Polygon { points } => points.clone(),
        f => panic!("a polygon: {f:?}"),
    };
    select(&mut app, [70., 110.], 0);
    let undo = doc(&app).undo.len();
    let path: Vec<[f64; 2]> = (0..=6).map(|k| [110.0 + k as f64, 150.0 - 2.0 * k as f64]).collect();
    let start = mm_step(&app, path[0]);
    drag_path(&mut app, &path, |app, k| {
        if k < 3 {
            return;
        }
        let p = mm_step(app, path[k]);
        let c = corners(app)[2];
        assert!(
            (c[0] - (110.0 + p[0] - start[0])).abs() < 0.02 && (c[1] - (150.0 + p[1] - start[1])).abs() < 0.02,
            "move {k}: corner 2 follows: {c:?}"
        );
        assert_eq!(corners(app)[0], [40., 60.], "move {k}: the other corners stay");
        preview_matches(app, &format!("move {k}"));
        invariants_hold(app, &format!("move {k}"));
    });
    assert_eq!(doc(&app).undo.len(), undo + 1, "one undo step for the corner drag");
    assert!((corners(&app)[2][0] - 116.0).abs() < 0.05, "released at 116: {:?}", corners(&app));
    // A tap on the top edge adds a corner there; a tap on it removes it again.
    click_mm(&mut app, [70.0, 60.5]);
    let c = corners(&app);
    assert_eq!(c.len(), 5, "a corner added on the edge: {c:?}");
    assert!((c[1][0] - 70.0).abs() < 0.05 && (c[1][1] - 60.0).abs() < 1e-6, "on the edge, at the tap: {c:?}");
    invariants_hold(&app, "five corners");
    assert_eq!(app.world().resource::<Selection>().0, Some(0), "still selected");
    click_mm(&mut app, c[1]);
    assert_eq!(corners(&app).len(), 4, "the tapped corner removed");
    assert_eq!(doc(&app).undo.len(), undo + 3, "each corner edit one undo step");
}

#[test]
fn arrow_keys_nudge_the_selected_feature_half_a_millimetre_and_shift_five() {
    let mut d = empty();
    // Middle fold at 95 mm, clear of the card's fold whichever way it is nudged.
    d.features.push(FeatureSpec::Box { from: [44., 70.], to: [104., 130.] });
    let (mut app, _dir) = app_with(d);
    select(&mut app, [70., 110.], 0);
    let undo = doc(&app).undo.len();
    tap_key(&mut app, KeyCode::ArrowRight);
    assert_eq!(the_box(&app, 0).0, [44.5, 70.], "right 0.5 mm");
    tap_key(&mut app, KeyCode::ArrowUp);
    assert_eq!(the_box(&app, 0).0, [44.5, 69.5], "up 0.5 mm");
    key(&mut app, KeyCode::ShiftLeft, ButtonState::Pressed);
    app.update();
    tap_key(&mut app, KeyCode::ArrowLeft);
    tap_key(&mut app, KeyCode::ArrowUp);
    key(&mut app, KeyCode::ShiftLeft, ButtonState::Released);
    app.update();
    let (from, to) = the_box(&app, 0);
    assert!(
        (from[0] - 39.5).abs() < 1e-9 && (from[1] - 64.5).abs() < 1e-9 && (to[0] - 99.5).abs() < 1e-9,
        "Shift: 5 mm left and up: {from:?} {to:?}"
    );
    tap_key(&mut app, KeyCode::ArrowDown);
    assert!((the_box(&app, 0).0[1] - 65.0).abs() < 1e-9, "down 0.5 mm: {:?}", the_box(&app, 0));
    assert_eq!(doc(&app).undo.len(), undo + 5, "each nudge one undo step");
    assert_eq!(app.world().resource::<Opening>().target, 90.0, "with a selection the arrows do not turn the card");
    preview_matches(&mut app, "after nudges");
    invariants_hold(&app, "after nudges");
    // A nudge that cannot fold changes nothing and says why.
    for _ in 0..12 {
        key(&mut app, KeyCode::ShiftLeft, ButtonState::Pressed);
        tap_key(&mut app, KeyCode::ArrowRight);
    }
    key(&mut app, KeyCode::ShiftLeft, ButtonState::Released);
    app.update();
    let (from, to) = the_box(&app, 0);
    assert!(to[0] < 148.0 && (from[0] - 39.5) % 5.0 < 1e-9, "never past the card's edge: {from:?} {to:?}");
    assert!(app.world().resource::<LastRefusal>().0.is_some(), "the refused nudge says why");
}

#[test]
fn a_vfolds_point_slides_along_its_fold_and_a_cut_end_drags_live() {
    let mut d = empty();
    d.features.push(FeatureSpec::Vfold { cut: vec![[50., 70.], [50., 140.]], point: [80., 105.] });
    let (mut app, _dir) = app_with(d);
    select(&mut app, [60., 105.], 0);
    let vf = |app: &App| match &doc(app).design.features[0] {
        FeatureSpec::Vfold { cut, point } => (cut.clone(), *point),
        f => panic!("a V-fold: {f:?}"),
    };
    let path: Vec<[f64; 2]> = (0..=6).map(|k| [80.0 + 2.0 * k as f64, 105.0 - k as f64]).collect();
    let start = mm_step(&app, path[0]);
    drag_path(&mut app, &path, |app, k| {
        if k < 3 {
            return;
        }
        let p = mm_step(app, path[k]);
        let (_, point) = vf(app);
        assert!(
            (point[0] - (80.0 + p[0] - start[0])).abs() < 0.02,
            "move {k}: the point follows along the fold: {point:?}"
        );
        assert!((point[1] - 105.0).abs() < 1e-9, "move {k}: and stays on the card's fold: {point:?}");
        preview_matches(app, &format!("point move {k}"));
        invariants_hold(app, &format!("point move {k}"));
    });
    assert!((vf(&app).1[0] - 92.0).abs() < 0.05, "released at 92: {:?}", vf(&app).1);
    let path: Vec<[f64; 2]> = (0..=6).map(|k| [50.0 + 0.5 * k as f64, 140.0 + k as f64]).collect();
    drag_path(&mut app, &path, |app, k| {
        if k >= 3 {
            let (cut, _) = vf(app);
            assert!(cut[1][1] > 140.5, "move {k}: the cut's end follows: {cut:?}");
            preview_matches(app, &format!("cut move {k}"));
            invariants_hold(app, &format!("cut move {k}"));
        }
    });
    let (cut, _) = vf(&app);
    assert!(
        (cut[1][0] - 53.0).abs() < 0.05 && (cut[1][1] - 146.0).abs() < 0.05 && cut[0] == [50., 70.],
        "the last end moved, the first stayed: {cut:?}"
    );
}

#[test]
fn a_mirrored_feature_dragged_by_its_twin_moves_both() {
    let mut d = empty();
    d.features.push(FeatureSpec::Box { from: [20., 80.], to: [50., 130.] });
    d.set_options(0, foldlings_core::design::FeatureOptions { mirror: true, ..Default::default() });
    let (mut app, _dir) = app_with(d);
    tap_key(&mut app, KeyCode::KeyS);
    // The twin spans x 98..128: drag it 6 mm right (the feature goes 6 mm left).
    let path: Vec<[f64; 2]> = (0..=6).map(|k| [113.0 + k as f64, 120.0]).collect();
    drag_path(&mut app, &path, |app, k| {
        if k >= 3 {
            let (from, _) = the_box(app, 0);
            let twin = doc(app).model.features()[1].bbox;
            assert!(
                (twin.x0 - (148.0 - from[0] - 30.0)).abs() < 1e-6,
                "move {k}: the twin mirrors the feature: {twin:?} {from:?}"
            );
            assert!(from[0] < 20.0, "move {k}: the feature moves the other way: {from:?}");
            preview_matches(app, &format!("move {k}"));
        }
    });
    let (from, _) = the_box(&app, 0);
    assert!((from[0] - 14.0).abs() < 0.05, "6 mm left: {from:?}");
    assert!(doc(&app).design.options(0).mirror, "still mirrored");
}

#[test]
fn dragging_the_fold_of_a_feature_with_children_moves_them_or_says_why_on_the_spot() {
    let mut d = empty();
    d.features.push(FeatureSpec::Box { from: [20., 50.], to: [128., 150.] });
    d.features.push(FeatureSpec::Box { from: [40., 85.], to: [60., 105.] });
    let (mut app, _dir) = app_with(d);
    select(&mut app, [100., 140.], 0);
    // Bottom fold up from 150 in 1.5 mm steps to 138: the middle fold and box 1 go up with it.
    let path: Vec<[f64; 2]> = (0..=8).map(|k| [100.0, 149.5 - 1.5 * k as f64]).collect();
    let start = mm_step(&app, path[0]);
    drag_path(&mut app, &path, |app, k| {
        if k < 2 {
            return;
        }
        let dy = mm_step(app, path[k])[1] - start[1];
        let (_, to) = the_box(app, 0);
        let (child, _) = the_box(app, 1);
        assert!((to[1] - (150.0 + dy)).abs() < 0.02, "move {k}: the bottom fold follows: {to:?}");
        assert!((child[1] - (85.0 + dy)).abs() < 0.02, "move {k}: box 1 moves with the middle fold: {child:?}");
        preview_matches(app, &format!("move {k}"));
        invariants_hold(app, &format!("move {k}"));
    });
    let (child, _) = the_box(&app, 1);
    assert!((child[1] - 73.0).abs() < 0.05, "box 1 moved up 12 mm: {child:?}");
    // Further up, box 1 would leave box 0's top: refused on the spot, the fold stays at the
    // last height where box 1 follows (8 mm steps: 130 and 122 fold, 114 does not).
    let undo = doc(&app).undo.len();
    let path: Vec<[f64; 2]> = (0..=3).map(|k| [100.0, 137.5 - 8.0 * k as f64]).collect();
    let start = mm_step(&app, path[0]);
    let mut bottoms = vec![];
    drag_path(&mut app, &path, |app, k| {
        bottoms.push(the_box(app, 0).1[1]);
        if k == 3 {
            let n = app.world().resource::<Notice>();
            assert!(
                n.text.contains("cannot follow") && n.at.is_some(),
                "says on the spot why the children cannot follow: {n:?}"
            );
            assert!((bottoms[2] - bottoms[1]).abs() < 1e-9, "the fold stayed where box 1 still follows: {bottoms:?}");
        }
        preview_matches(app, &format!("move {k}"));
    });
    let dy2 = mm_step(&app, path[2])[1] - start[1];
    assert!(
        (the_box(&app, 0).1[1] - (138.0 + dy2)).abs() < 0.02,
        "released: the last height that folds: {:?}",
        the_box(&app, 0)
    );
    assert_eq!(doc(&app).undo.len(), undo + 1, "one undo step");
    invariants_hold(&app, "after the refused drag");
}

/// The height of solved feature 0's fold with `role`.
fn fold_y(app: &App, role: foldlings_core::sketch::FoldRole) -> f64 {
    let m = &doc(app).model;
    m.features()[0]
        .folds
        .iter()
        .map(|&k| &m.sketch.folds[k])
        .find(|fl| fl.role == role)
        .map(|fl| fl.line.p0.y)
        .unwrap_or_else(|| panic!("feature 0 has a {role:?} fold"))
}

#[test]
fn dragging_the_top_fold_of_a_polygon_with_a_box_on_it_carries_the_box_every_frame() {
    use foldlings_core::sketch::FoldRole;
    let mut d = empty();
    d.features
        .push(FeatureSpec::Polygon { points: vec![[24., 150.], [124., 150.], [124., 80.], [74., 40.], [24., 80.]] });
    let (app, _dir) = app_with(d);
    let (top, mid) = (fold_y(&app, FoldRole::Top), fold_y(&app, FoldRole::Middle));
    // A box standing on the house's middle fold: the app opened on both.
    let mut d = doc(&app).design.clone();
    d.features.push(FeatureSpec::Box { from: [60., mid - 8.0], to: [88., mid + 10.0] });
    let (mut app, _dir) = app_with(d);
    select(&mut app, [35., 130.], 0);
    let undo = doc(&app).undo.len();
    // The top fold up in 0.6 mm steps, 6 mm in all: the middle fold and the box follow (checked
    // from 3 mm on, once the pointer has gone far enough to start a drag).
    let path: Vec<[f64; 2]> = (0..=10).map(|k| [90.0, top - 0.6 * k as f64]).collect();
    let start = mm_step(&app, path[0]);
    drag_path(&mut app, &path, |app, k| {
        if k < 5 {
            return;
        }
        let dy = mm_step(app, path[k])[1] - start[1];
        assert!(
            (fold_y(app, FoldRole::Top) - (top + dy)).abs() < 0.02,
            "move {k}: the top fold follows the pointer ({} vs {})",
            fold_y(app, FoldRole::Top),
            top + dy
        );
        let moved = fold_y(app, FoldRole::Middle) - mid;
        assert!(moved < -1.0, "move {k}: the middle fold moved up ({moved} mm)");
        let (from, _) = the_box(app, 1);
        assert!(
            (from[1] - (mid - 8.0 + moved)).abs() < 0.02,
            "move {k}: the box moves with the middle fold: {from:?}, fold moved {moved} mm"
        );
        assert_eq!(doc(app).model.features()[1].parent, Some(0), "move {k}: the box still stands on the house");
        preview_matches(app, &format!("move {k}"));
        invariants_hold(app, &format!("move {k}"));
    });
    let o = doc(&app).design.options(0);
    assert!(o.top_fold.is_some_and(|y| (y - (top - 6.0)).abs() < 0.05), "stored as top_fold, 6 mm higher: {o:?}");
    assert_eq!(doc(&app).undo.len(), undo + 1, "one undo step for the drag");
}

#[test]
fn escape_abandons_a_drag_and_the_design_is_as_before_it() {
    let mut d = empty();
    d.features.push(FeatureSpec::Box { from: [44., 70.], to: [104., 130.] });
    let (mut app, _dir) = app_with(d);
    select(&mut app, [70., 110.], 0);
    let (undo, revision) = (doc(&app).undo.len(), doc(&app).revision);
    let path: Vec<[f64; 2]> = (0..=5).map(|k| [70.0 + 2.0 * k as f64, 110.0]).collect();
    drag_path(&mut app, &path, |app, k| {
        if k == 4 {
            assert!(the_box(app, 0).0[0] > 50.0, "moving live: {:?}", the_box(app, 0));
            tap_key(app, KeyCode::Escape);
            assert_eq!(the_box(app, 0), ([44., 70.], [104., 130.]), "Escape: back where it was");
        }
        if k == 5 {
            assert_eq!(the_box(app, 0), ([44., 70.], [104., 130.]), "moves after Escape do nothing");
        }
    });
    assert_eq!(the_box(&app, 0), ([44., 70.], [104., 130.]), "the release after Escape changes nothing");
    assert_eq!(doc(&app).undo.len(), undo, "no undo step for an abandoned drag");
    assert!(doc(&app).revision > revision, "the live positions were shown");
    preview_matches(&mut app, "after Escape");
}

#[test]
fn a_box_refused_across_a_hole_rings_where_it_crosses_in_plain_words() {
    // A hole in the backdrop (x 20..40, y 20..40) and a box dragged across its right side,
    // 10 mm in: too far for a nudge. The refusal's place is where the box's top crosses the
    // hole's right cut, (40, 30).
    let mut d = empty();
    d.features.push(FeatureSpec::Box { from: [20.0, 20.0], to: [40.0, 40.0] });
    let (mut app, _dir) = app_with(d.clone());
    app.world_mut().write_message(Action::Tool(ToolKind::Box));
    app.update();
    drag_mm(&mut app, [30.0, 30.0], [60.0, 50.0]);
    assert_eq!(doc(&app).design, d, "refused: the design is unchanged");
    let full = app.world().resource::<LastRefusal>().0.clone().unwrap_or_default();
    assert!(full.contains("feature 1 (box) refused: it overlaps hole 0"), "the refusal in full names the hole: {full}");
    let notice = app.world().resource::<Notice>().clone();
    assert!(notice.text.starts_with("it overlaps a hole"), "plain words: {:?}", notice.text);
    assert!(
        !notice.text.contains("hole 0") && !notice.text.contains("feature"),
        "no internal numbers: {:?}",
        notice.text
    );
    assert_eq!(notice.places.len(), 1, "one place: {:?}", notice.places);
    let p = notice.places[0];
    assert!(
        (p[0] - 40.0).abs() < 0.5 && (p[1] - 30.0).abs() < 0.5,
        "where the box's top crosses the hole's right cut: {p:?}"
    );
}

/// The 3D preview draws the card as a few skinned meshes (issue 17): every vertex, turned by the
/// plane entity it is bound to, is where the core's kinematics puts that point of that plane, and
/// every plane with paper is in one paper mesh and one outline mesh.
#[test]
fn the_card_is_skinned_meshes_whose_joints_are_its_plane_entities() {
    use bevy::mesh::VertexAttributeValues;
    use bevy::mesh::skinning::{SkinnedMesh, SkinnedMeshInverseBindposes};
    use foldlings_app::preview::{self, CardMesh, PaperBounds, PlaneMaterials};
    let (mut app, _dir) = app_with(city());
    app.init_resource::<Assets<Mesh>>()
        .init_resource::<Assets<SkinnedMeshInverseBindposes>>()
        .init_resource::<PlaneMaterials>()
        .add_systems(Update, preview::card_meshes.in_set(foldlings_app::schedule::AppSet::Visuals));
    for theta in [90.0f32, 35.0] {
        app.world_mut().resource_mut::<Opening>().set(theta, true);
        app.update();
        app.update();
        let model = doc(&app).model.clone();
        let pose = kinematics::pose(&model, f64::from(theta));
        let hh = model.sketch.card.height;
        let boxes: Vec<kurbo::Rect> = (0..model.planes.len())
            .map(|p| {
                let pts = model.graph.face_rings(p, foldlings_core::geom::FLATTEN_TOL).concat();
                pts.iter().fold(kurbo::Rect::from_points(pts[0], pts[0]), |r, q| r.union_pt(*q))
            })
            .collect();
        let mut q = app.world_mut().query::<(&Mesh3d, &SkinnedMesh, &CardMesh)>();
        let skins: Vec<(Handle<Mesh>, Vec<Entity>)> =
            q.iter(app.world()).map(|(m, s, _)| (m.0.clone(), s.joints.clone())).collect();
        assert!(
            (3..=4).contains(&skins.len()),
            "θ {theta}: a few meshes for the card's {} planes, not two a plane: {}",
            model.planes.len(),
            skins.len()
        );
        let (mut paper_of, mut outline_of) = (vec![0; model.planes.len()], vec![0; model.planes.len()]);
        let mut checked = 0;
        for (handle, joints) in &skins {
            let world = app.world();
            let mesh = world.resource::<Assets<Mesh>>().get(handle).expect("the card mesh is an asset");
            let Some(VertexAttributeValues::Float32x3(pos)) = mesh.attribute(Mesh::ATTRIBUTE_POSITION) else {
                panic!("a card mesh has positions")
            };
            let Some(VertexAttributeValues::Uint16x4(ji)) = mesh.attribute(Mesh::ATTRIBUTE_JOINT_INDEX) else {
                panic!("a card mesh has joint indices")
            };
            let lines = mesh.primitive_topology() == bevy::mesh::PrimitiveTopology::LineList;
            for &j in joints {
                let plane = world.get::<PlaneNode>(j).expect("every joint is a plane entity").index;
                if lines { outline_of[plane] += 1 } else { paper_of[plane] += 1 }
            }
            for (p, j) in pos.iter().zip(ji) {
                let e = joints[usize::from(j[0])];
                let plane = world.get::<PlaneNode>(e).expect("a plane entity").index;
                let got = world.get::<GlobalTransform>(e).expect("placed").transform_point(Vec3::from(*p));
                let flat = kurbo::Point::new(f64::from(p[0]), f64::from(p[2]) + hh / 2.0);
                // The vertex is of this plane's outline or inside it (its box, in the sketch).
                let b = boxes[plane];
                assert!(
                    flat.x > b.x0 - 0.01 && flat.x < b.x1 + 0.01 && flat.y > b.y0 - 0.01 && flat.y < b.y1 + 0.01,
                    "θ {theta}: a vertex at {flat:?} bound to plane {plane}, whose sketch box is {b:?}"
                );
                let want = pose.world(plane, flat).as_vec3();
                // Outlines sit 0.25 mm off the paper.
                assert!(
                    got.distance(want) < 0.3,
                    "θ {theta}: a vertex of plane {plane} drawn at {got}, the core puts it at {want}"
                );
                checked += 1;
            }
        }
        for (i, pl) in model.planes.iter().enumerate() {
            let want = usize::from(!pl.hole);
            assert_eq!((paper_of[i], outline_of[i]), (want, want), "θ {theta}: plane {i} (hole {}) in meshes", pl.hole);
        }
        let mut b = app.world_mut().query::<(&PlaneNode, &PaperBounds)>();
        assert_eq!(
            b.iter(app.world()).count(),
            model.planes.iter().filter(|p| !p.hole).count(),
            "θ {theta}: every plane with paper has its bounds (partial frames find the card by them)"
        );
        assert!(checked > 100, "θ {theta}: the card's vertices were checked ({checked})");
    }
}

//! Opening a design link (issue 16 part 3), headless: the link's card becomes a new gallery
//! entry and the open design; the design open before, if only the autosave held it, is kept in
//! the gallery; a damaged, oversized or unfoldable link opens nothing, changes nothing on disk
//! or in the app, and says why in the status bar.

use super::{app_with, doc};
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use foldlings_app::doc::{DataDir, Doc, Notice};
use foldlings_app::gallery;
use foldlings_app::share::{OpenLink, StartLink};
use foldlings_core::design::{Design, FeatureSpec};
use foldlings_core::link;
use std::time::Duration;

fn shared() -> Design {
    let mut d = Design::from_json(foldlings_app::doc::EXAMPLES[1].1).expect("the towers example");
    d.name = Some("Towers from a friend".into());
    d
}

fn gallery_files(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    foldlings_app::store::list(&gallery::designs_dir(dir), "json")
}

fn open(app: &mut App, text: &str) {
    app.world_mut().write_message(OpenLink(text.to_string()));
    app.update();
    app.update();
}

#[test]
fn a_link_opens_its_card_as_a_new_gallery_entry_and_keeps_the_design_open_before() {
    let mine = foldlings_core::testing::side_by_side(2);
    let (mut app, dir) = app_with(mine.clone());
    assert!(gallery_files(dir.path()).is_empty(), "the gallery starts empty");
    let url = link::encode(&shared()).expect("a link");
    open(&mut app, &url);
    let d = doc(&app);
    assert_eq!(d.design, shared(), "the link's card is open");
    let file = d.file.clone().expect("it autosaves to its gallery file");
    assert_eq!(Design::load(&file).expect("the gallery file loads"), shared(), "the gallery entry holds the card");
    let names: Vec<String> =
        gallery::list(dir.path()).into_iter().filter(|e| e.path.is_some()).map(|e| e.name).collect();
    assert!(names.contains(&"Towers from a friend".to_string()), "a new gallery entry: {names:?}");
    // The design open before lived only in the autosave: it is kept as an entry of its own.
    let kept: Vec<Design> =
        gallery_files(dir.path()).iter().filter(|p| **p != file).map(|p| Design::load(p).unwrap()).collect();
    assert_eq!(kept, vec![mine], "the design open before is kept in the gallery");
    let n = app.world().resource::<Notice>();
    assert!(
        n.text.contains("new gallery entry") && n.text.contains("Towers from a friend"),
        "the status bar says what opened: {}",
        n.text
    );
    assert!(n.text.contains("kept"), "and that the previous design was kept: {}", n.text);
    // Undo does not go back to the design before: a new design starts its own history.
    assert!(doc(&app).undo.is_empty(), "the link's card has its own history");
}

#[test]
fn a_damaged_oversized_or_unfoldable_link_opens_nothing_and_says_why() {
    let mine = foldlings_core::testing::nested(2);
    let (mut app, dir) = app_with(mine.clone());
    let url = link::encode(&shared()).expect("a link");
    let cut = &url[..url.len() - 40];
    let unfoldable = {
        // Valid as a file, but the box crosses the card's left edge: the solver refuses it.
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Box { from: [-10.0, 50.0], to: [60.0, 150.0] });
        assert!(foldlings_core::Model::solve(&d).is_err(), "precondition: this card does not fold");
        link::encode(&d).unwrap()
    };
    let long = format!("{}{}", link::LINK_BASE, "#d=".to_string() + &"A".repeat(link::MAX_LINK_CHARS));
    for (what, text, why) in [
        ("cut short", cut.to_string(), "damaged"),
        ("altered", url.replacen("#d=", "#d=*", 1), "damaged"),
        ("oversized", long, "32000"),
        ("unfoldable", unfoldable, "does not fold"),
        ("no design", "https://example.com/#x=1".to_string(), "no Foldlings design"),
    ] {
        let revision = doc(&app).revision;
        open(&mut app, &text);
        let d = doc(&app);
        assert_eq!(d.design, mine, "{what}: the open design is unchanged");
        assert_eq!(d.revision, revision, "{what}: nothing was applied");
        assert!(d.file.is_none(), "{what}: still autosaving where it did");
        assert!(gallery_files(dir.path()).is_empty(), "{what}: nothing was added to the gallery");
        let n = &app.world().resource::<Notice>().text;
        assert!(
            n.contains("could not open the link") && n.contains(why) && n.contains("Nothing was changed"),
            "{what}: the status bar says why: {n}"
        );
    }
}

#[test]
fn a_link_given_at_start_opens_once_the_app_runs() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, bevy::input::InputPlugin, TransformPlugin));
    app.insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(16)));
    app.insert_resource(Doc::new(Design::from_json(foldlings_app::doc::EXAMPLES[0].1).unwrap()).unwrap());
    app.insert_resource(DataDir(dir.path().to_path_buf()));
    app.insert_resource(StartLink(link::encode(&shared()).unwrap()));
    app.add_plugins(foldlings_app::logic_plugin);
    app.update();
    app.update();
    assert_eq!(doc(&app).design, shared(), "the start link's card is open");
    // The city example was open unchanged: nothing to keep, only the new entry.
    assert_eq!(gallery_files(dir.path()).len(), 1, "one new gallery entry: {:?}", gallery_files(dir.path()));
}

#[test]
fn a_link_opened_over_the_gallery_shows_its_card() {
    use foldlings_app::mode::Screen;
    let (mut app, _dir) = app_with(foldlings_core::testing::side_by_side(1));
    app.world_mut().resource_mut::<NextState<Screen>>().set(Screen::Gallery);
    app.update();
    assert_eq!(*app.world().resource::<State<Screen>>().get(), Screen::Gallery, "precondition: the gallery is open");
    open(&mut app, &link::encode(&shared()).unwrap());
    assert_eq!(doc(&app).design, shared(), "the link's card is open");
    assert_eq!(*app.world().resource::<State<Screen>>().get(), Screen::Design, "the gallery gives way to the card");
}

//! The egui frame around the canvas: a toolbar that always shows the selected tool, undo, redo,
//! delete, mirror, preview toggle, the opening angle, export; a status bar; refusals beside the
//! refused shape. Egui draws through its own full-window camera so the two canvas cameras keep
//! their viewports.

use super::doc::{Action, DataDir, Doc, Mirror, Notice, Selection, slug};
use super::input::{Layout, STATUS_PX, SketchView, TOOLBAR_PX, UiCapture, Views};
use super::keys;
use super::mode::Screen;
use super::opening::Opening;
use super::schedule::AppSet;
use super::tools::{Tool, ToolKind};
use bevy::camera::ClearColorConfig;
use bevy::camera::visibility::RenderLayers;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use bevy_egui::input::EguiWantsInput;
use bevy_egui::{EguiContexts, EguiGlobalSettings, EguiPlugin, EguiPrimaryContextPass, PrimaryEguiContext, egui};

pub fn plugin(app: &mut App) {
    app.add_plugins(EguiPlugin::default())
        .insert_resource(EguiGlobalSettings { auto_create_primary_context: false, ..default() })
        .add_systems(Startup, setup)
        .add_systems(Update, (capture, png_export).in_set(AppSet::Input))
        .add_systems(Update, one_window_write.in_set(AppSet::Visuals))
        .add_systems(
            PreUpdate,
            quiet_modifiers
                .after(bevy_egui::EguiPreUpdateSet::ProcessInput)
                .before(bevy_egui::EguiPreUpdateSet::BeginPass),
        )
        .init_resource::<super::card::CardPanel>()
        .init_resource::<super::card::Units>()
        .init_resource::<super::folder::FolderChooser>()
        // The kiosk has its own screens (kiosk_ui).
        .add_systems(
            EguiPrimaryContextPass,
            (
                toolbar,
                card_screen,
                folder_screen,
                gallery_screen.run_if(in_state(Screen::Gallery).and_then(resource_exists::<super::gallery::Gallery>)),
            )
                .chain()
                .run_if(not(resource_exists::<super::kiosk::Kiosk>)),
        );
}

fn setup(mut commands: Commands) {
    commands.spawn((
        super::camera::flat_camera(10, ClearColorConfig::None),
        // Nothing of the sketch: only a partial frame's patch of background under egui's
        // changed shapes (`partial`), drawn before them.
        RenderLayers::layer(super::partial::PATCH_LAYER),
        PrimaryEguiContext,
        Name::new("ui camera"),
    ));
}

/// bevy_egui 0.42 gives egui a `ModifiersChanged` event every frame, changed or not; egui
/// takes any event as input that needs a repaint, and bevy_egui answers egui's repaint request
/// with a `RequestRedraw`: an idle window drew every frame (issue 17). Only a change of the
/// modifier keys reaches egui now (see [`drop_repeated_modifiers`]).
fn quiet_modifiers(
    mut inputs: Query<(Entity, &mut bevy_egui::EguiInput)>,
    mut last: Local<bevy::platform::collections::HashMap<Entity, egui::Modifiers>>,
) {
    for (e, mut input) in &mut inputs {
        if input.events.iter().any(|ev| matches!(ev, egui::Event::ModifiersChanged(_))) {
            // egui starts with no modifiers held, as `last` does.
            drop_repeated_modifiers(&mut input.events, last.entry(e).or_default());
        }
    }
}

/// Remove the `ModifiersChanged` events that do not change the modifiers egui last got
/// (`last`, updated). A lost window focus makes egui forget its modifiers, so after
/// `WindowFocused(false)` the next state is passed on whatever it is.
pub fn drop_repeated_modifiers(events: &mut Vec<egui::Event>, last: &mut egui::Modifiers) {
    let mut known = true;
    events.retain(|ev| match ev {
        egui::Event::WindowFocused(false) => {
            known = false;
            true
        }
        egui::Event::ModifiersChanged(m) => {
            let keep = !known || m != last;
            *last = *m;
            known = true;
            keep
        }
        _ => true,
    });
}

/// The cameras share one picture of the window; each would copy all of it to the screen (a
/// full-window blit per camera, costly on a software renderer). Only the UI camera, drawn last,
/// copies it: the sketch and preview cameras skip their output.
fn one_window_write(mut cams: Query<&mut Camera, (Added<Camera>, Without<PrimaryEguiContext>)>) {
    for mut c in &mut cams {
        c.output_mode = bevy::camera::CameraOutputMode::Skip;
    }
}

fn capture(wants: Res<EguiWantsInput>, mut cap: ResMut<UiCapture>) {
    let c = UiCapture { pointer: wants.wants_any_pointer_input(), keyboard: wants.wants_any_keyboard_input() };
    if cap.pointer != c.pointer || cap.keyboard != c.keyboard {
        *cap = c;
    }
}

/// Export the window's preview view as a PNG (the 3D card).
fn png_export(
    mut actions: MessageReader<Action>,
    mut commands: Commands,
    dir: Res<DataDir>,
    doc: Res<Doc>,
    layout: Res<Layout>,
    windows: Query<&Window, With<bevy::window::PrimaryWindow>>,
) {
    for _ in actions.read().filter(|a| matches!(a, Action::ExportPng)) {
        let path = super::doc::export_dir(&dir.0).join(format!("{}.png", slug(&doc.design)));
        let scale = windows.single().map_or(1.0, |w| w.scale_factor());
        let logical = layout.preview().unwrap_or(layout.canvas());
        // The screenshot is in physical pixels.
        let rect = Rect::from_corners(logical.min * scale, logical.max * scale);
        commands.spawn(Screenshot::primary_window()).observe(
            move |shot: On<ScreenshotCaptured>, mut notice: ResMut<Notice>, time: Res<Time>| {
                let text = match shot.image.clone().try_into_dynamic() {
                    Ok(img) => {
                        let img = img.crop_imm(
                            rect.min.x as u32,
                            rect.min.y as u32,
                            rect.width() as u32,
                            rect.height() as u32,
                        );
                        let mut png = std::io::Cursor::new(Vec::new());
                        match img.to_rgb8().write_to(&mut png, image::ImageFormat::Png) {
                            Ok(()) => super::store::deliver(&path, "image/png", png.get_ref()).unwrap_or_else(|e| e),
                            Err(e) => format!("could not encode {}: {e}", path.display()),
                        }
                    }
                    Err(e) => format!("could not read the screenshot: {e:?}"),
                };
                *notice = Notice::status(text, time.elapsed_secs());
            },
        );
    }
}

#[allow(clippy::too_many_arguments)]
fn toolbar(
    mut contexts: EguiContexts,
    tool: Res<Tool>,
    doc: Res<Doc>,
    mirror: Res<Mirror>,
    selection: Res<Selection>,
    mut layout: ResMut<Layout>,
    opening: Res<Opening>,
    notice: Res<Notice>,
    time: Res<Time>,
    mut actions: MessageWriter<Action>,
    mut edits: MessageWriter<super::doc::Edit>,
    mut card_panel: ResMut<super::card::CardPanel>,
    units: Res<super::card::Units>,
    // (styled yet, revision seen, features outside the safe area at it, collisions flagged at it)
    mut seen: Local<(bool, u64, usize, Vec<String>)>,
    diagnostics: Res<bevy::diagnostic::DiagnosticsStore>,
    (mut share, recording): (MessageWriter<super::share::ShareAction>, Option<Res<super::render::Recorder>>),
) -> Result {
    let ctx = contexts.ctx_mut()?.clone();
    if !seen.0 {
        // Finger-sized buttons.
        ctx.global_style_mut(|s| {
            s.spacing.button_padding = egui::vec2(8.0, 6.0);
            s.spacing.interact_size.y = 32.0;
            s.spacing.item_spacing = egui::vec2(5.0, 6.0);
            s.spacing.slider_width = 90.0;
            // A blinking text cursor asks egui for a frame at each blink, and bevy_egui draws at
            // once for any such request: a focused text field drew every frame (issue 17).
            s.visuals.text_cursor.blink = false;
        });
        seen.0 = true;
    }
    let mut root = egui::Ui::new(
        ctx.clone(),
        "canvas frame".into(),
        egui::UiBuilder::new().layer_id(egui::LayerId::background()).max_rect(ctx.viewport_rect()),
    );
    // The toolbar wraps on narrow windows; the canvas starts below whatever height it took.
    let bar = egui::Panel::top("toolbar").show(&mut root, |ui| {
        ui.set_min_height(TOOLBAR_PX - 8.0);
        ui.horizontal_wrapped(|ui| {
            for k in ToolKind::ALL {
                let big = egui::RichText::new(k.label()).size(15.0);
                if ui.selectable_label(tool.kind() == k, big).clicked() {
                    actions.write(Action::Tool(k));
                }
            }
            ui.separator();
            if ui
                .add_enabled(!doc.undo.is_empty(), egui::Button::new("Undo"))
                .on_hover_text(keys::shortcut(Action::Undo).unwrap_or_default())
                .clicked()
            {
                actions.write(Action::Undo);
            }
            if ui
                .add_enabled(!doc.redo.is_empty(), egui::Button::new("Redo"))
                .on_hover_text(keys::shortcut(Action::Redo).unwrap_or_default())
                .clicked()
            {
                actions.write(Action::Redo);
            }
            if ui.add_enabled(selection.0.is_some(), egui::Button::new("Delete")).on_hover_text("Delete").clicked() {
                actions.write(Action::DeleteSelected);
            }
            if ui.selectable_label(mirror.0, "Mirror").on_hover_text("M").clicked() {
                actions.write(Action::ToggleMirror);
            }
            if ui
                .add_enabled(layout.zoom != 1.0, egui::Button::new("Fit"))
                .on_hover_text("Home — the wheel over the sketch zooms")
                .clicked()
            {
                actions.write(Action::FitSketch);
            }
            if ui.selectable_label(layout.views != Views::Sketch, "Preview").on_hover_text("Tab").clicked() {
                actions.write(Action::TogglePreview);
            }
            ui.separator();
            let mut a = opening.target;
            if ui
                .add(egui::Slider::new(&mut a, 0.0..=180.0).suffix("°"))
                .on_hover_text("Opening angle: ↑/↓, the wheel over the preview, two-finger pinch")
                .changed()
            {
                actions.write(Action::SetAngle(a));
            }
            let label = if opening.target > 45.0 { "Close" } else { "Open" };
            if ui.button(label).on_hover_text("Space").clicked() {
                actions.write(Action::ToggleOpen);
            }
            ui.separator();
            ui.menu_button("Export", |ui| {
                if ui
                    .button("SVG for a cutter")
                    .on_hover_text(keys::shortcut(Action::ExportSvg).unwrap_or_default())
                    .clicked()
                {
                    actions.write(Action::ExportSvg);
                    ui.close();
                }
                if ui
                    .button("FOLD (origami tools)")
                    .on_hover_text(keys::shortcut(Action::ExportFold).unwrap_or_default())
                    .clicked()
                {
                    actions.write(Action::ExportFold);
                    ui.close();
                }
                if ui
                    .button("PNG picture of the 3D card")
                    .on_hover_text(keys::shortcut(Action::ExportPng).unwrap_or_default())
                    .clicked()
                {
                    actions.write(Action::ExportPng);
                    ui.close();
                }
                if ui
                    .button("DXF (cutter software)")
                    .on_hover_text("laser and plotter profiles: folds perforated")
                    .clicked()
                {
                    actions.write(Action::ExportDxf);
                    ui.close();
                }
                if ui
                    .add_enabled(recording.is_none(), egui::Button::new("GIF of the card opening"))
                    .on_hover_text("2 s, closed to flat and back, looping: small enough to post")
                    .clicked()
                {
                    share.write(super::share::ShareAction::Gif);
                    ui.close();
                }
                ui.separator();
                let tip = if cfg!(target_arch = "wasm32") {
                    "the PNG and SVG to the share sheet (downloads where the browser cannot share files)"
                } else {
                    "copy a link that holds the whole card: opening it adds the card in Foldlings"
                };
                if ui.button("Share").on_hover_text(tip).clicked() {
                    share.write(super::share::ShareAction::Share);
                    ui.close();
                }
                // A browser downloads exports: there is no folder to choose.
                if !cfg!(target_arch = "wasm32") {
                    ui.separator();
                    if ui.button("Folder…").on_hover_text("where exports go").clicked() {
                        actions.write(Action::ChooseFolder);
                        ui.close();
                    }
                }
            });
            ui.separator();
            if ui.selectable_label(card_panel.open, "Card").on_hover_text("size, units, how it is made").clicked() {
                card_panel.open = !card_panel.open;
            }
            if ui.button("Gallery").on_hover_text(keys::shortcut(Action::OpenGallery).unwrap_or_default()).clicked() {
                actions.write(Action::OpenGallery);
            }
        });
    });
    let top = bar.response.rect.height().max(TOOLBAR_PX).round();
    if (layout.top - top).abs() > 0.5 {
        layout.top = top;
    }
    let now = time.elapsed_secs();
    egui::Panel::bottom("status").exact_size(STATUS_PX).show(&mut root, |ui| {
        ui.horizontal_centered(|ui| {
            ui.label(format!(
                "{} — {} — {} — tool: {}{}",
                doc.design.name.as_deref().unwrap_or("untitled"),
                units.card(doc.design.card.width, doc.design.card.height),
                match doc.design.features.len() {
                    1 => "1 feature".to_string(),
                    n => format!("{n} features"),
                },
                tool.kind().label(),
                selection.0.map(|i| format!(" — selected feature {i}")).unwrap_or_default()
            ));
            if seen.1 != doc.revision {
                // Collisions the solver lets through (only near closed) are flagged, as `check` does.
                let found = foldlings_core::collision::sweep(&doc.model);
                (seen.1, seen.2, seen.3) = (
                    doc.revision,
                    foldlings_core::fabrication::safe_area(&doc.model).len(),
                    foldlings_core::collision::report(&doc.model, &found),
                );
            }
            let outside = seen.2;
            if seen.3.iter().any(|l| l.starts_with("collision:")) {
                ui.separator();
                ui.colored_label(egui::Color32::from_rgb(230, 120, 30), "planes collide near closed")
                    .on_hover_text(seen.3.join("\n"));
            }
            if outside > 0 {
                ui.separator();
                ui.colored_label(
                    egui::Color32::from_rgb(217, 51, 191),
                    format!("{outside} outside the safe area (sticks out of the closed card)"),
                )
                .on_hover_text("outlined in the sketch; the closed card would not fit its envelope");
            }
            if let Some(ft) =
                diagnostics.get(&bevy::diagnostic::FrameTimeDiagnosticsPlugin::FRAME_TIME).and_then(|d| d.smoothed())
            {
                ui.separator();
                ui.label(format!("{ft:.0} ms/frame"));
            }
            if notice.visible(now) && notice.at.is_none() {
                ui.separator();
                ui.label(&notice.text);
            }
        });
    });
    // A thin line between the two views.
    if let (Some(a), Some(_)) = (layout.sketch(), layout.preview()) {
        let stroke = egui::Stroke::new(1.0, egui::Color32::from_gray(90));
        let painter = ctx.layer_painter(egui::LayerId::background());
        if layout.canvas().width() >= layout.canvas().height() {
            painter.vline(a.max.x, a.min.y..=a.max.y, stroke);
        } else {
            painter.hline(a.min.x..=a.max.x, a.max.y, stroke);
        }
    }
    // Zoom buttons in the preview's corner (touch screens have no wheel; a pinch opens the card).
    // (Not while a GIF is recorded from the preview.)
    if let Some(r) = layout.preview().filter(|_| recording.is_none()) {
        egui::Area::new(egui::Id::new("preview zoom")).fixed_pos(egui::pos2(r.max.x - 104.0, r.max.y - 48.0)).show(
            &ctx,
            |ui| {
                ui.horizontal(|ui| {
                    if ui
                        .add(egui::Button::new(egui::RichText::new(" + ").size(18.0)))
                        .on_hover_text("zoom in (Ctrl+wheel)")
                        .clicked()
                    {
                        actions.write(Action::ZoomPreview(1.25));
                    }
                    if ui
                        .add(egui::Button::new(egui::RichText::new(" − ").size(18.0)))
                        .on_hover_text("zoom out")
                        .clicked()
                    {
                        actions.write(Action::ZoomPreview(0.8));
                    }
                });
            },
        );
    }
    if notice.visible(now)
        && let Some(at) = notice.at
        && let Some(view) = SketchView::of(&layout, &doc)
    {
        let p = view.to_screen(at);
        egui::Area::new(egui::Id::new("refusal")).fixed_pos(egui::pos2(p.x + 8.0, p.y + 8.0)).show(&ctx, |ui| {
            egui::Frame::popup(ui.style()).fill(egui::Color32::from_rgb(120, 20, 20)).show(ui, |ui| {
                ui.set_max_width(320.0);
                ui.colored_label(egui::Color32::WHITE, &notice.text);
                if let Some(fix) = &notice.fix
                    && ui.button(&fix.label).on_hover_text("the smallest move after which it folds").clicked()
                {
                    edits.write(fix.edit.clone());
                }
            });
        });
    }
    Ok(())
}

fn card_screen(
    mut contexts: EguiContexts,
    mut panel: ResMut<super::card::CardPanel>,
    mut units: ResMut<super::card::Units>,
    doc: Res<Doc>,
    mut edits: MessageWriter<super::doc::Edit>,
) -> Result {
    if !panel.open {
        return Ok(());
    }
    let ctx = contexts.ctx_mut()?.clone();
    for e in super::card::show(&ctx, &mut panel, &mut units, &doc) {
        edits.write(e);
    }
    Ok(())
}

fn folder_screen(
    mut contexts: EguiContexts,
    mut chooser: ResMut<super::folder::FolderChooser>,
    mut actions: MessageReader<Action>,
    dir: Res<DataDir>,
    mut notice: ResMut<Notice>,
    time: Res<Time>,
) -> Result {
    if actions.read().any(|a| *a == Action::ChooseFolder) {
        chooser.open = !chooser.open;
    }
    if !chooser.open {
        return Ok(());
    }
    let ctx = contexts.ctx_mut()?.clone();
    if let Some(text) = super::folder::show(&ctx, &mut chooser, &dir.0) {
        *notice = Notice::status(text, time.elapsed_secs());
    }
    Ok(())
}

fn gallery_screen(
    mut contexts: EguiContexts,
    mut gallery: ResMut<super::gallery::Gallery>,
    dir: Res<DataDir>,
    doc: Res<Doc>,
    mut edits: MessageWriter<super::doc::Edit>,
    mut screen: ResMut<NextState<Screen>>,
) -> Result {
    let ctx = contexts.ctx_mut()?.clone();
    let (opened, stay) = super::gallery::show(&ctx, &mut gallery, &dir, &doc);
    for e in opened {
        edits.write(e);
    }
    if !stay {
        screen.set(Screen::Design);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One egui pass of `events` on `ctx`; whether egui then asks for another frame.
    fn pass_asks_for_repaint(ctx: &egui::Context, events: Vec<egui::Event>, t: f64) -> bool {
        let input = egui::RawInput { events, time: Some(t), ..Default::default() };
        let mut out = ctx.run_ui(input, |ui| {
            ui.label("status: 17 ms/frame");
        });
        // No painter here: the font texture is not uploaded anywhere.
        out.textures_delta.clear();
        ctx.has_requested_repaint()
    }

    #[test]
    fn a_modifiers_event_every_frame_keeps_egui_repainting_unless_unchanged_ones_are_dropped() {
        // As bevy_egui 0.42 feeds egui: the same ModifiersChanged(NONE) each frame.
        let every_frame = || vec![egui::Event::ModifiersChanged(egui::Modifiers::NONE)];
        let ctx = egui::Context::default();
        for i in 0..4 {
            pass_asks_for_repaint(&ctx, every_frame(), i as f64 * 0.1);
        }
        assert!(
            pass_asks_for_repaint(&ctx, every_frame(), 0.5),
            "egui takes the repeated event as input and asks for a repaint (the cause of issue 17's busy idle)"
        );
        let ctx = egui::Context::default();
        let mut last = egui::Modifiers::NONE;
        let mut asked = vec![];
        for i in 0..6 {
            let mut ev = every_frame();
            drop_repeated_modifiers(&mut ev, &mut last);
            asked.push(pass_asks_for_repaint(&ctx, ev, i as f64 * 0.1));
        }
        assert_eq!(asked[3..], [false, false, false], "filtered, a still UI stops asking for frames: {asked:?}");
    }

    #[test]
    fn only_changes_of_the_modifiers_are_passed_on() {
        use egui::{Event, Modifiers};
        let mut last = Modifiers::NONE;
        let mut ev = vec![Event::ModifiersChanged(Modifiers::NONE), Event::Text("a".into())];
        drop_repeated_modifiers(&mut ev, &mut last);
        assert_eq!(ev, vec![Event::Text("a".into())], "unchanged: dropped, other events kept");
        let mut ev = vec![Event::ModifiersChanged(Modifiers::CTRL)];
        drop_repeated_modifiers(&mut ev, &mut last);
        assert_eq!(ev, vec![Event::ModifiersChanged(Modifiers::CTRL)], "Ctrl pressed: passed on");
        assert_eq!(last, Modifiers::CTRL, "remembered");
        let mut ev = vec![Event::ModifiersChanged(Modifiers::CTRL)];
        drop_repeated_modifiers(&mut ev, &mut last);
        assert!(ev.is_empty(), "Ctrl still held: nothing new");
        let mut ev = vec![Event::ModifiersChanged(Modifiers::NONE)];
        drop_repeated_modifiers(&mut ev, &mut last);
        assert_eq!(ev, vec![Event::ModifiersChanged(Modifiers::NONE)], "Ctrl released: passed on");
        let mut ev = vec![Event::WindowFocused(false), Event::ModifiersChanged(Modifiers::NONE)];
        drop_repeated_modifiers(&mut ev, &mut last);
        assert_eq!(ev.len(), 2, "after a lost focus the state is passed on even if unchanged: {ev:?}");
    }
}

//! The kiosk's egui screens: a touch-sized toolbar with "Make my card", the ticket shown large,
//! the attract screen's invitation, problems for the visitor, and the operator screen (queue
//! with thumbnails, re-export, delete, profile and flavour, quit) behind the key chord. All
//! they do is write [`KioskCmd`]s and [`Action`]s; the logic is in [`super::kiosk`].

use super::doc::{Action, Doc, Notice, Selection};
use super::gallery;
use super::input::{Layout, SketchView};
use super::kiosk::{self, CHORD, Kiosk, KioskCmd, KioskState, QueueEntry, Settings};
use super::mode::{Operator, Screen};
use super::opening::Opening;
use super::tools::{Tool, ToolKind};
use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};
use foldlings_core::fabrication::ProfileName;
use foldlings_export::Flavor;
use std::path::PathBuf;
use std::time::SystemTime;

pub fn plugin(app: &mut App) {
    app.init_resource::<OperatorView>().add_systems(EguiPrimaryContextPass, screens).add_systems(Update, fill_monitor);
}

/// Cover the primary monitor: its size and position (which works without a window manager),
/// then borderless fullscreen (which needs one). Once, as soon as the monitor is known.
fn fill_monitor(
    monitors: Query<&bevy::window::Monitor, With<bevy::window::PrimaryMonitor>>,
    mut windows: Query<&mut Window, With<bevy::window::PrimaryWindow>>,
    mut done: Local<bool>,
) {
    if *done {
        return;
    }
    let (Ok(m), Ok(mut w)) = (monitors.single(), windows.single_mut()) else { return };
    *done = true;
    if m.physical_width > 0 && m.physical_height > 0 {
        w.position = bevy::window::WindowPosition::At(m.physical_position);
        w.resolution.set_physical_resolution(m.physical_width, m.physical_height);
    }
    w.mode = bevy::window::WindowMode::BorderlessFullscreen(bevy::window::MonitorSelection::Primary);
}

/// The operator screen's list (read when it opens and after each change).
#[derive(Resource, Default)]
struct OperatorView {
    entries: Option<Vec<(QueueEntry, gallery::Entry)>>,
    all_days: bool,
    confirm_delete: Option<PathBuf>,
    was_open: bool,
}

const MAKE: egui::Color32 = egui::Color32::from_rgb(30, 140, 60);

fn style(ctx: &egui::Context) {
    ctx.global_style_mut(|s| {
        use egui::{FontId, TextStyle};
        s.text_styles.insert(TextStyle::Button, FontId::proportional(22.0));
        s.text_styles.insert(TextStyle::Body, FontId::proportional(20.0));
        s.text_styles.insert(TextStyle::Heading, FontId::proportional(24.0));
        s.text_styles.insert(TextStyle::Small, FontId::proportional(15.0));
        s.spacing.button_padding = egui::vec2(14.0, 10.0);
        s.spacing.interact_size = egui::vec2(48.0, 52.0);
        s.spacing.item_spacing = egui::vec2(10.0, 8.0);
        s.spacing.icon_width = 26.0;
        // No blinking cursor: each blink would draw frames without end (ui.rs, issue 17).
        s.visuals.text_cursor.blink = false;
    });
}

#[allow(clippy::too_many_arguments)]
fn screens(
    mut contexts: EguiContexts,
    state: Res<KioskState>,
    on: Res<State<Screen>>,
    operator_screen: Res<State<Operator>>,
    kiosk: Res<Kiosk>,
    doc: Res<Doc>,
    tool: Res<Tool>,
    selection: Res<Selection>,
    opening: Res<Opening>,
    notice: Res<Notice>,
    time: Res<Time>,
    mut layout: ResMut<Layout>,
    mut actions: MessageWriter<Action>,
    mut cmds: MessageWriter<KioskCmd>,
    mut view: ResMut<OperatorView>,
    mut styled: Local<bool>,
) -> Result {
    let ctx = contexts.ctx_mut()?.clone();
    if !*styled {
        style(&ctx);
        *styled = true;
    }
    let screen = ctx.viewport_rect();
    if *on.get() == Screen::Attract {
        if layout.top != 0.0 || layout.bottom != 0.0 {
            layout.top = 0.0;
            layout.bottom = 0.0;
        }
        attract_overlay(&ctx, screen, &doc, time.elapsed_secs());
    } else {
        design_frame(
            &ctx,
            &state,
            &doc,
            &tool,
            &selection,
            &opening,
            &notice,
            time.elapsed_secs(),
            &mut layout,
            &mut actions,
            &mut cmds,
        );
    }
    if *on.get() == Screen::Ticket
        && let Some(t) = &state.ticket
    {
        egui::Modal::new(egui::Id::new("ticket")).show(&ctx, |ui| {
            ui.set_width(560.0);
            ui.vertical_centered(|ui| {
                ui.label(egui::RichText::new("Your card is on its way!").size(30.0));
                ui.add_space(8.0);
                ui.label(egui::RichText::new("Your ticket number").size(22.0));
                ui.label(egui::RichText::new(kiosk::label(t.number)).size(150.0).strong().color(egui::Color32::YELLOW));
                ui.label(egui::RichText::new("Show this number at the desk to collect your card.").size(22.0));
                ui.add_space(16.0);
                ui.horizontal(|ui| {
                    if ui.button("Back to my card").clicked() {
                        cmds.write(KioskCmd::BackToCard);
                    }
                    if ui
                        .add(
                            egui::Button::new(egui::RichText::new("I'm done — new card").color(egui::Color32::WHITE))
                                .fill(MAKE),
                        )
                        .clicked()
                    {
                        cmds.write(KioskCmd::NewVisitor);
                    }
                });
            });
        });
    }
    let operating = *operator_screen.get() == Operator::Open;
    if operating {
        if !view.was_open {
            view.entries = None;
            view.confirm_delete = None;
        }
        operator(&ctx, screen, &state, &kiosk, &mut view, &mut cmds);
    }
    view.was_open = operating;
    Ok(())
}

fn attract_overlay(ctx: &egui::Context, screen: egui::Rect, doc: &Doc, now: f32) {
    let painter = ctx.layer_painter(egui::LayerId::new(egui::Order::Foreground, egui::Id::new("attract")));
    let band = egui::Rect::from_min_max(egui::pos2(screen.min.x, screen.max.y - 200.0), screen.max);
    painter.rect_filled(band, 0.0, egui::Color32::from_black_alpha(170));
    painter.text(
        band.center() - egui::vec2(0.0, 36.0),
        egui::Align2::CENTER_CENTER,
        "Make your own pop-up card!",
        egui::FontId::proportional(56.0),
        egui::Color32::WHITE,
    );
    // A gentle pulse on the invitation.
    let a = (0.65 + 0.35 * (now * 2.5).sin()).clamp(0.0, 1.0);
    let c = egui::Color32::from_rgba_unmultiplied(255, 220, 90, (a * 255.0) as u8);
    painter.text(
        band.center() + egui::vec2(0.0, 40.0),
        egui::Align2::CENTER_CENTER,
        "Tap anywhere to start",
        egui::FontId::proportional(38.0),
        c,
    );
    if let Some(name) = &doc.design.name {
        painter.text(
            screen.min + egui::vec2(24.0, 24.0),
            egui::Align2::LEFT_TOP,
            format!("Example: {name}"),
            egui::FontId::proportional(26.0),
            egui::Color32::from_gray(220),
        );
    }
    ctx.request_repaint();
}

#[allow(clippy::too_many_arguments)]
fn design_frame(
    ctx: &egui::Context,
    state: &KioskState,
    doc: &Doc,
    tool: &Tool,
    selection: &Selection,
    opening: &Opening,
    notice: &Notice,
    now: f32,
    layout: &mut Layout,
    actions: &mut MessageWriter<Action>,
    cmds: &mut MessageWriter<KioskCmd>,
) {
    let mut root = egui::Ui::new(
        ctx.clone(),
        "kiosk frame".into(),
        egui::UiBuilder::new().layer_id(egui::LayerId::background()).max_rect(ctx.viewport_rect()),
    );
    let bar = egui::Panel::top("kiosk toolbar").show(&mut root, |ui| {
        ui.add_space(4.0);
        ui.horizontal_wrapped(|ui| {
            // The drawing tools first (a visitor starts by drawing), Select last.
            let kinds = ToolKind::ALL.into_iter().filter(|k| *k != ToolKind::Select);
            for k in kinds.chain([ToolKind::Select]) {
                // Without the keyboard shortcut.
                let name = k.name();
                if ui.selectable_label(tool.kind() == k, egui::RichText::new(name).size(24.0)).clicked() {
                    actions.write(Action::Tool(k));
                }
            }
            ui.separator();
            if ui.add_enabled(!doc.undo.is_empty(), egui::Button::new("Undo")).clicked() {
                actions.write(Action::Undo);
            }
            if ui.add_enabled(!doc.redo.is_empty(), egui::Button::new("Redo")).clicked() {
                actions.write(Action::Redo);
            }
            if ui.add_enabled(selection.0.is_some(), egui::Button::new("Delete")).clicked() {
                actions.write(Action::DeleteSelected);
            }
            ui.separator();
            let label = if opening.target > 45.0 { "Close" } else { "Open" };
            if ui.button(label).clicked() {
                actions.write(Action::ToggleOpen);
            }
            ui.separator();
            let make =
                egui::Button::new(egui::RichText::new("Make my card").size(28.0).strong().color(egui::Color32::WHITE))
                    .fill(MAKE)
                    .min_size(egui::vec2(220.0, 56.0));
            if ui.add_enabled(!doc.design.features.is_empty(), make).clicked() {
                cmds.write(KioskCmd::MakeCard);
            }
        });
        ui.add_space(4.0);
    });
    let status = egui::Panel::bottom("kiosk status").show(&mut root, |ui| {
        ui.horizontal_centered(|ui| {
            let text = if notice.visible(now) {
                notice.text.clone()
            } else if doc.design.features.is_empty() {
                "Draw on the card with your finger: pick a tool at the top. Two fingers open and close the card.".into()
            } else {
                let n = doc.design.features.len();
                format!("{n} shape{} — drag in the 3D view to turn the card", if n == 1 { "" } else { "s" })
            };
            ui.label(egui::RichText::new(text).size(18.0));
        });
    });
    let (top, bottom) = (bar.response.rect.height().round(), status.response.rect.height().round());
    if (layout.top - top).abs() > 0.5 || (layout.bottom - bottom).abs() > 0.5 {
        layout.top = top;
        layout.bottom = bottom;
    }
    if notice.visible(now)
        && let Some(at) = notice.at
        && let Some(view) = SketchView::of(layout, doc)
    {
        let p = view.to_screen(at);
        egui::Area::new(egui::Id::new("kiosk refusal")).fixed_pos(egui::pos2(p.x + 8.0, p.y + 8.0)).show(ctx, |ui| {
            egui::Frame::popup(ui.style()).fill(egui::Color32::from_rgb(120, 20, 20)).show(ui, |ui| {
                ui.set_max_width(360.0);
                ui.colored_label(egui::Color32::WHITE, "That shape does not fold — try another.");
            });
        });
    }
    if let Some(p) = &state.problem {
        egui::Modal::new(egui::Id::new("kiosk problem")).show(ctx, |ui| {
            ui.set_max_width(640.0);
            ui.label(egui::RichText::new(p).size(24.0).color(egui::Color32::from_rgb(255, 150, 150)));
            ui.add_space(8.0);
            if ui.button("OK").clicked() {
                cmds.write(KioskCmd::BackToCard);
            }
        });
    }
}

fn refresh(view: &mut OperatorView, kiosk: &Kiosk) {
    let entries = kiosk::queue(&kiosk.export_dir)
        .into_iter()
        .map(|q| {
            let thumb = q.design.as_ref().map(gallery::thumb).unwrap_or_default();
            let g =
                gallery::Entry { path: Some(q.design_path.clone()), name: q.name(), design: q.design.clone(), thumb };
            (q, g)
        })
        .collect();
    view.entries = Some(entries);
}

fn clock(t: SystemTime) -> String {
    let s = t.duration_since(SystemTime::UNIX_EPOCH).map_or(0, |d| d.as_secs()) % 86_400;
    format!("{:02}:{:02} UTC", s / 3600, s % 3600 / 60)
}

fn operator(
    ctx: &egui::Context,
    screen: egui::Rect,
    state: &KioskState,
    kiosk: &Kiosk,
    view: &mut OperatorView,
    cmds: &mut MessageWriter<KioskCmd>,
) {
    if view.entries.is_none() {
        refresh(view, kiosk);
    }
    let now = SystemTime::now();
    egui::Modal::new(egui::Id::new("operator")).show(ctx, |ui| {
        ui.set_width((screen.width() - 80.0).max(300.0));
        ui.set_height((screen.height() - 80.0).max(300.0));
        ui.horizontal(|ui| {
            ui.heading("Operator");
            ui.label(egui::RichText::new(format!("({CHORD} opens and closes this screen)")).small());
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                if ui
                    .add(
                        egui::Button::new(egui::RichText::new("Quit the kiosk").color(egui::Color32::WHITE))
                            .fill(egui::Color32::from_rgb(150, 30, 30)),
                    )
                    .clicked()
                {
                    cmds.write(KioskCmd::Quit);
                }
                if ui.button("Close").clicked() {
                    cmds.write(KioskCmd::CloseOperator);
                }
            });
        });
        ui.separator();
        let mut s: Settings = kiosk.settings;
        ui.horizontal_wrapped(|ui| {
            ui.label("Profile:");
            for kind in ProfileName::ALL {
                let p = kind.limits();
                ui.selectable_value(&mut s.profile, kind, p.name).on_hover_text(p.about);
            }
            ui.separator();
            ui.label("Cutter file:");
            for f in Flavor::ALL {
                ui.selectable_value(&mut s.flavor, f, f.name());
            }
        });
        if s != kiosk.settings {
            cmds.write(KioskCmd::SetSettings(s));
        }
        ui.label(
            egui::RichText::new(format!(
                "Export folder: {} — idle reset after {} min — {} tickets since start",
                kiosk.export_dir.display(),
                kiosk.idle.as_secs() / 60,
                state.tickets
            ))
            .small(),
        );
        if let Some(m) = &state.operator_message {
            ui.label(egui::RichText::new(m).color(egui::Color32::YELLOW));
        }
        ui.separator();
        ui.horizontal(|ui| {
            ui.label(egui::RichText::new("Queue").strong());
            if ui.checkbox(&mut view.all_days, "all days").changed() {
                view.entries = None;
            }
            if ui.button("Refresh").clicked() {
                view.entries = None;
            }
        });
        let entries = view.entries.clone().unwrap_or_default();
        let shown: Vec<_> = entries.iter().filter(|(q, _)| view.all_days || q.today(now)).collect();
        if shown.is_empty() {
            ui.label("No designs yet today.");
        }
        egui::ScrollArea::vertical().auto_shrink([false, false]).show(ui, |ui| {
            for (q, g) in shown {
                ui.horizontal(|ui| {
                    let (rect, _) = ui.allocate_exact_size(egui::vec2(96.0, 96.0), egui::Sense::hover());
                    gallery::paint_thumb(ui, rect, g);
                    ui.vertical(|ui| {
                        ui.label(
                            egui::RichText::new(format!("No. {}  {}", kiosk::label(q.number), q.name()))
                                .size(24.0)
                                .strong(),
                        );
                        let made = if q.cutters.is_empty() {
                            "left on screen (no cutter file yet)".to_string()
                        } else {
                            format!("{} cutter file(s)", q.cutters.len())
                        };
                        ui.label(egui::RichText::new(format!("{} — {made}", clock(q.modified))).small());
                        if let Err(e) = &q.design {
                            ui.colored_label(egui::Color32::LIGHT_RED, e.to_string());
                        }
                        ui.horizontal(|ui| {
                            let again = if q.cutters.is_empty() { "Export" } else { "Re-export" };
                            if ui
                                .add_enabled(q.design.is_ok(), egui::Button::new(again))
                                .on_hover_text("A new cutter file with the current profile and flavour")
                                .clicked()
                            {
                                cmds.write(KioskCmd::Reexport(q.design_path.clone()));
                                view.entries = None;
                            }
                            if view.confirm_delete.as_ref() == Some(&q.design_path) {
                                if ui
                                    .add(egui::Button::new("Really delete").fill(egui::Color32::from_rgb(150, 30, 30)))
                                    .clicked()
                                {
                                    cmds.write(KioskCmd::Delete(q.design_path.clone()));
                                    view.confirm_delete = None;
                                    view.entries = None;
                                }
                                if ui.button("Keep").clicked() {
                                    view.confirm_delete = None;
                                }
                            } else if ui.button("Delete").clicked() {
                                view.confirm_delete = Some(q.design_path.clone());
                            }
                        });
                    });
                });
                ui.separator();
            }
        });
    });
}

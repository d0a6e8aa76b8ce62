//! The first-run guide: four short steps — draw a box across the fold, open and close the card,
//! draw a freeform shape, export — each ticked off by watching the world (a new box spanning the
//! middle fold, the opening angle moving, a new freeform feature, an export written), never by
//! a "next" button. Skippable; once done or skipped a flag file in the data folder keeps it
//! away for good. In kiosk mode every visitor gets it (and nothing is remembered).

use super::doc::{Doc, LastExport};
use super::opening::Opening;
use super::schedule::AppSet;
use bevy::prelude::*;
use foldlings_core::design::{Design, FeatureSpec};
use std::path::{Path, PathBuf};

/// The file whose existence means "the guide was done or skipped".
pub const FLAG_FILE: &str = "guide-seen";

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    DrawBox,
    OpenCard,
    Freeform,
    Export,
    /// All four done: a last "well done" until closed.
    Done,
}

impl Step {
    /// The steps to do, in order.
    pub const TODO: [Step; 4] = [Step::DrawBox, Step::OpenCard, Step::Freeform, Step::Export];

    pub fn next(self) -> Step {
        match self {
            Step::DrawBox => Step::OpenCard,
            Step::OpenCard => Step::Freeform,
            Step::Freeform => Step::Export,
            Step::Export | Step::Done => Step::Done,
        }
    }

    pub fn title(self) -> &'static str {
        match self {
            Step::DrawBox => "Draw a box across the fold",
            Step::OpenCard => "Open and close the card",
            Step::Freeform => "Draw a freeform shape",
            Step::Export => "Export it",
            Step::Done => "Well done!",
        }
    }

    /// How to do it (kiosk wording differs where the kiosk has other buttons).
    pub fn how(self, kiosk: bool) -> &'static str {
        match (self, kiosk) {
            (Step::DrawBox, _) => {
                "With the Box tool, drag a rectangle that crosses the dashed middle line of the card. It pops up in the 3D view."
            }
            (Step::OpenCard, true) => {
                "Tap Close and Open, or pinch the screen with two fingers, and watch the card fold."
            }
            (Step::OpenCard, false) => {
                "Press Space or move the angle slider (or pinch with two fingers) and watch it fold."
            }
            (Step::Freeform, _) => {
                "Pick Freeform and draw one shape in a single stroke, across the fold or on your box."
            }
            (Step::Export, true) => "Tap \"Make my card\": your card goes to the cutter under a ticket number.",
            (Step::Export, false) => "Open Export and choose \"SVG for a cutter\" (or FOLD) to write the file.",
            (Step::Done, true) => "Your card is on its way to the cutter.",
            (Step::Done, false) => "You know the basics. The gallery has more examples to learn from.",
        }
    }
}

/// What the guide watches.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Observed {
    /// Box features that span the card's middle fold.
    pub fold_boxes: usize,
    pub freeforms: usize,
    /// The opening angle asked for (degrees).
    pub angle: f32,
    /// Exports written since start.
    pub exports: u64,
}

/// Degrees the opening angle has to move for "open and close the card".
pub const ANGLE_MOVE: f32 = 30.0;

pub fn observe(design: &Design, angle: f32, exports: u64) -> Observed {
    let fold = design.card.height / 2.0;
    let fold_boxes = design
        .features
        .iter()
        .filter(|f| matches!(f, FeatureSpec::Box { from, to } if from[1].min(to[1]) < fold - 0.5 && from[1].max(to[1]) > fold + 0.5))
        .count();
    let freeforms = design.features.iter().filter(|f| matches!(f, FeatureSpec::Freeform { .. })).count();
    Observed { fold_boxes, freeforms, angle, exports }
}

/// Whether `step` is done: something happened since it began (`base`).
pub fn satisfied(step: Step, base: &Observed, now: &Observed) -> bool {
    match step {
        Step::DrawBox => now.fold_boxes > base.fold_boxes,
        Step::OpenCard => (now.angle - base.angle).abs() >= ANGLE_MOVE,
        Step::Freeform => now.freeforms > base.freeforms,
        Step::Export => now.exports > base.exports,
        Step::Done => false,
    }
}

#[derive(Resource, Clone, Debug, Default)]
pub struct Guide {
    /// The step shown; `None`: hidden.
    pub step: Option<Step>,
    /// The world when the step began (set on the first frame of each step).
    pub baseline: Option<Observed>,
    /// Where to remember that the guide was done or skipped (`None`: kiosk, never remembered).
    pub flag: Option<PathBuf>,
    /// Kiosk wording.
    pub kiosk: bool,
    /// Exports seen since start.
    pub exports: u64,
}

pub fn flag_path(data_dir: &Path) -> PathBuf {
    data_dir.join(FLAG_FILE)
}

/// Whether the guide was done or skipped before.
pub fn seen(data_dir: &Path) -> bool {
    super::store::exists(&flag_path(data_dir))
}

impl Guide {
    /// The guide at start: in normal mode shown unless seen before; in kiosk mode hidden until
    /// a visitor starts ([`Guide::restart`]).
    pub fn at_start(data_dir: &Path, kiosk: bool) -> Guide {
        if kiosk {
            return Guide { kiosk: true, ..Guide::default() };
        }
        let step = (!seen(data_dir)).then_some(Step::DrawBox);
        Guide { step, flag: Some(flag_path(data_dir)), ..Guide::default() }
    }

    /// From the first step again (a new kiosk visitor).
    pub fn restart(&mut self) {
        self.step = Some(Step::DrawBox);
        self.baseline = None;
    }

    pub fn hide(&mut self) {
        self.step = None;
        self.baseline = None;
    }

    pub fn shown(&self) -> bool {
        self.step.is_some()
    }

    /// Never again (outside the kiosk). A flag that cannot be written is a message.
    fn remember(&self, how: &str) -> Result<(), String> {
        let Some(p) = &self.flag else { return Ok(()) };
        // A file in the data folder (desktop), a local-storage key (browser).
        super::store::write(p, how.as_bytes()).map_err(|e| format!("cannot remember the guide in {}: {e}", p.display()))
    }
}

/// The guide's buttons.
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GuideCmd {
    Skip,
    /// Close the final "well done".
    Close,
}

pub fn plugin(app: &mut App) {
    app.init_resource::<Guide>()
        .add_message::<GuideCmd>()
        .add_systems(Update, (guide_cmds, advance).chain().after(AppSet::Solve).before(AppSet::Visuals));
}

fn guide_cmds(
    mut cmds: MessageReader<GuideCmd>,
    mut guide: ResMut<Guide>,
    mut notice: ResMut<super::doc::Notice>,
    time: Res<Time>,
) {
    for c in cmds.read() {
        let how = match c {
            GuideCmd::Skip => "skipped",
            GuideCmd::Close => "done",
        };
        guide.hide();
        if let Err(e) = guide.remember(how) {
            *notice = super::doc::Notice::status(e, time.elapsed_secs());
        }
    }
}

/// Tick off the current step when the world shows it was done.
fn advance(mut guide: ResMut<Guide>, doc: Res<Doc>, opening: Res<Opening>, last: Res<LastExport>) {
    if last.is_changed() && !last.is_added() {
        guide.exports += 1;
    }
    let Some(step) = guide.step else { return };
    let now = observe(&doc.design, opening.target, guide.exports);
    let Some(base) = guide.baseline else {
        guide.baseline = Some(now);
        return;
    };
    if satisfied(step, &base, &now) {
        let next = step.next();
        guide.step = Some(next);
        guide.baseline = Some(now);
        if next == Step::Done {
            // Done counts as seen at once (even if the window is never closed).
            let _ = guide.remember("done");
        }
    }
}

/// The guide's window (top right, below the toolbar).
pub fn ui_plugin(app: &mut App) {
    // Not over the gallery, the kiosk's attract and ticket screens or the operator's screen.
    app.add_systems(bevy_egui::EguiPrimaryContextPass, show.run_if(super::mode::designing));
}

fn show(
    mut contexts: bevy_egui::EguiContexts,
    guide: Res<Guide>,
    layout: Res<super::input::Layout>,
    mut cmds: MessageWriter<GuideCmd>,
) -> Result {
    use bevy_egui::egui;
    let Some(step) = guide.step else { return Ok(()) };
    let ctx = contexts.ctx_mut()?.clone();
    let big = if guide.kiosk { 1.4 } else { 1.0 };
    egui::Window::new("Getting started")
        .id(egui::Id::new("guide"))
        .collapsible(false)
        .resizable(false)
        // Top right, over the empty sky of the 3D view, clear of the sketch; on a narrow
        // (portrait) screen, where the preview sits below the sketch, at the bottom over it.
        .anchor(
            if layout.canvas().width() < layout.canvas().height() {
                egui::Align2::RIGHT_BOTTOM
            } else {
                egui::Align2::RIGHT_TOP
            },
            if layout.canvas().width() < layout.canvas().height() {
                [-8.0, -(super::input::STATUS_PX + 8.0)]
            } else {
                [-12.0, layout.top + 10.0]
            },
        )
        .default_width(330.0 * big)
        .show(&ctx, |ui| {
            ui.set_max_width(330.0 * big);
            for (k, s) in Step::TODO.iter().enumerate() {
                let done = step == Step::Done || Step::TODO.iter().position(|t| *t == step).is_some_and(|cur| k < cur);
                let mark = if done {
                    "✔"
                } else if *s == step {
                    "➡"
                } else {
                    "  "
                };
                let text = egui::RichText::new(format!("{mark} {}. {}", k + 1, s.title())).size(15.0 * big);
                let text = if *s == step {
                    text.strong().color(egui::Color32::YELLOW)
                } else if done {
                    text.color(egui::Color32::LIGHT_GREEN)
                } else {
                    text
                };
                ui.label(text);
            }
            ui.separator();
            if step == Step::Done {
                ui.label(egui::RichText::new(step.title()).size(18.0 * big).strong());
            }
            ui.label(egui::RichText::new(step.how(guide.kiosk)).size(14.0 * big));
            ui.add_space(4.0);
            ui.horizontal(|ui| {
                if step == Step::Done {
                    if ui.button(egui::RichText::new("Close").size(15.0 * big)).clicked() {
                        cmds.write(GuideCmd::Close);
                    }
                } else if ui.button(egui::RichText::new("Skip the guide").size(14.0 * big)).clicked() {
                    cmds.write(GuideCmd::Skip);
                }
            });
        });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_ticked_off_by_what_changed_since_they_began() {
        let mut d = Design::new(148.0, 210.0);
        let base = observe(&d, 90.0, 0);
        // A box that does not cross the fold does not count.
        d.features.push(FeatureSpec::Box { from: [20.0, 20.0], to: [60.0, 60.0] });
        assert!(!satisfied(Step::DrawBox, &base, &observe(&d, 90.0, 0)), "a box away from the fold");
        d.features.push(FeatureSpec::Box { from: [40.0, 80.0], to: [100.0, 130.0] });
        assert!(satisfied(Step::DrawBox, &base, &observe(&d, 90.0, 0)), "a box across the fold");
        let b2 = observe(&d, 90.0, 0);
        assert!(!satisfied(Step::OpenCard, &b2, &observe(&d, 80.0, 0)), "a small nudge is not opening");
        assert!(satisfied(Step::OpenCard, &b2, &observe(&d, 0.0, 0)), "closing it counts");
        assert!(!satisfied(Step::Freeform, &b2, &b2));
        d.features.push(FeatureSpec::Freeform { points: vec![[50.0, 90.0], [60.0, 95.0], [55.0, 100.0]] });
        assert!(satisfied(Step::Freeform, &b2, &observe(&d, 90.0, 0)));
        assert!(satisfied(Step::Export, &b2, &observe(&d, 90.0, 1)));
        assert!(!satisfied(Step::Done, &b2, &observe(&d, 0.0, 9)), "done stays done");
        assert_eq!(Step::TODO.iter().fold(Step::DrawBox, |s, _| s.next()), Step::Done);
    }

    #[test]
    fn shown_until_seen_except_in_the_kiosk() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(Guide::at_start(dir.path(), false).step, Some(Step::DrawBox), "first run: shown");
        let g = Guide::at_start(dir.path(), false);
        g.remember("skipped").unwrap();
        assert!(seen(dir.path()));
        assert_eq!(Guide::at_start(dir.path(), false).step, None, "not again");
        let mut k = Guide::at_start(dir.path(), true);
        assert_eq!(k.step, None, "kiosk: waits for a visitor");
        k.restart();
        assert_eq!(k.step, Some(Step::DrawBox), "every visitor gets it");
        assert!(k.flag.is_none(), "the kiosk remembers nothing");
    }
}

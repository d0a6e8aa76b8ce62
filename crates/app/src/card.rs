//! The card panel (toolbar **Card**): the card's size — presets by folded size, or a custom open
//! sheet — in millimetres or inches, and the fabrication profile new drawing keeps to.
//!
//! A resize keeps every feature where it is relative to the central fold and the centre line
//! (`edit::resize`) and is refused, naming the feature, when one would leave the card. Like
//! every edit it is one undo step.

use super::doc::{Doc, Edit};
use bevy::prelude::*;
use bevy_egui::egui;
use foldlings_core::fabrication::{MM_PER_INCH, PRESETS, ProfileName};
use foldlings_core::geom;

/// The units lengths are shown and typed in.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Units {
    #[default]
    Mm,
    Inch,
}

impl Units {
    /// A length in these units from millimetres.
    pub fn from_mm(self, mm: f64) -> f64 {
        match self {
            Units::Mm => mm,
            Units::Inch => mm / MM_PER_INCH,
        }
    }

    /// Millimetres from a length in these units.
    pub fn to_mm(self, v: f64) -> f64 {
        match self {
            Units::Mm => v,
            Units::Inch => v * MM_PER_INCH,
        }
    }

    pub fn suffix(self) -> &'static str {
        match self {
            Units::Mm => "mm",
            Units::Inch => "in",
        }
    }

    /// A length for people: whole millimetres (one decimal when needed), inches to 1/100.
    pub fn show(self, mm: f64) -> String {
        match self {
            Units::Mm if (mm - mm.round()).abs() < 0.05 => format!("{:.0} mm", mm),
            Units::Mm => format!("{:.1} mm", mm),
            Units::Inch => format!("{:.2} in", self.from_mm(mm)),
        }
    }

    /// A card's open sheet and folded size, e.g. `148 × 420 mm open (148 × 210 mm folded)`.
    pub fn card(self, width: f64, height: f64) -> String {
        let n = |mm: f64| self.show(mm).trim_end_matches(self.suffix()).trim().to_string();
        format!(
            "{} × {} {u} open ({} × {} {u} folded)",
            n(width),
            n(height),
            n(width),
            n(height / 2.0),
            u = self.suffix()
        )
    }
}

/// The panel's state: open or not, and the custom size being typed (in mm).
#[derive(Resource, Default, Debug, Clone)]
pub struct CardPanel {
    pub open: bool,
    /// The custom size fields (open sheet, mm); refilled from the design when it changes size.
    pub width: f64,
    pub height: f64,
    seen: Option<(f64, f64)>,
}

/// The panel, when open; returns the edits asked for.
pub fn show(ctx: &egui::Context, panel: &mut CardPanel, units: &mut Units, doc: &Doc) -> Vec<Edit> {
    let mut edits = vec![];
    let card = doc.design.card;
    if panel.seen != Some((card.width, card.height)) {
        panel.seen = Some((card.width, card.height));
        panel.width = card.width;
        panel.height = card.height;
    }
    let mut open = panel.open;
    egui::Window::new("Card").open(&mut open).resizable(false).collapsible(false).show(ctx, |ui| {
        ui.horizontal(|ui| {
            ui.label("Units:");
            ui.selectable_value(units, Units::Mm, "millimetres");
            ui.selectable_value(units, Units::Inch, "inches");
        });
        ui.label(units.card(card.width, card.height));
        ui.separator();
        ui.label("Presets (folded size):");
        ui.horizontal_wrapped(|ui| {
            for p in PRESETS {
                let c = p.card();
                let current = (c.width - card.width).abs() < 0.01 && (c.height - card.height).abs() < 0.01;
                let hover = units.card(c.width, c.height);
                if ui.selectable_label(current, p.label).on_hover_text(hover).clicked() && !current {
                    edits.push(Edit::Resize { width: c.width, height: c.height });
                }
            }
        });
        ui.separator();
        ui.horizontal(|ui| {
            ui.label("Open sheet:");
            let (speed, decimals) = match units {
                Units::Mm => (1.0, 1),
                Units::Inch => (0.05, 2),
            };
            for v in [&mut panel.width, &mut panel.height] {
                let mut shown = units.from_mm(*v);
                let field = egui::DragValue::new(&mut shown)
                    .speed(speed)
                    .max_decimals(decimals)
                    .suffix(format!(" {}", units.suffix()));
                if ui.add(field).changed() {
                    *v = units.to_mm(shown);
                }
            }
            let changed =
                (panel.width - card.width).abs() > geom::EPS || (panel.height - card.height).abs() > geom::EPS;
            if ui
                .add_enabled(changed, egui::Button::new("Resize"))
                .on_hover_text("features keep their place about the central fold")
                .clicked()
            {
                edits.push(Edit::Resize { width: panel.width, height: panel.height });
            }
        });
        ui.separator();
        ui.label("Made by (limits new drawing keeps to):");
        for kind in ProfileName::ALL {
            let p = kind.limits();
            let current = doc.design.profile.known() == Some(kind);
            let text = format!(
                "{} — {}; shortest edge {}, cut to fold {}",
                p.name,
                p.about,
                units.show(p.min_edge),
                units.show(p.cut_fold)
            );
            if ui.radio(current, text).clicked() && !current {
                edits.push(Edit::SetProfile(kind));
            }
        }
    });
    panel.open = open;
    edits
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_convert_and_read_in_either_unit() {
        assert!((Units::Inch.to_mm(1.0) - 25.4).abs() < 1e-12, "an inch is 25.4 mm");
        assert!((Units::Inch.from_mm(Units::Inch.to_mm(5.5)) - 5.5).abs() < 1e-12, "there and back");
        assert_eq!(Units::Mm.to_mm(12.5), 12.5, "millimetres stay");
        assert_eq!(Units::Mm.show(148.0), "148 mm");
        assert_eq!(Units::Mm.show(0.5), "0.5 mm");
        assert_eq!(Units::Inch.show(107.95), "4.25 in");
        assert_eq!(Units::Mm.card(148.0, 420.0), "148 × 420 mm open (148 × 210 mm folded)");
        assert_eq!(Units::Inch.card(107.95, 279.4), "4.25 × 11.00 in open (4.25 × 5.50 in folded)");
    }
}

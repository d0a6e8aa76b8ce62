//! The gallery: the user's designs (one JSON file each in `designs/` of the data folder) with
//! thumbnails, and the built-in examples. New, open, rename, duplicate, delete. The file
//! operations are plain functions (tested headless); the screen is egui.

use super::doc::{self, DataDir, Doc, EXAMPLES, Edit};
use super::store;
use foldlings_core::design::{Design, DesignError};
use foldlings_core::model::{Model, Orientation};
use std::path::{Path, PathBuf};

pub fn designs_dir(data_dir: &Path) -> PathBuf {
    data_dir.join("designs")
}

/// One design in the gallery.
#[derive(Clone, Debug)]
pub struct Entry {
    /// `None`: a built-in example.
    pub path: Option<PathBuf>,
    pub name: String,
    pub design: Result<Design, DesignError>,
    /// Thumbnail: triangles of each paper plane in sheet mm (vertices, indices), by orientation.
    pub thumb: Vec<(Vec<[f32; 2]>, Vec<u16>, Orientation)>,
}

pub fn thumb(d: &Design) -> Vec<(Vec<[f32; 2]>, Vec<u16>, Orientation)> {
    let Ok(m) = Model::solve(d) else { return vec![] };
    m.paper()
        .filter_map(|p| {
            let (v, i) = super::triangulate::triangulate(&m.graph.face_rings(p, 0.5))?;
            Some((v, i, m.planes[p].orientation))
        })
        .collect()
}

fn entry(path: Option<PathBuf>, fallback: &str, design: Result<Design, DesignError>) -> Entry {
    let name = design.as_ref().ok().and_then(|d| d.name.clone()).unwrap_or_else(|| fallback.to_string());
    let thumb = design.as_ref().map(thumb).unwrap_or_default();
    Entry { path, name, design, thumb }
}

/// The user's designs (sorted by file name), then the examples.
pub fn list(data_dir: &Path) -> Vec<Entry> {
    let files = store::list(&designs_dir(data_dir), "json");
    let mut out: Vec<Entry> = files
        .into_iter()
        .map(|p| {
            let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            let d = store::load_design(&p);
            entry(Some(p), &stem, d)
        })
        .collect();
    for (name, json) in EXAMPLES {
        out.push(entry(None, name, Design::from_json(json)));
    }
    out
}

/// A free file name in the designs folder for `stem`.
fn free_path(data_dir: &Path, stem: &str) -> PathBuf {
    let dir = designs_dir(data_dir);
    let mut p = dir.join(format!("{stem}.json"));
    let mut n = 2;
    while store::exists(&p) {
        p = dir.join(format!("{stem}-{n}.json"));
        n += 1;
    }
    p
}

/// Save `design` as a new gallery file (named after the design).
pub fn add(data_dir: &Path, design: &Design) -> std::io::Result<PathBuf> {
    let p = free_path(data_dir, &doc::slug(design));
    doc::save_to(&p, design)?;
    Ok(p)
}

/// A new empty card (A5 portrait, 148 × 210 mm).
pub fn new_design(data_dir: &Path) -> std::io::Result<(PathBuf, Design)> {
    let mut d = Design::new(148.0, 210.0);
    d.name = Some("Untitled".into());
    add(data_dir, &d).map(|p| (p, d))
}

/// Why a gallery file operation failed; its words are the gallery's message.
#[derive(Debug)]
pub enum GalleryError {
    /// The design file does not load.
    Load(DesignError),
    /// The design file could not be written.
    Save(std::io::Error),
    /// The file at the path could not be removed.
    Delete(PathBuf, std::io::Error),
}

impl std::fmt::Display for GalleryError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GalleryError::Load(e) => e.fmt(f),
            GalleryError::Save(e) => e.fmt(f),
            GalleryError::Delete(p, e) => write!(f, "cannot delete {}: {e}", p.display()),
        }
    }
}

impl std::error::Error for GalleryError {}

pub fn duplicate(data_dir: &Path, path: &Path) -> Result<PathBuf, GalleryError> {
    let mut d = store::load_design(path).map_err(GalleryError::Load)?;
    d.name = Some(format!("{} copy", d.name.as_deref().unwrap_or("card")));
    add(data_dir, &d).map_err(GalleryError::Save)
}

pub fn rename(path: &Path, name: &str) -> Result<(), GalleryError> {
    let mut d = store::load_design(path).map_err(GalleryError::Load)?;
    let name = name.trim();
    d.name = (!name.is_empty()).then(|| name.to_string());
    doc::save_to(path, &d).map_err(GalleryError::Save)
}

pub fn delete(path: &Path) -> Result<(), GalleryError> {
    store::remove(path).map_err(|e| GalleryError::Delete(path.to_path_buf(), e))
}

/// The gallery's contents (egui); it is on screen in [`crate::mode::Screen::Gallery`].
#[derive(bevy::prelude::Resource, Default)]
pub struct Gallery {
    pub entries: Option<Vec<Entry>>,
    /// Entry being renamed and the text so far.
    pub renaming: Option<(PathBuf, String)>,
    pub message: Option<String>,
}

impl Gallery {
    pub fn refresh(&mut self, data_dir: &Path) {
        self.entries = Some(list(data_dir));
    }
}

/// Draw the gallery; returns the edits to apply and whether it stays open (false: closed, or a
/// design was opened).
pub fn show(ctx: &bevy_egui::egui::Context, g: &mut Gallery, dir: &DataDir, doc: &Doc) -> (Vec<Edit>, bool) {
    use bevy_egui::egui;
    let mut edits = vec![];
    if g.entries.is_none() {
        g.refresh(&dir.0);
    }
    let mut open = true;
    let mut stay = true;
    let mut refresh = false;
    egui::Window::new("Gallery")
        .open(&mut open)
        .collapsible(false)
        .resizable(true)
        .default_size([760.0, 560.0])
        .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            ui.horizontal(|ui| {
                if ui.button(egui::RichText::new("+ New card").size(16.0)).clicked() {
                    match new_design(&dir.0) {
                        Ok((p, d)) => {
                            edits.push(Edit::Open { design: d, file: Some(p) });
                            stay = false;
                        }
                        Err(e) => g.message = Some(format!("cannot create a design: {e}")),
                    }
                    refresh = true;
                }
                if let Some(m) = &g.message {
                    ui.label(m);
                }
            });
            ui.separator();
            egui::ScrollArea::vertical().show(ui, |ui| {
                let entries = g.entries.clone().unwrap_or_default();
                ui.horizontal_wrapped(|ui| {
                    for e in &entries {
                        ui.group(|ui| {
                            ui.set_width(160.0);
                            ui.vertical(|ui| {
                                let (rect, resp) =
                                    ui.allocate_exact_size(egui::vec2(150.0, 150.0), egui::Sense::click());
                                paint_thumb(ui, rect, e);
                                let current = e.path.is_some() && e.path == doc.file;
                                let title =
                                    if e.path.is_none() { format!("{} (example)", e.name) } else { e.name.clone() };
                                ui.label(egui::RichText::new(title).strong().color(if current {
                                    egui::Color32::YELLOW
                                } else {
                                    egui::Color32::LIGHT_GRAY
                                }));
                                let mut open_it = resp.clicked();
                                ui.horizontal_wrapped(|ui| {
                                    open_it |= ui.button("Open").clicked();
                                    if let Some(p) = &e.path {
                                        if ui.button("Rename").clicked() {
                                            g.renaming = Some((p.clone(), e.name.clone()));
                                        }
                                        if ui.button("Duplicate").clicked() {
                                            if let Err(m) = duplicate(&dir.0, p) {
                                                g.message = Some(m.to_string());
                                            }
                                            refresh = true;
                                        }
                                        if ui.button("Delete").clicked() {
                                            if let Err(m) = delete(p) {
                                                g.message = Some(m.to_string());
                                            }
                                            refresh = true;
                                        }
                                    }
                                });
                                if let Some((rp, text)) = &mut g.renaming
                                    && Some(&*rp) == e.path.as_ref()
                                {
                                    let r = ui.text_edit_singleline(text);
                                    if r.lost_focus() || ui.button("OK").clicked() {
                                        let (rp, text) = (rp.clone(), text.clone());
                                        match rename(&rp, &text) {
                                            Ok(()) if doc.file.as_ref() == Some(&rp) => edits.push(Edit::Rename(text)),
                                            Ok(()) => {}
                                            Err(m) => g.message = Some(m.to_string()),
                                        }
                                        g.renaming = None;
                                        refresh = true;
                                    }
                                }
                                if open_it {
                                    match (&e.design, &e.path) {
                                        (Ok(d), Some(p)) => {
                                            edits.push(Edit::Open { design: d.clone(), file: Some(p.clone()) })
                                        }
                                        // An example opens as a new gallery copy, so it can be changed.
                                        (Ok(d), None) => match add(&dir.0, d) {
                                            Ok(p) => edits.push(Edit::Open { design: d.clone(), file: Some(p) }),
                                            Err(err) => g.message = Some(format!("cannot copy the example: {err}")),
                                        },
                                        (Err(m), _) => g.message = Some(m.to_string()),
                                    }
                                    if !edits.is_empty() {
                                        stay = false;
                                        refresh = true;
                                    }
                                }
                            });
                        });
                    }
                });
            });
        });
    if refresh {
        g.refresh(&dir.0);
    }
    (edits, open && stay)
}

pub fn paint_thumb(ui: &bevy_egui::egui::Ui, rect: bevy_egui::egui::Rect, e: &Entry) {
    use bevy_egui::egui;
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 4.0, egui::Color32::from_gray(40));
    let Ok(d) = &e.design else {
        painter.text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            "cannot read",
            egui::FontId::proportional(13.0),
            egui::Color32::LIGHT_RED,
        );
        return;
    };
    let (w, h) = (d.card.width as f32, d.card.height as f32);
    let s = ((rect.width() - 10.0) / w).min((rect.height() - 10.0) / h);
    let o = rect.center() - egui::vec2(w * s / 2.0, h * s / 2.0);
    let to = |p: &[f32; 2]| egui::pos2(o.x + p[0] * s, o.y + p[1] * s);
    painter.rect_filled(egui::Rect::from_min_size(o, egui::vec2(w * s, h * s)), 0.0, egui::Color32::from_gray(70));
    let mut mesh = egui::Mesh::default();
    for (verts, idx, orient) in &e.thumb {
        let c = match orient {
            Orientation::Vertical => egui::Color32::from_rgb(178, 206, 242),
            Orientation::Horizontal => egui::Color32::from_rgb(250, 214, 168),
        };
        let base = mesh.vertices.len() as u32;
        for v in verts {
            mesh.colored_vertex(to(v), c);
        }
        mesh.indices.extend(idx.iter().map(|&i| base + u32::from(i)));
    }
    painter.add(egui::Shape::mesh(mesh));
}

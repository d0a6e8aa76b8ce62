//! Where exports go, and the small folder chooser (toolbar **Folder…**).
//!
//! Exports (SVG, FOLD, PNG) are written to, in order: `$FOLDLINGS_EXPORT_DIR`; the folder the
//! user picked (remembered in `export-folder` in the data folder); the documents folder
//! (`$XDG_DOCUMENTS_DIR/Foldlings`, else `~/Documents/Foldlings`) when the app runs on its usual
//! data folder; else `exports/` in the data folder (tests, `FOLDLINGS_DATA_DIR`). The chooser
//! walks folders inside the app (no desktop dialog, so it works the same on every platform and in
//! kiosk mode's locked window) and refuses a folder it cannot write to, saying why.

use bevy_egui::egui;
use std::path::{Path, PathBuf};

/// The file in the data folder that remembers the picked folder.
pub const PICK_FILE: &str = "export-folder";

/// The folder exports go to (see the module documentation).
pub fn export_dir(data_dir: &Path) -> PathBuf {
    if let Some(d) = std::env::var_os("FOLDLINGS_EXPORT_DIR").filter(|d| !d.is_empty()) {
        return PathBuf::from(d);
    }
    if let Some(p) = picked(data_dir) {
        return p;
    }
    if data_dir == super::store::data_dir()
        && std::env::var_os("FOLDLINGS_DATA_DIR").is_none()
        && let Some(docs) = documents_dir()
    {
        return docs.join("Foldlings");
    }
    data_dir.join("exports")
}

/// The folder the user picked, if it is remembered.
pub fn picked(data_dir: &Path) -> Option<PathBuf> {
    let s = std::fs::read_to_string(data_dir.join(PICK_FILE)).ok()?;
    let p = PathBuf::from(s.trim());
    (!s.trim().is_empty() && p.is_absolute()).then_some(p)
}

/// `$XDG_DOCUMENTS_DIR`, else `~/Documents` when it exists.
pub fn documents_dir() -> Option<PathBuf> {
    if let Some(d) = std::env::var_os("XDG_DOCUMENTS_DIR").filter(|d| !d.is_empty()) {
        return Some(PathBuf::from(d));
    }
    let home = std::env::var_os("HOME").or_else(|| std::env::var_os("USERPROFILE"))?;
    let docs = PathBuf::from(home).join("Documents");
    docs.is_dir().then_some(docs)
}

/// The folders directly inside `dir`, sorted by name, hidden ones left out.
pub fn subfolders(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| rd.filter_map(|e| e.ok()).map(|e| e.path()).filter(|p| p.is_dir()).collect())
        .unwrap_or_default();
    out.retain(|p| p.file_name().is_some_and(|n| !n.to_string_lossy().starts_with('.')));
    out.sort();
    out
}

/// Why [`choose`] refused a folder; its words are the chooser's message.
#[derive(Debug)]
pub enum FolderError {
    /// Not an absolute path.
    NotFullPath(PathBuf),
    /// A file is there.
    NotAFolder(PathBuf),
    /// The folder could not be made.
    Make(PathBuf, std::io::Error),
    /// The folder does not take a file.
    Write(PathBuf, std::io::Error),
    /// The data folder could not be made.
    DataDir(std::io::Error),
    /// The choice could not be written into the data folder.
    Remember(std::io::Error),
}

impl std::fmt::Display for FolderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FolderError::NotFullPath(d) => write!(f, "{} is not a full path (start it with /)", d.display()),
            FolderError::NotAFolder(d) => write!(f, "{} is a file, not a folder", d.display()),
            FolderError::Make(d, e) => write!(f, "cannot make the folder {}: {e}", d.display()),
            FolderError::Write(d, e) => write!(f, "cannot write in {}: {e}", d.display()),
            FolderError::DataDir(e) => e.fmt(f),
            FolderError::Remember(e) => write!(f, "cannot remember the folder: {e}"),
        }
    }
}

impl std::error::Error for FolderError {}

/// Make `dir` the export folder: it is created if missing and must take a file; the choice is
/// remembered in the data folder. Errors say what is wrong, and nothing is remembered then.
pub fn choose(data_dir: &Path, dir: &Path) -> Result<PathBuf, FolderError> {
    if !dir.is_absolute() {
        return Err(FolderError::NotFullPath(dir.to_path_buf()));
    }
    if dir.exists() && !dir.is_dir() {
        return Err(FolderError::NotAFolder(dir.to_path_buf()));
    }
    std::fs::create_dir_all(dir).map_err(|e| FolderError::Make(dir.to_path_buf(), e))?;
    let probe = dir.join(".foldlings-write-test");
    std::fs::write(&probe, b"").map_err(|e| FolderError::Write(dir.to_path_buf(), e))?;
    let _ = std::fs::remove_file(&probe);
    std::fs::create_dir_all(data_dir).map_err(FolderError::DataDir)?;
    foldlings_export::write_atomic(&data_dir.join(PICK_FILE), dir.to_string_lossy().as_bytes())
        .map_err(FolderError::Remember)?;
    Ok(dir.to_path_buf())
}

/// Forget the picked folder (back to the default).
pub fn reset(data_dir: &Path) {
    let _ = std::fs::remove_file(data_dir.join(PICK_FILE));
}

/// The chooser's state.
#[derive(bevy::prelude::Resource, Default, Debug, Clone)]
pub struct FolderChooser {
    pub open: bool,
    /// The folder being looked at, and the path field's text.
    pub at: Option<PathBuf>,
    pub text: String,
    pub message: Option<String>,
}

/// The chooser window, when open. Returns a notice to show when a folder was chosen.
pub fn show(ctx: &egui::Context, st: &mut FolderChooser, data_dir: &Path) -> Option<String> {
    let at = st.at.clone().unwrap_or_else(|| export_dir(data_dir));
    if st.at.is_none() {
        st.text = at.to_string_lossy().into_owned();
        st.at = Some(at.clone());
    }
    let mut chosen = None;
    let mut open = st.open;
    egui::Window::new("Export folder").open(&mut open).collapsible(false).default_width(420.0).show(ctx, |ui| {
        ui.label(format!("Exports now go to {}", export_dir(data_dir).display()));
        ui.horizontal(|ui| {
            let field = ui.add(egui::TextEdit::singleline(&mut st.text).desired_width(300.0));
            if (field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter))) || ui.button("Go").clicked() {
                st.at = Some(PathBuf::from(st.text.trim()));
            }
        });
        ui.horizontal(|ui| {
            if let Some(up) = at.parent()
                && ui.button("⬆ Up").clicked()
            {
                st.at = Some(up.to_path_buf());
                st.text = up.to_string_lossy().into_owned();
            }
            if let Some(docs) = documents_dir()
                && ui.button("Documents").clicked()
            {
                st.text = docs.to_string_lossy().into_owned();
                st.at = Some(docs);
            }
        });
        egui::ScrollArea::vertical().max_height(220.0).show(ui, |ui| {
            let subs = subfolders(&at);
            if subs.is_empty() {
                ui.weak(if at.is_dir() {
                    "(no folders inside)"
                } else {
                    "(this folder does not exist yet: it is made when chosen)"
                });
            }
            for s in subs {
                let name = s.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                if ui.button(format!("📁 {name}")).clicked() {
                    st.text = s.to_string_lossy().into_owned();
                    st.at = Some(s);
                }
            }
        });
        ui.horizontal(|ui| {
            if ui.button("Use this folder").clicked() {
                match choose(data_dir, &at) {
                    Ok(p) => {
                        chosen = Some(format!("exports go to {}", p.display()));
                        st.message = None;
                    }
                    Err(e) => st.message = Some(e.to_string()),
                }
            }
            if ui.button("Default").on_hover_text("the documents folder").clicked() {
                reset(data_dir);
                st.at = None;
                chosen = Some(format!("exports go to {}", export_dir(data_dir).display()));
            }
        });
        if let Some(m) = &st.message {
            ui.colored_label(egui::Color32::from_rgb(220, 80, 80), m);
        }
    });
    st.open = open && chosen.is_none();
    if !st.open {
        st.at = None;
    }
    chosen
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_picked_folder_is_made_remembered_and_used_and_bad_picks_are_refused() {
        let data = tempfile::tempdir().expect("temp dir");
        let target = tempfile::tempdir().expect("temp dir");
        assert_eq!(export_dir(data.path()), data.path().join("exports"), "a test data folder exports into itself");
        let pick = target.path().join("cards").join("2026");
        assert_eq!(choose(data.path(), &pick).unwrap(), pick, "a missing folder is made");
        assert!(pick.is_dir(), "made");
        assert_eq!(export_dir(data.path()), pick, "remembered and used");
        let file = target.path().join("note.txt");
        std::fs::write(&file, "x").unwrap();
        let e = choose(data.path(), &file).expect_err("a file is not a folder");
        assert!(matches!(&e, FolderError::NotAFolder(p) if *p == file), "{e:?}");
        assert!(e.to_string().contains("is a file"), "{e}");
        let e = choose(data.path(), Path::new("relative/dir")).expect_err("relative");
        assert!(matches!(e, FolderError::NotFullPath(_)), "{e:?}");
        assert!(e.to_string().contains("full path"), "{e}");
        assert_eq!(export_dir(data.path()), pick, "a refused pick changes nothing");
        std::fs::create_dir_all(pick.join("sub")).unwrap();
        std::fs::create_dir_all(pick.join(".hidden")).unwrap();
        assert_eq!(subfolders(&pick), vec![pick.join("sub")], "hidden folders are left out");
        reset(data.path());
        assert_eq!(export_dir(data.path()), data.path().join("exports"), "reset goes back to the default");
    }
}

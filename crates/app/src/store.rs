//! Where the app keeps its designs, and how exports reach the user.
//!
//! On the desktop these are files in the data folder (written atomically) and exports are
//! files in the export folder. In a browser (wasm32) the same paths are keys of
//! `window.localStorage` (`foldlings/autosave.json`, `foldlings/designs/NAME.json`, …) and an
//! export is downloaded (a Blob behind an `<a download>` click). The app's code uses paths
//! either way; only this module knows the difference.
//!
//! Errors are `io::Error`s with a message a person can read: a full or blocked browser storage
//! says so, and the design in memory is kept.

use foldlings_core::design::{Design, DesignError};
use std::io;
use std::path::{Path, PathBuf};

/// Read a design (autosave, gallery entry). Errors name the path, as [`Design::load`] does.
pub fn load_design(path: &Path) -> Result<Design, DesignError> {
    let text = read(path).map_err(|e| DesignError::Io(format!("{}: {e}", path.display())))?;
    Design::from_json(&text)
}

/// A design's JSON, creating its folder on the desktop.
pub fn save_design(path: &Path, design: &Design) -> io::Result<()> {
    write(path, design.to_json().as_bytes())
}

/// Hand an export to the user: a file written in its folder (desktop) or a download named
/// after the file (browser). `Ok` is the status line's text.
pub fn deliver(path: &Path, mime: &str, bytes: &[u8]) -> Result<String, String> {
    imp::deliver(path, mime, bytes)
}

pub use imp::{available, exists, list, read, remove, write};

#[cfg(not(target_arch = "wasm32"))]
mod imp {
    use super::*;

    /// Files always work on the desktop (failures are per file).
    pub fn available() -> Result<(), String> {
        Ok(())
    }

    pub fn read(path: &Path) -> io::Result<String> {
        std::fs::read_to_string(path)
    }

    /// Atomic write (a temporary file renamed over the old one), creating the folder.
    pub fn write(path: &Path, bytes: &[u8]) -> io::Result<()> {
        if let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(d)?;
        }
        foldlings_export::write_atomic(path, bytes)
    }

    pub fn exists(path: &Path) -> bool {
        path.exists()
    }

    pub fn remove(path: &Path) -> io::Result<()> {
        std::fs::remove_file(path)
    }

    /// The files in `dir` (not below it) ending in `.ext`, sorted.
    pub fn list(dir: &Path, ext: &str) -> Vec<PathBuf> {
        let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
            .map(|rd| {
                rd.filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.extension().is_some_and(|x| x == ext))
                    .collect()
            })
            .unwrap_or_default();
        files.sort();
        files
    }

    pub fn deliver(path: &Path, _mime: &str, bytes: &[u8]) -> Result<String, String> {
        match write(path, bytes) {
            Ok(()) => Ok(format!("saved {}", path.display())),
            Err(e) => Err(format!("could not save {}: {e}", path.display())),
        }
    }
}

/// The parameters of an address's query (`?floor&redraw=continuous`, with or without the `?`):
/// each name with its value (`""` for a bare name), in order.
pub fn query_params(search: &str) -> Vec<(String, String)> {
    search
        .trim_start_matches('?')
        .split('&')
        .filter(|p| !p.is_empty())
        .map(|p| match p.split_once('=') {
            Some((k, v)) => (k.to_string(), v.to_string()),
            None => (p.to_string(), String::new()),
        })
        .collect()
}

/// In a browser, the value of the page's address parameter `name` (`index.html?name=value`;
/// `Some("")` for a bare `?name`), `None` when the address has none. Outside a browser there is no
/// address: always `None`.
pub fn page_param(name: &str) -> Option<String> {
    #[cfg(target_arch = "wasm32")]
    {
        let search = web_sys::window().and_then(|w| w.location().search().ok()).unwrap_or_default();
        query_params(&search).into_iter().find(|(k, _)| k == name).map(|(_, v)| v)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = name;
        None
    }
}

#[cfg(target_arch = "wasm32")]
mod imp {
    use super::*;
    use wasm_bindgen::JsCast;

    fn key(path: &Path) -> String {
        path.to_string_lossy().into_owned()
    }

    /// The browser's error (a `DOMException` such as `QuotaExceededError`) as text.
    fn js_text(e: &wasm_bindgen::JsValue) -> String {
        if let Some(d) = e.dyn_ref::<js_sys::Error>() {
            return String::from(d.message());
        }
        e.as_string().unwrap_or_else(|| format!("{e:?}"))
    }

    fn storage() -> io::Result<web_sys::Storage> {
        let w = web_sys::window().ok_or_else(|| io::Error::other("no browser window"))?;
        match w.local_storage() {
            Ok(Some(s)) => Ok(s),
            Ok(None) => {
                Err(io::Error::other("this browser has no local storage: designs are not kept after the page closes"))
            }
            Err(e) => Err(io::Error::other(format!(
                "the browser refuses local storage ({}): designs are not kept after the page closes",
                js_text(&e)
            ))),
        }
    }

    /// Whether designs can be kept; `Err` is the message to show.
    pub fn available() -> Result<(), String> {
        storage().map(|_| ()).map_err(|e| e.to_string())
    }

    pub fn read(path: &Path) -> io::Result<String> {
        let s = storage()?;
        match s.get_item(&key(path)) {
            Ok(Some(v)) => Ok(v),
            Ok(None) => Err(io::Error::new(io::ErrorKind::NotFound, "not in the browser's storage")),
            Err(e) => Err(io::Error::other(js_text(&e))),
        }
    }

    /// One `setItem` (atomic). A full storage is reported, and the old value stays.
    pub fn write(path: &Path, bytes: &[u8]) -> io::Result<()> {
        let text = std::str::from_utf8(bytes).map_err(|_| io::Error::other("not text"))?;
        storage()?.set_item(&key(path), text).map_err(|e| {
            let full = e.dyn_ref::<js_sys::Error>().is_some_and(|d| String::from(d.name()).contains("Quota"));
            if full {
                io::Error::other("the browser's storage is full: the design stays open here (export it, or delete designs in the gallery)")
            } else {
                io::Error::other(format!("the browser refused to store the design ({}); it stays open here", js_text(&e)))
            }
        })
    }

    pub fn exists(path: &Path) -> bool {
        storage().ok().and_then(|s| s.get_item(&key(path)).ok().flatten()).is_some()
    }

    pub fn remove(path: &Path) -> io::Result<()> {
        let s = storage()?;
        if !exists(path) {
            return Err(io::Error::new(io::ErrorKind::NotFound, "not in the browser's storage"));
        }
        s.remove_item(&key(path)).map_err(|e| io::Error::other(js_text(&e)))
    }

    /// The keys directly "in" `dir` ending in `.ext`, sorted.
    pub fn list(dir: &Path, ext: &str) -> Vec<PathBuf> {
        let Ok(s) = storage() else { return vec![] };
        let n = s.length().unwrap_or(0);
        let mut out: Vec<PathBuf> = (0..n)
            .filter_map(|i| s.key(i).ok().flatten())
            .map(PathBuf::from)
            .filter(|p| p.parent() == Some(dir) && p.extension().is_some_and(|x| x == ext))
            .collect();
        out.sort();
        out
    }

    pub fn deliver(path: &Path, mime: &str, bytes: &[u8]) -> Result<String, String> {
        let name =
            path.file_name().map_or_else(|| "foldlings-export".to_string(), |n| n.to_string_lossy().into_owned());
        download(&name, mime, bytes)
            .map(|()| format!("downloaded {name}"))
            .map_err(|e| format!("could not download {name}: {}", js_text(&e)))
    }

    fn download(name: &str, mime: &str, bytes: &[u8]) -> Result<(), wasm_bindgen::JsValue> {
        let window = web_sys::window().ok_or("no browser window")?;
        let document = window.document().ok_or("no document")?;
        let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
        let opts = web_sys::BlobPropertyBag::new();
        opts.set_type(mime);
        let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &opts)?;
        let url = web_sys::Url::create_object_url_with_blob(&blob)?;
        let a: web_sys::HtmlAnchorElement = document.create_element("a")?.dyn_into()?;
        a.set_href(&url);
        a.set_download(name);
        a.set_attribute("style", "display:none")?;
        let body = document.body().ok_or("no body")?;
        body.append_child(&a)?;
        a.click();
        body.remove_child(&a)?;
        // Free the Blob once the download has started.
        let revoke = js_sys::Function::new_with_args("u", "URL.revokeObjectURL(u)");
        let later = js_sys::Function::new_with_args("f,u", "setTimeout(function(){ f(u); }, 10000)");
        later.call2(&wasm_bindgen::JsValue::NULL, &revoke, &wasm_bindgen::JsValue::from_str(&url))?;
        Ok(())
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn an_address_query_gives_its_parameters_in_order() {
        let p = |s: &str| query_params(s).into_iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>();
        assert_eq!(p("?floor&redraw=continuous"), ["floor=", "redraw=continuous"], "bare names and values");
        assert_eq!(p("redraw=a=b"), ["redraw=a=b"], "the value is all after the first =");
        assert!(p("").is_empty() && p("?").is_empty() && p("?&").is_empty(), "no parameters: {:?}", p("?&"));
        assert_eq!(page_param("floor"), None, "outside a browser there is no address");
    }

    #[test]
    fn files_round_trip_and_list_by_extension() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path().join("designs");
        let mut design = Design::new(148.0, 210.0);
        design.name = Some("a".into());
        save_design(&d.join("b.json"), &design).unwrap();
        save_design(&d.join("a.json"), &design).unwrap();
        write(&d.join("note.txt"), b"x").unwrap();
        assert_eq!(list(&d, "json"), vec![d.join("a.json"), d.join("b.json")], "sorted, .json only");
        assert_eq!(load_design(&d.join("a.json")).unwrap(), design);
        assert!(exists(&d.join("a.json")));
        remove(&d.join("a.json")).unwrap();
        assert!(!exists(&d.join("a.json")));
        assert!(remove(&d.join("a.json")).is_err(), "removing a missing design is an error");
        let e = load_design(&d.join("missing.json")).unwrap_err().to_string();
        assert!(e.contains("missing.json"), "the error names the file: {e}");
        assert!(list(&dir.path().join("nowhere"), "json").is_empty());
    }

    #[test]
    fn deliver_writes_the_file_and_says_where() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("exports/card.svg");
        let msg = deliver(&p, "image/svg+xml", b"<svg/>").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"<svg/>");
        assert!(msg.starts_with("saved ") && msg.contains("card.svg"), "{msg}");
        let blocked = dir.path().join("exports/card.svg/inside.svg");
        assert!(deliver(&blocked, "image/svg+xml", b"x").unwrap_err().starts_with("could not save"));
    }
}

/// `$FOLDLINGS_DATA_DIR`, else `$XDG_DATA_HOME/foldlings`, else `~/.local/share/foldlings`.
/// In a browser: `foldlings`, the prefix of the app's keys in local storage.
pub fn data_dir() -> PathBuf {
    if cfg!(target_arch = "wasm32") {
        return PathBuf::from("foldlings");
    }
    if let Some(d) = std::env::var_os("FOLDLINGS_DATA_DIR").filter(|d| !d.is_empty()) {
        return PathBuf::from(d);
    }
    if let Some(d) = std::env::var_os("XDG_DATA_HOME").filter(|d| !d.is_empty()) {
        return PathBuf::from(d).join("foldlings");
    }
    let home = std::env::var_os("HOME").map_or_else(|| PathBuf::from("."), PathBuf::from);
    home.join(".local/share/foldlings")
}

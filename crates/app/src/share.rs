//! Sharing a card like a phone app, and opening what others share.
//!
//! - **Links**: the whole design in the URL fragment ([`foldlings_core::link`]): nothing leaves
//!   the device until the person sends the link. Opening one ([`OpenLink`]: the command line's
//!   `foldlings 'https://…#d=…'`, or a browser page opened at such an address or given one in
//!   its address bar while open) adds the card to
//!   the gallery as a new entry and opens it. A damaged or oversized link, or one whose card does
//!   not fold, opens nothing, changes nothing, and says why in the status bar. Before the link's
//!   card replaces an open design that lives only in the autosave, that design is kept as a
//!   gallery entry too: nothing is lost.
//! - **Share** (Export menu): on the desktop the link is copied to the system clipboard
//!   (arboard); in a browser the PNG of the 3D card and the SVG go to the Web Share API where
//!   `navigator.canShare({files})` says it can take them (a phone's share sheet), else they are
//!   downloaded and the link copied to the clipboard.
//! - **GIF** (Export menu): the card opening from closed to flat and back, recorded from the 3D
//!   preview by [`super::render::Recorder`], saved to the export folder (downloaded in a browser).

use super::doc::{DataDir, Doc, EXAMPLES, Edit, NOTICE_SECS, Notice, slug};
use super::mode::Screen;
use super::schedule::AppSet;
use bevy::prelude::*;
use foldlings_core::design::Design;
use foldlings_core::link;
use std::path::{Path, PathBuf};

/// Open this link as a new gallery entry.
#[derive(Message, Clone, Debug, PartialEq)]
pub struct OpenLink(pub String);

/// A link to open once the app has started (the command line's, or the page's address).
#[derive(Resource, Clone, Debug)]
pub struct StartLink(pub String);

/// The Export menu's sharing commands (handled where there is a window and a renderer).
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub enum ShareAction {
    /// Copy the card's link (desktop) or share its pictures (browser).
    Share,
    /// Record the opening as a GIF.
    Gif,
}

/// Seconds of the GIF the Export menu records.
pub const APP_GIF_SECONDS: f32 = 2.0;

/// What opening a link did.
#[derive(Debug, Clone, PartialEq)]
pub struct Opened {
    pub design: Design,
    /// The new gallery entry.
    pub file: PathBuf,
    /// The open design, kept as a gallery entry first because it lived only in the autosave.
    pub kept: Option<PathBuf>,
}

/// Open a link against the open document: decode it, check that its card folds, keep the open
/// design if only the autosave holds it, and add the link's card to the gallery. `Err` is the
/// message to show; then nothing was written.
pub fn open_link(data_dir: &Path, doc: &Doc, text: &str) -> Result<Opened, String> {
    let mut design = link::decode(text).map_err(|e| format!("could not open the link: {e}. Nothing was changed."))?;
    foldlings_core::Model::solve(&design)
        .map_err(|r| format!("could not open the link: its card does not fold ({r}). Nothing was changed."))?;
    if design.name.as_deref().is_none_or(|n| n.trim().is_empty()) {
        design.name = Some("Shared card".into());
    }
    let unsaved = doc.file.is_none()
        && !doc.design.features.is_empty()
        && !EXAMPLES.iter().any(|(_, json)| Design::from_json(json).is_ok_and(|d| d == doc.design));
    let kept = if unsaved {
        Some(super::gallery::add(data_dir, &doc.design).map_err(|e| format!("could not open the link: the open design could not be kept in the gallery first ({e}). Nothing was changed."))?)
    } else {
        None
    };
    let file = super::gallery::add(data_dir, &design).map_err(|e| {
        format!("could not open the link: the card could not be added to the gallery ({e}). Nothing was changed.")
    })?;
    Ok(Opened { design, file, kept })
}

/// Opening links (headless: no window needed).
pub fn plugin(app: &mut App) {
    app.add_message::<OpenLink>()
        .add_systems(Startup, start_link)
        .add_systems(Update, open_links.in_set(AppSet::Tools));
}

fn start_link(start: Option<Res<StartLink>>, mut links: MessageWriter<OpenLink>) {
    if let Some(s) = start {
        links.write(OpenLink(s.0.clone()));
    }
}

#[allow(clippy::too_many_arguments)]
fn open_links(
    mut links: MessageReader<OpenLink>,
    doc: Res<Doc>,
    dir: Option<Res<DataDir>>,
    mut edits: MessageWriter<Edit>,
    mut notice: ResMut<Notice>,
    time: Res<Time>,
    screen: Res<State<Screen>>,
    mut next: ResMut<NextState<Screen>>,
) {
    for OpenLink(text) in links.read() {
        let now = time.elapsed_secs();
        // Twice as long as other notices: the person arrives from another app (a message), often
        // on a page still starting, and needs to read what the link did.
        let say = |text: String| Notice { until: now + 2.0 * NOTICE_SECS, ..Notice::status(text, now) };
        let Some(dir) = dir.as_ref() else { continue };
        match open_link(&dir.0, &doc, text) {
            Ok(o) => {
                let name = o.design.name.clone().unwrap_or_default();
                let kept = o
                    .kept
                    .as_ref()
                    .map(|k| format!(" (the design open before is kept in the gallery as {})", k.display()))
                    .unwrap_or_default();
                // The status bar's words, also in the log (a browser's console: tests/web.mjs).
                let text = format!("opened “{name}” from the link as a new gallery entry{kept}");
                info!("{text} ({})", o.file.display());
                *notice = say(text);
                edits.write(Edit::Open { design: o.design, file: Some(o.file) });
                // The card is shown: the gallery, if it was open, gives way to it.
                if *screen.get() == Screen::Gallery {
                    next.set(Screen::Design);
                }
            }
            Err(e) => {
                warn!("{e}");
                *notice = say(e);
            }
        }
    }
}

/// The Export menu's Share and GIF (with a window: the clipboard, screenshots).
pub fn ui_plugin(app: &mut App) {
    app.add_message::<ShareAction>()
        .add_plugins(super::render::recorder_plugin)
        .add_systems(Update, share_actions.in_set(AppSet::Tools));
    #[cfg(not(target_arch = "wasm32"))]
    app.init_non_send::<Clipboard>();
    // A link pasted into the address bar of the open page changes only its fragment: the page
    // is not loaded again, so the fragment is looked at twice a second.
    #[cfg(target_arch = "wasm32")]
    app.add_systems(Update, watch_page_link.in_set(AppSet::Input));
}

#[cfg(target_arch = "wasm32")]
fn watch_page_link(time: Res<Time<Real>>, mut next: Local<f32>, mut links: MessageWriter<OpenLink>) {
    let now = time.elapsed_secs();
    if now < *next {
        return;
    }
    *next = now + 0.5;
    if let Some(l) = page_link() {
        links.write(OpenLink(l));
    }
}

/// The link of the open design: at the page's own address in a browser, else at
/// [`link::LINK_BASE`].
pub fn link_of(design: &Design) -> Result<String, link::LinkError> {
    match page_base() {
        Some(base) => link::encode_with_base(design, &base),
        None => link::encode(design),
    }
}

#[allow(clippy::too_many_arguments)]
fn share_actions(
    mut actions: MessageReader<ShareAction>,
    mut commands: Commands,
    doc: Res<Doc>,
    dir: Res<DataDir>,
    mut notice: ResMut<Notice>,
    time: Res<Time>,
    recording: Option<Res<super::render::Recorder>>,
    opening: Res<super::opening::Opening>,
    mut layout: ResMut<super::input::Layout>,
    #[cfg(not(target_arch = "wasm32"))] mut clipboard: NonSendMut<Clipboard>,
) {
    for a in actions.read() {
        let now = time.elapsed_secs();
        match a {
            ShareAction::Gif => {
                if recording.is_some() {
                    continue;
                }
                // The GIF is of the 3D preview: show it if only the sketch is.
                if layout.preview().is_none() {
                    layout.views = super::input::Views::Both;
                }
                let path = super::doc::export_dir(&dir.0).join(format!("{}.gif", slug(&doc.design)));
                let deliver = super::render::Deliver::Export(path);
                commands.insert_resource(super::render::Recorder::new(
                    APP_GIF_SECONDS,
                    deliver,
                    true,
                    Some(opening.target),
                ));
            }
            ShareAction::Share => {
                let link = match link_of(&doc.design) {
                    Ok(l) => l,
                    Err(e) => {
                        *notice = Notice::status(format!("cannot share a link to this card: {e}"), now);
                        continue;
                    }
                };
                info!("share link ({} characters): {link}", link.len());
                #[cfg(not(target_arch = "wasm32"))]
                {
                    let text = match clipboard.copy(&link) {
                        Ok(()) => format!(
                            "copied a link to this card to the clipboard ({} characters): paste it in a message; Foldlings opens it as a new card",
                            link.len()
                        ),
                        Err(e) => format!("could not copy the link to the clipboard ({e})"),
                    };
                    *notice = Notice::status(text, now);
                }
                #[cfg(target_arch = "wasm32")]
                web::share(&mut commands, &doc, &dir.0, &layout, link);
            }
        }
    }
}

/// The system clipboard (desktop), opened on first use. On X11 the clipboard's contents are
/// served by the program that copied them: arboard keeps a thread serving them while this
/// lives (the app's lifetime), so a paste works until something else is copied.
#[cfg(not(target_arch = "wasm32"))]
#[derive(Default)]
pub struct Clipboard(Option<arboard::Clipboard>);

#[cfg(not(target_arch = "wasm32"))]
impl Clipboard {
    pub fn copy(&mut self, text: &str) -> Result<(), String> {
        if self.0.is_none() {
            self.0 = Some(arboard::Clipboard::new().map_err(|e| format!("no clipboard: {e}"))?);
        }
        let c = self.0.as_mut().ok_or("no clipboard")?;
        c.set_text(text.to_string()).map_err(|e| e.to_string())
    }
}

/// The page's address without its fragment (browser only).
#[cfg(target_arch = "wasm32")]
pub fn page_base() -> Option<String> {
    let loc = web_sys::window()?.location();
    Some(format!("{}{}{}", loc.origin().ok()?, loc.pathname().ok()?, loc.search().ok()?))
}

#[cfg(not(target_arch = "wasm32"))]
pub fn page_base() -> Option<String> {
    None
}

/// The link the page was opened at (`#d=…`), taken out of the address bar so a reload does not
/// add the card again (browser only).
#[cfg(target_arch = "wasm32")]
pub fn page_link() -> Option<String> {
    let loc = web_sys::window()?.location();
    let hash = loc.hash().ok()?;
    if !link::is_link(&hash) {
        return None;
    }
    let forget = js_sys::Function::new_no_args("history.replaceState(null, '', location.pathname + location.search)");
    let _ = forget.call0(&wasm_bindgen::JsValue::NULL);
    Some(hash)
}

#[cfg(not(target_arch = "wasm32"))]
pub fn page_link() -> Option<String> {
    None
}

#[cfg(target_arch = "wasm32")]
mod web {
    use super::*;
    use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};

    /// Share the PNG of the 3D preview and the SVG: the Web Share API with files where the
    /// browser can (a phone's share sheet; the link goes in the text), else downloads and the
    /// link on the clipboard. Called within the click's user activation (browsers allow a share
    /// for a few seconds after a tap; the screenshot takes a few frames).
    pub fn share(
        commands: &mut Commands,
        doc: &Doc,
        data_dir: &Path,
        layout: &super::super::input::Layout,
        link: String,
    ) {
        let name = slug(&doc.design);
        let title = doc.design.name.clone().unwrap_or_else(|| "A pop-up card".into());
        let svg = foldlings_export::svg(&doc.model, doc.design.name.as_deref());
        let folder = super::super::doc::export_dir(data_dir);
        let rect = layout.preview().unwrap_or(layout.canvas());
        commands.spawn(Screenshot::primary_window()).observe(
            move |shot: On<ScreenshotCaptured>,
                  mut notice: ResMut<Notice>,
                  time: Res<Time>,
                  windows: Query<&Window, With<bevy::window::PrimaryWindow>>| {
                let scale = windows.single().map_or(1.0, |w| w.scale_factor());
                let png = shot.image.clone().try_into_dynamic().map_err(|e| format!("{e:?}")).and_then(|img| {
                    let img = img.crop_imm(
                        (rect.min.x * scale) as u32,
                        (rect.min.y * scale) as u32,
                        (rect.width() * scale) as u32,
                        (rect.height() * scale) as u32,
                    );
                    let mut out = std::io::Cursor::new(Vec::new());
                    img.to_rgb8().write_to(&mut out, image::ImageFormat::Png).map_err(|e| e.to_string())?;
                    Ok(out.into_inner())
                });
                let text = match png {
                    Ok(png) => match web_share(&png, &svg, &name, &title, &link) {
                        Ok(true) => format!("sharing {name}.png and {name}.svg"),
                        Ok(false) | Err(_) => {
                            let a =
                                super::super::store::deliver(&folder.join(format!("{name}.png")), "image/png", &png)
                                    .unwrap_or_else(|e| e);
                            let b = super::super::store::deliver(
                                &folder.join(format!("{name}.svg")),
                                "image/svg+xml",
                                svg.as_bytes(),
                            )
                            .unwrap_or_else(|e| e);
                            copy_text(&link);
                            format!("this browser cannot share files: {a}, {b}; the card's link is on the clipboard")
                        }
                    },
                    Err(e) => format!("could not read the picture to share ({e})"),
                };
                info!("{text}");
                *notice = Notice::status(text, time.elapsed_secs());
            },
        );
    }

    /// `navigator.share({files, title, text})` where `navigator.canShare({files})`; `Ok(false)`
    /// where the browser cannot share files. A share the person cancels is fine; one the browser
    /// refuses later downloads the files.
    fn web_share(png: &[u8], svg: &str, name: &str, title: &str, link: &str) -> Result<bool, wasm_bindgen::JsValue> {
        let f = js_sys::Function::new_with_args(
            "png, svg, name, title, link",
            "const files = [new File([png], name + '.png', {type: 'image/png'}), new File([svg], name + '.svg', {type: 'image/svg+xml'})];
             if (!(navigator.canShare && navigator.canShare({files}))) return false;
             navigator.share({files, title, text: title + ' (open it in Foldlings: ' + link + ')'}).catch(function (e) {
               if (e && e.name === 'AbortError') return;
               for (const file of files) {
                 const a = document.createElement('a'); a.href = URL.createObjectURL(file); a.download = file.name;
                 document.body.appendChild(a); a.click(); a.remove();
               }
             });
             return true;",
        );
        let args = js_sys::Array::of5(
            &js_sys::Uint8Array::from(png),
            &wasm_bindgen::JsValue::from_str(svg),
            &wasm_bindgen::JsValue::from_str(name),
            &wasm_bindgen::JsValue::from_str(title),
            &wasm_bindgen::JsValue::from_str(link),
        );
        Ok(f.apply(&wasm_bindgen::JsValue::NULL, &args)?.as_bool().unwrap_or(false))
    }

    /// `navigator.clipboard.writeText` (needs a secure page and focus; a refusal is ignored: the
    /// files were downloaded).
    fn copy_text(text: &str) {
        let f = js_sys::Function::new_with_args(
            "t",
            "if (navigator.clipboard) navigator.clipboard.writeText(t).catch(function () {});",
        );
        let _ = f.call1(&wasm_bindgen::JsValue::NULL, &wasm_bindgen::JsValue::from_str(text));
    }
}

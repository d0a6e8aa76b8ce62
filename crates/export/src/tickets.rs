//! The kiosk's export folder, in plain Rust (no Bevy; the app's `kiosk` module is the world
//! side): the operator's [`Settings`] in `kiosk.json`; [`write_ticket`], which gives each
//! visitor's card the next free ticket number, reserved with `create_new` (a marker in
//! `.tickets/`), so two kiosks sharing a folder never get the same number and no file is ever
//! overwritten, with file names from [`safe_name`] and [`file_in`] so a design name cannot leave
//! the folder; and the operator's queue ([`queue`], [`reexport`], [`delete`]).

use crate as export;
use crate::{Flavor, SvgError};
use foldlings_core::Refusal;
use foldlings_core::design::{Design, DesignError};
use foldlings_core::fabrication::ProfileName;
use foldlings_core::model::Model;
use serde::Serialize;
use std::io::Write as _;
use std::path::{Component, Path, PathBuf};
use std::time::SystemTime;

// ---------------------------------------------------------------------------------------------
// Errors

/// Why a ticket, a re-export or a deletion failed. Its words are the operator's and the visitor's
/// message (the kiosk shows them as they are).
#[derive(Debug)]
pub enum TicketError {
    /// A file name that is not one plain name in its folder ([`file_in`]).
    RefusedName(String),
    /// The design does not fold, so there is no cutter file.
    DoesNotFold(Refusal),
    /// The cutter SVG could not be made.
    Svg(SvgError),
    /// The export folder `dir` cannot be written ([`folder_error`]'s words).
    Folder { dir: PathBuf, error: std::io::Error },
    /// Every ticket number tried was taken.
    NoFreeNumber { dir: PathBuf },
    /// The path is not a ticketed design directly in the folder.
    NotQueued(PathBuf),
    /// A queued design file does not load.
    Load { path: PathBuf, error: DesignError },
    /// Every cutter file name tried for the design `stem` was taken.
    NoFreeName { stem: String, dir: PathBuf },
    /// A file (named as `what`) could not be removed.
    Delete { what: String, error: std::io::Error },
}

impl std::fmt::Display for TicketError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TicketError::RefusedName(name) => write!(f, "refused file name {name:?}"),
            TicketError::DoesNotFold(r) => write!(f, "the design does not fold: {r}"),
            TicketError::Svg(e) => e.fmt(f),
            TicketError::Folder { dir, error } => f.write_str(&folder_error(dir, error)),
            TicketError::NoFreeNumber { dir } => {
                write!(f, "no free ticket number in {} after {MAX_TRIES} tries", dir.display())
            }
            TicketError::NotQueued(p) => write!(f, "{} is not a design in the queue", p.display()),
            TicketError::Load { path, error } => write!(f, "{}: {error}", path.display()),
            TicketError::NoFreeName { stem, dir } => write!(f, "no free file name for {stem} in {}", dir.display()),
            TicketError::Delete { what, error } => write!(f, "cannot delete {what}: {error}"),
        }
    }
}

impl std::error::Error for TicketError {}

impl From<SvgError> for TicketError {
    fn from(e: SvgError) -> Self {
        TicketError::Svg(e)
    }
}

// ---------------------------------------------------------------------------------------------
// Settings

/// The operator's settings, kept in `kiosk.json` of the export folder (written by their names:
/// `{"profile": "laser", "flavor": "laser"}`; read by [`load_settings`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Settings {
    /// Fabrication profile (`hand`, `laser`, `plotter`), written into every design file.
    pub profile: ProfileName,
    /// SVG flavour of the cutter file (`print`, `laser`, `plotter`).
    pub flavor: Flavor,
}

impl Default for Settings {
    fn default() -> Self {
        Settings { profile: ProfileName::default(), flavor: Flavor::Print }
    }
}

/// `kiosk.json` as written, before its names are read: [`load_settings`] decides, once, what
/// an unknown one means.
mod written {
    #[derive(Debug, serde::Deserialize)]
    pub struct Settings {
        pub profile: String,
        pub flavor: String,
    }
}

pub const SETTINGS_FILE: &str = "kiosk.json";

/// The settings in `dir`: the defaults when there is no file; a broken file gives the
/// defaults and a message saying so, and so does an unknown name (case and spaces around a name
/// do not matter) for its setting, keeping the other.
pub fn load_settings(dir: &Path) -> (Settings, Option<String>) {
    let p = dir.join(SETTINGS_FILE);
    match std::fs::read_to_string(&p) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => (Settings::default(), None),
        Err(e) => (Settings::default(), Some(format!("cannot read {}: {e}; using the defaults", p.display()))),
        Ok(text) => match serde_json::from_str::<written::Settings>(&text) {
            Ok(w) => match (ProfileName::parse(&w.profile), Flavor::parse(&w.flavor)) {
                (Some(profile), Some(flavor)) => (Settings { profile, flavor }, None),
                (profile, flavor) => {
                    let n = Settings { profile: profile.unwrap_or_default(), flavor: flavor.unwrap_or(Flavor::Print) };
                    let why = format!(
                        "{}: unknown profile or flavour in {w:?}; using {} / {}",
                        p.display(),
                        n.profile,
                        n.flavor
                    );
                    (n, Some(why))
                }
            },
            Err(e) => (Settings::default(), Some(format!("{} is broken ({e}); using the defaults", p.display()))),
        },
    }
}

/// Write the settings (the only file the kiosk replaces: it is the operator's, not a design).
pub fn save_settings(dir: &Path, s: &Settings) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let text = serde_json::to_string_pretty(s).map_err(std::io::Error::other)?;
    export::write_atomic(&dir.join(SETTINGS_FILE), text.as_bytes())
}

// ---------------------------------------------------------------------------------------------
// Tickets and file names

/// Hidden folder of ticket reservations (one empty file per number ever given out).
pub const TICKETS: &str = ".tickets";
/// Longest name part of a file name (ASCII characters).
pub const NAME_MAX: usize = 24;
/// Ticket numbers tried before giving up (a folder full of foreign files).
const MAX_TRIES: u32 = 10_000;

/// A ticket number as shown and as it starts file names: at least three digits.
pub fn label(n: u32) -> String {
    format!("{n:03}")
}

/// The name part of a file name: ASCII letters and digits (lower case) with single dashes
/// between words, at most [`NAME_MAX`] long; `card` when nothing is left. No dots, slashes,
/// NULs or other characters a file system or a cutter's software might read as a path.
pub fn safe_name(name: &str) -> String {
    let mut s = String::new();
    let mut gap = false;
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            if gap && !s.is_empty() {
                if s.len() + 2 > NAME_MAX {
                    break;
                }
                s.push('-');
            }
            gap = false;
            s.push(c.to_ascii_lowercase());
            if s.len() >= NAME_MAX {
                break;
            }
        } else {
            gap = true;
        }
    }
    if s.is_empty() { "card".into() } else { s }
}

/// `dir/name`, refused unless `name` is one plain file name (no separators, `..`, root or NUL).
pub fn file_in(dir: &Path, name: &str) -> Result<PathBuf, TicketError> {
    let mut parts = Path::new(name).components();
    let plain = matches!(parts.next(), Some(Component::Normal(_))) && parts.next().is_none();
    if !plain || name.contains(['/', '\\', '\0']) || name.starts_with('.') {
        return Err(TicketError::RefusedName(name.into()));
    }
    Ok(dir.join(name))
}

/// The ticket number a file name starts with: digits followed by `-`, `.` or nothing.
pub fn ticket_number(file_name: &str) -> Option<u32> {
    let digits = file_name.bytes().take_while(u8::is_ascii_digit).count();
    let rest = &file_name[digits..];
    if digits == 0 || !(rest.is_empty() || rest.starts_with(['-', '.'])) {
        return None;
    }
    file_name[..digits].parse().ok()
}

/// One past the highest ticket number in the folder or its reservations (1 in an empty one).
pub fn next_number(dir: &Path) -> u32 {
    let max = [dir.to_path_buf(), dir.join(TICKETS)]
        .iter()
        .filter_map(|d| std::fs::read_dir(d).ok())
        .flatten()
        .filter_map(|e| e.ok().and_then(|e| ticket_number(&e.file_name().to_string_lossy())))
        .max()
        .unwrap_or(0);
    max.saturating_add(1).max(1)
}

/// Whether a file in `dir` starts with ticket number `n` already (put there by hand, or by an
/// older kiosk without reservations).
fn number_used(dir: &Path, n: u32) -> bool {
    std::fs::read_dir(dir)
        .is_ok_and(|rd| rd.flatten().any(|e| ticket_number(&e.file_name().to_string_lossy()) == Some(n)))
}

/// Create `path` with `bytes`; fails if it exists (never replaces a file). A failed write
/// removes the half-written file.
pub fn write_new(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut f = std::fs::OpenOptions::new().write(true).create_new(true).open(path)?;
    let r = f.write_all(bytes).and_then(|()| f.sync_all());
    if r.is_err() {
        drop(f);
        let _ = std::fs::remove_file(path);
    }
    r
}

/// What a ticket wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct Ticket {
    pub number: u32,
    /// The design file (the design with the operator's profile).
    pub design: PathBuf,
    /// The cutter file, if one was asked for.
    pub cutter: Option<PathBuf>,
}

/// The cutter file's name for a design file stem: `042-maya.laser.svg`, then
/// `042-maya.laser-2.svg`, … (`k` ≥ 1).
fn cutter_name(stem: &str, flavor: Flavor, k: u32) -> String {
    if k <= 1 { format!("{stem}.{}.svg", flavor.name()) } else { format!("{stem}.{}-{k}.svg", flavor.name()) }
}

fn cutter_svg(design: &Design, settings: &Settings) -> Result<String, TicketError> {
    let m = Model::solve(design).map_err(TicketError::DoesNotFold)?;
    Ok(export::svg_flavored(&m, design.name.as_deref(), settings.flavor, false)?)
}

/// A problem with the export folder, in words for the operator.
pub fn folder_error(dir: &Path, e: impl std::fmt::Display) -> String {
    format!("cannot write to the export folder {}: {e}", dir.display())
}

/// Save `design` under a new ticket in `dir`: `NNN-name.json` (with the operator's profile)
/// and, with `cutter`, `NNN-name.FLAVOR.svg`. The number is the next free one
/// ([`next_number`]); see [`write_ticket_from`].
pub fn write_ticket(dir: &Path, design: &Design, settings: &Settings, cutter: bool) -> Result<Ticket, TicketError> {
    write_ticket_from(dir, next_number(dir), design, settings, cutter)
}

/// [`write_ticket`] trying numbers from `start` up: a number is taken by creating its
/// reservation `.tickets/NNN` with `create_new` (so of two kiosks on one folder only one gets
/// it); a number whose files exist already (put there by hand, say) is skipped. Nothing that
/// exists is ever replaced. Errors are messages for the screen; nothing is left half-written.
pub fn write_ticket_from(
    dir: &Path,
    start: u32,
    design: &Design,
    settings: &Settings,
    cutter: bool,
) -> Result<Ticket, TicketError> {
    let mut d = design.clone();
    d.profile = settings.profile.into();
    let json = d.to_json();
    let svg = if cutter { Some(cutter_svg(&d, settings)?) } else { None };
    let reserved = dir.join(TICKETS);
    let folder = |error| TicketError::Folder { dir: dir.to_path_buf(), error };
    std::fs::create_dir_all(&reserved).map_err(folder)?;
    let name = safe_name(d.name.as_deref().unwrap_or(""));
    let mut n = start.max(1);
    for _ in 0..MAX_TRIES {
        let this = n;
        n = n.saturating_add(1);
        match write_new(&file_in(&reserved, &label(this))?, b"") {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(folder(e)),
        }
        if number_used(dir, this) {
            continue;
        }
        let stem = format!("{}-{name}", label(this));
        let design_path = file_in(dir, &format!("{stem}.json"))?;
        match write_new(&design_path, json.as_bytes()) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(folder(e)),
        }
        let Some(svg) = &svg else { return Ok(Ticket { number: this, design: design_path, cutter: None }) };
        let cut = file_in(dir, &cutter_name(&stem, settings.flavor, 1))?;
        match write_new(&cut, svg.as_bytes()) {
            Ok(()) => return Ok(Ticket { number: this, design: design_path, cutter: Some(cut) }),
            Err(e) => {
                let _ = std::fs::remove_file(&design_path);
                if e.kind() != std::io::ErrorKind::AlreadyExists {
                    return Err(folder(e));
                }
            }
        }
    }
    Err(TicketError::NoFreeNumber { dir: dir.to_path_buf() })
}

// ---------------------------------------------------------------------------------------------
// The queue

/// One design in the export folder.
#[derive(Clone, Debug)]
pub struct QueueEntry {
    pub number: u32,
    pub design_path: PathBuf,
    pub design: Result<Design, DesignError>,
    /// Cutter files written for it, oldest name first.
    pub cutters: Vec<PathBuf>,
    pub modified: SystemTime,
}

impl QueueEntry {
    pub fn name(&self) -> String {
        self.design.as_ref().ok().and_then(|d| d.name.clone()).unwrap_or_else(|| "card".into())
    }
    /// Written on the same (UTC) day as `now`.
    pub fn today(&self, now: SystemTime) -> bool {
        day(self.modified) == day(now)
    }
}

/// Days since 1970 (UTC).
pub fn day(t: SystemTime) -> u64 {
    t.duration_since(SystemTime::UNIX_EPOCH).map_or(0, |d| d.as_secs() / 86_400)
}

fn stem_of(p: &Path) -> String {
    p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
}

/// The ticketed designs (`NNN-….json`) in `dir` with their cutter files, newest ticket first.
pub fn queue(dir: &Path) -> Vec<QueueEntry> {
    let files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok()).filter(|e| e.file_type().is_ok_and(|t| t.is_file())).map(|e| e.path()).collect()
        })
        .unwrap_or_default();
    let name = |p: &Path| p.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let mut out: Vec<QueueEntry> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .filter_map(|p| {
            let number = ticket_number(&name(p))?;
            let stem = stem_of(p);
            let mut cutters: Vec<PathBuf> = files
                .iter()
                .filter(|c| c.extension().is_some_and(|x| x == "svg") && name(c).starts_with(&format!("{stem}.")))
                .cloned()
                .collect();
            cutters.sort();
            let modified = std::fs::metadata(p).and_then(|m| m.modified()).unwrap_or(SystemTime::UNIX_EPOCH);
            let design = Design::load(p);
            Some(QueueEntry { number, design_path: p.clone(), design, cutters, modified })
        })
        .collect();
    out.sort_by(|a, b| b.number.cmp(&a.number).then_with(|| a.design_path.cmp(&b.design_path)));
    out
}

/// A queued design file: directly in `dir` and named like one.
fn queued(dir: &Path, design_path: &Path) -> Result<(), TicketError> {
    let name = design_path.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let inside = design_path.parent() == Some(dir) && ticket_number(&name).is_some() && name.ends_with(".json");
    if inside { Ok(()) } else { Err(TicketError::NotQueued(design_path.to_path_buf())) }
}

/// Write a new cutter file for a queued design with `settings` (never replacing one): returns
/// its path.
pub fn reexport(dir: &Path, design_path: &Path, settings: &Settings) -> Result<PathBuf, TicketError> {
    queued(dir, design_path)?;
    let mut d =
        Design::load(design_path).map_err(|error| TicketError::Load { path: design_path.to_path_buf(), error })?;
    d.profile = settings.profile.into();
    let svg = cutter_svg(&d, settings)?;
    let stem = stem_of(design_path);
    for k in 1..MAX_TRIES {
        let p = file_in(dir, &cutter_name(&stem, settings.flavor, k))?;
        match write_new(&p, svg.as_bytes()) {
            Ok(()) => return Ok(p),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(error) => return Err(TicketError::Folder { dir: dir.to_path_buf(), error }),
        }
    }
    Err(TicketError::NoFreeName { stem, dir: dir.to_path_buf() })
}

/// Delete a queued design and its cutter files (its ticket number is never given out again).
/// Returns the files removed.
pub fn delete(dir: &Path, design_path: &Path) -> Result<usize, TicketError> {
    queued(dir, design_path)?;
    let stem = stem_of(design_path);
    let mut n = 0;
    if let Some(e) = queue(dir).into_iter().find(|e| e.design_path == design_path) {
        for c in &e.cutters {
            std::fs::remove_file(c).map_err(|error| TicketError::Delete { what: c.display().to_string(), error })?;
            n += 1;
        }
    }
    std::fs::remove_file(design_path).map_err(|error| TicketError::Delete { what: stem, error })?;
    Ok(n + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn card(name: Option<&str>) -> Design {
        let mut d = Design::from_json(include_str!("../../../assets/examples/city.json")).expect("city loads");
        d.name = name.map(String::from);
        d
    }

    #[test]
    fn safe_names_are_short_plain_ascii() {
        let long = "x".repeat(10_000);
        for (name, want) in [
            ("Maya's castle!", "maya-s-castle"),
            ("../../etc/passwd", "etc-passwd"),
            ("/etc/passwd", "etc-passwd"),
            ("C:\\Windows\\system32", "c-windows-system32"),
            ("a\0b", "a-b"),
            ("", "card"),
            ("..", "card"),
            (".", "card"),
            ("日本語のカード", "card"),
            ("Zoë", "zo"),
            (long.as_str(), &long[..NAME_MAX]),
        ] {
            let got = safe_name(name);
            assert_eq!(got, want, "safe name of {name:?}");
            assert!(
                got.len() <= NAME_MAX && got.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-'),
                "{got:?}"
            );
        }
    }

    #[test]
    fn file_in_refuses_anything_but_a_plain_name() {
        let d = Path::new("/tmp/q");
        assert_eq!(file_in(d, "001-card.json").unwrap(), d.join("001-card.json"));
        for bad in ["../x", "/etc/passwd", "a/b", "..", ".", "", ".hidden", "a\0b", "a\\b"] {
            let e = file_in(d, bad).expect_err("refused");
            assert!(matches!(&e, TicketError::RefusedName(n) if n == bad), "{bad:?} refused: {e:?}");
            assert_eq!(e.to_string(), format!("refused file name {bad:?}"));
        }
    }

    #[test]
    fn ticket_numbers_are_read_from_file_names() {
        assert_eq!(ticket_number("042-maya.laser.svg"), Some(42));
        assert_eq!(ticket_number("007"), Some(7));
        assert_eq!(ticket_number("12.json"), Some(12));
        assert_eq!(ticket_number("kiosk.json"), None);
        assert_eq!(ticket_number("42abc.json"), None);
        assert_eq!(ticket_number(""), None);
        assert_eq!(label(7), "007");
        assert_eq!(label(1234), "1234");
    }

    /// Every file under `dir` with its contents.
    fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
        let mut out = vec![];
        for e in std::fs::read_dir(dir).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                out.extend(snapshot(&p));
            } else {
                out.push((p.clone(), std::fs::read(&p).unwrap()));
            }
        }
        out.sort();
        out
    }

    #[test]
    fn hostile_names_stay_in_the_folder_and_never_overwrite() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("queue");
        std::fs::create_dir_all(&dir).unwrap();
        // Files that would be the next tickets' names, put there by someone else.
        let precious: Vec<PathBuf> =
            ["001-card.json", "002-card.print.svg", "003-etc-passwd.json", "004-card.print.svg"]
                .iter()
                .map(|n| dir.join(n))
                .collect();
        for p in &precious {
            std::fs::write(p, format!("precious {}", p.display())).unwrap();
        }
        let before = snapshot(root.path());
        let long = "ü/".repeat(5000);
        let hostile = [
            "../../etc/passwd",
            "/etc/passwd",
            "..",
            "a\0b",
            long.as_str(),
            "日本語",
            "",
            "card",
            "CON",
            "nul.svg",
            "x/../../y",
        ];
        let mut numbers = vec![];
        for (k, name) in hostile.iter().enumerate() {
            let d = card(Some(name));
            // Start at 1 on purpose: the numbers whose files exist are skipped, not reused.
            let t = write_ticket_from(&dir, 1, &d, &Settings::default(), k % 2 == 0)
                .unwrap_or_else(|e| panic!("ticket for {name:?}: {e}"));
            for p in std::iter::once(&t.design).chain(t.cutter.iter()) {
                assert_eq!(p.parent(), Some(dir.as_path()), "{name:?} wrote {} outside the folder", p.display());
                let f = p.file_name().unwrap().to_string_lossy().into_owned();
                assert!(f.len() < 50 && f.starts_with(&label(t.number)), "short name starting with the ticket: {f}");
            }
            assert!(!numbers.contains(&t.number), "ticket {} given twice", t.number);
            assert!(t.number > 4, "tickets 1-4 have files already: got {}", t.number);
            numbers.push(t.number);
            let saved = Design::load(&t.design).expect("the design file loads");
            assert_eq!(saved.name.as_deref(), Some(*name), "the design keeps its real name inside");
        }
        let e = write_new(&precious[0], b"new").unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::AlreadyExists, "create_new refuses an existing file");
        for (p, bytes) in &before {
            assert_eq!(&std::fs::read(p).unwrap(), bytes, "{} unchanged", p.display());
        }
        // Nothing appeared outside the queue folder.
        let outside: Vec<_> = std::fs::read_dir(root.path()).unwrap().flatten().map(|e| e.file_name()).collect();
        assert_eq!(outside, vec![std::ffi::OsString::from("queue")], "only the queue folder in its parent");
        // The next ticket from the scan is past everything.
        assert_eq!(next_number(&dir), numbers.iter().max().unwrap() + 1);
    }

    #[test]
    fn two_kiosks_on_one_folder_never_share_a_ticket() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().to_path_buf();
        let threads: Vec<_> = (0..6)
            .map(|k| {
                let dir = dir.clone();
                std::thread::spawn(move || {
                    (0..5)
                        .map(|i| {
                            write_ticket(
                                &dir,
                                &card(Some(&format!("kiosk {k} visitor {i}"))),
                                &Settings::default(),
                                true,
                            )
                            .expect("ticket")
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        let tickets: Vec<Ticket> = threads.into_iter().flat_map(|t| t.join().expect("no panic")).collect();
        let mut numbers: Vec<u32> = tickets.iter().map(|t| t.number).collect();
        numbers.sort_unstable();
        numbers.dedup();
        assert_eq!(numbers.len(), 30, "30 different tickets: {numbers:?}");
        for t in &tickets {
            let d = Design::load(&t.design).unwrap();
            let stem = stem_of(&t.design);
            assert!(stem.ends_with(&safe_name(d.name.as_deref().unwrap())), "each file holds its own design: {stem}");
            assert!(t.cutter.as_ref().is_some_and(|c| c.exists()));
        }
        assert_eq!(queue(&dir).len(), 30, "all in the queue");
    }

    #[test]
    fn queue_reexport_and_delete() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path();
        let a = write_ticket(dir, &card(Some("Alice")), &Settings::default(), true).unwrap();
        let b = write_ticket(dir, &card(None), &Settings::default(), false).unwrap();
        let q = queue(dir);
        assert_eq!(q.iter().map(|e| e.number).collect::<Vec<_>>(), vec![b.number, a.number], "newest first");
        assert!(q[0].cutters.is_empty() && q[1].cutters.len() == 1, "only Alice's was made");
        assert!(q.iter().all(|e| e.today(SystemTime::now())), "written today");
        let laser = Settings { profile: ProfileName::Laser, flavor: Flavor::Laser };
        let r1 = reexport(dir, &a.design, &laser).unwrap();
        let r2 = reexport(dir, &a.design, &laser).unwrap();
        assert_ne!(r1, r2, "a second re-export gets its own file");
        assert!(std::fs::read_to_string(&r1).unwrap().contains(export::LASER_CUT), "laser flavour");
        assert_eq!(queue(dir).iter().find(|e| e.number == a.number).unwrap().cutters.len(), 3);
        let e = reexport(dir, Path::new("/etc/passwd"), &laser).unwrap_err();
        assert!(matches!(e, TicketError::NotQueued(_)), "only queued designs: {e:?}");
        assert_eq!(e.to_string(), "/etc/passwd is not a design in the queue");
        let e = delete(dir, &dir.join("../x.json")).unwrap_err();
        assert!(matches!(e, TicketError::NotQueued(_)), "only queued designs: {e:?}");
        assert_eq!(delete(dir, &a.design).unwrap(), 4, "the design and its three cutter files");
        assert_eq!(queue(dir).len(), 1);
        let c = write_ticket(dir, &card(None), &Settings::default(), false).unwrap();
        assert!(c.number > a.number.max(b.number), "a deleted ticket's number is not reused");
    }

    #[test]
    fn an_unwritable_folder_is_a_message() {
        let root = tempfile::tempdir().unwrap();
        let file = root.path().join("not-a-folder");
        std::fs::write(&file, "x").unwrap();
        let e = write_ticket(&file, &card(None), &Settings::default(), true).unwrap_err();
        assert!(matches!(&e, TicketError::Folder { dir, .. } if *dir == file), "{e:?}");
        assert!(e.to_string().contains("cannot write to the export folder"), "{e}");
        assert!(queue(&file).is_empty());
    }

    #[test]
    fn settings_round_trip_and_broken_files_fall_back() {
        let root = tempfile::tempdir().unwrap();
        assert_eq!(load_settings(root.path()), (Settings::default(), None));
        let s = Settings { profile: ProfileName::Plotter, flavor: Flavor::Plotter };
        save_settings(root.path(), &s).unwrap();
        assert_eq!(
            std::fs::read_to_string(root.path().join(SETTINGS_FILE)).unwrap(),
            "{\n  \"profile\": \"plotter\",\n  \"flavor\": \"plotter\"\n}",
            "written by their names, as the strings were"
        );
        assert_eq!(load_settings(root.path()), (s, None));
        std::fs::write(root.path().join(SETTINGS_FILE), r#"{"profile":" Laser","flavor":"PLOTTER"}"#).unwrap();
        assert_eq!(
            load_settings(root.path()),
            (Settings { profile: ProfileName::Laser, flavor: Flavor::Plotter }, None),
            "names in any case"
        );
        std::fs::write(root.path().join(SETTINGS_FILE), "{ nope").unwrap();
        let (s, warn) = load_settings(root.path());
        assert_eq!(s, Settings::default());
        assert!(warn.is_some_and(|w| w.contains("broken")));
        std::fs::write(root.path().join(SETTINGS_FILE), r#"{"profile":"waterjet","flavor":"laser"}"#).unwrap();
        let (s, warn) = load_settings(root.path());
        assert_eq!(s, Settings { profile: ProfileName::Hand, flavor: Flavor::Laser }, "the known flavour is kept");
        let warn = warn.expect("an unknown profile is said");
        assert!(
            warn.ends_with(
                "kiosk.json: unknown profile or flavour in Settings { profile: \"waterjet\", flavor: \"laser\" }; using hand / laser"
            ),
            "{warn}"
        );
        std::fs::write(root.path().join(SETTINGS_FILE), r#"{"profile":"laser","flavor":"pdf"}"#).unwrap();
        assert_eq!(
            load_settings(root.path()).0,
            Settings { profile: ProfileName::Laser, flavor: Flavor::Print },
            "an unknown flavour: print, the profile kept"
        );
        std::fs::write(root.path().join(SETTINGS_FILE), r#"{"profile":"laser"}"#).unwrap();
        let (s, warn) = load_settings(root.path());
        assert_eq!(s, Settings::default(), "a missing setting: the defaults");
        assert!(warn.is_some_and(|w| w.contains("broken")), "a missing setting is a broken file");
    }
}

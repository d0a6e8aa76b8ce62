//! A link that holds a whole design, so a card can be sent without a server: the design's JSON
//! (compact) compressed with raw DEFLATE (`miniz_oxide`, level 10) and written in base64url
//! without padding (`base64`, RFC 4648 §5: only `A–Z a–z 0–9 - _`, safe in a URL unescaped) in
//! the URL fragment `#d=…`. The fragment never reaches a web server: nothing leaves the device
//! until the person sends the link.
//!
//! Policy:
//! - [`encode`] writes `LINK_BASE#d=…`; a browser build may put its own page address in front
//!   instead ([`encode_with_base`]). [`decode`] accepts any address with a `#d=` fragment, the
//!   bare fragment (`#d=…`, `d=…`) or the bare payload, with surrounding white space.
//! - Limits: a link longer than [`MAX_LINK_CHARS`] characters, or whose design expands to more
//!   than [`MAX_JSON_BYTES`] bytes, is refused before any work (a damaged or hostile link cannot
//!   make the program allocate without bound). Every failure is a [`LinkError`] in plain words;
//!   nothing here panics on any input.
//! - The decoded design is validated ([`Design::from_json`]) like a file; whether it folds is the
//!   solver's business, as for a file.

use crate::design::{Design, DesignError};
use base64::Engine;
use base64::engine::general_purpose::URL_SAFE_NO_PAD;

/// Where links point when the program does not know its own address (the desktop app, the
/// command line): the hosted web build, which opens a `#d=` fragment as a new gallery entry.
pub const LINK_BASE: &str = "https://foldlings.app/";

/// The fragment key in front of the payload.
const KEY: &str = "d=";

/// The longest link accepted or written (characters). Browsers take far longer addresses
/// (Chromium about 2 MB), but chat apps and mail clients cut or refuse links of tens of
/// kilobytes; 32 000 is well within what they carry and holds designs of hundreds of features.
pub const MAX_LINK_CHARS: usize = 32_000;

/// The most JSON a link may expand to (bytes): a guard against a tiny link that inflates to
/// gigabytes. Designs of 200 features are about 60 KB of compact JSON.
pub const MAX_JSON_BYTES: usize = 1 << 20;

/// Why a link opened nothing.
#[derive(Debug, Clone, PartialEq)]
pub enum LinkError {
    /// No `#d=` part and not a bare payload either.
    NoDesign,
    /// Longer than [`MAX_LINK_CHARS`] (`chars`: its length).
    TooLong { chars: usize },
    /// A character that base64url does not use, at this position of the payload (characters).
    BadCharacter { at: usize, found: char },
    /// The payload is not valid base64url (cut short or altered) or not compressed data.
    Damaged(String),
    /// The design would expand beyond [`MAX_JSON_BYTES`].
    TooBig,
    /// The link's contents are not a valid design.
    Design(DesignError),
}

impl std::fmt::Display for LinkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LinkError::NoDesign => write!(f, "this link holds no Foldlings design (it has no \"#d=\" part)"),
            LinkError::TooLong { chars } => {
                write!(f, "the link is {chars} characters long, more than the {MAX_LINK_CHARS} a design link may have")
            }
            LinkError::BadCharacter { at, found } => {
                write!(
                    f,
                    "the link is damaged: {found:?} at character {at} of the design part cannot be in a design link"
                )
            }
            LinkError::Damaged(why) => write!(f, "the link is damaged or cut short ({why})"),
            LinkError::TooBig => {
                write!(f, "the link's design would be larger than the {} KiB a link may hold", MAX_JSON_BYTES / 1024)
            }
            LinkError::Design(e) => write!(f, "the link holds no usable design: {e}"),
        }
    }
}

impl std::error::Error for LinkError {}

/// The link of `design` at [`LINK_BASE`]. Errors: [`LinkError::TooLong`] for a design too big
/// for a link.
pub fn encode(design: &Design) -> Result<String, LinkError> {
    encode_with_base(design, LINK_BASE)
}

/// The link of `design` at `base` (an address without a fragment; anything from a `#` on is
/// dropped).
pub fn encode_with_base(design: &Design, base: &str) -> Result<String, LinkError> {
    let base = base.split('#').next().unwrap_or("");
    let link = format!("{base}#{KEY}{}", payload(design));
    if link.chars().count() > MAX_LINK_CHARS {
        return Err(LinkError::TooLong { chars: link.chars().count() });
    }
    Ok(link)
}

/// The design as base64url of the DEFLATE of its compact JSON.
fn payload(design: &Design) -> String {
    // `to_json` is the file format (pretty); the link carries the same document compactly.
    let json = design.to_json();
    let compact = serde_json::from_str::<serde_json::Value>(&json).map(|v| v.to_string()).unwrap_or(json);
    URL_SAFE_NO_PAD.encode(miniz_oxide::deflate::compress_to_vec(compact.as_bytes(), 10))
}

/// Whether `text` looks like a design link (an address or fragment with `#d=`): the command line
/// uses this to tell a link from a file name.
pub fn is_link(text: &str) -> bool {
    text.trim().contains(&format!("#{KEY}"))
}

/// The design a link holds. See the module documentation for the forms accepted.
pub fn decode(link: &str) -> Result<Design, LinkError> {
    let link = link.trim();
    let chars = link.chars().count();
    if chars > MAX_LINK_CHARS {
        return Err(LinkError::TooLong { chars });
    }
    let data = match link.find(&format!("#{KEY}")) {
        Some(i) => &link[i + 1 + KEY.len()..],
        None => match link.strip_prefix(KEY) {
            Some(rest) => rest,
            // A bare payload has only base64url characters; anything else is not a link.
            None if !link.is_empty() && !link.contains(['/', ':', '#', '.', ' ']) => link,
            None => return Err(LinkError::NoDesign),
        },
    };
    // Other fragment parameters may follow (`&…`).
    let data = data.split('&').next().unwrap_or("");
    if data.is_empty() {
        return Err(LinkError::Damaged("the design part is empty".into()));
    }
    if let Some((at, found)) =
        data.chars().enumerate().find(|(_, c)| !(c.is_ascii_alphanumeric() || *c == '-' || *c == '_'))
    {
        return Err(LinkError::BadCharacter { at, found });
    }
    let bytes = URL_SAFE_NO_PAD.decode(data).map_err(|e| LinkError::Damaged(format!("not base64url: {e}")))?;
    let json =
        miniz_oxide::inflate::decompress_to_vec_with_limit(&bytes, MAX_JSON_BYTES).map_err(|e| match e.status {
            miniz_oxide::inflate::TINFLStatus::HasMoreOutput => LinkError::TooBig,
            // A stream cut short cannot go on; anything else is altered data.
            miniz_oxide::inflate::TINFLStatus::FailedCannotMakeProgress => {
                LinkError::Damaged("its compressed design ends too early".into())
            }
            _ => LinkError::Damaged("its compressed design is garbled".into()),
        })?;
    let text = String::from_utf8(json).map_err(|_| LinkError::Damaged("the design is not text".into()))?;
    Design::from_json(&text).map_err(LinkError::Design)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing;

    /// Every example in assets/examples (read when the test runs, so a new example is covered).
    fn examples() -> Vec<(String, String)> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/examples");
        let mut v: Vec<(String, String)> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), std::fs::read_to_string(&p).unwrap()))
            .collect();
        v.sort();
        v
    }

    fn round_trip(name: &str, d: &Design) -> usize {
        let link = encode(d).unwrap_or_else(|e| panic!("{name}: encode: {e}"));
        assert!(link.starts_with(LINK_BASE) && link.contains("#d="), "{name}: the link is at the base address: {link}");
        assert!(is_link(&link), "{name}: its own link is recognised");
        let back = decode(&link).unwrap_or_else(|e| panic!("{name}: decode: {e}"));
        assert_eq!(&back, d, "{name}: the design comes back exactly");
        assert_eq!(back.to_json(), d.to_json(), "{name}: the same file");
        link.len()
    }

    #[test]
    fn every_example_and_test_design_round_trips_through_a_link() {
        let mut lens = vec![];
        let examples = examples();
        assert!(examples.len() >= 4, "the examples are found: {:?}", examples.iter().map(|e| &e.0).collect::<Vec<_>>());
        for (name, json) in &examples {
            let d = Design::from_json(json).expect("the example parses");
            let n = round_trip(name, &d);
            // Compressed: the link is much shorter than the example's file.
            assert!(n < json.len() * 3 / 4, "{name}: a {n}-character link for a {}-byte file", json.len());
            lens.push((name.to_string(), d.features.len(), json.len(), n));
        }
        for n in [1, 5, 20] {
            for (kind, d) in [
                ("side_by_side", testing::side_by_side(n)),
                ("nested", testing::nested(n)),
                ("mixed", testing::mixed(n)),
            ] {
                let m = crate::Model::solve(&d).expect("test designs fold");
                let bad = crate::check::invariants(&m, 90.0);
                assert!(bad.is_empty(), "{kind}({n}): invariants hold: {bad:?}");
                let len = round_trip(&format!("{kind}({n})"), &d);
                lens.push((format!("{kind}({n})"), d.features.len(), d.to_json().len(), len));
            }
        }
        // The figures for the README (cargo test -- --nocapture).
        for (name, features, file, link) in &lens {
            println!("link: {name}: {features} features, {file}-byte file, {link}-character link");
        }
    }

    #[test]
    fn the_fragment_and_the_bare_payload_decode_and_other_addresses_too() {
        let d = Design::from_json(&examples()[0].1).unwrap();
        let link = encode_with_base(&d, "http://127.0.0.1:8080/index.html#old").unwrap();
        assert!(link.starts_with("http://127.0.0.1:8080/index.html#d="), "the old fragment is dropped: {link}");
        let frag = &link[link.find('#').unwrap()..];
        assert_eq!(decode(frag).unwrap(), d, "the bare fragment");
        assert_eq!(decode(&frag[1..]).unwrap(), d, "d=…");
        assert_eq!(decode(&frag[3..]).unwrap(), d, "the bare payload");
        assert_eq!(decode(&format!("  {link}&v=2\n")).unwrap(), d, "white space and further parameters");
    }

    #[test]
    fn damaged_links_say_why_and_never_panic() {
        let d = Design::from_json(&examples()[1].1).unwrap();
        let link = encode(&d).unwrap();
        let cut = &link[..link.len() - link.len() / 3];
        let e = decode(cut).unwrap_err();
        assert!(matches!(e, LinkError::Damaged(_)), "a link cut short: {e:?}");
        assert!(e.to_string().contains("damaged"), "plain words: {e}");
        assert_eq!(decode("https://example.com/page").unwrap_err(), LinkError::NoDesign, "an address without a design");
        assert_eq!(
            decode("https://example.com/#d=").unwrap_err(),
            LinkError::Damaged("the design part is empty".into())
        );
        let e = decode(&link.replacen("#d=", "#d=%20", 1)).unwrap_err();
        assert_eq!(e, LinkError::BadCharacter { at: 0, found: '%' }, "a percent escape");
        // One character changed anywhere in the payload: an error or (rarely) another valid
        // design, never a panic.
        let start = link.find("#d=").unwrap() + 3;
        let mut errors = 0;
        for i in (start..link.len()).step_by(7) {
            let mut b = link.clone().into_bytes();
            b[i] = if b[i] == b'A' { b'B' } else { b'A' };
            if decode(std::str::from_utf8(&b).unwrap()).is_err() {
                errors += 1;
            }
        }
        assert!(errors > 0, "altered links are refused");
        // Valid base64url and DEFLATE, but not a design.
        let not_design =
            format!("#d={}", URL_SAFE_NO_PAD.encode(miniz_oxide::deflate::compress_to_vec(b"{\"hello\":1}", 6)));
        let e = decode(&not_design).unwrap_err();
        assert!(matches!(e, LinkError::Design(_)) && e.to_string().contains("foldlings"), "{e}");
        // Valid compressed data that is not UTF-8.
        let binary =
            format!("#d={}", URL_SAFE_NO_PAD.encode(miniz_oxide::deflate::compress_to_vec(&[0xff, 0xfe, 0x00], 6)));
        assert!(matches!(decode(&binary), Err(LinkError::Damaged(_))), "binary contents");
    }

    #[test]
    fn oversized_links_are_refused_before_any_work() {
        let long = format!("https://foldlings.app/#d={}", "A".repeat(MAX_LINK_CHARS));
        let e = decode(&long).unwrap_err();
        assert_eq!(e, LinkError::TooLong { chars: long.chars().count() });
        assert!(e.to_string().contains(&MAX_LINK_CHARS.to_string()), "the limit is stated: {e}");
        // A small link that expands past the limit (a DEFLATE bomb).
        let bomb = vec![b' '; MAX_JSON_BYTES + 10];
        let payload = URL_SAFE_NO_PAD.encode(miniz_oxide::deflate::compress_to_vec(&bomb, 10));
        assert!(payload.len() < MAX_LINK_CHARS, "the bomb fits in a link ({} characters)", payload.len());
        assert_eq!(decode(&format!("#d={payload}")).unwrap_err(), LinkError::TooBig);
        // A design too big for a link is refused when encoding, with its length.
        let mut big = testing::side_by_side(1);
        let f = big.features[0].clone();
        let mut rng = testing::Rng::new(7);
        for _ in 0..4000 {
            let mut g = f.clone();
            if let crate::FeatureSpec::Box { from, to } = &mut g {
                let dx = rng.range(-1.0, 1.0);
                from[0] += dx;
                to[0] += dx;
            }
            big.features.push(g);
        }
        assert!(matches!(encode(&big), Err(LinkError::TooLong { .. })), "4001 features do not fit a link");
    }
}

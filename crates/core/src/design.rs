//! The design file, format 1: a JSON document in millimetres, origin at the top-left corner of the
//! open, flat sheet, x to the right and y down (as in SVG). The master card's central valley fold
//! is horizontal at `y = height / 2`; the top half is the backdrop, the bottom half the base.
//!
//! Unknown fields are ignored, so files written by later versions of the same format still load;
//! a file that declares a newer *format* is refused with a message saying so.

use serde::{Deserialize, Serialize};
use std::fmt;

/// The newest design format this build reads and writes.
pub const FORMAT: u32 = 1;
/// Largest card side accepted (mm): 10 m is far beyond any cutter and keeps arithmetic sane.
pub const MAX_CARD_SIDE: f64 = 10_000.0;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// Format version; must be present and not newer than [`FORMAT`].
    pub foldlings: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    pub card: Card,
    /// How the card will be made: a fabrication profile's name (`hand`, `laser`, `plotter`,
    /// see `crate::fabrication::PROFILES`), checked by `foldlings check`. Missing means
    /// `hand`, which is not written; an unknown name loads (a later version may know it), is
    /// written back as it was, and is reported when a check needs it ([`DesignProfile`]).
    #[serde(default, skip_serializing_if = "DesignProfile::is_default")]
    pub profile: DesignProfile,
    #[serde(default)]
    pub features: Vec<FeatureSpec>,
    /// Optional per-feature settings, stored in the file inside each feature's object (see
    /// [`FeatureOptions`]); `options[i]` belongs to `features[i]`, and a missing entry means
    /// the defaults.
    #[serde(skip)]
    pub options: Vec<FeatureOptions>,
}

/// A fabrication profile, by the name the design file gives it: how the card will be made.
/// Their limits are [`crate::fabrication::PROFILES`], in this order; the first is the default
/// (a design without a `"profile"` field uses it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ProfileName {
    /// Knife or scissors on a printed template.
    #[default]
    Hand,
    /// A laser cutter.
    Laser,
    /// A cutting plotter with a drag blade.
    Plotter,
}

impl ProfileName {
    pub const ALL: [ProfileName; 3] = [ProfileName::Hand, ProfileName::Laser, ProfileName::Plotter];

    /// Its name in files, messages and on the command line: `hand`, `laser`, `plotter`.
    pub const fn name(self) -> &'static str {
        match self {
            ProfileName::Hand => "hand",
            ProfileName::Laser => "laser",
            ProfileName::Plotter => "plotter",
        }
    }

    /// A profile by name: case-insensitive, spaces around it ignored.
    pub fn parse(name: &str) -> Option<ProfileName> {
        ProfileName::ALL.into_iter().find(|p| p.name().eq_ignore_ascii_case(name.trim()))
    }

    /// The known names, for messages: `hand, laser, plotter`.
    pub fn names() -> String {
        ProfileName::ALL.map(ProfileName::name).join(", ")
    }
}

impl fmt::Display for ProfileName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Written as its name.
impl Serialize for ProfileName {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// A design's `"profile"`, decided when the file is read: a profile this version knows (by
/// [`ProfileName::parse`]), or a name it does not.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DesignProfile {
    Known(ProfileName),
    /// A name this version does not know (a later version's profile, a typo): kept as written,
    /// so that saving the design loses nothing. New drawing keeps to the default's limits
    /// ([`DesignProfile::or_default`]); `foldlings check` refuses it with the known names.
    Unknown(String),
}

impl Default for DesignProfile {
    fn default() -> Self {
        DesignProfile::Known(ProfileName::default())
    }
}

impl From<ProfileName> for DesignProfile {
    fn from(p: ProfileName) -> Self {
        DesignProfile::Known(p)
    }
}

impl DesignProfile {
    /// The profile, if this version knows it.
    pub fn known(&self) -> Option<ProfileName> {
        match self {
            DesignProfile::Known(p) => Some(*p),
            DesignProfile::Unknown(_) => None,
        }
    }

    /// The profile whose limits apply: an unknown name's are the default's.
    pub fn or_default(&self) -> ProfileName {
        self.known().unwrap_or_default()
    }

    /// The default is not written.
    fn is_default(&self) -> bool {
        *self == DesignProfile::default()
    }
}

/// A known profile is written by its name, an unknown one as it was read.
impl Serialize for DesignProfile {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            DesignProfile::Known(p) => s.serialize_str(p.name()),
            DesignProfile::Unknown(name) => s.serialize_str(name),
        }
    }
}

/// Any string: a known name in any case (and spaces around it) is that profile, anything else
/// [`DesignProfile::Unknown`]. Not a string is a syntax error.
impl<'de> Deserialize<'de> for DesignProfile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        Ok(match ProfileName::parse(&name) {
            Some(p) => DesignProfile::Known(p),
            None => DesignProfile::Unknown(name),
        })
    }
}

/// Optional fields of a feature object in the design file. A file without them loads as before.
///
/// - `"mirror": true` keeps a mirrored twin of the feature across the card's vertical centre
///   line (`x ↦ width − x`), solved right after it.
/// - `"top_fold": y` and `"bottom_fold": y` (mm) are where the user dragged the top and bottom
///   folds of a feature; the middle fold follows the parallelogram rule, and what is drawn on
///   the feature stands on the folds where they are (an edit that drags them moves it along). For a box they replace the y of its top and bottom edges; for a polygon
///   or freeform shape they replace the heights truncation would choose. V-folds have none.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FeatureOptions {
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub mirror: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub top_fold: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bottom_fold: Option<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Card {
    pub width: f64,
    pub height: f64,
}

/// One feature as the user drew it. Later features are drawn on top of earlier ones.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum FeatureSpec {
    /// The two diagonal corners of the drag, in either order.
    Box { from: [f64; 2], to: [f64; 2] },
    /// Tapped points of a closed polygon.
    Polygon { points: Vec<[f64; 2]> },
    /// Raw stroke samples of one closed drag.
    Freeform { points: Vec<[f64; 2]> },
    /// A cut crossing a fold once, and a point on that fold.
    Vfold { cut: Vec<[f64; 2]>, point: [f64; 2] },
}

impl FeatureSpec {
    pub fn kind_name(&self) -> &'static str {
        match self {
            FeatureSpec::Box { .. } => "box",
            FeatureSpec::Polygon { .. } => "polygon",
            FeatureSpec::Freeform { .. } => "freeform",
            FeatureSpec::Vfold { .. } => "vfold",
        }
    }

    /// Every point the user gave (corners, samples, the cut and its point), in order.
    pub fn points(&self) -> Vec<[f64; 2]> {
        match self {
            FeatureSpec::Box { from, to } => vec![*from, *to],
            FeatureSpec::Polygon { points } | FeatureSpec::Freeform { points } => points.clone(),
            FeatureSpec::Vfold { cut, point } => {
                let mut p = cut.clone();
                p.push(*point);
                p
            }
        }
    }
}

/// Why a file is not a valid design (exit code 2 on the command line).
#[derive(Clone, Debug, PartialEq)]
pub enum DesignError {
    /// The file could not be read.
    Io(String),
    /// Not JSON, or not the shape of a design; the message carries line and column.
    Syntax(String),
    /// The file declares a format this build does not know.
    Version(u32),
    /// Parsed, but a value is out of range (sizes, non-finite coordinates).
    Invalid(String),
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DesignError::Io(m) => write!(f, "cannot read the design: {m}"),
            DesignError::Syntax(m) => write!(f, "not a valid design file: {m}"),
            DesignError::Version(v) => write!(
                f,
                "this design uses format {v}, which is newer than this Foldlings understands \
                 (format {FORMAT}); please update Foldlings"
            ),
            DesignError::Invalid(m) => write!(f, "invalid design: {m}"),
        }
    }
}

impl std::error::Error for DesignError {}

impl Design {
    /// An empty master card of the given size.
    pub fn new(width: f64, height: f64) -> Design {
        Design {
            foldlings: FORMAT,
            name: None,
            card: Card { width, height },
            profile: DesignProfile::default(),
            features: vec![],
            options: vec![],
        }
    }

    /// Parse and validate a design from JSON text.
    pub fn from_json(text: &str) -> Result<Design, DesignError> {
        // Read the version first, so a newer file is refused for that reason rather than for a
        // field this build does not know.
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| DesignError::Syntax(e.to_string()))?;
        let version = value
            .get("foldlings")
            .ok_or_else(|| {
                DesignError::Syntax("missing the \"foldlings\" format number (is this a Foldlings design?)".into())
            })?
            .as_u64()
            .ok_or_else(|| DesignError::Syntax("\"foldlings\" must be a whole number (the format)".into()))?;
        if version == 0 {
            return Err(DesignError::Syntax("format 0 does not exist; use 1".into()));
        }
        if version > u64::from(FORMAT) {
            return Err(DesignError::Version(u32::try_from(version).unwrap_or(u32::MAX)));
        }
        // Parse the text again (not the value) so that errors carry line and column.
        let mut design: Design = serde_json::from_str(text).map_err(|e| DesignError::Syntax(e.to_string()))?;
        if let Some(list) = value.get("features").and_then(|f| f.as_array()) {
            let mut options = Vec::with_capacity(list.len());
            for (i, f) in list.iter().enumerate() {
                let o: FeatureOptions =
                    serde_json::from_value(f.clone()).map_err(|e| DesignError::Syntax(format!("feature {i}: {e}")))?;
                options.push(o);
            }
            if options.iter().any(|o| *o != FeatureOptions::default()) {
                design.options = options;
            }
        }
        design.validate()?;
        Ok(design)
    }

    /// Read and parse a design file.
    pub fn load(path: &std::path::Path) -> Result<Design, DesignError> {
        let text = std::fs::read_to_string(path).map_err(|e| DesignError::Io(format!("{}: {e}", path.display())))?;
        Design::from_json(&text)
    }

    /// Values serde cannot check: sizes and coordinates.
    pub fn validate(&self) -> Result<(), DesignError> {
        let Card { width, height } = self.card;
        for (name, v) in [("width", width), ("height", height)] {
            if !v.is_finite() || v <= 0.0 {
                return Err(DesignError::Invalid(format!(
                    "card {name} must be a positive number of millimetres, got {v}"
                )));
            }
            if v > MAX_CARD_SIDE {
                return Err(DesignError::Invalid(format!(
                    "card {name} of {v} mm is larger than the {MAX_CARD_SIDE} mm this program handles"
                )));
            }
        }
        for (i, o) in self.options.iter().enumerate() {
            for y in [o.top_fold, o.bottom_fold].into_iter().flatten() {
                if !y.is_finite() {
                    return Err(DesignError::Invalid(format!(
                        "feature {i} has a fold height that is not a finite number"
                    )));
                }
            }
        }
        for (i, f) in self.features.iter().enumerate() {
            for p in f.points() {
                if !p[0].is_finite() || !p[1].is_finite() {
                    return Err(DesignError::Invalid(format!(
                        "feature {i} ({}) has a coordinate that is not a finite number",
                        f.kind_name()
                    )));
                }
                if p[0].abs() > 10.0 * MAX_CARD_SIDE || p[1].abs() > 10.0 * MAX_CARD_SIDE {
                    return Err(DesignError::Invalid(format!(
                        "feature {i} ({}) has a coordinate far outside any card: [{}, {}]",
                        f.kind_name(),
                        p[0],
                        p[1]
                    )));
                }
            }
        }
        Ok(())
    }

    /// The options of feature `i` (defaults where none were set).
    pub fn options(&self, i: usize) -> FeatureOptions {
        self.options.get(i).copied().unwrap_or_default()
    }

    /// Set the options of feature `i`.
    pub fn set_options(&mut self, i: usize, o: FeatureOptions) {
        if self.options.len() <= i {
            self.options.resize(i + 1, FeatureOptions::default());
        }
        self.options[i] = o;
    }

    pub fn to_json(&self) -> String {
        let mut v = serde_json::to_value(self).expect("a design always serialises");
        if let Some(list) = v.get_mut("features").and_then(|f| f.as_array_mut()) {
            for (i, f) in list.iter_mut().enumerate() {
                let o = serde_json::to_value(self.options(i)).expect("options serialise");
                if let (Some(obj), Some(extra)) = (f.as_object_mut(), o.as_object()) {
                    for (k, val) in extra {
                        obj.insert(k.clone(), val.clone());
                    }
                }
            }
        }
        serde_json::to_string_pretty(&v).expect("a design always serialises")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_documented_example() {
        let d = Design::from_json(
            r#"{ "foldlings": 1, "name": "t", "card": { "width": 148, "height": 210 },
                 "features": [ { "kind": "box", "from": [44, 80], "to": [104, 130] },
                   { "kind": "polygon", "points": [[44,130],[104,130],[104,85],[74,60],[44,85]] },
                   { "kind": "freeform", "points": [[1,2],[3,4],[5,1]] },
                   { "kind": "vfold", "cut": [[50,70],[50,140]], "point": [80,105] } ] }"#,
        )
        .expect("the example in the issue parses");
        assert_eq!(d.features.len(), 4, "all four kinds parse");
        assert_eq!(d.features[0], FeatureSpec::Box { from: [44.0, 80.0], to: [104.0, 130.0] });
        assert_eq!(d.name.as_deref(), Some("t"));
    }

    #[test]
    fn unknown_fields_are_allowed_and_name_is_optional() {
        let d = Design::from_json(
            r#"{"foldlings":1,"card":{"width":100,"height":100,"colour":"red"},"extra":3,
                "features":[{"kind":"box","from":[1,2],"to":[3,4],"later":true}]}"#,
        )
        .expect("unknown fields are ignored");
        assert_eq!(d.name, None);
        assert_eq!(d.features.len(), 1);
    }

    #[test]
    fn newer_format_is_refused_by_version() {
        let e = Design::from_json(r#"{"foldlings":2,"card":{"width":1,"height":1},"features":[{"kind":"spiral"}]}"#)
            .unwrap_err();
        assert_eq!(e, DesignError::Version(2));
        assert!(e.to_string().contains("newer"), "message says newer: {e}");
    }

    #[test]
    fn malformed_json_reports_line_and_column() {
        let e = Design::from_json("{\n \"foldlings\": 1,\n \"card\": {\"width\": 1,,}}").unwrap_err();
        let m = e.to_string();
        assert!(m.contains("line 3") && m.contains("column"), "line and column in: {m}");
    }

    #[test]
    fn unknown_kind_is_a_syntax_error_naming_it() {
        let e = Design::from_json(r#"{"foldlings":1,"card":{"width":10,"height":10},"features":[{"kind":"spiral"}]}"#)
            .unwrap_err();
        assert!(matches!(e, DesignError::Syntax(_)), "{e:?}");
        assert!(e.to_string().contains("spiral"), "names the kind: {e}");
    }

    #[test]
    fn bad_sizes_are_invalid() {
        for card in [r#"{"width":0,"height":10}"#, r#"{"width":-3,"height":10}"#, r#"{"width":10,"height":1e9}"#] {
            let e = Design::from_json(&format!(r#"{{"foldlings":1,"card":{card}}}"#)).unwrap_err();
            assert!(matches!(e, DesignError::Invalid(_)), "{card}: {e:?}");
        }
        let e = Design::from_json(r#"{"foldlings":1,"card":{"width":1e999,"height":1}}"#).unwrap_err();
        assert!(matches!(e, DesignError::Syntax(_)), "out-of-range number: {e:?}");
    }

    #[test]
    fn options_load_save_and_default() {
        let d = Design::from_json(
            r#"{"foldlings":1,"card":{"width":148,"height":210},"features":[
                {"kind":"box","from":[10,80],"to":[40,130],"mirror":true,"top_fold":85},
                {"kind":"box","from":[60,80],"to":[80,130]}]}"#,
        )
        .expect("options parse");
        assert!(d.options(0).mirror && d.options(0).top_fold == Some(85.0), "{:?}", d.options(0));
        assert_eq!(d.options(1), FeatureOptions::default());
        assert_eq!(d.options(7), FeatureOptions::default(), "out of range means defaults");
        let back = Design::from_json(&d.to_json()).expect("round trip");
        assert_eq!(back.options(0), d.options(0));
        assert!(!d.to_json().contains("bottom_fold"), "defaults are not written");
        let e = Design::from_json(r#"{"foldlings":1,"card":{"width":1,"height":1},"features":[{"kind":"box","from":[0,0],"to":[1,1],"mirror":3}]}"#).unwrap_err();
        assert!(e.to_string().contains("feature 0"), "{e}");
    }

    #[test]
    fn profile_is_optional_defaults_to_hand_and_is_written_only_when_set() {
        let d = Design::from_json(r#"{"foldlings":1,"card":{"width":148,"height":210}}"#).expect("no profile loads");
        assert_eq!(d.profile, DesignProfile::Known(ProfileName::Hand));
        assert!(!d.to_json().contains("profile"), "the default is not written: {}", d.to_json());
        let d =
            Design::from_json(r#"{"foldlings":1,"card":{"width":148,"height":210},"profile":"laser"}"#).expect("loads");
        assert_eq!(d.profile, DesignProfile::Known(ProfileName::Laser));
        let back = Design::from_json(&d.to_json()).expect("round trip");
        assert_eq!(back.profile, DesignProfile::Known(ProfileName::Laser), "{}", d.to_json());
        // Written as the strings were: the name, and nothing for the default.
        for p in ProfileName::ALL {
            let mut d = Design::new(148.0, 210.0);
            d.profile = p.into();
            let field = format!("\"profile\": \"{}\"", p.name());
            assert_eq!(d.to_json().contains(&field), p != ProfileName::Hand, "{p:?}: {}", d.to_json());
        }
        // Names are read as the profile lookup reads them: any case, spaces around ignored.
        let d = Design::from_json(r#"{"foldlings":1,"card":{"width":148,"height":210},"profile":" Plotter"}"#)
            .expect("loads");
        assert_eq!(d.profile, DesignProfile::Known(ProfileName::Plotter));
        // An unknown name loads, applies the default's limits, and is written back as it was.
        let d = Design::from_json(r#"{"foldlings":1,"card":{"width":148,"height":210},"profile":"waterjet"}"#)
            .expect("an unknown profile loads");
        assert_eq!(d.profile, DesignProfile::Unknown("waterjet".into()));
        assert_eq!((d.profile.known(), d.profile.or_default()), (None, ProfileName::Hand));
        assert!(d.to_json().contains("\"profile\": \"waterjet\""), "nothing lost: {}", d.to_json());
        let e = Design::from_json(r#"{"foldlings":1,"card":{"width":148,"height":210},"profile":3}"#).unwrap_err();
        assert!(matches!(e, DesignError::Syntax(_)) && e.to_string().contains("string"), "{e}");
    }

    #[test]
    fn floats_round_trip_exactly() {
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Box { from: [103.99999237060548, 0.1 + 0.2], to: [1.0 / 3.0, 2.0f64.sqrt()] });
        let back = Design::from_json(&d.to_json()).expect("own output parses");
        assert_eq!(back.features, d.features, "every coordinate comes back bit for bit (autosave then reload)");
    }

    #[test]
    fn round_trips() {
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Box { from: [10.0, 20.0], to: [30.0, 40.0] });
        let back = Design::from_json(&d.to_json()).expect("own output parses");
        assert_eq!(back, d);
    }
}

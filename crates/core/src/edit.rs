//! Edits of a design that need the solved structure.

use crate::design::{Card, Design, FeatureSpec, MAX_CARD_SIDE};
use crate::geom::{EPS, MIN_EDGE};
use crate::model::Model;
use crate::refusal::Reason;
use crate::sketch::{self, Refusal};
use kurbo::{Rect, Shape};
use std::fmt;

/// Delete feature `index` and everything drawn on it.
///
/// A feature's descendants stand on its folds (their driving folds belong to it or to one of
/// its descendants), so they cannot stay without it: deleting a feature deletes its whole
/// subtree. Holes cut out of its planes go too. Returns the new design and the indices (in the
/// old design) of every feature removed, in order.
pub fn delete(design: &Design, index: usize) -> Result<(Design, Vec<usize>), Refusal> {
    if index >= design.features.len() {
        return Err(Refusal::new(index, "feature", Reason::NoSuchFeature { count: design.features.len() }));
    }
    let m = Model::solve(design)?;
    let feats = m.features();
    // A solved feature belongs to the subtree when its parent chain reaches `index`.
    let mut doomed = vec![false; design.features.len()];
    doomed[index] = true;
    for (e, f) in feats.iter().enumerate() {
        let mut p = f.parent;
        while let Some(q) = p {
            if m.origin[q].0 == index {
                doomed[m.origin[e].0] = true;
                break;
            }
            p = feats[q].parent;
        }
    }
    let removed: Vec<usize> = (0..design.features.len()).filter(|&i| doomed[i]).collect();
    let mut out = Design { features: vec![], options: vec![], ..design.clone() };
    for (i, f) in design.features.iter().enumerate() {
        if !doomed[i] {
            out.features.push(f.clone());
            out.set_options(out.features.len() - 1, design.options(i));
        }
    }
    Ok((out, removed))
}

/// Smallest card side [`resize`] accepts (mm): smaller than any card anyone folds (a business
/// card is 50 mm), and room for a master card's two halves with paper around a feature.
pub const MIN_CARD_SIDE: f64 = 10.0;

/// Why a card cannot be resized.
#[derive(Clone, Debug, PartialEq)]
pub enum ResizeError {
    /// The size is not a size: the card's `side` ("width" or "height") of `value` mm is not a
    /// number, or not from [`MIN_CARD_SIDE`] to [`MAX_CARD_SIDE`] mm. Bad input.
    Invalid { side: &'static str, value: f64 },
    /// A feature would leave the card or come too close to its edge
    /// ([`Reason::OffResizedCard`]): the refusal names the design's feature.
    Refused(Refusal),
    /// The design does not fold as it is, so it is not resized.
    AsItIs(Refusal),
    /// Resized to `width` × `height` mm, the design does not fold (it should not happen).
    Resized { width: f64, height: f64, refusal: Refusal },
}

impl ResizeError {
    /// The solver's refusal, if that is why.
    pub fn refusal(&self) -> Option<&Refusal> {
        match self {
            ResizeError::Invalid { .. } => None,
            ResizeError::Refused(r) | ResizeError::AsItIs(r) | ResizeError::Resized { refusal: r, .. } => Some(r),
        }
    }

    /// The words a person reads, without internal feature numbers.
    pub fn plain_words(&self) -> String {
        match self {
            ResizeError::Invalid { .. } => self.to_string(),
            ResizeError::Refused(r) => r.plain_words(),
            ResizeError::AsItIs(r) => format!("the design does not fold as it is, so it is not resized: {}", r.plain_words()),
            ResizeError::Resized { width, height, refusal } => {
                format!("resized to {width} × {height} mm, it does not fold: {}", refusal.plain_words())
            }
        }
    }
}

impl fmt::Display for ResizeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ResizeError::Invalid { side, value } if !value.is_finite() => {
                write!(f, "the card's {side} must be a number of millimetres, not {value}")
            }
            ResizeError::Invalid { side, value } => {
                write!(f, "a card {side} of {value} mm is outside {MIN_CARD_SIDE}–{MAX_CARD_SIDE} mm")
            }
            ResizeError::Refused(r) => write!(f, "{r}"),
            ResizeError::AsItIs(r) => write!(f, "the design does not fold as it is, so it is not resized: {r}"),
            ResizeError::Resized { width, height, refusal } => {
                write!(f, "resized to {width} × {height} mm, it does not fold: {refusal}")
            }
        }
    }
}

impl std::error::Error for ResizeError {}

/// What the solver measures against the sheet's edge for feature `i` (its `check_on_sheet`
/// rectangle): a box's rectangle with dragged folds, a polygon's or freeform's shape as
/// solved, a V-fold's cut and point. Mirror twins need no rectangle of their own: resizing keeps
/// the card's centre line, so a twin's margins are its original's, left and right swapped.
fn extent(design: &Design, i: usize) -> Option<Rect> {
    let points = |pts: &[[f64; 2]]| {
        let mut it = pts.iter();
        let first = it.next()?;
        Some(it.fold(Rect::new(first[0], first[1], first[0], first[1]), |r, p| r.union_pt((p[0], p[1]))))
    };
    match &design.features[i] {
        FeatureSpec::Box { from, to } => {
            let o = design.options(i);
            let mut r = Rect::from_points((from[0], from[1]), (to[0], to[1]));
            if let Some(y) = o.top_fold {
                r.y0 = y;
            }
            if let Some(y) = o.bottom_fold {
                r.y1 = y;
            }
            Some(r)
        }
        FeatureSpec::Polygon { points: pts } => Some(sketch::polygon_path(pts).map(|p| p.bounding_box()).ok().or_else(|| points(pts))?),
        FeatureSpec::Freeform { points: pts } => Some(sketch::freeform_path(pts).map(|p| p.bounding_box()).ok().or_else(|| points(pts))?),
        FeatureSpec::Vfold { cut, point } => {
            let mut all = cut.clone();
            all.push(*point);
            points(&all)
        }
    }
}

/// Resize the card to `width` × `height` mm, keeping every feature where it is relative to the
/// central fold and to the card's vertical centre line: every point moves by half the change
/// of each side, `(x, y) ↦ (x + (width − W)/2, y + (height − H)/2)` (dragged fold heights too),
/// so the central fold stays central and mirror twins stay mirrored.
///
/// Refused ([`ResizeError::Refused`], naming the first feature in the design's order) when a
/// feature would leave the card or come closer to its edge than [`MIN_EDGE`] (the solver's
/// margin); the message gives the smallest card this design fits. Also refused when the design
/// does not fold as it is, or (it should not happen) does not fold resized: the result solves
/// whenever it is returned. A size that is not a finite number from [`MIN_CARD_SIDE`] to
/// [`MAX_CARD_SIDE`] mm is [`ResizeError::Invalid`]. The design given is never changed.
pub fn resize(design: &Design, width: f64, height: f64) -> Result<Design, ResizeError> {
    for (name, v) in [("width", width), ("height", height)] {
        if !v.is_finite() || !(MIN_CARD_SIDE..=MAX_CARD_SIDE).contains(&v) {
            return Err(ResizeError::Invalid { side: name, value: v });
        }
    }
    Model::solve(design).map_err(ResizeError::AsItIs)?;
    let Card { width: w0, height: h0 } = design.card;
    let (dx, dy) = ((width - w0) / 2.0, (height - h0) / 2.0);
    // Margins now, per feature: left, top, right, bottom.
    let extents: Vec<Option<Rect>> = (0..design.features.len()).map(|i| extent(design, i)).collect();
    let (mut side_x, mut side_y) = (f64::INFINITY, f64::INFINITY);
    for r in extents.iter().flatten() {
        side_x = side_x.min(r.x0).min(w0 - r.x1);
        side_y = side_y.min(r.y0).min(h0 - r.y1);
    }
    let fits = (w0 - 2.0 * (side_x - MIN_EDGE), h0 - 2.0 * (side_y - MIN_EDGE));
    for (i, r) in extents.iter().enumerate() {
        let Some(r) = r else { continue };
        let margins = [
            (r.x0 + dx, "left"),
            (r.y0 + dy, "top"),
            (width - (r.x1 + dx), "right"),
            (height - (r.y1 + dy), "bottom"),
        ];
        let Some(&(m, side)) = margins.iter().min_by(|a, b| a.0.total_cmp(&b.0)) else { continue };
        if m < MIN_EDGE - EPS {
            let reason = Reason::OffResizedCard {
                width,
                height,
                side,
                margin: m,
                fits: (fits.0.max(MIN_CARD_SIDE), fits.1.max(MIN_CARD_SIDE)),
            };
            return Err(ResizeError::Refused(Refusal::new(i, design.features[i].kind_name(), reason)));
        }
    }
    let shift = |p: &[f64; 2]| [p[0] + dx, p[1] + dy];
    let mut out = design.clone();
    out.card = Card { width, height };
    for f in &mut out.features {
        *f = match f {
            FeatureSpec::Box { from, to } => FeatureSpec::Box { from: shift(from), to: shift(to) },
            FeatureSpec::Polygon { points } => FeatureSpec::Polygon { points: points.iter().map(shift).collect() },
            FeatureSpec::Freeform { points } => FeatureSpec::Freeform { points: points.iter().map(shift).collect() },
            FeatureSpec::Vfold { cut, point } => FeatureSpec::Vfold { cut: cut.iter().map(shift).collect(), point: shift(point) },
        };
    }
    for o in &mut out.options {
        o.top_fold = o.top_fold.map(|y| y + dy);
        o.bottom_fold = o.bottom_fold.map(|y| y + dy);
    }
    Model::solve(&out).map_err(|refusal| ResizeError::Resized { width, height, refusal })?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::FeatureSpec;

    #[test]
    fn deleting_a_parent_deletes_its_subtree_and_keeps_the_rest() {
        let mut d = Design::new(148.0, 210.0);
        for (a, b) in [
            ([20., 50.], [128., 150.]), // 0
            ([35., 70.], [113., 110.]), // 1 on 0
            ([50., 80.], [98., 96.]),   // 2 on 1
            ([5., 10.], [15., 20.]),    // 3 hole on the backdrop
            ([40., 120.], [60., 140.]), // 4 hole in 0's front
        ] {
            d.features.push(FeatureSpec::Box { from: a, to: b });
        }
        let m = Model::solve(&d).expect("folds");
        assert_eq!(m.features()[4].parent, Some(0), "the hole is held by box 0");
        let (after, removed) = delete(&d, 1).expect("delete works");
        assert_eq!(removed, vec![1, 2], "box 1 and the box on it");
        assert_eq!(after.features.len(), 3);
        Model::solve(&after).expect("what is left still folds");
        let (after, removed) = delete(&d, 0).expect("delete works");
        assert_eq!(removed, vec![0, 1, 2, 4], "everything on box 0, its hole included");
        assert_eq!(after.features, vec![d.features[3].clone()]);
        assert!(delete(&d, 9).is_err(), "no such feature");
    }

    fn boxes(card: (f64, f64), list: &[([f64; 2], [f64; 2])]) -> Design {
        let mut d = Design::new(card.0, card.1);
        for (a, b) in list {
            d.features.push(FeatureSpec::Box { from: *a, to: *b });
        }
        d
    }

    /// Each feature's offsets from the central fold and from the centre line, per point.
    fn offsets(d: &Design) -> Vec<Vec<[f64; 2]>> {
        d.features.iter().map(|f| f.points().iter().map(|p| [p[0] - d.card.width / 2.0, p[1] - d.card.height / 2.0]).collect()).collect()
    }

    fn assert_same_offsets(a: &Design, b: &Design) {
        for (i, (fa, fb)) in offsets(a).iter().zip(offsets(b)).enumerate() {
            for (p, q) in fa.iter().zip(&fb) {
                assert!((p[0] - q[0]).abs() < 1e-9 && (p[1] - q[1]).abs() < 1e-9, "feature {i} keeps its place: {p:?} vs {q:?}");
            }
        }
    }

    #[test]
    fn growing_keeps_features_in_place_relative_to_the_fold_and_centre_line() {
        let city = Design::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/examples/city.json"))).expect("example loads");
        let big = resize(&city, 200.0, 300.0).expect("growing always fits");
        assert_eq!((big.card.width, big.card.height), (200.0, 300.0), "new size");
        assert_eq!(big.features.len(), city.features.len(), "every feature kept");
        assert_same_offsets(&city, &big);
        let m = Model::solve(&big).expect("the grown card folds");
        for theta in crate::model::CHECK_ANGLES {
            let v = crate::check::invariants(&m, theta);
            assert!(v.is_empty(), "{theta}°: {v:?}");
        }
        assert!(crate::collision::sweep(&m).is_empty(), "no collisions");
        // Mirror twins stay mirrored and dragged folds move with their box.
        let mut d = boxes((148.0, 210.0), &[([20., 80.], [50., 130.]), ([60., 70.], [88., 140.])]);
        d.set_options(0, crate::design::FeatureOptions { mirror: true, ..Default::default() });
        d.set_options(1, crate::design::FeatureOptions { top_fold: Some(75.0), bottom_fold: Some(135.0), ..Default::default() });
        let r = resize(&d, 160.0, 250.0).expect("fits");
        assert!(r.options(0).mirror, "still mirrored");
        assert_eq!((r.options(1).top_fold, r.options(1).bottom_fold), (Some(95.0), Some(155.0)), "dragged folds follow: +20 mm");
        let (m0, m1) = (Model::solve(&d).unwrap(), Model::solve(&r).unwrap());
        assert_eq!(m0.features().len(), m1.features().len(), "the twin is still there");
        let twin = &m1.features()[1].bbox;
        assert!((twin.x0 - (160.0 - 56.0)).abs() < 1e-9 && (twin.x1 - (160.0 - 26.0)).abs() < 1e-9, "twin across the new centre line: {twin:?}");
        // V-folds, polygons and freeform shapes too.
        let mixed = crate::testing::mixed(8);
        let r = resize(&mixed, mixed.card.width + 30.0, 260.0).expect("fits");
        assert_same_offsets(&mixed, &r);
    }

    #[test]
    fn shrinking_to_the_limit_works_and_just_past_it_is_refused() {
        // Box 0 is 20 mm from the left edge and 80 mm from the top and bottom; box 1 is 30 mm
        // from the right. The card fits from 148 − 2·19 = 110 wide and 210 − 2·79 = 52 tall.
        let d = boxes((148.0, 210.0), &[([20., 80.], [50., 130.]), ([60., 90.], [118., 120.])]);
        let original = d.clone();
        let r = resize(&d, 110.0, 52.0).expect("exactly at the limit fits");
        let b = match r.features[0] {
            FeatureSpec::Box { from, .. } => from,
            _ => unreachable!("a box stays a box"),
        };
        assert!((b[0] - 1.0).abs() < 1e-9 && (b[1] - 1.0).abs() < 1e-9, "1 mm of paper left of and above box 0: {b:?}");
        Model::solve(&r).expect("the smallest card still folds");
        let e = resize(&d, 109.9, 52.0).expect_err("0.1 mm narrower does not fit");
        let ResizeError::Refused(e) = e else { panic!("a refusal, not bad input: {e}") };
        assert_eq!(e.feature, 0, "box 0 is the one that no longer fits: {e}");
        assert!(
            matches!(e.reason, Reason::OffResizedCard { side: "left", margin, fits, .. } if (margin - 0.95).abs() < 1e-9 && (fits.0 - 110.0).abs() < 1e-9 && (fits.1 - 52.0).abs() < 1e-9),
            "0.95 mm from the left edge, and the smallest card: {e}"
        );
        assert!(e.to_string().contains("0.95 mm from the card's left edge") && e.to_string().contains("from 110.00 × 52.00 mm"), "{e}");
        let e = resize(&d, 110.0, 51.9).expect_err("0.1 mm shorter does not fit");
        let t = e.to_string();
        assert!(t.contains("at 110 × 51.9 mm it would come 0.95 mm from the card's") && (t.contains("top edge") || t.contains("bottom edge")), "{t}");
        // Far too small: both boxes leave the card; the first is named.
        let e = resize(&d, 40.0, 52.0).expect_err("far too narrow");
        let ResizeError::Refused(e) = e else { panic!("a refusal: {e}") };
        assert_eq!(e.feature, 0, "{e}");
        assert!(matches!(e.reason, Reason::OffResizedCard { side: "left", margin, .. } if margin < 0.0), "past the left edge: {e}");
        assert_eq!(d, original, "the design given is untouched");
    }

    #[test]
    fn sizes_that_are_not_sizes_are_bad_input() {
        let d = boxes((148.0, 210.0), &[([20., 80.], [50., 130.])]);
        for (w, h, what) in [
            (f64::NAN, 100.0, "not NaN"),
            (100.0, f64::INFINITY, "not inf"),
            (0.0, 100.0, "outside"),
            (-148.0, 210.0, "outside"),
            (9.99, 210.0, "outside"),
            (148.0, 1e5, "outside"),
        ] {
            let bad = if w.is_finite() && (MIN_CARD_SIDE..=MAX_CARD_SIDE).contains(&w) { ("height", h) } else { ("width", w) };
            match resize(&d, w, h) {
                Err(e @ ResizeError::Invalid { side, value }) => {
                    assert!(side == bad.0 && (value == bad.1 || value.is_nan() && bad.1.is_nan()), "{w} × {h}: {e:?}");
                    assert!(e.to_string().contains(what), "{w} × {h}: {e}");
                }
                other => panic!("{w} × {h} is bad input, got {other:?}"),
            }
        }
        // A design that does not fold is refused as it is, not resized.
        let bad = boxes((148.0, 210.0), &[([20., 80.], [50., 130.]), ([40., 90.], [80., 120.])]);
        let e = resize(&bad, 200.0, 300.0).expect_err("does not fold");
        assert!(matches!(&e, ResizeError::AsItIs(r) if r.feature == 1), "{e}");
        assert!(e.to_string().contains("as it is"), "{e}");
    }
}

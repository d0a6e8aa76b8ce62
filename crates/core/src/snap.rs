//! Drawing within a fabrication profile: a feature just drawn that the profile cannot make is
//! moved the least distance that makes it (snapping out of the violation), or refused with the
//! profile's reason.
//!
//! The rule, as a designer would expect it: a shape drawn a little too close to a fold or to
//! another cut is nudged away by a small step, at most [`MAX_NUDGE_FACTOR`] times the profile's
//! largest limit; the smallest nudge wins, straight moves before diagonal ones. Only the
//! violations the new feature is blamed for count (an old design's own violations are not the
//! new shape's fault). A feature that no such nudge fixes is refused, with the first violation
//! in the profile's words. A box the solver itself refuses (a cut or fold closer than the paper
//! allows, a piece too short, its top a hair from a fold) gets the same nudges before the
//! refusal stands.

use crate::design::{Design, FeatureOptions, FeatureSpec};
use crate::fabrication::{self, Profile, Violation};
use crate::model::Model;
use crate::sketch::Refusal;
use std::fmt;

/// The largest nudge, as a multiple of the profile's largest limit.
pub const MAX_NUDGE_FACTOR: f64 = 1.5;

/// What [`fit`] did with a new feature.
#[derive(Clone, Debug, PartialEq)]
pub enum Fit {
    /// It is fine where it was drawn.
    AsDrawn(Design),
    /// It was moved by `[dx, dy]` mm; the design holds the moved feature.
    Moved(Design, [f64; 2]),
}

/// Why [`fit_solved`] does not take a new feature.
#[derive(Clone, Debug, PartialEq)]
pub enum NotFitted {
    /// The solver refuses the design as drawn (with the refusal's places and plain words).
    Refused(Refusal),
    /// The profile's reason, when no nudge helps.
    Profile(String),
}

impl fmt::Display for NotFitted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NotFitted::Refused(r) => r.fmt(f),
            NotFitted::Profile(s) => f.write_str(s),
        }
    }
}

impl std::error::Error for NotFitted {}

/// The profile violations design feature `index` is blamed for.
pub fn blamed(m: &Model, index: usize, p: &Profile) -> Vec<Violation> {
    fabrication::violations(m, p).into_iter().filter(|v| v.feature == Some(index)).collect()
}

/// Check feature `index` of `design` (just drawn) against profile `p`, nudging it out of
/// violations if a small move does it. `Err`: the solver's refusal of the design as drawn, or
/// the profile's reason when no nudge helps.
pub fn fit(design: &Design, index: usize, p: &Profile) -> Result<Fit, NotFitted> {
    fit_solved(design, index, p).map(|(d, _, moved)| match moved {
        None => Fit::AsDrawn(d),
        Some(offset) => Fit::Moved(d, offset),
    })
}

/// [`fit`], also returning the solved model of the design it settles on (so the caller need
/// not solve it again) and the move, if any.
///
/// A box the solver refuses where it was drawn, sloppily (a corner a fraction of a millimetre
/// off a neighbour's cut, a top a hair from a fold), gets the same nudges: the smallest that
/// makes the design fold and keep within the profile wins. Only boxes: a freehand stroke's own
/// repair already widens and moves what it can, and a stroke or polygon still refused is shown
/// where, for the person to change. Any other refusal, or one no nudge fixes, stands as it was;
/// trying costs up to 8 solves a quarter millimetre of reach.
pub fn fit_solved(design: &Design, index: usize, p: &Profile) -> Result<(Design, Model, Option<[f64; 2]>), NotFitted> {
    let reach = p.min_edge.max(p.cut_fold).max(p.cut_cut) * MAX_NUDGE_FACTOR;
    let m = match Model::solve(design) {
        Ok(m) => m,
        Err(r) => {
            let boxed = matches!(design.features.get(index), Some(FeatureSpec::Box { .. }));
            if r.feature != index || !boxed {
                return Err(NotFitted::Refused(r));
            }
            return nudged(design, index, p, reach).ok_or(NotFitted::Refused(r));
        }
    };
    let first = blamed(&m, index, p);
    let Some(reason) = first.first() else { return Ok((design.clone(), m, None)) };
    nudged(design, index, p, reach).ok_or_else(|| {
        NotFitted::Profile(format!("{} (and no nudge of up to {:.1} mm fixes it)", reason.line(p), reach))
    })
}

/// The smallest move of feature `index` (of any kind), within the nudges' reach, after which
/// `design` folds and keeps within profile `p`: the fix the app offers in one tap beside a
/// refusal. Up to 8 solves a quarter millimetre of reach.
pub fn suggest_move(design: &Design, index: usize, p: &Profile) -> Option<[f64; 2]> {
    let reach = p.min_edge.max(p.cut_fold).max(p.cut_cut) * MAX_NUDGE_FACTOR;
    nudged(design, index, p, reach).and_then(|(_, _, off)| off)
}

/// The design with feature `index` moved by the smallest of [`nudges`] up to `reach` after
/// which it folds and nothing of profile `p` is blamed on it, its model and the move.
fn nudged(design: &Design, index: usize, p: &Profile, reach: f64) -> Option<(Design, Model, Option<[f64; 2]>)> {
    nudges(reach).into_iter().find_map(|offset| {
        let moved = translated(design, index, offset).filter(|d| d.validate().is_ok())?;
        // Only whether it folds counts here, not which feature a refusal names.
        let m = Model::solve_after(&moved, index).ok()?;
        blamed(&m, index, p).is_empty().then_some((moved, m, Some(offset)))
    })
}

/// Candidate moves, shortest first: steps of a quarter millimetre up to `reach`, in the four
/// straight directions, then the four diagonals.
fn nudges(reach: f64) -> Vec<[f64; 2]> {
    let mut out = vec![];
    let steps = (reach / 0.25).ceil().max(1.0) as usize;
    for k in 1..=steps {
        let r = k as f64 * 0.25;
        out.extend([[0.0, -r], [0.0, r], [-r, 0.0], [r, 0.0]]);
        let d = r / std::f64::consts::SQRT_2;
        out.extend([[-d, -d], [d, -d], [-d, d], [d, d]]);
    }
    out
}

/// The design with feature `index` (and any dragged fold heights) moved by `offset` mm.
pub fn translated(design: &Design, index: usize, [dx, dy]: [f64; 2]) -> Option<Design> {
    let mut d = design.clone();
    let mv = |p: &[f64; 2]| [p[0] + dx, p[1] + dy];
    let spec = match d.features.get(index)? {
        FeatureSpec::Box { from, to } => FeatureSpec::Box { from: mv(from), to: mv(to) },
        FeatureSpec::Polygon { points } => FeatureSpec::Polygon { points: points.iter().map(mv).collect() },
        FeatureSpec::Freeform { points } => FeatureSpec::Freeform { points: points.iter().map(mv).collect() },
        FeatureSpec::Vfold { cut, point } => FeatureSpec::Vfold { cut: cut.iter().map(mv).collect(), point: mv(point) },
    };
    d.features[index] = spec;
    let o = d.options(index);
    d.set_options(
        index,
        FeatureOptions { top_fold: o.top_fold.map(|y| y + dy), bottom_fold: o.bottom_fold.map(|y| y + dy), ..o },
    );
    Some(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fabrication::profile;

    fn card_with(boxes: &[([f64; 2], [f64; 2])]) -> Design {
        let mut d = Design::new(148.0, 210.0);
        for &(from, to) in boxes {
            d.features.push(FeatureSpec::Box { from, to });
        }
        d
    }

    #[test]
    fn a_box_drawn_too_close_to_a_neighbour_is_nudged_just_clear_of_it() {
        let hand = profile("hand").expect("hand profile");
        // Box 1's left side is 1.5 mm from box 0's right side: the solver takes it (> 1 mm), the
        // hand profile (2 mm between cuts) does not.
        let d = card_with(&[([20., 60.], [50., 150.]), ([51.5, 70.], [80., 140.])]);
        Model::solve(&d).expect("the solver accepts 1.5 mm");
        let m = Model::solve(&d).unwrap();
        assert!(!blamed(&m, 1, hand).is_empty(), "1.5 mm breaks the hand profile");
        let Fit::Moved(moved, [dx, dy]) = fit(&d, 1, hand).expect("a nudge fixes it") else {
            panic!("expected a move")
        };
        assert!(dx > 0.0 && dy.abs() < 1e-9, "moved right, away from box 0: {dx} {dy}");
        assert!((0.5..=1.0 + 1e-9).contains(&dx), "by little more than the shortfall of 0.5 mm: {dx}");
        let m = Model::solve(&moved).expect("the moved design folds");
        assert!(blamed(&m, 1, hand).is_empty(), "no violation left: {:?}", blamed(&m, 1, hand));
        assert_eq!(moved.features[0], d.features[0], "the old box stays");
    }

    #[test]
    fn a_box_fine_for_the_profile_is_left_alone_and_laser_allows_closer_work() {
        let hand = profile("hand").unwrap();
        let laser = profile("laser").unwrap();
        let d = card_with(&[([20., 60.], [50., 150.]), ([53., 70.], [80., 140.])]);
        assert_eq!(fit(&d, 1, hand), Ok(Fit::AsDrawn(d.clone())), "3 mm apart is fine by hand");
        let close = card_with(&[([20., 60.], [50., 150.]), ([51.5, 70.], [80., 140.])]);
        assert_eq!(
            fit(&close, 1, laser),
            Ok(Fit::AsDrawn(close.clone())),
            "1.5 mm is fine on a laser (1 mm between cuts)"
        );
    }

    #[test]
    fn a_feature_no_nudge_can_fix_is_refused_with_the_profiles_reason() {
        let hand = profile("hand").unwrap();
        // A box 5 mm from both sides of the sheet, for a profile whose shortest edge is 6 mm:
        // the card's fold is left 5 mm long each side, and moving away from one edge shortens
        // the other piece.
        let wide = Profile {
            name: "wide",
            about: "a test profile",
            min_edge: 6.0,
            cut_fold: 2.0,
            cut_cut: 2.0,
            thickness: 0.3,
            kerf: 0.1,
        };
        let d = card_with(&[([5., 60.], [143., 150.])]);
        let m = Model::solve(&d).expect("the solver takes 5 mm margins");
        let v = blamed(&m, 0, &wide);
        assert!(
            v.iter().any(|v| v.what.contains("between two junctions is 5.00 mm")),
            "the margins break the profile: {v:?}"
        );
        let e = fit(&d, 0, &wide).expect_err("too wide for the profile wherever it goes");
        assert!(
            matches!(&e, NotFitted::Profile(p) if p.contains("profile wide") && p.contains("no nudge")),
            "says the profile and that nudging did not help: {e}"
        );
        // Squeezed 1.5 mm between two boxes, the hand profile snaps the new box's side onto its
        // neighbour's cut (they become one cut), which the solver accepts.
        let d = card_with(&[([20., 60.], [50., 150.]), ([80., 60.], [110., 150.]), ([51.5, 70.], [78.5, 140.])]);
        let Ok(Fit::Moved(moved, [dx, _])) = fit(&d, 2, hand) else { panic!("expected a snap onto a neighbour") };
        assert!((dx.abs() - 1.5).abs() < 1e-9, "moved by the gap, onto a neighbour's cut: {dx}");
        Model::solve(&moved).expect("the snapped design folds");
        // A design the solver refuses is refused with the solver's reason.
        let bad = card_with(&[([140., 60.], [160., 150.])]);
        let e = fit(&bad, 0, hand).expect_err("past the sheet's edge");
        assert!(
            matches!(&e, NotFitted::Refused(r) if matches!(r.reason, crate::refusal::Reason::OffSheet { .. })),
            "the solver's own reason, not the profile's: {e}"
        );
    }

    #[test]
    fn sloppy_boxes_the_solver_refuses_are_nudged_into_a_place_that_folds() {
        let hand = profile("hand").unwrap();
        // A box drawn 0.5 mm off its neighbour's cut: the solver refuses it (closer than 1 mm).
        let d = card_with(&[([20., 60.], [50., 150.]), ([50.5, 70.], [80., 140.])]);
        let r = Model::solve(&d).expect_err("0.5 mm between cuts is refused");
        assert_eq!((r.feature, r.at.len()), (1, 2), "the new box is blamed, at two places: {r:?}");
        let (moved, m, off) = fit_solved(&d, 1, hand).expect("a nudge fixes it");
        let [dx, dy] = off.expect("it was moved");
        // The smallest move: half a millimetre left, onto the neighbour's cut (they join).
        assert!((dx + 0.5).abs() < 1e-9 && dy.abs() < 1e-9, "moved 0.5 mm onto the neighbour's cut: {dx} {dy}");
        assert!(blamed(&m, 1, hand).is_empty(), "within the profile: {:?}", blamed(&m, 1, hand));
        assert_eq!(moved.features[0], d.features[0], "the old box stays");
        for theta in crate::model::CHECK_ANGLES {
            let v = crate::check::invariants(&m, theta);
            assert!(v.is_empty(), "the nudged design folds at {theta}°: {v:?}");
        }
        // A box whose top is 0.3 mm from the fold it stands beside (box 0's top fold at y = 50).
        let d = card_with(&[([20., 50.], [128., 150.]), ([40., 50.3], [100., 120.])]);
        let r = Model::solve(&d).expect_err("a top 0.3 mm from a fold is refused");
        assert!(
            r.feature == 1
                && matches!(r.reason, crate::refusal::Reason::NearFold { side: crate::shape::Side::Top, gap, fold_y } if (gap - 0.3).abs() < 1e-9 && fold_y == 50.0),
            "the new box is refused for its top: {r:?}"
        );
        assert!(r.plain_words().contains("its top edge is 0.30 mm from a fold"), "{}", r.plain_words());
        let (_, m, off) = fit_solved(&d, 1, hand).expect("a nudge fixes it");
        let [dx, dy] = off.expect("it was moved");
        let reach = hand.min_edge.max(hand.cut_fold).max(hand.cut_cut) * MAX_NUDGE_FACTOR;
        assert!(dx.hypot(dy) <= reach + 1e-9, "by at most the nudge reach {reach}: {dx} {dy}");
        assert!(blamed(&m, 1, hand).is_empty(), "within the profile after the move");
        // A box 0.5 mm past the sheet's edge is moved back onto it.
        let past = card_with(&[([20., 60.], [148.5, 150.])]);
        let (_, _, off) = fit_solved(&past, 0, hand).expect("moved back onto the sheet");
        assert!(off.is_some_and(|[dx, _]| dx < -0.5), "moved left, onto the sheet: {off:?}");
        // A refusal no nudge fixes stands, with the solver's words: a box across a V-fold's
        // slanted folds, 10 mm and more from any way out.
        let mut vf = Design::new(148.0, 210.0);
        vf.features.push(FeatureSpec::Vfold { cut: vec![[50., 70.], [50., 140.]], point: [80., 105.] });
        vf.features.push(FeatureSpec::Box { from: [55., 95.], to: [75., 115.] });
        let e = fit_solved(&vf, 1, hand).expect_err("no nudge takes it off the slanted folds");
        assert!(
            matches!(&e, NotFitted::Refused(r) if matches!(r.reason, crate::refusal::Reason::SlantedFold { .. } | crate::refusal::Reason::Slanted { .. })),
            "the solver's refusal stands: {e}"
        );
    }

    #[test]
    fn translation_moves_every_point_and_dragged_folds() {
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Polygon { points: vec![[40., 60.], [100., 60.], [110., 150.]] });
        d.set_options(0, FeatureOptions { top_fold: Some(80.0), ..FeatureOptions::default() });
        let t = translated(&d, 0, [1.0, -2.0]).expect("feature 0 exists");
        assert_eq!(t.features[0], FeatureSpec::Polygon { points: vec![[41., 58.], [101., 58.], [111., 148.]] });
        assert_eq!(t.options(0).top_fold, Some(78.0), "the dragged fold moves with it");
        assert!(translated(&d, 3, [1.0, 0.0]).is_none(), "no feature 3");
        assert_eq!(
            nudges(0.5)[..4],
            [[0.0, -0.25], [0.0, 0.25], [-0.25, 0.0], [0.25, 0.0]],
            "shortest, straight moves first"
        );
    }
}

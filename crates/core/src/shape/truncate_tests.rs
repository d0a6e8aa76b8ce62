//! Tests of the truncation ([`super::truncate`]) and of [`super::spans`]: rectangles, houses,
//! diamonds, arches, stars, dragged folds, hinges that hold, and the refusals.

use super::test_shapes::*;
use super::*;
use kurbo::{Line, Shape};

// --- spans and truncate ---

#[test]
fn spanning() {
    let r = poly(&[(10., 60.), (50., 60.), (50., 140.), (10., 140.)]);
    assert!(spans(&r, 100.), "spans 100");
    assert!(!spans(&r, 60.), "touching the top is not spanning");
    assert!(!spans(&r, 150.), "below");
}

fn check_sides(t: &Truncation) {
    let (ty, tx0, tx1) = t.top;
    let (by, bx0, bx1) = t.bottom;
    for (name, side, x0, x1) in [("left", &t.left, tx0, bx0), ("right", &t.right, tx1, bx1)] {
        let first = side.first().expect("a side has segments");
        let last = side.last().expect("a side has segments");
        assert!((first.start() - Point::new(x0, ty)).hypot() < 1e-12, "{name} starts at the top chord end");
        assert!((last.end() - Point::new(x1, by)).hypot() < 1e-12, "{name} ends at the bottom chord end");
        for w in side.windows(2) {
            assert!((w[0].end() - w[1].start()).hypot() < 1e-12, "{name} is continuous");
        }
    }
}

#[test]
fn a_rectangle_keeps_its_edges() {
    let r = poly(&[(10., 60.), (50., 60.), (50., 140.), (10., 140.)]);
    let t = truncate(&r, 100., 4., 2.).expect("a rectangle truncates");
    assert_eq!(t.top, (60., 10., 50.), "top chord is the top edge");
    assert_eq!(t.bottom, (140., 10., 50.), "bottom chord is the bottom edge");
    assert_eq!(t.driving, (10., 50.), "driving chord");
    assert_eq!(t.middle, (100., 10., 50.), "symmetric: the middle fold is on the fold");
    assert_eq!(t.left, vec![PathSeg::Line(Line::new((10., 60.), (10., 140.)))], "left side");
    assert_eq!(t.right, vec![PathSeg::Line(Line::new((50., 60.), (50., 140.)))], "right side");
    assert!(close(t.outline.area(), 3200., 1e-9), "outline area {}", t.outline.area());
}

#[test]
fn a_diamond_is_cut_where_it_is_four_wide() {
    let d = poly(&[(30., 60.), (50., 100.), (30., 140.), (10., 100.)]);
    let t = truncate(&d, 100., 4., 2.).expect("a diamond truncates");
    // width(y) = y - 60 above the fold, 140 - y below.
    assert!(close(t.top.0, 64., 1e-9), "top y {}", t.top.0);
    assert!(close(t.top.1, 28., 1e-9) && close(t.top.2, 32., 1e-9), "top chord {:?}", t.top);
    assert!(close(t.bottom.0, 136., 1e-9), "bottom y {}", t.bottom.0);
    assert!(close(t.bottom.1, 28., 1e-9) && close(t.bottom.2, 32., 1e-9), "bottom chord {:?}", t.bottom);
    assert_eq!(t.middle.0, 100., "64 + (136 - 100) = 100, snapped onto the fold");
    assert!(close(t.middle.1, 10., 1e-9) && close(t.middle.2, 50., 1e-9), "middle chord {:?}", t.middle);
    assert!(close(t.driving.0, 10., 1e-9) && close(t.driving.1, 50., 1e-9), "driving {:?}", t.driving);
    assert_eq!(t.left.len(), 2, "left: two edge pieces through (10,100): {:?}", t.left);
    assert!((t.left[0].end() - Point::new(10., 100.)).hypot() < 1e-12, "left corner");
    assert!((t.right[0].end() - Point::new(50., 100.)).hypot() < 1e-12, "right corner");
    check_sides(&t);
    // 1600 minus two corner triangles of base 4 and height 4.
    assert!(close(t.outline.area(), 1584., 1e-6), "outline area {}", t.outline.area());
    assert!(self_hits(&t.outline).is_empty(), "the outline is simple");
}

#[test]
fn a_house_uses_its_flat_bottom_edge() {
    let h = poly(&[(44., 130.), (104., 130.), (104., 85.), (74., 60.), (44., 85.)]);
    let t = truncate(&h, 105., 1., 2.).expect("a house truncates");
    // Near the apex width = 60 (y - 60) / 25: the first 1 mm chord is at 60 + 25/60 ≈ 60.42,
    // which puts the middle fold at 85.42, only 0.42 mm below the shoulders (the side cuts'
    // corners at y = 85). With 2 mm of clearance the top fold moves down until the middle fold
    // is 2 mm below them: middle 87, top 87 - (130 - 105) = 62, a 60·2/25 = 4.8 mm chord.
    assert!(close(t.top.0, 62., 1e-9), "top y {} vs 62", t.top.0);
    assert!(close(t.top.1, 71.6, 1e-9) && close(t.top.2, 76.4, 1e-9), "top chord is 4.8 mm: {:?}", t.top);
    assert_eq!(t.bottom, (130., 44., 104.), "the bottom edge itself");
    assert!(close(t.middle.0, 87., 1e-9), "middle y {} vs 87", t.middle.0);
    assert!(close(t.middle.1, 44., 1e-9) && close(t.middle.2, 104., 1e-9), "middle chord {:?}", t.middle);
    assert_eq!(t.left.len(), 2, "left: roof piece and wall {:?}", t.left);
    assert_eq!(t.left[1], PathSeg::Line(Line::new((44., 85.), (44., 130.))), "left wall unchanged");
    check_sides(&t);
    // Area: walls 60 x 45 plus the roof triangle above y = 85 minus its tip above the top chord.
    let roof = 0.5 * 60. * 25.;
    let tip = 0.5 * 4.8 * 2.;
    assert!(close(t.outline.area(), 2700. + roof - tip, 1e-6), "outline area {}", t.outline.area());
}

/// How much the outline turns from `a` into `b` at their join (radians), from the chords of
/// the last and first millionth of their parameter ranges.
fn turn(a: &PathSeg, b: &PathSeg) -> f64 {
    let (u, v) = (a.end() - a.eval(1.0 - 1e-6), b.eval(1e-6) - b.start());
    u.cross(v).atan2(u.dot(v)).abs()
}

/// The heights of the joins between consecutive segments of the side cuts that turn by more
/// than `min_turn` (the corners; the chord ends are not joins).
fn side_corners(t: &Truncation, min_turn: f64) -> Vec<f64> {
    [&t.left, &t.right]
        .iter()
        .flat_map(|side| side.windows(2).filter(|w| turn(&w[0], &w[1]) > min_turn).map(|w| w[0].end().y))
        .collect()
}

#[test]
fn a_nearly_symmetric_shape_gets_its_middle_fold_on_the_driving_fold() {
    // A diamond 0.3 mm taller below the fold than above: the middle fold would land 0.3 mm
    // below the driving fold; the bottom fold moves up 0.3 mm instead.
    let d = poly(&[(30.0, 60.0), (50.0, 100.0), (30.0, 140.3), (10.0, 100.0)]);
    let t = truncate(&d, 100.0, 4.0, 1.0).expect("nearly symmetric diamond truncates");
    assert!((t.middle.0 - 100.0).abs() < 1e-9, "middle on the driving fold: {}", t.middle.0);
    assert!((t.top.0 + t.bottom.0 - 200.0).abs() < 1e-9, "top and bottom even about it: {} {}", t.top.0, t.bottom.0);
    assert!((t.top.0 - 64.0).abs() < 1e-9, "top stays where the rule put it: {}", t.top.0);
}

#[test]
fn a_house_middle_fold_clears_its_shoulders() {
    // The case the fabrication check refused ("a fold comes 0.42 mm from a cut"): 1 mm folds
    // and 1 mm clearance. The first choice, top = 60 + 25/60, gives middle 85.42, 0.42 mm
    // below the shoulders at y = 85. Level with them would need top = 60 (the apex, no
    // chord), so the middle goes 1 mm below them: middle 86, top 86 - 25 = 61, with a
    // 60·1/25 = 2.4 mm chord centred on x = 74; the bottom stays the flat bottom edge.
    let h = poly(&[(44., 130.), (104., 130.), (104., 85.), (74., 60.), (44., 85.)]);
    let t = truncate(&h, 105., 1., 1.).expect("a house truncates");
    assert!(close(t.top.0, 61., 1e-9), "top y {} vs 61", t.top.0);
    assert!(close(t.top.1, 72.8, 1e-9) && close(t.top.2, 75.2, 1e-9), "top chord 2.4 mm: {:?}", t.top);
    assert_eq!(t.bottom, (130., 44., 104.), "the bottom edge, as first chosen");
    assert!(close(t.middle.0, 86., 1e-9), "middle y {} vs 86", t.middle.0);
    assert!(close(t.middle.1, 44., 1e-9) && close(t.middle.2, 104., 1e-9), "middle chord {:?}", t.middle);
    let corners = side_corners(&t, 1e-2);
    assert_eq!(corners.len(), 2, "one shoulder on each side: {corners:?}");
    assert!(corners.iter().all(|h| close(*h, 85., 1e-12)), "the shoulders: {corners:?}");
    assert!(corners.iter().all(|h| (t.middle.0 - h).abs() >= 1. - 1e-9), "1 mm clear: {corners:?}");
    check_sides(&t);
    let area = 2700. + 750. - 0.5 * 2.4 * 1.;
    assert!(close(t.outline.area(), area, 1e-6), "outline area {} vs {area}", t.outline.area());
}

#[test]
fn a_join_without_a_turn_is_not_a_corner() {
    // A rectangle whose right side is two collinear edges joined at y = 100.5: the middle fold
    // (60 + 40 = 100, on the fold) is 0.5 mm from the join, but the cut does not turn there.
    let straight = poly(&[(10., 60.), (50., 60.), (50., 100.5), (50., 140.), (10., 140.)]);
    let t = truncate(&straight, 100., 4., 2.).expect("truncates");
    assert_eq!((t.top.0, t.middle.0, t.bottom.0), (60., 100., 140.), "nothing moves");
    assert_eq!(t.right.len(), 2, "the join is still there: {:?}", t.right);
    // Bent by 1 mm there, the join is a corner: the middle fold must be level with it (0.5 mm
    // from the fold: refused) or 2 mm from it, so the top fold moves down to 102.5 - 40 = 62.5.
    let bent = poly(&[(10., 60.), (50., 60.), (51., 100.5), (50., 140.), (10., 140.)]);
    let t = truncate(&bent, 100., 4., 2.).expect("truncates");
    assert!(close(t.top.0, 62.5, 1e-9) && close(t.middle.0, 102.5, 1e-9), "top {:?} middle {:?}", t.top, t.middle);
    assert_eq!(t.bottom.0, 140., "the bottom stays");
}

#[test]
fn when_no_top_fold_clears_the_corners_the_bottom_fold_moves_up() {
    // Flat top at 97 and flat bottom at 140 about the fold at 100 (1 mm folds, 1 mm
    // clearance); the right side has corners at 137.5 and 138.2. First choice: middle
    // 97 + 40 = 137, 0.5 mm above the corner at 137.5. The top fold can only go down to 99,
    // moving the middle over [137, 139], and every height there is within 1 mm of one corner
    // while level with neither or level with one and 0.7 mm from the other. So the top stays
    // and the bottom fold moves up: the middle must come 1 mm above 137.5, to 136.5, so the
    // bottom goes to 136.5 - 97 + 100 = 139.5 (between 138.2 and 140 the right side is x = 51).
    let s = poly(&[(10., 97.), (50., 97.), (50., 137.5), (51., 138.2), (51., 140.), (10., 140.)]);
    let t = truncate(&s, 100., 1., 1.).expect("truncates");
    assert_eq!(t.top, (97., 10., 50.), "the top edge, as first chosen");
    assert!(close(t.bottom.0, 139.5, 1e-9), "bottom y {} vs 139.5", t.bottom.0);
    assert!(close(t.bottom.1, 10., 1e-12) && close(t.bottom.2, 51., 1e-12), "bottom chord {:?}", t.bottom);
    assert!(close(t.middle.0, 136.5, 1e-9), "middle y {} vs 136.5", t.middle.0);
    assert!(close(t.middle.1, 10., 1e-12) && close(t.middle.2, 50., 1e-12), "middle chord {:?}", t.middle);
    let mut corners = side_corners(&t, 1e-2);
    corners.sort_by(f64::total_cmp);
    assert!(corners.len() == 2 && close(corners[0], 137.5, 1e-12) && close(corners[1], 138.2, 1e-12), "{corners:?}");
    check_sides(&t);
    // 40 wide from 97 to 137.5, 40 → 41 over the slanted 0.7 mm, 41 wide over the last 1.3 mm.
    let area = 40. * 40.5 + 40.5 * 0.7 + 41. * 1.3;
    assert!(close(t.outline.area(), area, 1e-9), "outline area {} vs {area}", t.outline.area());
}
#[test]
fn when_no_fold_clears_the_corners_it_is_refused() {
    // Flat top at 96 and bottom at 103 about the fold at 100 (1 mm folds and clearance); the
    // right side has corners at 97.6, 98, 99.4, 101.5 and 102. First choice: middle 96 + 3 = 99,
    // 0.4 mm above the corner at 99.4. Moving the top down (to at most 99) moves the middle
    // over [99, 102]: level with 99.4 is 0.6 mm from the fold, on the fold is 0.6 mm from 99.4,
    // 101 is 0.5 mm from 101.5, level with 101.5 is 0.5 mm from 102, and 103 is out of reach.
    // Moving the bottom up (to at least 101) moves the middle over [97, 99]: 98.4 is 0.4 mm from
    // 98, level with 98 is 0.4 mm from 97.6, level with 97.6 is 0.4 mm from 98, and 97 (the
    // bottom at 101) is 0.6 mm from 97.6.
    let s = poly(&[
        (10., 96.),
        (50., 96.),
        (50., 97.6),
        (51., 98.),
        (51., 99.4),
        (52., 101.5),
        (52., 102.),
        (53., 103.),
        (10., 103.),
    ]);
    let e = truncate(&s, 100., 1., 1.).expect_err("no fold clears the corners");
    assert!(
        matches!(e, ShapeError::CornerEverywhere { dist, mid, corner, .. } if close(dist, 0.4, 1e-9) && close(mid, 99.0, 1e-9) && close(corner, 99.4, 1e-9)),
        "names the middle fold and the corner: {e:?}"
    );
    assert!(e.to_string().contains("0.40 mm from a corner of the side cuts"), "plain words: {e}");
    // With the bottom dragged to 102.5 the middle is at 96 + 2.5 = 98.5, 0.5 mm from the
    // corner at 98 (and 0.9 mm from 97.6 and 99.4): refused, nothing is moved.
    let e = truncate_at(&s, 100., None, Some(102.5), 1., 1.).expect_err("0.5 mm from the corner at 98");
    assert!(
        matches!(e, ShapeError::MiddleNearCorner { dist, corner, .. } if close(dist, 0.5, 1e-9) && close(corner, 98.0, 1e-9)),
        "{e:?}"
    );
    // With no clearance needed every fold is clear: the first choice stands.
    let t = truncate(&s, 100., 1., 0.).expect("no clearance");
    assert_eq!((t.top.0, t.bottom.0, t.middle.0), (96., 103., 99.), "first choice with 0 clearance");
}

#[test]
fn dragged_folds_of_a_rectangle_set_the_middle_fold() {
    let r = poly(&[(10., 60.), (50., 60.), (50., 140.), (10., 140.)]);
    let t = truncate_at(&r, 100., Some(70.), Some(130.), 4., 2.).expect("both folds dragged");
    assert_eq!(t.top, (70., 10., 50.), "the dragged top fold");
    assert_eq!(t.bottom, (130., 10., 50.), "the dragged bottom fold");
    assert_eq!(t.middle, (100., 10., 50.), "70 + (130 - 100) = 100, on the fold");
    assert_eq!(t.left, vec![PathSeg::Line(Line::new((10., 70.), (10., 130.)))], "left side between the folds");
    assert_eq!(t.right, vec![PathSeg::Line(Line::new((50., 70.), (50., 130.)))], "right side between the folds");
    assert!(close(t.outline.area(), 40. * 60., 1e-9), "40 x 60: {}", t.outline.area());
    // One fold dragged: the other is the shape's edge, as truncate picks it.
    let t = truncate_at(&r, 100., Some(70.), None, 4., 2.).expect("top dragged");
    assert_eq!((t.top.0, t.bottom.0, t.middle.0), (70., 140., 110.), "70 + (140 - 100) = 110");
    let t = truncate_at(&r, 100., None, Some(130.), 4., 2.).expect("bottom dragged");
    assert_eq!((t.top.0, t.bottom.0, t.middle.0), (60., 130., 90.), "60 + (130 - 100) = 90");
    // No overrides is truncate.
    let (a, b) = (truncate_at(&r, 100., None, None, 4., 2.).expect("a"), truncate(&r, 100., 4., 2.).expect("b"));
    assert_eq!((a.top, a.middle, a.bottom), (b.top, b.middle, b.bottom), "truncate = truncate_at without overrides");
}

#[test]
fn dragged_folds_outside_the_shape_or_too_narrow_are_refused() {
    let r = poly(&[(10., 60.), (50., 60.), (50., 140.), (10., 140.)]);
    let e = truncate_at(&r, 100., Some(58.), None, 4., 2.).expect_err("above the shape");
    assert_eq!(e, ShapeError::FoldAboveShape { side: Side::Top, y: 58.0, top: 60.0 }, "{e}");
    assert_eq!(e.to_string(), "the top fold at y = 58.0 lies above the shape (its top is at y = 60.0)", "plain words");
    let e = truncate_at(&r, 100., None, Some(150.), 4., 2.).expect_err("below the shape");
    assert_eq!(e, ShapeError::FoldBelowShape { side: Side::Bottom, y: 150.0, bottom: 140.0 }, "{e}");
    let e = truncate_at(&r, 100., Some(99.5), None, 4., 2.).expect_err("too close to the fold");
    assert!(
        matches!(e, ShapeError::FoldNearFold { side: Side::Top, y, gap, .. } if y == 99.5 && close(gap, 0.5, 1e-9)),
        "{e}"
    );
    let e = truncate_at(&r, 100., None, Some(95.), 4., 2.).expect_err("on the wrong side");
    assert_eq!(e, ShapeError::FoldWrongSide { side: Side::Bottom, y: 95.0, fold: 100.0 }, "{e}");
    let e = truncate_at(&r, 100., Some(f64::NAN), None, 4., 2.).expect_err("not a number");
    assert_eq!(e, ShapeError::BadFold { side: Side::Top }, "{e}");
    // The house roof is 60 (y - 60) / 25 wide: 0.4 mm at y = 60 + 1/6.
    let h = poly(&[(44., 130.), (104., 130.), (104., 85.), (74., 60.), (44., 85.)]);
    let e = truncate_at(&h, 105., Some(60. + 1. / 6.), None, 1., 1.).expect_err("too narrow");
    assert!(
        matches!(e, ShapeError::FoldShort { side: Side::Top, length, needs, .. } if close(length, 0.4, 1e-6) && needs == 1.0),
        "{e}"
    );
    // The diamond is 140 - y wide below its waist: 2 mm at y = 138.
    let d = poly(&[(30., 60.), (50., 100.), (30., 140.), (10., 100.)]);
    let e = truncate_at(&d, 100., None, Some(138.), 4., 2.).expect_err("too narrow");
    assert!(
        matches!(e, ShapeError::FoldShort { side: Side::Bottom, y, length, .. } if y == 138.0 && close(length, 2.0, 1e-6)),
        "{e}"
    );
    // The W's two peaks: at y = 55 the line crosses it twice.
    let w = poly(&[(10., 140.), (10., 70.), (20., 50.), (30., 65.), (40., 50.), (50., 70.), (50., 140.)]);
    let e = truncate_at(&w, 100., Some(55.), None, 4., 2.).expect_err("split");
    assert_eq!(e, ShapeError::FoldSplit { side: Side::Top, y: 55.0 }, "{e}");
}

#[test]
fn a_dragged_fold_that_puts_the_middle_fold_near_a_corner_is_refused() {
    let h = poly(&[(44., 130.), (104., 130.), (104., 85.), (74., 60.), (44., 85.)]);
    // Top dragged to 60.5 (a 1.2 mm chord): middle 60.5 + 25 = 85.5, 0.5 mm below the shoulders.
    let e = truncate_at(&h, 105., Some(60.5), None, 1., 1.).expect_err("0.5 mm from the shoulders");
    assert!(
        matches!(e, ShapeError::MiddleNearCorner { mid, corner, dist, .. } if close(mid, 85.5, 1e-9) && close(corner, 85.0, 1e-9) && close(dist, 0.5, 1e-9)),
        "{e:?}"
    );
    let want = "the middle fold at y = 85.5 would land 0.50 mm from a corner of the side cuts at y = 85.0";
    assert!(e.to_string().contains(want), "plain words: {e}");
    // Dragged to 62: middle 87, clear; the bottom stays the flat edge.
    let t = truncate_at(&h, 105., Some(62.), None, 1., 1.).expect("2 mm below the shoulders");
    assert_eq!((t.top.0, t.bottom.0, t.middle.0), (62., 130., 87.), "62 + 25 = 87");
    // Bottom dragged so the middle lands level with the shoulders (top 60 + 25/60 as chosen,
    // bottom 105 + 85 - top): within 1e-9 it is set exactly to 85, where the chord is 44..104.
    let top = 60. + 25. / 60.;
    let t = truncate_at(&h, 105., None, Some(105. + 85. - top), 1., 1.).expect("level with the shoulders");
    assert!(close(t.top.0, top, 1e-9), "the top fold as truncate picks it: {:?}", t.top);
    assert_eq!(t.middle.0, 85., "snapped onto the shoulders");
    assert!(close(t.middle.1, 44., 1e-12) && close(t.middle.2, 104., 1e-12), "middle chord {:?}", t.middle);
    // Bottom dragged to 129.5: middle 84.92, 0.08 mm above the shoulders.
    let e = truncate_at(&h, 105., None, Some(129.5), 1., 1.).expect_err("just above the shoulders");
    assert!(matches!(e, ShapeError::MiddleNearCorner { dist, .. } if (dist - 0.08).abs() < 0.005), "{e:?}");
}

#[test]
fn a_w_top_folds_where_it_becomes_one_piece() {
    // Peaks at (20,50) and (40,50), valley at (30,65): one interval from y = 65 on.
    let w = poly(&[(10., 140.), (10., 70.), (20., 50.), (30., 65.), (40., 50.), (50., 70.), (50., 140.)]);
    let t = truncate(&w, 100., 4., 2.).expect("a W truncates");
    assert_eq!(t.top.0, 65., "the valley height");
    assert!(close(t.top.1, 12.5, 1e-12) && close(t.top.2, 47.5, 1e-12), "top chord {:?}", t.top);
    assert_eq!(t.bottom, (140., 10., 50.), "flat bottom");
    assert!(close(t.middle.0, 105., 1e-12), "65 + 40 = 105: {:?}", t.middle);
    check_sides(&t);
    assert_eq!(t.left.len(), 2, "left: the shoulder piece and the wall: {:?}", t.left);
    // 40 x 70 below y = 70 plus the two shoulder trapezoids between 65 and 70 (widths 17.5 + 20)/2·5 each.
    let area = 40. * 70. + 2. * (17.5 + 20.) / 2. * 5.;
    assert!(close(t.outline.area(), area, 1e-9), "outline area {} vs {area}", t.outline.area());
}

#[test]
fn a_narrow_chimney_is_cut_off_at_the_shoulder() {
    // A 2 mm chimney x ∈ [10,12] on top of a body x ∈ [10,30]: the shoulder edge at y = 60
    // lies on the top fold, which is the first chord at least 4 mm long.
    let s = poly(&[(10., 40.), (12., 40.), (12., 60.), (30., 60.), (30., 140.), (10., 140.)]);
    let t = truncate(&s, 100., 4., 2.).expect("truncates");
    assert_eq!(t.top, (60., 10., 30.), "the shoulder");
    assert_eq!(t.bottom, (140., 10., 30.), "the base");
    assert_eq!(t.middle, (100., 10., 30.), "60 + 40 = 100: on the fold");
    assert_eq!(t.right, vec![PathSeg::Line(Line::new((30., 60.), (30., 140.)))], "right wall");
    assert_eq!(t.left, vec![PathSeg::Line(Line::new((10., 60.), (10., 140.)))], "left wall, cut at 60");
    assert!(close(t.outline.area(), 1600., 1e-9), "20 x 80: {}", t.outline.area());
    let e = truncate(&s, 100., 25., 2.).expect_err("never 25 mm wide");
    assert!(
        matches!(e, ShapeError::TooNarrow { across: Across::AboveFold | Across::BelowFold, width, needs } if close(width, 20.0, 1e-6) && needs == 25.0),
        "{e:?}"
    );
}

#[test]
fn a_round_spline_is_cut_where_its_chord_reaches_the_minimum() {
    let c = circle_spline(74., 105., 20., 16);
    let t = truncate(&c, 105., 4., 2.).expect("a round shape truncates");
    let half = (20.0_f64 * 20. - 2. * 2.).sqrt();
    assert!(close(t.top.0, 105. - half, 0.3), "top y {} vs circle {}", t.top.0, 105. - half);
    assert!(close(t.bottom.0, 105. + half, 0.3), "bottom y {} vs circle {}", t.bottom.0, 105. + half);
    assert!(close(t.top.2 - t.top.1, 4.0, 1e-6), "top chord is exactly min_len: {:?}", t.top);
    assert!(close(t.bottom.2 - t.bottom.1, 4.0, 1e-6), "bottom chord is exactly min_len: {:?}", t.bottom);
    assert!(close(t.top.1 + t.top.2, 2. * 74., 1e-6), "centred: {:?}", t.top);
    assert_eq!(t.middle.0, 105., "symmetric: middle on the fold");
    assert!(close(t.middle.2 - t.middle.1, 40., 0.3), "middle chord is the diameter: {:?}", t.middle);
    assert!(t.left.iter().chain(&t.right).all(|s| matches!(s, PathSeg::Cubic(_))), "curves stay curves");
    check_sides(&t);
    assert!(self_hits(&t.outline).is_empty(), "the outline is simple");
    // Just a hair above the top chord the spline is narrower than 4 mm.
    let sec = Section::new(segments(&c));
    let (x0, x1) = sec.chord(t.top.0 - 1e-6).expect("one chord just above");
    assert!(x1 - x0 < 4.0, "narrower just above: {}", x1 - x0);
}

#[test]
fn an_arch_is_cut_exactly_on_its_curve() {
    // One cubic arch (10,120) (10,60) (50,60) (50,120), closed by its flat base:
    // x(t) = 10 + 40 (3t² − 2t³), y(t) = 120 − 180 t (1 − t); the top (t = 1/2, y = 75) is
    // inside the segment (dy/dt = 0 there).
    let mut arch = BezPath::new();
    arch.move_to((10., 120.));
    arch.curve_to((10., 60.), (50., 60.), (50., 120.));
    arch.close_path();
    let t = truncate(&arch, 100., 4., 2.).expect("an arch truncates");
    // The chord is 4 mm where x(t) = 28: 3t² − 2t³ = 0.45, solved here independently.
    let (mut lo, mut hi) = (0.0_f64, 0.5_f64);
    for _ in 0..100 {
        let m = 0.5 * (lo + hi);
        if 3. * m * m - 2. * m * m * m < 0.45 { lo = m } else { hi = m }
    }
    let top = 120. - 180. * lo * (1. - lo);
    assert!(close(t.top.0, top, 1e-9), "top y {} vs {top}", t.top.0);
    assert!(close(t.top.1, 28., 1e-9) && close(t.top.2, 32., 1e-9), "top chord {:?}", t.top);
    assert_eq!(t.bottom, (120., 10., 50.), "the flat base");
    assert!(close(t.middle.0, top + 20., 1e-9), "middle {:?}", t.middle);
    assert!(matches!(t.left.as_slice(), [PathSeg::Cubic(_)]), "the left side is one piece of the arch: {:?}", t.left);
    assert!(matches!(t.right.as_slice(), [PathSeg::Cubic(_)]), "the right side too: {:?}", t.right);
    check_sides(&t);
    // The left side is the arch's own curve: its midpoint lies on the original cubic.
    let arch_seg = segments(&arch)[0];
    let mid = t.left[0].eval(0.5);
    let n = kurbo::ParamCurveNearest::nearest(&arch_seg, mid, 1e-12);
    assert!(n.distance_sq.sqrt() < 1e-9, "on the arch: {}", n.distance_sq.sqrt());
}

/// Deterministic pseudo-random numbers in [0, 1).
fn lcg(state: &mut u64) -> f64 {
    *state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn the_quick_chord_search_finds_what_the_full_scan_finds() {
    // Random star splines, chords of several lengths from several starting heights: skipping
    // the stretches where the sides cannot be min_len apart must not change the height found.
    let mut seed = 11u64;
    let (mut compared, mut found) = (0, 0);
    for case in 0..40 {
        let n = 5 + (lcg(&mut seed) * 12.0) as usize;
        let pts: Vec<Point> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * (k as f64 + 0.8 * lcg(&mut seed)) / n as f64;
                let r = 10.0 + 30.0 * lcg(&mut seed);
                Point::new(70.0 + r * a.cos(), 100.0 + r * a.sin())
            })
            .collect();
        let Some(shape) = catmull_rom_closed(&pts, 0.5).and_then(|s| largest_simple_loop(&s)) else { continue };
        let sec = Section::new(segments(&shape));
        for min_len in [0.5, 2.0, 6.0, 15.0] {
            for from in [sec.top(), 0.5 * (sec.top() + 100.0), 100.0] {
                let lim = sec.bottom();
                let quick = sec.chord_search(from, lim, min_len, true).ok();
                let full = sec.chord_search(from, lim, min_len, false).ok();
                compared += 1;
                found += usize::from(full.is_some());
                match (quick, full) {
                    (Some(q), Some(f)) => {
                        assert!((q - f).abs() <= 1e-12, "case {case}, min_len {min_len}: quick {q} vs full {f}")
                    }
                    (None, None) => {}
                    _ => panic!("case {case}, min_len {min_len}, from {from}: quick {quick:?} vs full {full:?}"),
                }
            }
        }
    }
    assert!(compared > 300 && found > 200, "enough searches compared ({compared}) and found ({found})");
}

#[test]
fn random_star_shapes_get_the_highest_and_lowest_valid_chords() {
    let mut seed = 7u64;
    let (fold, min_len, clearance) = (100.0, 3.0, 2.0);
    let (mut ok, mut moved_top, mut moved_bottom) = (0, 0, 0);
    for case in 0..60 {
        let n = 5 + (lcg(&mut seed) * 12.0) as usize;
        let pts: Vec<Point> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * (k as f64 + 0.8 * lcg(&mut seed)) / n as f64;
                let r = 10.0 + 30.0 * lcg(&mut seed);
                Point::new(70.0 + r * a.cos(), 100.0 + 10.0 * (lcg(&mut seed) - 0.5) + r * a.sin())
            })
            .collect();
        let shape = if case % 2 == 0 {
            poly(&pts.iter().map(|p| (p.x, p.y)).collect::<Vec<_>>())
        } else {
            catmull_rom_closed(&pts, 0.5).expect("spline")
        };
        let Some(shape) = largest_simple_loop(&shape) else { continue };
        let Ok(t) = truncate(&shape, fold, min_len, clearance) else { continue };
        ok += 1;
        let sec = Section::new(segments(&shape));
        let valid = |y: f64| sec.chord(y).is_some_and(|(a, b)| b - a >= min_len + 1e-7);
        assert!(t.top.0 <= fold - clearance && t.bottom.0 >= fold + clearance, "case {case}: clearances {t:?}");
        assert!(t.top.2 - t.top.1 >= min_len - 1e-9, "case {case}: top chord long enough {:?}", t.top);
        assert!(t.bottom.2 - t.bottom.1 >= min_len - 1e-9, "case {case}: bottom chord long enough {:?}", t.bottom);
        // The corner rule, on the side cuts as returned (clear turns only: fewer corners than
        // truncate counts).
        let m = t.middle.0;
        for h in side_corners(&t, 1e-2) {
            let d = (m - h).abs();
            assert!(d <= 1e-9 || d >= clearance - 1e-9, "case {case}: middle {m} is {d} mm from a corner at {h}");
        }
        // Whether top `a` and bottom `b` would give a middle fold clearly passing every rule
        // (a margin over the clearances, so heights refused by a hair do not count): a long
        // enough chord, clear of the fold and of every corner strictly between a and b (the
        // slightest turns too: more corners than truncate counts).
        let segs = segments(&shape);
        let knots: Vec<f64> = (0..segs.len())
            .filter(|&i| turn(&segs[i], &segs[(i + 1) % segs.len()]) > 1e-4)
            .map(|i| segs[i].end().y)
            .collect();
        let passes = |a: f64, b: f64| {
            let m = a + (b - fold);
            let clear = |h: f64| (m - h).abs() >= clearance + 1e-7;
            clear(fold) && valid(m) && knots.iter().filter(|h| **h > a && **h < b).all(|h| clear(*h))
        };
        // Sampled heights above the top fold and below the bottom fold.
        let above = |k: usize| sec.top() + k as f64 / 400.0 * (t.top.0 - sec.top());
        let below = |k: usize| sec.bottom() - k as f64 / 400.0 * (sec.bottom() - t.bottom.0);
        let top_first = (0..400).map(above).all(|y| y >= t.top.0 - 1e-9 || !valid(y));
        let bottom_first = (0..400).map(below).all(|y| y <= t.bottom.0 + 1e-9 || !valid(y));
        if bottom_first {
            // The bottom fold is the lowest chord; the top fold is the highest chord whose
            // middle fold passes.
            for y in (0..400).map(above).filter(|y| *y < t.top.0 - 1e-9) {
                assert!(!(valid(y) && passes(y, t.bottom.0)), "case {case}: top fold {y} above {} would do", t.top.0);
            }
            moved_top += usize::from(!top_first);
        } else {
            // The bottom fold moved up: only when the top fold is its first choice, and to the
            // lowest height whose middle fold passes.
            assert!(top_first, "case {case}: the top fold and the bottom fold both moved: {t:?}");
            for y in (0..400).map(below).filter(|y| *y > t.bottom.0 + 1e-9) {
                assert!(
                    !(valid(y) && passes(t.top.0, y)),
                    "case {case}: bottom fold {y} below {} would do",
                    t.bottom.0
                );
            }
            moved_bottom += 1;
        }
        check_sides(&t);
        assert!(self_hits(&t.outline).is_empty(), "case {case}: the truncated outline is simple");
        let inside = shape.area().abs() + 1e-6;
        assert!(
            t.outline.area() > 0.0 && t.outline.area() <= inside,
            "case {case}: area {} within {inside}",
            t.outline.area()
        );
    }
    assert!(ok >= 30, "most random stars truncate: {ok} of 60");
    // The seed is fixed: 12 of the 48 stars that truncate need the top fold moved for the corner
    // rule (none needs the bottom fold moved; that case has its own test).
    assert!(moved_top >= 6, "the corner rule moves the top fold of many stars: {moved_top} ({moved_bottom} bottoms)");
}

#[test]
fn a_stroke_with_an_overshoot_is_repaired_and_truncated() {
    // A rounded stroke around (74,105), r = 20, that runs on past its start, crossing itself.
    let mut samples: Vec<Point> = (0..=70)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 64.0;
            Point::new(74. + 20. * a.cos(), 105. + 20. * a.sin() + 0.05 * k as f64)
        })
        .collect();
    samples.insert(3, Point::new(f64::NAN, 0.));
    // Samples are 1.96 mm apart: a 3 mm spacing keeps every other one (36 of 71).
    let thin = thin_samples(&samples, 3.0);
    assert_eq!(thin.len(), 36, "thinned to every other sample");
    let spline = catmull_rom_closed(&thin, 0.5).expect("spline");
    assert!(!self_hits(&spline).is_empty(), "the overshoot crosses the start");
    let repaired = largest_simple_loop(&spline).expect("repaired");
    assert!(self_hits(&repaired).is_empty(), "repaired outline is simple");
    // Thinning keeps the even samples as spline knots; sample k sits at
    // y = 105 + 20 sin(2πk/64) + 0.05 k, so knots 32 and 64 are at y = 106.6 and 108.2, both on
    // the sides, 1.6 mm apart. The middle fold lands level with knot 64 (to 1e-9 mm), 1.6 mm
    // from knot 32: closer than the 2 mm clearance, but a spline's knots are smooth joins, not
    // corners (the cut runs through them without a turn), so nothing moves.
    let t = truncate(&repaired, 105., 4., 2.).expect("truncates");
    assert!(close(t.middle.0, 108.2, 1e-9), "level with knot 64: {:?}", t.middle);
    let near = |t: &Truncation| t.left.iter().chain(&t.right).any(|s| close(s.end().y, 106.6, 1e-9));
    assert!(near(&t), "knot 32 is a join on a side cut: {:?}", t.left);
    assert!(side_corners(&t, 1e-4).iter().all(|h| (t.middle.0 - h).abs() >= 2.), "no corner near the middle");
    assert!(close(t.top.2 - t.top.1, 4., 1e-6), "top chord {:?}", t.top);
    // The stroke drifts down 0.05 mm a sample: its top (sample 48) sits 2.4 mm low.
    let top = 105. + 2.4 - (400.0_f64 - 4.).sqrt();
    assert!(close(t.top.0, top, 0.3), "top {:?} near the drifted circle's {top}", t.top);
    check_sides(&t);
}

#[test]
fn bad_input_is_refused_without_panicking() {
    let e = truncate(&BezPath::new(), 100., 4., 2.).expect_err("empty");
    assert_eq!(e, ShapeError::Empty, "{e}");
    let mut two = poly(&[(0., 0.), (10., 0.), (10., 200.)]);
    two.move_to((50., 50.));
    two.line_to((60., 50.));
    let e = truncate(&two, 100., 4., 2.).expect_err("two pieces");
    assert_eq!(e, ShapeError::ManyPieces, "{e}");
    let nan = poly(&[(0., 0.), (f64::NAN, 0.), (10., 200.)]);
    assert!(truncate(&nan, 100., 4., 2.).is_err(), "NaN point");
    let r = poly(&[(10., 60.), (50., 60.), (50., 140.), (10., 140.)]);
    assert!(truncate(&r, f64::NAN, 4., 2.).is_err(), "NaN fold");
    assert!(truncate(&r, 100., -1., 2.).is_err(), "negative length");
    // A bowtie spanning the fold: refused or truncated, never a panic.
    let bow = poly(&[(10., 60.), (50., 140.), (50., 60.), (10., 140.)]);
    let _ = truncate(&bow, 100., 4., 2.);
    assert!(!spans(&BezPath::new(), 100.), "an empty path spans nothing");
}

#[test]
fn refusals() {
    let below = poly(&[(10., 110.), (50., 110.), (50., 140.), (10., 140.)]);
    let e = truncate(&below, 100., 4., 2.).expect_err("does not span");
    assert_eq!(e, ShapeError::NotSpanning, "{e}");
    let thin = poly(&[(10., 60.), (10.5, 60.), (10.5, 140.), (10., 140.)]);
    let e = truncate(&thin, 100., 1., 2.).expect_err("too narrow");
    assert!(matches!(e, ShapeError::TooNarrow { width, .. } if width < 1.0), "{e}");
    // Top 60, bottom 142: middle at 102, 2 mm from the fold, clearance 5.
    let uneven = poly(&[(10., 60.), (50., 60.), (50., 142.), (10., 142.)]);
    // The rule moves the bottom fold up by those 2 mm so the middle lands on the fold...
    let t = truncate(&uneven, 100., 4., 5.).expect("the bottom fold moves up instead");
    assert!((t.bottom.0 - 140.0).abs() < 1e-9 && (t.middle.0 - 100.0).abs() < 1e-9, "{:?} {:?}", t.bottom, t.middle);
    // ...but folds the user dragged there stay, and are refused.
    let e = truncate_at(&uneven, 100., Some(60.), Some(142.), 4., 5.).expect_err("middle too close");
    assert!(
        matches!(e, ShapeError::MiddleNearFold { dist, clearance, dragged: true } if close(dist, 2.0, 1e-9) && clearance == 5.0),
        "{e:?}"
    );
    assert!(truncate(&uneven, 100., 4., 1.).is_ok(), "with 1 mm clearance it fits");
    let tall_top = poly(&[(10., 10.), (50., 10.), (50., 101.), (10., 101.)]);
    let e = truncate(&tall_top, 100., 4., 2.).expect_err("bottom too close to the fold");
    assert_eq!(e, ShapeError::NotReaching { clearance: 2.0 }, "the bottom reaches 1 mm below the fold: {e}");
    // An hourglass pinched at the fold.
    let pinch = poly(&[(10., 60.), (50., 60.), (30.5, 100.), (50., 140.), (10., 140.), (29.5, 100.)]);
    let e = truncate(&pinch, 100., 4., 2.).expect_err("pinched at the fold");
    assert!(
        matches!(e, ShapeError::TooNarrow { across: Across::AtFold, width, .. } if close(width, 1.0, 1e-6)),
        "{e:?}"
    );
}
fn hinges(t: &Truncation) -> (f64, f64) {
    (t.top.2 - t.top.1, t.bottom.2 - t.bottom.1)
}

#[test]
fn hinges_are_a_good_share_of_the_width_where_the_shape_allows() {
    // A 20 × 30 mm ellipse across the fold: the old rule's hinges are 1 mm.
    let e = circle_spline(0.0, 0.0, 1.0, 48);
    let e = Affine::new([10.0, 0.0, 0.0, 15.0, 74.0, 105.0]) * e;
    let old = truncate(&e, 105.0, 1.0, 1.0).expect("the old rule cuts it");
    assert!(close(hinges(&old).0, 1.0, 1e-6), "the old rule: 1 mm hinges {:?}", hinges(&old));
    let t = truncate_hinged(&e, 105.0, None, None, 1.0, 1.0).expect("it folds");
    let w = 2.0 * 10.0;
    let target = hinge_target(&e).expect("a closed shape");
    assert!(close(target, HINGE_SHARE * w, 0.05), "the target is {HINGE_SHARE} of the width: {target}");
    let (top, bottom) = hinges(&t);
    assert!(
        close(top, target, 1e-6) && close(bottom, target, 1e-6),
        "both hinges {top} {bottom} are the target {target}"
    );
    assert!(top >= (w / 3.0).max(MIN_HINGE), "at least a third of the width and 5 mm: {top}");
    // The middle fold follows the parallelogram rule.
    assert!(close(t.middle.0, t.top.0 + (t.bottom.0 - 105.0), 1e-9), "parallelogram rule");
    // A small shape: 5 mm hinges where 0.4 of it would be less.
    let small = Affine::new([4.0, 0.0, 0.0, 6.0, 74.0, 105.0]) * circle_spline(0.0, 0.0, 1.0, 48);
    let t = truncate_hinged(&small, 105.0, None, None, 1.0, 1.0).expect("a small ellipse folds");
    assert!(hinges(&t).0 >= MIN_HINGE - 1e-6 && hinges(&t).1 >= MIN_HINGE - 1e-6, "5 mm hinges: {:?}", hinges(&t));
}

#[test]
fn a_thin_spike_gets_the_widest_hinge_it_has() {
    // A 40 mm body below the fold with a 3 mm chimney rising above it: above the fold the
    // widest chord is the chimney's 3 mm.
    let shape = poly(&[
        (40.0, 130.0),
        (80.0, 130.0),
        (80.0, 106.0),
        (61.5, 106.0),
        (61.5, 80.0),
        (58.5, 80.0),
        (58.5, 106.0),
        (40.0, 106.0),
    ]);
    let t = truncate_hinged(&shape, 105.0, None, None, 1.0, 1.0).expect("it folds");
    let (top, bottom) = hinges(&t);
    assert!(close(top, 3.0, 1e-6), "the top hinge is the chimney's whole width: {top}");
    assert!(close(t.top.0, 80.0, 1e-6), "as high as it has that width: {}", t.top.0);
    assert!(bottom >= HINGE_SHARE * 40.0 - 1e-6, "the bottom hinge is the target: {bottom}");
}

#[test]
fn every_shape_the_old_rule_accepts_is_accepted_with_a_shorter_hinge_no_shorter() {
    let mut rng = crate::testing::Rng::new(11);
    let mut both = 0;
    for _ in 0..200 {
        let n = 5 + rng.below(8);
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                let r = rng.range(5.0, 30.0);
                (74.0 + r * a.cos(), 100.0 + rng.range(-3.0, 10.0) + r * a.sin())
            })
            .collect();
        let shape = poly(&pts);
        let Ok(old) = truncate(&shape, 105.0, 1.0, 1.0) else { continue };
        let new = truncate_hinged(&shape, 105.0, None, None, 1.0, 1.0);
        let new = new.unwrap_or_else(|e| panic!("the old rule accepts {pts:?}, the new refuses: {e}"));
        let (a, b) = (hinges(&old), hinges(&new));
        assert!(b.0.min(b.1) >= a.0.min(a.1) - 1e-9, "the shorter hinge is no shorter: {a:?} -> {b:?} for {pts:?}");
        both += 1;
    }
    assert!(both > 50, "enough random shapes were tried: {both}");
}

#[test]
fn dragged_folds_override_the_hinge_rule() {
    let e = Affine::new([10.0, 0.0, 0.0, 15.0, 74.0, 105.0]) * circle_spline(0.0, 0.0, 1.0, 48);
    // A top fold dragged near the top, where the chord is about 3 mm (the free bottom fold
    // puts the middle fold 1.05 mm above the driving fold): accepted as dragged.
    let t = truncate_hinged(&e, 105.0, Some(90.2), None, 1.0, 1.0).expect("a short dragged fold is no refusal");
    assert!(close(t.top.0, 90.2, 1e-9), "the dragged top fold stays where it was dragged: {}", t.top.0);
    assert!(hinges(&t).0 < MIN_HINGE, "and is short: {}", hinges(&t).0);
    // Where the chord is under 1 mm it is still refused.
    let e2 = truncate_hinged(&e, 105.0, Some(90.0 + 1e-4), None, 1.0, 1.0);
    assert!(
        e2.is_err_and(|e| matches!(e, ShapeError::FoldShort { side: Side::Top, .. })),
        "a dragged fold shorter than paper allows is refused"
    );
}

#[test]
fn a_bump_touching_the_top_folds_line_beside_a_spike_moves_the_fold() {
    // Found by the property test: a wobbly star whose part above the fold is a thin spike and
    // a bump; the spike's widest chord was level with the bump's tip, which then touched the
    // top fold's line from below (drawn as a polyline, 1.7 µm behind the backdrop at 90°).
    let points: Vec<[f64; 2]> = vec![
        [142.5549310931878, 112.58897360266619],
        [142.31627829831953, 114.55445619926823],
        [141.6141895466849, 116.4057120915943],
        [140.4894676845401, 118.0351530162238],
        [139.00747745831538, 119.34808178939404],
        [137.2543467531436, 120.26819576311027],
        [135.33196115323855, 120.74202125769831],
        [133.35204272207935, 120.74202125769831],
        [131.4296571221743, 120.26819576311027],
        [129.67652641700252, 119.34808178939404],
        [128.1945361907778, 118.0351530162238],
        [127.069814328633, 116.40571209159431],
        [126.36772557699835, 114.55445619926823],
        [122.33434557710825, 112.58897360266619],
        [126.36772557699835, 110.62349100606416],
        [127.069814328633, 108.77223511373808],
        [128.1945361907778, 107.14279418910857],
        [129.67652641700252, 105.82986541593833],
        [131.4296571221743, 104.9097514422221],
        [132.95877659142178, 101.19708796936047],
        [135.33196115323855, 104.43592594763406],
        [137.46079335600552, 104.36539648836622],
        [140.56396394829952, 103.5749054380317],
        [141.119194124699, 106.5849052449845],
        [141.6141895466849, 108.77223511373808],
        [142.31627829831953, 110.62349100606414],
    ];
    let path = crate::sketch::freeform_path(&points).expect("the stroke fits");
    let t = truncate_hinged(&path, 105.0, None, None, 1.0, 1.0).expect("it is truncated");
    for seg in t.left.iter().chain(&t.right) {
        let b = ParamCurveExtrema::bounding_box(seg);
        let turns_up = b.y0 < seg.start().y - 1e-9;
        assert!(
            !turns_up || b.y0 >= t.top.0 + FOLD_LINE_MARGIN - 1e-9,
            "a side cut comes back to the top fold's line: {b:?}, top {}",
            t.top.0
        );
    }
    let mut d = crate::design::Design::new(148.0, 210.0);
    d.features.push(crate::design::FeatureSpec::Freeform { points });
    if let Ok(m) = crate::model::Model::solve(&d) {
        for theta in crate::model::CHECK_ANGLES {
            let v = crate::check::invariants(&m, theta);
            assert!(v.is_empty(), "at {theta}°: {v:?}");
        }
    }
}

//! Solving a design: [`Model::solve`] puts the layers together — the sketch of every feature
//! (and of each mirrored feature's twin), the model's graph, planes and tree with their flat
//! checks ([`crate::model`]), then the checks that need the card posed in 3D: every fold closes
//! up and nothing passes through the base or the backdrop at [`CHECK_ANGLES`]
//! ([`crate::kinematics`]), and no two planes pass through each other while the card stands
//! open ([`crate::collision`]). A refusal names the design's feature that first breaks it.
//! Lengths in mm, angles in degrees.

use crate::design::Design;
use crate::geom::EPS;
use crate::kinematics;
use crate::model::{CHECK_ANGLES, Model, build_graph, check_clearance, expand_mirrors};
use crate::refusal::{FeatureRef, Reason};
use crate::sketch::{Refusal, Sketch};

impl Model {
    /// Solve a design: every feature (and the mirror twins of mirrored ones), the graph, the
    /// planes, and the checks. A refusal names the design's feature.
    pub fn solve(design: &Design) -> Result<Model, Refusal> {
        Model::solve_after(design, 0)
    }

    /// [`Model::solve`] of a design whose first `folds_before` features are known to fold
    /// together (they are those of a design that solved, as when an edit changes feature
    /// `folds_before` and what comes after it). The outcome is the same; a refusal is looked
    /// for among the later features only, so it costs one or two solves of part of the design
    /// instead of a search over all of it (a live drag that cannot fold pays this on every
    /// pointer move). A wrong hint can only name a later feature than the first that breaks.
    pub fn solve_after(design: &Design, folds_before: usize) -> Result<Model, Refusal> {
        let (effective, origin) = expand_mirrors(design);
        let map = |mut r: Refusal| {
            r.map_features(|i| {
                let (index, twin) = origin.get(i).copied().unwrap_or((i, false));
                FeatureRef { index, twin }
            });
            r
        };
        let sketch = Sketch::from_design(&effective).map_err(map)?;
        match Model::from_sketch(sketch) {
            Ok(mut m) => {
                m.origin = origin;
                Ok(m)
            }
            Err(r) => {
                // The features before `folds_before`, counted in the design with its twins.
                let known = origin.iter().take_while(|o| o.0 < folds_before).count();
                Err(map(first_failure(&effective, r, known)))
            }
        }
    }

    pub fn from_sketch(sketch: Sketch) -> Result<Model, Refusal> {
        Model::checked(sketch, true)
    }

    /// Every check but the collisions (tests look at refused collisions with it).
    #[cfg(test)]
    pub(crate) fn without_collision_check(sketch: Sketch) -> Result<Model, Refusal> {
        Model::checked(sketch, false)
    }

    /// The graph, the planes and their tree, and the checks, refused by the first that fails
    /// in this order: clearance, planes, tree, folds, collisions. The clearance, fold and
    /// collision checks only read the model, so once the tree is built they run side by side
    /// (on rayon's threads, when the design is big enough to pay for it); the refusal is still
    /// the first one in that order.
    fn checked(sketch: Sketch, collisions: bool) -> Result<Model, Refusal> {
        // Below some 40 features the checks take well under 0.1 ms: not worth another thread.
        let parallel = sketch.features.len() >= 40;
        Model::checked_in(sketch, collisions, parallel)
    }

    /// [`Model::checked`], the last checks side by side or one after the other.
    pub(crate) fn checked_in(sketch: Sketch, collisions: bool, parallel: bool) -> Result<Model, Refusal> {
        let graph = build_graph(&sketch);
        if !parallel {
            check_clearance(&sketch, &graph)?;
        }
        let origin = (0..sketch.features.len()).map(|i| (i, false)).collect();
        let mut m = Model { sketch, graph, planes: vec![], backdrop: 0, base: 0, order: vec![], origin };
        let planes = m.classify_planes().and_then(|()| m.build_tree());
        if !parallel {
            planes?;
            m.check_folds()?;
            if collisions {
                m.check_collisions()?;
            }
            return Ok(m);
        }
        if let Err(r) = planes {
            check_clearance(&m.sketch, &m.graph)?;
            return Err(r);
        }
        let (clearance, (folds, collided)) = rayon::join(
            || check_clearance(&m.sketch, &m.graph),
            || rayon::join(|| m.check_folds(), || if collisions { m.check_collisions() } else { Ok(()) }),
        );
        clearance?;
        folds?;
        collided?;
        Ok(m)
    }

    /// No two planes may pass through each other while the card stands open, between 45° and
    /// 135° ([`crate::collision`], which also says what is only flagged).
    fn check_collisions(&self) -> Result<(), Refusal> {
        match crate::collision::display_collision(self) {
            Some(c) => Err(self
                .refuse(c.newest(), crate::collision::refusal_reason(self, &c))
                .at(vec![self.planes[c.planes.0].interior, self.planes[c.planes.1].interior])),
            None => Ok(()),
        }
    }

    /// Every fold must close up (planes joined by a fold share it in 3D) and nothing may pass
    /// through the base or the backdrop, at each of [`CHECK_ANGLES`].
    fn check_folds(&self) -> Result<(), Refusal> {
        for theta in CHECK_ANGLES {
            let pose = kinematics::pose(self, theta);
            if let Some((e, gap)) = kinematics::worst_fold_gap(self, &pose)
                && gap > EPS
            {
                let seg = self.graph.edges[e].seg;
                return Err(self
                    .refuse(self.blame_edge(e), Reason::FoldsOpen { theta, gap })
                    .at(vec![kurbo::ParamCurve::eval(&seg, 0.5)]));
            }
            if let Some((plane, depth)) = kinematics::worst_wedge(self, &pose)
                && depth > EPS
            {
                return Err(self
                    .refuse(self.blame_plane(plane), Reason::ThroughCard { theta, depth })
                    .at(vec![self.planes[plane].interior]));
            }
        }
        Ok(())
    }
}

/// The checks of the whole card find *that* a design cannot fold, not which feature made it so.
/// Name the feature whose addition first breaks it, as a user adding features one by one would
/// have seen: the shortest failing prefix, found by binary search (a few more solves, only on
/// refusal). When the first `known` features are known to fold together, the search starts
/// after them and tries the next one first: when that one breaks, one solve of part of the
/// design names it. The whole design's refusal stands when even the empty card does not fold.
fn first_failure(design: &Design, whole: Refusal, known: usize) -> Refusal {
    let prefix = |k: usize| -> Result<(), Refusal> {
        let mut d = Design { features: design.features[..k].to_vec(), options: vec![], ..design.clone() };
        for i in 0..k {
            d.set_options(i, design.options(i));
        }
        let sketch = Sketch::from_design(&d)?;
        Model::from_sketch(sketch).map(|_| ())
    };
    let n = design.features.len();
    // Invariant: prefix `lo` folds, prefix `hi` does not, and `refused` is prefix `hi`'s
    // refusal (`None`: the whole design's, `whole`).
    let (mut lo, mut hi) = (known.min(n.saturating_sub(1)), n);
    if lo == 0 && prefix(0).is_err() {
        return whole;
    }
    let mut refused = None;
    // Past a known prefix the first later feature is the likeliest to break (an edit changed
    // it): try it before halving.
    let mut first = lo > 0;
    while hi - lo > 1 {
        let mid = if std::mem::take(&mut first) { lo + 1 } else { (lo + hi) / 2 };
        match prefix(mid) {
            Ok(()) => lo = mid,
            Err(r) => {
                hi = mid;
                refused = Some(r);
            }
        }
    }
    let mut refused = refused.unwrap_or(whole);
    refused.feature = hi - 1;
    refused.kind = design.features[hi - 1].kind_name();
    refused
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hint that the features before the edited one fold changes neither whether a design
    /// folds nor which feature a refusal names (on the mixed test card, every feature dragged
    /// along a path that folds at some steps and is refused at others).
    #[test]
    fn a_known_prefix_names_the_same_feature() {
        let d = crate::testing::mixed(12);
        Model::solve(&d).expect("the mixed card folds");
        let (mut refused, mut folded) = (0, 0);
        for i in 0..d.features.len() {
            for k in 1..=6 {
                let a = std::f64::consts::TAU * k as f64 / 6.0;
                let by = [4.0 * a.cos(), 4.0 * a.sin()];
                let Some(moved) = crate::snap::translated(&d, i, by) else { panic!("feature {i} moves") };
                let (all, after) = (Model::solve(&moved), Model::solve_after(&moved, i));
                match (&all, &after) {
                    (Ok(_), Ok(_)) => folded += 1,
                    (Err(a), Err(b)) => {
                        refused += 1;
                        assert_eq!(
                            (a.feature, a.twin, &a.reason),
                            (b.feature, b.twin, &b.reason),
                            "feature {i} moved by {by:?}: the same refusal with the hint"
                        );
                        assert!(a.feature >= i, "feature {i} moved by {by:?}: an earlier feature is named: {a}");
                    }
                    _ => panic!(
                        "feature {i} moved by {by:?}: folds {} without the hint, {} with it",
                        all.is_ok(),
                        after.is_ok()
                    ),
                }
            }
        }
        assert!(refused > 5 && folded > 5, "the path both folds and is refused ({folded} folded, {refused} refused)");
    }
}

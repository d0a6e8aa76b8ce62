//! Edits of a design that need the solved structure.

use crate::design::Design;
use crate::model::Model;
use crate::sketch::Refusal;

/// Delete feature `index` and everything drawn on it.
///
/// A feature's descendants stand on its folds (their driving folds belong to it or to one of
/// its descendants), so they cannot stay without it: deleting a feature deletes its whole
/// subtree. Holes cut out of its planes go too. Returns the new design and the indices (in the
/// old design) of every feature removed, in order.
pub fn delete(design: &Design, index: usize) -> Result<(Design, Vec<usize>), Refusal> {
    if index >= design.features.len() {
        return Err(Refusal {
            feature: index,
            kind: "feature",
            reason: format!("there is no feature {index} (the design has {})", design.features.len()),
        });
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
}

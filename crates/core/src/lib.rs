//! Foldlings' geometry core: design single-sheet pop-up cards (kirigami) that always fold.
//!
//! Plain Rust in `f64`, no Bevy, no command line, no allocator and no global thread pool (a
//! program may make its own thread a solver thread with [`model::solve_on_this_thread`]):
//! [`design`] (the file format), [`sketch`] (features to cuts and folds, with the constraints),
//! [`graph`] (the planar graph), [`model`] (planes, plane tree, flat checks), [`kinematics`]
//! (3D pose, with [`motion`] for rigid motions about folds), [`collision`] (planes passing
//! through each other while the card opens), [`solve`] ([`Model::solve`] and the 3D checks),
//! [`folded`] (the folded mesh), [`fabrication`] (profiles and their checks), [`edit`] and
//! [`snap`] (edits of a design), [`check`] (invariants). The exporters are the `foldlings-export` crate, the
//! app `foldlings-app`; `testing` (behind the `testing` feature) holds seeded test designs.
//!
//! Layers, lowest first (a module's code outside its tests uses only modules before it in this
//! list; tests/layers.rs checks every crate path against it):
//! `geom` → `pairs` → `fit` → `motion` → `design` → `link` → `shape` → `outline` → `vfold` → `refusal` →
//! `sketch` → `graph` → `model` → `kinematics` → `collision` → `folded` → `solve` → `fabrication` →
//! `check` → `snap` → `edit` → `testing`

pub mod check;
pub mod collision;
pub mod design;
pub mod edit;
pub mod fabrication;
pub mod fit;
pub mod folded;
pub mod geom;
pub mod graph;
pub mod kinematics;
pub mod link;
pub mod model;
pub mod motion;
pub mod outline;
pub mod pairs;
pub mod refusal;
pub mod shape;
pub mod sketch;
pub mod snap;
pub mod solve;
#[cfg(any(test, feature = "testing"))]
pub mod testing;
pub mod vfold;

#[cfg(test)]
mod proptests;

pub use design::{Design, DesignError, FeatureSpec};
pub use model::Model;
pub use sketch::Refusal;

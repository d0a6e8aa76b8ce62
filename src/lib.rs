//! Foldlings: design single-sheet pop-up cards (kirigami) that always fold.
//!
//! The geometry core is plain Rust in `f64` and imports no Bevy: [`design`] (the file format),
//! [`sketch`] (features to cuts and folds, with the constraints), [`graph`] (the planar graph),
//! [`model`] (planes, plane tree, refusals), [`kinematics`] (3D pose), [`collision`] (planes passing
//! through each other while the card opens), [`folded`] (the folded
//! mesh), [`check`] (invariants), [`export`] (SVG and FOLD), [`dxf`] (DXF for cutter software)
//! and [`cli`]. The interactive app lives in `app`, behind the default `app` feature.

/// The allocator of every program built on this crate (the command line, the app, tests and
/// benchmarks): solving a design allocates tens of thousands of small vectors, and mimalloc
/// serves them in about a third of the system allocator's instructions. Browsers keep Rust's
/// own allocator.
#[cfg(not(target_arch = "wasm32"))]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[cfg(feature = "app")]
pub mod app;
pub mod check;
pub mod collision;
pub mod cli;
pub mod design;
pub mod dxf;
pub mod edit;
pub mod export;
pub mod fabrication;
pub mod fit;
pub mod folded;
pub mod geom;
pub mod graph;
pub mod kinematics;
pub mod model;
pub mod pairs;
pub mod pdf;
pub mod shape;
pub mod snap;
pub mod sketch;
pub mod testing;
pub mod vfold;

#[cfg(test)]
mod proptests;

pub use design::{Design, DesignError, FeatureSpec};
pub use model::Model;
pub use sketch::Refusal;

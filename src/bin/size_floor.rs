//! The size floor of the browser build (issue 16): the libraries the app stands on and nothing
//! of Foldlings (`foldlings_app::floor::stack`). Built only on request, for its size:
//! `cargo build --target wasm32-unknown-unknown --profile web --features size-floor --bin size-floor`
//! (BENCHMARKS.md, *The web build's size*).
fn main() {
    foldlings_app::floor::stack();
}

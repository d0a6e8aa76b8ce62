//! Writes the benchmark designs as design files: `cargo run --example gen_designs -- DIR`.
fn main() {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| ".".into()));
    for n in [1usize, 10, 100, 1000] {
        for (name, d) in
            [("side_by_side", foldlings_core::testing::side_by_side(n)), ("nested", foldlings_core::testing::nested(n))]
        {
            let p = dir.join(format!("{name}_{n}.json"));
            std::fs::write(&p, d.to_json()).expect("write design");
            println!("{}", p.display());
        }
    }
}

//! Writes `web/physcam.d.ts`, the page API's TypeScript declarations: `cargo run -p physcam-core
//! --example page_types` (from anywhere in the repository).

fn main() -> std::io::Result<()> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let api = std::fs::read_to_string(root.join("web/page/api.d.ts"))?;
    std::fs::write(root.join("web/physcam.d.ts"), physcam_core::typescript::page_declarations(&api))?;
    println!("web/physcam.d.ts written");
    Ok(())
}

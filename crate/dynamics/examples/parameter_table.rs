//! Prints docs/parameters.md's parameter table from the schema: `cargo run -p physcam-dynamics --features
//! serde --example parameter_table`.

fn main() {
    print!("{}", physcam_dynamics::document::parameter_table());
}

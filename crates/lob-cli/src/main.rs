//! `lob-cli`: the lob command-line tool.

fn main() {
    println!("lob-cli {}", env!("CARGO_PKG_VERSION"));
}

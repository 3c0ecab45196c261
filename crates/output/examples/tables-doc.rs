//! Prints the column reference of docs/formats.md (section 8), made from the table types.
//!
//!     cargo run -p rodwear-output --example tables-doc

fn main() {
    print!("{}", rodwear_output::table::catalogue_markdown());
}

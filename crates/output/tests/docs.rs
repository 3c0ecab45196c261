//! docs/formats.md documents every column of every output table exactly as the table types
//! declare them (section 8, between the `tables:` markers). A column added, renamed or
//! redescribed in code without the document fails here; `scripts/docs-tables` regenerates it.

use rodwear_output::table::{catalogue, catalogue_markdown};

fn formats_md() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/formats.md");
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn formats_md_section_8_is_the_table_catalogue() {
    let text = formats_md();
    let begin = "<!-- tables: begin -->\n";
    let end = "<!-- tables: end -->";
    let a = text
        .find(begin)
        .expect("docs/formats.md has no tables: begin marker")
        + begin.len();
    let b = text
        .find(end)
        .expect("docs/formats.md has no tables: end marker");
    let documented = &text[a..b];
    let generated = catalogue_markdown();
    if documented != generated {
        let first = documented
            .lines()
            .zip(generated.lines())
            .position(|(d, g)| d != g)
            .unwrap_or_else(|| documented.lines().count().min(generated.lines().count()));
        panic!(
            "docs/formats.md section 8 differs from the table types at line {} of the section \
             (documented {:?}, code {:?}); run scripts/docs-tables",
            first + 1,
            documented.lines().nth(first),
            generated.lines().nth(first)
        );
    }
}

#[test]
fn every_column_is_documented_once_in_its_table_section() {
    let text = formats_md();
    for doc in catalogue() {
        let heading = format!("#### `{}`", doc.file);
        let at = text
            .find(&heading)
            .unwrap_or_else(|| panic!("docs/formats.md has no section for {}", doc.file));
        let section = &text[at + heading.len()..];
        let section = &section[..section.find("#### ").unwrap_or(section.len())];
        for c in doc.columns {
            let row = format!("| `{}` |", c.name);
            let n = section.matches(&row).count();
            assert_eq!(n, 1, "{}: column {} documented {n} times", doc.file, c.name);
        }
    }
}

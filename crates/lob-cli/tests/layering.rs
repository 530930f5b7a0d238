//! House rule: writers never import commands (`output/` knows only its own model), and no
//! writer branches on a preset name (the kind of report is a typed field).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use std::path::PathBuf;

#[test]
fn output_never_imports_commands_nor_branches_on_a_preset_string() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src/output");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("rs") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            assert!(
                !code.contains("commands::") && !code.contains("crate::commands"),
                "{}:{}: output/ imports commands: {line}",
                path.display(),
                n + 1
            );
            assert!(
                !(code.contains("preset ==") || code.contains("preset.as_str()")),
                "{}:{}: a writer branches on the preset string: {line}",
                path.display(),
                n + 1
            );
        }
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} files in {}", dir.display());
}

//! The optimise layer stands on `model` and `analysis` only: no file under `src/optimise/`
//! uses the study layer (the file format) or the commands (DESIGN.md, "The way data flows").

use std::path::Path;

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn optimise_imports_neither_study_nor_commands() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("src")
        .join("optimise");
    let mut files = Vec::new();
    rust_files(&root, &mut files);
    assert!(!files.is_empty());
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.trim_start();
            if code.starts_with("//") {
                continue;
            }
            for higher in [
                "crate::study",
                "crate::commands",
                "shake::study",
                "super::super",
            ] {
                assert!(
                    !code.contains(higher),
                    "{}:{}: `{higher}` in the optimise layer: {line}",
                    file.display(),
                    n + 1
                );
            }
        }
    }
}

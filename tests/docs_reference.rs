//! `docs/reference.md` documents every key the parser reads and no other (issue 12 class 11).
//! The schema is read from the serde structs' source: every `#[derive(… Deserialize …)]`
//! struct in the schema files, its fields (the TOML keys: no struct renames its fields). Each
//! table in the reference is tagged `<!-- schema: FILE STRUCT -->` and lists keys as
//! `` | `key` | … `` rows.

use std::collections::{BTreeMap, BTreeSet};

/// The files that hold the serde structs of every study kind (`[robust]` included) and the
/// linearisation plan.
const SCHEMA_FILES: [&str; 8] = [
    "study/schema.rs",
    "study/schema_shake.rs",
    "study/optimisation/schema.rs",
    "study/optimisation/robust.rs",
    "study/powertrain/robust.rs",
    "study/simulation.rs",
    "study/powertrain/schema.rs",
    "commands/linearise/plan.rs",
];

type Keys = BTreeMap<String, BTreeSet<String>>;

/// `file struct` → field names of every deserialised struct in the schema files.
fn schema_keys() -> Keys {
    let mut keys = Keys::new();
    for file in SCHEMA_FILES {
        let path = format!("{}/src/{file}", env!("CARGO_MANIFEST_DIR"));
        let src = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let lines: Vec<&str> = src.lines().collect();
        let mut i = 0;
        while i < lines.len() {
            let derives =
                lines[i].trim_start().starts_with("#[derive(") && lines[i].contains("Deserialize");
            i += 1;
            if !derives {
                continue;
            }
            while lines[i].trim_start().starts_with("#[") {
                i += 1;
            }
            let head = lines[i].trim_start();
            let Some(rest) = head
                .strip_prefix("pub(crate) struct ")
                .or_else(|| head.strip_prefix("pub struct "))
                .or_else(|| head.strip_prefix("struct "))
            else {
                continue; // an enum: its values are documented in the type column
            };
            let name = rest.split([' ', '{', '<']).next().unwrap().to_string();
            assert!(
                !lines[i - 1].contains("rename") || lines[i - 1].contains("rename_all"),
                "{file} {name}: a renamed struct needs this test taught the rename"
            );
            let mut fields = BTreeSet::new();
            i += 1;
            while !lines[i].starts_with('}') {
                let l = lines[i].trim();
                assert!(
                    !l.starts_with("#[serde(rename") && !l.starts_with("#[serde(alias"),
                    "{file} {name}: a renamed field needs this test taught the rename: {l}"
                );
                let l = l
                    .strip_prefix("pub(crate) ")
                    .or_else(|| l.strip_prefix("pub "))
                    .unwrap_or(l);
                if let Some((field, _)) = l.split_once(": ") {
                    if !field.starts_with("//") && !field.starts_with('#') {
                        fields.insert(field.to_string());
                    }
                }
                i += 1;
            }
            keys.insert(format!("{file} {name}"), fields);
        }
    }
    keys
}

/// `file struct` → keys listed in that struct's table of the reference.
fn documented_keys(doc: &str) -> Keys {
    let mut keys = Keys::new();
    let mut current: Option<String> = None;
    for line in doc.lines() {
        if let Some(tag) = line
            .trim()
            .strip_prefix("<!-- schema: ")
            .and_then(|t| t.strip_suffix(" -->"))
        {
            assert!(
                !keys.contains_key(tag),
                "docs/reference.md documents `{tag}` twice"
            );
            keys.insert(tag.to_string(), BTreeSet::new());
            current = Some(tag.to_string());
        } else if line.starts_with("## ") || line.starts_with("### ") {
            current = None;
        } else if let (Some(tag), Some(rest)) = (&current, line.strip_prefix("| `")) {
            let key = rest.split('`').next().unwrap().to_string();
            let fresh = keys.get_mut(tag).unwrap().insert(key.clone());
            assert!(fresh, "docs/reference.md: `{key}` twice in `{tag}`");
        }
    }
    keys
}

#[test]
fn the_reference_documents_every_key_of_the_schema_and_no_other() {
    let doc_path = format!("{}/docs/reference.md", env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(&doc_path).unwrap();
    let schema = schema_keys();
    let documented = documented_keys(&doc);
    assert!(
        schema.len() >= 50,
        "the schema parse found only {} structs",
        schema.len()
    );
    let mut problems = Vec::new();
    for (tag, fields) in &schema {
        match documented.get(tag) {
            None => problems.push(format!("no table for `{tag}`")),
            Some(doc_fields) => {
                for f in fields.difference(doc_fields) {
                    problems.push(format!("`{tag}`: key `{f}` is not documented"));
                }
                for f in doc_fields.difference(fields) {
                    problems.push(format!(
                        "`{tag}`: documented key `{f}` is unknown to the parser"
                    ));
                }
            }
        }
    }
    for tag in documented.keys().filter(|t| !schema.contains_key(*t)) {
        problems.push(format!(
            "a table for `{tag}`, which the schema does not have"
        ));
    }
    assert!(
        problems.is_empty(),
        "docs/reference.md:\n{}",
        problems.join("\n")
    );
}

#[test]
fn every_row_of_the_reference_gives_type_requiredness_default_and_unit() {
    let doc = std::fs::read_to_string(format!("{}/docs/reference.md", env!("CARGO_MANIFEST_DIR")))
        .unwrap();
    for row in doc.lines().filter(|l| l.starts_with("| `")) {
        let cells = row.replace("\\|", "/");
        let n = cells.matches('|').count();
        if cells.contains("`velocity`")
            || cells.contains("`time`")
            || cells.contains("`distance`")
            || cells.contains("linearise `curve`")
        {
            continue; // the data-file table has three columns
        }
        assert_eq!(n, 7, "a key row needs six cells: {row}");
        assert!(
            cells
                .split('|')
                .skip(2)
                .take(5)
                .all(|c| !c.trim().is_empty()),
            "an empty cell: {row}"
        );
    }
}

#[test]
fn the_checker_finds_a_missing_and_an_unknown_key() {
    // The check itself could pass by reading nothing: a reference with one key dropped and
    // one invented must fail it.
    let doc = std::fs::read_to_string(format!("{}/docs/reference.md", env!("CARGO_MANIFEST_DIR")))
        .unwrap();
    let edited = doc.replacen("| `inertia` |", "| `inertia_typo` |", 1);
    let documented = documented_keys(&edited);
    let body = &documented["study/schema.rs BodySpec"];
    let schema = schema_keys();
    let fields = &schema["study/schema.rs BodySpec"];
    assert!(fields.contains("inertia") && !body.contains("inertia"));
    assert!(body.contains("inertia_typo") && !fields.contains("inertia_typo"));
}

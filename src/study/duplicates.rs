//! No list of names holds a name twice. A study's lists of names — `connectors = [...]`,
//! `bodies`, `cross_checks`, `tyres`, `dofs`, `mounts` … — are sums, sets or things to run:
//! an entry written twice counts a mass twice, runs a cross-check twice or (100 000 copies)
//! costs a pass each. This pass walks the whole file once, after it has parsed, and refuses
//! the first repeated string in any array of strings, at the repeat, naming the first entry's
//! line. Free text (`notes`) and `[[derived]] of` (operands, where a repeat is arithmetic)
//! may repeat.
//!
//! Neighbours: uses `study::error`; used by `study::validate`, `study::powertrain::validate`.

use std::collections::{BTreeMap, HashMap};
use std::fmt;

use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer};
use toml::Spanned;

use super::error::{Locator, StudyError};

/// Keys whose arrays of strings may repeat an entry.
const MAY_REPEAT: [&str; 2] = ["notes", "of"];

/// A TOML value with the span of every string and array kept.
enum Node {
    Text(String),
    Array(Vec<Spanned<Node>>),
    Table(BTreeMap<String, Spanned<Node>>),
    Other,
}

struct NodeVisitor;

impl<'de> Visitor<'de> for NodeVisitor {
    type Value = Node;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a TOML value")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Node, E> {
        Ok(Node::Text(v.to_string()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<Node, E> {
        Ok(Node::Text(v))
    }
    fn visit_bool<E: de::Error>(self, _: bool) -> Result<Node, E> {
        Ok(Node::Other)
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> Result<Node, E> {
        Ok(Node::Other)
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> Result<Node, E> {
        Ok(Node::Other)
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<Node, E> {
        Ok(Node::Other)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Node, A::Error> {
        let mut items = Vec::new();
        while let Some(v) = seq.next_element::<Spanned<Node>>()? {
            items.push(v);
        }
        Ok(Node::Array(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Node, A::Error> {
        let mut table = BTreeMap::new();
        while let Some(k) = map.next_key::<String>()? {
            let v = map.next_value::<Spanned<Node>>()?;
            table.insert(k, v);
        }
        Ok(Node::Table(table))
    }
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(NodeVisitor)
    }
}

/// The first repeated entry of any list of names in the file, as a located error.
pub(crate) fn refuse_duplicates(loc: &Locator) -> Result<(), StudyError> {
    // The file has parsed into its schema already, so it parses here; a failure is reported
    // as the parser's own located message all the same.
    let root: BTreeMap<String, Spanned<Node>> =
        toml::from_str(loc.src).map_err(|e| loc.syntax(&e))?;
    for (k, v) in &root {
        walk(loc, k, k, v)?;
    }
    Ok(())
}

fn walk(loc: &Locator, key: &str, path: &str, node: &Spanned<Node>) -> Result<(), StudyError> {
    match node.get_ref() {
        Node::Table(t) => {
            for (k, v) in t {
                walk(loc, k, &format!("{path}.{k}"), v)?;
            }
        }
        Node::Array(items) => {
            if !MAY_REPEAT.contains(&key) {
                once_each(loc, path, items)?;
            }
            for (i, v) in items.iter().enumerate() {
                walk(loc, key, &format!("{path}[{i}]"), v)?;
            }
        }
        Node::Text(_) | Node::Other => {}
    }
    Ok(())
}

/// Each string of one array once.
fn once_each(loc: &Locator, path: &str, items: &[Spanned<Node>]) -> Result<(), StudyError> {
    let mut first: HashMap<&str, usize> = HashMap::new();
    for item in items {
        let Node::Text(s) = item.get_ref() else {
            continue;
        };
        if let Some(&at) = first.get(s.as_str()) {
            let (line, _) = loc.line_column(at);
            return Err(loc.invalid(
                item.span(),
                path,
                format!(
                    "expected each name once, found `{s}` listed twice: duplicate entry '{s}' \
                     (first at line {line})"
                ),
            ));
        }
        first.insert(s, item.span().start);
    }
    Ok(())
}

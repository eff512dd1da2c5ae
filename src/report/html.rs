//! `report.html` beside every markdown report: one self-contained HTML5 file — the report's
//! headings, prose, lists and tables, every SVG it links inlined, and the run's settings
//! (command line, study file, version, threads) — that opens with no network: no external
//! CSS, script, font or image.
//!
//! It converts our own markdown subset (what [`super::markdown::Markdown`] and the commands
//! write: `#`–`###` headings, paragraphs, pipe tables with a header row, `-`/`*`/`1.` lists,
//! fenced code, `![alt](file.svg)` image lines; inline `code`, `**bold**`, `*emphasis*` and
//! `[links](…)`), not markdown at large. [`super::write_artifacts`] calls it once for every
//! `.md` a job writes, so every command gets its HTML without code of its own.
//!
//! Neighbours: used by [`super`].

use std::fmt::Write as _;

/// How a run was started, for the report's settings table.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunSettings {
    /// The command line, program name first.
    pub command_line: String,
    /// The study file named on the command line, if any.
    pub study: Option<String>,
    /// `shake` version.
    pub version: String,
    /// Worker threads (rayon's pool).
    pub threads: usize,
}

/// Styles written into the file itself (no external sheet, no web font).
const STYLE: &str = "body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;\
line-height:1.45;color:#111}table{border-collapse:collapse;margin:1em 0;font-size:.9em}\
th,td{border:1px solid #bbb;padding:.2em .5em;text-align:left;vertical-align:top}\
th{background:#eee}code,pre{font-family:monospace;background:#f4f4f4}pre{padding:.5em;\
overflow-x:auto}figure{margin:1em 0}figure svg{max-width:100%;height:auto}\
figcaption{font-size:.85em;color:#444}";

/// The HTML of markdown `text`; `image(file)` gives the contents of a linked SVG (`None`:
/// the figure says the file is missing rather than linking it).
pub fn to_html(
    text: &str,
    image: &dyn Fn(&str) -> Option<String>,
    settings: Option<&RunSettings>,
) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let title = lines
        .iter()
        .find_map(|l| l.strip_prefix("# "))
        .unwrap_or("report")
        .trim();
    let mut body = String::new();
    blocks(&lines, image, &mut body);
    if let Some(s) = settings {
        body.push_str(&settings_section(s));
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n{body}</body>\n</html>\n",
        escape(title)
    )
}

/// The run's settings as a section with a table.
fn settings_section(s: &RunSettings) -> String {
    let rows = [
        ("command line", s.command_line.clone()),
        (
            "study file",
            s.study.clone().unwrap_or_else(|| "none".into()),
        ),
        ("shake version", s.version.clone()),
        ("threads", s.threads.to_string()),
    ];
    let mut out = String::from(
        "<h2>Run settings</h2>\n<table>\n<thead><tr><th>setting</th><th>value</th></tr></thead>\n<tbody>\n",
    );
    for (k, v) in rows {
        let _ = writeln!(
            out,
            "<tr><td>{k}</td><td><code>{}</code></td></tr>",
            escape(&v)
        );
    }
    out.push_str("</tbody>\n</table>\n");
    out
}

/// What a line starts.
fn is_list_item(line: &str) -> Option<(&'static str, &str)> {
    let t = line.trim_start();
    if let Some(rest) = t.strip_prefix("- ").or_else(|| t.strip_prefix("* ")) {
        return Some(("ul", rest));
    }
    let digits = t.chars().take_while(char::is_ascii_digit).count();
    if digits > 0 {
        if let Some(rest) = t[digits..].strip_prefix(". ") {
            return Some(("ol", rest));
        }
    }
    None
}

/// A line that is only an image link: `(alt, file)`.
fn image_line(line: &str) -> Option<(&str, &str)> {
    let t = line.trim();
    let inner = t.strip_prefix("![")?.strip_suffix(')')?;
    let (alt, file) = inner.split_once("](")?;
    Some((alt, file))
}

fn starts_block(line: &str) -> bool {
    let t = line.trim_start();
    t.starts_with('#')
        || t.starts_with('|')
        || t.starts_with("```")
        || is_list_item(line).is_some()
        || image_line(line).is_some()
}

/// Convert `lines` block by block into `out`.
fn blocks(lines: &[&str], image: &dyn Fn(&str) -> Option<String>, out: &mut String) {
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        let t = line.trim();
        if t.is_empty() {
            i += 1;
        } else if let Some(level) = heading_level(t) {
            let text = t[level..].trim();
            let _ = writeln!(out, "<h{level}>{}</h{level}>", inline(text));
            i += 1;
        } else if t.starts_with("```") {
            let end = lines[i + 1..]
                .iter()
                .position(|l| l.trim_start().starts_with("```"))
                .map_or(lines.len(), |p| i + 1 + p);
            let code: Vec<&str> = lines[i + 1..end].to_vec();
            let _ = writeln!(out, "<pre><code>{}</code></pre>", escape(&code.join("\n")));
            i = end + 1;
        } else if t.starts_with('|') {
            let end = lines[i..]
                .iter()
                .position(|l| !l.trim_start().starts_with('|'))
                .map_or(lines.len(), |p| i + p);
            table(&lines[i..end], out);
            i = end;
        } else if let Some((alt, file)) = image_line(t) {
            figure(alt, file, image, out);
            i += 1;
        } else if let Some((kind, _)) = is_list_item(line) {
            i = list(lines, i, kind, out);
        } else {
            let end = lines[i..]
                .iter()
                .position(|l| l.trim().is_empty() || starts_block(l))
                .map_or(lines.len(), |p| i + p)
                .max(i + 1);
            let text: Vec<&str> = lines[i..end].iter().map(|l| l.trim()).collect();
            let _ = writeln!(out, "<p>{}</p>", inline(&text.join(" ")));
            i = end;
        }
    }
}

/// `1`–`6` for a `#`… heading line.
fn heading_level(t: &str) -> Option<usize> {
    let n = t.chars().take_while(|&c| c == '#').count();
    ((1..=6).contains(&n) && t[n..].starts_with(' ')).then_some(n)
}

/// A list from line `i`: items of one kind, blank lines between them allowed; a non-item
/// line right under an item continues it. Returns the first line after the list.
fn list(lines: &[&str], mut i: usize, kind: &str, out: &mut String) -> usize {
    let _ = writeln!(out, "<{kind}>");
    while i < lines.len() {
        let Some((k, first)) = is_list_item(lines[i]) else {
            break;
        };
        if k != kind {
            break;
        }
        let mut text = vec![first.trim()];
        i += 1;
        while i < lines.len() && !lines[i].trim().is_empty() && !starts_block(lines[i]) {
            text.push(lines[i].trim());
            i += 1;
        }
        let _ = writeln!(out, "<li>{}</li>", inline(&text.join(" ")));
        let next = lines[i..].iter().position(|l| !l.trim().is_empty());
        match next {
            Some(p) if is_list_item(lines[i + p]).is_some_and(|(k, _)| k == kind) => i += p,
            _ => break,
        }
    }
    let _ = writeln!(out, "</{kind}>");
    i
}

/// The cells of a pipe-table row.
fn cells(row: &str) -> Vec<String> {
    let t = row.trim();
    let t = t.strip_prefix('|').unwrap_or(t);
    let t = t.strip_suffix('|').unwrap_or(t);
    let mut cells = vec![String::new()];
    let mut chars = t.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                chars.next();
                if let Some(s) = cells.last_mut() {
                    s.push('|');
                }
            }
            '|' => cells.push(String::new()),
            _ => {
                if let Some(s) = cells.last_mut() {
                    s.push(c);
                }
            }
        }
    }
    cells.into_iter().map(|c| c.trim().to_string()).collect()
}

/// Whether a row is the `|---|:--:|` line under a table's header.
fn is_separator(row: &str) -> bool {
    let c = cells(row);
    !c.is_empty()
        && c.iter()
            .all(|c| !c.is_empty() && c.chars().all(|ch| matches!(ch, '-' | ':' | ' ')))
}

/// A pipe table: its first row is the header (every table of ours has one; a table without
/// a separator line still gets its first row as the header).
fn table(rows: &[&str], out: &mut String) {
    let header = cells(rows[0]);
    let body_from = if rows.len() > 1 && is_separator(rows[1]) {
        2
    } else {
        1
    };
    out.push_str("<table>\n<thead><tr>");
    for h in &header {
        let _ = write!(out, "<th>{}</th>", inline(h));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for row in &rows[body_from..] {
        out.push_str("<tr>");
        for c in cells(row) {
            let _ = write!(out, "<td>{}</td>", inline(&c));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table>\n");
}

/// An image line: the SVG inlined in a figure, or a note that it is missing.
fn figure(alt: &str, file: &str, image: &dyn Fn(&str) -> Option<String>, out: &mut String) {
    out.push_str("<figure>\n");
    match image(file).filter(|_| file.ends_with(".svg")) {
        Some(svg) => {
            let svg = svg.trim();
            // An XML prolog is not allowed inside HTML.
            let svg = match svg.strip_prefix("<?xml") {
                Some(rest) => rest.split_once("?>").map_or(rest, |(_, s)| s).trim_start(),
                None => svg,
            };
            // HTML5 puts <svg> in the SVG namespace itself: the namespace URI is not needed
            // (and the file then names no address at all).
            out.push_str(&svg.replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1));
            out.push('\n');
        }
        None => {
            let _ = writeln!(
                out,
                "<p>(figure {} is not in this folder: the command that draws it has not run here)</p>",
                escape(file)
            );
        }
    }
    let _ = writeln!(
        out,
        "<figcaption>{} ({})</figcaption>\n</figure>",
        escape(alt),
        escape(file)
    );
}

/// Text escaped for HTML character data and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

/// Inline markup: `code` spans (taken literally), then `**bold**`, `*emphasis*` and
/// `[text](target)` links in the rest.
fn inline(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(start) = rest.find('`') {
        let Some(len) = rest[start + 1..].find('`') else {
            break;
        };
        out.push_str(&emphasis(&rest[..start]));
        let _ = write!(
            out,
            "<code>{}</code>",
            escape(&rest[start + 1..start + 1 + len])
        );
        rest = &rest[start + 2 + len..];
    }
    out.push_str(&emphasis(rest));
    out
}

/// `**bold**`, `*emphasis*` and links in text without code spans.
fn emphasis(text: &str) -> String {
    let linked = links(text);
    let bold = pairs(&linked, "**", "strong");
    pairs(&bold, "*", "em")
}

/// Replace matched `marker … marker` pairs (not touching spaces inside) with `<tag>`.
fn pairs(text: &str, marker: &str, tag: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(start) = rest.find(marker) {
        let after = &rest[start + marker.len()..];
        let close = after.find(marker);
        match close {
            Some(len) if len > 0 && !after.starts_with(' ') && !after[..len].ends_with(' ') => {
                out.push_str(&rest[..start]);
                let _ = write!(out, "<{tag}>{}</{tag}>", &after[..len]);
                rest = &after[len + marker.len()..];
            }
            _ => {
                out.push_str(&rest[..start + marker.len()]);
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// Escape `text`, turning `[label](target)` into links.
fn links(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(open) = rest.find('[') {
        let tail = &rest[open + 1..];
        let Some((label, after)) = tail.split_once("](") else {
            break;
        };
        let Some((target, after)) = after.split_once(')') else {
            break;
        };
        if label.contains('[') || label.contains(']') {
            out.push_str(&escape(&rest[..open + 1]));
            rest = tail;
            continue;
        }
        out.push_str(&escape(&rest[..open]));
        let _ = write!(out, "<a href=\"{}\">{}</a>", escape(target), escape(label));
        rest = after;
    }
    out.push_str(&escape(rest));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headings_tables_lists_and_inline_svg() {
        let md = "# T <1>\n\nSome `a|b` and **bold** text\nwrapped.\n\n## Tables\n\n| a | b |\n|---|---|\n| 1 | x \\| y |\n\n- one\n\n- two\n\n![plot](p.svg)\n\n![gone](q.svg)\n";
        let svg = |f: &str| {
            (f == "p.svg").then(|| {
                "<svg xmlns=\"http://www.w3.org/2000/svg\"><line x1=\"0\"/></svg>".to_string()
            })
        };
        let html = to_html(md, &svg, None);
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert!(html.contains("<title>T &lt;1&gt;</title>"));
        assert!(html.contains("<h1>T &lt;1&gt;</h1>"));
        assert!(
            html.contains("<p>Some <code>a|b</code> and <strong>bold</strong> text wrapped.</p>")
        );
        assert!(html.contains("<thead><tr><th>a</th><th>b</th></tr></thead>"));
        assert!(html.contains("<td>x | y</td>"));
        assert!(html.contains("<ul>\n<li>one</li>\n<li>two</li>\n</ul>"));
        // Inline, and without the namespace address (HTML5 implies it).
        assert!(html.contains("<svg><line x1=\"0\"/></svg>"));
        assert!(html.contains("(figure q.svg is not in this folder"));
        assert!(!html.contains("src="));
    }
}

//! Issue 12, class 14: `report.html` beside every `report.md`, one self-contained HTML5 file
//! (inline SVG, tables with their headers, the run's settings) that opens with no network.
//!
//! Checked three ways: a strict well-formedness check of the subset we generate (here, always);
//! Python's html5lib in strict mode when it is installed; a headless browser when one is on
//! the PATH. The last two are skipped, saying so, when their tool is missing.

mod common;

use std::path::Path;
use std::process::Command;

use common::optimise;

/// HTML elements that have no end tag.
const VOID: [&str; 4] = ["meta", "br", "hr", "img"];

/// Every start tag closed in order (SVG's `<x/>` self-closes), nothing left open; the name of
/// each element seen.
fn well_formed(html: &str) -> Result<Vec<String>, String> {
    let mut stack: Vec<String> = Vec::new();
    let mut seen = Vec::new();
    let mut rest = html;
    while let Some(open) = rest.find('<') {
        let after = &rest[open + 1..];
        let close = after
            .find('>')
            .ok_or_else(|| format!("unclosed tag at {:.40}", after))?;
        let tag = &after[..close];
        rest = &after[close + 1..];
        if tag.starts_with('!') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            let name = name.trim();
            match stack.pop() {
                Some(top) if top == name => {}
                other => return Err(format!("</{name}> closes {other:?}")),
            }
            continue;
        }
        let name: String = tag
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '-')
            .collect();
        if name.is_empty() {
            return Err(format!("bad tag <{tag}>"));
        }
        seen.push(name.clone());
        if !(tag.ends_with('/') || VOID.contains(&name.as_str())) {
            stack.push(name);
        }
    }
    if stack.is_empty() {
        Ok(seen)
    } else {
        Err(format!("left open: {stack:?}"))
    }
}

fn check_html(what: &str, md: &str, html: &str) {
    let tags = well_formed(html).unwrap_or_else(|e| panic!("{what}: {e}"));
    assert!(html.starts_with("<!DOCTYPE html>"), "{what}");
    assert!(
        !html.contains("src="),
        "{what}: an image or script by reference"
    );
    assert!(!html.contains("http"), "{what}: a network address");
    assert!(!html.contains("<link"), "{what}: an external sheet");
    // Every table starts with its header.
    let tables = html.matches("<table>").count();
    assert_eq!(html.matches("<table>\n<thead>").count(), tables, "{what}");
    assert_eq!(
        tables,
        md.lines().filter(|l| l.starts_with("|---")).count() + 1,
        "{what}: the report's tables and the settings table"
    );
    // Every image of the markdown is an inline SVG.
    let images = md.lines().filter(|l| l.starts_with("![")).count();
    assert_eq!(
        tags.iter().filter(|t| *t == "svg").count(),
        images,
        "{what}"
    );
    assert!(!html.contains("is not in this folder"), "{what}");
    for key in ["command line", "study file", "shake version", "threads"] {
        assert!(
            html.contains(&format!("<td>{key}</td>")),
            "{what}: no {key}"
        );
    }
}

/// html5lib's strict parser on `path`: `Some(error)` when it rejects it, `None` when it
/// accepts it; skipped (true) when html5lib is not installed.
fn html5lib(path: &Path) -> Result<(), String> {
    let script = "import sys, html5lib\n\
                  p = html5lib.HTMLParser(strict=True)\n\
                  p.parse(open(sys.argv[1], 'rb').read())\n";
    let probe = Command::new("python3")
        .args(["-c", "import html5lib"])
        .output();
    if !probe.is_ok_and(|o| o.status.success()) {
        eprintln!("html5lib is not installed (pip install html5lib): strict HTML5 parse skipped");
        return Ok(());
    }
    let o = Command::new("python3")
        .args(["-c", script])
        .arg(path)
        .output()
        .map_err(|e| e.to_string())?;
    if o.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&o.stderr).into_owned())
    }
}

/// Open `path` in a headless browser if one is installed; skipped, saying so, if not.
fn browser(path: &Path) {
    let found = ["chromium", "chromium-browser", "google-chrome", "firefox"]
        .into_iter()
        .find(|b| {
            Command::new("which")
                .arg(b)
                .output()
                .is_ok_and(|o| o.status.success())
        });
    let Some(b) = found else {
        eprintln!("no headless browser (chromium, chromium-browser, google-chrome, firefox) installed: browser check skipped");
        return;
    };
    let url = format!("file://{}", path.canonicalize().unwrap().display());
    let args: Vec<&str> = if b == "firefox" {
        vec!["--headless", "--screenshot", "/dev/null", &url]
    } else {
        vec![
            "--headless",
            "--disable-gpu",
            "--no-sandbox",
            "--dump-dom",
            &url,
        ]
    };
    let o = Command::new(b).args(&args).output().unwrap();
    assert!(
        o.status.success(),
        "{b}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    if b != "firefox" {
        let dom = String::from_utf8_lossy(&o.stdout);
        assert!(dom.contains("<svg"), "{b} shows no inline SVG");
    }
}

#[test]
fn mounts_report_html_is_self_contained_html5() {
    let dir = common::scratch_dir("html_mounts");
    let out = dir.to_str().unwrap();
    // summary.md links the FRF plots `frf` draws: frf runs first, as in reports/regenerate.sh.
    for c in ["frf", "summary", "mounts"] {
        let run = optimise(&[c, "studies/quarter_car_a3.toml", "--out", out]);
        assert_eq!(run.code, 0, "{c}: {}", run.stderr);
    }
    for stem in ["report", "summary"] {
        let md = std::fs::read_to_string(dir.join(format!("{stem}.md"))).unwrap();
        let path = dir.join(format!("{stem}.html"));
        let html = std::fs::read_to_string(&path).unwrap();
        check_html(stem, &md, &html);
        assert!(html.contains("optimise mounts studies/quarter_car_a3.toml") || stem == "summary");
        assert!(html.contains("<td><code>studies/quarter_car_a3.toml</code></td>"));
        if let Err(e) = html5lib(&path) {
            panic!("{stem}.html is not strict HTML5: {e}");
        }
        browser(&path);
    }
}

#[test]
fn well_formedness_check_rejects_what_it_should() {
    assert!(well_formed("<p><b>x</p></b>").is_err());
    assert!(well_formed("<div>").is_err());
    assert!(well_formed("<svg><path d=\"M0,0\"/></svg><meta charset=\"utf-8\">").is_ok());
}

//! Markdown reports: a title, sections of prose and tables, images by relative link.
//!
//! Neighbours: uses `report::table`; used by `commands::mounts`, `commands::shake_summary`,
//! `commands::summary`.

use super::table::Table;

/// A markdown document built section by section.
#[derive(Clone, Debug, Default)]
pub struct Markdown {
    text: String,
}

impl Markdown {
    /// A document with a level-1 title.
    pub fn new(title: &str) -> Markdown {
        Markdown {
            text: format!("# {title}\n\n"),
        }
    }

    /// A level-2 heading.
    pub fn heading(&mut self, h: &str) -> &mut Self {
        self.text.push_str(&format!("## {h}\n\n"));
        self
    }

    /// A paragraph.
    pub fn para(&mut self, p: &str) -> &mut Self {
        self.text.push_str(p.trim_end());
        self.text.push_str("\n\n");
        self
    }

    /// A table.
    pub fn table(&mut self, t: &Table) -> &mut Self {
        self.text.push_str(&t.to_markdown());
        self.text.push('\n');
        self
    }

    /// An image link.
    pub fn image(&mut self, alt: &str, file: &str) -> &mut Self {
        self.text.push_str(&format!("![{alt}]({file})\n\n"));
        self
    }

    /// The finished text.
    pub fn finish(&self) -> String {
        self.text.clone()
    }
}

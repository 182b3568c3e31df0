//! The `index.html` of a `facegear run` folder: every plot and table of the run on one page.
//!
//! The page is self-contained HTML that refers to the PNG files beside it by relative path, so
//! the folder can be zipped, mailed or served as it is.

use std::fmt::Write as _;

/// One section of the page: a heading, how to read it, some text, pictures, tables and the
/// data files they come from.
#[derive(Debug, Clone, Default)]
pub struct Section {
    /// The heading.
    pub heading: String,
    /// How to read the section (one short paragraph, shown first in italics).
    pub guide: String,
    /// Paragraphs of plain text (escaped when written).
    pub paragraphs: Vec<String>,
    /// Pictures: (relative path, caption).
    pub images: Vec<(String, String)>,
    /// Tables: (caption, header cells, rows of cells).
    pub tables: Vec<(String, Vec<String>, Vec<Vec<String>>)>,
    /// Data files: (relative path, what is in it).
    pub files: Vec<(String, String)>,
}

/// A number at `digits` significant digits, in exponent form outside 1e-3..1e5 (`6.056e8`,
/// `0.1155`, `7.378e-5`); integers below 1e5 as they are.
pub fn significant(value: f64, digits: usize) -> String {
    if !value.is_finite() {
        return value.to_string();
    }
    if value == value.trunc() && value.abs() < 1e5 {
        return format!("{value:.0}");
    }
    let a = value.abs();
    if (1e-3..1e5).contains(&a) {
        let decimals = (digits as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
        format!("{value:.decimals$}")
    } else {
        format!("{value:.*e}", digits.saturating_sub(1))
    }
}

/// The quantity name and unit that a key's suffix states (`lambda_rms_m` → ("lambda rms",
/// "m")); keys without a unit suffix are dimensionless or text ("–").
pub fn quantity_and_unit(key: &str) -> (String, &'static str) {
    const SUFFIXES: [(&str, &str); 14] = [
        ("_n_s_per_m", "N·s/m"),
        ("_n_per_m", "N/m"),
        ("_per_mesh_period", "1/period"),
        ("_per_s", "1/s"),
        ("_n_m", "N·m"),
        ("_kg_m2", "kg·m²"),
        ("_rpm", "rpm"),
        ("_hz", "Hz"),
        ("_pa", "Pa"),
        ("_rad", "rad"),
        ("_kg", "kg"),
        ("_m", "m"),
        ("_n", "N"),
        ("_s", "s"),
    ];
    for (suffix, unit) in SUFFIXES {
        if let Some(name) = key.strip_suffix(suffix) {
            return (name.replace('_', " "), unit);
        }
    }
    (key.replace('_', " "), "–")
}

/// The rows (quantity, value, unit) of a flat JSON object such as `summary.json`: numbers at 4
/// significant digits, text as it is, nested values skipped.
pub fn quantity_rows(json: &serde_json::Value) -> Vec<Vec<String>> {
    let Some(map) = json.as_object() else {
        return Vec::new();
    };
    map.iter()
        .filter_map(|(key, v)| {
            let value = match v {
                serde_json::Value::Number(n) => significant(n.as_f64()?, 4),
                serde_json::Value::String(t) => t.clone(),
                serde_json::Value::Bool(b) => b.to_string(),
                _ => return None,
            };
            let (name, unit) = quantity_and_unit(key);
            Some(vec![name, value, unit.to_string()])
        })
        .collect()
}

/// Escapes text for HTML content and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Renders the page.
pub fn render(title: &str, sections: &[Section]) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>{t}</title><style>\
         body{{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}}\
         img{{max-width:100%;border:1px solid #ddd}}figure{{margin:1em 0}}\
         table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #ccc;padding:3px 8px;\
         text-align:right}}td:first-child{{text-align:left}}th{{background:#f3f3f3}}\
         caption{{text-align:left;font-weight:bold;padding:4px 0}}nav a{{margin-right:1em}}\
         .guide{{font-style:italic;color:#444}}</style></head><body>\n\
         <h1>{t}</h1>\n<nav>",
        t = escape(title)
    );
    for (i, s) in sections.iter().enumerate() {
        let _ = write!(h, "<a href=\"#s{i}\">{}</a>", escape(&s.heading));
    }
    h.push_str("</nav>\n");
    for (i, s) in sections.iter().enumerate() {
        let _ = writeln!(h, "<h2 id=\"s{i}\">{}</h2>", escape(&s.heading));
        if !s.guide.is_empty() {
            let _ = writeln!(h, "<p class=\"guide\">{}</p>", escape(&s.guide));
        }
        for p in &s.paragraphs {
            let _ = writeln!(h, "<p>{}</p>", escape(p));
        }
        for (caption, header, rows) in &s.tables {
            let _ = write!(h, "<table><caption>{}</caption><tr>", escape(caption));
            for cell in header {
                let _ = write!(h, "<th>{}</th>", escape(cell));
            }
            h.push_str("</tr>");
            for row in rows {
                h.push_str("<tr>");
                for cell in row {
                    let _ = write!(h, "<td>{}</td>", escape(cell));
                }
                h.push_str("</tr>");
            }
            h.push_str("</table>\n");
        }
        for (src, caption) in &s.images {
            let _ = writeln!(
                h,
                "<figure><a href=\"{s}\"><img src=\"{s}\" alt=\"{c}\"></a>\
                 <figcaption>{c}</figcaption></figure>",
                s = escape(src),
                c = escape(caption)
            );
        }
        if !s.files.is_empty() {
            h.push_str("<p>Data:</p><ul class=\"files\">");
            for (href, what) in &s.files {
                let _ = write!(
                    h,
                    "<li><a href=\"{}\">{}</a>: {}</li>",
                    escape(href),
                    escape(href),
                    escape(what)
                );
            }
            h.push_str("</ul>\n");
        }
    }
    h.push_str("</body></html>\n");
    h
}

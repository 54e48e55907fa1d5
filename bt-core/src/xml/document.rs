//! Reading BehaviorTree.CPP documents: BT.CPP's lenient text, `<include path>`, and the
//! document's trees by ID.

use crate::xml::MAX_XML_BYTES;
use crate::Error;
use std::borrow::Cow;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Most files one load may include.
const MAX_FILES: usize = 64;

/// BT.CPP (tinyxml2) accepts a raw `&` anywhere and a raw `<` in attribute values
/// (`a < 3 && b` in a script); XML does not. Both are escaped where BT.CPP would read
/// them as text (comments, CDATA and processing instructions are left alone). Columns
/// after such a character on its line shift in error positions.
pub(crate) fn lenient(text: &str) -> Cow<'_, str> {
    fn is_entity(rest: &str) -> bool {
        let Some(end) = rest[1..].find(';').map(|e| e + 1) else {
            return false;
        };
        let name = &rest[1..end];
        matches!(name, "amp" | "lt" | "gt" | "quot" | "apos")
            || name
                .strip_prefix("#x")
                .is_some_and(|h| !h.is_empty() && h.chars().all(|c| c.is_ascii_hexdigit()))
            || name
                .strip_prefix('#')
                .is_some_and(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()))
    }
    let mut out = String::new();
    let mut changed = false;
    let mut quote: Option<char> = None;
    let mut in_tag = false;
    let mut i = 0;
    while i < text.len() {
        let rest = &text[i..];
        let c = rest.chars().next().unwrap_or('\0');
        if quote.is_none() && !in_tag {
            if let Some((open, close)) = [
                ("<!--", "-->"),
                ("<![CDATA[", "]]>"),
                ("<?", "?>"),
                ("<!", ">"),
            ]
            .into_iter()
            .find(|(open, _)| rest.starts_with(open))
            {
                let end = rest[open.len()..]
                    .find(close)
                    .map_or(rest.len(), |e| open.len() + e + close.len());
                out.push_str(&rest[..end]);
                i += end;
                continue;
            }
        }
        match (c, quote, in_tag) {
            ('&', _, _) if !is_entity(rest) => {
                out.push_str("&amp;");
                changed = true;
            }
            ('<', Some(_), _) => {
                out.push_str("&lt;");
                changed = true;
            }
            ('<', None, false) => {
                in_tag = true;
                out.push(c);
            }
            ('>', None, true) => {
                in_tag = false;
                out.push(c);
            }
            ('"' | '\'', None, true) => {
                quote = Some(c);
                out.push(c);
            }
            (q, Some(open), _) if q == open => {
                quote = None;
                out.push(c);
            }
            _ => out.push(c),
        }
        i += c.len_utf8();
    }
    if changed {
        Cow::Owned(out)
    } else {
        Cow::Borrowed(text)
    }
}

fn parse(text: &str) -> Result<roxmltree::Document<'_>, Error> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        ..roxmltree::ParsingOptions::default()
    };
    roxmltree::Document::parse_with_options(text, options).map_err(|e| {
        let pos = e.pos();
        Error::MalformedXml {
            line: pos.row,
            column: pos.col,
            message: e.to_string(),
        }
    })
}

pub(crate) fn invalid(n: roxmltree::Node, message: String) -> Error {
    let p = n.document().text_pos_at(n.range().start);
    Error::InvalidXml {
        line: p.row,
        column: p.col,
        message,
    }
}

/// Reads `path` and, recursively, the files its `<include path="…"/>` elements name
/// (relative to the including file), each once.
/// With `root`, every file must resolve to a path under it.
pub(crate) fn read_with_includes(path: &Path, root: Option<&Path>) -> Result<Vec<String>, Error> {
    let root = root
        .map(|r| r.canonicalize().map_err(|e| io(r, e)))
        .transpose()?;
    let root = root.as_deref();
    let mut texts = Vec::new();
    let mut seen: Vec<PathBuf> = Vec::new();
    let mut pending = vec![path.to_path_buf()];
    while let Some(file) = pending.pop() {
        let canonical = file.canonicalize().map_err(|e| io(&file, e))?;
        if seen.contains(&canonical) {
            continue;
        }
        if seen.len() == MAX_FILES {
            return Err(Error::InvalidXml {
                line: 0,
                column: 0,
                message: format!("more than {MAX_FILES} included files"),
            });
        }
        if let Some(root) = root {
            if !canonical.starts_with(root) {
                return Err(io_message(
                    &file,
                    format!("outside the include root {}", root.display()),
                ));
            }
        }
        let text = read_bounded(&canonical).map_err(|m| io_message(&file, m))?;
        let text = lenient(&text).into_owned();
        {
            let doc = parse(&text)?;
            let base = canonical
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default();
            for inc in includes(&doc) {
                if inc.attribute("ros_pkg").is_some() {
                    return Err(invalid(
                        inc,
                        "<include ros_pkg=…> needs ROS's package paths; give a path".into(),
                    ));
                }
                let target = inc
                    .attribute("path")
                    .ok_or_else(|| invalid(inc, "<include> without a path".into()))?;
                pending.push(base.join(target));
            }
        }
        seen.push(canonical);
        texts.push(text);
    }
    Ok(texts)
}

fn io(path: &Path, e: std::io::Error) -> Error {
    io_message(path, e.to_string())
}

fn io_message(path: &Path, message: String) -> Error {
    Error::InvalidXml {
        line: 0,
        column: 0,
        message: format!("{}: {message}", path.display()),
    }
}

/// Reads a regular file through the [`MAX_XML_BYTES`] limit. The reported length is not
/// trusted (`/dev/zero` reports 0), and the type is checked before opening (opening a
/// FIFO would block) and on the open handle.
fn read_bounded(path: &Path) -> Result<String, String> {
    use std::io::Read;
    let regular = |m: std::fs::Metadata| {
        if m.is_file() {
            Ok(())
        } else if m.is_dir() {
            Err("is a directory, not a regular file".to_string())
        } else {
            Err("is not a regular file (a FIFO, socket or device)".to_string())
        }
    };
    regular(std::fs::metadata(path).map_err(|e| e.to_string())?)?;
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    regular(file.metadata().map_err(|e| e.to_string())?)?;
    let mut bytes = Vec::new();
    file.take(MAX_XML_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() > MAX_XML_BYTES {
        return Err(format!("longer than {MAX_XML_BYTES} bytes"));
    }
    String::from_utf8(bytes).map_err(|_| "is not UTF-8 text".to_string())
}

/// Refuses a document longer than [`MAX_XML_BYTES`] before parsing it.
pub(crate) fn check_length(text: &str) -> Result<(), Error> {
    if text.len() > MAX_XML_BYTES {
        return Err(Error::InvalidXml {
            line: 0,
            column: 0,
            message: format!(
                "the document is {} bytes, more than {MAX_XML_BYTES}",
                text.len()
            ),
        });
    }
    Ok(())
}

fn includes<'a, 'i>(
    doc: &'a roxmltree::Document<'i>,
) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> {
    doc.root_element()
        .children()
        .filter(|n| n.is_element() && n.tag_name().name() == "include")
}

/// Parsed documents (the main one first) and their trees by ID.
pub(crate) struct Document<'i> {
    docs: Vec<roxmltree::Document<'i>>,
    trees: HashMap<String, (usize, roxmltree::NodeId)>,
    /// The tree to load unless one is asked for by ID.
    pub(crate) main: Option<String>,
}

impl<'i> Document<'i> {
    /// Parses the texts (the main one first); `main_is_text` when the main one was given as
    /// text, whose includes cannot be resolved (the others are registered documents, whose
    /// includes were resolved, or refused, when they were registered).
    pub(crate) fn parse(texts: &'i [String], main_is_text: bool) -> Result<Self, Error> {
        let docs = texts
            .iter()
            .map(|t| parse(t))
            .collect::<Result<Vec<_>, _>>()?;
        let mut trees = HashMap::new();
        // Per document: trees, and those without an ID.
        let mut counts = vec![(0usize, 0usize); docs.len()];
        for (d, doc) in docs.iter().enumerate() {
            let root = doc.root_element();
            if root.tag_name().name() != "root" {
                return Err(invalid(
                    root,
                    format!(
                        "the document element is <{}>, expected <root>",
                        root.tag_name().name()
                    ),
                ));
            }
            if let Some(format) = root.attribute("BTCPP_format") {
                if format.trim() != "4" {
                    return Err(invalid(
                        root,
                        format!("BTCPP_format=\"{format}\" is not supported, only \"4\""),
                    ));
                }
            }
            if main_is_text && d == 0 {
                if let Some(inc) = includes(doc).next() {
                    return Err(invalid(inc, "<include> is resolved by Registry::load_file, not in a document given as text".into()));
                }
            }
            for t in root
                .children()
                .filter(|n| n.is_element() && n.tag_name().name() == "BehaviorTree")
            {
                counts[d].0 += 1;
                let id = match t.attribute("ID") {
                    Some(id) => id.to_string(),
                    None => {
                        counts[d].1 += 1;
                        String::new()
                    }
                };
                if trees.insert(id.clone(), (d, t.id())).is_some() {
                    return Err(invalid(t, format!("two BehaviorTrees with ID \"{id}\"")));
                }
            }
        }
        let root = docs[0].root_element();
        if let Some(d) = counts
            .iter()
            .position(|&(all, unnamed)| unnamed > 0 && all > 1)
        {
            return Err(invalid(
                docs[d].root_element(),
                "a <BehaviorTree> without an ID among several".into(),
            ));
        }
        let main = match root.attribute("main_tree_to_execute") {
            Some(id) if !trees.contains_key(id) => {
                return Err(invalid(
                    root,
                    format!("main_tree_to_execute=\"{id}\" names no BehaviorTree"),
                ));
            }
            Some(id) => Some(id.to_string()),
            // The main document's only tree (registered documents may hold others).
            None if counts[0].0 == 1 => trees
                .iter()
                .find(|(_, &(d, _))| d == 0)
                .map(|(id, _)| id.clone()),
            None => None,
        };
        Ok(Document { docs, trees, main })
    }

    /// The `<BehaviorTree>` with this ID.
    pub(crate) fn tree(&self, id: &str) -> Option<roxmltree::Node<'_, 'i>> {
        let &(d, node) = self.trees.get(id)?;
        self.docs[d].get_node(node)
    }

    /// The main document's root element.
    pub(crate) fn root(&self) -> roxmltree::Node<'_, 'i> {
        self.docs[0].root_element()
    }

    /// The IDs of every tree, sorted.
    pub(crate) fn ids(&self) -> Vec<&str> {
        let mut ids: Vec<&str> = self.trees.keys().map(String::as_str).collect();
        ids.sort();
        ids
    }
}

#[cfg(test)]
mod tests {
    use super::lenient;

    #[test]
    fn raw_ampersands_are_escaped_and_entities_kept() {
        assert_eq!(lenient("a && b"), "a &amp;&amp; b");
        assert_eq!(
            lenient("x &amp; &lt; &#38; &#x26; y"),
            "x &amp; &lt; &#38; &#x26; y"
        );
        assert_eq!(lenient("&"), "&amp;");
        assert_eq!(
            lenient("&bogus; &#; &#xZ;"),
            "&amp;bogus; &amp;#; &amp;#xZ;"
        );
    }

    #[test]
    fn raw_less_than_in_attribute_values_is_escaped() {
        assert_eq!(
            lenient(r#"<a code="x < 3 && y > 1" b='<'>t</a>"#),
            r#"<a code="x &lt; 3 &amp;&amp; y > 1" b='&lt;'>t</a>"#
        );
        // Comments and processing instructions are left as they are.
        let kept = r#"<!-- a < b --><?pi "<"?><a/>"#;
        assert_eq!(lenient(kept), kept);
    }
}

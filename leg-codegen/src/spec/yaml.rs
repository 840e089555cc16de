//! A YAML tree that remembers where every node came from.
//!
//! `serde_yaml` (deprecated upstream) reports positions only for its own syntax errors; a spec
//! error must name the line and column of the offending formula, so the spec is read from
//! `yaml-rust2`'s marked event stream into this small tree instead.

use crate::error::{Diagnostic, Loc};
use crate::problem::Syntax;
use yaml_rust2::parser::{Event, MarkedEventReceiver, Parser};
use yaml_rust2::scanner::Marker;
pub use yaml_rust2::scanner::TScalarStyle as Style;

/// One YAML node with its position.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// Where the node starts.
    pub loc: Loc,
    /// What it is.
    pub kind: Kind,
}

/// The shapes a YAML node can have.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// A scalar as written; its style tells a string `"1"` from the number `1`, and where its
    /// text starts relative to the node (after a quote, or on the line after `>` and `|`).
    Scalar { text: String, style: Style },
    /// A sequence.
    Seq(Vec<Node>),
    /// A mapping, in file order (duplicate keys are kept so that they can be reported).
    Map(Vec<(Node, Node)>),
}

impl Node {
    /// A short name of the node's shape, for messages.
    pub fn shape(&self) -> &'static str {
        match &self.kind {
            Kind::Scalar { text, style: Style::Plain } if is_null(text) => "null",
            Kind::Scalar { .. } => "scalar",
            Kind::Seq(_) => "sequence",
            Kind::Map(_) => "mapping",
        }
    }

    /// The scalar text, if the node is a scalar.
    pub fn as_scalar(&self) -> Option<&str> {
        match &self.kind {
            Kind::Scalar { text, .. } => Some(text),
            _ => None,
        }
    }
}

fn is_null(text: &str) -> bool {
    matches!(text, "" | "~" | "null" | "Null" | "NULL")
}

fn loc(m: Marker) -> Loc {
    // yaml-rust2's lines are 1-based and its columns 0-based.
    Loc { line: m.line() as u32, col: m.col() as u32 + 1 }
}

enum Frame {
    Seq(Loc, Vec<Node>),
    Map(Loc, Vec<(Node, Node)>, Option<Node>),
}

#[derive(Default)]
struct Builder {
    stack: Vec<Frame>,
    root: Option<Node>,
    docs: usize,
    error: Option<Diagnostic>,
}

impl Builder {
    fn push_node(&mut self, node: Node) {
        match self.stack.last_mut() {
            Some(Frame::Seq(_, items)) => items.push(node),
            Some(Frame::Map(_, entries, key)) => match key.take() {
                Some(k) => entries.push((k, node)),
                None => *key = Some(node),
            },
            None => {
                self.docs += 1;
                if self.root.is_none() {
                    self.root = Some(node);
                } else if self.error.is_none() {
                    self.error = Some(Diagnostic::new(node.loc, Syntax::SecondDocument));
                }
            }
        }
    }
}

impl MarkedEventReceiver for Builder {
    fn on_event(&mut self, ev: Event, mark: Marker) {
        let at = loc(mark);
        match ev {
            Event::Scalar(text, style, _, _) => {
                self.push_node(Node { loc: at, kind: Kind::Scalar { text, style } });
            }
            Event::SequenceStart(..) => self.stack.push(Frame::Seq(at, Vec::new())),
            Event::MappingStart(..) => self.stack.push(Frame::Map(at, Vec::new(), None)),
            Event::SequenceEnd | Event::MappingEnd => {
                let node = match self.stack.pop() {
                    Some(Frame::Seq(l, items)) => Node { loc: l, kind: Kind::Seq(items) },
                    // yaml-rust2 marks a block mapping at its first `:`; it starts at its first key.
                    Some(Frame::Map(l, entries, _)) => {
                        let loc = entries.first().map_or(l, |(k, _)| k.loc.min(l));
                        Node { loc, kind: Kind::Map(entries) }
                    }
                    None => return,
                };
                self.push_node(node);
            }
            Event::Alias(_) => {
                if self.error.is_none() {
                    self.error = Some(Diagnostic::new(at, Syntax::Alias));
                }
                self.push_node(Node {
                    loc: at,
                    kind: Kind::Scalar { text: String::new(), style: Style::Plain },
                });
            }
            Event::Nothing
            | Event::StreamStart
            | Event::StreamEnd
            | Event::DocumentStart
            | Event::DocumentEnd => {}
        }
    }
}

/// Parses one YAML document into a marked tree.
pub fn parse(source: &str) -> Result<Node, Diagnostic> {
    let mut builder = Builder::default();
    let mut parser = Parser::new_from_str(source);
    if let Err(e) = parser.load(&mut builder, true) {
        let m = e.marker();
        return Err(Diagnostic::new(loc(*m), Syntax::Yaml(e.info().to_string())));
    }
    if let Some(e) = builder.error {
        return Err(e);
    }
    builder.root.ok_or_else(|| Diagnostic::new(Loc { line: 1, col: 1 }, Syntax::Empty))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_are_one_based() {
        let root = parse("a: 1\nb:\n  - x\n  - \"y\"\n").unwrap();
        let Kind::Map(entries) = &root.kind else { panic!("not a map") };
        assert_eq!(entries[1].0.loc, Loc { line: 2, col: 1 });
        let Kind::Seq(items) = &entries[1].1.kind else { panic!("not a seq") };
        assert_eq!(items[1].loc, Loc { line: 4, col: 5 });
        assert_eq!(items[1].kind, Kind::Scalar { text: "y".into(), style: Style::DoubleQuoted });
    }

    #[test]
    fn malformed_yaml_has_a_location() {
        let err = parse("a: [1, 2\nb: 3\n").unwrap_err();
        assert!(err.message().starts_with("malformed YAML"), "{}", err.message());
        assert!(err.loc.line >= 1);
    }
}

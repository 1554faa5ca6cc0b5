//! Reading any `.ozocode` file (Blockly XML) into a [`Workspace`], whatever its blocks: the
//! editor's own files, OzoMorph's templates, generated files. What the blocks mean is
//! [`crate::vm`]'s business; this only checks the XML shape.
//!
//! Accepted: an optional byte-order mark, the root `<xml>` with or without the XHTML namespace,
//! `<variables>`, any number of top-level `<block>` stacks, and in blocks `<field>`, `<value>`,
//! `<statement>`, `<mutation>`, `<next>`; `<comment>` and `<data>` are skipped; a `<value>` or
//! `<statement>` may hold a `<shadow>` (a `<block>` wins when both are there). Sequences are read
//! with a loop; nesting of inputs is capped at [`MAX_NESTING`].

use roxmltree::{Document, Node, ParsingOptions};

use crate::ozocode_read::{ReadError, ReadErrorKind, MAX_NESTING};
use crate::workspace::{Arg, Block, BlockId, Field, Mutation, Pos, Stack, VariableDecl, Workspace};

/// Reads an `.ozocode` file into a workspace.
///
/// A fragment of top-level blocks without the `<xml>` root (OzocodeGenerator's code parts) is
/// read as if it had one; positions are still those of the fragment.
pub fn read_workspace(text: &str) -> Result<Workspace, ReadError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim_start().starts_with("<block") {
        let wrapped = format!("{FRAGMENT_ROOT}{text}</xml>");
        return parse(&wrapped, FRAGMENT_ROOT.len() as u32);
    }
    parse(text, 0)
}

/// The root a fragment is read in.
const FRAGMENT_ROOT: &str = "<xml>";

/// Parses `text`, whose first line has `shift` characters more than the file.
fn parse(text: &str, shift: u32) -> Result<Workspace, ReadError> {
    let options = ParsingOptions { allow_dtd: false, ..ParsingOptions::default() };
    let unshift = |row: u32, col: u32| if row == 1 { col.saturating_sub(shift).max(1) } else { col };
    let doc = Document::parse_with_options(text, options).map_err(|e| {
        let pos = e.pos();
        ReadError { line: pos.row, column: unshift(pos.row, pos.col), kind: ReadErrorKind::Xml(e.to_string()) }
    })?;
    let r = Reader { doc: &doc, shift };
    let root = doc.root_element();
    if root.tag_name().name() != "xml" {
        return Err(r.error(root, ReadErrorKind::NotBlockly { root: root.tag_name().name().to_string() }));
    }
    let mut ws = Workspace::default();
    for child in elements(root) {
        match child.tag_name().name() {
            "variables" => {
                for v in elements(child) {
                    if v.tag_name().name() != "variable" {
                        return Err(r.unexpected(v, "variables"));
                    }
                    ws.variables.push(VariableDecl {
                        id: v.attribute("id").unwrap_or("").to_string(),
                        kind: v.attribute("type").unwrap_or("").to_string(),
                        name: v.text().unwrap_or("").to_string(),
                    });
                }
            }
            "block" | "shadow" => {
                let blocks = r.chain(child, 0)?;
                ws.stacks.push(Stack {
                    x: child.attribute("x").map(str::to_string),
                    y: child.attribute("y").map(str::to_string),
                    blocks,
                });
            }
            "comment" | "data" => {}
            _ => return Err(r.unexpected(child, "xml")),
        }
    }
    Ok(ws)
}

fn elements<'a, 'i>(node: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children().filter(|n| n.is_element())
}

struct Reader<'a, 'i> {
    doc: &'a Document<'i>,
    shift: u32,
}

impl<'a, 'i> Reader<'a, 'i> {
    fn pos(&self, node: Node) -> Pos {
        let p = self.doc.text_pos_at(node.range().start);
        let column = if p.row == 1 { p.col.saturating_sub(self.shift).max(1) } else { p.col };
        Pos { line: p.row, column }
    }

    fn error(&self, node: Node, kind: ReadErrorKind) -> ReadError {
        let p = self.pos(node);
        ReadError { line: p.line, column: p.column, kind }
    }

    fn unexpected(&self, node: Node, parent: &str) -> ReadError {
        self.error(
            node,
            ReadErrorKind::UnexpectedElement {
                element: node.tag_name().name().to_string(),
                parent: parent.to_string(),
            },
        )
    }

    /// The block (preferred) or shadow inside a `<value>`, `<statement>` or `<next>`.
    fn inner(&self, node: Node<'a, 'i>, parent: &str) -> Result<Option<Node<'a, 'i>>, ReadError> {
        let mut block = None;
        let mut shadow = None;
        for child in elements(node) {
            match child.tag_name().name() {
                "block" if block.is_none() => block = Some(child),
                "shadow" if shadow.is_none() => shadow = Some(child),
                _ => return Err(self.unexpected(child, parent)),
            }
        }
        Ok(block.or(shadow))
    }

    /// A chain of blocks linked by `<next>`, read with a loop.
    fn chain(&self, first: Node<'a, 'i>, depth: usize) -> Result<Vec<Block>, ReadError> {
        if depth > MAX_NESTING {
            return Err(self.error(first, ReadErrorKind::TooDeep));
        }
        let mut out = Vec::new();
        let mut current = Some(first);
        while let Some(node) = current {
            let (block, next) = self.block(node, depth)?;
            out.push(block);
            current = match next {
                Some(n) => self.inner(n, "next")?,
                None => None,
            };
        }
        Ok(out)
    }

    fn block(&self, node: Node<'a, 'i>, depth: usize) -> Result<(Block, Option<Node<'a, 'i>>), ReadError> {
        let Some(kind) = node.attribute("type") else {
            return Err(self.error(node, ReadErrorKind::MissingType));
        };
        if node.attribute("disabled") == Some("true") {
            return Err(self.error(node, ReadErrorKind::Disabled { block_type: kind.to_string() }));
        }
        let mut block = Block::new(kind);
        block.id = BlockId(node.attribute("id").map(str::to_string));
        block.shadow = node.tag_name().name() == "shadow";
        block.pos = self.pos(node);
        let mut next = None;
        for child in elements(node) {
            let name = child.attribute("name").unwrap_or("").to_string();
            let dup = |block: &Block, name: &str| {
                block.fields.iter().any(|f| f.name == name)
                    || block.values.iter().any(|(n, _)| n == name)
                    || block.statements.iter().any(|(n, _)| n == name)
            };
            match child.tag_name().name() {
                tag @ ("field" | "value" | "statement") if dup(&block, &name) || name.is_empty() => {
                    let kind = if name.is_empty() {
                        ReadErrorKind::MissingInput { block_type: kind.to_string(), input: format!("name of <{tag}>") }
                    } else {
                        ReadErrorKind::DuplicateInput { block_type: kind.to_string(), input: name }
                    };
                    return Err(self.error(child, kind));
                }
                "field" => block.fields.push(Field {
                    name,
                    value: child.text().unwrap_or("").to_string(),
                    var_id: child.attribute("id").map(str::to_string),
                    var_type: child.attribute("variabletype").map(str::to_string),
                }),
                "value" => {
                    if depth >= MAX_NESTING {
                        return Err(self.error(child, ReadErrorKind::TooDeep));
                    }
                    if let Some(inner) = self.inner(child, "value")? {
                        let (value, value_next) = self.block(inner, depth + 1)?;
                        if value_next.is_some() {
                            return Err(self.unexpected(inner, "a value input"));
                        }
                        block.values.push((name, value));
                    }
                }
                "statement" => {
                    if let Some(inner) = self.inner(child, "statement")? {
                        block.statements.push((name, self.chain(inner, depth + 1)?));
                    }
                }
                "mutation" => {
                    let mut m = Mutation {
                        attrs: child.attributes().map(|a| (a.name().to_string(), a.value().to_string())).collect(),
                        args: Vec::new(),
                    };
                    for arg in elements(child) {
                        if arg.tag_name().name() != "arg" {
                            return Err(self.unexpected(arg, "mutation"));
                        }
                        m.args.push(Arg {
                            name: arg.attribute("name").unwrap_or("").to_string(),
                            var_id: arg.attribute("varid").map(str::to_string),
                        });
                    }
                    block.mutation = Some(m);
                }
                "next" => next = Some(child),
                "comment" | "data" | "icons" => {}
                _ => return Err(self.unexpected(child, "block")),
            }
        }
        Ok((block, next))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn several_stacks_procedures_and_comments_are_read() {
        let text = "\u{feff}<xml><block type=\"procedures_defnoreturn\" x=\"1\" y=\"2\"><field name=\"NAME\">p</field>\
                    <comment>c</comment><statement name=\"STACK\"><block type=\"ozobot_stopMotors\"/></statement></block>\
                    <block type=\"procedures_callnoreturn\"><mutation name=\"p\"></mutation></block></xml>";
        let ws = read_workspace(text).unwrap();
        assert_eq!(ws.stacks.len(), 2);
        assert_eq!(ws.stacks[0].blocks[0].statement("STACK")[0].kind, "ozobot_stopMotors");
        assert_eq!(ws.stacks[1].blocks[0].mutation_attr("name"), Some("p"));
        assert_eq!(ws.stacks[0].x.as_deref(), Some("1"));
    }

    #[test]
    fn a_fragment_without_root_is_read_with_its_own_positions() {
        let ws = read_workspace("<block type=\"a\"></block><block type=\"b\"></block>").unwrap();
        assert_eq!(ws.stacks.len(), 2);
        assert_eq!((ws.stacks[1].blocks[0].pos.line, ws.stacks[1].blocks[0].pos.column), (1, 25));
    }

    #[test]
    fn a_block_without_type_is_refused_with_its_position() {
        let err = read_workspace("<xml>\n  <block/></xml>").unwrap_err();
        assert_eq!((err.line, err.column, err.kind), (2, 3, ReadErrorKind::MissingType));
    }
}

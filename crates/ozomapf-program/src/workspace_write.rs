//! Writing a [`Workspace`] back as an `.ozocode` file: one line, the XHTML namespace, the
//! declared variables, then every stack with its `x`, `y`. Comments are not written. Reading the
//! result gives an equal workspace.

use crate::blocks::XML_NAMESPACE;
use crate::ozocode_write::escape;
use crate::workspace::{Block, Workspace};

/// The `.ozocode` text of a workspace.
pub fn write_workspace(ws: &Workspace) -> String {
    let mut out = format!("<xml xmlns=\"{XML_NAMESPACE}\">");
    if !ws.variables.is_empty() {
        out.push_str("<variables>");
        for v in &ws.variables {
            out.push_str(&format!(
                "<variable type=\"{}\" id=\"{}\">{}</variable>",
                escape(&v.kind),
                escape(&v.id),
                escape(&v.name)
            ));
        }
        out.push_str("</variables>");
    }
    for stack in &ws.stacks {
        let mut at = String::new();
        if let Some(x) = &stack.x {
            at.push_str(&format!(" x=\"{}\"", escape(x)));
        }
        if let Some(y) = &stack.y {
            at.push_str(&format!(" y=\"{}\"", escape(y)));
        }
        chain(&mut out, &stack.blocks, &at);
    }
    out.push_str("</xml>\n");
    out
}

/// A `<next>` chain, written with a loop (only inputs recurse).
fn chain(out: &mut String, blocks: &[Block], first_attrs: &str) {
    for (i, block) in blocks.iter().enumerate() {
        if i > 0 {
            out.push_str("<next>");
        }
        let tag = if block.shadow { "shadow" } else { "block" };
        out.push_str(&format!("<{tag} type=\"{}\"", escape(&block.kind)));
        if let Some(id) = &block.id.0 {
            out.push_str(&format!(" id=\"{}\"", escape(id)));
        }
        if i == 0 {
            out.push_str(first_attrs);
        }
        out.push('>');
        contents(out, block);
    }
    for (i, block) in blocks.iter().enumerate().rev() {
        out.push_str(if block.shadow { "</shadow>" } else { "</block>" });
        if i > 0 {
            out.push_str("</next>");
        }
    }
}

fn contents(out: &mut String, block: &Block) {
    if let Some(m) = &block.mutation {
        out.push_str("<mutation");
        for (name, value) in &m.attrs {
            out.push_str(&format!(" {}=\"{}\"", escape(name), escape(value)));
        }
        out.push('>');
        for arg in &m.args {
            out.push_str(&format!("<arg name=\"{}\"", escape(&arg.name)));
            if let Some(id) = &arg.var_id {
                out.push_str(&format!(" varid=\"{}\"", escape(id)));
            }
            out.push_str("></arg>");
        }
        out.push_str("</mutation>");
    }
    for f in &block.fields {
        out.push_str(&format!("<field name=\"{}\"", escape(&f.name)));
        if let Some(id) = &f.var_id {
            out.push_str(&format!(" id=\"{}\"", escape(id)));
        }
        if let Some(t) = &f.var_type {
            out.push_str(&format!(" variabletype=\"{}\"", escape(t)));
        }
        out.push_str(&format!(">{}</field>", escape(&f.value)));
    }
    for (name, value) in &block.values {
        out.push_str(&format!("<value name=\"{}\">", escape(name)));
        chain(out, std::slice::from_ref(value), "");
        out.push_str("</value>");
    }
    for (name, stack) in &block.statements {
        out.push_str(&format!("<statement name=\"{}\">", escape(name)));
        chain(out, stack, "");
        out.push_str("</statement>");
    }
}

//! A whole OzoBlockly workspace as the editor saves it: every top-level stack (the main program,
//! procedure definitions, loose blocks), the declared variables, and every block with its fields,
//! value inputs, statement inputs and mutation, exactly as written.
//!
//! This is the form [`crate::workspace_read::read_workspace`] gives for any `.ozocode` file, not
//! only ozomapf's own; [`crate::workspace_write::write_workspace`] writes it back and
//! [`crate::vm`] compiles it for the [`crate::Interpreter`]. Positions ([`Pos`]) and block ids
//! are kept for messages and the run's trace but take no part in equality, so that reading,
//! writing and reading again gives an equal workspace.

/// A workspace: variable declarations and top-level stacks in document order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Workspace {
    pub variables: Vec<VariableDecl>,
    pub stacks: Vec<Stack>,
}

/// One `<variable type=".." id="..">name</variable>` declaration.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableDecl {
    pub id: String,
    pub kind: String,
    pub name: String,
}

/// One top-level stack: blocks chained by `<next>`, at the first block's `x`, `y`.
#[derive(Debug, Clone, PartialEq)]
pub struct Stack {
    pub x: Option<String>,
    pub y: Option<String>,
    pub blocks: Vec<Block>,
}

/// One block (or `<shadow>`).
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    pub kind: String,
    pub id: BlockId,
    pub shadow: bool,
    pub fields: Vec<Field>,
    /// Value inputs: name and the block plugged in.
    pub values: Vec<(String, Block)>,
    /// Statement inputs: name and the stack inside.
    pub statements: Vec<(String, Vec<Block>)>,
    pub mutation: Option<Mutation>,
    pub pos: Pos,
}

impl Block {
    /// A block of this type with nothing inside, at no position.
    pub fn new(kind: &str) -> Block {
        Block {
            kind: kind.to_string(),
            id: BlockId::default(),
            shadow: false,
            fields: Vec::new(),
            values: Vec::new(),
            statements: Vec::new(),
            mutation: None,
            pos: Pos::default(),
        }
    }

    /// The text of field `name`, if present.
    pub fn field(&self, name: &str) -> Option<&str> {
        self.fields.iter().find(|f| f.name == name).map(|f| f.value.as_str())
    }

    /// The block in value input `name`, if present.
    pub fn value(&self, name: &str) -> Option<&Block> {
        self.values.iter().find(|(n, _)| n == name).map(|(_, b)| b)
    }

    /// The stack in statement input `name` (empty when absent).
    pub fn statement(&self, name: &str) -> &[Block] {
        self.statements.iter().find(|(n, _)| n == name).map_or(&[], |(_, s)| s.as_slice())
    }

    /// A mutation attribute, if present.
    pub fn mutation_attr(&self, name: &str) -> Option<&str> {
        self.mutation.as_ref()?.attrs.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_str())
    }

    /// Every block inside this one (values and statements), depth first, this one first.
    pub fn walk<'a>(&'a self, visit: &mut dyn FnMut(&'a Block)) {
        visit(self);
        for (_, v) in &self.values {
            v.walk(visit);
        }
        for (_, s) in &self.statements {
            for b in s {
                b.walk(visit);
            }
        }
    }
}

impl Workspace {
    /// Every block of the workspace, depth first in document order.
    pub fn walk<'a>(&'a self, visit: &mut dyn FnMut(&'a Block)) {
        for stack in &self.stacks {
            for b in &stack.blocks {
                b.walk(visit);
            }
        }
    }
}

/// One `<field name="..">value</field>`; variable fields also carry the variable's `id` and
/// `variabletype`.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    pub name: String,
    pub value: String,
    pub var_id: Option<String>,
    pub var_type: Option<String>,
}

impl Field {
    pub fn new(name: &str, value: &str) -> Field {
        Field { name: name.to_string(), value: value.to_string(), var_id: None, var_type: None }
    }
}

/// A `<mutation>`: its attributes, and its `<arg name=".." varid="..">` children (procedure
/// parameters).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mutation {
    pub attrs: Vec<(String, String)>,
    pub args: Vec<Arg>,
}

/// One procedure parameter of a [`Mutation`].
#[derive(Debug, Clone, PartialEq)]
pub struct Arg {
    pub name: String,
    pub var_id: Option<String>,
}

/// A block's id. Ids are free strings in Blockly; they name the block in messages and traces but
/// two workspaces that differ only in ids are equal.
#[derive(Debug, Clone, Default, Eq)]
pub struct BlockId(pub Option<String>);

impl PartialEq for BlockId {
    fn eq(&self, _: &BlockId) -> bool {
        true
    }
}

/// Where a block starts in its file: 1-based line and column (0, 0 for a built block). Takes no
/// part in equality.
#[derive(Debug, Clone, Copy, Default, Eq)]
pub struct Pos {
    pub line: u32,
    pub column: u32,
}

impl PartialEq for Pos {
    fn eq(&self, _: &Pos) -> bool {
        true
    }
}

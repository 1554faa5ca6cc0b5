//! The Blockly XML names of the blocks in the [`crate::model`]: block types, field names, input
//! names and field values, one constant each.
//!
//! "Confirmed" means the exact spelling appears in public `.ozocode` files or in generators that
//! write files OzoBlockly loads (OzoMorph's `template_OnScreen.ozocode`, the Barták et al.
//! student generators); the sources are listed in `docs/programs.md`. The others are the most
//! plausible form (standard Blockly spelling where the block is a standard Blockly block);
//! change one constant here if a real file shows otherwise.

// ---- Statement blocks --------------------------------------------------------------------

/// Confirmed (OzocodeGenerator `codeParts/funkcesCom.ozocode`): statement [`BRANCH`], never
/// `DO` (Blockly drops a statement whose name the block does not have).
pub const REPEAT_FOREVER: &str = "controls_repeat_forever";
/// Confirmed (OzoMorph `template_OnBoard`): value [`TIMES`], statement [`DO`].
pub const REPEAT_EXT: &str = "controls_repeat_ext";
/// Confirmed (OzoMorph): field [`MODE`] = [`MODE_WHILE`], value [`BOOL`], statement [`DO`].
pub const WHILE_UNTIL: &str = "controls_whileUntil";
/// Confirmed (OzoMorph): values `IF0`.., statements `DO0`.., `ELSE`; mutation `elseif`/`else`
/// attributes as standard Blockly (the mutation itself is unconfirmed for OzoBlockly).
pub const IF: &str = "controls_if";
/// Field [`SURFACE_COLOR`], statements [`BRANCH`] and [`ELSE_BRANCH`], as other public files
/// write it; not in the pinned files, so not in the facts table: ozomapf writes it only for a
/// program built with [`crate::Statement::IfElseSurfaceColor`], never in its own programs.
pub const IF_ELSE_SURFACE_COLOR: &str = "ozobot_if_else_surface_color";
/// Confirmed (OzoMorph): value [`LF_SPEED_MMPS`].
pub const SET_LF_SPEED: &str = "system_set_lf_speed";
/// Confirmed (OzoMorph, Barták et al. generators).
pub const GO_TO_NEXT_INTERSECTION: &str = "ozobot_go_to_next_intersection";
/// Confirmed: field [`DIRECTION`].
pub const CHOOSE_WAY: &str = "ozobot_choose_way_at_intersection";
/// Confirmed (Barták et al. C# generator).
pub const STOP_MOTORS: &str = "ozobot_stopMotors";
/// Confirmed (Barták et al. Python generator): values [`DISTANCE_MM`], [`SPEED_MMPS`].
pub const MOVE: &str = "system_move";
/// Confirmed (OzoMorph): values [`ANGLE_DEG`], [`SPEED_MMPS`]; 90 turns left, -90 right.
pub const ROTATE: &str = "system_rotate";
/// Confirmed (OzoMorph): value [`TIME_DELAY`], in units of 10 ms.
pub const DELAY: &str = "system_delay";
/// Confirmed (OzoMorph): field [`EXIT_MODE`] = [`EXIT_POWER_DOWN`].
pub const EXIT: &str = "system_exit";
/// Confirmed (OzoMorph, Barták et al.): field [`VAR`], value [`VALUE`].
pub const VARIABLES_SET: &str = "variables_set";

// ---- Value blocks ------------------------------------------------------------------------

/// Confirmed: field [`NUM`].
pub const MATH_NUMBER: &str = "math_number";
/// Confirmed (OzoMorph): field [`INDEXED_COLOR`] holding `#rrggbb`.
pub const COLOR_TYPE: &str = "ozobot_color_type";
/// Confirmed (OzoMorph, Barták et al.).
pub const GET_SURFACE_COLOR: &str = "system_get_surface_color";
/// Confirmed (OzoMorph): field [`OP`] (`EQ`, `NEQ`), values [`A`], [`B`].
pub const LOGIC_COMPARE: &str = "logic_compare";
/// Confirmed (OzoMorph): field [`VAR`].
pub const VARIABLES_GET: &str = "variables_get";
/// Not in any public file: ozomapf's old guess at OzoBlockly's "there is way .." test, with field
/// [`DIRECTION`]. Still read and run (older ozomapf files have it), never written by ozomapf's
/// own programs, and `ozomapf program check` reports it as an encoding outside the facts table.
pub const IS_THERE_WAY: &str = "ozobot_is_there_way";

// ---- Fields, inputs and field values -----------------------------------------------------

pub const DO: &str = "DO";
/// The statement of `controls_repeat_forever` and the first branch of
/// `ozobot_if_else_surface_color`.
pub const BRANCH: &str = "BRANCH";
pub const ELSE_BRANCH: &str = "ELSE_BRANCH";
pub const SURFACE_COLOR: &str = "SURFACE_COLOR";
pub const ELSE: &str = "ELSE";
pub const TIMES: &str = "TIMES";
pub const MODE: &str = "MODE";
pub const MODE_WHILE: &str = "WHILE";
/// Standard Blockly; not seen in an `.ozocode` file.
pub const MODE_UNTIL: &str = "UNTIL";
pub const BOOL: &str = "BOOL";
/// Prefix of `controls_if`'s condition inputs (`IF0`, `IF1`, ..).
pub const IF_PREFIX: &str = "IF";
/// Prefix of `controls_if`'s branch statements (`DO0`, `DO1`, ..).
pub const DO_PREFIX: &str = "DO";
pub const MUTATION_ELSEIF: &str = "elseif";
pub const MUTATION_ELSE: &str = "else";
pub const LF_SPEED_MMPS: &str = "LF_SPEED_MMPS";
pub const DIRECTION: &str = "DIRECTION";
pub const DIRECTION_FORWARD: &str = "DIRECTION_FORWARD";
pub const DIRECTION_LEFT: &str = "DIRECTION_LEFT";
pub const DIRECTION_RIGHT: &str = "DIRECTION_RIGHT";
pub const DIRECTION_BACKWARD: &str = "DIRECTION_BACKWARD";
pub const DISTANCE_MM: &str = "DISTANCE_MM";
pub const SPEED_MMPS: &str = "SPEED_MMPS";
pub const ANGLE_DEG: &str = "ANGLE_DEG";
pub const TIME_DELAY: &str = "TIME_DELAY";
pub const EXIT_MODE: &str = "EXIT_MODE";
pub const EXIT_POWER_DOWN: &str = "EXIT_POWER_DOWN";
pub const VAR: &str = "VAR";
pub const VALUE: &str = "VALUE";
pub const NUM: &str = "NUM";
pub const INDEXED_COLOR: &str = "INDEXED_COLOR";
pub const OP: &str = "OP";
pub const OP_EQ: &str = "EQ";
pub const OP_NEQ: &str = "NEQ";
pub const A: &str = "A";
pub const B: &str = "B";

/// The root element's namespace, as OzoBlockly writes it.
pub const XML_NAMESPACE: &str = "http://www.w3.org/1999/xhtml";

use crate::model::Direction;

/// The `DIRECTION` field value of a direction.
pub const fn direction_value(direction: Direction) -> &'static str {
    match direction {
        Direction::Forward => DIRECTION_FORWARD,
        Direction::Left => DIRECTION_LEFT,
        Direction::Right => DIRECTION_RIGHT,
        Direction::Backward => DIRECTION_BACKWARD,
    }
}

/// The direction of a `DIRECTION` field value.
pub fn direction_from_value(value: &str) -> Option<Direction> {
    Direction::ALL.into_iter().find(|d| direction_value(*d) == value.trim())
}

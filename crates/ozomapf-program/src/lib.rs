//! ozomapf-program: the programs that Ozobot Evo robots run, as data.
//!
//! The deployment of the paper (sections 4 and 6.4) loads one fixed reflex program into every
//! robot: follow the line, read its colour at each artificial intersection, speed up on red, slow
//! down on blue, stop where the line ends (Algorithms 2 and 3). The same program files run in the
//! digital twin, so this crate holds:
//!
//! - [`model`]: a small model of the OzoBlockly blocks these programs need ([`Program`],
//!   [`Statement`], [`Condition`]); [`color`] holds the surface colours.
//! - [`blocks`]: the Blockly XML names (block types, fields, inputs), one constant each, with
//!   what is confirmed by public `.ozocode` files and what is not (see `docs/programs.md`).
//! - [`ozocode_read`] / [`ozocode_write`]: OzoBlockly `.ozocode` (Blockly XML) in and out. One
//!   writer module per target; an Ozobot Python writer can sit next to the XML one.
//! - [`builders`]: the paper's [`reflex`] program, the [`constant_speed`] baseline, and the pieces
//!   a per-robot primitive program needs (the earlier deployment of section 5, Table 1).
//! - [`primitives`]: a rotation-aware plan as per-robot programs of timed primitives;
//!   [`python_write`]: the Ozobot Python form of any program.
//! - [`interpreter`]: runs a program block by block against an abstract [`Robot`], as a
//!   resumable state machine the simulator drives.
//!
//! ```
//! use ozomapf_program::{read_ozocode, reflex, write_ozocode, Action, Color, Direction, Interpreter, Robot, SpeedTable};
//!
//! // The paper's program, waiting for the red start flash, as the file users load.
//! let program = reflex(&SpeedTable::default(), Some(Color::Red));
//! let file = write_ozocode(&program);
//! assert_eq!(read_ozocode(&file), Ok(program.clone()));
//!
//! // A robot at an intersection of a red line with a way straight on.
//! struct OnRed { speed_mm_s: f64 }
//! impl Robot for OnRed {
//!     fn surface_color(&mut self) -> Color { Color::Red }
//!     fn way_available(&mut self, d: Direction) -> bool { d == Direction::Forward }
//!     fn set_line_follow_speed(&mut self, speed_mm_s: f64) { self.speed_mm_s = speed_mm_s }
//!     fn choose_direction(&mut self, _d: Direction) {}
//! }
//! let mut robot = OnRed { speed_mm_s: 0.0 };
//! let mut interpreter = Interpreter::new(&program);
//! assert_eq!(interpreter.step(&mut robot), Action::FollowLineToIntersection);
//! assert_eq!(robot.speed_mm_s, 37.0); // the surface reads red: speed up
//! ```

pub mod blocks;
pub mod builders;
pub mod check;
pub mod color;
pub mod encodings;
pub mod interpreter;
pub mod model;
pub mod ozocode_read;
pub mod ozocode_write;
pub mod primitives;
pub mod python_write;
pub mod speed_table;
pub mod vm;
pub mod workspace;
pub mod workspace_read;
pub mod workspace_write;

pub use builders::{constant_speed, reflex, wait_for_surface_color, PrimitiveTiming, SequenceBuilder};
pub use check::{check_ozocode, Finding};
pub use color::Color;
pub use interpreter::{Action, Interpreter, InterpreterError, Robot, MAX_CALL_DEPTH, MAX_INSTANT_BLOCKS_PER_STEP};
pub use model::{Branch, ColorSource, CompareOp, Condition, Direction, ExitMode, LoopMode, Program, Statement};
pub use ozocode_read::{read_ozocode, ReadError, ReadErrorKind};
pub use ozocode_write::write_ozocode;
pub use primitives::{primitive_programs, AgentProgram, PrimitiveProfile, StartSignal};
pub use python_write::{write_python, write_python_for, PythonOptions, DEFAULT_ROBOT_NAME};
pub use speed_table::SpeedTable;
pub use vm::{compile, BlockRef, CompileError, Event};
pub use workspace::Workspace;
pub use workspace_read::read_workspace;
pub use workspace_write::write_workspace;

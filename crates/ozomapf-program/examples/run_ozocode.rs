//! Reads `.ozocode` files and runs each against a toy robot on an endless straight line whose
//! surface colour cycles red, black, blue, white: prints whether the file is read, whether
//! writing and reading it again gives the same workspace, what stops it from running in the twin
//! (block, line, column), and the first actions and events with the block each came from. The twin proper is `ozomapf simulate MAP --program FILE`.
//!
//! `cargo run -p ozomapf-program --example run_ozocode -- FILE...`

use ozomapf_program::{read_workspace, write_workspace, Action, Color, Direction, Interpreter, Robot};

struct Toy {
    reads: usize,
}

impl Robot for Toy {
    fn surface_color(&mut self) -> Color {
        self.reads += 1;
        [Color::Red, Color::Black, Color::Blue, Color::White][self.reads % 4]
    }
    fn way_available(&mut self, d: Direction) -> bool {
        d == Direction::Forward
    }
    fn set_line_follow_speed(&mut self, _: f64) {}
    fn choose_direction(&mut self, _: Direction) {}
}

fn main() {
    let mut failed = false;
    for path in std::env::args().skip(1) {
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) => {
                println!("{path}: unreadable: {e}");
                failed = true;
                continue;
            }
        };
        let ws = match read_workspace(&text) {
            Ok(ws) => ws,
            Err(e) => {
                println!("{path}: not read: {e}");
                failed = true;
                continue;
            }
        };
        let same = read_workspace(&write_workspace(&ws)).as_ref() == Ok(&ws);
        println!("{path}: read-write-read gives the same workspace: {same}");
        failed |= !same;
        let mut interpreter = match Interpreter::from_workspace(&ws) {
            Ok(i) => i,
            Err(errors) => {
                println!("{path}: read ({} stacks), refused by the twin:", ws.stacks.len());
                for e in errors {
                    println!("  {e}");
                }
                continue;
            }
        };
        println!("{path}: read ({} stacks), runs:", ws.stacks.len());
        let mut robot = Toy { reads: 0 };
        for _ in 0..12 {
            let action = interpreter.step(&mut robot);
            for (block, event) in interpreter.take_events() {
                println!("  event {event:?} from {} (line {})", block.kind, block.line);
            }
            let from =
                interpreter.last_block().map_or(String::new(), |b| format!(" from {} (line {})", b.kind, b.line));
            println!("  {action:?}{from}");
            if let Action::Error(_) = action {
                failed = true;
            }
            if action.is_final() {
                break;
            }
        }
    }
    std::process::exit(i32::from(failed));
}

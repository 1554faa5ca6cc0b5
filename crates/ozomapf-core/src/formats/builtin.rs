//! The built-in instances: the prototype's maps (MIT licence, `data/prototype-maps/`), embedded
//! in the binary. The paper's four experiment maps have short names (`snake`, `rotation`,
//! `swap`, `ordering`); the others are named by their file stems (`2x2_1a`, `6x3_4a_tunel`, ...).
//! The five maps of the desynchronization study (`desync-grid`, `desync-tunnel`, `desync-race`,
//! `desync-roundtunnel`, `desync-turtle`; native TOML in `data/desync/`, docs/desync.md) are built
//! in too. So are the paper's own plans of its four experiment maps ([`paper_plan`]).

use super::{boox, native, ozomap};
use crate::instance::Instance;
use crate::plan::Plan;
use crate::semantics::Semantics;

/// (short name, file stem, file text).
const MAPS: &[(&str, &str, &str)] = &[
    ("snake", "10x2_6a_snake", include_str!("../../data/prototype-maps/10x2_6a_snake.ozomap")),
    ("rotation", "5x5_4a_rotation", include_str!("../../data/prototype-maps/5x5_4a_rotation.ozomap")),
    ("swap", "8x3_6a_swap", include_str!("../../data/prototype-maps/8x3_6a_swap.ozomap")),
    ("ordering", "5x3_3a_ordering", include_str!("../../data/prototype-maps/5x3_3a_ordering.ozomap")),
    ("2x2_1a", "2x2_1a", include_str!("../../data/prototype-maps/2x2_1a.ozomap")),
    ("3x3_2a", "3x3_2a", include_str!("../../data/prototype-maps/3x3_2a.ozomap")),
    (
        "5x2_2a_corridor_swap",
        "5x2_2a_corridor_swap",
        include_str!("../../data/prototype-maps/5x2_2a_corridor_swap.ozomap"),
    ),
    ("5x5_4a_path_cross", "5x5_4a_path_cross", include_str!("../../data/prototype-maps/5x5_4a_path_cross.ozomap")),
    ("6x3_2a", "6x3_2a", include_str!("../../data/prototype-maps/6x3_2a.ozomap")),
    ("6x3_3a_corridor", "6x3_3a_corridor", include_str!("../../data/prototype-maps/6x3_3a_corridor.ozomap")),
    ("6x3_4a_tunel", "6x3_4a_tunel", include_str!("../../data/prototype-maps/6x3_4a_tunel.ozomap")),
    ("6x4_3a", "6x4_3a", include_str!("../../data/prototype-maps/6x4_3a.ozomap")),
];

/// (name, native TOML text): the desynchronization study's maps.
const DESYNC_MAPS: &[(&str, &str)] = &[
    ("desync-grid", include_str!("../../data/desync/grid.toml")),
    ("desync-tunnel", include_str!("../../data/desync/tunnel.toml")),
    ("desync-race", include_str!("../../data/desync/race.toml")),
    ("desync-roundtunnel", include_str!("../../data/desync/roundtunnel.toml")),
    ("desync-turtle", include_str!("../../data/desync/turtle.toml")),
];

/// (short name, semantics, boOX solution text): the paper's own plans (`data/paper-plans/`, its
/// README says how they were made).
const PAPER_PLANS: &[(&str, Semantics, &str)] = &[
    ("snake", Semantics::Standard, include_str!("../../data/paper-plans/snake-standard.boox")),
    ("snake", Semantics::M2u, include_str!("../../data/paper-plans/snake-m2u.boox")),
    ("rotation", Semantics::Standard, include_str!("../../data/paper-plans/rotation-standard.boox")),
    ("rotation", Semantics::M2u, include_str!("../../data/paper-plans/rotation-m2u.boox")),
    ("swap", Semantics::Standard, include_str!("../../data/paper-plans/swap-standard.boox")),
    ("swap", Semantics::M2u, include_str!("../../data/paper-plans/swap-m2u.boox")),
    ("ordering", Semantics::Standard, include_str!("../../data/paper-plans/ordering-standard.boox")),
    ("ordering", Semantics::M2u, include_str!("../../data/paper-plans/ordering-m2u.boox")),
];

/// The plan the paper ran on one of its four experiment maps (`snake`, `rotation`, `swap`,
/// `ordering`) under `semantics`: boOX's SMT-CBS++ as the paper's prototype ran it, with the
/// plan's semantics set. Not validated here.
pub fn paper_plan(name: &str, semantics: Semantics) -> Option<Plan> {
    let &(short, sem, text) = PAPER_PLANS.iter().find(|p| p.0 == name && p.1 == semantics)?;
    let instance = builtin(short)?;
    let plan = boox::read(text, &format!("paper-plans/{short}-{sem}.boox"), &instance).ok()?;
    Some(Plan { semantics: Some(semantics), ..plan })
}

/// The names of the built-in instances: the paper's four experiment maps first, then the other
/// prototype maps, then the desynchronization study's maps.
pub fn builtin_names() -> Vec<&'static str> {
    MAPS.iter().map(|m| m.0).chain(DESYNC_MAPS.iter().map(|m| m.0)).collect()
}

/// The built-in instance of that name (a short name or, for the four experiment maps, also the
/// file stem such as `10x2_6a_snake`). Its title is its short name.
pub fn builtin(name: &str) -> Option<Instance> {
    if let Some(&(short, text)) = DESYNC_MAPS.iter().find(|m| m.0 == name) {
        let mut instance = native::read(text, &format!("{short}.toml")).ok()?;
        instance.title = short.to_string();
        return Some(instance);
    }
    let &(short, stem, text) = MAPS.iter().find(|m| m.0 == name || m.1 == name)?;
    let mut instance = ozomap::read(text, &format!("{stem}.ozomap"), None).ok()?;
    instance.title = short.to_string();
    Some(instance)
}

/// The file text of a built-in instance (`.ozomap`, or native TOML for the desync maps).
pub fn builtin_text(name: &str) -> Option<&'static str> {
    MAPS.iter()
        .find(|m| m.0 == name || m.1 == name)
        .map(|m| m.2)
        .or_else(|| DESYNC_MAPS.iter().find(|m| m.0 == name).map(|m| m.1))
}

//! The symmetry-reasoning hook of the high level: corridor reasoning ([`crate::corridor`]) and
//! rectangle reasoning ([`crate::rectangle`]) offered as replacements for a plain split, and
//! target-corridor reasoning ([`corridor::find_target`]) for a plain or target one, with their
//! cardinality, in the order of CBSH2-RTC (Li, Harabor, Stuckey and Koenig 2021,
//! "Pairwise symmetry reasoning for multi-agent path finding search", AIJ 301): a corridor
//! split first, then a rectangle one.

use super::{Cardinality, Cbs, Classified, Path, PathLoc, SplitKind};
use crate::conflicts::{Conflict, ConflictKind};
use crate::constraints::{Constraint, ConstraintTable};
use crate::{arrival, corridor, pseudo_corridor, rectangle};
use ozomapf_core::VertexId;

/// The cardinality of a split from whether each child raises its agent's cost.
fn class_of(raises: [bool; 2]) -> Cardinality {
    match raises {
        [true, true] => Cardinality::Cardinal,
        [false, false] => Cardinality::NonCardinal,
        _ => Cardinality::SemiCardinal,
    }
}

impl Cbs<'_, '_> {
    /// A lower bound on when local `agent`, with its path at `locs[agent]`, can first be at `e`
    /// (see [`corridor::earliest_arrival`]), cached per path and vertex.
    fn earliest_at(&mut self, locs: &[PathLoc], agent: usize, e: VertexId, limit: u32) -> u32 {
        if let Some(&t) = self.arrival_cache.get(&(locs[agent], e)) {
            return t;
        }
        self.load_constraints(locs[agent].0, agent);
        let sh = self.sh;
        let start = sh.starts[self.agents[agent]];
        let t = corridor::earliest_arrival(sh.graph(), &self.table, start, e, limit, &mut self.arrival);
        self.arrival_cache.insert((locs[agent], e), t);
        self.bytes += 32;
        t
    }

    /// A lower bound on when local `agent` can first be at `e` without using the edge `avoid`
    /// (either way), at most `limit`: its distance from its start on the graph without the edge,
    /// constraints aside (a spatial A*, [`arrival::earliest_arrival`] without constraints; the
    /// search under the constraints costs too much on large maps, where the edge is often far
    /// round). Cached per start, vertex and edge with the limit it was searched to.
    fn earliest_avoiding(&mut self, agent: usize, e: VertexId, avoid: Option<(VertexId, VertexId)>, limit: u32) -> u32 {
        let sh = self.sh;
        let start = sh.starts[self.agents[agent]];
        let key = (start, e, avoid);
        if let Some(&(t, searched)) = self.avoid_cache.get(&key) {
            if t < searched || searched >= limit {
                return t.min(limit);
            }
        }
        let width = sh.instance.grid.width();
        let free = ConstraintTable::new(sh.goals[self.agents[agent]]);
        let t = arrival::earliest_arrival(sh.graph(), width, &free, start, e, avoid, limit, &mut self.astar);
        self.avoid_cache.insert(key, (t, limit));
        self.bytes += 40;
        t
    }

    /// The pseudo-corridor split of the plain conflict `c` (see [`pseudo_corridor`]) with its
    /// cardinality, if one applies.
    fn pseudo_corridor_split(&mut self, locs: &[PathLoc], paths: &[Path], c: &Conflict) -> Option<Classified> {
        let (ma, mb) = (self.mdd(locs[c.a]), self.mdd(locs[c.b]));
        let agents = [c.a, c.b];
        let earliest = |i: usize, e: VertexId, avoid: Option<(VertexId, VertexId)>, limit: u32| {
            self.earliest_avoiding(agents[i], e, avoid, limit)
        };
        let split = pseudo_corridor::find(c, &paths[c.a], &paths[c.b], &ma, &mb, earliest)?;
        let [(a, Constraint::Range { v: va, t1: ra, .. }), (b, Constraint::Range { v: vb, t1: rb, .. })] = split else {
            unreachable!("pseudo-corridor splits are range constraints")
        };
        let g = self.sh.graph();
        let class = class_of([corridor::range_raises(g, &ma, va, ra), corridor::range_raises(g, &mb, vb, rb)]);
        Some(Classified { class, kind: SplitKind::PseudoCorridor, split: [(a, split[0].1), (b, split[1].1)] })
    }

    /// The target-corridor split of `c` (see [`corridor::find_target`]) with its cardinality, if
    /// one applies and is at least as cardinal as `class`, the conflict's own split's.
    pub(super) fn target_corridor_split(
        &mut self,
        locs: &[PathLoc],
        paths: &[Path],
        c: &Conflict,
        class: Cardinality,
    ) -> Option<Classified> {
        let sh = self.sh;
        let goals = [sh.goals[self.agents[c.a]], sh.goals[self.agents[c.b]]];
        let pair = [&paths[c.a][..], &paths[c.b][..]];
        let earliest = |i: usize, e: VertexId, limit: u32| self.earliest_at(locs, [c.a, c.b][i], e, limit);
        let split = corridor::find_target(sh.graph(), &mut sh.corridors.borrow_mut(), c, pair, goals, earliest)?;
        let [(m, cm), (o, co)] = split;
        let (mm, mo) = (self.mdd(locs[m]), self.mdd(locs[o]));
        let raises_o = match co {
            Constraint::Range { v, t1, .. } => corridor::range_raises(sh.graph(), &mo, v, t1),
            _ => mo.raised_by(&co),
        };
        let tclass = class_of([mm.raised_by(&cm), raises_o]);
        (tclass.rank() >= class.rank()).then_some(Classified { class: tclass, kind: SplitKind::Corridor, split })
    }

    /// A corridor or rectangle split of the plain conflict `c` (of cardinality `class`) that is
    /// at least as cardinal, if one applies.
    pub(super) fn symmetry_split(
        &mut self,
        locs: &[PathLoc],
        paths: &[Path],
        c: &Conflict,
        class: Cardinality,
    ) -> Option<Classified> {
        // A corridor split replaces even a cardinal plain one: each child then costs more by the
        // whole wait for the other agent instead of by one step.
        if self.corridors {
            let (pa, pb) = (&paths[c.a][..], &paths[c.b][..]);
            let sh = self.sh;
            // Cached per path (its location fixes its agent's constraints) and vertex.
            let earliest = |i: usize, e: VertexId, limit: u32| self.earliest_at(locs, [c.a, c.b][i], e, limit);
            let found = corridor::find(sh.graph(), &mut sh.corridors.borrow_mut(), c, pa, pb, earliest);
            if let Some(split) = found {
                let [(a, Constraint::Range { v: va, t1: ra, .. }), (b, Constraint::Range { v: vb, t1: rb, .. })] =
                    split
                else {
                    unreachable!("corridor splits are range constraints")
                };
                let (ma, mb) = (self.mdd(locs[a]), self.mdd(locs[b]));
                let g = self.sh.graph();
                let cclass = class_of([corridor::range_raises(g, &ma, va, ra), corridor::range_raises(g, &mb, vb, rb)]);
                if cclass.rank() >= class.rank() {
                    return Some(Classified { class: cclass, kind: SplitKind::Corridor, split });
                }
            } else if self.pseudo_corridors {
                if let Some(p) = self.pseudo_corridor_split(locs, paths, c) {
                    if p.class.rank() >= class.rank() {
                        return Some(p);
                    }
                }
            }
        }
        if self.rectangles && class != Cardinality::Cardinal {
            if let ConflictKind::Vertex { v } = c.kind {
                let (ma, mb) = (self.mdd(locs[c.a]), self.mdd(locs[c.b]));
                let side = |agent: usize, mdd| rectangle::Side { agent, path: &paths[agent][..], mdd };
                let width = self.sh.instance.grid.width();
                if let Some(r) = rectangle::find(width, v, c.t, &side(c.a, &ma), &side(c.b, &mb)) {
                    let rclass = class_of(r.raises);
                    if rclass.rank() >= class.rank() {
                        return Some(Classified { class: rclass, kind: SplitKind::Rectangle, split: r.split });
                    }
                }
            }
        }
        None
    }
}

//! Pseudo-corridor reasoning (Li, Harabor, Stuckey and Koenig 2021, "Pairwise symmetry reasoning
//! for multi-agent path finding search", AIJ 301, the "generalised corridor" of CBSH2-RTC): corridor
//! reasoning for a head-on meeting of two agents on one edge anywhere on the map, not only inside
//! a chain of degree-two vertices, when both agents' MDDs are singletons there (every shortest
//! path of each crosses that edge at that time).
//!
//! Agent `a1` crosses the edge from e2 to e1 and `a2` from e1 to e2, head-on: a swap on the edge
//! (a1 at e1 at `lb1` = t, a2 at e2 at `lb2` = t), or a meeting at a vertex v = e2 at t with a1 at
//! e1 at `lb1` = t + 1 and a2 coming from e1 (at e2 at `lb2` = t). Children: *a1 not at e1 during
//! [0, r1]* and *a2 not at e2 during [0, r2]* (range constraints), with
//!
//!   r1 = min(t1'(e1) - 1, t2(e2) + 1),   r2 = min(t2'(e2) - 1, t1(e1) + 1),
//!
//! ti(e) a lower bound on when agent i can first be at e under its constraints (a space-time
//! search, [`crate::arrival::earliest_arrival`]) and ti'(e) one on when it can with the edge
//! {e1, e2} removed (CBSH2-RTC searches under the constraints; ozomapf takes the distance on the
//! graph without the edge, which is cheaper and never larger: the split stays sound, with ranges
//! at most as long). Only when r1 >= lb1 and r2 >= lb2, so that both
//! children forbid the current paths.
//!
//! **Soundness** (both semantics: only vertex sharing and swaps are used). Take a plan that
//! satisfies the node's constraints with a1 at e1 at some T1 <= r1 and a2 at e2 at some T2 <= r2.
//! Let F1 <= T1 be a1's first time at e1. As F1 < t1'(e1), its path up to F1 uses the edge; it
//! is not at e1 before F1, so it crosses the edge once, from e2 to e1, arriving at F1: at e2 at
//! F1 - 1. Likewise a2 is at e1 at F2 - 1 and at e2 at F2 (its first time there). Then
//! F1 <= r1 <= t2(e2) + 1 <= F2 + 1 and F2 <= t1(e1) + 1 <= F1 + 1. F1 = F2: they swap on the
//! edge; F1 = F2 + 1: both at e2 at F2; F2 = F1 + 1: both at e1 at F1. Each is a conflict in
//! both semantics, so every valid plan satisfies one child.

use crate::conflicts::{Conflict, ConflictKind};
use crate::constraints::Constraint;
use crate::mdd::Mdd;
use ozomapf_core::VertexId;

/// Where and when the two agents of a head-on conflict cross their edge: a1 (`c.a`) ends at `e1`
/// at `lb1`, a2 (`c.b`) at `e2` at `lb2`, and the times their MDDs must be singletons.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
struct HeadOn {
    e1: VertexId,
    e2: VertexId,
    lb1: u32,
    lb2: u32,
}

#[inline]
fn at(path: &[VertexId], t: usize) -> Option<VertexId> {
    path.get(t).copied()
}

/// The head-on crossing of `c`, when the two agents meet head-on (a swap, or a meeting at a vertex
/// they pass through in opposite directions) while both are still moving, and both MDDs are
/// singletons on their paths at the times involved.
fn head_on(c: &Conflict, pa: &[VertexId], pb: &[VertexId], ma: &Mdd, mb: &Mdd) -> Option<HeadOn> {
    let t = c.t as usize;
    if t == 0 {
        return None;
    }
    let single = |p: &[VertexId], m: &Mdd, s: usize| at(p, s).is_some_and(|v| m.singleton(s as u32) == Some(v));
    let swap = |u: VertexId, v: VertexId| {
        // a: u -> v arriving at t, b: v -> u.
        let ok = (t - 1..=t).all(|s| single(pa, ma, s) && single(pb, mb, s));
        ok.then_some(HeadOn { e1: v, e2: u, lb1: c.t, lb2: c.t })
    };
    match c.kind {
        ConflictKind::Swap { u, v } => swap(u, v),
        ConflictKind::EnterOccupied { v } => {
            let u = at(pa, t - 1)?;
            (u != v && at(pb, t - 1) == Some(v) && at(pb, t) == Some(u)).then(|| swap(u, v)).flatten()
        }
        ConflictKind::Vertex { v } => {
            let (e1, from_b) = (at(pa, t + 1)?, at(pb, t - 1)?);
            let head_on = e1 != v && from_b == e1 && at(pb, t + 1)? == at(pa, t - 1)?;
            let ok = head_on && (t - 1..=t + 1).all(|s| single(pa, ma, s) && single(pb, mb, s));
            ok.then_some(HeadOn { e1, e2: v, lb1: c.t + 1, lb2: c.t })
        }
        ConflictKind::Delay { .. } => None,
    }
}

/// The pseudo-corridor split of `c` (see the module doc) between the paths `pa` (of `c.a`) and
/// `pb` (of `c.b`) with their MDDs, if one applies. `earliest(i, e, avoid, limit)` is a lower bound
/// on when agent `c.a` (i = 0) or `c.b` (i = 1) can first be at `e` under its constraints, with
/// the edge `avoid` removed when given (at most `limit`; its current path is there by then unless
/// an edge is avoided).
pub fn find(
    c: &Conflict,
    pa: &[VertexId],
    pb: &[VertexId],
    ma: &Mdd,
    mb: &Mdd,
    mut earliest: impl FnMut(usize, VertexId, Option<(VertexId, VertexId)>, u32) -> u32,
) -> Option<[(usize, Constraint); 2]> {
    let h = head_on(c, pa, pb, ma, mb)?;
    let first = |p: &[VertexId], e: VertexId| p.iter().position(|&u| u == e).map_or(u32::MAX, |s| s as u32);
    let t1 = earliest(0, h.e1, None, first(pa, h.e1));
    let t2 = earliest(1, h.e2, None, first(pb, h.e2));
    if t1.saturating_add(1) < h.lb2 || t2.saturating_add(1) < h.lb1 {
        return None;
    }
    let edge = Some((h.e1, h.e2));
    // Each t' only matters up to the other bound of its min: search no further.
    let t1_avoid = earliest(0, h.e1, edge, t2.saturating_add(2));
    if t1_avoid.saturating_sub(1) < h.lb1 || t1_avoid == 0 {
        return None;
    }
    let t2_avoid = earliest(1, h.e2, edge, t1.saturating_add(2));
    if t2_avoid.saturating_sub(1) < h.lb2 || t2_avoid == 0 {
        return None;
    }
    let r1 = (t1_avoid - 1).min(t2.saturating_add(1));
    let r2 = (t2_avoid - 1).min(t1.saturating_add(1));
    Some([(c.a, Constraint::Range { v: h.e1, t0: 0, t1: r1 }), (c.b, Constraint::Range { v: h.e2, t0: 0, t1: r2 })])
}

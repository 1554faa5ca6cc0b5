//! The constraint tree's bookkeeping, shared by CBS ([`crate::cbs`]) and EECBS
//! ([`crate::eecbs`]). A node stores only what it changes (the one constraint it adds and the
//! paths it replans; the root plans every agent), so an agent's constraints at a node and the
//! node's paths are found by walking up to the root (Sharon et al. 2015 store whole solutions;
//! this keeps a node's memory to its change).

use crate::constraints::Constraint;

/// The parent of the root.
pub(crate) const ROOT: u32 = u32::MAX;

/// Where an agent's path lives: (node, index into the node's replanned paths).
pub(crate) type PathLoc = (u32, usize);

/// What the walks need of a node.
pub(crate) trait TreeNode {
    fn parent(&self) -> u32;
    /// The constraint the node adds, on (local) agent index (none at the root).
    fn constraint(&self) -> Option<(usize, Constraint)>;
    /// The agents of the paths the node replans, in slot order.
    fn replanned(&self) -> impl Iterator<Item = usize> + '_;
}

/// Implements [`TreeNode`] for a node type with the fields `parent: u32`, `constraint:
/// Option<(usize, Constraint)>` and `paths` (items with an `agent: usize`).
macro_rules! tree_node {
    ($node:ty) => {
        impl $crate::ct::TreeNode for $node {
            fn parent(&self) -> u32 {
                self.parent
            }
            fn constraint(&self) -> Option<(usize, $crate::constraints::Constraint)> {
                self.constraint
            }
            fn replanned(&self) -> impl Iterator<Item = usize> + '_ {
                self.paths.iter().map(|r| r.agent)
            }
        }
    };
}
pub(crate) use tree_node;

/// The constraint key of a constraint on every agent but `agent` (a node's constraint is on an
/// agent index, or on all agents but one when its key is `all_but(agent)`; agent indices stay far
/// below).
pub(crate) const fn all_but(agent: usize) -> usize {
    usize::MAX - agent
}

/// Whether the constraint key `key` (an agent, or [`all_but`] one) covers `agent`.
#[inline]
fn covers(key: usize, agent: usize) -> bool {
    key == agent || (key > usize::MAX / 2 && usize::MAX - key != agent)
}

/// The constraints on `agent` from node `id` up to the root (nothing at `ROOT`).
pub(crate) fn constraints_on<N: TreeNode>(
    tree: &[N],
    mut id: u32,
    agent: usize,
) -> impl Iterator<Item = Constraint> + '_ {
    std::iter::from_fn(move || {
        while id != ROOT {
            let node = &tree[id as usize];
            id = node.parent();
            if let Some((a, c)) = node.constraint() {
                if covers(a, agent) {
                    return Some(c);
                }
            }
        }
        None
    })
}

/// Where each of the `k` agents' paths of node `id` lives, in agent order: the nearest node
/// on the way to the root that replans it.
pub(crate) fn path_locs<N: TreeNode>(tree: &[N], mut id: u32, k: usize) -> Vec<PathLoc> {
    let mut out: Vec<Option<PathLoc>> = vec![None; k];
    let mut missing = k;
    while id != ROOT && missing > 0 {
        let node = &tree[id as usize];
        for (slot, agent) in node.replanned().enumerate() {
            if out[agent].is_none() {
                out[agent] = Some((id, slot));
                missing -= 1;
            }
        }
        id = node.parent();
    }
    out.into_iter().map(|l| l.expect("the root replans every agent")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    struct R {
        agent: usize,
    }

    struct N {
        parent: u32,
        constraint: Option<(usize, Constraint)>,
        paths: Vec<R>,
    }

    tree_node!(N);

    #[test]
    fn walks_find_the_nearest_paths_and_every_constraint_on_the_way() {
        let c = |v| Constraint::Vertex { v, t: 1 };
        // 0 (root, agents 0 1 2) <- 1 (c on 1, replans 1) <- 2 (c on 0, replans 0) <- 3 (c on 1).
        let tree = vec![
            N { parent: ROOT, constraint: None, paths: vec![R { agent: 0 }, R { agent: 1 }, R { agent: 2 }] },
            N { parent: 0, constraint: Some((1, c(10))), paths: vec![R { agent: 1 }] },
            N { parent: 1, constraint: Some((0, c(20))), paths: vec![R { agent: 0 }] },
            N { parent: 2, constraint: Some((1, c(30))), paths: vec![R { agent: 1 }] },
        ];
        assert_eq!(path_locs(&tree, 3, 3), vec![(2, 0), (3, 0), (0, 2)]);
        assert_eq!(path_locs(&tree, 0, 3), vec![(0, 0), (0, 1), (0, 2)]);
        assert_eq!(constraints_on(&tree, 3, 1).collect::<Vec<_>>(), vec![c(30), c(10)]);
        assert_eq!(constraints_on(&tree, 2, 1).collect::<Vec<_>>(), vec![c(10)]);
        assert_eq!(constraints_on(&tree, 3, 2).count(), 0);
        assert_eq!(constraints_on(&tree, ROOT, 0).count(), 0);
        // A constraint on everyone but agent 1 (node 4): agents 0 and 2 get it, 1 does not.
        let mut tree = tree;
        tree.push(N { parent: 3, constraint: Some((all_but(1), c(40))), paths: vec![R { agent: 0 }] });
        assert_eq!(constraints_on(&tree, 4, 0).collect::<Vec<_>>(), vec![c(40), c(20)]);
        assert_eq!(constraints_on(&tree, 4, 1).collect::<Vec<_>>(), vec![c(30), c(10)]);
        assert_eq!(constraints_on(&tree, 4, 2).collect::<Vec<_>>(), vec![c(40)]);
    }
}

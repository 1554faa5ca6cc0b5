//! LaCAM's node store: the high-level nodes (one per configuration met, with its parent, its
//! cost so far, its neighbours in the configuration graph, the agents' PIBT priorities and the
//! queue of its low-level constraint nodes) and a hash index from configuration to node. The
//! configurations live in one flat array; the store counts the bytes it holds so that the search
//! can stop adding nodes at a memory budget.

use crate::hashing::FxHashMap;
use ozomapf_core::VertexId;
use std::collections::VecDeque;

/// A node's id in the store.
pub type NodeId = u32;
pub const NO_NODE: NodeId = u32::MAX;

/// A low-level node: the agents (`who`, in the high-level node's order) fixed to vertices
/// (`at`) in the successor configuration.
#[derive(Clone, Debug, Default)]
pub struct Low {
    pub who: Vec<u32>,
    pub at: Vec<VertexId>,
}

#[derive(Debug)]
pub struct Node {
    pub parent: NodeId,
    /// Cost from the start configuration (LaCAM's edge cost: agents not resting on their goal).
    pub g: u64,
    /// Sum of the agents' distances to their goals.
    pub h: u64,
    pub neighbours: Vec<NodeId>,
    pub priorities: Box<[f32]>,
    /// Agents by decreasing priority: PIBT's order and the low-level search's.
    pub order: Box<[u32]>,
    pub low: VecDeque<Low>,
    next_same_hash: NodeId,
}

impl Node {
    pub fn f(&self) -> u64 {
        self.g + self.h
    }
}

#[derive(Debug, Default)]
pub struct Store {
    agents: usize,
    configs: Vec<VertexId>,
    nodes: Vec<Node>,
    index: FxHashMap<u64, NodeId>,
    bytes: usize,
}

/// The bytes of a low-level node with `depth` constraints.
fn low_bytes(depth: usize) -> usize {
    depth * 8 + std::mem::size_of::<Low>()
}

fn hash(c: &[VertexId]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for &v in c {
        h = (h.rotate_left(5) ^ v as u64).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    h
}

impl Store {
    pub fn new(agents: usize) -> Store {
        Store { agents, ..Store::default() }
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Heap bytes held, roughly (configurations, priorities, orders, neighbours, low-level nodes).
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    pub fn config(&self, id: NodeId) -> &[VertexId] {
        let a = id as usize * self.agents;
        &self.configs[a..a + self.agents]
    }

    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id as usize]
    }

    pub fn node_mut(&mut self, id: NodeId) -> &mut Node {
        &mut self.nodes[id as usize]
    }

    /// The node of configuration `c`, if there is one.
    pub fn find(&self, c: &[VertexId]) -> Option<NodeId> {
        let mut id = *self.index.get(&hash(c))?;
        while id != NO_NODE {
            if self.config(id) == c {
                return Some(id);
            }
            id = self.nodes[id as usize].next_same_hash;
        }
        None
    }

    /// Adds the node of configuration `c` (not in the store yet), a child of `parent`, with
    /// these PIBT priorities; links parent and child as neighbours.
    pub fn add(&mut self, c: &[VertexId], parent: NodeId, g: u64, h: u64, priorities: Box<[f32]>) -> NodeId {
        debug_assert!(self.find(c).is_none());
        let id = self.nodes.len() as NodeId;
        let mut order: Box<[u32]> = (0..self.agents as u32).collect();
        // Stable: equal priorities keep agent order.
        order.sort_by(|&a, &b| priorities[b as usize].total_cmp(&priorities[a as usize]));
        let slot = self.index.entry(hash(c)).or_insert(NO_NODE);
        let next_same_hash = *slot;
        *slot = id;
        self.configs.extend_from_slice(c);
        let mut low = VecDeque::new();
        low.push_back(Low::default());
        self.nodes.push(Node { parent, g, h, neighbours: Vec::new(), priorities, order, low, next_same_hash });
        if parent != NO_NODE {
            self.link(parent, id);
        }
        self.bytes += self.agents * 12 + std::mem::size_of::<Node>() + 16 + low_bytes(0);
        id
    }

    /// Records `a` and `b` as neighbours in the configuration graph (both ways).
    pub fn link(&mut self, a: NodeId, b: NodeId) {
        for (x, y) in [(a, b), (b, a)] {
            let n = &mut self.nodes[x as usize].neighbours;
            if !n.contains(&y) {
                n.push(y);
                self.bytes += 4;
            }
        }
    }

    /// Takes the next low-level node of `id` and queues its children (the next agent in order
    /// fixed to each vertex of `choices`). `None` when the node has no low-level nodes left.
    pub fn next_low(&mut self, id: NodeId, choices: impl FnOnce(u32) -> Vec<VertexId>) -> Option<Low> {
        let node = &mut self.nodes[id as usize];
        let low = node.low.pop_front()?;
        self.bytes -= low_bytes(low.who.len());
        if low.who.len() < self.agents {
            let i = node.order[low.who.len()];
            for u in choices(i) {
                let mut child = low.clone();
                child.who.push(i);
                child.at.push(u);
                self.bytes += low_bytes(child.who.len());
                node.low.push_back(child);
            }
        }
        Some(low)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn configurations_are_found_again_and_nodes_are_linked() {
        let mut s = Store::new(3);
        let a = s.add(&[0, 1, 2], NO_NODE, 0, 5, vec![0.0, 2.0, 1.0].into());
        let b = s.add(&[1, 0, 2], a, 2, 3, vec![1.0, 3.0, 0.0].into());
        assert_eq!(s.find(&[0, 1, 2]), Some(a));
        assert_eq!(s.find(&[1, 0, 2]), Some(b));
        assert_eq!(s.find(&[2, 1, 0]), None);
        assert_eq!(s.node(b).order.as_ref(), &[1, 0, 2]);
        assert_eq!(s.node(a).neighbours, vec![b]);
        assert_eq!(s.node(b).neighbours, vec![a]);
        let before = s.bytes();
        let root = s.next_low(a, |i| vec![i, 7]).expect("the root's first low-level node");
        assert!(root.who.is_empty());
        let first = s.next_low(a, |_| vec![]).expect("a child");
        assert_eq!((first.who, first.at), (vec![1], vec![1]));
        assert!(s.bytes() > before);
    }
}

//! The low levels' table of visited search nodes: a map from a node's key (its state and time)
//! to the index of the best node found for it, emptied in O(1) between searches.
//!
//! Open addressing with linear probing over a power-of-two table, each slot stamped with the
//! search that wrote it (a slot of another search is empty), so a search costs memory and time
//! in proportion to the nodes it generates, not to states x time: a dense `t * states + s`
//! table made ten agents on a 10,000-tile map cost milliseconds of zeroing pages per solve.
//! std's `HashMap::clear` is O(capacity), which is what the stamps avoid: most searches in a
//! constraint tree are small, but the table keeps the capacity of the largest.

/// One slot: valid for the search whose stamp it carries.
#[derive(Copy, Clone, Default)]
struct Slot {
    key: u64,
    value: u32,
    stamp: u32,
}

/// Node key -> node index, for one search at a time.
#[derive(Default)]
pub struct VisitedMap {
    slots: Vec<Slot>,
    /// Entries of the current search.
    len: usize,
    /// The current search's stamp (slots of others are empty; 0 is never current).
    stamp: u32,
}

const MIN_SLOTS: usize = 1 << 8;

/// Where [`VisitedMap::entry`] found or would put a key.
#[derive(Copy, Clone, Debug)]
pub struct Entry {
    slot: usize,
    key: u64,
}

#[inline]
fn home(key: u64, mask: usize) -> usize {
    // Fibonacci hashing: the high bits of key * 2^64 / phi.
    (key.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 32) as usize & mask
}

impl VisitedMap {
    /// Empties the map for a new search.
    pub fn clear(&mut self) {
        if self.slots.is_empty() {
            self.slots = vec![Slot::default(); MIN_SLOTS];
        }
        self.len = 0;
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.slots.iter_mut().for_each(|s| s.stamp = 0);
            self.stamp = 1;
        }
    }

    /// The value stored for `key` in this search.
    #[inline]
    pub fn get(&self, key: u64) -> Option<u32> {
        let mask = self.slots.len() - 1;
        let mut i = home(key, mask);
        loop {
            let s = &self.slots[i];
            if s.stamp != self.stamp {
                return None;
            }
            if s.key == key {
                return Some(s.value);
            }
            i = (i + 1) & mask;
        }
    }

    /// Stores `value` for `key` (in place of the value stored before, if any).
    #[inline]
    pub fn insert(&mut self, key: u64, value: u32) {
        if 2 * (self.len + 1) > self.slots.len() {
            self.grow();
        }
        let mask = self.slots.len() - 1;
        let mut i = home(key, mask);
        loop {
            let s = &mut self.slots[i];
            if s.stamp != self.stamp {
                *s = Slot { key, value, stamp: self.stamp };
                self.len += 1;
                return;
            }
            if s.key == key {
                s.value = value;
                return;
            }
            i = (i + 1) & mask;
        }
    }

    /// The value stored for `key`, and a handle to store a value for it with
    /// [`VisitedMap::set`] (one probe for a look-up followed by an insert).
    #[inline]
    pub fn entry(&mut self, key: u64) -> (Option<u32>, Entry) {
        if 2 * (self.len + 1) > self.slots.len() {
            self.grow();
        }
        let mask = self.slots.len() - 1;
        let mut i = home(key, mask);
        loop {
            let s = &self.slots[i];
            if s.stamp != self.stamp {
                return (None, Entry { slot: i, key });
            }
            if s.key == key {
                return (Some(s.value), Entry { slot: i, key });
            }
            i = (i + 1) & mask;
        }
    }

    /// Stores `value` for the entry's key (no other key may have been stored since the entry
    /// was taken).
    #[inline]
    pub fn set(&mut self, e: Entry, value: u32) {
        let s = &mut self.slots[e.slot];
        if s.stamp != self.stamp {
            self.len += 1;
        }
        *s = Slot { key: e.key, value, stamp: self.stamp };
    }

    /// Doubles the table, keeping this search's entries.
    fn grow(&mut self) {
        let size = (2 * self.slots.len()).max(MIN_SLOTS);
        let old = std::mem::replace(&mut self.slots, vec![Slot::default(); size]);
        let (stamp, mask) = (self.stamp, self.slots.len() - 1);
        for s in old.into_iter().filter(|s| s.stamp == stamp) {
            let mut i = home(s.key, mask);
            while self.slots[i].stamp == stamp {
                i = (i + 1) & mask;
            }
            self.slots[i] = s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::Rng;
    use proptest::test_runner::{RngAlgorithm, TestRng};
    use std::collections::HashMap;

    #[test]
    fn behaves_as_a_map_that_is_emptied_between_searches() {
        let mut source = TestRng::deterministic_rng(RngAlgorithm::ChaCha);
        let mut rng = |n: u64| source.next_u64() % n;
        let mut map = VisitedMap::default();
        for search in 0..50 {
            map.clear();
            let mut want: HashMap<u64, u32> = HashMap::new();
            // Small and large searches, dense and sparse keys (the table grows and is reused).
            let (n, range) = if search % 5 == 0 { (5000, 1 << 40) } else { (rng(300), 2000) };
            for _ in 0..n {
                let (k, v) = (rng(range), rng(1 << 30) as u32);
                if rng(3) == 0 {
                    map.insert(k, v);
                    want.insert(k, v);
                } else if rng(2) == 0 {
                    let (got, e) = map.entry(k);
                    assert_eq!(got, want.get(&k).copied(), "search {search}, key {k}");
                    map.set(e, v);
                    want.insert(k, v);
                } else {
                    assert_eq!(map.get(k), want.get(&k).copied(), "search {search}, key {k}");
                }
            }
            for (&k, &v) in &want {
                assert_eq!(map.get(k), Some(v));
            }
        }
    }

    #[test]
    fn the_stamp_wrapping_empties_every_slot() {
        let mut map = VisitedMap::default();
        map.clear();
        map.insert(7, 1);
        map.stamp = u32::MAX; // as after 2^32 - 1 searches, with a slot of that search
        map.insert(8, 2);
        map.clear();
        assert_eq!((map.get(7), map.get(8)), (None, None));
        map.insert(7, 3);
        assert_eq!(map.get(7), Some(3));
    }
}

//! Storage of the conflict-avoidance table: the paths' stays per vertex, in one of two forms
//! chosen for cost.
//!
//! - Sparse: per vertex, the list of stays there (linked through one pool, so adding a path
//!   allocates nothing once the pool has grown). Memory and set-up in proportion to the paths,
//!   so a solve with a few agents on a large map costs microseconds, not the milliseconds of
//!   zeroing a vertices x time table; a look-up scans the few stays at one vertex.
//! - Dense: counts indexed by `t * num_vertices + v`, one load per look-up. Worth its set-up once
//!   a solve has shown it is long (many paths added: thousands of low-level searches look up
//!   the table), and only while vertices x time stays within a memory budget.
//!
//! A table starts sparse and turns dense by itself ([`Cells::add`] counts the paths); both forms
//! answer every question identically (the table's tests check both against the definition).

use ozomapf_core::VertexId;

pub(super) const NONE: u32 = u32::MAX;

/// Paths added, sparse, before a table turns dense.
const DENSE_AFTER_PATHS: u32 = 256;
/// Largest dense table, in vertices x time steps (8 bytes each).
const DENSE_MAX_CELLS: usize = 1 << 22;

/// One stay of one path at one vertex: the path is at the vertex at the times `from_t..until_t`
/// (empty for a path's arrival at its end, which the table's rest covers), having moved in at
/// `from_t` from vertex `came_from` (`NONE`: it started there).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(super) struct Stay {
    pub from_t: u32,
    pub until_t: u32,
    pub came_from: u32,
}

/// Which other agents moved into a vertex at a time: whether any did, and where from if exactly
/// one did (`NONE` otherwise).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Arrivals {
    pub(super) any: bool,
    pub(super) from: u32,
}

impl Arrivals {
    const NO_ONE: Arrivals = Arrivals { any: false, from: NONE };
}

/// Counts per `t * n + v`, for the times `0..layers`.
#[derive(Clone, Debug, Default)]
struct Dense {
    layers: usize,
    /// Agents at v at t (in a stay).
    at: Vec<u16>,
    /// Agents that moved into v at t, and the XOR of 1 + the vertices they came from (exact when
    /// one did), so that a stay can be taken out again.
    entered: Vec<u16>,
    from_xor: Vec<u32>,
}

/// Per vertex, a list of stays linked through one pool.
#[derive(Clone, Debug, Default)]
struct Sparse {
    /// v -> the pool index of its first stay (`NONE`: none).
    head: Vec<u32>,
    /// Stays with the index of the next one at their vertex (or in the free list).
    pool: Vec<(Stay, u32)>,
    /// The first free pool entry (`NONE`: none).
    free: u32,
}

#[derive(Clone, Debug)]
enum Form {
    Sparse(Sparse),
    Dense(Dense),
}

impl Sparse {
    fn new(n: usize) -> Sparse {
        Sparse { head: vec![NONE; n], pool: Vec::new(), free: NONE }
    }

    fn clear(&mut self) {
        self.head.iter_mut().for_each(|h| *h = NONE);
        self.pool.clear();
        self.free = NONE;
    }

    fn push(&mut self, v: VertexId, stay: Stay) {
        let next = self.head[v as usize];
        let i = if self.free != NONE {
            let i = self.free;
            self.free = self.pool[i as usize].1;
            self.pool[i as usize] = (stay, next);
            i
        } else {
            self.pool.push((stay, next));
            self.pool.len() as u32 - 1
        };
        self.head[v as usize] = i;
    }

    fn remove(&mut self, v: VertexId, stay: Stay) {
        let (mut prev, mut i) = (NONE, self.head[v as usize]);
        while self.pool[i as usize].0 != stay {
            (prev, i) = (i, self.pool[i as usize].1);
            assert!(i != NONE, "remove: the path is in the table");
        }
        let next = self.pool[i as usize].1;
        if prev == NONE {
            self.head[v as usize] = next;
        } else {
            self.pool[prev as usize].1 = next;
        }
        self.pool[i as usize].1 = self.free;
        self.free = i;
    }

    /// The stays at `v`.
    #[inline]
    fn at(&self, v: VertexId) -> impl Iterator<Item = &Stay> + '_ {
        let mut i = self.head[v as usize];
        std::iter::from_fn(move || {
            (i != NONE).then(|| {
                let (s, next) = &self.pool[i as usize];
                i = *next;
                s
            })
        })
    }

    fn all(&self) -> impl Iterator<Item = (VertexId, &Stay)> + '_ {
        (0..self.head.len() as VertexId).flat_map(move |v| self.at(v).map(move |s| (v, s)))
    }
}

/// The stays of the paths in a table over `n` vertices.
#[derive(Clone, Debug)]
pub(super) struct Cells {
    n: usize,
    form: Form,
    /// Paths added since the table was emptied, and how many turn it dense.
    added: u32,
    dense_after: u32,
}

impl Default for Cells {
    fn default() -> Cells {
        Cells::new(0)
    }
}

impl Cells {
    pub fn new(n: usize) -> Cells {
        Cells { n, form: Form::Sparse(Sparse::new(n)), added: 0, dense_after: DENSE_AFTER_PATHS }
    }

    pub fn num_vertices(&self) -> usize {
        self.n
    }

    /// Empties the table (sparse again, keeping the lists' memory).
    pub fn clear(&mut self) {
        match &mut self.form {
            Form::Sparse(sparse) => sparse.clear(),
            Form::Dense(_) => self.form = Form::Sparse(Sparse::new(self.n)),
        }
        self.added = 0;
    }

    /// Adds the stays of one path (`(vertex, stay)`), `len` steps long (times `0..len`).
    pub fn add(&mut self, stays: impl Iterator<Item = (VertexId, Stay)>, len: usize) {
        self.added += 1;
        if self.added == self.dense_after {
            self.densify(len);
        }
        let n = self.n;
        match &mut self.form {
            Form::Sparse(sparse) => stays.for_each(|(v, s)| sparse.push(v, s)),
            Form::Dense(d) => {
                d.ensure_layers(n, len);
                for (v, s) in stays {
                    d.change(n, v, s, true);
                }
            }
        }
    }

    /// Takes out the stays of a path added before.
    pub fn remove(&mut self, stays: impl Iterator<Item = (VertexId, Stay)>) {
        let n = self.n;
        match &mut self.form {
            Form::Sparse(sparse) => stays.for_each(|(v, s)| sparse.remove(v, s)),
            Form::Dense(d) => stays.for_each(|(v, s)| d.change(n, v, s, false)),
        }
    }

    /// Turns the table dense if vertices x time fits the budget (`len`: the longest path yet).
    fn densify(&mut self, len: usize) {
        let Form::Sparse(sparse) = &self.form else { return };
        let longest = sparse.all().map(|(_, s)| s.until_t.max(s.from_t + 1) as usize).max().unwrap_or(0);
        let layers = longest.max(len);
        if self.n.saturating_mul(layers) > DENSE_MAX_CELLS {
            return;
        }
        let mut d = Dense::default();
        d.ensure_layers(self.n, layers);
        for (v, &s) in sparse.all() {
            d.change(self.n, v, s, true);
        }
        self.form = Form::Dense(d);
    }

    /// Agents in a stay at `v` at times `t - 1` and `t` (`t >= 1`).
    #[inline]
    pub fn counts_at(&self, v: VertexId, t: u32) -> (u32, u32) {
        match &self.form {
            Form::Sparse(sparse) => {
                let (mut before, mut now) = (0, 0);
                for s in sparse.at(v) {
                    before += (s.from_t < t && t - 1 < s.until_t) as u32;
                    now += (s.from_t <= t && t < s.until_t) as u32;
                }
                (before, now)
            }
            Form::Dense(d) => {
                let count = |t: usize| if t < d.layers { d.at[t * self.n + v as usize] as u32 } else { 0 };
                (count(t as usize - 1), count(t as usize))
            }
        }
    }

    /// Who moved into `u` at `t`.
    #[inline]
    pub fn arrivals(&self, u: VertexId, t: u32) -> Arrivals {
        match &self.form {
            Form::Sparse(sparse) => {
                let mut found = Arrivals::NO_ONE;
                for s in sparse.at(u) {
                    if s.from_t == t && s.came_from != NONE {
                        if found.any {
                            return Arrivals { any: true, from: NONE };
                        }
                        found = Arrivals { any: true, from: s.came_from };
                    }
                }
                found
            }
            Form::Dense(d) => {
                let t = t as usize;
                if t >= d.layers {
                    return Arrivals::NO_ONE;
                }
                let i = t * self.n + u as usize;
                match d.entered[i] {
                    0 => Arrivals::NO_ONE,
                    1 => Arrivals { any: true, from: d.from_xor[i] - 1 },
                    _ => Arrivals { any: true, from: NONE },
                }
            }
        }
    }

    /// Whether the table is dense (for tests).
    #[cfg(test)]
    pub fn is_dense(&self) -> bool {
        matches!(self.form, Form::Dense(_))
    }

    /// Turns the table dense at the `k`-th path added from now on (for tests).
    #[cfg(test)]
    pub fn set_dense_after(&mut self, k: u32) {
        self.dense_after = self.added + k;
    }
}

impl Dense {
    fn ensure_layers(&mut self, n: usize, layers: usize) {
        if self.layers < layers {
            self.at.resize(layers * n, 0);
            self.entered.resize(layers * n, 0);
            self.from_xor.resize(layers * n, 0);
            self.layers = layers;
        }
    }

    /// Adds (`add`) or takes out one stay at `v`.
    fn change(&mut self, n: usize, v: VertexId, s: Stay, add: bool) {
        let v = v as usize;
        for t in s.from_t as usize..s.until_t as usize {
            let c = &mut self.at[t * n + v];
            *c = if add { *c + 1 } else { *c - 1 };
        }
        if s.came_from != NONE {
            let i = s.from_t as usize * n + v;
            self.entered[i] = if add { self.entered[i] + 1 } else { self.entered[i] - 1 };
            self.from_xor[i] ^= s.came_from + 1;
        }
    }
}

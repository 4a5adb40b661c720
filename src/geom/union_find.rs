//! Union–find with union by rank and path halving (lecture section 51.3,
//! the charts' connected components). Oracle: the tests below, against a
//! breadth-first search of the same graph.

/// Disjoint sets over 0..n.
#[derive(Debug, Clone)]
pub struct UnionFind {
    parent: Vec<usize>,
    rank: Vec<u8>,
}

impl UnionFind {
    pub fn new(n: usize) -> UnionFind {
        UnionFind { parent: (0..n).collect(), rank: vec![0; n] }
    }

    /// The root of x's set.
    pub fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }

    /// Join the sets of a and b (the lower-ranked root hangs under the
    /// other); whether they were apart.
    pub fn union(&mut self, a: usize, b: usize) -> bool {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            return false;
        }
        let (low, high) = if self.rank[ra] < self.rank[rb] { (ra, rb) } else { (rb, ra) };
        self.parent[low] = high;
        if self.rank[low] == self.rank[high] {
            self.rank[high] += 1;
        }
        true
    }

    /// Each element's component, numbered 0.. in order of first appearance.
    pub fn components(&mut self) -> Vec<usize> {
        let mut number = vec![usize::MAX; self.parent.len()];
        let mut next = 0;
        (0..self.parent.len())
            .map(|x| {
                let root = self.find(x);
                if number[root] == usize::MAX {
                    number[root] = next;
                    next += 1;
                }
                number[root]
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_match_a_breadth_first_search() {
        let mut random = crate::test_random::Lcg(99);
        let mut next = |n: usize| random.below(n as u64) as usize;
        for _ in 0..50 {
            let n = 60;
            let edges: Vec<(usize, usize)> = (0..40).map(|_| (next(n), next(n))).collect();
            let mut uf = UnionFind::new(n);
            for &(a, b) in &edges {
                uf.union(a, b);
            }
            let components = uf.components();
            // Breadth-first search labels.
            let mut label = vec![usize::MAX; n];
            let mut count = 0;
            for start in 0..n {
                if label[start] != usize::MAX {
                    continue;
                }
                let mut queue = vec![start];
                label[start] = count;
                while let Some(x) = queue.pop() {
                    for &(a, b) in &edges {
                        for (p, q) in [(a, b), (b, a)] {
                            if p == x && label[q] == usize::MAX {
                                label[q] = count;
                                queue.push(q);
                            }
                        }
                    }
                }
                count += 1;
            }
            assert_eq!(components, label);
        }
    }
}

//! The half-edge view of a polygon mesh (lecture section 33) that the
//! subdivision steps walk: for each face its loop of half-edges, each
//! half-edge's twin (none on the boundary), undirected edge numbers, and
//! each vertex's fan of outgoing half-edges in counter-clockwise order.
//!
//! Building it checks the lecture's conditions for an irregular mesh
//! (section 28): distinct vertices per face, every edge on one or two
//! consistently oriented faces, two faces sharing at most one edge, one fan
//! per vertex, interior vertices of valence at least 3.
//!
//! Oracle: the subdivision tests (`super::tests`), which refuse each kind
//! of bad mesh by name and walk the fans of closed and open meshes.

use super::{PolyMesh, SubdivisionError};
use std::collections::HashMap;

/// No twin: a boundary half-edge.
pub(super) const NONE: u32 = u32::MAX;

pub(super) struct Topology {
    /// Face f owns the half-edges start[f]..start[f + 1], in loop order.
    start: Vec<u32>,
    /// The vertex each half-edge leaves.
    pub origin: Vec<u32>,
    /// The face each half-edge belongs to.
    pub face: Vec<u32>,
    /// The opposite half-edge, or NONE.
    pub twin: Vec<u32>,
    /// Each half-edge's undirected edge (twins share one).
    pub edge: Vec<u32>,
    pub edge_count: usize,
    /// Per vertex, the first half-edge of its fan: the outgoing boundary
    /// half-edge where the vertex is on the boundary.
    first_out: Vec<u32>,
}

impl Topology {
    pub fn new(mesh: &PolyMesh) -> Result<Topology, SubdivisionError> {
        let at = |v: u32| mesh.positions[v as usize];
        let mut start = vec![0u32];
        let (mut origin, mut face) = (Vec::new(), Vec::new());
        for (f, corners) in mesh.faces.iter().enumerate() {
            let mut sorted = corners.clone();
            sorted.sort_unstable();
            sorted.dedup();
            if corners.len() < 3 || sorted.len() != corners.len() {
                return Err(SubdivisionError::DegenerateFace {
                    face: f,
                    corners: corners.len(),
                    distinct: sorted.len(),
                });
            }
            origin.extend_from_slice(corners);
            face.extend(std::iter::repeat_n(f as u32, corners.len()));
            start.push(origin.len() as u32);
        }
        let mut topology = Topology {
            start,
            origin,
            face,
            twin: Vec::new(),
            edge: Vec::new(),
            edge_count: 0,
            first_out: vec![NONE; mesh.positions.len()],
        };
        let n = topology.origin.len() as u32;
        let mut directed: HashMap<(u32, u32), u32> = HashMap::with_capacity(n as usize);
        for h in 0..n {
            let (a, b) = (topology.origin[h as usize], topology.target(h));
            if directed.insert((a, b), h).is_some() {
                return Err(SubdivisionError::NonManifoldEdge { from: at(a), to: at(b) });
            }
        }
        topology.twin = (0..n)
            .map(|h| directed.get(&(topology.target(h), topology.origin[h as usize])).copied().unwrap_or(NONE))
            .collect();
        topology.edge = vec![NONE; n as usize];
        let mut shared: HashMap<(u32, u32), u32> = HashMap::new();
        for h in 0..n {
            let t = topology.twin[h as usize];
            if t == NONE || h < t {
                topology.edge[h as usize] = topology.edge_count as u32;
                if t != NONE {
                    topology.edge[t as usize] = topology.edge_count as u32;
                    let (fa, fb) = (topology.face[h as usize], topology.face[t as usize]);
                    let count = shared.entry((fa.min(fb), fa.max(fb))).or_default();
                    *count += 1;
                    if *count > 1 {
                        return Err(SubdivisionError::SharedEdges { faces: (fa.min(fb), fa.max(fb)) });
                    }
                }
                topology.edge_count += 1;
            }
        }
        let mut outgoing = vec![0usize; mesh.positions.len()];
        for h in 0..n {
            let v = topology.origin[h as usize] as usize;
            outgoing[v] += 1;
            if topology.first_out[v] == NONE || topology.twin[h as usize] == NONE {
                topology.first_out[v] = h;
            }
        }
        for (v, &count) in outgoing.iter().enumerate() {
            let fan = topology.fan(v as u32);
            if fan.len() != count {
                return Err(SubdivisionError::NonManifoldVertex { at: at(v as u32) });
            }
            if !topology.on_boundary(v as u32) && fan.len() < 3 {
                return Err(SubdivisionError::LowValence { at: at(v as u32), valence: fan.len() });
            }
        }
        Ok(topology)
    }

    pub fn half_edge_count(&self) -> usize {
        self.origin.len()
    }

    /// The half-edges of face `f`, in loop order.
    pub fn face_half_edges(&self, f: usize) -> std::ops::Range<u32> {
        self.start[f]..self.start[f + 1]
    }

    pub fn next(&self, h: u32) -> u32 {
        let f = self.face[h as usize] as usize;
        if h + 1 == self.start[f + 1] {
            self.start[f]
        } else {
            h + 1
        }
    }

    pub fn prev(&self, h: u32) -> u32 {
        let f = self.face[h as usize] as usize;
        if h == self.start[f] {
            self.start[f + 1] - 1
        } else {
            h - 1
        }
    }

    pub fn target(&self, h: u32) -> u32 {
        self.origin[self.next(h) as usize]
    }

    pub fn is_boundary(&self, h: u32) -> bool {
        self.twin[h as usize] == NONE
    }

    /// Whether `v` has an outgoing boundary half-edge.
    pub fn on_boundary(&self, v: u32) -> bool {
        let h = self.first_out[v as usize];
        h != NONE && self.is_boundary(h)
    }

    /// The half-edges leaving `v`, turning counter-clockwise (seen from the
    /// front) through twin(prev(h)); on the boundary, from the outgoing
    /// boundary half-edge to the one whose predecessor is the incoming one.
    pub fn fan(&self, v: u32) -> Vec<u32> {
        let first = self.first_out[v as usize];
        let mut fan = Vec::new();
        if first == NONE {
            return fan;
        }
        let mut h = first;
        loop {
            fan.push(h);
            let t = self.twin[self.prev(h) as usize];
            if t == NONE || t == first || fan.len() > self.origin.len() {
                return fan;
            }
            h = t;
        }
    }
}

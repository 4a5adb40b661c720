fn main() {
    for d in [4, 10] {
        let m = umbra::scene::teapot::teapot(d, 1.0);
        let h = umbra::scene::halfedge::HalfEdgeMesh::from_triangles(&m.positions, 1e-5);
        println!("density {d}: faces {} open {} nonmanifold {} degenerate {}", h.face_count(), h.open_edges.len(), h.non_manifold_edges.len(), h.degenerate_triangles);
        for e in h.open_edges.iter().take(5) { println!("  open {:?} -> {:?}", e.from, e.to); }
    }
    for (name, s) in [("sphere", umbra::scene::primitives::sphere(1.0, 32)), ("box", umbra::scene::primitives::cuboid(glam::Vec3::ONE))] {
        let h = umbra::scene::halfedge::HalfEdgeMesh::from_triangles(&s.positions, 1e-5);
        println!("{name}: closed {} degenerate {}", h.is_closed_manifold(), h.degenerate_triangles);
    }
}

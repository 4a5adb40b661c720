use glam::{DVec3, Vec3};
fn main() {
    let text = std::fs::read_to_string("/tmp/coarse.toml").unwrap();
    let (scene, _) = umbra::scene::file::parse("coarse.toml", &text).unwrap();
    let ball = scene.objects.iter().find(|o| o.name == "ball").unwrap();
    let world: Vec<Vec3> = ball.world_positions().collect();
    let l = Vec3::new(1.0, 0.3, 0.2).normalize();
    for p in
        [DVec3::new(0.0046, 0.2034, 0.2687), DVec3::new(0.0692, 0.1939, 0.2621), DVec3::new(0.0430, 0.0946, 0.1935)]
    {
        // nearest triangle plane containing p
        let mut best = (f64::MAX, 0usize, 0.0f32);
        for (i, t) in world.chunks(3).enumerate() {
            let n = (t[1] - t[0]).cross(t[2] - t[0]);
            if n.length() < 1e-9 {
                continue;
            }
            let n = n.normalize();
            let d = (p.as_vec3() - t[0]).dot(n).abs() as f64;
            // inside test (barycentric in plane)
            let q = p.as_vec3() - n * (p.as_vec3() - t[0]).dot(n);
            let inside = [0, 1, 2].iter().all(|&k| (t[(k + 1) % 3] - t[k]).cross(q - t[k]).dot(n) >= -1e-6);
            if inside && d < best.0 {
                best = (d, i, n.dot(l));
            }
        }
        let occ = umbra::reference::shadow::occluders(&scene);
        let lit = umbra::reference::shadow::lit(&occ, &scene.lights[0], p, scene.camera.position.as_dvec3());
        println!("p {p:.4}: triangle {} (plane distance {:.2e}) n.l {:.4}; oracle lit {lit}", best.1, best.0, best.2);
    }
}

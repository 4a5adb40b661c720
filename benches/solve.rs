//! The radiosity solve's step on lavapipe (lecture section 51.6;
//! `radiosity/solve.rs`, `radiosity/packets.rs`): the Cornell box at the
//! bake's defaults (5118 elements, m = 1316, 2.7M entries of G), one step
//! (A L and G x) for each way of reading G (`solve::Kernel`), against a
//! copy of the bytes it reads measured in the same run: the CSR's columns
//! and values (8 bytes an entry) and the packets as stored (6 bytes an
//! entry, rows padded to fours). Rounds alternate the kernels (the machine
//! is shared and noisy); each figure is the median over ROUNDS rounds of
//! the mean over STEPS steps. Each kernel's L_K is checked against the
//! CSR's (the same sums up to f32 rounding in another order).
//!
//! Run: `cargo bench --bench solve` (under a minute on two cores).

mod common;

use common::median;
use umbra::radiosity::bake::BakeOptions;
use umbra::radiosity::matrix::Matrix;
use umbra::radiosity::packets::Packets;
use umbra::radiosity::solve::{averaging_rows, Kernel, Solver};
use umbra::radiosity::{atlas, coverage, emission, form_factors::FormFactors, macroelements};
use umbra::scene::Scene;
use umbra::vk::{Context, ContextOptions};

const ROUNDS: usize = 5;
const STEPS: usize = 8;

fn main() {
    let ctx = Context::new(&ContextOptions::from_env()).expect("a Vulkan device");
    let scene = Scene::builtin("cornell").unwrap();
    let options = BakeOptions::default();
    let atlas = atlas::build(&scene, options.texel).expect("atlas");
    let mut elements = coverage::elements_on_gpu(&ctx, &scene, &atlas).expect("elements");
    macroelements::on_gpu(&ctx, &atlas, &mut elements, options.macro_size).expect("macroelements");
    let form_factors = FormFactors::new(&ctx, &atlas, &elements, options.hemicube()).expect("form factors");
    let (mut g, _) = form_factors.matrix(options.block, Matrix::page_entries(&ctx), &mut |_| {}).expect("G");
    g.packets = Some(Packets::new(&ctx, &g).expect("packets"));
    let le = emission::emission_on_gpu(&ctx, &scene, &atlas, &elements, options.shadowed).expect("L_e");
    let c: Vec<glam::DVec3> = elements.elements.iter().map(|e| e.reflectance).collect();
    let a = averaging_rows(&elements);
    let kernels = [
        ("CSR (before)", Kernel::Csr),
        ("packets, x uniform", Kernel::Packets { subgroup: false, x_image: false }),
        ("packets, x image", Kernel::Packets { subgroup: false, x_image: true }),
        ("packets, 8 lanes a row, x uniform", Kernel::Packets { subgroup: true, x_image: false }),
        ("packets, 8 lanes a row, x image", Kernel::Packets { subgroup: true, x_image: true }),
    ];
    let solvers: Vec<Solver> = kernels.iter().map(|k| Solver::with_kernel(&ctx, k.1).expect("solver")).collect();
    let packets = g.packets.as_ref().expect("packed");
    let (mut steps, mut csr_copy, mut packet_copy) = (vec![Vec::new(); kernels.len()], Vec::new(), Vec::new());
    let mut worst = vec![0.0f64; kernels.len()];
    for _ in 0..ROUNDS {
        csr_copy.push(g.copy_ms(&ctx).expect("copy"));
        packet_copy.push(packets.copy_ms(&ctx).expect("copy"));
        let mut csr_l = Vec::new();
        for (k, solver) in solvers.iter().enumerate() {
            let s = solver.solve(&ctx, (&g, &a), (&le, &c), STEPS, None).expect("solve");
            steps[k].push(s.step_ms);
            if k == 0 {
                csr_l = s.radiance.clone();
            }
            let rel = |x: glam::DVec3, y: glam::DVec3| (x - y).abs().max_element() / y.abs().max_element().max(1e-6);
            worst[k] = s.radiance.iter().zip(&csr_l).map(|(x, y)| rel(*x, *y)).fold(worst[k], f64::max);
        }
    }
    let (csr_copy, packet_copy) = (median(csr_copy), median(packet_copy));
    println!(
        "radiosity solve step on {}, Cornell box: n = {}, m = {}, {} entries of G, median of {ROUNDS} rounds of {STEPS} steps, GPU ms",
        ctx.info.name,
        g.rows(),
        a.rows(),
        g.nonzeros()
    );
    println!(
        "copy of the CSR's columns and values: {csr_copy:.2} ms; copy of the packets as stored: {packet_copy:.2} ms"
    );
    println!(
        "{:<36} {:>9} {:>12} {:>14} {:>11} {:>12}",
        "kernel", "step ms", "/ CSR copy", "/ packet copy", "/ before", "L_K vs CSR"
    );
    let before = median(steps[0].clone());
    for (((label, asked), solver), (s, w)) in kernels.iter().zip(&solvers).zip(steps.into_iter().zip(worst)) {
        let s = median(s);
        // Where subgroups are not 8 lanes, packets run an invocation a row.
        let label = match solver.kernel() == *asked {
            true => label.to_string(),
            false => format!("{label} (ran as {:?})", solver.kernel()),
        };
        println!(
            "{label:<36} {s:>9.2} {:>12.2} {:>14.2} {:>11.2} {w:>12.1e}",
            s / csr_copy,
            s / packet_copy,
            s / before
        );
    }
}

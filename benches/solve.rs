//! The radiosity solve's step on lavapipe (lecture section 51.6;
//! `radiosity/solve.rs`, `radiosity/packets.rs`, `radiosity/blocks.rs`):
//! the Cornell box at the bake's defaults (5118 elements, m = 1316, 2.7M
//! entries of G), one step (A L and G x) for each way of reading G
//! (`solve::Kernel`), against a copy of the bytes it reads measured in the
//! same run: the CSR's columns and values (8 bytes an entry), the packets
//! as stored (6 bytes an entry, rows padded to fours) and the row blocks
//! as stored (4.5 bytes a slot, `Blocks::fill` of the slots holding an
//! entry). Rounds alternate the kernels (the machine is shared and noisy),
//! and each kernel's step is measured right after the copies it is
//! compared with: each ratio is the median over ROUNDS rounds of that
//! round's ratio, a step being the mean over STEPS steps. Each kernel's L_K is checked against the CSR's (the same sums up
//! to f32 rounding in another order).
//!
//! Run: `cargo bench --bench solve` (under a minute on two cores).

mod common;

use common::median;
use umbra::radiosity::bake::BakeOptions;
use umbra::radiosity::blocks::{Blocks, MIN_FILL};
use umbra::radiosity::matrix::Matrix;
use umbra::radiosity::packets::Packets;
use umbra::radiosity::solve::{averaging_rows, Kernel, Solver};
use umbra::radiosity::{atlas, coverage, emission, form_factors::FormFactors, macroelements};
use umbra::scene::Scene;
use umbra::vk::{Context, ContextOptions};

const ROUNDS: usize = 9;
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
    let packed = std::time::Instant::now();
    g.packets = Some(Packets::new(&ctx, &g).expect("packets"));
    let packed = packed.elapsed().as_secs_f64() * 1e3;
    // Blocks whatever their fill, where the device runs them.
    let built = std::time::Instant::now();
    if Blocks::supported(&ctx) {
        g.blocks = Some(Blocks::in_pages_of(&ctx, &g, u64::MAX).expect("blocks"));
    }
    let built = built.elapsed().as_secs_f64() * 1e3;
    let le = emission::emission_on_gpu(&ctx, &scene, &atlas, &elements, options.shadowed).expect("L_e");
    let c: Vec<glam::DVec3> = elements.elements.iter().map(|e| e.reflectance).collect();
    let a = averaging_rows(&elements);
    let kernels = [
        ("CSR (before)", Kernel::Csr),
        ("packets, an invocation a row", Kernel::Packets { subgroup: false }),
        ("packets, 8 lanes a row", Kernel::Packets { subgroup: true }),
        ("row blocks, 8 lanes a block", Kernel::Blocks),
    ];
    let solvers: Vec<Solver> = kernels.iter().map(|k| Solver::with_kernel(&ctx, k.1).expect("solver")).collect();
    let (packets, blocks) = (g.packets.as_ref().expect("packed"), g.blocks.as_ref());
    // Per kernel and round: its step, and the ratios to the copies and to
    // the CSR's step measured beside it in the same round.
    let mut rounds: Vec<Vec<[f64; 4]>> = vec![Vec::new(); kernels.len()];
    let (mut csr_copies, mut packet_copies, mut block_copies) = (Vec::new(), Vec::new(), Vec::new());
    let mut worst = vec![0.0f64; kernels.len()];
    for _ in 0..ROUNDS {
        let mut csr = (0.0, Vec::new());
        for (k, solver) in solvers.iter().enumerate() {
            let csr_copy = g.copy_ms(&ctx).expect("copy");
            let own_copy = match solver.kernel() {
                Kernel::Csr => csr_copy,
                Kernel::Packets { .. } => packets.copy_ms(&ctx).expect("copy"),
                Kernel::Blocks => blocks.expect("run only where built").copy_ms(&ctx).expect("copy"),
            };
            csr_copies.push(csr_copy);
            match solver.kernel() {
                Kernel::Csr => {}
                Kernel::Packets { .. } => packet_copies.push(own_copy),
                Kernel::Blocks => block_copies.push(own_copy),
            }
            let s = solver.solve(&ctx, (&g, &a), (&le, &c), STEPS, None).expect("solve");
            if k == 0 {
                csr = (s.step_ms, s.radiance.clone());
            }
            rounds[k].push([s.step_ms, s.step_ms / csr_copy, s.step_ms / own_copy, s.step_ms / csr.0]);
            let rel = |x: glam::DVec3, y: glam::DVec3| (x - y).abs().max_element() / y.abs().max_element().max(1e-6);
            worst[k] = s.radiance.iter().zip(&csr.1).map(|(x, y)| rel(*x, *y)).fold(worst[k], f64::max);
        }
    }
    let copy = |v: Vec<f64>| if v.is_empty() { f64::NAN } else { median(v) };
    let (csr_copy, packet_copy, block_copy) = (copy(csr_copies), copy(packet_copies), copy(block_copies));
    println!(
        "radiosity solve step on {}, Cornell box: n = {}, m = {}, {} entries of G, medians of {ROUNDS} rounds of {STEPS} steps, GPU ms",
        ctx.info.name,
        g.rows(),
        a.rows(),
        g.nonzeros()
    );
    println!(
        "row blocks: {:.1}% of their slots hold an entry (the bake reads them from {:.0}%); built in {built:.0} ms (packets in {packed:.0} ms)",
        100.0 * blocks.map_or(0.0, |b| b.fill(g.nonzeros())),
        100.0 * MIN_FILL
    );
    println!(
        "copy of the CSR's columns and values: {csr_copy:.2} ms; of the packets as stored: {packet_copy:.2} ms; of the row blocks as stored: {block_copy:.2} ms"
    );
    println!(
        "{:<30} {:>9} {:>12} {:>17} {:>11} {:>12}",
        "kernel", "step ms", "/ CSR copy", "/ its own copy", "/ before", "L_K vs CSR"
    );
    for (((label, asked), solver), (r, w)) in kernels.iter().zip(&solvers).zip(rounds.into_iter().zip(worst)) {
        let m: [f64; 4] = std::array::from_fn(|k| median(r.iter().map(|x| x[k]).collect()));
        // Where the device cannot run a kernel its solver runs another.
        let label = match solver.kernel() == *asked {
            true => label.to_string(),
            false => format!("{label} (ran as {:?})", solver.kernel()),
        };
        println!("{label:<30} {:>9.2} {:>12.2} {:>17.2} {:>11.2} {w:>12.1e}", m[0], m[1], m[2], m[3]);
    }
}

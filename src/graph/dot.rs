//! The compiled graph as Graphviz DOT: passes (boxes, in execution order;
//! culled ones dashed), resources (ellipses; imported ones doubled; the
//! memory slot of aliased transients), and edges labelled with the access
//! kind and the barrier placed before that access.

use super::compile::{Barrier, Compiled};
use super::{PassDecl, ResourceDecl};
use std::fmt::Write;

fn short<T: std::fmt::Debug>(flags: T) -> String {
    let s = format!("{flags:?}").replace(" | ", "|");
    if s.is_empty() {
        "NONE".into()
    } else {
        s
    }
}

fn escape(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}

fn barrier_label(b: &Barrier) -> String {
    let mut s = format!("\\nbarrier {} -> {}", short(b.src_stage), short(b.dst_stage));
    if b.old_layout != b.new_layout {
        write!(s, "\\n{} -> {}", short(b.old_layout), short(b.new_layout)).unwrap();
    }
    if b.aliased {
        s.push_str("\\n(aliased memory)");
    }
    s
}

pub fn to_dot(resources: &[ResourceDecl], passes: &[PassDecl], compiled: &Compiled) -> String {
    let mut out = String::from("digraph frame {\n  rankdir=LR;\n  node [fontname=\"monospace\", fontsize=10];\n  edge [fontname=\"monospace\", fontsize=8];\n");
    for (pos, &p) in compiled.order.iter().enumerate() {
        writeln!(out, "  p{p} [shape=box, style=bold, label=\"{}. {}\"];", pos + 1, escape(&passes[p].name)).unwrap();
    }
    for &p in &compiled.culled {
        writeln!(out, "  p{p} [shape=box, style=dashed, color=gray, label=\"{} (culled)\"];", escape(&passes[p].name))
            .unwrap();
    }
    for (i, r) in resources.iter().enumerate() {
        let mut label = escape(&r.name);
        if let Some(s) = compiled.slot_of[i] {
            write!(label, "\\nslot {s}").unwrap();
        }
        let peripheries = if r.imported.is_some() { 2 } else { 1 };
        writeln!(out, "  r{i} [shape=ellipse, peripheries={peripheries}, label=\"{label}\"];").unwrap();
    }
    for (p, pass) in passes.iter().enumerate() {
        let pos = compiled.order.iter().position(|&q| q == p);
        for &(r, access) in &pass.accesses {
            let mut label = format!("{access:?}");
            if let Some(b) = pos.and_then(|pos| compiled.barriers[pos].iter().find(|b| b.resource == r)) {
                label.push_str(&barrier_label(b));
            }
            let (from, to) = if access.info().writes {
                (format!("p{p}"), format!("r{}", r.0))
            } else {
                (format!("r{}", r.0), format!("p{p}"))
            };
            let style = if pos.is_none() { ", style=dashed, color=gray" } else { "" };
            writeln!(out, "  {from} -> {to} [label=\"{label}\"{style}];").unwrap();
        }
    }
    if !compiled.final_barriers.is_empty() {
        out.push_str("  end [shape=plaintext, label=\"end of frame\"];\n");
    }
    for b in &compiled.final_barriers {
        writeln!(out, "  r{} -> end [label=\"final{}\"];", b.resource.0, barrier_label(b)).unwrap();
    }
    out.push_str("}\n");
    out
}

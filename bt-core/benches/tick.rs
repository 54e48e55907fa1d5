//! Tick cost of the paper's tree and of a 1,000-node tree, with and without observers.
//!
//! `cargo bench -p bt-core --bench tick`

#[path = "../tests/paper/mod.rs"]
mod paper;

use bt_core::{JsonLinesRecorder, Node, Status, TickTrace, Tree};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

/// 1 + 10 + 990 nodes; every node is ticked on every tick and the root runs.
fn thousand_node_tree() -> Tree<u64> {
    let branches = (0..10)
        .map(|b| {
            let mut leaves: Vec<Node<u64>> = (0..98)
                .map(|i| Node::condition(format!("c{b}_{i}"), |x: &u64| *x < u64::MAX))
                .collect();
            leaves.push(Node::action_fn(format!("a{b}"), move |x: &mut u64| {
                *x += 1;
                if b == 9 {
                    Status::Running
                } else {
                    Status::Success
                }
            }));
            Node::reactive_sequence(format!("s{b}"), leaves)
        })
        .collect();
    Tree::new(Node::reactive_sequence("root", branches)).expect("builds")
}

fn bench(c: &mut Criterion) {
    let mut tree = paper::built();
    let mut ctx = paper::PaperCtx::pushing();
    assert_eq!(tree.tick(&mut ctx), Status::Running);
    c.bench_function("paper_tree_tick_pushing", |b| {
        b.iter(|| black_box(tree.tick(black_box(&mut ctx))))
    });

    let mut trace = TickTrace::default();
    c.bench_function("paper_tree_tick_with_trace", |b| {
        b.iter(|| {
            trace.clear();
            black_box(tree.tick_with(black_box(&mut ctx), &mut trace))
        })
    });

    let mut recorder = JsonLinesRecorder::new(std::io::sink());
    c.bench_function("paper_tree_tick_with_json_recorder", |b| {
        b.iter(|| black_box(tree.tick_with(black_box(&mut ctx), &mut recorder)))
    });

    // Contact lost and regained every tick: halts and restarts on every tick.
    let mut flip = false;
    c.bench_function("paper_tree_tick_switching_branches", |b| {
        b.iter(|| {
            flip = !flip;
            ctx.contact = flip;
            black_box(tree.tick(black_box(&mut ctx)))
        })
    });

    // With a Groot2 publisher serving it and no client connected (`--features groot2`).
    #[cfg(feature = "groot2")]
    {
        ctx.contact = true;
        let publisher =
            bt_core::groot2::Groot2Publisher::bind(&tree, ("127.0.0.1", 0)).expect("binds");
        c.bench_function("paper_tree_tick_groot2_no_client", |b| {
            b.iter(|| {
                let s = tree.tick(black_box(&mut ctx));
                publisher.update(&tree);
                black_box(s)
            })
        });
    }

    // The same tree exported to BT.CPP XML and loaded back: BT.CPP's semantics, every
    // composite a `ControlNode`.
    let xml = paper::built().to_btcpp_xml("ManipulationTask");
    let mut loaded = paper::registry().load_tree(&xml).expect("loads");
    let mut ctx = paper::PaperCtx::pushing();
    assert_eq!(loaded.tick(&mut ctx), Status::Running);
    c.bench_function("paper_tree_tick_pushing_btcpp_xml", |b| {
        b.iter(|| black_box(loaded.tick(black_box(&mut ctx))))
    });

    let mut big = thousand_node_tree();
    let mut x = 0u64;
    assert_eq!(big.len(), 1001);
    c.bench_function("thousand_node_tree_tick", |b| {
        b.iter(|| black_box(big.tick(black_box(&mut x))))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

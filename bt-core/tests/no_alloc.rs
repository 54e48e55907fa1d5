//! A tick of a built tree with no observer allocates nothing: proven with a counting
//! global allocator (this test binary holds only this test, so nothing else allocates).

mod common;
mod paper;

use bt_core::{Status, Tree, VirtualClock};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::time::Duration;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards every call unchanged to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

#[test]
fn ticks_allocate_nothing() {
    // The counter sees this thread's allocations.
    let probe = allocations();
    let v: Vec<u64> = Vec::with_capacity(4);
    assert!(
        allocations() > probe && v.capacity() >= 4,
        "the counter counts"
    );

    paper_tree_ticks_allocate_nothing("built in Rust", paper::built());
    #[cfg(feature = "xml")]
    {
        let xml = paper::built().to_btcpp_xml("ManipulationTask");
        let loaded = paper::registry().load_tree(&xml).expect("loads");
        paper_tree_ticks_allocate_nothing("loaded from XML", loaded);
    }

    // Random trees of every node type, Timeouts on a virtual clock.
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    for _ in 0..200 {
        let spec = proptest::strategy::ValueTree::current(
            &proptest::strategy::Strategy::new_tree(&common::spec_strategy(), &mut runner)
                .expect("strategy"),
        );
        let tree = Tree::new(common::build(&spec, &mut 0)).expect("builds");
        scripted_ticks_allocate_nothing(&format!("{spec:?}"), tree);
    }
    // And trees of every BT.CPP and Nav2 node, loaded from XML.
    #[cfg(feature = "xml")]
    for _ in 0..200 {
        let spec = proptest::strategy::ValueTree::current(
            &proptest::strategy::Strategy::new_tree(&common::xml_strategy(), &mut runner)
                .expect("strategy"),
        );
        let tree = common::xml_registry(&spec)
            .load_tree(&spec.to_xml())
            .expect("loads");
        scripted_ticks_allocate_nothing(&spec.to_xml(), tree);
    }
}

/// The paper's tree through every branch: pushing, contact lost, repositioning,
/// replanning, at target, and halts.
fn paper_tree_ticks_allocate_nothing(how: &str, mut tree: Tree<paper::PaperCtx>) {
    let mut ctx = paper::PaperCtx::pushing();
    let before = allocations();
    for i in 0..10_000u32 {
        ctx.contact = i % 7 != 0;
        ctx.far = i % 3 == 0;
        ctx.feasible = i % 11 != 0;
        ctx.plan = if i % 2 == 0 {
            Status::Running
        } else {
            Status::Success
        };
        ctx.align = if i % 5 == 0 {
            Status::Success
        } else {
            Status::Running
        };
        ctx.move_in = if i % 4 == 0 {
            Status::Success
        } else {
            Status::Running
        };
        ctx.at_target = i % 101 == 100;
        tree.tick(&mut ctx);
        if i % 97 == 0 {
            tree.halt(&mut ctx);
        }
    }
    assert_eq!(
        allocations() - before,
        0,
        "ticks of the paper tree {how} allocated"
    );
}

fn scripted_ticks_allocate_nothing(what: &str, tree: Tree<common::Ctx>) {
    let clock = VirtualClock::new();
    let mut tree = tree.with_clock(clock.clone());
    let mut ctx = common::Ctx::default();
    let before = allocations();
    for t in 0..50 {
        ctx.tick = t;
        clock.advance(Duration::from_millis(100));
        tree.tick(&mut ctx);
        if t == 25 {
            tree.halt(&mut ctx);
        }
    }
    assert_eq!(allocations() - before, 0, "ticks of {what} allocated");
}

//! Ticks the paper's tree (built in Rust, or exported to BT.CPP XML and loaded back) a
//! given number of times, for instruction counts that do not depend on machine load:
//!
//! ```sh
//! cargo build --release -p bt-core --example tick_instructions
//! valgrind --tool=callgrind --callgrind-out-file=/tmp/rust.cg \
//!     target/release/examples/tick_instructions rust 100000
//! valgrind --tool=callgrind --callgrind-out-file=/tmp/xml.cg \
//!     target/release/examples/tick_instructions xml 100000
//! callgrind_annotate --inclusive=yes /tmp/xml.cg | grep ticks
//! ```
//!
//! The ticks run inside `ticks`, so its inclusive count divided by the number of ticks
//! is the cost of one tick (the pushing tick of `benches/tick.rs`).

#[path = "../tests/paper/mod.rs"]
mod paper;

use bt_core::{Status, Tree};
use std::hint::black_box;

#[inline(never)]
fn ticks(tree: &mut Tree<paper::PaperCtx>, n: u64) {
    let mut ctx = paper::PaperCtx::pushing();
    for _ in 0..n {
        black_box(tree.tick(black_box(&mut ctx)));
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (which, n) = match args.as_slice() {
        [which, n] => (which.as_str(), n.parse::<u64>()),
        _ => {
            eprintln!("usage: tick_instructions rust|xml TICKS");
            std::process::exit(2);
        }
    };
    let Ok(n) = n else {
        eprintln!("TICKS must be a count");
        std::process::exit(2);
    };
    let mut tree = match which {
        "rust" => paper::built(),
        "xml" => {
            let xml = paper::built().to_btcpp_xml("ManipulationTask");
            match paper::registry().load_tree(&xml) {
                Ok(tree) => tree,
                Err(e) => {
                    eprintln!("{e}");
                    std::process::exit(1);
                }
            }
        }
        other => {
            eprintln!("unknown tree '{other}': rust or xml");
            std::process::exit(2);
        }
    };
    assert_eq!(tree.tick(&mut paper::PaperCtx::pushing()), Status::Running);
    ticks(&mut tree, n);
    println!("{which}: {n} ticks");
}

//! The crate's error type.

use std::time::Duration;

/// Everything that can go wrong when building, importing or running a tree.
///
/// One enum for the crate, so callers match one type; new variants may be added.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A Parallel's success or failure threshold can never be reached.
    #[error("parallel '{node}': {which} threshold {threshold} is impossible with {children} children (it must be 1..={children})")]
    ParallelThreshold {
        /// The Parallel's name.
        node: String,
        /// `"success"` or `"failure"`.
        which: &'static str,
        /// The threshold asked for.
        threshold: usize,
        /// How many children the Parallel has.
        children: usize,
    },
    /// A counting decorator (Repeat, Retry) was given a count of zero.
    #[error("decorator '{node}': {decorator} needs a count of at least 1")]
    ZeroCount {
        /// The decorator's name.
        node: String,
        /// Which decorator.
        decorator: &'static str,
    },
    /// The tree has more nodes than an id can address.
    #[error("tree has {0} nodes, more than the engine addresses")]
    TooManyNodes(usize),
    /// A tick period or a timeout that is zero.
    #[error("period must be positive, got {0:?}")]
    NonPositivePeriod(Duration),
    /// The XML text is not well-formed XML.
    #[error("malformed XML at {line}:{column}: {message}")]
    MalformedXml {
        /// 1-based line.
        line: u32,
        /// 1-based column.
        column: u32,
        /// What the XML parser said.
        message: String,
    },
    /// The XML is well-formed but not a BehaviorTree.CPP v4 document we can load.
    #[error("invalid tree XML at {line}:{column}: {message}")]
    InvalidXml {
        /// 1-based line.
        line: u32,
        /// 1-based column.
        column: u32,
        /// What is wrong.
        message: String,
    },
    /// A node in the XML is neither built in nor registered.
    #[error("unknown node '{id}' at {line}:{column}: register it in the Registry")]
    UnknownNode {
        /// The node's ID (tag name or `ID` attribute).
        id: String,
        /// 1-based line.
        line: u32,
        /// 1-based column.
        column: u32,
    },
    /// A node in the XML has the wrong number of children.
    #[error("node '{id}' at {line}:{column} has {found} children, expected {expected}")]
    ChildCount {
        /// The node's ID.
        id: String,
        /// What the node needs, e.g. `"exactly 1"`.
        expected: &'static str,
        /// How many it has.
        found: usize,
        /// 1-based line.
        line: u32,
        /// 1-based column.
        column: u32,
    },
    /// An attribute is missing or its value cannot be used.
    #[error("node '{id}' at {line}:{column}: attribute '{attribute}' {problem}")]
    BadAttribute {
        /// The node's ID.
        id: String,
        /// The attribute.
        attribute: String,
        /// What is wrong with it.
        problem: String,
        /// 1-based line.
        line: u32,
        /// 1-based column.
        column: u32,
    },
    /// A [`ControlNode`](crate::ControlNode) was given a number of children it does not
    /// accept.
    #[error("node '{node}' has {found} children, it accepts {expected}")]
    Arity {
        /// The node's name.
        node: String,
        /// The range it accepts, e.g. `"1..=1"`.
        expected: String,
        /// How many it was given.
        found: usize,
    },
    /// The live monitor could not start (a port taken, an address that does not resolve).
    #[error("monitor: {0}")]
    Monitor(String),
    /// A BehaviorTree.CPP node whose semantics this engine does not reproduce.
    #[error("node '{id}' at {line}:{column} is not supported: {reason}")]
    UnsupportedNode {
        /// The node's ID.
        id: String,
        /// Why, and what to use instead.
        reason: &'static str,
        /// 1-based line.
        line: u32,
        /// 1-based column.
        column: u32,
    },
}

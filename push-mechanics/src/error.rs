//! The crate's error type.

/// What was wrong with an input to push-mechanics.
///
/// One enum for the crate; new variants may be added.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A number that must be finite was NaN or infinite.
    #[error("{what} must be finite, got {value}")]
    NotFinite {
        /// Which quantity.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A quantity that must be positive was zero or negative.
    #[error("{what} must be positive, got {value}")]
    NotPositive {
        /// Which quantity.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A quantity that must not be negative was negative.
    #[error("{what} must not be negative, got {value}")]
    Negative {
        /// Which quantity.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A polygon with fewer than three vertices.
    #[error("a polygon needs at least 3 vertices, got {0}")]
    TooFewVertices(usize),
    /// A polygon that is not strictly convex (or whose vertices are not in order).
    #[error("polygon is not strictly convex at vertex {vertex}")]
    NotConvex {
        /// The first offending vertex.
        vertex: usize,
    },
    /// A polygon with (near) zero area or a (near) zero-length side.
    #[error("polygon is degenerate: {0}")]
    Degenerate(&'static str),
    /// A side index that the object does not have.
    #[error("side {side} does not exist: the object has {sides} sides")]
    NoSuchSide {
        /// The index asked for.
        side: usize,
        /// How many sides there are.
        sides: usize,
    },
    /// The object's side is wider than the bumper, so full-side contact is impossible.
    #[error("side {side} is {length} m long, wider than the {bumper} m bumper")]
    SideWiderThanBumper {
        /// The side.
        side: usize,
        /// Its length.
        length: f64,
        /// The bumper width.
        bumper: f64,
    },
    /// A contact whose side would overhang the bumper: off its centre by more than half
    /// the room the side leaves on it.
    #[error(
        "side {side} placed {lateral} m off the bumper's centre overhangs it (room: ±{room} m)"
    )]
    LateralOffBumper {
        /// The side.
        side: usize,
        /// The lateral placement asked (m).
        lateral: f64,
        /// The largest placement either way (m).
        room: f64,
    },
    /// A reference trajectory with no samples.
    #[error("reference trajectory is empty")]
    EmptyReference,
    /// Reference times that do not strictly increase.
    #[error("reference time does not increase at sample {index}")]
    TimeNotIncreasing {
        /// The first offending sample.
        index: usize,
    },
    /// A value beyond the largest this crate accepts for it.
    #[error("{what} must be at most {max} in magnitude, got {value}")]
    TooLarge {
        /// Which quantity.
        what: &'static str,
        /// The value.
        value: f64,
        /// The largest accepted magnitude.
        max: f64,
    },
    /// A lower bound above its upper bound.
    #[error("{what}: lower bound {low} above upper bound {high}")]
    EmptyRange {
        /// Which quantity.
        what: &'static str,
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// A file a user named that was not read ([`read_user_file`](crate::read_user_file)).
    #[error("{}: {problem}", path.display())]
    File {
        /// The path as given.
        path: std::path::PathBuf,
        /// Why.
        problem: crate::FileProblem,
    },
    /// The object would overlap the robot or an obstacle.
    #[error("the object would overlap {0}")]
    Overlap(&'static str),
}

pub(crate) fn finite(what: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NotFinite { what, value })
    }
}

pub(crate) fn at_most(what: &'static str, value: f64, max: f64) -> Result<f64, Error> {
    finite(what, value)?;
    if value.abs() <= max {
        Ok(value)
    } else {
        Err(Error::TooLarge { what, value, max })
    }
}

pub(crate) fn positive(what: &'static str, value: f64) -> Result<f64, Error> {
    finite(what, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::NotPositive { what, value })
    }
}

pub(crate) fn non_negative(what: &'static str, value: f64) -> Result<f64, Error> {
    finite(what, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::Negative { what, value })
    }
}

//! Occupancy grids (PGM images or plain 2-D arrays) turned into convex obstacles.

use crate::{CollisionWorld, Error, MapError};
use push_mechanics::ConvexPolygon;

/// Most obstacles [`OccupancyGrid::to_world`] creates; a grid that needs more (a noisy or
/// checkerboard image) is refused with [`Error::TooLarge`] instead of filling memory.
pub const MAX_GRID_OBSTACLES: usize = 50_000;

/// A grid of occupied cells: `resolution` metres per cell, the cell `(0, 0)` of the
/// *bottom* row at `origin` (world frame), as a ROS map's origin.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    resolution: f64,
    origin: (f64, f64),
    /// Row-major from the bottom row up.
    occupied: Vec<bool>,
}

impl OccupancyGrid {
    /// From rows given top row first (as an image is stored), `true` = occupied.
    pub fn from_rows(
        rows: &[Vec<bool>],
        resolution: f64,
        origin: (f64, f64),
    ) -> Result<Self, Error> {
        let height = rows.len();
        let width = rows.first().map_or(0, Vec::len);
        if rows.iter().any(|r| r.len() != width) {
            return Err(grid_error("rows have different lengths"));
        }
        let occupied = rows.iter().rev().flat_map(|r| r.iter().copied()).collect();
        Self::from_cells(width, height, resolution, origin, occupied)
    }

    /// From a PGM image (`P2` text or `P5` binary, 8-bit): a pixel darker than
    /// `occupied_below` (0–255) is occupied, as ROS map_server reads a map with
    /// `negate: 0` (occupied when `(255 − v)/255 > occupied_thresh`). For a map_server
    /// YAML, see [`OccupancyGrid::from_ros_yaml`].
    pub fn from_pgm(
        bytes: &[u8],
        resolution: f64,
        origin: (f64, f64),
        occupied_below: u8,
    ) -> Result<Self, Error> {
        let (width, height, pixels) = read_pgm(bytes)?;
        let mut occupied = vec![false; width * height];
        for (row, line) in pixels.chunks(width).enumerate() {
            let y = height - 1 - row;
            for (x, &v) in line.iter().enumerate() {
                occupied[y * width + x] = v < occupied_below;
            }
        }
        Self::from_cells(width, height, resolution, origin, occupied)
    }

    /// From cells in rows from the bottom up (`occupied[y * width + x]`).
    pub(crate) fn from_cells(
        width: usize,
        height: usize,
        resolution: f64,
        origin: (f64, f64),
        occupied: Vec<bool>,
    ) -> Result<Self, Error> {
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(grid_error(format!(
                "resolution must be positive, got {resolution}"
            )));
        }
        if !(origin.0.is_finite() && origin.1.is_finite()) {
            return Err(grid_error("origin must be finite"));
        }
        if width == 0 || height == 0 || occupied.len() != width.saturating_mul(height) {
            return Err(grid_error("the grid is empty or its cells do not fill it"));
        }
        Ok(OccupancyGrid {
            width,
            height,
            resolution,
            origin,
            occupied,
        })
    }

    /// Size in cells (width, height).
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// `true` if cell (column `x`, row `y` from the bottom) is occupied (outside: false).
    pub fn is_occupied(&self, x: usize, y: usize) -> bool {
        x < self.width && y < self.height && self.occupied[y * self.width + x]
    }

    /// The grid as a [`CollisionWorld`] bounded by the grid's extent: occupied cells merged
    /// into rectangles (runs along rows, then equal runs stacked over rows). Fails with
    /// [`Error::TooLarge`] past [`MAX_GRID_OBSTACLES`] rectangles.
    pub fn to_world(&self) -> Result<CollisionWorld, Error> {
        let (r, (ox, oy)) = (self.resolution, self.origin);
        let mut world = CollisionWorld::new(
            ox,
            oy,
            ox + self.width as f64 * r,
            oy + self.height as f64 * r,
        )?;
        // Open rectangles: (x0, x1) run → first row.
        let mut open: Vec<(usize, usize, usize)> = Vec::new();
        let close = |x0: usize,
                     x1: usize,
                     y0: usize,
                     y1: usize,
                     world: &mut CollisionWorld,
                     count: &mut usize|
         -> Result<(), Error> {
            if *count >= MAX_GRID_OBSTACLES {
                return Err(Error::TooLarge {
                    what: "occupancy grid (obstacle rectangles)",
                    size: (*count + 1) as f64,
                    limit: MAX_GRID_OBSTACLES,
                });
            }
            let p = ConvexPolygon::rectangle(
                ox + x0 as f64 * r,
                oy + y0 as f64 * r,
                ox + x1 as f64 * r,
                oy + y1 as f64 * r,
            )?;
            *count += 1;
            world.add_obstacle(p)
        };
        let mut count = 0;
        for y in 0..=self.height {
            let mut runs = Vec::new();
            if y < self.height {
                let mut x = 0;
                while x < self.width {
                    if self.is_occupied(x, y) {
                        let start = x;
                        while x < self.width && self.is_occupied(x, y) {
                            x += 1;
                        }
                        runs.push((start, x));
                    } else {
                        x += 1;
                    }
                }
            }
            let mut still_open = Vec::new();
            for &(x0, x1, y0) in &open {
                if let Some(k) = runs.iter().position(|&run| run == (x0, x1)) {
                    runs.remove(k);
                    still_open.push((x0, x1, y0));
                } else {
                    close(x0, x1, y0, y, &mut world, &mut count)?;
                }
            }
            still_open.extend(runs.into_iter().map(|(x0, x1)| (x0, x1, y)));
            open = still_open;
        }
        Ok(world)
    }

    /// The authors' map: 60 × 50 cells at 0.05 m from (−0.75, −1.0), walls one cell thick
    /// and the two corridor blocks.
    pub fn authors_map() -> Self {
        let (w, h) = (60usize, 50usize);
        let mut rows = vec![vec![false; w]; h];
        for (row_from_top, row) in rows.iter_mut().enumerate() {
            let y = h - 1 - row_from_top;
            for (x, cell) in row.iter_mut().enumerate() {
                let wall = x == 0 || y == 0 || x == w - 1 || y == h - 1;
                // Blocks: x ∈ [0.25, 1.25] → columns 20..40; y < 0.25 → rows < 25, y ≥ 0.75 → rows ≥ 35.
                let block = (20..40).contains(&x) && !(25..35).contains(&y);
                *cell = wall || block;
            }
        }
        OccupancyGrid {
            width: w,
            height: h,
            resolution: 0.05,
            origin: (-0.75, -1.0),
            occupied: rows.iter().rev().flat_map(|r| r.iter().copied()).collect(),
        }
    }
}

/// Reads an 8-bit PGM (`P2` or `P5`): width, height and the pixels scaled to 0–255, top
/// row first.
pub(crate) fn read_pgm(bytes: &[u8]) -> Result<(usize, usize, Vec<u8>), Error> {
    let mut pos = 0;
    let token = |pos: &mut usize| -> Result<String, Error> {
        loop {
            while *pos < bytes.len() && bytes[*pos].is_ascii_whitespace() {
                *pos += 1;
            }
            if *pos < bytes.len() && bytes[*pos] == b'#' {
                while *pos < bytes.len() && bytes[*pos] != b'\n' {
                    *pos += 1;
                }
                continue;
            }
            break;
        }
        let start = *pos;
        while *pos < bytes.len() && !bytes[*pos].is_ascii_whitespace() {
            *pos += 1;
        }
        if start == *pos {
            return Err(pgm_error("PGM header ended early"));
        }
        Ok(String::from_utf8_lossy(&bytes[start..*pos]).into_owned())
    };
    let magic = token(&mut pos)?;
    let number = |s: String| {
        s.parse::<usize>()
            .map_err(|_| pgm_error(format!("PGM: '{s}' is not a number")))
    };
    let width = number(token(&mut pos)?)?;
    let height = number(token(&mut pos)?)?;
    let max = number(token(&mut pos)?)?;
    if width == 0 || height == 0 || width.saturating_mul(height) > 100_000_000 {
        return Err(pgm_error(format!("PGM size {width}×{height} is unusable")));
    }
    if max == 0 || max > 255 {
        return Err(pgm_error(format!("PGM maxval {max} is not 1..=255")));
    }
    let scale = |v: usize| (v * 255 / max) as u8;
    let mut pixels = Vec::with_capacity(width * height);
    match magic.as_str() {
        "P5" => {
            pos += 1; // the single whitespace after maxval
            let data = bytes
                .get(pos..pos + width * height)
                .ok_or_else(|| pgm_error("PGM pixel data is short"))?;
            if let Some(i) = data.iter().position(|&v| v as usize > max) {
                return Err(pgm_error(format!(
                    "PGM pixel {i} is {} above maxval {max}",
                    data[i]
                )));
            }
            pixels.extend(data.iter().map(|&v| scale(v as usize)));
        }
        "P2" => {
            for i in 0..width * height {
                let v = number(token(&mut pos)?)?;
                if v > max {
                    return Err(pgm_error(format!(
                        "PGM pixel {i} is {v} above maxval {max}"
                    )));
                }
                pixels.push(scale(v));
            }
        }
        other => return Err(pgm_error(format!("not an 8-bit PGM (magic '{other}')"))),
    }
    Ok((width, height, pixels))
}

fn grid_error(reason: impl Into<String>) -> Error {
    Error::Map(MapError::Grid(reason.into()))
}

fn pgm_error(reason: impl Into<String>) -> Error {
    Error::Map(MapError::Image {
        path: None,
        reason: reason.into(),
    })
}

//! ROS `map_server` maps: a YAML file of metadata and a PGM or PNG image, read as ROS 2's
//! nav2_map_server reads them.
//!
//! Per pixel, the luminance `v` (the mean of the colour channels) gives an occupancy
//! probability `p = (255 − v) / 255` (`negate: 0`) or `v / 255` (`negate: 1`). In `trinary`
//! and `scale` modes a cell is occupied when `p > occupied_thresh`, free when
//! `p < free_thresh`, and otherwise unknown (in `scale` mode, the cells nav2 would give an
//! intermediate cost). In `raw` mode the pixel value is the occupancy in percent (0–100;
//! above 100: unknown). A fully transparent PNG pixel is unknown. Unknown cells are
//! occupied unless [`MapOptions::unknown_is_occupied`] says otherwise: a pusher should not
//! plan through what the map has not seen.
//!
//! The YAML is read with a YAML parser (block or flow style, quoted or not, comments);
//! an unknown field or a malformed document is refused with the line it is on. The YAML
//! and the image are read as [`read_user_file`](push_mechanics::read_user_file) reads:
//! regular files only, within [`MAX_MAP_YAML_BYTES`] and
//! [`MAX_DATA_BYTES`](push_mechanics::MAX_DATA_BYTES), under [`MapOptions::root`] if set.
//!
//! ```
//! use push_planner::{MapOptions, OccupancyGrid};
//! let dir = std::env::temp_dir().join("push_planner_ros_map_doc");
//! std::fs::create_dir_all(&dir).unwrap();
//! // A 3 × 2 map: black (occupied) at the top left, white (free) elsewhere.
//! std::fs::write(dir.join("m.pgm"), b"P5 3 2 255\n\x00\xff\xff\xff\xff\xff").unwrap();
//! std::fs::write(dir.join("m.yaml"), "image: m.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\n\
//!     negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n").unwrap();
//! let grid = OccupancyGrid::from_ros_yaml(dir.join("m.yaml"), MapOptions::default()).unwrap();
//! assert_eq!(grid.size(), (3, 2));
//! assert!(grid.is_occupied(0, 1) && !grid.is_occupied(0, 0)); // row 1 is the top
//! let world = grid.to_world().unwrap();
//! assert_eq!(world.bounds(), [1.0, 2.0, 1.3, 2.2]);
//! ```

use crate::{Error, MapError, OccupancyGrid};
use std::path::{Path, PathBuf};

/// How pixel values become occupancy (`mode:` in the YAML).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapMode {
    /// Occupied, free or unknown by the two thresholds (the default).
    Trinary,
    /// As trinary, with the cells between the thresholds unknown.
    Scale,
    /// The pixel value is the occupancy in percent.
    Raw,
}

/// How to treat what the map leaves open, and where its files may be.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapOptions {
    /// Unknown cells count as occupied: `true`.
    pub unknown_is_occupied: bool,
    /// A folder the YAML and its image must resolve to a path under (none: anywhere).
    pub root: Option<PathBuf>,
}

impl Default for MapOptions {
    fn default() -> Self {
        MapOptions {
            unknown_is_occupied: true,
            root: None,
        }
    }
}

/// A map's metadata, as in its YAML file.
#[derive(Debug, Clone, PartialEq)]
pub struct RosMapMeta {
    /// The image, relative to the YAML file's folder (or absolute).
    pub image: PathBuf,
    /// Metres per cell.
    pub resolution: f64,
    /// World pose of the lower-left pixel's corner `[x, y, yaw]` (yaw must be 0).
    pub origin: [f64; 3],
    /// Dark means free instead of occupied.
    pub negate: bool,
    /// Probability above which a cell is occupied.
    pub occupied_thresh: f64,
    /// Probability below which a cell is free.
    pub free_thresh: f64,
    /// How pixels are read.
    pub mode: MapMode,
}

fn meta_error(file: &Path, line: Option<usize>, what: impl std::fmt::Display) -> Error {
    Error::Map(MapError::Metadata {
        path: file.display().to_string(),
        line,
        reason: what.to_string(),
    })
}

fn image_error(file: &Path, what: impl std::fmt::Display) -> Error {
    Error::Map(MapError::Image {
        path: Some(file.display().to_string()),
        reason: what.to_string(),
    })
}

/// A PGM error, with the image file it came from.
fn with_path(e: Error, file: &Path) -> Error {
    match e {
        Error::Map(MapError::Image { path: None, reason }) => Error::Map(MapError::Image {
            path: Some(file.display().to_string()),
            reason,
        }),
        other => other,
    }
}

fn io_error(file: &Path, e: push_mechanics::Error) -> Error {
    let reason = match e {
        push_mechanics::Error::File { problem, .. } => problem.to_string(),
        other => other.to_string(),
    };
    Error::Map(MapError::Io {
        path: file.display().to_string(),
        reason,
    })
}

/// The YAML as written: nav2's fields, any YAML style (block or flow, quoted or not).
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct MetaFile {
    image: String,
    resolution: f64,
    origin: Vec<f64>,
    #[serde(default)]
    negate: Flag,
    occupied_thresh: Option<f64>,
    free_thresh: Option<f64>,
    mode: Option<String>,
}

/// `negate:` as map_server writes it (0 or 1), or as a YAML boolean.
#[derive(serde::Deserialize, Default)]
#[serde(untagged)]
enum Flag {
    #[default]
    Unset,
    Bool(bool),
    Int(i64),
}

/// Largest map YAML read or parsed (bytes): 64 KiB, far above any map_server file.
pub const MAX_MAP_YAML_BYTES: u64 = 64 << 10;

impl RosMapMeta {
    /// Parses map_server YAML text (any YAML style); `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<Self, Error> {
        if text.len() as u64 > MAX_MAP_YAML_BYTES {
            return Err(meta_error(
                file,
                None,
                format!("longer than {MAX_MAP_YAML_BYTES} bytes"),
            ));
        }
        let raw: MetaFile = serde_saphyr::from_str(text).map_err(|e| {
            let line = e.location().map(|l| l.line() as usize);
            meta_error(file, line, e.without_snippet())
        })?;
        // The line a field is written on, for errors found after parsing.
        let line_of = |key: &str| {
            text.lines()
                .position(|l| {
                    l.split(['{', ',']).any(|part| {
                        let part = part.trim_start();
                        part.strip_prefix(key)
                            .is_some_and(|rest| rest.trim_start().starts_with(':'))
                    })
                })
                .map(|i| i + 1)
        };
        let image = PathBuf::from(&raw.image);
        if image.as_os_str().is_empty() {
            return Err(meta_error(file, line_of("image"), "field `image` is empty"));
        }
        let finite = |key: &str, v: f64| {
            if v.is_finite() {
                Ok(v)
            } else {
                Err(meta_error(
                    file,
                    line_of(key),
                    format!("field `{key}`: {v} is not a finite number"),
                ))
            }
        };
        let resolution = finite("resolution", raw.resolution)?;
        if !(resolution > 0.0 && resolution <= 100.0) {
            return Err(meta_error(
                file,
                line_of("resolution"),
                format!("field `resolution`: {resolution} is not in (0, 100] m"),
            ));
        }
        let origin: [f64; 3] = match raw.origin[..] {
            [x, y, yaw] if [x, y, yaw].iter().all(|v| v.is_finite()) => [x, y, yaw],
            _ => {
                return Err(meta_error(
                    file,
                    line_of("origin"),
                    "field `origin`: not three finite numbers [x, y, yaw]",
                ))
            }
        };
        if origin[2] != 0.0 {
            return Err(meta_error(
                file,
                line_of("origin"),
                format!(
                    "field `origin`: a rotated map (yaw {}) is not supported",
                    origin[2]
                ),
            ));
        }
        let negate = match raw.negate {
            Flag::Unset | Flag::Bool(false) | Flag::Int(0) => false,
            Flag::Bool(true) | Flag::Int(1) => true,
            Flag::Int(v) => {
                return Err(meta_error(
                    file,
                    line_of("negate"),
                    format!("field `negate`: `{v}` is not 0 or 1"),
                ))
            }
        };
        let occupied_thresh = finite("occupied_thresh", raw.occupied_thresh.unwrap_or(0.65))?;
        let free_thresh = finite("free_thresh", raw.free_thresh.unwrap_or(0.196))?;
        if !(0.0..=1.0).contains(&occupied_thresh)
            || !(0.0..=1.0).contains(&free_thresh)
            || free_thresh > occupied_thresh
        {
            return Err(meta_error(
                file,
                line_of("free_thresh"),
                format!("fields `free_thresh` {free_thresh} and `occupied_thresh` {occupied_thresh}: need 0 ≤ free ≤ occupied ≤ 1"),
            ));
        }
        let mode = match raw.mode.as_deref() {
            None | Some("trinary") => MapMode::Trinary,
            Some("scale") => MapMode::Scale,
            Some("raw") => MapMode::Raw,
            Some(v) => {
                return Err(meta_error(
                    file,
                    line_of("mode"),
                    format!("field `mode`: `{v}` is not trinary, scale or raw"),
                ))
            }
        };
        Ok(RosMapMeta {
            image,
            resolution,
            origin,
            negate,
            occupied_thresh,
            free_thresh,
            mode,
        })
    }

    /// Whether a pixel (luminance `v`, opacity `alpha`, both 0–255) is occupied.
    fn occupied(&self, v: u8, alpha: u8, options: &MapOptions) -> bool {
        if alpha == 0 {
            return options.unknown_is_occupied;
        }
        let known = match self.mode {
            MapMode::Raw => (v <= 100).then(|| f64::from(v) / 100.0 > self.occupied_thresh),
            MapMode::Trinary | MapMode::Scale => {
                let p = if self.negate {
                    f64::from(v) / 255.0
                } else {
                    (255.0 - f64::from(v)) / 255.0
                };
                if p > self.occupied_thresh {
                    Some(true)
                } else if p < self.free_thresh {
                    Some(false)
                } else {
                    None
                }
            }
        };
        known.unwrap_or(options.unknown_is_occupied)
    }
}

/// Largest image the loader reads (pixels): 10⁸, a 500 × 500 m map at 5 cm.
pub const MAX_MAP_PIXELS: usize = 100_000_000;

/// Pixels of an 8-bit image, top row first: (width, height, luminance, alpha).
type Pixels = (usize, usize, Vec<u8>, Option<Vec<u8>>);

fn read_png(bytes: &[u8], file: &Path) -> Result<Pixels, Error> {
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().map_err(|e| image_error(file, e))?;
    let (w, h) = (reader.info().width as usize, reader.info().height as usize);
    if w == 0 || h == 0 || w.saturating_mul(h) > MAX_MAP_PIXELS {
        return Err(image_error(file, format!("image size {w}×{h} is unusable")));
    }
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| image_error(file, "image too large"))?;
    let mut buf = vec![0; size];
    let frame = reader
        .next_frame(&mut buf)
        .map_err(|e| image_error(file, e))?;
    let channels = frame.color_type.samples();
    let data = &buf[..frame.buffer_size()];
    let (mut lum, mut alpha) = (Vec::with_capacity(w * h), None::<Vec<u8>>);
    let has_alpha = matches!(
        frame.color_type,
        png::ColorType::GrayscaleAlpha | png::ColorType::Rgba
    );
    if has_alpha {
        alpha = Some(Vec::with_capacity(w * h));
    }
    let colour = channels - usize::from(has_alpha);
    for px in data.chunks_exact(channels).take(w * h) {
        let sum: u32 = px[..colour].iter().map(|&c| u32::from(c)).sum();
        lum.push((sum / colour as u32) as u8);
        if let Some(a) = &mut alpha {
            a.push(px[channels - 1]);
        }
    }
    if lum.len() != w * h {
        return Err(image_error(file, "PNG pixel data is short"));
    }
    Ok((w, h, lum, alpha))
}

impl OccupancyGrid {
    /// Loads a ROS `map_server` map: the YAML at `path` and the PGM or PNG it names
    /// (relative to the YAML's folder). Errors name the file and the field.
    pub fn from_ros_yaml(path: impl AsRef<Path>, options: MapOptions) -> Result<Self, Error> {
        let path = path.as_ref();
        let root = options.root.as_deref();
        let text = push_mechanics::read_user_text(path, MAX_MAP_YAML_BYTES, root)
            .map_err(|e| io_error(path, e))?;
        let meta = RosMapMeta::parse(&text, path)?;
        let image = match path.parent() {
            Some(dir) => dir.join(&meta.image),
            None => meta.image.clone(),
        };
        let bytes = push_mechanics::read_user_file(&image, push_mechanics::MAX_DATA_BYTES, root)
            .map_err(|e| io_error(&image, e))?;
        Self::from_ros_image(&meta, &bytes, &image, &options)
    }

    /// A map from its metadata and image bytes (PGM or PNG, told apart by content);
    /// `file` names the image in errors.
    pub fn from_ros_image(
        meta: &RosMapMeta,
        bytes: &[u8],
        file: &Path,
        options: &MapOptions,
    ) -> Result<Self, Error> {
        let (w, h, lum, alpha) = if bytes.starts_with(b"\x89PNG") {
            read_png(bytes, file)?
        } else if bytes.starts_with(b"P5") || bytes.starts_with(b"P2") {
            let (w, h, pixels) =
                crate::map::occupancy_grid::read_pgm(bytes).map_err(|e| with_path(e, file))?;
            (w, h, pixels, None)
        } else {
            return Err(image_error(file, "not a PGM (P2, P5) or PNG image"));
        };
        // Image rows run top first; the grid's from the bottom (the origin's row).
        let mut occupied = vec![false; w * h];
        for row in 0..h {
            let y = h - 1 - row;
            for x in 0..w {
                let i = row * w + x;
                let a = alpha.as_ref().map_or(255, |a| a[i]);
                occupied[y * w + x] = meta.occupied(lum[i], a, options);
            }
        }
        OccupancyGrid::from_cells(
            w,
            h,
            meta.resolution,
            (meta.origin[0], meta.origin[1]),
            occupied,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meta(text: &str) -> Result<RosMapMeta, Error> {
        RosMapMeta::parse(text, Path::new("map.yaml"))
    }

    const GOOD: &str = "image: m.pgm\nresolution: 0.05\norigin: [-1.5, 2, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    #[test]
    fn the_yaml_is_read_and_errors_name_the_file_and_field() {
        let m = meta(GOOD).unwrap();
        assert_eq!(m.origin, [-1.5, 2.0, 0.0]);
        assert_eq!(m.mode, MapMode::Trinary);
        for (bad, says) in [
            ("resolution: 0.05\norigin: [0, 0, 0]\n", "`image`"),
            (&GOOD.replace("0.05", "-1"), "`resolution`"),
            (&GOOD.replace("[-1.5, 2, 0]", "[1, 2]"), "`origin`"),
            (&GOOD.replace("[-1.5, 2, 0]", "[1, 2, 0.5]"), "rotated"),
            (&GOOD.replace("negate: 0", "negate: 2"), "`negate`"),
            (&(GOOD.to_string() + "mode: fancy\n"), "`mode`"),
            (
                &(GOOD.to_string() + "colour: red\n"),
                "unknown field `colour`",
            ),
            (&GOOD.replace("0.196", "0.9"), "`free_thresh`"),
        ] {
            let e = meta(bad).unwrap_err().to_string();
            assert!(e.contains("map.yaml") && e.contains(says), "{bad:?} → {e}");
        }
    }

    #[test]
    fn block_and_flow_style_yaml_read_as_the_flat_file_does() {
        let flat = meta(GOOD).unwrap();
        let block = "# a map\nimage: \"m.pgm\"\nresolution: 0.05\norigin:\n  - -1.5\n  - 2\n  - 0\nnegate: false\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
        let flow = "{image: 'm.pgm', resolution: 0.05, origin: [-1.5, 2.0, 0.0], negate: 0}";
        assert_eq!(meta(block).unwrap(), flat);
        assert_eq!(meta(flow).unwrap(), flat);
    }

    #[test]
    fn a_yaml_error_names_its_line() {
        let text = GOOD.to_string() + "colour: red\n";
        match meta(&text) {
            Err(Error::Map(MapError::Metadata { line, .. })) => assert_eq!(line, Some(7)),
            other => panic!("{other:?}"),
        }
        assert!(meta(&"#".repeat(MAX_MAP_YAML_BYTES as usize + 1)).is_err());
    }

    #[test]
    fn trinary_negate_raw_and_unknown_cells() {
        let m = meta(GOOD).unwrap();
        let opts = MapOptions::default();
        let open = MapOptions {
            unknown_is_occupied: false,
            ..MapOptions::default()
        };
        // 0 black → occupied, 254 → free, 205 (p = 0.196…) → unknown.
        assert!(m.occupied(0, 255, &opts));
        assert!(!m.occupied(254, 255, &opts));
        assert!(m.occupied(205, 255, &opts) && !m.occupied(205, 255, &open));
        assert!(m.occupied(254, 0, &opts), "transparent is unknown");
        let neg = RosMapMeta {
            negate: true,
            ..m.clone()
        };
        assert!(neg.occupied(255, 255, &opts) && !neg.occupied(0, 255, &opts));
        let raw = RosMapMeta {
            mode: MapMode::Raw,
            ..m
        };
        assert!(raw.occupied(100, 255, &opts) && !raw.occupied(10, 255, &opts));
        assert!(!raw.occupied(255, 255, &open), "raw 255 is unknown");
    }

    #[test]
    fn a_png_reads_like_the_same_pgm() {
        let m = meta(GOOD).unwrap();
        let (w, h) = (4u32, 3u32);
        let pixels: Vec<u8> = (0..w * h)
            .map(|i| if i % 3 == 0 { 0 } else { 254 })
            .collect();
        let mut png_bytes = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut png_bytes, w, h);
            enc.set_color(png::ColorType::Grayscale);
            enc.set_depth(png::BitDepth::Eight);
            let mut writer = enc.write_header().unwrap();
            writer.write_image_data(&pixels).unwrap();
        }
        let mut pgm = format!("P5 {w} {h} 255\n").into_bytes();
        pgm.extend(&pixels);
        let a = OccupancyGrid::from_ros_image(
            &m,
            &png_bytes,
            Path::new("m.png"),
            &MapOptions::default(),
        )
        .unwrap();
        let b = OccupancyGrid::from_ros_image(&m, &pgm, Path::new("m.pgm"), &MapOptions::default())
            .unwrap();
        assert_eq!(a, b);
        assert!(OccupancyGrid::from_ros_image(
            &m,
            b"GIF89a",
            Path::new("m.gif"),
            &MapOptions::default()
        )
        .is_err());
    }
}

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
//! The YAML is read as the flat mapping map_server writes (`key: value` lines, `#`
//! comments, `origin: [x, y, yaw]`); anything else is refused with the line it is on.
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

/// How to treat what the map leaves open.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MapOptions {
    /// Unknown cells count as occupied: `true`.
    pub unknown_is_occupied: bool,
}

impl Default for MapOptions {
    fn default() -> Self {
        MapOptions {
            unknown_is_occupied: true,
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

fn io_error(file: &Path, e: std::io::Error) -> Error {
    Error::Map(MapError::Io {
        path: file.display().to_string(),
        reason: e.to_string(),
    })
}

impl RosMapMeta {
    /// Parses map_server YAML text; `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<Self, Error> {
        let mut fields: Vec<(String, String, usize)> = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() || line == "---" {
                continue;
            }
            let Some((key, value)) = line.split_once(':') else {
                return Err(meta_error(file, Some(i + 1), "not `key: value`"));
            };
            let (key, value) = (key.trim(), value.trim().trim_matches(['"', '\'']));
            if fields.iter().any(|f| f.0 == key) {
                return Err(meta_error(
                    file,
                    Some(i + 1),
                    format!("`{key}` given twice"),
                ));
            }
            fields.push((key.to_string(), value.to_string(), i + 1));
        }
        let get = |key: &str| fields.iter().find(|f| f.0 == key);
        let number = |key: &str, default: Option<f64>| -> Result<f64, Error> {
            match get(key) {
                Some((_, v, line)) => {
                    v.parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| {
                            meta_error(
                                file,
                                Some(*line),
                                format!("field `{key}`: `{v}` is not a finite number"),
                            )
                        })
                }
                None => default
                    .ok_or_else(|| meta_error(file, None, format!("field `{key}` is missing"))),
            }
        };
        for (key, _, line) in &fields {
            let known = [
                "image",
                "resolution",
                "origin",
                "negate",
                "occupied_thresh",
                "free_thresh",
                "mode",
            ];
            if !known.contains(&key.as_str()) {
                return Err(meta_error(
                    file,
                    Some(*line),
                    format!("unknown field `{key}`"),
                ));
            }
        }
        let image = get("image")
            .map(|f| PathBuf::from(&f.1))
            .filter(|p| !p.as_os_str().is_empty())
            .ok_or_else(|| meta_error(file, None, "field `image` is missing"))?;
        let resolution = number("resolution", None)?;
        if !(resolution > 0.0 && resolution <= 100.0) {
            return Err(meta_error(
                file,
                None,
                format!("field `resolution`: {resolution} is not in (0, 100] m"),
            ));
        }
        let origin = match get("origin") {
            None => return Err(meta_error(file, None, "field `origin` is missing")),
            Some((_, v, line)) => {
                let inner = v
                    .strip_prefix('[')
                    .and_then(|v| v.strip_suffix(']'))
                    .ok_or_else(|| {
                        meta_error(file, Some(*line), "field `origin`: not `[x, y, yaw]`")
                    })?;
                let parts: Vec<f64> = inner
                    .split(',')
                    .map(|p| p.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
                    .collect::<Option<_>>()
                    .filter(|p: &Vec<f64>| p.len() == 3)
                    .ok_or_else(|| {
                        meta_error(
                            file,
                            Some(*line),
                            "field `origin`: not three finite numbers",
                        )
                    })?;
                if parts[2] != 0.0 {
                    return Err(meta_error(
                        file,
                        Some(*line),
                        format!(
                            "field `origin`: a rotated map (yaw {}) is not supported",
                            parts[2]
                        ),
                    ));
                }
                [parts[0], parts[1], parts[2]]
            }
        };
        let negate = match get("negate").map(|f| (f.1.as_str(), f.2)) {
            None | Some(("0" | "false", _)) => false,
            Some(("1" | "true", _)) => true,
            Some((v, line)) => {
                return Err(meta_error(
                    file,
                    Some(line),
                    format!("field `negate`: `{v}` is not 0 or 1"),
                ))
            }
        };
        let occupied_thresh = number("occupied_thresh", Some(0.65))?;
        let free_thresh = number("free_thresh", Some(0.196))?;
        if !(0.0..=1.0).contains(&occupied_thresh)
            || !(0.0..=1.0).contains(&free_thresh)
            || free_thresh > occupied_thresh
        {
            return Err(meta_error(
                file,
                None,
                format!("fields `free_thresh` {free_thresh} and `occupied_thresh` {occupied_thresh}: need 0 ≤ free ≤ occupied ≤ 1"),
            ));
        }
        let mode = match get("mode").map(|f| (f.1.as_str(), f.2)) {
            None | Some(("trinary", _)) => MapMode::Trinary,
            Some(("scale", _)) => MapMode::Scale,
            Some(("raw", _)) => MapMode::Raw,
            Some((v, line)) => {
                return Err(meta_error(
                    file,
                    Some(line),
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
    fn occupied(&self, v: u8, alpha: u8, options: MapOptions) -> bool {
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
        let text = std::fs::read_to_string(path).map_err(|e| io_error(path, e))?;
        let meta = RosMapMeta::parse(&text, path)?;
        let image = match path.parent() {
            Some(dir) => dir.join(&meta.image),
            None => meta.image.clone(),
        };
        let bytes = std::fs::read(&image).map_err(|e| io_error(&image, e))?;
        Self::from_ros_image(&meta, &bytes, &image, options)
    }

    /// A map from its metadata and image bytes (PGM or PNG, told apart by content);
    /// `file` names the image in errors.
    pub fn from_ros_image(
        meta: &RosMapMeta,
        bytes: &[u8],
        file: &Path,
        options: MapOptions,
    ) -> Result<Self, Error> {
        let (w, h, lum, alpha) = if bytes.starts_with(b"\x89PNG") {
            read_png(bytes, file)?
        } else if bytes.starts_with(b"P5") || bytes.starts_with(b"P2") {
            let (w, h, pixels) = crate::grid::read_pgm(bytes).map_err(|e| with_path(e, file))?;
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
    fn trinary_negate_raw_and_unknown_cells() {
        let m = meta(GOOD).unwrap();
        let opts = MapOptions::default();
        let open = MapOptions {
            unknown_is_occupied: false,
        };
        // 0 black → occupied, 254 → free, 205 (p = 0.196…) → unknown.
        assert!(m.occupied(0, 255, opts));
        assert!(!m.occupied(254, 255, opts));
        assert!(m.occupied(205, 255, opts) && !m.occupied(205, 255, open));
        assert!(m.occupied(254, 0, opts), "transparent is unknown");
        let neg = RosMapMeta {
            negate: true,
            ..m.clone()
        };
        assert!(neg.occupied(255, 255, opts) && !neg.occupied(0, 255, opts));
        let raw = RosMapMeta {
            mode: MapMode::Raw,
            ..m
        };
        assert!(raw.occupied(100, 255, opts) && !raw.occupied(10, 255, opts));
        assert!(!raw.occupied(255, 255, open), "raw 255 is unknown");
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
            MapOptions::default(),
        )
        .unwrap();
        let b = OccupancyGrid::from_ros_image(&m, &pgm, Path::new("m.pgm"), MapOptions::default())
            .unwrap();
        assert_eq!(a, b);
        assert!(OccupancyGrid::from_ros_image(
            &m,
            b"GIF89a",
            Path::new("m.gif"),
            MapOptions::default()
        )
        .is_err());
    }
}

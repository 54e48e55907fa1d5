//! The study's pictures (SVG): rates with intervals as bars, FN against FP as curves, and
//! FN against the mismatch level.

/// A row of a bar chart: name, note, one `(rate, low, high)` per series.
pub type BarRow = (String, String, Vec<(f64, f64, f64)>);

/// A line of the sensitivity chart: name, `(level, rate, low, high)` per level.
pub type Line = (String, Vec<(f64, f64, f64, f64)>);

/// A bar per series for each row, with its 95 % interval and value.
pub fn bars(title: &str, made: &str, series: &[&str], rows: &[BarRow]) -> String {
    const BAR: f64 = 34.0;
    let group = (BAR + 6.0) * series.len() as f64 + 30.0;
    let (left, plot_h, top) = (60.0, 260.0, 56.0);
    let w = (left + group.max(175.0) * rows.len() as f64 + 20.0).max(720.0);
    let group = group.max(175.0);
    let h = top + plot_h + 70.0;
    let y = |p: f64| top + plot_h * (1.0 - p);
    const COLOURS: [&str; 4] = ["#1f77b4", "#9ecae1", "#d62728", "#2ca02c"];
    let mut s = header(w, h, title, made);
    for (k, name) in series.iter().enumerate() {
        let x = left + 230.0 * k as f64;
        s += &format!(
            r##"<rect x="{x:.1}" y="30" width="14" height="12" fill="{}"/><text x="{:.1}" y="40" fill="#222">{name}</text>"##,
            COLOURS[k % 4],
            x + 20.0
        );
    }
    s += &grid(left, w - 20.0, &y, "");
    for (i, (name, note, values)) in rows.iter().enumerate() {
        let x0 = left + 12.0 + i as f64 * group;
        for (j, v) in values.iter().enumerate() {
            let x = x0 + j as f64 * (BAR + 6.0);
            if v.0.is_nan() {
                s += &format!(
                    r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#999">n/a</text>"##,
                    x + BAR / 2.0,
                    y(0.0) - 4.0
                );
                continue;
            }
            s += &format!(
                r#"<rect x="{x:.1}" y="{:.1}" width="{BAR}" height="{:.1}" fill="{}"/>"#,
                y(v.0).min(y(0.0) - 1.5),
                (plot_h * v.0).max(1.5),
                COLOURS[j % 4]
            );
            s += &format!(
                r##"<line x1="{0:.1}" y1="{1:.1}" x2="{0:.1}" y2="{2:.1}" stroke="#000"/><text x="{0:.1}" y="{3:.1}" text-anchor="middle" font-size="10" fill="#222">{4:.0}</text>"##,
                x + BAR / 2.0,
                y(v.1),
                y(v.2),
                y(v.2) - 4.0,
                v.0 * 100.0
            );
        }
        let mid = x0 + (group - 30.0) / 2.0;
        // A parenthetical goes on the note's line, so neighbouring labels never meet.
        let (name, note) = match name.split_once(" (") {
            Some((a, b)) => (a.to_string(), format!("({b} · {note}")),
            None => (name.clone(), note.clone()),
        };
        s += &format!(
            r##"<text x="{mid:.1}" y="{:.1}" text-anchor="middle" fill="#222">{}</text><text x="{mid:.1}" y="{:.1}" text-anchor="middle" font-size="10" fill="#666">{}</text>"##,
            y(0.0) + 20.0,
            escape(&name),
            y(0.0) + 36.0,
            escape(&note)
        );
    }
    s + "</svg>\n"
}

/// One curve per condition: `(name, knob, points, operating point's index)`.
pub type Curve = (String, String, Vec<CurvePoint>, Option<usize>);

/// A point of a curve: FP and FN per check, each `(rate, low, high)` with its 95 %
/// interval, and the knob's value there.
pub type CurvePoint = ((f64, f64, f64), (f64, f64, f64), f64);

/// One colour per condition (as many as `study::CONDITIONS`), the curves' and the
/// sensitivity lines' alike.
const PALETTE: [&str; 11] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf", "#393b79",
];

/// FN per check (y) against FP per check (x) for each condition as its knob sweeps, each
/// point with its intervals as a cross; the operating point is a ring with the condition's
/// number set beside it, each number in its own direction, so points that coincide stay
/// visible.
pub fn curves(title: &str, made: &str, curves: &[Curve]) -> String {
    let (left, top, size) = (70.0, 50.0, 420.0);
    let (w, h) = (left + size + 350.0, top + size + 60.0);
    let x = |p: f64| left + size * p;
    let y = |p: f64| top + size * (1.0 - p);
    let mut s = header(w, h, title, made);
    s += &grid(left, left + size, &y, "false negatives per check");
    for p in [0.0, 0.25, 0.5, 0.75, 1.0] {
        s += &format!(
            r##"<line x1="{0:.1}" y1="{1:.1}" x2="{0:.1}" y2="{2:.1}" stroke="#e5e5e5"/><text x="{0:.1}" y="{3:.1}" text-anchor="middle" fill="#333">{4:.0} %</text>"##,
            x(p),
            top,
            top + size,
            top + size + 16.0,
            p * 100.0
        );
    }
    s += &format!(
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#222">false positives per check (truly infeasible judged feasible)</text>"##,
        left + size / 2.0,
        top + size + 36.0
    );
    let finite = |p: &&CurvePoint| p.0 .0.is_finite() && p.1 .0.is_finite();
    for (i, (_, _, points, _)) in curves.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let pts: Vec<String> = points
            .iter()
            .filter(finite)
            .map(|p| format!("{:.1},{:.1}", x(p.0 .0), y(p.1 .0)))
            .collect();
        s += &format!(
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.5"/>"#,
            pts.join(" ")
        );
        for (fp, fn_, _) in points.iter().filter(finite) {
            s += &format!(
                r#"<path d="M{:.1},{:.1}H{:.1}M{:.1},{:.1}V{:.1}" stroke="{colour}" stroke-opacity="0.45"/><circle cx="{:.1}" cy="{:.1}" r="2.5" fill="{colour}"/>"#,
                x(fp.1),
                y(fn_.0),
                x(fp.2),
                x(fp.0),
                y(fn_.1),
                y(fn_.2),
                x(fp.0),
                y(fn_.0)
            );
        }
    }
    // The operating points over every curve, each numbered in its own direction.
    for (i, (_, _, points, op)) in curves.iter().enumerate() {
        let Some(p) = op.and_then(|o| points.get(o)).filter(|p| finite(p)) else {
            continue;
        };
        let colour = PALETTE[i % PALETTE.len()];
        let a = std::f64::consts::TAU * i as f64 / curves.len() as f64;
        let (cx, cy) = (x(p.0 .0), y(p.1 .0));
        s += &format!(
            r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="6" fill="none" stroke="{colour}" stroke-width="2.5"/><line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{colour}"/><text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="11" font-weight="bold" fill="{colour}">{}</text>"##,
            cx + 6.0 * a.cos(),
            cy - 6.0 * a.sin(),
            cx + 15.0 * a.cos(),
            cy - 15.0 * a.sin(),
            cx + 21.0 * a.cos(),
            cy - 21.0 * a.sin() + 4.0,
            i + 1
        );
    }
    for (i, (name, knob, points, op)) in curves.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let ly = top + 10.0 + 34.0 * i as f64;
        let at = op
            .and_then(|o| points.get(o))
            .map_or(String::new(), |p| format!(", operating point {}", p.2));
        s += &format!(
            r##"<circle cx="{:.1}" cy="{ly:.1}" r="6" fill="{colour}"/><text x="{:.1}" y="{:.1}" fill="#222">{}. {}</text><text x="{:.1}" y="{:.1}" font-size="10" fill="#666">knob: {}{at}</text>"##,
            left + size + 20.0,
            left + size + 32.0,
            ly + 4.0,
            i + 1,
            escape(name),
            left + size + 32.0,
            ly + 17.0,
            escape(knob),
        );
    }
    let note = top + 10.0 + 34.0 * curves.len() as f64;
    for (k, line) in [
        "ring and number: operating point (the paper's for its conditions)",
        "crosses: 95 % bootstrap intervals over trials",
    ]
    .iter()
    .enumerate()
    {
        s += &format!(
            r##"<text x="{:.1}" y="{:.1}" font-size="10" fill="#666">{line}</text>"##,
            left + size + 20.0,
            note + 13.0 * k as f64
        );
    }
    s + "</svg>\n"
}

/// FN (y) against the mismatch level (x) per condition.
pub fn sensitivity(title: &str, made: &str, lines: &[Line]) -> String {
    let (left, top, pw, ph) = (70.0, 50.0, 420.0, 300.0);
    let (w, h) = (left + pw + 260.0, top + ph + 60.0);
    let max_level = lines
        .iter()
        .flat_map(|l| l.1.iter().map(|p| p.0))
        .fold(1.0, f64::max);
    let x = |l: f64| left + pw * l / max_level;
    let y = |p: f64| top + ph * (1.0 - p);
    let mut s = header(w, h, title, made);
    s += &grid(left, left + pw, &y, "FN");
    for l in 0..=(max_level.round() as usize) {
        s += &format!(
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#333">{l}×</text>"##,
            x(l as f64),
            top + ph + 16.0
        );
    }
    s += &format!(
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#222">mismatch level (0: ideal, 1: the profile, 2: twice it)</text>"##,
        left + pw / 2.0,
        top + ph + 36.0
    );
    for (i, (name, points)) in lines.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let dx = 3.0 * (i as f64 - lines.len() as f64 / 2.0);
        let pts: Vec<String> = points
            .iter()
            .filter(|p| p.1.is_finite())
            .map(|p| format!("{:.1},{:.1}", x(p.0) + dx, y(p.1)))
            .collect();
        s += &format!(
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.5"/>"#,
            pts.join(" ")
        );
        for p in points.iter().filter(|p| p.1.is_finite()) {
            s += &format!(
                r#"<line x1="{0:.1}" y1="{1:.1}" x2="{0:.1}" y2="{2:.1}" stroke="{colour}"/><circle cx="{0:.1}" cy="{3:.1}" r="3" fill="{colour}"/>"#,
                x(p.0) + dx,
                y(p.2),
                y(p.3),
                y(p.1)
            );
        }
        let ly = top + 10.0 + 20.0 * i as f64;
        s += &format!(
            r##"<circle cx="{:.1}" cy="{ly:.1}" r="5" fill="{colour}"/><text x="{:.1}" y="{:.1}" fill="#222">{}</text>"##,
            left + pw + 20.0,
            left + pw + 32.0,
            ly + 4.0,
            escape(name)
        );
    }
    s + "</svg>\n"
}

/// The picture's frame: its title at the top and, in a strip below the drawing (`h` high),
/// what made it (`made`: the command and the commit), so a figure names its own source.
fn header(w: f64, h: f64, title: &str, made: &str) -> String {
    format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{:.0}" font-family="Helvetica, Arial, sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/><text x="10" y="20" font-size="14">{}</text><text x="10" y="{:.0}" font-size="9" fill="#777">made by: {}</text>"##,
        h + MADE_STRIP,
        escape(title),
        h + MADE_STRIP - 6.0,
        escape(made)
    )
}

/// Height of the strip naming what made a picture (px).
const MADE_STRIP: f64 = 16.0;

/// Horizontal lines at 0–100 % with their labels, `axis` written beside them.
fn grid(x0: f64, x1: f64, y: &dyn Fn(f64) -> f64, axis: &str) -> String {
    let mut s = String::new();
    for p in [0.0, 0.25, 0.5, 0.75, 1.0] {
        s += &format!(
            r##"<line x1="{x0}" y1="{0:.1}" x2="{x1:.1}" y2="{0:.1}" stroke="#e5e5e5"/><text x="{1:.1}" y="{2:.1}" text-anchor="end" fill="#333">{3:.0} %</text>"##,
            y(p),
            x0 - 6.0,
            y(p) + 4.0,
            p * 100.0
        );
    }
    if !axis.is_empty() {
        s += &format!(
            r##"<text x="14" y="{:.1}" fill="#222" transform="rotate(-90 14 {:.1})" text-anchor="middle">{axis}</text>"##,
            y(0.5),
            y(0.5)
        );
    }
    s += &format!(
        r##"<line x1="{x0}" y1="{0:.1}" x2="{x1:.1}" y2="{0:.1}" stroke="#333"/>"##,
        y(0.0)
    );
    s
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

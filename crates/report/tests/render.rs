//! Rendering every chart type to SVG and PNG: the SVG parses as XML and holds the expected
//! elements, the PNG decodes to the requested size, bad data gives an annotated plot or a typed
//! error and never a panic, and output is byte-for-byte deterministic.

#[path = "common/sample.rs"]
mod sample;

use steerfeel_report::*;

fn parse(svg: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("SVG is not well-formed XML: {e}"))
}

/// All text content of the SVG's `<text>` elements, trimmed.
fn texts(doc: &roxmltree::Document<'_>) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

/// How many `<tag>` elements are filled with `color`.
fn count_filled(doc: &roxmltree::Document<'_>, tag: &str, color: &str) -> usize {
    doc.descendants()
        .filter(|n| n.has_tag_name(tag) && n.attribute("fill") == Some(color))
        .count()
}

/// Asserts that some text in `t` satisfies `pred`; the message lists every text.
fn assert_some_text(t: &[String], pred: impl Fn(&str) -> bool) {
    assert!(t.iter().any(|s| pred(s)), "{t:?}");
}

/// Vertices of every `<polyline>` stroked in `color`, except legend swatches (the only
/// horizontal ones in these tests).
fn data_lines(doc: &roxmltree::Document<'_>, color: &str) -> Vec<Vec<(f64, f64)>> {
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(color))
        .map(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .filter_map(|p| {
                    let (x, y) = p.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect::<Vec<(f64, f64)>>()
        })
        .filter(|pts| pts.iter().any(|p| p.1 != pts[0].1))
        .collect()
}

/// Decodes a PNG with the `png` crate; returns (width, height, RGB bytes).
fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG data");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn every_sample_chart_gives_well_formed_svg_and_a_decodable_png() {
    let size = ChartSize::new(860, 520);
    for (id, _, chart) in sample::figures() {
        let svg = chart.to_svg(size).unwrap_or_else(|e| panic!("{id}: {e}"));
        let doc = parse(&svg);
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "svg", "{id}");
        assert_eq!(root.attribute("width"), Some("860"), "{id}");
        assert_eq!(root.attribute("height"), Some("520"), "{id}");
        let t = texts(&doc);
        assert!(
            t.iter().any(|s| s == chart.title()),
            "{id}: title missing from {t:?}"
        );

        let (w, h, rgb) = decode_png(&chart.to_png(size).unwrap_or_else(|e| panic!("{id}: {e}")));
        assert_eq!((w, h), (860, 520), "{id}");
        // Not blank: some pixels are dark (text, axes), most are white background.
        let dark = rgb.chunks(3).filter(|p| p.iter().all(|&c| c < 100)).count();
        let white = rgb
            .chunks(3)
            .filter(|p| p.iter().all(|&c| c == 255))
            .count();
        let n = (w * h) as usize;
        assert!(dark > n / 500, "{id}: only {dark} dark pixels");
        assert!(white > n / 2, "{id}: only {white} white pixels");
    }
}

#[test]
fn axes_are_titled_with_units_and_ticks_are_uniformly_formatted() {
    let xs: Vec<f64> = (0..=20).map(|i| i as f64 * 0.05).collect();
    let chart: Chart = XyChart::new(
        "t",
        Axis::new("Lateral acceleration", "m/s²"),
        Axis::new("Driver torque", "N·m"),
    )
    .with_series(Series::line("s", &xs, &xs))
    .into();
    let svg = chart.to_svg(ChartSize::default()).unwrap();
    let t = texts(&parse(&svg));
    assert!(
        t.contains(&"Lateral acceleration (m/s²)".to_string()),
        "{t:?}"
    );
    assert!(t.contains(&"Driver torque (N·m)".to_string()), "{t:?}");
    // Ticks on [0, 1] step by 0.1 or 0.2 and print with one decimal, "0.0" included.
    assert!(
        t.contains(&"0.0".to_string()) && t.contains(&"1.0".to_string()),
        "{t:?}"
    );
    let numeric: Vec<&String> = t.iter().filter(|s| s.parse::<f64>().is_ok()).collect();
    assert!(
        numeric
            .iter()
            .all(|s| s.split('.').nth(1).is_some_and(|d| d.len() == 1)),
        "{numeric:?}"
    );
    // Sensible tick counts: at most 8 per axis, at least 3.
    assert!(
        (6..=16).contains(&numeric.len()),
        "{} tick labels: {numeric:?}",
        numeric.len()
    );
}

#[test]
fn a_rising_line_is_drawn_rising_inside_the_plot() {
    // Independent of the code under test: y up in data must be y down in SVG pixels, and every
    // vertex must lie inside the image.
    let xs: Vec<f64> = (0..=10).map(f64::from).collect();
    let chart: Chart = XyChart::new("t", Axis::new("x", "m"), Axis::new("y", "m"))
        .with_series(Series::line("rising", &xs, &xs))
        .into();
    let svg = chart.to_svg(ChartSize::new(600, 400)).unwrap();
    let doc = parse(&svg);
    let lines = data_lines(&doc, "#0072B2");
    assert_eq!(lines.len(), 1, "one series, one polyline");
    let pts = &lines[0];
    assert!(pts.len() >= 2);
    for w in pts.windows(2) {
        assert!(w[1].0 > w[0].0 && w[1].1 < w[0].1, "not rising: {w:?}");
    }
    assert!(pts
        .iter()
        .all(|&(x, y)| (0.0..=600.0).contains(&x) && (0.0..=400.0).contains(&y)));
    // Collinear: equal data steps give equal pixel steps (to rounding).
    let (dx0, dy0) = (pts[1].0 - pts[0].0, pts[1].1 - pts[0].1);
    for w in pts.windows(2) {
        assert!((w[1].0 - w[0].0 - dx0).abs() <= 1.0 && (w[1].1 - w[0].1 - dy0).abs() <= 1.0);
    }
}

#[test]
fn nan_breaks_the_line_and_is_reported_on_the_plot() {
    let xs = [0.0, 1.0, 2.0, 3.0, 4.0];
    let ys = [0.0, 1.0, f64::NAN, 3.0, 4.0];
    let chart: Chart = XyChart::new("t", Axis::new("x", "m"), Axis::new("y", "m"))
        .with_series(Series::line("gappy", &xs, &ys))
        .into();
    let svg = chart.to_svg(ChartSize::default()).unwrap();
    let doc = parse(&svg);
    assert_eq!(
        data_lines(&doc, "#0072B2").len(),
        2,
        "the line must break at the NaN, not bridge it"
    );
    assert!(
        texts(&doc)
            .iter()
            .any(|t| t.starts_with("1 non-finite point")),
        "{:?}",
        texts(&doc)
    );
    let leaked = doc
        .descendants()
        .flat_map(|n| n.attributes())
        .any(|a| a.value().contains("NaN") || a.value().contains("inf"));
    assert!(!leaked, "a non-finite value leaked into SVG coordinates");
    decode_png(&chart.to_png(ChartSize::default()).unwrap());
}

/// One chart of each type with nothing drawable in it.
fn empty_charts() -> Vec<Chart> {
    let nan = [f64::NAN, f64::INFINITY];
    vec![
        XyChart::new("empty xy", Axis::new("x", "m"), Axis::new("y", "m")).into(),
        XyChart::new("nan xy", Axis::new("x", "m"), Axis::new("y", "m"))
            .with_series(Series::points("p", &nan, &nan))
            .into(),
        ScatterChart::new(
            "empty scatter",
            Axis::unitless("PC1"),
            Axis::unitless("PC2"),
        )
        .with_class("a", &[], &[])
        .into(),
        HistogramChart::new("nan hist", Axis::unitless("m"), (0.0, 1.0), 10)
            .with_group("a", &nan)
            .into(),
        ConfusionChart::new("zero confusion", &["a", "b"], vec![vec![0, 0], vec![0, 0]]).into(),
        GainScheduleChart::new(
            "empty gains",
            Axis::new("Speed", "km/h"),
            Axis::unitless("Kp"),
            Series::line("paper", &[], &[]),
            Series::line("ours", &nan, &nan),
        )
        .into(),
        TimeSeriesChart::new(
            "nan trace",
            Axis::new("a", "m/s²"),
            &[0.0, 0.1],
            NamedValues::new("actual", &nan),
            NamedValues::new("target", &nan),
        )
        .into(),
    ]
}

#[test]
fn empty_or_all_nan_data_gives_an_annotated_plot_not_a_panic() {
    for chart in empty_charts() {
        let svg = chart
            .to_svg(ChartSize::default())
            .unwrap_or_else(|e| panic!("{}: {e}", chart.title()));
        let t = texts(&parse(&svg));
        let annotated = t
            .iter()
            .any(|s| s.starts_with("No ") || s.contains("non-finite"));
        assert!(
            annotated,
            "{}: nothing tells the reader the plot is empty: {t:?}",
            chart.title()
        );
        decode_png(&chart.to_png(ChartSize::default()).unwrap());
    }
}

#[test]
fn inconsistent_inputs_are_typed_errors() {
    let bad: Chart = XyChart::new("t", Axis::new("x", "m"), Axis::new("y", "m"))
        .with_series(Series::line("torque", &[0.0, 1.0, 2.0], &[0.0]))
        .into();
    match bad.to_svg(ChartSize::default()) {
        Err(PlotError::LengthMismatch {
            series,
            x_len: 3,
            y_len: 1,
        }) => assert_eq!(series, "torque"),
        other => panic!("expected LengthMismatch, got {other:?}"),
    }
    let bad: Chart = ConfusionChart::new("c", &["a", "b", "c"], vec![vec![1, 2, 3]]).into();
    assert!(matches!(
        bad.to_png(ChartSize::default()),
        Err(PlotError::InvalidMatrix { .. })
    ));
    let bad: Chart = TimeSeriesChart::new(
        "t",
        Axis::new("a", "m"),
        &[0.0, 1.0],
        NamedValues::new("actual", &[1.0]),
        NamedValues::new("target", &[1.0, 2.0]),
    )
    .into();
    assert!(matches!(
        bad.to_svg(ChartSize::default()),
        Err(PlotError::LengthMismatch { .. })
    ));
    let bad: Chart = XyChart::new(
        "t",
        Axis::new("x", "m").with_range(1.0, 1.0),
        Axis::new("y", "m"),
    )
    .into();
    assert!(matches!(
        bad.to_svg(ChartSize::default()),
        Err(PlotError::InvalidRange { .. })
    ));
    let ok: Chart = XyChart::new("t", Axis::new("x", "m"), Axis::new("y", "m")).into();
    assert!(matches!(
        ok.to_svg(ChartSize::new(10, 10)),
        Err(PlotError::InvalidSize { .. })
    ));
    assert!(matches!(
        ScatterChart::project_3d(
            "s",
            &[[0.0; 3]],
            &[2],
            &["a", "b"],
            [0, 1],
            Axis::unitless("x"),
            Axis::unitless("y")
        ),
        Err(PlotError::ClassIndex {
            point: 0,
            class: 2,
            classes: 2
        })
    ));
    assert!(matches!(
        ScatterChart::project_3d(
            "s",
            &[[0.0; 3]],
            &[0],
            &["a"],
            [0, 3],
            Axis::unitless("x"),
            Axis::unitless("y")
        ),
        Err(PlotError::ProjectionDim { dim: 3 })
    ));
}

#[test]
fn confusion_cells_show_counts_and_row_shares() {
    let chart: Chart =
        ConfusionChart::new("c", &["Aggressive", "Normal"], vec![vec![9, 1], vec![3, 7]]).into();
    let t = texts(&parse(&chart.to_svg(ChartSize::default()).unwrap()));
    for want in [
        "9",
        "1",
        "3",
        "7",
        "90.0 %",
        "10.0 %",
        "30.0 %",
        "70.0 %",
        "Aggressive (n = 10)",
    ] {
        assert!(t.iter().any(|s| s == want), "missing `{want}` in {t:?}");
    }
    assert_some_text(&t, |s| s.starts_with("Accuracy 80.0 % (16 of 20)"));
}

#[test]
fn histogram_draws_one_bar_per_non_empty_bin_and_group() {
    // Values chosen so group a fills bins 0 and 3, group b bin 3 only: 3 bars.
    let chart: Chart = HistogramChart::new("h", Axis::unitless("m"), (0.0, 1.0), 4)
        .with_group("a", &[0.1, 0.9, 0.95])
        .with_group("b", &[1.0])
        .into();
    let svg = chart.to_svg(ChartSize::default()).unwrap();
    let doc = parse(&svg);
    let filled = |color: &str| count_filled(&doc, "rect", color);
    // Each group also has one legend swatch.
    assert_eq!(filled("#0072B2"), 2 + 1);
    assert_eq!(filled("#D55E00"), 1 + 1);
}

#[test]
fn long_traces_are_thinned_to_the_pixel_grid() {
    let n = 100_000;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
    let y: Vec<f64> = t.iter().map(|t| (0.5 * t).sin()).collect();
    let chart: Chart = TimeSeriesChart::new(
        "long",
        Axis::new("y", "m"),
        &t,
        NamedValues::new("a", &y),
        NamedValues::new("b", &y),
    )
    .into();
    let svg = chart.to_svg(ChartSize::default()).unwrap();
    // 100 000 points per series unthinned would be well over 2 MB.
    assert!(svg.len() < 200_000, "SVG is {} bytes", svg.len());
}

#[test]
fn rendering_is_deterministic() {
    for (id, _, chart) in sample::figures() {
        let size = ChartSize::default();
        assert_eq!(
            chart.to_svg(size).unwrap(),
            chart.to_svg(size).unwrap(),
            "{id} SVG"
        );
        assert_eq!(
            chart.to_png(size).unwrap(),
            chart.to_png(size).unwrap(),
            "{id} PNG"
        );
    }
}

#[test]
#[ignore = "writes the empty-data plots to target/tmp/empty for a human to look at"]
fn dump_empty_plots() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("empty");
    std::fs::create_dir_all(&dir).unwrap();
    for (i, chart) in empty_charts().into_iter().enumerate() {
        std::fs::write(
            dir.join(format!("{i}.png")),
            chart.to_png(ChartSize::default()).unwrap(),
        )
        .unwrap();
    }
}

#[test]
fn data_outside_a_fixed_range_is_cut_off_not_squashed_onto_the_border() {
    // y = x² on x in 0..=10 with y fixed to [0, 10]: only x <= sqrt(10) is visible. Clamping the
    // rest onto the top edge would read as a signal saturating at 10.
    let xs: Vec<f64> = (0..=10).map(f64::from).collect();
    let ys: Vec<f64> = xs.iter().map(|x| x * x).collect();
    let chart: Chart = XyChart::new(
        "t",
        Axis::new("x", "m"),
        Axis::new("y", "m").with_range(0.0, 10.0),
    )
    .with_series(Series::line_points("overshoot", &xs, &ys))
    .into();
    let svg = chart.to_svg(ChartSize::new(600, 400)).unwrap();
    let doc = parse(&svg);
    let markers = count_filled(&doc, "circle", "#0072B2");
    assert_eq!(
        markers,
        4 + 1,
        "markers for x = 0, 1, 2, 3 plus the legend swatch"
    );
    let lines = data_lines(&doc, "#0072B2");
    assert_eq!(lines.len(), 1);
    let line = &lines[0];
    // Pixel x of data x: from the first two vertices (x = 0 and x = 1).
    let px_per_m = line[1].0 - line[0].0;
    let end_x_m = (line.last().unwrap().0 - line[0].0) / px_per_m;
    assert!(
        (end_x_m - 10f64.sqrt()).abs() < 0.05,
        "line should end where it leaves the plot, x = {end_x_m}"
    );
    let t = texts(&doc);
    assert_some_text(&t, |s| {
        s.contains("outside the fixed axis ranges not shown")
    });
}

#[test]
fn pinned_colours_override_the_palette() {
    let pinned = Rgb(0x12, 0x34, 0x56);
    let chart: Chart = XyChart::new("t", Axis::new("x", "m"), Axis::new("y", "m"))
        .with_series(Series::line("first", &[0.0, 1.0], &[0.0, 1.0]).with_color(pinned))
        .with_series(Series::line("second", &[0.0, 1.0], &[1.0, 0.0]))
        .into();
    let svg = chart.to_svg(ChartSize::default()).unwrap();
    let doc = parse(&svg);
    assert_eq!(data_lines(&doc, "#123456").len(), 1, "pinned colour used");
    assert!(
        data_lines(&doc, "#0072B2").is_empty(),
        "palette colour 0 replaced"
    );
    // The unpinned series keeps its own palette slot (1), not slot 0.
    assert_eq!(data_lines(&doc, "#D55E00").len(), 1);
    assert_eq!(Rgb::palette(1), Rgb(0xD5, 0x5E, 0x00));
}

#[test]
fn small_charts_get_fewer_ticks_and_long_titles_shrink() {
    let xs: Vec<f64> = (0..=100).map(|i| -1500.0 + 41.0 * f64::from(i)).collect();
    let title =
        "A deliberately long chart title that would not fit into a small figure at full size";
    let chart: Chart = XyChart::new(title, Axis::new("Torque", "N·m"), Axis::new("y", "m"))
        .with_series(Series::line("s", &xs, &xs))
        .into();
    let svg = chart.to_svg(ChartSize::new(400, 300)).unwrap();
    let doc = parse(&svg);
    let title_node = doc
        .descendants()
        .find(|n| n.has_tag_name("text") && n.text().map(str::trim) == Some(title))
        .expect("title");
    let size: f64 = title_node.attribute("font-size").unwrap().parse().unwrap();
    assert!(size < 23.0 / 1.24, "title not shrunk: font-size {size}");
    // x tick labels: the numeric texts on the bottom row; at most 400 / 100 = 4 of them.
    let ticks: Vec<(f64, String)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| {
            let t = n.text()?.trim().to_string();
            t.parse::<f64>().ok()?;
            Some((n.attribute("y")?.parse().ok()?, t))
        })
        .collect();
    let bottom = ticks.iter().map(|t| t.0).fold(f64::MIN, f64::max);
    let x_ticks = ticks.iter().filter(|t| t.0 == bottom).count();
    assert!(
        (2..=4).contains(&x_ticks),
        "{x_ticks} x tick labels on a 400 px chart: {ticks:?}"
    );
}

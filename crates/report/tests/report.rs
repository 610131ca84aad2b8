//! The report's files: the fixed columns come first and in their first release's order, and every chart is
//! written as an SVG document and a PNG image.

use sfc_report::csv;

#[test]
fn fixed_columns_lead_every_csv() {
    let fixed: [(&[&str], &str); 4] = [
        (
            csv::SWEEP_COLUMNS,
            "scenario,model,j,k,edges_per_contact,primitive_wrenches,method,excess_median,excess_p95,excess_max,time_median_ns,iterations_median,step4_corrections",
        ),
        (
            csv::SCALING_COLUMNS,
            "method,m,l,ml,time_median_ns,slope,slope_low,slope_high",
        ),
        (
            csv::RECOMMEND_COLUMNS,
            "model,tolerance,j,k,edges_per_contact,excess_p95,time_median_ns",
        ),
        (csv::FLASK_COLUMNS, "t,method,finger,f_n,f_o,f_t,f_s,s"),
    ];
    for (columns, issue) in fixed {
        let want: Vec<&str> = issue.split(',').collect();
        assert_eq!(&columns[..want.len()], &want[..]);
    }
}

#[test]
fn fig1_is_written_as_svg_and_png() {
    let dir = std::env::temp_dir().join(format!("sfc-report-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let files =
        sfc_report::charts::write(&sfc_report::charts::Fig1 { j: 6, k: 2 }, &dir).expect("drawn");
    assert_eq!(files.len(), 2);
    let svg = std::fs::read_to_string(&files[0]).expect("svg");
    assert!(svg.contains("<svg") && svg.contains("inscribed polytope"));
    let png = std::fs::read(&files[1]).expect("png");
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
    let _ = std::fs::remove_dir_all(&dir);
}

//! The web page's compact binary tool data. Any bytes are read or refused with an error, and
//! what is read writes back to the same data (whole, and in the page's two parts); a NASA CSV (an input that starts with its
//! header) is read, written in the binary form and read back to exactly the same data.
//! Seeded with the first rows of NASA's CSVs, so the search covers both forms.
#![no_main]

use aloft::check::ToolData;
use libfuzzer_sys::fuzz_target;

fn exercise(tool: &ToolData) {
    let again = ToolData::from_binary("01", "again", &tool.to_binary()).expect("its own output reads");
    assert_eq!(&again, tool);
    // In the page's two parts, put back together: the same columns and values.
    let (first, more) = tool.split(&aloft::plot::PAGE_CHANNELS);
    let mut whole = ToolData::from_binary("01", "first", &first.to_binary()).expect("a part reads");
    whole
        .merge(
            ToolData::from_binary("01", "more", &more.to_binary()).expect("a part reads"),
            "parts",
        )
        .expect("parts of one file merge");
    assert_eq!(whole.columns.len(), tool.columns.len());
    for c in &tool.columns {
        assert_eq!(whole.column_def(&c.name), Some(c));
    }
    for c in &tool.columns {
        let _ = c.resolution(0..tool.time.len());
        for &t in &[0.0, 0.1, 1e300, -1.0, f64::NAN] {
            let _ = tool.sample(&c.values, t, false);
        }
    }
}

fuzz_target!(|data: &[u8]| {
    if let Ok(tool) = ToolData::from_binary("01", "Atmos_01_sim_01.bin", data) {
        exercise(&tool);
    }
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(tool) = ToolData::parse("01", "Atmos_01_sim_01.csv", text) {
            exercise(&tool);
        }
    }
});

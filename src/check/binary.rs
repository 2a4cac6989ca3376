//! The web page's compact, exact form of a NASA tool's data (`.bin`, served gzipped).
//!
//! NASA's CSVs print 16-17 significant digits, which compress poorly as text (case 01's six
//! reduced files are 335 KB gzipped). This form keeps exactly what verification reads from a
//! file, a [`ToolData`]: every value as its IEEE-754 bits and every value's print marks
//! (significant digits, float32 flag), so the figures computed from it are bit-identical to
//! those from the CSV. The values of a column are stored as second differences of their bit
//! patterns (a smooth time series has small ones) with the bytes of each column split into
//! eight planes (high bytes together), which makes them compress: case 01's data is 162 KB
//! gzipped in this form.
//!
//! Layout (little-endian): `ALOFTTD1`, a `u32` header length, the header as JSON
//! (`{"rows": n, "columns": ["altitudeMsl_ft", ...]}`), then the time column and each column
//! in header order as `8 n` bytes (the byte planes, least significant first), then each
//! column's `n` mark bytes.

use super::reference::{Column, ToolData};
use crate::error::{Error, Result};

const MAGIC: &[u8; 8] = b"ALOFTTD1";

/// Second differences of bit patterns (wrapping), so `decode(encode(x)) == x` bit for bit.
fn encode_series(values: &[f64], out: &mut Vec<u8>) {
    let bits: Vec<u64> = values.iter().map(|v| v.to_bits()).collect();
    let d1 = |i: usize| {
        if i == 0 {
            bits[0]
        } else {
            bits[i].wrapping_sub(bits[i - 1])
        }
    };
    let d: Vec<u64> = (0..bits.len())
        .map(|i| {
            if i < 2 {
                d1(i)
            } else {
                d1(i).wrapping_sub(d1(i - 1))
            }
        })
        .collect();
    for plane in 0..8 {
        out.extend(d.iter().map(|x| (x >> (8 * plane)) as u8));
    }
}

fn decode_series(bytes: &[u8], n: usize) -> Vec<f64> {
    let mut d = vec![0u64; n];
    for plane in 0..8 {
        for (x, &b) in d.iter_mut().zip(&bytes[plane * n..(plane + 1) * n]) {
            *x |= u64::from(b) << (8 * plane);
        }
    }
    let mut bits: Vec<u64> = Vec::with_capacity(n);
    let mut d1 = 0u64;
    for (i, &x) in d.iter().enumerate() {
        match i {
            0 => bits.push(x),
            1 => {
                d1 = x;
                bits.push(bits[0].wrapping_add(d1));
            }
            _ => {
                d1 = d1.wrapping_add(x);
                bits.push(bits[i - 1].wrapping_add(d1));
            }
        }
    }
    bits.into_iter().map(f64::from_bits).collect()
}

/// The header of the binary form.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    rows: usize,
    columns: Vec<String>,
}

impl ToolData {
    /// This data in the page's compact binary form (see the module documentation).
    #[must_use]
    pub fn to_binary(&self) -> Vec<u8> {
        let n = self.time.len();
        let names: Vec<&str> = self.columns.iter().map(|c| c.name.as_str()).collect();
        let header = serde_json::json!({ "rows": n, "columns": names }).to_string();
        let mut out = Vec::with_capacity(12 + header.len() + n * (9 * self.columns.len() + 8));
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&u32::try_from(header.len()).unwrap_or(u32::MAX).to_le_bytes());
        out.extend_from_slice(header.as_bytes());
        encode_series(&self.time, &mut out);
        for c in &self.columns {
            encode_series(&c.values, &mut out);
        }
        for c in &self.columns {
            out.extend_from_slice(&c.marks);
        }
        out
    }

    /// Read the compact binary form of tool `tool`'s data; `source` names it in errors.
    ///
    /// # Errors
    /// [`Error::Data`] for bytes that are not this form (wrong signature, a header that is not
    /// the JSON described, a length that does not match), and for what [`ToolData::parse`]
    /// refuses in a CSV: a value that is not finite, times that go backwards, no rows.
    pub fn from_binary(tool: &str, source: &str, bytes: &[u8]) -> Result<Self> {
        let err = |message: String| Error::Data {
            file: source.to_string(),
            line: 0,
            message,
        };
        if bytes.len() < 12 || &bytes[..8] != MAGIC {
            return Err(err("not aloft's compact tool data (no ALOFTTD1 signature)".into()));
        }
        let h = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize;
        let header = bytes
            .get(12..12usize.saturating_add(h))
            .ok_or_else(|| err(format!("the header of {h} bytes runs past the end of the file")))?;
        let header: Header = serde_json::from_slice(header).map_err(|e| err(format!("header: {e}")))?;
        let (n, k) = (header.rows, header.columns.len());
        if n == 0 {
            return Err(err("the file has a header but no data".into()));
        }
        for (i, name) in header.columns.iter().enumerate() {
            if name.is_empty() || header.columns[..i].contains(name) {
                return Err(err(format!("header: column '{name}' is empty or repeated")));
            }
        }
        let body = &bytes[12 + h..];
        let expected = (8 * (k + 1) + k)
            .checked_mul(n)
            .ok_or_else(|| err(format!("{n} rows is too many")))?;
        if body.len() != expected {
            return Err(err(format!(
                "{} bytes of data, but {n} rows of time and {k} columns take {expected}",
                body.len()
            )));
        }
        let series = |j: usize| decode_series(&body[8 * n * j..8 * n * (j + 1)], n);
        let time = series(0);
        if !time.iter().all(|t| t.is_finite()) {
            return Err(err("a time is not a finite number".into()));
        }
        if let Some(w) = time.windows(2).find(|w| w[1] < w[0]) {
            return Err(err(format!("time goes backwards ({} after {})", w[1], w[0])));
        }
        let marks_at = 8 * n * (k + 1);
        let mut columns = Vec::with_capacity(k);
        for (j, name) in header.columns.into_iter().enumerate() {
            let values = series(j + 1);
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(err(format!("row {}: '{name}' is not a finite number", i + 1)));
            }
            let marks = body[marks_at + n * j..marks_at + n * (j + 1)].to_vec();
            columns.push(Column { name, values, marks });
        }
        Ok(Self {
            tool: tool.to_string(),
            time,
            columns,
        })
    }
}

impl ToolData {
    /// This data in two parts with the same times: the columns named in `first` (in this
    /// data's order), and the rest. The page downloads the first part of each tool for the
    /// figures it draws first and the rest when the whole table is asked for; [`merge`]
    /// puts them back together.
    ///
    /// [`merge`]: ToolData::merge
    #[must_use]
    pub fn split(&self, first: &[&str]) -> (Self, Self) {
        let part = |keep: bool| Self {
            tool: self.tool.clone(),
            time: self.time.clone(),
            columns: self
                .columns
                .iter()
                .filter(|c| first.contains(&c.name.as_str()) == keep)
                .cloned()
                .collect(),
        };
        (part(true), part(false))
    }

    /// Add the columns of `other`, another part of the same tool's data (see [`split`]),
    /// that this data does not have yet (a column both have keeps this data's values).
    ///
    /// # Errors
    /// [`Error::Data`] naming `source` when `other` is another tool's or its times differ:
    /// parts of different files cannot be compared as one.
    ///
    /// [`split`]: ToolData::split
    pub fn merge(&mut self, other: Self, source: &str) -> Result<()> {
        let err = |message: String| Error::Data {
            file: source.to_string(),
            line: 0,
            message,
        };
        if other.tool != self.tool {
            return Err(err(format!(
                "a part of sim {}'s data cannot join sim {}'s",
                other.tool, self.tool
            )));
        }
        let same_times = other.time.len() == self.time.len()
            && other
                .time
                .iter()
                .zip(&self.time)
                .all(|(a, b)| a.to_bits() == b.to_bits());
        if !same_times {
            return Err(err(format!(
                "its parts have different times ({} and {} rows, or different values): they are not one file's",
                self.time.len(),
                other.time.len()
            )));
        }
        for c in other.columns {
            if self.column_def(&c.name).is_none() {
                self.columns.push(c);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_round_trip_bit_for_bit() {
        let values = [
            0.0,
            -0.0,
            1.5,
            3.000_000_000_000_000_4,
            f64::MAX,
            f64::MIN_POSITIVE,
            -7.25e-300,
            2.0,
            2.0,
        ];
        let mut out = Vec::new();
        encode_series(&values, &mut out);
        let back = decode_series(&out, values.len());
        assert_eq!(
            back.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            values.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        assert!(decode_series(&[], 0).is_empty());
    }

    #[test]
    fn a_csv_and_its_binary_form_are_the_same_data() {
        let csv = "time,altitudeMsl_ft,eulerAngle_deg_Yaw\n0.0,30000.0,90.0\n\
                   0.10000000149011612,29999.84,90.00000000000001\n0.2,29999.35,8.9999999E1\n";
        let d = ToolData::parse("05", "Atmos_01_sim_05.csv", csv).unwrap();
        assert_eq!(ToolData::from_binary("05", "x.bin", &d.to_binary()).unwrap(), d);
        // Whatever the CSV reader keeps, the binary form keeps (found by fuzzing: a second
        // "time" column is data).
        let d = ToolData::parse("05", "a.csv", "time,time,x\n0,1,2\n0.1,3,4\n").unwrap();
        assert_eq!(ToolData::from_binary("05", "x.bin", &d.to_binary()).unwrap(), d);
    }

    #[test]
    fn split_parts_merge_back_into_the_same_data() {
        let csv =
            "time,altitudeMsl_ft,eulerAngle_deg_Yaw,mach\n0.0,30000.0,90.0,0.5\n0.1,29999.84,90.1,0.51\n";
        let d = ToolData::parse("05", "a.csv", csv).unwrap();
        let (first, rest) = d.split(&["eulerAngle_deg_Yaw", "latitude_deg"]);
        assert_eq!(first.columns.len(), 1);
        assert_eq!(rest.columns.len(), 2);
        let mut back = ToolData::from_binary("05", "a.bin", &first.to_binary()).unwrap();
        back.merge(
            ToolData::from_binary("05", "a.more.bin", &rest.to_binary()).unwrap(),
            "a",
        )
        .unwrap();
        // The same columns and values (the merged order is first part, then the rest).
        for c in &d.columns {
            assert_eq!(back.column_def(&c.name), Some(c), "{}", c.name);
        }
        assert_eq!(back.columns.len(), d.columns.len());
        // Merging a part twice adds nothing.
        let before = back.clone();
        back.merge(rest.clone(), "a").unwrap();
        assert_eq!(back, before);
        // Parts of different files are refused.
        let other = ToolData::parse("05", "b.csv", "time,mach\n0.0,0.5\n0.2,0.51\n").unwrap();
        let e = back.clone().merge(other, "a").unwrap_err().to_string();
        assert!(e.contains("different times"), "{e}");
        let e = back
            .merge(
                ToolData {
                    tool: "04".into(),
                    ..rest
                },
                "a",
            )
            .unwrap_err()
            .to_string();
        assert!(e.contains("sim 04"), "{e}");
    }

    #[test]
    fn damaged_binary_data_is_refused_with_a_reason() {
        let b = ToolData::parse("01", "a.csv", "time,altitudeMsl_ft\n0,1\n1,2\n")
            .unwrap()
            .to_binary();
        let e = |bytes: &[u8]| {
            ToolData::from_binary("01", "a.bin", bytes)
                .unwrap_err()
                .to_string()
        };
        assert!(e(b"ALOFTTD0rest").contains("signature"));
        assert!(e(&b[..b.len() - 1]).contains("bytes of data"));
        let mut long = b.clone();
        long.push(0);
        assert!(e(&long).contains("bytes of data"));
        let mut bad_header = b.clone();
        bad_header[12] = b'[';
        assert!(e(&bad_header).contains("header"));
        let nan = ToolData::new("01", vec![0.0, 1.0], vec![("x".into(), vec![1.0, f64::NAN])]).to_binary();
        assert!(
            e(&nan).contains("row 2: 'x' is not a finite number"),
            "{}",
            e(&nan)
        );
        let back = ToolData::new("01", vec![1.0, 0.0], vec![("x".into(), vec![1.0, 2.0])]).to_binary();
        assert!(e(&back).contains("time goes backwards"));
        let twice = ToolData::new(
            "01",
            vec![0.0],
            vec![("x".into(), vec![1.0]), ("x".into(), vec![2.0])],
        )
        .to_binary();
        assert!(e(&twice).contains("repeated"));
    }
}

//! Content codings of cached bodies: choosing one from `Accept-Encoding`, and compressing once
//! per cache entry (gzip, brotli), so that a cache hit costs no compression.

use std::io::Write;

use axum::http::{HeaderMap, header};

use super::cache::Encoding;

/// Bodies shorter than this are sent as they are.
pub const MIN_COMPRESSED_LEN: usize = 256;

/// The items of an `Accept`-style list with their quality values (RFC 9110 §12.4.2), in the
/// client's order: `"text/csv;q=0.5, */*"` gives `("text/csv", 0.5)`, `("*/*", 1.0)`. Names are
/// lower-cased; a missing or unreadable `q` is 1.
pub fn weighted(list: &str) -> impl Iterator<Item = (String, f32)> + '_ {
    list.split(',').map(|item| {
        let mut parts = item.split(';');
        let name = parts.next().unwrap_or("").trim().to_ascii_lowercase();
        let q = parts
            .filter_map(|p| {
                p.trim()
                    .strip_prefix("q=")
                    .and_then(|q| q.parse::<f32>().ok())
            })
            .next()
            .unwrap_or(1.0);
        (name, q)
    })
}

/// The coding to send: brotli if accepted, else gzip, else identity (`q=0` refuses one).
pub fn negotiate(headers: &HeaderMap) -> Encoding {
    let mut best = Encoding::Identity;
    for value in headers.get_all(header::ACCEPT_ENCODING) {
        let Ok(value) = value.to_str() else { continue };
        for (name, q) in weighted(value) {
            if q <= 0.0 {
                continue;
            }
            match name.as_str() {
                "br" => best = Encoding::Brotli,
                "gzip" | "x-gzip" if best == Encoding::Identity => best = Encoding::Gzip,
                _ => {}
            }
        }
    }
    best
}

/// `body` in `encoding` (identity returns it unchanged).
pub fn compress(body: &[u8], encoding: Encoding) -> Vec<u8> {
    match encoding {
        Encoding::Identity => body.to_vec(),
        Encoding::Gzip => {
            let mut encoder = flate2::write::GzEncoder::new(
                Vec::with_capacity(body.len() / 3),
                flate2::Compression::default(),
            );
            encoder
                .write_all(body)
                .expect("writing to a Vec cannot fail");
            encoder.finish().expect("writing to a Vec cannot fail")
        }
        Encoding::Brotli => {
            let mut out = Vec::with_capacity(body.len() / 3);
            {
                // Quality 6 of 11, window 2^22: made once per entry, sent many times.
                let mut writer = brotli::CompressorWriter::new(&mut out, 4096, 6, 22);
                writer
                    .write_all(body)
                    .expect("writing to a Vec cannot fail");
            }
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::http::HeaderValue;
    use std::io::Read;

    fn accepting(value: &str) -> HeaderMap {
        let mut headers = HeaderMap::new();
        headers.insert(
            header::ACCEPT_ENCODING,
            HeaderValue::from_str(value).unwrap(),
        );
        headers
    }

    #[test]
    fn brotli_is_preferred_then_gzip_and_q_zero_refuses() {
        assert_eq!(negotiate(&HeaderMap::new()), Encoding::Identity);
        assert_eq!(negotiate(&accepting("gzip, deflate, br")), Encoding::Brotli);
        assert_eq!(negotiate(&accepting("gzip")), Encoding::Gzip);
        assert_eq!(negotiate(&accepting("br;q=0, gzip;q=0.5")), Encoding::Gzip);
        assert_eq!(negotiate(&accepting("identity")), Encoding::Identity);
    }

    #[test]
    fn compressed_bodies_decompress_to_the_original() {
        let body = "0.11816375169780638,".repeat(500);
        let gzip = compress(body.as_bytes(), Encoding::Gzip);
        let mut text = String::new();
        flate2::read::GzDecoder::new(gzip.as_slice())
            .read_to_string(&mut text)
            .unwrap();
        assert_eq!(text, body);
        let br = compress(body.as_bytes(), Encoding::Brotli);
        let mut text = String::new();
        brotli::Decompressor::new(br.as_slice(), 4096)
            .read_to_string(&mut text)
            .unwrap();
        assert_eq!(text, body);
        assert!(br.len() < body.len() / 10);
    }
}

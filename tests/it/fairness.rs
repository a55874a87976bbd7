//! Fair and complete under load, on the real binary over real sockets (the short versions of the
//! load figures of BENCHMARKS.md, which `benches/http/flood.py` measures): counts, not latencies.
//!
//! - **The flood**: a heavy client from 127.0.0.2 holding eight connections of distinct
//!   500-point sweeps back to back (ignoring `Retry-After`), and a light client from 127.0.0.1
//!   sending small distinct `/solve`s one at a time. The light client gets at least 99 % 200s,
//!   the heavy one 200s and 429s (each 429 with `Retry-After` and the `RateLimit` fields; 503s
//!   only while it was alone), and every 200 is complete.
//! - **The largest sweeps at once**: sixteen clients each post a large streamed sweep (with
//!   trajectories) at once, against a short deadline; each gets a 503 before its head or a
//!   complete 200, at least one is complete, and `/metrics` counts no answer cut.

use crate::common;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

struct Server(Child);

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A TCP connection to `address` from the loopback address `source` (any port).
fn connect_from(source: &str, address: &str) -> TcpStream {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_io()
        .build()
        .unwrap();
    let stream = runtime.block_on(async {
        let socket = tokio::net::TcpSocket::new_v4().unwrap();
        socket.bind(format!("{source}:0").parse().unwrap()).unwrap();
        let stream = socket.connect(address.parse().unwrap()).await.unwrap();
        stream.into_std().unwrap()
    });
    stream.set_nonblocking(false).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(300)))
        .unwrap();
    stream
}

/// One answer: its status, headers (lower-case names), body length and whether the body was
/// complete (its length, or a chunked body's last chunk).
#[derive(Debug)]
struct Answer {
    status: u16,
    headers: Vec<(String, String)>,
    length: usize,
    complete: bool,
}

impl Answer {
    fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }
}

/// A keep-alive HTTP/1.1 client on one connection.
struct Client {
    reader: BufReader<TcpStream>,
    writer: TcpStream,
}

impl Client {
    fn new(source: &str, address: &str) -> Self {
        let stream = connect_from(source, address);
        Client {
            writer: stream.try_clone().unwrap(),
            reader: BufReader::new(stream),
        }
    }

    fn post(&mut self, path: &str, body: &str) -> std::io::Result<Answer> {
        write!(
            self.writer,
            "POST {path} HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
            body.len()
        )?;
        self.read_answer()
    }

    fn get(&mut self, path: &str) -> std::io::Result<(Answer, Vec<u8>)> {
        write!(self.writer, "GET {path} HTTP/1.1\r\nHost: x\r\n\r\n")?;
        let mut body = Vec::new();
        let answer = self.read(&mut body)?;
        Ok((answer, body))
    }

    fn read_answer(&mut self) -> std::io::Result<Answer> {
        self.read(&mut std::io::sink())
    }

    fn read(&mut self, body: &mut dyn Write) -> std::io::Result<Answer> {
        let mut line = String::new();
        self.reader.read_line(&mut line)?;
        let status: u16 = line
            .get(9..12)
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| std::io::Error::other(format!("no status line: {line:?}")))?;
        let mut headers = Vec::new();
        loop {
            line.clear();
            self.reader.read_line(&mut line)?;
            let trimmed = line.trim_end();
            if trimmed.is_empty() {
                break;
            }
            if let Some((name, value)) = trimmed.split_once(':') {
                headers.push((name.trim().to_ascii_lowercase(), value.trim().to_string()));
            }
        }
        let mut answer = Answer {
            status,
            headers,
            length: 0,
            complete: false,
        };
        if answer.header("transfer-encoding") == Some("chunked") {
            let mut buffer = vec![0u8; 1 << 16];
            loop {
                line.clear();
                if self.reader.read_line(&mut line).unwrap_or(0) == 0 {
                    return Ok(answer);
                }
                let Ok(size) = usize::from_str_radix(line.trim(), 16) else {
                    return Ok(answer);
                };
                if size == 0 {
                    line.clear();
                    let _ = self.reader.read_line(&mut line);
                    answer.complete = true;
                    return Ok(answer);
                }
                let mut left = size;
                while left > 0 {
                    let n = left.min(buffer.len());
                    if self.reader.read_exact(&mut buffer[..n]).is_err() {
                        return Ok(answer);
                    }
                    body.write_all(&buffer[..n])?;
                    left -= n;
                }
                answer.length += size;
                line.clear();
                if self.reader.read_line(&mut line).unwrap_or(0) == 0 {
                    return Ok(answer);
                }
            }
        }
        let length: usize = answer
            .header("content-length")
            .and_then(|v| v.parse().ok())
            .unwrap_or(0);
        let mut bytes = vec![0u8; length];
        if self.reader.read_exact(&mut bytes).is_ok() {
            body.write_all(&bytes)?;
            answer.length = length;
            answer.complete = true;
        }
        Ok(answer)
    }
}

#[test]
fn under_a_flood_of_sweeps_from_one_address_a_light_client_from_another_is_served() {
    let _heavy = common::heavy();
    let (child, address) = common::spawn_server(
        &["--concurrency", "8", "--cache-bytes", "0"],
        "warn",
        Stdio::null(),
    );
    let _server = Server(child);
    let stop = AtomicBool::new(false);
    let (light, heavy) = std::thread::scope(|scope| {
        let heavy: Vec<_> = (0..8)
            .map(|connection| {
                let (address, stop) = (address.clone(), &stop);
                scope.spawn(move || {
                    let mut client = Client::new("127.0.0.2", &address);
                    let mut answers = Vec::new();
                    let mut n = 0;
                    while !stop.load(Ordering::SeqCst) {
                        n += 1;
                        let body = format!(
                            r#"{{"params": {{"mass": {}}}, "vary": [{{"parameter": "foot_separation", "start": 0.7, "stop": 1.2, "steps": 500}}]}}"#,
                            60.0 + (connection * 100_000 + n) as f64 * 1e-6
                        );
                        answers.push(client.post("/sweep", &body).unwrap());
                    }
                    answers
                })
            })
            .collect();
        // The flood first, alone, holding every run it may.
        std::thread::sleep(Duration::from_secs(2));
        let mut client = Client::new("127.0.0.1", &address);
        let mut light = Vec::new();
        let started = Instant::now();
        let mut n = 0;
        while started.elapsed() < Duration::from_secs(8) {
            n += 1;
            let body = format!(
                r#"{{"params": {{"foot_separation": {}}}, "samples": 11}}"#,
                0.8 + n as f64 * 1e-9
            );
            light.push(client.post("/solve", &body).unwrap());
        }
        stop.store(true, Ordering::SeqCst);
        let heavy: Vec<Answer> = heavy.into_iter().flat_map(|h| h.join().unwrap()).collect();
        (light, heavy)
    });
    let count = |answers: &[Answer], status: u16| {
        answers
            .iter()
            .filter(|a| a.status == status && a.complete)
            .count()
    };
    let light_ok = count(&light, 200);
    let (heavy_ok, heavy_over) = (count(&heavy, 200), count(&heavy, 429));
    eprintln!(
        "light: {light_ok} x 200 of {}; heavy: {heavy_ok} x 200, {heavy_over} x 429, {} other",
        light.len(),
        heavy.len() - heavy_ok - heavy_over
    );
    assert!(
        light.len() >= 20,
        "the light client sent only {}",
        light.len()
    );
    assert!(
        light_ok * 100 >= light.len() * 99,
        "light client: {light_ok} x 200 of {}: {:?}",
        light.len(),
        light
            .iter()
            .filter(|a| a.status != 200)
            .take(5)
            .collect::<Vec<_>>()
    );
    assert!(heavy_ok > 0, "the flood got no answer");
    assert!(heavy_over > 0, "the flood was never refused");
    // 200s, 429s and, for the seconds it was alone (its share then the whole service), 503s.
    let heavy_full = count(&heavy, 503);
    assert_eq!(heavy_ok + heavy_over + heavy_full, heavy.len());
    for over in heavy.iter().filter(|a| a.status == 429) {
        assert_eq!(over.header("retry-after"), Some("1"), "{over:?}");
        let policy = over.header("ratelimit-policy").unwrap();
        assert!(policy.starts_with("\"work\";q="), "{policy}");
        let limit = over.header("ratelimit").unwrap();
        assert!(limit.starts_with("\"work\";r="), "{limit}");
    }
}

#[test]
fn of_sixteen_large_sweeps_at_once_each_is_refused_before_its_head_or_complete() {
    let _heavy = common::heavy();
    // A short deadline, and a stream rate for an unoptimised build (the tests' own), so that
    // without the reservation the sweeps admitted together would pass the deadline mid-body.
    let (child, address) = common::spawn_server(
        &[
            "--cache-bytes",
            "0",
            "--deadline-ms",
            "4000",
            "--stream-rate",
            "8000000",
        ],
        "warn",
        Stdio::null(),
    );
    let _server = Server(child);
    let answers: Vec<Answer> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..16)
            .map(|i| {
                let address = address.clone();
                scope.spawn(move || {
                    let body = format!(
                        r#"{{"vary": [{{"parameter": "foot_separation", "start": 0.7, "stop": {}, "steps": 4}}], "include_trajectories": true, "samples": 10000}}"#,
                        1.4 + i as f64 * 1e-9
                    );
                    Client::new("127.0.0.1", &address)
                        .post("/sweep", &body)
                        .unwrap()
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let complete = answers
        .iter()
        .filter(|a| a.status == 200 && a.complete)
        .count();
    let refused = answers.iter().filter(|a| a.status == 503).count();
    eprintln!(
        "{complete} complete 200s ({} bytes each), {refused} x 503",
        answers
            .iter()
            .find(|a| a.status == 200)
            .map_or(0, |a| a.length)
    );
    assert!(complete > 0, "none admitted: {answers:?}");
    assert_eq!(complete + refused, 16, "{answers:?}");
    for answer in answers.iter().filter(|a| a.status == 503) {
        assert!(answer.complete, "a 503 is whole: {answer:?}");
    }
    let (_, metrics) = Client::new("127.0.0.1", &address).get("/metrics").unwrap();
    let metrics = String::from_utf8(metrics).unwrap();
    for reason in ["deadline", "error", "client_closed", "write_stalled"] {
        let line = format!("double_support_answers_cut_total{{reason=\"{reason}\"}} 0\n");
        assert!(metrics.contains(&line), "{line}{metrics}");
    }
}

#[test]
fn an_answer_cut_after_its_head_is_logged_with_its_request_id_and_counted() {
    let _heavy = common::heavy();
    // The reservation trusts any stream here (a huge rate), so that one admitted passes the
    // short deadline mid-body: the case the reservation is there to prevent.
    let (mut child, address) = common::spawn_server(
        &[
            "--cache-bytes",
            "0",
            "--deadline-ms",
            "100",
            "--stream-rate",
            "1000000000000",
        ],
        "warn",
        Stdio::piped(),
    );
    let body = r#"{"vary": [{"parameter": "foot_separation", "start": 0.7, "stop": 1.4, "steps": 200}], "include_trajectories": true, "samples": 10000}"#;
    let post = |id: &str, read: Option<usize>| {
        let mut stream = connect_from("127.0.0.1", &address);
        write!(
            stream,
            "POST /sweep HTTP/1.1\r\nHost: x\r\nX-Request-Id: {id}\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
            body.len()
        )
        .unwrap();
        let mut buffer = vec![0u8; 1 << 16];
        let mut total = 0;
        let mut head = Vec::new();
        loop {
            match stream.read(&mut buffer) {
                Ok(0) | Err(_) => break,
                Ok(n) => {
                    if head.len() < 12 {
                        head.extend_from_slice(&buffer[..n.min(12)]);
                    }
                    total += n;
                    if read.is_some_and(|r| total >= r) {
                        break;
                    }
                }
            }
        }
        (String::from_utf8_lossy(&head).to_string(), total)
    };
    // Read to the end: the deadline, ten times over (`stream::OVERRUN`, 1 s), stops the
    // computation mid-body (the largest legal sweep, 840 MB: several seconds of compute even with
    // the test build's optimised solver and writer).
    let (head, _) = post("cut-by-the-deadline", None);
    assert!(head.starts_with("HTTP/1.1 200"), "{head}");
    // Hang up after 64 KiB: the client closed.
    let (head, _) = post("cut-by-the-client", Some(1 << 16));
    assert!(head.starts_with("HTTP/1.1 200"), "{head}");
    std::thread::sleep(Duration::from_millis(500));
    let (_, metrics) = Client::new("127.0.0.1", &address).get("/metrics").unwrap();
    let metrics = String::from_utf8(metrics).unwrap();
    assert!(
        metrics.contains("double_support_answers_cut_total{reason=\"deadline\"} 1\n"),
        "{metrics}"
    );
    assert!(
        metrics.contains("double_support_answers_cut_total{reason=\"client_closed\"} 1\n"),
        "{metrics}"
    );
    // The first passed its deadline after its head, was let go on (`stream::OVERRUN`), then cut.
    let overran = metrics
        .lines()
        .find_map(|l| l.strip_prefix("double_support_streams_overran_total "))
        .and_then(|v| v.parse::<u64>().ok())
        .unwrap_or_else(|| panic!("{metrics}"));
    assert!(overran >= 1, "{metrics}");
    let _ = child.kill();
    let _ = child.wait();
    let mut log = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut log)
        .unwrap();
    for (id, reason) in [
        ("cut-by-the-deadline", "reason=\"deadline\""),
        ("cut-by-the-client", "reason=\"client_closed\""),
    ] {
        let line = log
            .lines()
            .find(|l| l.contains("an answer was cut after its head") && l.contains(id))
            .unwrap_or_else(|| panic!("no log line for {id}: {log}"));
        assert!(
            line.contains(reason) && line.contains("bytes_sent="),
            "{line}"
        );
    }
}

//! Bearing sources, each on its own thread: KrakenSDR over HTTP (poll `DOA_value.html`,
//! one new line per new timestamp), or a line stream over stdin, TCP (lob connects) or UDP
//! (lob listens). Every raw line is handed over as it arrived, unparsed: the loop parses
//! it, logs it and lives on past a bad one.

use crate::http::{self, HttpUrl};
use std::io::{BufRead, BufReader};
use std::net::{TcpStream, UdpSocket};
use std::str::FromStr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

/// Where the bearings come from (`--bearings`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SourceSpec {
    /// `kraken:http://HOST:PORT`: poll `http://HOST:PORT/DOA_value.html`.
    Kraken(HttpUrl),
    /// `tcp:HOST:PORT`: connect and read lines.
    Tcp(String),
    /// `udp:HOST:PORT`: listen there; each datagram holds one or more lines.
    Udp(String),
    /// `stdin`: read lines from standard input.
    Stdin,
}

impl SourceSpec {
    /// Is it KrakenSDR output (else the generic line format)?
    #[must_use]
    pub fn is_kraken(&self) -> bool {
        matches!(self, SourceSpec::Kraken(_))
    }
}

impl FromStr for SourceSpec {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        if s == "stdin" || s == "-" {
            return Ok(SourceSpec::Stdin);
        }
        let hostport = |rest: &str| -> Result<String, String> {
            match rest.rsplit_once(':') {
                Some((h, p)) if !h.is_empty() && p.parse::<u16>().is_ok() => Ok(rest.to_string()),
                _ => Err(format!("`{s}`: expected HOST:PORT after the scheme")),
            }
        };
        if let Some(url) = s.strip_prefix("kraken:") {
            let mut u = HttpUrl::parse(url)?;
            if u.path == "/" {
                u.path = "/DOA_value.html".to_string();
            }
            return Ok(SourceSpec::Kraken(u));
        }
        if let Some(rest) = s.strip_prefix("tcp:") {
            return Ok(SourceSpec::Tcp(hostport(rest)?));
        }
        if let Some(rest) = s.strip_prefix("udp:") {
            return Ok(SourceSpec::Udp(hostport(rest)?));
        }
        Err(format!(
            "`{s}`: expected kraken:http://HOST:PORT, tcp:HOST:PORT, udp:HOST:PORT or stdin"
        ))
    }
}

/// What a source hands over.
#[derive(Debug, Clone, PartialEq)]
pub enum SourceEvent {
    /// One raw line, as received (line break removed).
    Line(String),
    /// The source could not read (it keeps trying); the message says why.
    Problem(String),
    /// The stream ended (stdin closed).
    Ended,
}

/// Starts `spec` on its own thread; `emit` receives every event (and returns false when
/// the loop has gone). `poll` is the KrakenSDR polling period. The thread ends when
/// `stop` is set.
pub fn spawn<F>(
    spec: SourceSpec,
    poll: Duration,
    stop: Arc<AtomicBool>,
    mut emit: F,
) -> std::io::Result<JoinHandle<()>>
where
    F: FnMut(SourceEvent) -> bool + Send + 'static,
{
    // The UDP socket is bound here, so a busy port is an error of the command.
    let udp = match &spec {
        SourceSpec::Udp(addr) => {
            let s = UdpSocket::bind(addr)?;
            s.set_read_timeout(Some(Duration::from_millis(100)))?;
            Some(s)
        }
        _ => None,
    };
    std::thread::Builder::new()
        .name("lob-bearings".to_string())
        .spawn(move || match spec {
            SourceSpec::Kraken(url) => poll_kraken(&url, poll, &stop, &mut emit),
            SourceSpec::Tcp(addr) => read_tcp(&addr, &stop, &mut emit),
            SourceSpec::Udp(_) => {
                if let Some(s) = udp {
                    read_udp(&s, &stop, &mut emit);
                }
            }
            SourceSpec::Stdin => {
                let stdin = std::io::stdin();
                read_lines(stdin.lock(), &stop, &mut emit);
                let _ = emit(SourceEvent::Ended);
            }
        })
}

/// The epoch-ms field of a KrakenSDR line (its first field).
fn kraken_stamp(line: &str) -> &str {
    line.split(',').next().unwrap_or("").trim()
}

fn poll_kraken<F: FnMut(SourceEvent) -> bool>(
    url: &HttpUrl,
    poll: Duration,
    stop: &AtomicBool,
    emit: &mut F,
) {
    let mut last_stamp = String::new();
    let mut failing = false;
    while !stop.load(Ordering::Relaxed) {
        match http::get(url, Duration::from_secs(2)) {
            Ok(body) => {
                failing = false;
                for line in body.lines().map(str::trim).filter(|l| !l.is_empty()) {
                    // The page is re-read every poll: a line whose timestamp was seen is
                    // the same DoA again.
                    let stamp = kraken_stamp(line);
                    if stamp == last_stamp {
                        continue;
                    }
                    last_stamp = stamp.to_string();
                    if !emit(SourceEvent::Line(line.to_string())) {
                        return;
                    }
                }
            }
            Err(e) => {
                if !failing
                    && !emit(SourceEvent::Problem(format!(
                        "GET {}{}: {e}",
                        url.authority, url.path
                    )))
                {
                    return;
                }
                failing = true;
            }
        }
        std::thread::sleep(poll);
    }
}

fn read_lines<R: BufRead, F: FnMut(SourceEvent) -> bool>(r: R, stop: &AtomicBool, emit: &mut F) {
    for line in r.lines() {
        if stop.load(Ordering::Relaxed) {
            return;
        }
        match line {
            Ok(l) => {
                if !emit(SourceEvent::Line(l.trim_end_matches('\r').to_string())) {
                    return;
                }
            }
            Err(e) => {
                let _ = emit(SourceEvent::Problem(e.to_string()));
                return;
            }
        }
    }
}

fn read_tcp<F: FnMut(SourceEvent) -> bool>(addr: &str, stop: &AtomicBool, emit: &mut F) {
    while !stop.load(Ordering::Relaxed) {
        match TcpStream::connect(addr) {
            Ok(s) => {
                read_lines(BufReader::new(s), stop, emit);
                if !emit(SourceEvent::Problem(format!(
                    "tcp:{addr}: the stream closed; reconnecting"
                ))) {
                    return;
                }
            }
            Err(e) => {
                if !emit(SourceEvent::Problem(format!("tcp:{addr}: {e}; retrying"))) {
                    return;
                }
            }
        }
        std::thread::sleep(Duration::from_millis(500));
    }
}

fn read_udp<F: FnMut(SourceEvent) -> bool>(s: &UdpSocket, stop: &AtomicBool, emit: &mut F) {
    let mut buf = vec![0u8; 65_536];
    while !stop.load(Ordering::Relaxed) {
        match s.recv(&mut buf) {
            Ok(n) => {
                let text = String::from_utf8_lossy(&buf[..n]);
                for l in text.lines().filter(|l| !l.trim().is_empty()) {
                    if !emit(SourceEvent::Line(l.trim_end_matches('\r').to_string())) {
                        return;
                    }
                }
            }
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) => {}
            Err(e) => {
                if !emit(SourceEvent::Problem(e.to_string())) {
                    return;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_and_bad_ones_say_why() {
        assert_eq!("stdin".parse::<SourceSpec>().unwrap(), SourceSpec::Stdin);
        assert_eq!(
            "tcp:127.0.0.1:9000".parse::<SourceSpec>().unwrap(),
            SourceSpec::Tcp("127.0.0.1:9000".to_string())
        );
        match "kraken:http://10.0.0.2:8081".parse::<SourceSpec>().unwrap() {
            SourceSpec::Kraken(u) => assert_eq!(u.path, "/DOA_value.html"),
            other => panic!("{other:?}"),
        }
        assert!("udp:nowhere"
            .parse::<SourceSpec>()
            .unwrap_err()
            .contains("HOST:PORT"));
        assert!("ftp:x".parse::<SourceSpec>().is_err());
    }

    #[test]
    fn udp_datagrams_become_lines() {
        let stop = Arc::new(AtomicBool::new(false));
        let (tx, rx) = std::sync::mpsc::channel();
        let probe = UdpSocket::bind("127.0.0.1:0").unwrap();
        let addr = probe.local_addr().unwrap();
        drop(probe);
        let h = spawn(
            SourceSpec::Udp(addr.to_string()),
            Duration::from_millis(10),
            stop.clone(),
            move |e| tx.send(e).is_ok(),
        )
        .unwrap();
        let out = UdpSocket::bind("127.0.0.1:0").unwrap();
        out.send_to(b"1,2,north\n3,4,north\n", addr).unwrap();
        let a = rx.recv_timeout(Duration::from_secs(2)).unwrap();
        let b = rx.recv_timeout(Duration::from_secs(2)).unwrap();
        assert_eq!(a, SourceEvent::Line("1,2,north".to_string()));
        assert_eq!(b, SourceEvent::Line("3,4,north".to_string()));
        stop.store(true, Ordering::Relaxed);
        h.join().unwrap();
    }
}

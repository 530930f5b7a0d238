//! A minimal HTTP/1.1 `GET` over a plain TCP socket: what polling a KrakenSDR's
//! `DOA_value.html` needs (no TLS, no redirects; `Content-Length`, chunked or
//! read-to-close bodies), with a timeout on every step.

use std::io::{Read, Write};
use std::net::{TcpStream, ToSocketAddrs};
use std::time::Duration;

/// An `http://HOST:PORT/PATH` address split into its host-and-port and its path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HttpUrl {
    /// `HOST:PORT` (port 80 when the URL has none).
    pub authority: String,
    /// The path, starting with `/`.
    pub path: String,
}

impl HttpUrl {
    /// Parses `http://HOST[:PORT][/PATH]`.
    pub fn parse(url: &str) -> Result<Self, String> {
        let rest = url
            .strip_prefix("http://")
            .ok_or_else(|| format!("`{url}`: only http:// URLs are read"))?;
        let (authority, path) = match rest.find('/') {
            Some(i) => (&rest[..i], &rest[i..]),
            None => (rest, "/"),
        };
        if authority.is_empty() {
            return Err(format!("`{url}`: no host"));
        }
        let authority = if authority.contains(':') {
            authority.to_string()
        } else {
            format!("{authority}:80")
        };
        Ok(HttpUrl {
            authority,
            path: path.to_string(),
        })
    }
}

fn io_err(e: std::io::Error) -> String {
    e.to_string()
}

/// `GET url` and return the body as text; an error for anything but status 200.
pub fn get(url: &HttpUrl, timeout: Duration) -> Result<String, String> {
    let addr = url
        .authority
        .to_socket_addrs()
        .map_err(io_err)?
        .next()
        .ok_or_else(|| format!("{}: no address", url.authority))?;
    let mut s = TcpStream::connect_timeout(&addr, timeout).map_err(io_err)?;
    s.set_read_timeout(Some(timeout)).map_err(io_err)?;
    s.set_write_timeout(Some(timeout)).map_err(io_err)?;
    let host = url.authority.split(':').next().unwrap_or("");
    // The whole request in one write: a server that reads it once and closes must not find
    // half of it still unread (the close would then reset the connection).
    let request = format!(
        "GET {} HTTP/1.1\r\nHost: {host}\r\nUser-Agent: lob-live\r\nAccept: */*\r\nConnection: close\r\n\r\n",
        url.path
    );
    s.write_all(request.as_bytes()).map_err(io_err)?;
    let mut raw = Vec::new();
    s.read_to_end(&mut raw).map_err(io_err)?;
    let text = String::from_utf8_lossy(&raw);
    let (head, body) = text
        .split_once("\r\n\r\n")
        .ok_or_else(|| "no HTTP header in the answer".to_string())?;
    let mut lines = head.lines();
    let status = lines.next().unwrap_or("");
    let code = status.split_whitespace().nth(1).unwrap_or("");
    if code != "200" {
        return Err(format!("HTTP status `{status}`"));
    }
    let chunked = lines.any(|l| {
        let l = l.to_ascii_lowercase();
        l.starts_with("transfer-encoding:") && l.contains("chunked")
    });
    Ok(if chunked {
        dechunk(body)?
    } else {
        body.to_string()
    })
}

/// Decodes a chunked body.
fn dechunk(mut body: &str) -> Result<String, String> {
    let mut out = String::new();
    loop {
        let (size, rest) = body
            .split_once("\r\n")
            .ok_or_else(|| "truncated chunked body".to_string())?;
        let n = usize::from_str_radix(size.split(';').next().unwrap_or("").trim(), 16)
            .map_err(|_| format!("bad chunk size `{size}`"))?;
        if n == 0 {
            return Ok(out);
        }
        let chunk = rest.get(..n).ok_or_else(|| "truncated chunk".to_string())?;
        out.push_str(chunk);
        body = rest.get(n..).unwrap_or("").trim_start_matches("\r\n");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn urls_split_into_authority_and_path() {
        let u = HttpUrl::parse("http://127.0.0.1:8081/DOA_value.html").unwrap();
        assert_eq!(u.authority, "127.0.0.1:8081");
        assert_eq!(u.path, "/DOA_value.html");
        assert_eq!(
            HttpUrl::parse("http://kraken").unwrap().authority,
            "kraken:80"
        );
        assert!(HttpUrl::parse("https://x").is_err());
    }

    #[test]
    fn a_chunked_body_is_decoded() {
        assert_eq!(
            dechunk("4\r\nabcd\r\n2\r\nef\r\n0\r\n\r\n").unwrap(),
            "abcdef"
        );
        assert!(dechunk("zz\r\n").is_err());
    }

    #[test]
    fn a_get_against_a_local_server_returns_the_body() {
        let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let port = listener.local_addr().unwrap().port();
        let server = std::thread::spawn(move || {
            let (mut c, _) = listener.accept().unwrap();
            // Read the whole request head before answering and closing.
            let mut request = Vec::new();
            let mut buf = [0u8; 512];
            while !request.windows(4).any(|w| w == b"\r\n\r\n") {
                let n = c.read(&mut buf).unwrap();
                assert!(n > 0, "the request ended before its blank line");
                request.extend_from_slice(&buf[..n]);
            }
            assert!(request.starts_with(b"GET /DOA_value.html HTTP/1.1\r\n"));
            c.write_all(b"HTTP/1.0 200 OK\r\nContent-Length: 5\r\n\r\nhello")
                .unwrap();
        });
        let u = HttpUrl::parse(&format!("http://127.0.0.1:{port}/DOA_value.html")).unwrap();
        assert_eq!(get(&u, Duration::from_secs(2)).unwrap(), "hello");
        server.join().unwrap();
    }
}

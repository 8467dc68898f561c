//! Reaching a running viewer.
//!
//! Rerun's gRPC client keeps retrying an unreachable viewer, and once its queue is full every
//! send (and the stream's shutdown) blocks until a viewer appears. So before streaming, the
//! recorder checks that something listens at the URL's address, and reports a clear error if not.

use std::net::{TcpStream, ToSocketAddrs};
use std::time::Duration;

use rerun::external::re_uri::RedapUri;

use crate::error::RecordError;

/// How long to wait for the viewer's port to accept a connection.
const PROBE_TIMEOUT: Duration = Duration::from_secs(2);

/// Checks that `url` is a Rerun `/proxy` URL and that its host accepts TCP connections.
pub(crate) fn probe_viewer(url: &str) -> Result<(), RecordError> {
    let fail = |detail: String| RecordError::Connect {
        url: url.to_string(),
        detail,
    };
    let uri: RedapUri = url
        .parse()
        .map_err(|e| fail(format!("not a Rerun URL: {e}")))?;
    let RedapUri::Proxy(proxy) = uri else {
        return Err(fail(
            "not a viewer URL (expected rerun+http://HOST:PORT/proxy)".into(),
        ));
    };
    let address = format!("{}:{}", proxy.origin.host, proxy.origin.port);
    let addrs = address
        .to_socket_addrs()
        .map_err(|e| fail(format!("cannot resolve {address}: {e}")))?;
    let mut last = None;
    for addr in addrs {
        match TcpStream::connect_timeout(&addr, PROBE_TIMEOUT) {
            Ok(_) => return Ok(()),
            Err(e) => last = Some(e),
        }
    }
    let why = last.map_or_else(|| "no address".to_string(), |e| e.to_string());
    Err(fail(format!(
        "no Rerun viewer is listening at {address} ({why}); start one with `rerun`"
    )))
}

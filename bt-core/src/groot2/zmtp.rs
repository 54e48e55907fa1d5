//! The part of ZMTP 3 (ZeroMQ's wire protocol, rfc.zeromq.org/spec/23) a Groot2 server
//! speaks: the greeting, the NULL security handshake, and frames, for a REP or PUB socket.

use std::io::{self, Read, Write};

/// Largest frame accepted from a client: Groot2's requests are a few bytes.
const MAX_FRAME: u64 = 64 * 1024;
/// Most frames in one message (a REQ envelope, a header, a payload).
const MAX_FRAMES: usize = 16;

const FLAG_MORE: u8 = 0x01;
const FLAG_LONG: u8 = 0x02;
const FLAG_COMMAND: u8 = 0x04;

fn invalid(message: &str) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidData, message.to_string())
}

/// Sends our greeting and READY, and checks the peer's: `socket_type` is ours ("REP",
/// "PUB"), `peer_types` what we accept from the other side.
pub(crate) fn handshake<S: Read + Write>(
    stream: &mut S,
    socket_type: &str,
    peer_types: &[&str],
) -> io::Result<()> {
    let mut greeting = [0u8; 64];
    greeting[0] = 0xFF;
    greeting[9] = 0x7F;
    greeting[10] = 3; // version 3.0
    greeting[12..16].copy_from_slice(b"NULL");
    stream.write_all(&greeting)?;
    let mut peer = [0u8; 64];
    stream.read_exact(&mut peer)?;
    if peer[0] != 0xFF || peer[9] & 1 != 1 || peer[10] < 3 {
        return Err(invalid("not a ZMTP 3 peer"));
    }
    if &peer[12..16] != b"NULL" || peer[16..32].iter().any(|&b| b != 0) {
        return Err(invalid("only the NULL security mechanism is supported"));
    }
    let mut ready = vec![5u8];
    ready.extend_from_slice(b"READY");
    ready.push(11);
    ready.extend_from_slice(b"Socket-Type");
    ready.extend_from_slice(&(socket_type.len() as u32).to_be_bytes());
    ready.extend_from_slice(socket_type.as_bytes());
    write_frame(stream, &ready, FLAG_COMMAND)?;
    let (flags, body) = read_frame(stream)?;
    if flags & FLAG_COMMAND == 0 || body.first() != Some(&5) || body.get(1..6) != Some(b"READY") {
        return Err(invalid("expected the peer's READY command"));
    }
    let peer_type = property(&body[6..], "Socket-Type").unwrap_or_default();
    if !peer_types.iter().any(|t| t.as_bytes() == peer_type) {
        return Err(invalid("unexpected peer socket type"));
    }
    stream.flush()
}

/// A property of a READY command's metadata.
fn property<'a>(mut props: &'a [u8], name: &str) -> Option<&'a [u8]> {
    while let Some((&len, rest)) = props.split_first() {
        let (key, rest) = rest.split_at_checked(len as usize)?;
        let (size, rest) = rest.split_at_checked(4)?;
        let size = u32::from_be_bytes(size.try_into().ok()?) as usize;
        let (value, rest) = rest.split_at_checked(size)?;
        if key.eq_ignore_ascii_case(name.as_bytes()) {
            return Some(value);
        }
        props = rest;
    }
    None
}

fn write_frame<W: Write>(stream: &mut W, body: &[u8], flags: u8) -> io::Result<()> {
    if body.len() > 255 {
        stream.write_all(&[flags | FLAG_LONG])?;
        stream.write_all(&(body.len() as u64).to_be_bytes())?;
    } else {
        stream.write_all(&[flags, body.len() as u8])?;
    }
    stream.write_all(body)
}

fn read_frame<R: Read>(stream: &mut R) -> io::Result<(u8, Vec<u8>)> {
    let mut flags = [0u8; 1];
    stream.read_exact(&mut flags)?;
    let size = if flags[0] & FLAG_LONG != 0 {
        let mut size = [0u8; 8];
        stream.read_exact(&mut size)?;
        u64::from_be_bytes(size)
    } else {
        let mut size = [0u8; 1];
        stream.read_exact(&mut size)?;
        u64::from(size[0])
    };
    if size > MAX_FRAME {
        return Err(invalid("frame too large"));
    }
    let mut body = vec![0u8; size as usize];
    stream.read_exact(&mut body)?;
    Ok((flags[0], body))
}

/// Reads one message (its frames), skipping commands (PING and the like).
pub(crate) fn read_message<R: Read>(stream: &mut R) -> io::Result<Vec<Vec<u8>>> {
    let mut frames = Vec::new();
    loop {
        let (flags, body) = read_frame(stream)?;
        if flags & FLAG_COMMAND != 0 {
            continue;
        }
        frames.push(body);
        if frames.len() > MAX_FRAMES {
            return Err(invalid("too many frames in one message"));
        }
        if flags & FLAG_MORE == 0 {
            return Ok(frames);
        }
    }
}

/// Writes one message.
pub(crate) fn write_message<W: Write>(stream: &mut W, frames: &[&[u8]]) -> io::Result<()> {
    for (k, frame) in frames.iter().enumerate() {
        let more = if k + 1 < frames.len() { FLAG_MORE } else { 0 };
        write_frame(stream, frame, more)?;
    }
    stream.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_round_trip_short_and_long() {
        let mut buf = Vec::new();
        let long = vec![7u8; 300];
        write_message(&mut buf, &[b"", b"ab", &long]).unwrap();
        let frames = read_message(&mut buf.as_slice()).unwrap();
        assert_eq!(frames, vec![b"".to_vec(), b"ab".to_vec(), long]);
    }

    #[test]
    fn oversized_frames_are_refused_before_allocating() {
        let mut buf = vec![FLAG_LONG];
        buf.extend_from_slice(&u64::MAX.to_be_bytes());
        assert!(read_message(&mut buf.as_slice()).is_err());
    }

    #[test]
    fn ready_properties_are_found() {
        let mut props = vec![11u8];
        props.extend_from_slice(b"Socket-Type");
        props.extend_from_slice(&3u32.to_be_bytes());
        props.extend_from_slice(b"REQ");
        assert_eq!(property(&props, "socket-type"), Some(&b"REQ"[..]));
        assert_eq!(property(&props[..5], "Socket-Type"), None);
    }
}

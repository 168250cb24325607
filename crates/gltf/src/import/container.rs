//! Reading a glTF 2.0 file into its JSON document and its buffers' bytes: a `.glb` container
//! (recognised by its magic `glTF`, not by the extension) or a `.gltf` JSON document whose
//! buffers are base64 data URIs or files next to it.

use std::path::{Path, PathBuf};

use gltf_json as json;

use super::ImportError;

const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// The document and the bytes of every buffer, by index.
pub(crate) struct Asset {
    pub root: json::Root,
    pub buffers: Vec<Vec<u8>>,
}

fn malformed(path: &Path, reason: impl Into<String>) -> ImportError {
    ImportError::Malformed { path: path.to_path_buf(), reason: reason.into() }
}

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let b = bytes.get(at..at + 4)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Splits a GLB into its JSON chunk and its BIN chunk (if any).
fn glb_chunks<'a>(path: &Path, bytes: &'a [u8]) -> Result<(&'a [u8], Option<&'a [u8]>), ImportError> {
    let version = u32_at(bytes, 4).ok_or_else(|| malformed(path, "GLB header shorter than 12 bytes"))?;
    if version != 2 {
        return Err(malformed(path, format!("GLB version {version}, only version 2 is read")));
    }
    let length = u32_at(bytes, 8).ok_or_else(|| malformed(path, "GLB header shorter than 12 bytes"))? as usize;
    if length > bytes.len() {
        return Err(malformed(path, format!("GLB header says {length} bytes, the file has {}", bytes.len())));
    }
    let mut at = 12;
    let mut json_chunk = None;
    let mut bin_chunk = None;
    while at + 8 <= length {
        let (Some(len), Some(kind)) = (u32_at(bytes, at), u32_at(bytes, at + 4)) else { break };
        let start = at + 8;
        let end = start
            .checked_add(len as usize)
            .filter(|&e| e <= length)
            .ok_or_else(|| malformed(path, format!("GLB chunk at byte {at} runs past the end of the file")))?;
        match kind {
            CHUNK_JSON if json_chunk.is_none() => json_chunk = Some(&bytes[start..end]),
            CHUNK_BIN if bin_chunk.is_none() => bin_chunk = Some(&bytes[start..end]),
            _ => {}
        }
        at = end;
    }
    let json_chunk = json_chunk.ok_or_else(|| malformed(path, "GLB without a JSON chunk"))?;
    Ok((json_chunk, bin_chunk))
}

/// Decodes standard base64 (RFC 4648; `=` padding optional, whitespace refused).
fn base64_decode(text: &str) -> Option<Vec<u8>> {
    let value = |c: u8| -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return None,
        } as u32)
    };
    let body = text.trim_end_matches('=').as_bytes();
    let mut out = Vec::with_capacity(body.len() * 3 / 4);
    for chunk in body.chunks(4) {
        if chunk.len() == 1 {
            return None;
        }
        let mut n = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            n |= value(c)? << (18 - 6 * i);
        }
        let bytes = n.to_be_bytes();
        out.extend_from_slice(&bytes[1..chunk.len()]);
    }
    Some(out)
}

/// `%XX` escapes of a relative URI decoded.
fn percent_decode(uri: &str) -> String {
    let b = uri.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%'
            && let Some(v) = uri.get(i + 1..i + 3).and_then(|h| u8::from_str_radix(h, 16).ok())
        {
            out.push(v);
            i += 3;
            continue;
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

fn buffer_bytes(path: &Path, index: usize, buffer: &json::Buffer, bin: Option<&[u8]>) -> Result<Vec<u8>, ImportError> {
    let err = |reason: String| ImportError::Buffer { path: path.to_path_buf(), buffer: index, reason };
    let data = match &buffer.uri {
        None if index == 0 => bin.map(<[u8]>::to_vec).ok_or_else(|| err("no uri and no GLB BIN chunk".into()))?,
        None => return Err(err("no uri (only buffer 0 may use the GLB BIN chunk)".into())),
        Some(uri) if uri.starts_with("data:") => {
            let (_, payload) = uri.split_once(";base64,").ok_or_else(|| err("a data URI that is not base64".into()))?;
            base64_decode(payload).ok_or_else(|| err("the data URI is not valid base64".into()))?
        }
        Some(uri) => {
            let file: PathBuf = path.parent().unwrap_or_else(|| Path::new(".")).join(percent_decode(uri));
            std::fs::read(&file).map_err(|e| err(format!("cannot read {}: {e}", file.display())))?
        }
    };
    let declared = buffer.byte_length.0 as usize;
    if data.len() < declared {
        return Err(err(format!("byteLength is {declared} but only {} bytes are there", data.len())));
    }
    Ok(data)
}

/// Reads the file at `path`.
pub(crate) fn read(path: &Path) -> Result<Asset, ImportError> {
    let bytes = std::fs::read(path).map_err(|error| ImportError::Io { path: path.to_path_buf(), error })?;
    let (json_bytes, bin) = if bytes.starts_with(b"glTF") { glb_chunks(path, &bytes)? } else { (&bytes[..], None) };
    let root = json::Root::from_slice(json_bytes).map_err(|e| malformed(path, e.to_string()))?;
    if !root.asset.version.starts_with("2.") {
        return Err(malformed(path, format!("asset.version is \"{}\", not 2.x", root.asset.version)));
    }
    let buffers =
        root.buffers.iter().enumerate().map(|(i, b)| buffer_bytes(path, i, b, bin)).collect::<Result<_, _>>()?;
    Ok(Asset { root, buffers })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_decodes_what_the_exporter_encodes() {
        for data in [&b""[..], b"a", b"ab", b"abc", b"abcd", &[0, 255, 17, 42, 128]] {
            assert_eq!(base64_decode(&crate::encode::base64(data)).as_deref(), Some(data));
        }
        assert_eq!(base64_decode("a"), None);
        assert_eq!(base64_decode("ab!c"), None);
    }

    #[test]
    fn percent_escapes_are_decoded() {
        assert_eq!(percent_decode("my%20file.bin"), "my file.bin");
        assert_eq!(percent_decode("100%"), "100%");
    }
}

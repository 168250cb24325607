//! Reading an accessor's elements as `f64`, with every offset, stride and length checked against
//! the buffer (a malformed file is an error, never a panic or an out-of-bounds read).
//!
//! Float components are read as is; normalised integer components (allowed by glTF for rotation
//! outputs) are mapped to `[-1, 1]` or `[0, 1]` by glTF's rules: `max(c / 127, -1)` for `i8`,
//! `c / 255` for `u8`, `max(c / 32767, -1)` for `i16`, `c / 65535` for `u16`. Sparse accessors
//! are applied over their base (zeros when there is no buffer view).

use gltf_json as json;
use json::accessor::ComponentType;
use json::validation::Checked;

use super::container::Asset;

fn component_size(c: ComponentType) -> usize {
    match c {
        ComponentType::I8 | ComponentType::U8 => 1,
        ComponentType::I16 | ComponentType::U16 => 2,
        ComponentType::U32 | ComponentType::F32 => 4,
    }
}

fn component(c: ComponentType, normalized: bool, b: &[u8]) -> f64 {
    match (c, normalized) {
        (ComponentType::F32, _) => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        (ComponentType::I8, true) => (f64::from(b[0] as i8) / 127.0).max(-1.0),
        (ComponentType::U8, true) => f64::from(b[0]) / 255.0,
        (ComponentType::I16, true) => (f64::from(i16::from_le_bytes([b[0], b[1]])) / 32767.0).max(-1.0),
        (ComponentType::U16, true) => f64::from(u16::from_le_bytes([b[0], b[1]])) / 65535.0,
        (ComponentType::I8, false) => f64::from(b[0] as i8),
        (ComponentType::U8, false) => f64::from(b[0]),
        (ComponentType::I16, false) => f64::from(i16::from_le_bytes([b[0], b[1]])),
        (ComponentType::U16, false) => f64::from(u16::from_le_bytes([b[0], b[1]])),
        (ComponentType::U32, _) => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
    }
}

/// The bytes of buffer view `view`, checked against its buffer.
fn view_bytes(asset: &Asset, view: usize) -> Result<(&[u8], Option<usize>), String> {
    let v = asset.root.buffer_views.get(view).ok_or_else(|| format!("buffer view {view} does not exist"))?;
    let data =
        asset.buffers.get(v.buffer.value()).ok_or_else(|| format!("buffer {} does not exist", v.buffer.value()))?;
    let start = v.byte_offset.map_or(0, |o| o.0 as usize);
    let end = start.checked_add(v.byte_length.0 as usize).filter(|&e| e <= data.len()).ok_or_else(|| {
        format!("buffer view {view} (bytes {start}.. of length {}) runs past its buffer", v.byte_length.0)
    })?;
    Ok((&data[start..end], v.byte_stride.map(|s| s.0)))
}

/// Reads `count` elements of `size` bytes each from a view at `offset` with the view's stride.
fn elements<'a>(
    bytes: &'a [u8],
    stride: Option<usize>,
    offset: usize,
    count: usize,
    size: usize,
    what: &str,
) -> Result<Vec<&'a [u8]>, String> {
    let stride = stride.unwrap_or(size);
    if stride < size {
        return Err(format!("{what}: byteStride {stride} is smaller than an element ({size} bytes)"));
    }
    if count == 0 {
        return Ok(Vec::new());
    }
    let end = stride.checked_mul(count - 1).and_then(|s| s.checked_add(offset)).and_then(|s| s.checked_add(size));
    if end.is_none_or(|e| e > bytes.len()) {
        return Err(format!("{what}: {count} elements of {size} bytes from byte {offset} run past the buffer view"));
    }
    Ok((0..count).map(|i| &bytes[offset + i * stride..offset + i * stride + size]).collect())
}

/// The elements of accessor `index`, `components` numbers each, flattened. `normalized_ok`:
/// normalised `i8`/`u8`/`i16`/`u16` components are accepted (rotations); otherwise only `f32`.
pub(crate) fn read(asset: &Asset, index: usize, components: usize, normalized_ok: bool) -> Result<Vec<f64>, String> {
    let a = asset.root.accessors.get(index).ok_or_else(|| "does not exist".to_string())?;
    let Checked::Valid(ty) = &a.type_ else { return Err("has an unknown type".into()) };
    if ty.multiplicity() != components {
        let want = match components {
            1 => "SCALAR",
            3 => "VEC3",
            4 => "VEC4",
            _ => "another type",
        };
        return Err(format!("has type {ty:?} where {want} is needed"));
    }
    let Checked::Valid(ct) = &a.component_type else { return Err("has an unknown component type".into()) };
    let ct = ct.0;
    let ok = ct == ComponentType::F32
        || (normalized_ok
            && a.normalized
            && matches!(ct, ComponentType::I8 | ComponentType::U8 | ComponentType::I16 | ComponentType::U16));
    if !ok {
        return Err(format!(
            "has component type {ct:?}{} where {} is needed",
            if a.normalized { " (normalized)" } else { "" },
            if normalized_ok { "FLOAT or a normalized BYTE/UNSIGNED_BYTE/SHORT/UNSIGNED_SHORT" } else { "FLOAT" }
        ));
    }
    let count = a.count.0 as usize;
    let csize = component_size(ct);
    let size = csize * components;
    let decode = |e: &[u8], out: &mut Vec<f64>| {
        for c in 0..components {
            out.push(component(ct, a.normalized, &e[c * csize..(c + 1) * csize]));
        }
    };
    let mut out = Vec::with_capacity(count * components);
    match a.buffer_view {
        Some(view) => {
            let (bytes, stride) = view_bytes(asset, view.value())?;
            let offset = a.byte_offset.map_or(0, |o| o.0 as usize);
            for e in elements(bytes, stride, offset, count, size, "data")? {
                decode(e, &mut out);
            }
        }
        None => out.resize(count * components, 0.0),
    }
    if let Some(sparse) = &a.sparse {
        let n = sparse.count.0 as usize;
        let Checked::Valid(it) = &sparse.indices.component_type else {
            return Err("sparse indices have an unknown component type".into());
        };
        let isize_ = component_size(it.0);
        let (ibytes, _) = view_bytes(asset, sparse.indices.buffer_view.value())?;
        let indices = elements(ibytes, None, sparse.indices.byte_offset.0 as usize, n, isize_, "sparse indices")?;
        let (vbytes, _) = view_bytes(asset, sparse.values.buffer_view.value())?;
        let values = elements(vbytes, None, sparse.values.byte_offset.0 as usize, n, size, "sparse values")?;
        for (ib, vb) in indices.iter().zip(values) {
            let i = component(it.0, false, ib) as usize;
            if i >= count {
                return Err(format!("sparse index {i} is not below the count {count}"));
            }
            let mut v = Vec::with_capacity(components);
            decode(vb, &mut v);
            out[i * components..(i + 1) * components].copy_from_slice(&v);
        }
    }
    Ok(out)
}

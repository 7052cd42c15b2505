//! The report of a run: `report.html`, one self-contained page (the
//! scenario's summary, an animated 3D view of the body drawn by the
//! project's own WebGL2 code, the figures), and `animation.gltf`, the same
//! motion for Blender or any glTF viewer. Both are made from a [`Scene`].
//!
//! - [`scene`]: what is drawn (bodies, shapes, placements per frame, forces,
//!   mass centre), `scene.json`;
//! - [`html`]: the page;
//! - [`gltf`]: the glTF 2.0 export.
//!
//! The modules use nothing of the command but the engine, so that the tests
//! include them as they are (`tests/report.rs`).

pub mod gltf;
pub mod html;
pub mod scene;

#[allow(unused_imports)]
pub use scene::Scene;

/// Standard base64 (RFC 4648, with padding) of `bytes`.
pub fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ABC[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn base64_as_rfc_4648() {
        for (raw, enc) in
            [("", ""), ("f", "Zg=="), ("fo", "Zm8="), ("foo", "Zm9v"), ("foob", "Zm9vYg=="), ("foobar", "Zm9vYmFy")]
        {
            assert_eq!(super::base64(raw.as_bytes()), enc);
        }
    }
}

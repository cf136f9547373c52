//! The image of a `tag36h11` tag, as the reference AprilTag library draws it: 10 × 10 cells
//! (a white border cell, the black square, the 6 × 6 code), scaled up by whole pixels so a
//! texture of it stays sharp. `walk tag ID` writes one; the shipped models' textures are these.

use apriltag_sys as sys;

use super::SensingError;
use crate::model::TAG_CELLS;

/// How many tags the `tag36h11` family has (ids 0 to this − 1).
pub fn family_size() -> u32 {
    // SAFETY: `fam` is live for the closure (`with_family`).
    with_family(|fam| unsafe { (*fam).ncodes })
}

/// Runs `f` on a freshly created `tag36h11` family, destroyed afterwards.
fn with_family<R>(f: impl FnOnce(*mut sys::apriltag_family_t) -> R) -> R {
    // SAFETY: tag36h11_create returns a new, fully initialised family (its allocations are
    // not checked by the C library: a failed one crashes it); destroyed once below, after its
    // last use.
    let fam = unsafe { sys::tag36h11_create() };
    // SAFETY: `fam` is valid until destroyed below; `f` only reads it or passes it to C
    // functions that read it.
    let out = f(fam);
    // SAFETY: created above, destroyed once.
    unsafe { sys::tag36h11_destroy(fam) };
    out
}

/// The gray pixels (0 black, 255 white; row-major, `side` × `side` with
/// `side = 10 × cell_px`) of tag `id`.
pub fn tag_image(id: u32, cell_px: u32) -> Result<(u32, Vec<u8>), SensingError> {
    let count = family_size();
    if id >= count {
        return Err(SensingError::NoSuchTag { id, count });
    }
    let cells = TAG_CELLS as usize;
    let mut grid = vec![0u8; cells * cells];
    let drawn = with_family(|fam| {
        // SAFETY: `fam` is a live family and `id` below its code count, as
        // `apriltag_to_image` asserts; it returns a new image (null if it could not make one),
        // destroyed below.
        let im = unsafe { sys::apriltag_to_image(fam, id as i32) };
        if im.is_null() {
            return false;
        }
        // SAFETY: a valid image of `height` rows `stride` bytes apart.
        let (w, h, stride, buf) = unsafe {
            let im = &*im;
            (
                im.width as usize,
                im.height as usize,
                im.stride as usize,
                im.buf,
            )
        };
        debug_assert_eq!((w, h), (cells, cells));
        for y in 0..h.min(cells) {
            // SAFETY: row `y` of the image: `w` bytes at `buf + y * stride`, inside it.
            let row = unsafe { std::slice::from_raw_parts(buf.add(y * stride), w) };
            grid[y * cells..y * cells + w.min(cells)].copy_from_slice(&row[..w.min(cells)]);
        }
        // SAFETY: the image created above, destroyed once.
        unsafe { sys::image_u8_destroy(im) };
        true
    });
    if !drawn {
        return Err(SensingError::Detector(format!("could not draw tag {id}")));
    }
    let k = cell_px.max(1) as usize;
    let side = cells * k;
    let pixels = (0..side * side)
        .map(|i| grid[(i / side / k) * cells + (i % side) / k])
        .collect();
    Ok((side as u32, pixels))
}

#[cfg(test)]
mod tests {
    use super::{family_size, tag_image};

    #[test]
    fn a_tag_image_is_ten_cells_across_with_a_white_rim_and_a_black_ring() {
        assert_eq!(family_size(), 587);
        let (side, px) = tag_image(3, 2).unwrap();
        assert_eq!((side, px.len()), (20, 400));
        let at = |x: usize, y: usize| px[y * 20 + x];
        for i in 0..20 {
            assert_eq!(
                [at(i, 0), at(0, i), at(i, 19), at(19, i)],
                [255; 4],
                "white rim"
            );
        }
        for i in 2..18 {
            assert_eq!(
                [at(i, 2), at(2, i), at(i, 17), at(17, i)],
                [0; 4],
                "black ring"
            );
        }
        assert_ne!(tag_image(3, 1).unwrap().1, tag_image(4, 1).unwrap().1);
        assert!(tag_image(587, 1).is_err());
    }
}

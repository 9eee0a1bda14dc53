//! The raster grid of a DEM: where its cells are and how many there may be.

/// The most cells a DEM may have: 2^28 (268 435 456), so the Float32 raster held in
/// memory is at most 1 GiB, and the file (at most that much data, plus under 0.1 % for
/// Deflate's worst case and the tile tables) keeps within a classic TIFF's 32-bit
/// offsets.
pub const MAX_CELLS: u64 = 1 << 28;

/// A north-up grid of square cells. Column `i` (0 at the west) and row `j` (0 at the
/// north) cover `[x0 + i * cell, x0 + (i + 1) * cell]` by
/// `[y0 - (j + 1) * cell, y0 - j * cell]`; the cell's value is the surface's at its
/// centre, [`Grid::centre`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// x of the west edge of column 0.
    pub x0: f64,
    /// y of the north edge of row 0.
    pub y0: f64,
    /// The side of a cell.
    pub cell: f64,
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
}

impl Grid {
    /// The grid of `cell`-sized cells aligned to multiples of `cell` that covers the
    /// bounding box `[xmin, xmax] x [ymin, ymax]`: the top-left corner is
    /// `(floor(xmin / cell) * cell, ceil(ymax / cell) * cell)` (a cell further out when
    /// rounding put it inside the box), and columns and rows run on until the box is
    /// covered (at least one of each). Refused when it would have more than
    /// [`MAX_CELLS`] cells, or the numbers are not finite.
    pub fn covering(bbox: [f64; 4], cell: f64) -> Result<Grid, String> {
        let [xmin, ymin, xmax, ymax] = bbox;
        if !(cell.is_finite() && cell > 0.0) {
            return Err(format!("the cell size {cell} is not a positive number"));
        }
        let mut x0 = (xmin / cell).floor() * cell;
        if x0 > xmin {
            x0 -= cell;
        }
        let mut y0 = (ymax / cell).ceil() * cell;
        if y0 < ymax {
            y0 += cell;
        }
        let count = |from: f64, to: f64| {
            let n = ((to - from) / cell).ceil().max(1.0);
            // One more when rounding left the last edge short of `to`.
            if from + n * cell < to {
                n + 1.0
            } else {
                n
            }
        };
        let (w, h) = (count(x0, xmax), count(ymin, y0));
        if !(x0.is_finite() && y0.is_finite() && w.is_finite() && h.is_finite()) {
            return Err(format!(
                "cells of {cell} over x {xmin}..{xmax}, y {ymin}..{ymax} give no finite grid"
            ));
        }
        let cells = w * h;
        if cells > MAX_CELLS as f64 {
            return Err(format!(
                "cells of {cell} over {:.6e} x {:.6e} make a grid of {w:.0} x {h:.0} = {cells:.3e} \
                 cells, more than {MAX_CELLS} (2^28, 1 GiB of Float32 held in memory); give a \
                 larger --cell",
                xmax - xmin,
                ymax - ymin
            ));
        }
        Ok(Grid {
            x0,
            y0,
            cell,
            width: w as usize,
            height: h as usize,
        })
    }

    /// The centre of column `i`, row `j`: `(x0 + (i + 0.5) * cell, y0 - (j + 0.5) * cell)`,
    /// evaluated in exactly this order (so another program gets the same doubles).
    pub fn centre(&self, i: usize, j: usize) -> [f64; 2] {
        [self.x(i), self.y(j)]
    }

    /// x of the centres of column `i`.
    pub fn x(&self, i: usize) -> f64 {
        self.x0 + (i as f64 + 0.5) * self.cell
    }

    /// y of the centres of row `j`.
    pub fn y(&self, j: usize) -> f64 {
        self.y0 - (j as f64 + 0.5) * self.cell
    }

    /// The columns whose centres may lie in `[xmin, xmax]` (one more on each side, for
    /// rounding), clamped to the grid; `None` when there are none.
    pub fn columns(&self, xmin: f64, xmax: f64) -> Option<(usize, usize)> {
        span(
            (xmin - self.x0) / self.cell - 0.5,
            (xmax - self.x0) / self.cell - 0.5,
            self.width,
        )
    }

    /// The rows whose centres may lie in `[ymin, ymax]` (one more on each side, for
    /// rounding), clamped to the grid; `None` when there are none.
    pub fn rows(&self, ymin: f64, ymax: f64) -> Option<(usize, usize)> {
        span(
            (self.y0 - ymax) / self.cell - 0.5,
            (self.y0 - ymin) / self.cell - 0.5,
            self.height,
        )
    }
}

/// Indices `floor(lo) - 1 ..= ceil(hi) + 1` clamped to `0..n`.
fn span(lo: f64, hi: f64, n: usize) -> Option<(usize, usize)> {
    let (lo, hi) = (lo.floor() - 1.0, hi.ceil() + 1.0);
    if !(lo.is_finite() && hi.is_finite()) || hi < 0.0 || lo > n as f64 - 1.0 || n == 0 {
        return None;
    }
    Some((lo.max(0.0) as usize, hi.min(n as f64 - 1.0) as usize))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_aligned_and_covers_the_box() {
        let g = Grid::covering([0.3, -1.2, 2.05, 0.7], 0.5).unwrap();
        assert_eq!((g.x0, g.y0), (0.0, 1.0));
        assert_eq!((g.width, g.height), (5, 5));
        assert_eq!(g.centre(0, 0), [0.25, 0.75]);
        assert!(g.x0 + g.width as f64 * g.cell >= 2.05);
        assert!(g.y0 - g.height as f64 * g.cell <= -1.2);
        // A single point still gets one cell.
        let one = Grid::covering([4.0, 4.0, 4.0, 4.0], 1.0).unwrap();
        assert_eq!((one.width, one.height), (1, 1));
    }

    #[test]
    fn huge_grids_are_refused() {
        let e = Grid::covering([0.0, 0.0, 1e6, 1e6], 0.01).unwrap_err();
        assert!(e.contains("more than 268435456"), "{e}");
        assert!(Grid::covering([0.0, 0.0, 1.0, 1.0], f64::NAN).is_err());
        assert!(Grid::covering([-1e308, 0.0, 1e308, 1.0], 1e-300).is_err());
    }

    #[test]
    fn spans_are_clamped() {
        let g = Grid::covering([0.0, 0.0, 10.0, 10.0], 1.0).unwrap();
        assert_eq!(g.columns(2.5, 4.5), Some((1, 5)));
        assert_eq!(g.columns(-5.0, -3.0), None);
        assert_eq!(g.rows(-1.0, 100.0), Some((0, 9)));
    }
}

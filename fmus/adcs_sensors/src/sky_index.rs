//! A grid on the sphere for cone queries: declination bands of equal height, each cut
//! into right-ascension cells of roughly equal area, stars stored per cell sorted by
//! brightness.
//!
//! A cone query visits only the cells that can intersect the cone. For each band the
//! widest right-ascension half-width of the cone inside that band is computed exactly
//! (the circle `v·c = cos r` reaches its largest RA offset at declination
//! `asin(sin δ₀ / cos r)`; inside a band the offset is largest at that declination clamped
//! into the band), widened by a small margin, so the candidate set is conservative; the
//! final test is the exact one, `v·c ≥ cos r`, the same as the brute-force scan.
//!
//! For the "K brightest in the cone" query each cell is scanned in brightness order and
//! abandoned as soon as its next star is fainter than the K-th best found so far, and a
//! cell whose brightest star cannot enter is skipped without reading its stars. On the
//! 8867-star extract with 20° cells (104 cells), the star tracker's 30°-radius query has
//! about 13 candidate cells, reads 7 of them and tests about 60 stars instead of 8867.

use crate::catalogue::{Star, TopK};
use nalgebra::Vector3;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Height of a declination band and nominal width of a cell [deg]. Tuned with the
/// benchmark (`benches/star_tracker.rs`) for the 30°-radius brightest-4 query on the
/// 8867-star extract: 7.5°, 10°, 15°, 20° cells cost about 1.9 : 1.7 : 1.3 : 1 (per-cell
/// overhead dominates once stars are sorted by brightness inside each cell).
pub const CELL_SIZE_DEG: f64 = 20.0;
/// Cells holding a star at least this bright are scanned first by the brightest-K query.
pub const FIRST_PASS_VMAG: f64 = 3.0;
/// Candidate cells buffered on the stack by the brightest-K query (beyond: one pass).
const CANDIDATE_CAPACITY: usize = 256;
/// Angular margin added to the radius and to each RA half-width [rad]: covers rounding
/// between (RA, Dec) used for binning and the unit vectors used for the exact test.
const MARGIN_RAD: f64 = 1e-7;

#[derive(Clone, Copy, Debug)]
struct Entry {
    v: [f64; 3],
    vmag: f64,
    id: i32,
    star: u32,
}

#[derive(Clone, Debug)]
pub(crate) struct SkyIndex {
    band_height: f64,
    n_bands: usize,
    /// sin and cos of the band edges −π/2 + j·h, j = 0..=n_bands.
    edge_sin: Vec<f64>,
    edge_cos: Vec<f64>,
    /// First cell of each band; `band_first_cell[n_bands]` is the number of cells.
    band_first_cell: Vec<u32>,
    /// First entry of each cell; `cell_first_entry[n_cells]` is the number of entries.
    cell_first_entry: Vec<u32>,
    /// V of the brightest star of each cell (+∞ when empty).
    cell_min_vmag: Vec<f64>,
    entries: Vec<Entry>,
}

impl SkyIndex {
    pub(crate) fn build(stars: &[Star]) -> SkyIndex {
        let band_height = CELL_SIZE_DEG.to_radians();
        let n_bands = (PI / band_height).round() as usize;
        let band_height = PI / n_bands as f64;
        let mut band_first_cell = Vec::with_capacity(n_bands + 1);
        let mut n_cells = 0u32;
        for j in 0..n_bands {
            band_first_cell.push(n_cells);
            let dec_mid = -FRAC_PI_2 + (j as f64 + 0.5) * band_height;
            n_cells += ((TAU * dec_mid.cos() / band_height).round() as u32).max(1);
        }
        band_first_cell.push(n_cells);
        let edges: Vec<f64> = (0..=n_bands).map(|j| -FRAC_PI_2 + j as f64 * band_height).collect();
        let mut index = SkyIndex {
            band_height,
            n_bands,
            edge_sin: edges.iter().map(|d| if *d >= FRAC_PI_2 { 1.0 } else { d.sin() }).collect(),
            edge_cos: edges.iter().map(|d| if d.abs() >= FRAC_PI_2 { 0.0 } else { d.cos() }).collect(),
            band_first_cell,
            cell_first_entry: Vec::new(),
            cell_min_vmag: Vec::new(),
            entries: Vec::new(),
        };
        let cells: Vec<usize> = stars.iter().map(|s| index.cell_of(s.ra_rad, s.dec_rad)).collect();
        let mut order: Vec<usize> = (0..stars.len()).collect();
        order.sort_by(|&a, &b| {
            cells[a].cmp(&cells[b]).then(stars[a].vmag.total_cmp(&stars[b].vmag)).then(stars[a].id.cmp(&stars[b].id))
        });
        let mut cell_first_entry = vec![0u32; n_cells as usize + 1];
        for &c in &cells {
            cell_first_entry[c + 1] += 1;
        }
        for c in 0..n_cells as usize {
            cell_first_entry[c + 1] += cell_first_entry[c];
        }
        index.cell_min_vmag = (0..n_cells as usize)
            .map(|c| {
                let first = cell_first_entry[c] as usize;
                if cell_first_entry[c + 1] as usize > first {
                    stars[order[first]].vmag
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        index.cell_first_entry = cell_first_entry;
        index.entries = order
            .iter()
            .map(|&k| {
                let s = &stars[k];
                Entry { v: [s.v_n.x, s.v_n.y, s.v_n.z], vmag: s.vmag, id: s.id, star: k as u32 }
            })
            .collect();
        index
    }

    fn band_of(&self, dec: f64) -> usize {
        (((dec + FRAC_PI_2) / self.band_height).floor().max(0.0) as usize).min(self.n_bands - 1)
    }

    fn n_ra(&self, band: usize) -> usize {
        (self.band_first_cell[band + 1] - self.band_first_cell[band]) as usize
    }

    fn cell_of(&self, ra: f64, dec: f64) -> usize {
        let band = self.band_of(dec);
        let n_ra = self.n_ra(band);
        let i = ((ra.rem_euclid(TAU) / TAU * n_ra as f64).floor() as usize).min(n_ra - 1);
        self.band_first_cell[band] as usize + i
    }

    /// Calls `visit(cell)` for every cell that may hold a star within `radius` of `c`
    /// (a unit vector). Trigonometry: one asin, one atan2, one cos, one acos per band.
    #[inline]
    fn for_each_candidate_cell(&self, c: &Vector3<f64>, radius: f64, mut visit: impl FnMut(usize)) {
        let r = radius.max(0.0) + MARGIN_RAD;
        let n_cells = *self.band_first_cell.last().unwrap() as usize;
        if r >= FRAC_PI_2 {
            // A hemisphere or more: every cell is a candidate (at most twice the needed work).
            (0..n_cells).for_each(visit);
            return;
        }
        let sin_d0 = c.z.clamp(-1.0, 1.0);
        let cos_d0 = c.x.hypot(c.y);
        let dec0 = sin_d0.asin();
        let ra0 = c.y.atan2(c.x).rem_euclid(TAU);
        let cos_r = r.cos();
        let dmin = (dec0 - r).max(-FRAC_PI_2);
        let dmax = (dec0 + r).min(FRAC_PI_2);
        // The circle's widest RA extent is at declination asin(sin δ₀ / cos r), which lies in
        // [δ₀ − r, δ₀ + r]; when the circle encloses a pole the extent grows up to that pole.
        // Inside a band the extent is largest at that declination clamped to the band, which
        // is therefore either a band edge (precomputed sin/cos) or the widest declination.
        let s = sin_d0 / cos_r;
        let (sin_w, cos_w) = if s.abs() >= 1.0 { (s.signum(), 0.0) } else { (s, (1.0 - s * s).sqrt()) };
        for band in self.band_of(dmin)..=self.band_of(dmax) {
            let (sin_d, cos_d) = if sin_w < self.edge_sin[band] {
                (self.edge_sin[band], self.edge_cos[band])
            } else if sin_w > self.edge_sin[band + 1] {
                (self.edge_sin[band + 1], self.edge_cos[band + 1])
            } else {
                (sin_w, cos_w)
            };
            let denom = cos_d * cos_d0;
            let half_width = if denom < 1e-12 {
                PI
            } else {
                let cos_dra = (cos_r - sin_d * sin_d0) / denom;
                if cos_dra <= -1.0 {
                    PI
                } else {
                    cos_dra.min(1.0).acos() + MARGIN_RAD
                }
            };
            let first = self.band_first_cell[band] as usize;
            let n_ra = self.n_ra(band);
            if half_width >= PI {
                (first..first + n_ra).for_each(&mut visit);
                continue;
            }
            let cells_per_rad = n_ra as f64 / TAU;
            let i_lo = ((ra0 - half_width) * cells_per_rad).floor() as i64;
            let i_hi = ((ra0 + half_width) * cells_per_rad).floor() as i64;
            if i_hi - i_lo + 1 >= n_ra as i64 {
                (first..first + n_ra).for_each(&mut visit);
                continue;
            }
            // wrap once, then walk (no integer division per cell)
            let mut i = i_lo.rem_euclid(n_ra as i64) as usize;
            let mut left = (i_hi - i_lo + 1) as usize;
            while left > 0 {
                visit(first + i);
                i += 1;
                if i == n_ra {
                    i = 0;
                }
                left -= 1;
            }
        }
    }

    /// Calls `found(star index)` for every star with `v·c ≥ cos(radius)`.
    pub(crate) fn cone(&self, c: &Vector3<f64>, radius: f64, mut found: impl FnMut(usize)) {
        if self.entries.is_empty() {
            return;
        }
        let cos_r = radius.cos();
        let cv = [c.x, c.y, c.z];
        self.for_each_candidate_cell(c, radius, |cell| {
            let range = self.cell_first_entry[cell] as usize..self.cell_first_entry[cell + 1] as usize;
            for e in &self.entries[range] {
                if dot(&e.v, &cv) >= cos_r {
                    found(e.star as usize);
                }
            }
        });
    }

    /// The `out.len()` brightest stars (V, then id) with V ≤ `vmag_limit` and
    /// `v·c ≥ cos(radius)`, brightest first; returns the count written.
    ///
    /// Two passes over the candidate cells: first the cells holding a star brighter than
    /// [`FIRST_PASS_VMAG`], which usually fills the K slots with bright stars, then the
    /// others, most of which the per-cell brightest magnitude (kept in a small array) then
    /// rules out without touching their stars.
    pub(crate) fn brightest(&self, c: &Vector3<f64>, radius: f64, vmag_limit: f64, out: &mut [usize]) -> usize {
        self.brightest_where(c, radius, vmag_limit, out, |_| true)
    }

    /// Same as [`SkyIndex::brightest`] among the stars `keep(star index)` accepts (asked only
    /// about stars of the cone that could still enter): a rejected star is skipped, the scan of
    /// its cell goes on.
    #[inline]
    pub(crate) fn brightest_where(
        &self,
        c: &Vector3<f64>,
        radius: f64,
        vmag_limit: f64,
        out: &mut [usize],
        keep: impl Fn(usize) -> bool,
    ) -> usize {
        if self.entries.is_empty() || out.is_empty() {
            return 0;
        }
        let cos_r = radius.cos();
        let cv = [c.x, c.y, c.z];
        let mut top = TopK::new(out.len());
        let scan_cell = |cell: usize, top: &mut TopK| {
            // Whole cell ruled out by its brightest star (strictly fainter: a tie may still
            // enter by id).
            let cell_best = self.cell_min_vmag[cell];
            if cell_best > vmag_limit || top.is_full() && cell_best > top.worst_vmag() {
                return;
            }
            let range = self.cell_first_entry[cell] as usize..self.cell_first_entry[cell + 1] as usize;
            for e in &self.entries[range] {
                // Entries are sorted by (V, id): once one cannot enter, none after it can.
                if e.vmag > vmag_limit || !top.would_accept(e.vmag, e.id) {
                    break;
                }
                if dot(&e.v, &cv) >= cos_r && keep(e.star as usize) {
                    top.offer(e.vmag, e.id, e.star as usize);
                }
            }
        };
        let mut candidates = [0u32; CANDIDATE_CAPACITY];
        let mut n = 0usize;
        let mut overflow = false;
        self.for_each_candidate_cell(c, radius, |cell| {
            if n < CANDIDATE_CAPACITY {
                candidates[n] = cell as u32;
                n += 1;
            } else {
                overflow = true;
            }
        });
        if overflow {
            // Very large cones: a single pass over every candidate, in index order.
            self.for_each_candidate_cell(c, radius, |cell| scan_cell(cell, &mut top));
        } else {
            for &cell in &candidates[..n] {
                if self.cell_min_vmag[cell as usize] <= FIRST_PASS_VMAG {
                    scan_cell(cell as usize, &mut top);
                }
            }
            for &cell in &candidates[..n] {
                if self.cell_min_vmag[cell as usize] > FIRST_PASS_VMAG {
                    scan_cell(cell as usize, &mut top);
                }
            }
        }
        top.write(out)
    }

    #[cfg(test)]
    pub(crate) fn n_cells(&self) -> usize {
        *self.band_first_cell.last().unwrap() as usize
    }
}

#[inline(always)]
fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[cfg(test)]
mod tests {
    use crate::catalogue::Catalogue;

    /// Truth: construction. Every star sits in exactly one cell and cells tile the sphere.
    #[test]
    fn every_star_is_indexed_once() {
        let cat = Catalogue::from_embedded_source().unwrap();
        let mut all = Vec::new();
        cat.cone_query(&nalgebra::Vector3::z(), std::f64::consts::PI, &mut all);
        all.sort_unstable();
        assert!(all == (0..cat.len()).collect::<Vec<_>>(), "{} of {} stars", all.len(), cat.len());
    }

    /// Truth: band layout, 9 bands of 20° with ≈ 20°-wide cells ⇒ about 41 253/400 cells.
    #[test]
    fn grid_has_roughly_equal_area_cells() {
        let cat = Catalogue::from_embedded_source().unwrap();
        let n = cat.index_for_tests().n_cells();
        assert!((90..=115).contains(&n), "{n} cells");
    }
}

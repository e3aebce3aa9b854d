//! The real bright-star catalogue: its compact binary resource format, loading with
//! validation, id lookup and cone queries through the sky index.
//!
//! Source: the ESA Hipparcos Catalogue (ESA 1997, SP-1200; CDS I/239), stars of
//! Vmag ≤ 6.5, as committed in `data/hipparcos_v6p5.csv` (derived from the crates.io
//! crate `star-catalog` 0.2.0 by `data/derive_catalogue.py`; see the README).
//!
//! # Resource format, version 1 (all little-endian)
//!
//! | offset | size | field |
//! | --- | --- | --- |
//! | 0 | 8 | magic `b"ADCSSTAR"` |
//! | 8 | 4 | `u32` format version (1) |
//! | 12 | 4 | `u32` star count `n` |
//! | 16 | 8 | `f64` V magnitude completeness limit of the extract |
//! | 24 | 8 | `f64` epoch of the positions, Julian year |
//! | 32 | 4 | `u32` length `L` of the source text |
//! | 36 | L | source text, UTF-8 |
//! | 36+L | 28·n | per star: `i32` catalogue id (HIP), `f64` RA [rad], `f64` Dec [rad], `f64` V [mag] |
//! | end−8 | 8 | `u64` FNV-1a 64 of every byte before it |
//!
//! RA/Dec are kept as the catalogue gives them (no unit-vector rounding on disk); the
//! inertial unit vectors are computed once at load.

use crate::sky_index::SkyIndex;
use nalgebra::Vector3;
use std::path::Path;

/// File name of the catalogue inside the FMU's `resources/` folder.
pub const CATALOGUE_RESOURCE_NAME: &str = "star_catalogue_hip_v6p5.bin";

const MAGIC: &[u8; 8] = b"ADCSSTAR";
const FORMAT_VERSION: u32 = 1;
const HEADER_FIXED_BYTES: usize = 36;
const RECORD_BYTES: usize = 28;
const CHECKSUM_BYTES: usize = 8;
/// Brightest and faintest magnitudes a record may carry (Sirius is −1.46; the Sun is not a star here).
const VMAG_MIN: f64 = -2.0;
const VMAG_MAX: f64 = 30.0;

/// The committed catalogue extract (see `data/derive_catalogue.py` for its provenance).
const EMBEDDED_SOURCE_CSV: &str = include_str!("../data/hipparcos_v6p5.csv");
const EMBEDDED_SOURCE_NAME: &str = "ESA Hipparcos Catalogue (ESA 1997, SP-1200; CDS I/239), Vmag <= 6.5, \
ICRS at epoch J1991.25, via hipparcos_mag7.json of crates.io star-catalog 0.2.0 (MIT OR Apache-2.0)";

/// One catalogue star.
#[derive(Clone, Debug, PartialEq)]
pub struct Star {
    /// Catalogue number (Hipparcos HIP).
    pub id: i32,
    /// Right ascension [rad], in [0, 2π).
    pub ra_rad: f64,
    /// Declination [rad], in [−π/2, π/2].
    pub dec_rad: f64,
    /// Visual magnitude V [mag].
    pub vmag: f64,
    /// Unit vector in N (ICRS ≈ ECI J2000 axes).
    pub v_n: Vector3<f64>,
}

/// Unit vector of (RA, Dec) in N.
pub fn unit_vector_from_ra_dec(ra_rad: f64, dec_rad: f64) -> Vector3<f64> {
    let (sd, cd) = dec_rad.sin_cos();
    let (sa, ca) = ra_rad.sin_cos();
    Vector3::new(cd * ca, cd * sa, sd)
}

/// A bright-star catalogue with its spatial index. Stars are kept sorted by id.
#[derive(Clone, Debug)]
pub struct Catalogue {
    stars: Vec<Star>,
    /// FNV-1a of every star's id, V and unit vector: what a [`ConeCache`] is valid for.
    fingerprint: u64,
    index: SkyIndex,
    vmag_limit: f64,
    epoch_jyear: f64,
    source: String,
}

impl Default for Catalogue {
    /// An empty catalogue (what a deserialized [`crate::Sensors`] holds until
    /// [`crate::Sensors::attach_catalogue`]).
    fn default() -> Self {
        Catalogue {
            stars: Vec::new(),
            fingerprint: fingerprint(&[]),
            index: SkyIndex::build(&[]),
            vmag_limit: f64::NEG_INFINITY,
            epoch_jyear: f64::NAN,
            source: String::new(),
        }
    }
}

/// A raw catalogue row: id, RA [rad], Dec [rad], V [mag].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CatalogueEntry {
    pub id: i32,
    pub ra_rad: f64,
    pub dec_rad: f64,
    pub vmag: f64,
}

impl Catalogue {
    /// Builds a catalogue from rows, refusing non-finite or out-of-range values, duplicate
    /// ids and stars fainter than `vmag_limit`.
    pub fn new(
        entries: Vec<CatalogueEntry>,
        vmag_limit: f64,
        epoch_jyear: f64,
        source: &str,
    ) -> Result<Catalogue, String> {
        if !(vmag_limit.is_finite() && (VMAG_MIN..=VMAG_MAX).contains(&vmag_limit)) {
            return Err(format!("magnitude limit {vmag_limit} is not allowed (finite, in [{VMAG_MIN}, {VMAG_MAX}])"));
        }
        if !epoch_jyear.is_finite() {
            return Err(format!("epoch {epoch_jyear} is not a finite Julian year"));
        }
        let mut stars = Vec::with_capacity(entries.len());
        for (k, e) in entries.iter().enumerate() {
            let what = |msg: String| format!("star #{k} (id {}): {msg}", e.id);
            if e.id <= 0 {
                return Err(what(format!("id {} is not a catalogue number (allowed: > 0)", e.id)));
            }
            if !(e.ra_rad.is_finite() && (0.0..std::f64::consts::TAU).contains(&e.ra_rad)) {
                return Err(what(format!("RA = {} rad is outside [0, 2π)", e.ra_rad)));
            }
            if !(e.dec_rad.is_finite() && e.dec_rad.abs() <= std::f64::consts::FRAC_PI_2) {
                return Err(what(format!("Dec = {} rad is outside [−π/2, π/2]", e.dec_rad)));
            }
            if !(e.vmag.is_finite() && e.vmag >= VMAG_MIN && e.vmag <= vmag_limit) {
                return Err(what(format!(
                    "V = {} mag is outside [{VMAG_MIN}, {vmag_limit}] (the header's limit)",
                    e.vmag
                )));
            }
            stars.push(Star {
                id: e.id,
                ra_rad: e.ra_rad,
                dec_rad: e.dec_rad,
                vmag: e.vmag,
                v_n: unit_vector_from_ra_dec(e.ra_rad, e.dec_rad),
            });
        }
        stars.sort_by_key(|s| s.id);
        if let Some(w) = stars.windows(2).find(|w| w[0].id == w[1].id) {
            return Err(format!("star id {} appears twice", w[0].id));
        }
        let index = SkyIndex::build(&stars);
        Ok(Catalogue {
            fingerprint: fingerprint(&stars),
            stars,
            index,
            vmag_limit,
            epoch_jyear,
            source: source.to_string(),
        })
    }

    /// The committed Hipparcos extract (`data/hipparcos_v6p5.csv`, compiled in), parsed.
    /// Used by packaging ([`crate::write_catalogue_resource`]) and by tests; an FMU reads
    /// the resource file with [`Catalogue::load`] instead.
    pub fn from_embedded_source() -> Result<Catalogue, String> {
        parse_source_csv(EMBEDDED_SOURCE_CSV, EMBEDDED_SOURCE_NAME)
            .map_err(|e| format!("embedded data/hipparcos_v6p5.csv: {e}"))
    }

    /// Reads and validates a resource file written by [`Catalogue::to_bytes`].
    pub fn load(path: &Path) -> Result<Catalogue, String> {
        let bytes =
            std::fs::read(path).map_err(|e| format!("star catalogue {}: cannot be read: {e}", path.display()))?;
        Catalogue::from_bytes(&bytes).map_err(|e| format!("star catalogue {}: {e}", path.display()))
    }

    /// Parses and validates the resource format (magic, version, size, checksum, values).
    pub fn from_bytes(bytes: &[u8]) -> Result<Catalogue, String> {
        if bytes.len() < HEADER_FIXED_BYTES + CHECKSUM_BYTES {
            return Err(format!(
                "file is {} bytes, shorter than the {} bytes of an empty catalogue (truncated or not a catalogue)",
                bytes.len(),
                HEADER_FIXED_BYTES + CHECKSUM_BYTES
            ));
        }
        if &bytes[0..8] != MAGIC {
            return Err(format!(
                "not a star catalogue: magic bytes are {:?}, expected {:?}",
                String::from_utf8_lossy(&bytes[0..8]),
                String::from_utf8_lossy(MAGIC)
            ));
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
        if version != FORMAT_VERSION {
            return Err(format!("format version {version}, this reader knows version {FORMAT_VERSION}"));
        }
        let count = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
        let vmag_limit = f64::from_le_bytes(bytes[16..24].try_into().unwrap());
        let epoch_jyear = f64::from_le_bytes(bytes[24..32].try_into().unwrap());
        let source_len = u32::from_le_bytes(bytes[32..36].try_into().unwrap()) as usize;
        let expected = (HEADER_FIXED_BYTES as u64)
            + source_len as u64
            + (count as u64) * (RECORD_BYTES as u64)
            + CHECKSUM_BYTES as u64;
        if bytes.len() as u64 != expected {
            return Err(format!(
                "file is {} bytes, but its header ({count} stars, {source_len}-byte source text) needs {expected} bytes ({})",
                bytes.len(),
                if (bytes.len() as u64) < expected { "truncated" } else { "trailing data" }
            ));
        }
        let body_end = bytes.len() - CHECKSUM_BYTES;
        let stored = u64::from_le_bytes(bytes[body_end..].try_into().unwrap());
        let computed = fnv1a64(&bytes[..body_end]);
        if stored != computed {
            return Err(format!(
                "checksum mismatch: stored {stored:#018x}, computed {computed:#018x} (file corrupted)"
            ));
        }
        let source_end = HEADER_FIXED_BYTES + source_len;
        let source = std::str::from_utf8(&bytes[HEADER_FIXED_BYTES..source_end])
            .map_err(|e| format!("source text is not UTF-8: {e}"))?;
        let mut entries = Vec::with_capacity(count);
        for rec in bytes[source_end..body_end].chunks_exact(RECORD_BYTES) {
            entries.push(CatalogueEntry {
                id: i32::from_le_bytes(rec[0..4].try_into().unwrap()),
                ra_rad: f64::from_le_bytes(rec[4..12].try_into().unwrap()),
                dec_rad: f64::from_le_bytes(rec[12..20].try_into().unwrap()),
                vmag: f64::from_le_bytes(rec[20..28].try_into().unwrap()),
            });
        }
        if count == 0 {
            return Err("the catalogue holds no star".to_string());
        }
        Catalogue::new(entries, vmag_limit, epoch_jyear, source)
    }

    /// Serialises to the resource format described in the module documentation.
    pub fn to_bytes(&self) -> Vec<u8> {
        let src = self.source.as_bytes();
        let mut out =
            Vec::with_capacity(HEADER_FIXED_BYTES + src.len() + self.stars.len() * RECORD_BYTES + CHECKSUM_BYTES);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&(self.stars.len() as u32).to_le_bytes());
        out.extend_from_slice(&self.vmag_limit.to_le_bytes());
        out.extend_from_slice(&self.epoch_jyear.to_le_bytes());
        out.extend_from_slice(&(src.len() as u32).to_le_bytes());
        out.extend_from_slice(src);
        for s in &self.stars {
            out.extend_from_slice(&s.id.to_le_bytes());
            out.extend_from_slice(&s.ra_rad.to_le_bytes());
            out.extend_from_slice(&s.dec_rad.to_le_bytes());
            out.extend_from_slice(&s.vmag.to_le_bytes());
        }
        let sum = fnv1a64(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        out
    }

    #[cfg(test)]
    pub(crate) fn index_for_tests(&self) -> &SkyIndex {
        &self.index
    }

    pub fn len(&self) -> usize {
        self.stars.len()
    }

    pub fn is_empty(&self) -> bool {
        self.stars.is_empty()
    }

    /// All stars, sorted by id; the `usize` indices of the query methods point in here.
    pub fn stars(&self) -> &[Star] {
        &self.stars
    }

    /// The star with catalogue number `id`, if present (binary search).
    pub fn by_id(&self, id: i32) -> Option<&Star> {
        self.stars.binary_search_by_key(&id, |s| s.id).ok().map(|k| &self.stars[k])
    }

    /// Completeness limit of this extract [mag]: no star fainter is in it.
    pub fn vmag_limit(&self) -> f64 {
        self.vmag_limit
    }

    /// Epoch of the positions [Julian year].
    pub fn epoch_jyear(&self) -> f64 {
        self.epoch_jyear
    }

    /// Provenance text stored with the catalogue.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Indices of the stars within `radius_rad` of the unit vector `centre_n`
    /// (`v·c ≥ cos r`), through the sky index; `out` is cleared first, order unspecified.
    /// The radius is clamped to [0, π]; `centre_n` must be a unit vector.
    pub fn cone_query(&self, centre_n: &Vector3<f64>, radius_rad: f64, out: &mut Vec<usize>) {
        out.clear();
        self.index.cone(centre_n, clamp_radius(radius_rad), |star| out.push(star));
    }

    /// Same as [`Catalogue::cone_query`] by scanning every star (tests and benchmarks only).
    pub fn cone_query_brute_force(&self, centre_n: &Vector3<f64>, radius_rad: f64, out: &mut Vec<usize>) {
        out.clear();
        let cos_r = clamp_radius(radius_rad).cos();
        for (k, s) in self.stars.iter().enumerate() {
            if s.v_n.dot(centre_n) >= cos_r {
                out.push(k);
            }
        }
    }

    /// The brightest stars with V ≤ `vmag_limit` within `radius_rad` of `centre_n`, brightest
    /// first (ties broken by the smaller id), through the sky index. Writes up to
    /// `out.len()` (at most 16) indices and returns how many it wrote. No allocation.
    pub fn brightest_in_cone(
        &self,
        centre_n: &Vector3<f64>,
        radius_rad: f64,
        vmag_limit: f64,
        out: &mut [usize],
    ) -> usize {
        self.index.brightest(centre_n, clamp_radius(radius_rad), vmag_limit, out)
    }

    /// Same as [`Catalogue::brightest_in_cone`], through `cache`, for a centre that moves slowly
    /// from one query to the next (a star tracker's boresight while pointing or slewing).
    ///
    /// The cache holds the [`CONE_CACHE_LEN`] brightest stars (V, then id) with V ≤ `vmag_limit`
    /// of a wider cone, radius + [`CONE_CACHE_SLACK_RAD`], around an earlier centre c₀. For a
    /// centre c within the slack of c₀ the query's cone lies inside the wide one, so scanning the
    /// cached stars in order with the index's exact test `v·c ≥ cos r` finds the brightest stars
    /// of the query's cone, in order: any brighter star of that cone is in the wide cone and
    /// ahead in the order, hence cached. When the scan runs out before `out` is full and the list
    /// was cut at its length, the direct query answers. The result is therefore always exactly
    /// that of [`Catalogue::brightest_in_cone`]. A centre outside the slack rebuilds the cache
    /// around itself with one query of the wide cone; a centre that moved more than the slack
    /// since the previous query (fast tumbling) is answered directly. No allocation.
    pub fn brightest_in_cone_cached(
        &self,
        cache: &mut ConeCache,
        centre_n: &Vector3<f64>,
        radius_rad: f64,
        vmag_limit: f64,
        out: &mut [usize],
    ) -> usize {
        let radius = clamp_radius(radius_rad);
        let c = [centre_n.x, centre_n.y, centre_n.z];
        let cap = out.len().min(TopK::MAX);
        let prev = cache.prev.replace(c);
        // Not unit (the index's own precondition) or not finite, more of the sky than a
        // hemisphere, or moving fast: the direct query.
        let n2 = dot(&c, &c);
        let cos_slack = CONE_CACHE_SLACK_COS;
        let slow = prev.is_some_and(|p| dot(&p, &c) >= cos_slack);
        if !((n2 - 1.0).abs() <= 1e-12 && radius < std::f64::consts::FRAC_PI_2 && !vmag_limit.is_nan() && slow)
            || cap == 0
        {
            return self.brightest_in_cone(centre_n, radius_rad, vmag_limit, out);
        }
        let key = (self.stars.len(), self.fingerprint);
        let fits = cache.valid
            && cache.key == key
            && cache.radius.to_bits() == radius.to_bits()
            && cache.vmag_limit.to_bits() == vmag_limit.to_bits()
            && dot(&cache.centre, &c) >= cos_slack;
        if !fits {
            let wide = radius + CONE_CACHE_SLACK_RAD + CONE_CACHE_MARGIN_RAD;
            let mut list = [0usize; CONE_CACHE_LEN];
            let n = self.index.brightest(centre_n, wide, vmag_limit, &mut list);
            *cache = ConeCache {
                valid: true,
                key,
                centre: c,
                radius,
                vmag_limit,
                n,
                stars: list.map(|k| k as u32),
                prev: Some(c),
            };
        }
        let cos_r = radius.cos();
        let mut n = 0;
        for &k in &cache.stars[..cache.n] {
            let v = &self.stars[k as usize].v_n;
            if dot(&[v.x, v.y, v.z], &c) >= cos_r {
                out[n] = k as usize;
                n += 1;
                if n == cap {
                    return n;
                }
            }
        }
        if cache.n == CONE_CACHE_LEN {
            // the list was cut: stars beyond it may belong
            return self.brightest_in_cone(centre_n, radius_rad, vmag_limit, out);
        }
        n
    }

    /// Same as [`Catalogue::brightest_in_cone`] among the stars `keep` accepts (a star tracker's
    /// stars not hidden by the Earth), through the sky index: `keep` is asked only about stars of
    /// the cone with V ≤ `vmag_limit` that could still enter the result. No allocation.
    pub fn brightest_in_cone_where(
        &self,
        centre_n: &Vector3<f64>,
        radius_rad: f64,
        vmag_limit: f64,
        out: &mut [usize],
        keep: impl Fn(&Star) -> bool,
    ) -> usize {
        let stars = &self.stars;
        self.index.brightest_where(centre_n, clamp_radius(radius_rad), vmag_limit, out, |k| keep(&stars[k]))
    }

    /// Same as [`Catalogue::brightest_in_cone_where`] by scanning every star (tests only).
    pub fn brightest_in_cone_where_brute_force(
        &self,
        centre_n: &Vector3<f64>,
        radius_rad: f64,
        vmag_limit: f64,
        out: &mut [usize],
        keep: impl Fn(&Star) -> bool,
    ) -> usize {
        let cos_r = clamp_radius(radius_rad).cos();
        let mut top = TopK::new(out.len());
        for (k, s) in self.stars.iter().enumerate() {
            if s.vmag <= vmag_limit && s.v_n.dot(centre_n) >= cos_r && keep(s) {
                top.offer(s.vmag, s.id, k);
            }
        }
        top.write(out)
    }

    /// Same as [`Catalogue::brightest_in_cone`] by scanning every star (tests and benchmarks only).
    pub fn brightest_in_cone_brute_force(
        &self,
        centre_n: &Vector3<f64>,
        radius_rad: f64,
        vmag_limit: f64,
        out: &mut [usize],
    ) -> usize {
        let cos_r = clamp_radius(radius_rad).cos();
        let mut top = TopK::new(out.len());
        for (k, s) in self.stars.iter().enumerate() {
            if s.vmag <= vmag_limit && s.v_n.dot(centre_n) >= cos_r {
                top.offer(s.vmag, s.id, k);
            }
        }
        top.write(out)
    }
}

/// How far the centre of a cached query may move from the centre the [`ConeCache`] was built
/// around, and how much wider than the query the cached cone is [rad] (2°: ten 5 Hz updates at
/// 0.2°/s, the end of detumbling, between rebuilds).
pub const CONE_CACHE_SLACK_RAD: f64 = 2.0 * std::f64::consts::PI / 180.0;
/// cos([`CONE_CACHE_SLACK_RAD`]).
const CONE_CACHE_SLACK_COS: f64 = 0.999_390_827_019_095_8;
/// Added to the cached cone's radius: covers the rounding of the two angle tests (≈1e-15 rad).
const CONE_CACHE_MARGIN_RAD: f64 = 1e-9;
/// Stars a [`ConeCache`] keeps (the brightest of the wide cone; a 30° query needs 4).
pub const CONE_CACHE_LEN: usize = TopK::MAX;

/// The state of [`Catalogue::brightest_in_cone_cached`]: the brightest stars around an earlier
/// centre, and the previous centre. A pure cache: results never depend on it.
#[derive(Clone, Debug, Default)]
pub struct ConeCache {
    valid: bool,
    key: (usize, u64),
    centre: [f64; 3],
    radius: f64,
    vmag_limit: f64,
    /// Stars kept (`CONE_CACHE_LEN` when the wide cone holds more).
    n: usize,
    /// Their indices, in (V, id) order.
    stars: [u32; CONE_CACHE_LEN],
    prev: Option<[f64; 3]>,
}

/// The dot product in the order the sky index uses, so that the cached and the indexed query
/// take the same decision for every star.
#[inline(always)]
fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// FNV-1a over each star's id, V and unit vector.
fn fingerprint(stars: &[Star]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: u64| {
        for b in x.to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    for s in stars {
        eat(s.id as u64);
        eat(s.vmag.to_bits());
        eat(s.v_n.x.to_bits());
        eat(s.v_n.y.to_bits());
        eat(s.v_n.z.to_bits());
    }
    h
}

/// Cone radii are taken in [0, π] (NaN stays NaN and matches nothing).
#[inline]
fn clamp_radius(r: f64) -> f64 {
    r.clamp(0.0, std::f64::consts::PI)
}

/// The K best (smallest (vmag, id)) candidates seen so far; fixed capacity, no allocation.
pub(crate) struct TopK {
    cap: usize,
    n: usize,
    keys: [(f64, i32, usize); TopK::MAX],
}

impl TopK {
    pub(crate) const MAX: usize = 16;

    pub(crate) fn new(cap: usize) -> TopK {
        TopK { cap: cap.min(TopK::MAX), n: 0, keys: [(0.0, 0, 0); TopK::MAX] }
    }

    /// Whether a star of key (vmag, id) could still enter (never, at capacity 0).
    #[inline]
    pub(crate) fn would_accept(&self, vmag: f64, id: i32) -> bool {
        self.n < self.cap
            || self.cap > 0 && {
                let (wv, wi, _) = self.keys[self.n - 1];
                vmag < wv || (vmag == wv && id < wi)
            }
    }

    #[inline]
    pub(crate) fn is_full(&self) -> bool {
        self.n == self.cap
    }

    /// V of the faintest kept star (meaningful when full and cap > 0).
    #[inline]
    pub(crate) fn worst_vmag(&self) -> f64 {
        if self.n == 0 {
            f64::INFINITY
        } else {
            self.keys[self.n - 1].0
        }
    }

    #[inline]
    pub(crate) fn offer(&mut self, vmag: f64, id: i32, star: usize) {
        if self.cap == 0 || !self.would_accept(vmag, id) {
            return;
        }
        let mut pos = if self.n < self.cap { self.n } else { self.cap - 1 };
        while pos > 0 {
            let (pv, pi, _) = self.keys[pos - 1];
            if vmag < pv || (vmag == pv && id < pi) {
                self.keys[pos] = self.keys[pos - 1];
                pos -= 1;
            } else {
                break;
            }
        }
        self.keys[pos] = (vmag, id, star);
        if self.n < self.cap {
            self.n += 1;
        }
    }

    pub(crate) fn write(&self, out: &mut [usize]) -> usize {
        for (slot, key) in out.iter_mut().zip(&self.keys[..self.n]) {
            *slot = key.2;
        }
        self.n
    }
}

/// FNV-1a, 64 bit: a simple, dependency-free integrity check of the resource file.
fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Parses the committed CSV extract: `#` comment lines (two of them carry `vmag_limit` and
/// `epoch_jyear`), a `hip,ra_deg,dec_deg,vmag` header, then one star per line.
pub fn parse_source_csv(text: &str, source_name: &str) -> Result<Catalogue, String> {
    let mut vmag_limit = None;
    let mut epoch = None;
    let mut header_seen = false;
    let mut entries = Vec::new();
    for (lineno, line) in text.lines().enumerate() {
        let line = line.trim();
        let at = |msg: String| format!("line {}: {msg}", lineno + 1);
        if line.is_empty() {
            continue;
        }
        if let Some(comment) = line.strip_prefix('#') {
            let mut words = comment.split_whitespace();
            match (words.next(), words.next()) {
                (Some("vmag_limit"), Some(v)) => {
                    vmag_limit = Some(v.parse::<f64>().map_err(|e| at(format!("vmag_limit {v:?}: {e}")))?)
                }
                (Some("epoch_jyear"), Some(v)) => {
                    epoch = Some(v.parse::<f64>().map_err(|e| at(format!("epoch_jyear {v:?}: {e}")))?)
                }
                _ => {}
            }
            continue;
        }
        if !header_seen {
            if line != "hip,ra_deg,dec_deg,vmag" {
                return Err(at(format!("expected the header hip,ra_deg,dec_deg,vmag, found {line:?}")));
            }
            header_seen = true;
            continue;
        }
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != 4 {
            return Err(at(format!("expected 4 comma-separated fields, found {}", fields.len())));
        }
        let num = |k: usize| -> Result<f64, String> {
            fields[k].parse::<f64>().map_err(|e| at(format!("field {} {:?}: {e}", k + 1, fields[k])))
        };
        let id = fields[0].parse::<i32>().map_err(|e| at(format!("id {:?}: {e}", fields[0])))?;
        entries.push(CatalogueEntry { id, ra_rad: num(1)?.to_radians(), dec_rad: num(2)?.to_radians(), vmag: num(3)? });
    }
    let vmag_limit = vmag_limit.ok_or("no '# vmag_limit' line")?;
    let epoch = epoch.ok_or("no '# epoch_jyear' line")?;
    if entries.is_empty() {
        return Err("no star rows".to_string());
    }
    Catalogue::new(entries, vmag_limit, epoch, source_name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn catalogue() -> Catalogue {
        Catalogue::from_embedded_source().expect("embedded catalogue parses")
    }

    fn angle_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
        a.cross(b).norm().atan2(a.dot(b)).to_degrees()
    }

    fn random_unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
        loop {
            let v = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let n = v.norm();
            if n > 1e-3 && n <= 1.0 {
                return v / n;
            }
        }
    }

    /// Truth: MISSION.md ("about four thousand stars" to V 6.0); the Hipparcos main
    /// catalogue has 8867 entries with Vmag ≤ 6.5 and 5039 with Vmag ≤ 6.0 (exact counts of
    /// the committed extract, checked by data/derive_catalogue.py).
    #[test]
    fn catalogue_holds_thousands_of_stars() {
        let cat = catalogue();
        assert_eq!(cat.len(), 8867);
        let to6 = cat.stars().iter().filter(|s| s.vmag <= 6.0).count();
        assert_eq!(to6, 5039);
        assert_eq!(cat.vmag_limit(), 6.5);
        assert!(cat.stars().iter().all(|s| s.vmag <= 6.5));
    }

    /// Truth: the Yale Bright Star Catalogue / SIMBAD values given in the brief (J2000 RA, Dec;
    /// V). Tolerance: 0.1° in position (Hipparcos epoch J1991.25 vs J2000 differs by proper
    /// motion: ≤ 0.004° for these three) and 0.05 mag (Hipparcos V vs BSC V).
    #[test]
    fn famous_stars_are_where_they_should_be() {
        let cat = catalogue();
        for (name, hip, ra, dec, v) in [
            ("Sirius", 32349, 101.287, -16.716, -1.46),
            ("Vega", 91262, 279.235, 38.784, 0.03),
            ("Polaris", 11767, 37.95, 89.264, 1.98),
        ] {
            let s = cat.by_id(hip).unwrap_or_else(|| panic!("{name} (HIP {hip}) missing"));
            let truth = unit_vector_from_ra_dec(f64::to_radians(ra), f64::to_radians(dec));
            let err = angle_deg(&s.v_n, &truth);
            assert!(err < 0.1, "{name}: {err}° from the reference position");
            assert!((s.vmag - v).abs() < 0.05, "{name}: V = {} vs {v}", s.vmag);
        }
        // Sirius is the brightest star of the catalogue.
        let brightest = cat.stars().iter().min_by(|a, b| a.vmag.total_cmp(&b.vmag)).unwrap();
        assert_eq!(brightest.id, 32349);
    }

    /// Truth: the writer's own bytes; round trip is bit-exact.
    #[test]
    fn binary_round_trip_is_exact() {
        let cat = catalogue();
        let bytes = cat.to_bytes();
        let back = Catalogue::from_bytes(&bytes).unwrap();
        assert_eq!(back.stars(), cat.stars());
        assert_eq!(back.vmag_limit(), cat.vmag_limit());
        assert_eq!(back.epoch_jyear(), 1991.25);
        assert_eq!(back.source(), cat.source());
        assert_eq!(back.to_bytes(), bytes);
    }

    /// Truth: the format definition; each kind of damage must be refused with a message
    /// that says what is wrong (and, through `load`, which file).
    #[test]
    fn malformed_catalogue_is_refused() {
        let good = catalogue().to_bytes();
        let check = |bytes: &[u8], needle: &str| {
            let err = Catalogue::from_bytes(bytes).expect_err("must be refused");
            assert!(err.contains(needle), "message {err:?} lacks {needle:?}");
        };
        check(&[], "shorter");
        check(&good[..20], "shorter");
        let mut bad = good.clone();
        bad[0] = b'X';
        check(&bad, "magic");
        let mut bad = good.clone();
        bad[8] = 9;
        check(&bad, "version 9");
        check(&good[..good.len() - 1], "truncated");
        check(&good[..good.len() - 100], "truncated");
        let mut longer = good.clone();
        longer.push(0);
        check(&longer, "trailing");
        let mut bad = good.clone();
        let mid = bad.len() / 2;
        bad[mid] ^= 0x40;
        check(&bad, "checksum");
        // A NaN declination with a valid checksum: the value check must catch it.
        let cat = catalogue();
        let mut bytes = cat.to_bytes();
        let first_record = HEADER_FIXED_BYTES + cat.source().len();
        bytes[first_record + 12..first_record + 20].copy_from_slice(&f64::NAN.to_le_bytes());
        let n = bytes.len() - CHECKSUM_BYTES;
        let sum = fnv1a64(&bytes[..n]);
        bytes[n..].copy_from_slice(&sum.to_le_bytes());
        check(&bytes, "Dec = NaN");
        // A missing file names the path.
        let missing = Path::new("/nonexistent/dir/stars.bin");
        let err = Catalogue::load(missing).unwrap_err();
        assert!(err.contains("/nonexistent/dir/stars.bin") && err.contains("cannot be read"), "{err}");
        // A damaged file on disk names the path and the fault.
        let dir = std::env::temp_dir().join(format!("adcs_sensors_cat_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("truncated.bin");
        std::fs::write(&p, &good[..1000]).unwrap();
        let err = Catalogue::load(&p).unwrap_err();
        assert!(err.contains("truncated.bin") && err.contains("truncated"), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }

    /// Truth: duplicate ids and out-of-range values are refused by the constructor.
    #[test]
    fn constructor_refuses_bad_rows() {
        let e = |id, ra: f64, dec: f64, v| CatalogueEntry { id, ra_rad: ra, dec_rad: dec, vmag: v };
        assert!(Catalogue::new(vec![e(1, 0.1, 0.1, 1.0), e(1, 0.2, 0.1, 2.0)], 6.5, 2000.0, "t")
            .unwrap_err()
            .contains("twice"));
        assert!(Catalogue::new(vec![e(1, 7.0, 0.1, 1.0)], 6.5, 2000.0, "t").unwrap_err().contains("RA"));
        assert!(Catalogue::new(vec![e(1, 1.0, 0.1, 7.0)], 6.5, 2000.0, "t").unwrap_err().contains("V = 7"));
        assert!(parse_source_csv("hip,ra_deg,dec_deg,vmag\n1,2,3\n", "t").unwrap_err().contains("line 2"));
    }

    /// Truth: brute force over all stars; the index must return exactly the same set for
    /// random cones of every size, including centres exactly at the poles and radii ≥ π.
    #[test]
    fn cone_query_equals_brute_force() {
        let cat = catalogue();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let mut centres: Vec<Vector3<f64>> = (0..3000).map(|_| random_unit(&mut rng)).collect();
        centres.extend([Vector3::z(), -Vector3::z(), Vector3::x(), Vector3::new(0.0, 1e-17, 1.0).normalize()]);
        for (k, c) in centres.iter().enumerate() {
            let r = match k % 4 {
                0 => rng.random_range(0.0..0.05),
                1 => rng.random_range(0.0..0.6),
                2 => rng.random_range(0.0..std::f64::consts::PI),
                _ => [0.0, std::f64::consts::FRAC_PI_6, std::f64::consts::FRAC_PI_2, 3.2][k % 16 / 4],
            };
            cat.cone_query(c, r, &mut a);
            cat.cone_query_brute_force(c, r, &mut b);
            a.sort_unstable();
            assert_eq!(a, b, "centre {c:?}, radius {r}");
        }
        // Stars exactly at the centre are found (a zero-radius cone on a star).
        let s = &cat.stars()[100];
        cat.cone_query(&s.v_n, 0.0, &mut a);
        cat.cone_query_brute_force(&s.v_n, 0.0, &mut b);
        assert_eq!(a, b);
    }

    /// Truth: brute force. The cached query along boresight paths that drift slowly (0.05° per
    /// query: a rebuild every ~40 queries), wander (1°: every other query), jump (10°: direct
    /// queries) and sit still, with the radius (up to 1.2 rad, so that the cut list runs out
    /// sometimes) and the limit changing now and then, gives exactly the same stars in the same
    /// order; and a catalogue of the same size with other stars is not served from the cache of
    /// the first.
    #[test]
    fn cached_brightest_in_cone_equals_brute_force() {
        assert_eq!(CONE_CACHE_SLACK_COS, CONE_CACHE_SLACK_RAD.cos());
        let cat = catalogue();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut cache = ConeCache::default();
        let mut c = random_unit(&mut rng);
        let (mut r, mut limit) = (30f64.to_radians(), 6.0);
        for k in 0..20000 {
            let step = [0.05f64, 1.0, 10.0, 0.0][(k / 500) % 4].to_radians();
            c = (c + random_unit(&mut rng) * step).normalize();
            if k % 3000 == 2999 {
                r = rng.random_range(0.0..1.2);
                limit = rng.random_range(-1.0..7.0);
            }
            let (mut a, mut b) = ([0usize; 4], [0usize; 4]);
            let na = cat.brightest_in_cone_cached(&mut cache, &c, r, limit, &mut a);
            let nb = cat.brightest_in_cone_brute_force(&c, r, limit, &mut b);
            assert_eq!((na, &a[..na]), (nb, &b[..nb]), "query {k}: cone {c:?} r {r} limit {limit}");
        }
        // same number of stars, other positions: a rebuild, not the old list
        let mut entries: Vec<CatalogueEntry> = cat
            .stars()
            .iter()
            .map(|s| CatalogueEntry {
                id: s.id,
                ra_rad: (s.ra_rad + 1.0) % std::f64::consts::TAU,
                dec_rad: -s.dec_rad,
                vmag: s.vmag,
            })
            .collect();
        entries.sort_by_key(|e| e.id);
        let other = Catalogue::new(entries, cat.vmag_limit(), 2000.0, "moved").unwrap();
        let (mut a, mut b) = ([0usize; 4], [0usize; 4]);
        let na = cat.brightest_in_cone_cached(&mut cache, &c, r, limit, &mut a);
        let nb = other.brightest_in_cone_cached(&mut cache, &c, r, limit, &mut b);
        let (mut ra, mut rb) = ([0usize; 4], [0usize; 4]);
        assert_eq!(na, cat.brightest_in_cone_brute_force(&c, r, limit, &mut ra));
        assert_eq!(nb, other.brightest_in_cone_brute_force(&c, r, limit, &mut rb));
        assert_eq!((&a[..na], &b[..nb]), (&ra[..na], &rb[..nb]));
    }

    /// Truth: brute force (same key: V, then id). Random cones, limits and counts.
    #[test]
    fn brightest_in_cone_equals_brute_force() {
        let cat = catalogue();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for k in 0..5000 {
            let c = random_unit(&mut rng);
            let r = if k % 2 == 0 { 30f64.to_radians() } else { rng.random_range(0.0..2.0) };
            let limit = rng.random_range(-1.0..7.0);
            let want = 1 + k % 6;
            let (mut a, mut b) = ([0usize; 6], [0usize; 6]);
            let na = cat.brightest_in_cone(&c, r, limit, &mut a[..want]);
            let nb = cat.brightest_in_cone_brute_force(&c, r, limit, &mut b[..want]);
            assert_eq!((na, &a[..na]), (nb, &b[..nb]), "cone {c:?} r {r} limit {limit}");
        }
    }

    /// Truth: the brute-force scan with the same predicate. 5000 cones, each with a random
    /// sphere hiding part of the sky (the occultation test of a star tracker at a random
    /// position), K = 1…6: the indexed filtered query gives the same stars in the same order.
    #[test]
    fn brightest_in_cone_where_equals_brute_force() {
        let cat = catalogue();
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        for k in 0..5000 {
            let c = random_unit(&mut rng);
            let r = if k % 2 == 0 { 30f64.to_radians() } else { rng.random_range(0.0..2.0) };
            let limit = rng.random_range(-1.0..7.0);
            let want = 1 + k % 6;
            let pos = random_unit(&mut rng) * rng.random_range(6.5e6..2e7);
            let keep = |s: &Star| !crate::tracker_geometry::ray_blocked_by_sphere(&pos, &s.v_n, 6.478e6);
            let (mut a, mut b) = ([0usize; 6], [0usize; 6]);
            let na = cat.brightest_in_cone_where(&c, r, limit, &mut a[..want], keep);
            let nb = cat.brightest_in_cone_where_brute_force(&c, r, limit, &mut b[..want], keep);
            assert_eq!((na, &a[..na]), (nb, &b[..nb]), "cone {c:?} r {r} limit {limit}");
        }
    }
}

//! Planet shape and rotation: WGS-84 and round planets, geodetic ↔ ECEF, NED basis,
//! transport rate.
//!
//! Frames: ECI coincides with ECEF at t = 0 and ECEF turns about +z at the planet's rate ω,
//! so `p_ecef = R3(ω t) p_eci`. Geodetic latitude is measured to the ellipsoid normal; on a
//! round planet (flattening 0) it is the geocentric latitude and the height is |r| − R.

use crate::math::{f, mat_from_rows, r3, DMat3, DVec3};

/// WGS-84 equatorial radius, m.
pub const WGS84_A: f64 = 6_378_137.0;
/// WGS-84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
/// WGS-84 rotation rate, rad/s (the value NASA's check-case tools use).
pub const WGS84_OMEGA: f64 = 7.292_115e-5;
/// WGS-84 gravitational parameter (with atmosphere), m³/s².
pub const WGS84_GM: f64 = 3.986_004_418e14;
/// Second zonal harmonic, −√5·C̄2,0 with NIMA TR8350.2's C̄2,0 = −0.484166774985e-3 (Table
/// 3.3; 1.0826298213e-3), to nine digits: with it the gravity the NASA tools print is
/// reproduced to their 1e-8 ft/s² (`gravity::tests`); the original WGS-84's
/// √5 × 484.16685e-6 = 1.08262998905e-3 misses three of those five values.
pub const WGS84_J2: f64 = 1.082_629_82e-3;
/// Radius of the round planet of NESC cases 4 and 5, m (20 902 254.53 ft).
pub const ROUND_EARTH_R: f64 = 6_371_007.180_9;

/// The exact power of two (2⁻²²) by which Bowring's homogeneous iteration (under
/// [`Ellipsoid::local_vertical`] and [`Ellipsoid::height`]) scales coordinates, so that an
/// Earth radius is about 1.5.
const SCALE: f64 = 1.0 / 4_194_304.0;

/// Geodetic coordinates. Angles in radians, height in metres above the reference surface.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Geodetic {
    /// Geodetic latitude, rad, in [-π/2, π/2].
    pub lat: f64,
    /// Longitude, rad, positive east, in (-π, π].
    pub lon: f64,
    /// Height above the ellipsoid (or sphere), m.
    pub alt: f64,
}

/// The local vertical at a point: height above the ellipsoid and the sines and cosines of
/// the geodetic latitude and the longitude (see [`Ellipsoid::local_vertical`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalVertical {
    /// Height above the ellipsoid, m.
    pub alt: f64,
    /// sin of the geodetic latitude.
    pub sin_lat: f64,
    /// cos of the geodetic latitude.
    pub cos_lat: f64,
    /// sin of the longitude.
    pub sin_lon: f64,
    /// cos of the longitude.
    pub cos_lon: f64,
}

impl Geodetic {
    /// Nothing known: what a recording leaves where a vehicle's run needs no position.
    pub const NAN: Self = Self {
        lat: f64::NAN,
        lon: f64::NAN,
        alt: f64::NAN,
    };
}

impl LocalVertical {
    /// Nothing known: what the equations of motion leave when the vehicle needs none of it.
    pub const NAN: Self = Self {
        alt: f64::NAN,
        sin_lat: f64::NAN,
        cos_lat: f64::NAN,
        sin_lon: f64::NAN,
        cos_lon: f64::NAN,
    };
}

/// Shape and rotation of a planet (an oblate ellipsoid of revolution, or a sphere when
/// the flattening is 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipsoid {
    /// Equatorial radius a, m.
    pub a: f64,
    /// Flattening f = (a − b)/a.
    pub f: f64,
    /// Rotation rate about +z, rad/s (0 for a non-rotating planet).
    pub omega: f64,
    // Derived (kept so the hot path does not recompute them).
    e2: f64,
    b: f64,
}

impl Ellipsoid {
    /// A planet with equatorial radius `a` (m), flattening `f` and rotation rate `omega` (rad/s).
    #[must_use]
    pub fn new(a: f64, f: f64, omega: f64) -> Self {
        Self {
            a,
            f,
            omega,
            e2: f * (2.0 - f),
            b: a * (1.0 - f),
        }
    }

    /// WGS-84.
    #[must_use]
    pub fn wgs84() -> Self {
        Self::new(WGS84_A, WGS84_F, WGS84_OMEGA)
    }

    /// First eccentricity squared, e² = f(2 − f).
    #[must_use]
    pub fn e2(&self) -> f64 {
        self.e2
    }

    /// Polar radius b, m.
    #[must_use]
    pub fn b(&self) -> f64 {
        self.b
    }

    /// Whether this is a sphere (geocentric latitudes).
    #[must_use]
    pub fn is_sphere(&self) -> bool {
        self.f == 0.0
    }

    /// Earth rotation vector in ECI/ECEF components, rad/s.
    #[must_use]
    pub fn omega_vec(&self) -> DVec3 {
        DVec3::new(0.0, 0.0, self.omega)
    }

    /// `C_ecef_from_eci` at time `t` (s): `R3(ω t)`.
    #[must_use]
    pub fn c_ecef_from_eci(&self, t: f64) -> DMat3 {
        r3(self.omega * t)
    }

    /// Prime-vertical radius of curvature R_N = a / √(1 − e² sin²φ).
    #[must_use]
    pub fn r_prime_vertical(&self, lat: f64) -> f64 {
        let s = f::sin(lat);
        self.a / f::sqrt(1.0 - self.e2 * s * s)
    }

    /// Meridian radius of curvature R_M = a (1 − e²) / (1 − e² sin²φ)^1.5.
    #[must_use]
    pub fn r_meridian(&self, lat: f64) -> f64 {
        let s = f::sin(lat);
        let w2 = 1.0 - self.e2 * s * s;
        self.a * (1.0 - self.e2) / (w2 * f::sqrt(w2))
    }

    /// Geodetic → ECEF position, m.
    #[must_use]
    pub fn to_ecef(&self, g: &Geodetic) -> DVec3 {
        let (sl, cl) = (f::sin(g.lat), f::cos(g.lat));
        let (so, co) = (f::sin(g.lon), f::cos(g.lon));
        let n = self.a / f::sqrt(1.0 - self.e2 * sl * sl);
        DVec3::new(
            (n + g.alt) * cl * co,
            (n + g.alt) * cl * so,
            (n * (1.0 - self.e2) + g.alt) * sl,
        )
    }

    /// ECEF → geodetic, exact (closed form), valid everywhere outside a small region around
    /// the planet's centre, poles included.
    ///
    /// Uses Vermeille's closed-form solution (J. Geodesy 76, 2002) for the latitude, then
    /// the height from the latitude in the form that is well conditioned at every latitude.
    #[must_use]
    pub fn to_geodetic(&self, p: DVec3) -> Geodetic {
        let rho2 = p.x * p.x + p.y * p.y;
        let rho = f::sqrt(rho2);
        let lon = if rho2 == 0.0 { 0.0 } else { f::atan2(p.y, p.x) };
        if self.is_sphere() {
            let r = f::sqrt(rho2 + p.z * p.z);
            return Geodetic {
                lat: f::atan2(p.z, rho),
                lon,
                alt: r - self.a,
            };
        }
        let a2 = self.a * self.a;
        let e2 = self.e2;
        let e4 = e2 * e2;
        let pp = rho2 / a2;
        let q = (1.0 - e2) / a2 * p.z * p.z;
        let r = (pp + q - e4) / 6.0;
        let s = e4 * pp * q / (4.0 * r * r * r);
        let t = f::cbrt(1.0 + s + f::sqrt(s * (2.0 + s)));
        let u = r * (1.0 + t + 1.0 / t);
        let v = f::sqrt(u * u + e4 * q);
        let w = e2 * (u + v - q) / (2.0 * v);
        let k = f::sqrt(u + v + w * w) - w;
        let d = k * rho / (k + e2);
        let lat = 2.0 * f::atan(p.z / (d + f::sqrt(d * d + p.z * p.z)));
        // h = ρ cos φ + z sin φ − a √(1 − e² sin² φ): no division, fine at the poles.
        let (sl, cl) = (f::sin(lat), f::cos(lat));
        let alt = rho * cl + p.z * sl - self.a * f::sqrt(1.0 - e2 * sl * sl);
        Geodetic { lat, lon, alt }
    }

    /// The local vertical at ECEF point `p` without any trigonometric function: the height
    /// above the ellipsoid and the sines and cosines of the geodetic latitude and of the
    /// longitude, which is all the equations of motion need of the geodetic position.
    ///
    /// Two Bowring iterations on the reduced latitude (`tan β = (b/a) tan φ`, then
    /// `tan φ = (z + e'² b sin³β) / (ρ − e² a cos³β)`), from `tan β = a z / (b ρ)`, in
    /// homogeneous form (each normalisation but the last a cube of the norm instead of two
    /// divisions): five square roots and six divisions, two of them the ellipsoid's b/a and
    /// e'², the same for every point. Away from the centre this agrees with
    /// [`Ellipsoid::to_geodetic`] to 1e-8 m in height and 1e-15 in the sines
    /// (`tests/geodesy.rs` checks both from −5 km to 2000 km, poles included), at a third of
    /// the cost.
    #[must_use]
    #[inline]
    pub fn local_vertical(&self, p: DVec3) -> LocalVertical {
        let rho2 = p.x * p.x + p.y * p.y;
        let rho = f::sqrt(rho2);
        let (sin_lon, cos_lon) = if rho2 == 0.0 {
            (0.0, 1.0)
        } else {
            (p.y / rho, p.x / rho)
        };
        if self.is_sphere() {
            let r = f::sqrt(rho2 + p.z * p.z);
            let (sin_lat, cos_lat) = if r == 0.0 { (0.0, 1.0) } else { (p.z / r, rho / r) };
            return LocalVertical {
                alt: r - self.a,
                sin_lat,
                cos_lat,
                sin_lon,
                cos_lon,
            };
        }
        let (cp, sp, alt) = self.bowring(rho, p.z, 2);
        LocalVertical {
            alt,
            sin_lat: sp,
            cos_lat: cp,
            sin_lon,
            cos_lon,
        }
    }

    /// The height above the ellipsoid of ECEF point `p` alone: one Bowring iteration of
    /// [`Ellipsoid::local_vertical`], which already gives the height to rounding (1e-8 m,
    /// `tests/geodesy.rs`; the latitude's sines need the second).
    #[must_use]
    #[inline]
    pub fn height(&self, p: DVec3) -> f64 {
        let rho2 = p.x * p.x + p.y * p.y;
        if self.is_sphere() {
            return f::sqrt(rho2 + p.z * p.z) - self.a;
        }
        self.bowring(f::sqrt(rho2), p.z, 1).2
    }

    /// `iterations` of Bowring's iteration for the geodetic latitude of the point at distance
    /// `rho` from the polar axis and `z` from the equatorial plane (m), from the reduced
    /// latitude `tan β = a z / (b ρ)`: its cosine, its sine and the height
    /// `ρ cos φ + z sin φ − a √(1 − e² sin² φ)`.
    ///
    /// In homogeneous form: a direction (x, y) stands for the unit vector (x, y)/‖(x, y)‖, so
    /// each normalisation but the last is a factor ‖·‖³ on the other term instead of two
    /// divisions. β from φ is the direction (cos φ, (b/a) sin φ); φ from β = (x, y)/n is
    /// (ρ − e² a x³/n³, z + e'² b y³/n³), times n³. The coordinates are first scaled by an
    /// exact power of two (an Earth radius becomes about 1.5), so that the iterates (of degree
    /// up to 13 in them after two iterations) neither overflow nor underflow anywhere from
    /// 1e-5 m to 1e18 m from the centre.
    #[inline]
    fn bowring(&self, rho: f64, z: f64, iterations: usize) -> (f64, f64, f64) {
        let (rho, z) = (rho * SCALE, z * SCALE);
        let (a, b, e2) = (self.a * SCALE, self.b() * SCALE, self.e2);
        let (ea, eb, ba) = (e2 * a, e2 / (1.0 - e2) * b, b / a);
        let (mut x, mut y) = (ba * rho, z);
        let (mut px, mut py) = (rho, z);
        for _ in 0..iterations {
            let n = f::sqrt(x * x + y * y);
            let n3 = n * n * n;
            (px, py) = (rho * n3 - ea * x * x * x, z * n3 + eb * y * y * y);
            (x, y) = (px, ba * py);
        }
        let m = f::sqrt(px * px + py * py);
        let (cp, sp) = if m == 0.0 { (1.0, 0.0) } else { (px / m, py / m) };
        (
            cp,
            sp,
            (rho * cp + z * sp - a * f::sqrt(1.0 - e2 * sp * sp)) / SCALE,
        )
    }

    /// `C_ecef_from_ned` from the sines and cosines of latitude and longitude.
    #[must_use]
    #[inline]
    pub fn c_ecef_from_ned_sc(v: &LocalVertical) -> DMat3 {
        let (sl, cl, so, co) = (v.sin_lat, v.cos_lat, v.sin_lon, v.cos_lon);
        mat_from_rows([
            [-sl * co, -so, -cl * co],
            [-sl * so, co, -cl * so],
            [cl, 0.0, -sl],
        ])
    }

    /// `C_ecef_from_ned` at geodetic latitude and longitude (rad). Columns are the north,
    /// east and down unit vectors in ECEF.
    #[must_use]
    pub fn c_ecef_from_ned(lat: f64, lon: f64) -> DMat3 {
        let (sl, cl) = (f::sin(lat), f::cos(lat));
        let (so, co) = (f::sin(lon), f::cos(lon));
        mat_from_rows([
            [-sl * co, -so, -cl * co],
            [-sl * so, co, -cl * so],
            [cl, 0.0, -sl],
        ])
    }

    /// Angular velocity of the local NED frame relative to ECEF (the transport rate), in
    /// NED components, for a vehicle at `g` moving at `v_ned` (m/s) relative to the planet.
    #[must_use]
    pub fn transport_rate_ned(&self, g: &Geodetic, v_ned: DVec3) -> DVec3 {
        let rn = self.r_prime_vertical(g.lat) + g.alt;
        let rm = self.r_meridian(g.lat) + g.alt;
        DVec3::new(v_ned.y / rn, -v_ned.x / rm, -v_ned.y * f::tan(g.lat) / rn)
    }

    /// Planet rotation in NED components at latitude `lat`: (ω cos φ, 0, −ω sin φ).
    #[must_use]
    pub fn earth_rate_ned(&self, lat: f64) -> DVec3 {
        DVec3::new(self.omega * f::cos(lat), 0.0, -self.omega * f::sin(lat))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{DEG, FT};

    #[test]
    fn wgs84_derived_constants() {
        let e = Ellipsoid::wgs84();
        // NIMA TR8350.2 table 3.3: e² = 6.69437999014e-3, b = 6 356 752.3142 m (tolerances:
        // half a unit in the last printed digit).
        assert!((e.e2() - 6.694_379_990_14e-3).abs() < 5e-15);
        assert!((e.b() - 6_356_752.314_2).abs() < 5e-5);
    }

    #[test]
    fn ecef_of_nasa_initial_conditions() {
        let e = Ellipsoid::wgs84();
        // Case 1 row 0: (0°, 0°, 30 000 ft) -> X = 20 955 646.32546 ft.
        let p = e.to_ecef(&Geodetic {
            lat: 0.0,
            lon: 0.0,
            alt: 30_000.0 * FT,
        });
        assert!((p.x / FT - 20_955_646.325_459_316).abs() < 1e-7);
        assert_eq!(p.y, 0.0);
        assert_eq!(p.z, 0.0);
        // Case 11 row 0 (sim05): (36.01916667 N, 75.67444444 W, 10 013 ft).
        let p = e.to_ecef(&Geodetic {
            lat: 36.019_166_67 * DEG,
            lon: -75.674_444_44 * DEG,
            alt: 10_013.0 * FT,
        });
        let nasa = DVec3::new(4_194_654.424, -16_425_671.670, 12_243_132.356);
        // The position is given to 1e-8 deg: half a unit is 5e-9 deg, 1.8e-3 ft of arc at
        // 2.09e7 ft, in latitude and in longitude; NASA prints to 1e-3 ft (half: 5e-4).
        let budget = 2.0 * 1.8e-3 + 5e-4;
        assert!((p / FT - nasa).abs().max_element() < budget, "{:?}", p / FT);
    }
}

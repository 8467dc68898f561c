//! Local world offsets as latitude, longitude and altitude, for EKF2's GNSS input.
//!
//! EKF2 takes GNSS fixes as WGS-84 latitude/longitude (deg) and altitude (m) and maps them to
//! its local north/east frame with PX4's own map projection (`MapProjection` in
//! `src/lib/geo/geo.cpp`: azimuthal equidistant on a sphere of radius 6 371 000 m about the
//! local origin). The fixes are made here with that projection's inverse (its `reproject`),
//! in f64, so a position in uam's world comes back out of EKF2's projection as the same
//! north/east offset (to f32, EKF2's precision), whatever the ellipsoid would say: what
//! matters to the filter is that the two maps are inverse to each other.
//!
//! The origin is [`PX4_SITL_HOME`]: PX4's simulation home (`PX4_HOME_LAT`, `PX4_HOME_LON`,
//! `PX4_HOME_ALT`, Zurich), which EKF2 is told as its global origin before the first fix, so
//! that its local frame's origin is uam's world origin.

/// PX4's spherical earth radius (m, `CONSTANTS_RADIUS_OF_EARTH`).
pub const EARTH_RADIUS: f64 = 6_371_000.0;

/// A geodetic point: latitude and longitude (deg, WGS-84), altitude above mean sea level (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeodeticOrigin {
    /// Latitude (deg).
    pub latitude: f64,
    /// Longitude (deg).
    pub longitude: f64,
    /// Altitude above mean sea level (m).
    pub altitude: f64,
}

/// PX4's simulation home (its SITL default: 47.397742 N, 8.545594 E, 488 m), uam's world
/// origin for EKF2.
pub const PX4_SITL_HOME: GeodeticOrigin = GeodeticOrigin {
    latitude: 47.397742,
    longitude: 8.545594,
    altitude: 488.0,
};

impl GeodeticOrigin {
    /// The latitude and longitude (deg) of the point `north`, `east` metres from the origin:
    /// PX4's `MapProjection::reproject`.
    pub fn reproject(&self, north: f64, east: f64) -> (f64, f64) {
        let (ref_lat, ref_lon) = (self.latitude.to_radians(), self.longitude.to_radians());
        let (x, y) = (north / EARTH_RADIUS, east / EARTH_RADIUS);
        let c = (x * x + y * y).sqrt();
        if c == 0.0 {
            return (self.latitude, self.longitude);
        }
        let (sin_c, cos_c) = c.sin_cos();
        let (sin_ref, cos_ref) = ref_lat.sin_cos();
        let lat = (cos_c * sin_ref + x * sin_c * cos_ref / c).asin();
        let lon = ref_lon + (y * sin_c).atan2(c * cos_ref * cos_c - x * sin_ref * sin_c);
        (lat.to_degrees(), lon.to_degrees())
    }

    /// The north and east offsets (m) of `latitude`, `longitude` (deg) from the origin: PX4's
    /// `MapProjection::project` (in f64; EKF2 rounds it to f32).
    pub fn project(&self, latitude: f64, longitude: f64) -> (f64, f64) {
        let (ref_lat, ref_lon) = (self.latitude.to_radians(), self.longitude.to_radians());
        let (lat, lon) = (latitude.to_radians(), longitude.to_radians());
        let (sin_ref, cos_ref) = ref_lat.sin_cos();
        let (sin_lat, cos_lat) = lat.sin_cos();
        let cos_d_lon = (lon - ref_lon).cos();
        let c = (sin_ref * sin_lat + cos_ref * cos_lat * cos_d_lon)
            .clamp(-1.0, 1.0)
            .acos();
        let k = if c.abs() > 0.0 { c / c.sin() } else { 1.0 };
        (
            k * (cos_ref * sin_lat - sin_ref * cos_lat * cos_d_lon) * EARTH_RADIUS,
            k * cos_lat * (lon - ref_lon).sin() * EARTH_RADIUS,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projecting_a_reprojected_offset_gives_it_back() {
        for (n, e) in [(0.0, 0.0), (1.0, 0.6), (-250.0, 1200.0), (3.5e4, -2.0e4)] {
            let (lat, lon) = PX4_SITL_HOME.reproject(n, e);
            let (n2, e2) = PX4_SITL_HOME.project(lat, lon);
            // Far below f32's resolution of these offsets, EKF2's precision.
            assert!(
                (n2 - n).abs() < 1e-6 && (e2 - e).abs() < 1e-6,
                "{n} {e}: {n2} {e2}"
            );
        }
    }

    #[test]
    fn a_metre_north_is_a_metre_of_arc() {
        // On PX4's sphere one metre north is 1/R rad of latitude, and east shrinks by cos(lat).
        let (lat, lon) = PX4_SITL_HOME.reproject(1.0, 0.0);
        let want = (1.0 / EARTH_RADIUS).to_degrees();
        assert!((lat - PX4_SITL_HOME.latitude - want).abs() < 1e-12);
        assert!((lon - PX4_SITL_HOME.longitude).abs() < 1e-12);
        let (lat, lon) = PX4_SITL_HOME.reproject(0.0, 1.0);
        let want = want / PX4_SITL_HOME.latitude.to_radians().cos();
        assert!((lon - PX4_SITL_HOME.longitude - want).abs() < 1e-12);
        assert!((lat - PX4_SITL_HOME.latitude).abs() < 1e-12);
    }
}

use islets::{check::check, triangulate, Input, Options, PolylineSet};

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn random_points_delaunay() {
    let mut s = 7;
    for n in [3usize, 4, 10, 100, 2000] {
        let pts: Vec<[f64; 2]> = (0..n)
            .map(|_| [lcg(&mut s) * 100.0, lcg(&mut s) * 100.0])
            .collect();
        let input = Input::points(&pts);
        let m = triangulate(&input, &Options::default()).unwrap();
        check(&input, &Options::default(), &m.triangles).unwrap();
        assert!(m.triangles.len() >= n - 2, "n={n}");
    }
}

#[test]
fn square_with_lake() {
    let points = [
        [0.0, 0.0],
        [4.0, 0.0],
        [4.0, 4.0],
        [0.0, 4.0],
        [1.0, 1.0],
        [3.0, 1.0],
        [3.0, 3.0],
        [1.0, 3.0],
    ];
    let rings = PolylineSet::from_slices(&[&[0u32, 1, 2, 3][..], &[7, 6, 5, 4][..]]);
    let input = Input {
        rings: rings.as_polylines(),
        ..Input::points(&points)
    };
    let m = triangulate(&input, &Options::default()).unwrap();
    check(&input, &Options::default(), &m.triangles).unwrap();
    assert_eq!(m.triangles.len(), 8);
}

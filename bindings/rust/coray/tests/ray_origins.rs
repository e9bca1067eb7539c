//! `offset_ray_origins` / `offset_ray_origin` (`coray_offset_ray_origins`) and negative
//! `tnear`: shadow rays from the offset origins of hits on a quad far from the world
//! origin never hit it, where many from the hit points do; values, sides, errors.

use coray::*;

fn far_quad_scene(device: &Device, far: f32, size: f32) -> Scene {
    let mut g = Geometry::new(device).unwrap();
    // Tilted, so that every coordinate varies over the quad.
    g.set_vertices(&[
        [far, far, far],
        [far + size, far + 0.2 * size, far + 0.1 * size],
        [far + size, far + 1.2 * size, far + 0.3 * size],
        [far, far + size, far + 0.2 * size],
    ])
    .unwrap();
    g.set_indices(&[[0, 1, 2], [0, 2, 3]]).unwrap();
    g.commit().unwrap();
    let mut scene = Scene::new(device).unwrap();
    scene.attach(&Instance::new(device, &g).unwrap()).unwrap();
    scene.commit().unwrap();
    scene
}

#[test]
fn values_and_sides() {
    assert_eq!(offset_ray_origin([1.0, 2.0, -3.0], [0.0, 0.0, 5.0], [0.0, 0.0, 1.0]).unwrap(), [1.0, 2.0, -2.99993896484375]);
    // Flipping the normal changes nothing; the direction picks the side.
    assert_eq!(offset_ray_origin([1.0, 2.0, -3.0], [0.0, 0.0, -5.0], [0.0, 0.0, 1.0]).unwrap(), [1.0, 2.0, -2.99993896484375]);
    assert_eq!(offset_ray_origin([1.0, 2.0, -3.0], [0.0, 0.0, 5.0], [0.0, 0.0, -1.0]).unwrap(), [1.0, 2.0, -3.00006103515625]);
    // Near the origin: 2^-16 along the normal.
    assert_eq!(offset_ray_origin([0.01, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 1.0]).unwrap(), [0.01, 0.0, 1.0 / 65536.0]);
    assert!(offset_ray_origins(&[], &[], &[]).unwrap().is_empty());
}

#[test]
fn errors_name_the_value() {
    let e = offset_ray_origins(&[[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], &[[0.0, 0.0, 1.0], [0.0; 3]], &[[0.0, 0.0, 1.0]; 2]).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
    assert!(e.message().contains("normals[1] = (0, 0, 0) is zero"), "{}", e.message());
    let e = offset_ray_origin([f32::NAN, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]).unwrap_err();
    assert!(e.message().contains("points[0] = (nan, 0, 0) is not finite"), "{}", e.message());
    let e = offset_ray_origins(&[[0.0; 3]], &[[0.0, 0.0, 1.0]; 2], &[[0.0, 0.0, 1.0]]).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
    assert!(e.message().contains("1 points, 2 normals and 1 directions"), "{}", e.message());
}

#[test]
fn shadow_rays_from_offset_origins_miss_the_surface_they_leave() {
    let device = Device::new("threads=1").unwrap();
    let (far, size) = (1.0e5f32, 1.0e3f32);
    let scene = far_quad_scene(&device, far, size);
    let light = [far + 0.5 * size, far + 0.5 * size, far + 5.0 * size];
    let (mut raw_hits, mut offset_hits, mut lit) = (0, 0, 0);
    for i in 0..40 {
        for j in 0..40 {
            let target = [far + size * (0.05 + 0.9 * i as f32 / 40.0), far + size * (0.1 + 0.8 * j as f32 / 40.0), far];
            let eye = [target[0] + 300.0, target[1] - 200.0, far + 3.0 * size];
            let primary = Ray::new(eye, [target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]]);
            let hit = scene.intersect(&primary).unwrap();
            let Some(hit) = hit.get() else { continue };
            let p = primary.at(hit.t);
            let to_light = [light[0] - p[0], light[1] - p[1], light[2] - p[2]];
            lit += 1;
            raw_hits += scene.occluded(&Ray::new(p, to_light).with_range(0.0, 1.0)).unwrap() as u32;
            let org = offset_ray_origin(p, hit.ng, to_light).unwrap();
            offset_hits += scene.occluded(&Ray::new(org, to_light).with_range(0.0, 1.0)).unwrap() as u32;
        }
    }
    assert!(lit > 1000, "{lit} hits");
    assert_eq!(offset_hits, 0);
    assert!(raw_hits > lit / 10, "{raw_hits} of {lit} self-hits from the hit points");
}

#[test]
fn negative_tnear_misses_minus_zero_does_not() {
    let device = Device::new("threads=1").unwrap();
    let scene = far_quad_scene(&device, 0.0, 1.0);
    let ray = Ray::new([0.5, 0.5, 2.0], [0.0, 0.0, -1.0]);
    assert!(scene.intersect(&ray).unwrap().is_hit());
    assert!(!scene.intersect(&ray.with_range(-1.0, f32::INFINITY)).unwrap().is_hit());
    assert!(!scene.occluded(&ray.with_range(-1e-30, f32::INFINITY)).unwrap());
    assert!(scene.intersect(&ray.with_range(-0.0, f32::INFINITY)).unwrap().is_hit());
    let rays = [ray.with_range(-1.0, f32::INFINITY), ray, ray.with_range(-0.0, f32::INFINITY)];
    let mut hits = [Hit::MISS; 3];
    scene.intersect_stream(&rays, &mut hits).unwrap();
    assert_eq!(hits.map(|h| h.is_hit()), [false, true, true]);
}

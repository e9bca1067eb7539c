//! Tests of the safe API: each type, its error paths, packets and threads.

use std::sync::{Arc, Mutex};

use coray::*;

fn device() -> Device {
    Device::new("threads=1").expect("device")
}

/// A unit quad in the plane z = 0 (two triangles), committed.
fn quad(device: &Device) -> Geometry {
    let mut g = Geometry::new(device).unwrap();
    g.set_vertices(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]]).unwrap();
    g.set_indices(&[[0, 1, 2], [0, 2, 3]]).unwrap();
    g.commit().unwrap();
    g
}

fn quad_scene(device: &Device) -> Scene {
    let g = quad(device);
    let mut scene = Scene::new(device).unwrap();
    scene.attach(&Instance::new(device, &g).unwrap()).unwrap();
    scene.commit().unwrap();
    scene
}

fn down_at(x: f32, y: f32) -> Ray {
    Ray::new([x, y, 1.0], [0.0, 0.0, -1.0])
}

// --- Status and Error -------------------------------------------------------------

#[test]
fn status_round_trips_every_value() {
    for raw in 0..=8 {
        let s = Status::from_raw(raw);
        assert_eq!(s.to_raw(), raw);
        assert_eq!(Status::from_name(s.name()), Some(s));
    }
    assert_eq!(Status::from_raw(99), Status::Unknown(99));
    assert_eq!(Status::Unknown(99).name(), "CORAY_STATUS_UNKNOWN");
    assert_eq!(Status::InvalidOperation.to_string(), "CORAY_ERROR_INVALID_OPERATION");
}

#[test]
fn error_carries_status_and_message() {
    let err = Device::new("isa=neon").unwrap_err();
    assert_eq!(err.status(), Status::InvalidArgument);
    assert!(err.message().contains("isa=neon"), "{}", err.message());
    let shown = err.to_string();
    assert!(shown.starts_with("CORAY_ERROR_INVALID_ARGUMENT: "), "{shown}");
    let boxed: Box<dyn std::error::Error + Send + Sync> = Box::new(err);
    assert!(!boxed.to_string().is_empty());
}

// --- Device -----------------------------------------------------------------------

#[test]
fn device_properties() {
    let d = device();
    assert_eq!(d.threads().unwrap(), 1);
    let isa = d.isa().unwrap();
    assert!(matches!(isa, Isa::Scalar | Isa::Sse4 | Isa::Avx2 | Isa::Avx512));
    assert_eq!(d.native_width().unwrap(), match isa { Isa::Scalar => 1, Isa::Sse4 => 4, Isa::Avx2 => 8, _ => 16 });
    let cpu = d.cpu_isas().unwrap();
    assert!(cpu.contains(&Isa::Scalar));
    assert!(cpu.contains(&isa));
    let scalar = Device::new("isa=scalar").unwrap();
    assert_eq!(scalar.isa().unwrap(), Isa::Scalar);
    assert_eq!(scalar.native_width().unwrap(), 1);
    assert!(Device::with_defaults().is_ok());
}

#[test]
fn device_config_errors() {
    assert_eq!(Device::new("threads=many").unwrap_err().status(), Status::InvalidArgument);
    assert_eq!(Device::new("colour=blue").unwrap_err().status(), Status::InvalidArgument);
    assert_eq!(Device::new("a\0b").unwrap_err().status(), Status::InvalidArgument);
    let d = device();
    if !d.cpu_isas().unwrap().contains(&Isa::Avx512) {
        assert_eq!(Device::new("isa=avx512").unwrap_err().status(), Status::Unsupported);
    }
}

#[test]
fn version_check_passes() {
    check_version().unwrap();
    assert_eq!(version_number() / 10000, HEADER_VERSION_NUMBER / 10000);
    assert!(!version().is_empty());
}

#[test]
fn device_clone_and_drop_order() {
    let d = device();
    let d2 = d.clone();
    drop(d);
    let g = quad(&d2);
    drop(d2); // objects keep the device alive
    assert!(g.info().unwrap().committed);
}

#[test]
fn error_callback_receives_errors_of_the_device_objects() {
    let d = device();
    let seen = Arc::new(Mutex::new(Vec::<(Status, String)>::new()));
    let sink = seen.clone();
    d.set_error_callback(move |s, m| sink.lock().unwrap().push((s, m.to_string())));
    let mut g = Geometry::new(&d).unwrap();
    g.set_vertices(&[[0.0; 3]; 3]).unwrap();
    g.set_indices(&[[0, 1, 7]]).unwrap();
    let err = g.commit().unwrap_err();
    {
        let seen = seen.lock().unwrap();
        assert_eq!(seen.len(), 1);
        assert_eq!(seen[0].0, err.status());
        assert_eq!(seen[0].1, err.message());
    }
    // not delivered once the last Device handle is dropped (the C contract), though
    // the geometry keeps working; cleared on request
    drop(d);
    assert!(g.commit().is_err());
    assert_eq!(seen.lock().unwrap().len(), 1);
    let d = device();
    d.set_error_callback(|_, _| panic!("a panicking callback must not unwind into C"));
    let mut s = Scene::new(&d).unwrap();
    assert_eq!(s.detach(3).unwrap_err().status(), Status::InvalidArgument);
    d.clear_error_callback();
    assert!(s.detach(3).is_err());
}

// --- Geometry ---------------------------------------------------------------------

#[test]
fn geometry_ids_follow_creation_order() {
    let d = device();
    let a = Geometry::new(&d).unwrap();
    let b = Geometry::new(&d).unwrap();
    assert_eq!(a.id().unwrap(), 0);
    assert_eq!(b.id().unwrap(), 1);
    assert_eq!(a.clone().id().unwrap(), 0);
}

#[test]
fn geometry_info_and_failed_commit_keeps_state() {
    let d = device();
    let mut g = quad(&d);
    let info = g.info().unwrap();
    assert!(info.committed);
    assert_eq!((info.triangle_count, info.vertex_count, info.build_count), (2, 4, 1));
    assert_eq!(info.flags, GeometryFlags::OPAQUE);

    g.set_vertices(&[[0.0, f32::NAN, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]]).unwrap();
    let err = g.commit().unwrap_err();
    assert_eq!(err.status(), Status::InvalidArgument);
    assert!(err.message().contains("nan"), "{}", err.message());
    let after = g.info().unwrap();
    assert_eq!((after.triangle_count, after.build_count), (2, 1));
}

#[test]
fn geometry_flags_and_degenerates() {
    let d = device();
    let mut g = Geometry::new(&d).unwrap();
    assert_eq!(g.set_flags(GeometryFlags::from_bits(0x4000_0000)).unwrap_err().status(), Status::InvalidArgument);
    g.set_transparent(true).unwrap();
    g.set_vertices(&[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]).unwrap();
    g.set_indices(&[[0, 1, 2], [0, 0, 1]]).unwrap();
    g.commit().unwrap();
    let info = g.info().unwrap();
    assert!(info.flags.contains(GeometryFlags::TRANSPARENT));
    assert_eq!(info.degenerate_count, 1);
}

#[test]
fn geometry_shared_buffers_are_kept_alive() {
    let d = device();
    let vertices: Arc<[[f32; 3]]> = Arc::from(vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let indices: Arc<[[u32; 3]]> = Arc::from(vec![[0, 1, 2]]);
    let mut g = Geometry::new(&d).unwrap();
    g.set_vertices_shared(vertices.clone()).unwrap();
    g.set_indices_shared(indices.clone()).unwrap();
    let clone = g.clone();
    assert_eq!(Arc::strong_count(&vertices), 2);
    drop(g); // the clone still holds the buffers
    assert_eq!(Arc::strong_count(&vertices), 2);
    let mut g = clone;
    g.commit().unwrap();
    assert_eq!(g.info().unwrap().triangle_count, 1);
    g.set_vertices(&vertices).unwrap(); // copy mode releases the shared buffer
    assert_eq!(Arc::strong_count(&vertices), 1);
    drop(g);
    assert_eq!(Arc::strong_count(&indices), 1);
}

// --- Instance ---------------------------------------------------------------------

#[test]
fn instance_transform_round_trip_and_errors() {
    let d = device();
    let g = quad(&d);
    let mut i = Instance::new(&d, &g).unwrap();
    assert_eq!(i.transform().unwrap(), IDENTITY);
    let m = [2.0, 0.0, 0.0, 1.0, 0.0, 2.0, 0.0, 2.0, 0.0, 0.0, 2.0, 3.0];
    i.set_transform(m).unwrap();
    assert_eq!(i.transform().unwrap(), m);
    let mut bad = m;
    bad[3] = f32::INFINITY;
    let err = i.set_transform(bad).unwrap_err();
    assert_eq!(err.status(), Status::InvalidArgument);
    assert!(err.message().contains("world_from_object[3]"), "{}", err.message());
    assert_eq!(i.transform().unwrap(), m, "a failed set keeps the previous transform");
}

#[test]
fn instance_of_another_device_is_rejected() {
    let (d1, d2) = (device(), device());
    let g = quad(&d1);
    assert_eq!(Instance::new(&d2, &g).unwrap_err().status(), Status::InvalidArgument);
    let i = Instance::new(&d1, &g).unwrap();
    let mut s2 = Scene::new(&d2).unwrap();
    let err = s2.attach(&i).unwrap_err();
    assert_eq!(err.status(), Status::InvalidArgument);
}

// --- Scene ------------------------------------------------------------------------

#[test]
fn scene_query_before_commit_is_an_invalid_operation() {
    let d = device();
    let s = Scene::new(&d).unwrap();
    assert_eq!(s.intersect(&down_at(0.5, 0.5)).unwrap_err().status(), Status::InvalidOperation);
    assert_eq!(s.occluded(&down_at(0.5, 0.5)).unwrap_err().status(), Status::InvalidOperation);
}

#[test]
fn scene_uncommitted_geometry_fails_commit_and_keeps_state() {
    let d = device();
    let mut s = quad_scene(&d);
    let raw = Geometry::new(&d).unwrap();
    assert_eq!(s.attach(&Instance::new(&d, &raw).unwrap()).unwrap(), 1);
    let err = s.commit().unwrap_err();
    assert_eq!(err.status(), Status::InvalidOperation);
    assert!(s.intersect(&down_at(0.5, 0.25)).unwrap().is_hit(), "previous state still usable");
    let info = s.info().unwrap();
    assert_eq!((info.instance_count, info.commit_count, info.triangle_count), (1, 1, 2));
    s.detach(1).unwrap();
    s.commit().unwrap();
    assert_eq!(s.detach(1).unwrap_err().status(), Status::InvalidArgument);
}

#[test]
fn scene_first_hit_occlusion_and_ids() {
    let d = device();
    let g = quad(&d);
    let mut s = Scene::new(&d).unwrap();
    s.set_flags(SceneFlags::ROBUST | SceneFlags::DYNAMIC).unwrap();
    let inst = Instance::new(&d, &g).unwrap();
    assert_eq!(s.attach(&inst).unwrap(), 0);
    let mut moved = inst.clone();
    moved.set_transform([1.0, 0.0, 0.0, 5.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]).unwrap();
    // the same instance object, attached twice, gets two ids; both see the new transform
    assert_eq!(s.attach(&moved).unwrap(), 1);
    s.commit().unwrap();
    assert!(s.info().unwrap().flags.contains(SceneFlags::ROBUST));
    // The watertight default and the projection test cannot both be asked for.
    let err = s.set_flags(SceneFlags::ROBUST | SceneFlags::FAST_TRIANGLES).unwrap_err();
    assert_eq!(err.status(), coray::Status::InvalidArgument);
    assert!(err.to_string().contains("asks for both"), "{err}");
    assert_eq!(coray::MAX_COORDINATE, 2.0f32.powi(60));
    let hit = s.intersect(&down_at(5.75, 0.25)).unwrap();
    assert!(hit.is_hit());
    assert!((hit.t - 1.0).abs() < 1e-5);
    assert_eq!(hit.primitive_id, 0);
    assert_eq!(hit.geometry_id, g.id().unwrap());
    assert!(hit.ng[2] > 0.0);
    assert!(hit.get().is_some());
    let miss = s.intersect(&down_at(3.0, 0.5)).unwrap();
    assert!(!miss.is_hit() && miss.get().is_none());
    assert_eq!(miss, Hit::MISS);
    assert!(s.occluded(&down_at(5.5, 0.5)).unwrap());
    assert!(!s.occluded(&down_at(5.5, 0.5).with_range(0.0, 0.5)).unwrap());
    // NaN rays miss, never fail
    assert!(!s.intersect(&Ray::new([f32::NAN, 0.0, 1.0], [0.0, 0.0, -1.0])).unwrap().is_hit());
}

#[test]
fn streams_match_single_rays() {
    let d = device();
    let s = quad_scene(&d);
    // (rays avoid the shared diagonal edge, where either triangle is a correct answer)
    let rays: Vec<Ray> = (0..200).map(|k| down_at(-0.513 + (k % 20) as f32 * 0.1, -0.437 + (k / 20) as f32 * 0.2)).collect();
    let mut hits = vec![Hit::MISS; rays.len()];
    s.intersect_stream(&rays, &mut hits).unwrap();
    let mut occ = vec![false; rays.len()];
    s.occluded_stream(&rays, &mut occ).unwrap();
    for (k, r) in rays.iter().enumerate() {
        let single = s.intersect(r).unwrap();
        assert_eq!(single.primitive_id, hits[k].primitive_id, "ray {k}");
        assert_eq!(occ[k], single.is_hit(), "ray {k}");
    }
    assert!(hits.iter().any(Hit::is_hit) && hits.iter().any(|h| !h.is_hit()));
    s.intersect_stream(&[], &mut []).unwrap();
    let err = s.intersect_stream(&rays, &mut hits[..3]).unwrap_err();
    assert_eq!(err.status(), Status::InvalidArgument);
    assert!(s.occluded_stream(&rays[..2], &mut occ).is_err());
}

fn packet_lanes<R: RayPacket>() -> Vec<Ray> {
    (0..R::WIDTH).map(|k| down_at(0.1 + 0.9 * k as f32 / R::WIDTH as f32, 0.05 + 1.2 * (k % 3) as f32 / 3.0)).collect()
}

#[test]
fn packets_match_single_rays_and_leave_inactive_lanes() {
    let d = device();
    let s = quad_scene(&d);
    macro_rules! check {
        ($w:literal, $ray:ty, $hit:ty, $isect:ident, $occl:ident) => {{
            let lanes = packet_lanes::<$ray>();
            let packet = <$ray>::from_rays(&lanes);
            let mut valid = [true; $w];
            valid[1] = false;
            let sentinel = Hit { t: -7.0, ..Hit::MISS };
            let mut hits = <$hit>::misses();
            hits.set_lane(1, &sentinel);
            s.$isect(&valid, &packet, &mut hits).unwrap();
            let mut occ = [false; $w];
            occ[1] = true;
            s.$occl(&valid, &packet, &mut occ).unwrap();
            for k in 0..$w {
                if k == 1 {
                    assert_eq!(hits.lane(1), sentinel);
                    assert!(occ[1]);
                    continue;
                }
                let single = s.intersect(&lanes[k]).unwrap();
                assert_eq!(hits.lane(k).primitive_id, single.primitive_id, "width {} lane {k}", $w);
                assert!((hits.lane(k).t - single.t).abs() <= 1e-5 || (single.t.is_infinite() && hits.lane(k).t.is_infinite()));
                assert_eq!(occ[k], single.is_hit());
            }
        }};
    }
    check!(4, Ray4, Hit4, intersect4, occluded4);
    check!(8, Ray8, Hit8, intersect8, occluded8);
    check!(16, Ray16, Hit16, intersect16, occluded16);
}

#[test]
fn packet_arrays_match_single_packets_and_leave_inactive_lanes() {
    let d = device();
    let s = quad_scene(&d);
    // five packets from one origin: a frustum run of four and a leftover packet; then
    // the same five with lanes spread over several origins (traced packet by packet)
    let coherent: Vec<Ray> = (0..80)
        .map(|k| {
            let (x, y) = (-0.3 + 1.6 * (k % 10) as f32 / 10.0 + 0.0123, -0.2 + 1.4 * (k / 10) as f32 / 8.0 + 0.0071);
            Ray::new([0.5, 0.5, 2.0], [x - 0.5, y - 0.5, -2.0])
        })
        .collect();
    let scattered: Vec<Ray> = (0..80).map(|k| down_at(-0.213 + (k % 9) as f32 * 0.17, -0.137 + (k / 9) as f32 * 0.15)).collect();
    for lanes in [coherent, scattered] {
        let rays: Vec<Ray16> = lanes.chunks(16).map(Ray16::from_rays).collect();
        let mut valid = vec![[true; 16]; rays.len()];
        valid[0][3] = false;
        valid[2] = [false; 16];
        valid[4][15] = false;
        let sentinel = Hit { t: -7.0, ..Hit::MISS };
        let mut hits = vec![Hit16::misses(); rays.len()];
        let mut occ = vec![[false; 16]; rays.len()];
        for (p, packet) in hits.iter_mut().enumerate() {
            for i in 0..16 {
                if !valid[p][i] {
                    packet.set_lane(i, &sentinel);
                    occ[p][i] = true;
                }
            }
        }
        s.intersect_packets16(&valid, &rays, &mut hits).unwrap();
        s.occluded_packets16(&valid, &rays, &mut occ).unwrap();
        for (p, packet) in rays.iter().enumerate() {
            let mut single = Hit16::misses();
            s.intersect16(&valid[p], packet, &mut single).unwrap();
            let mut single_occ = [false; 16];
            s.occluded16(&valid[p], packet, &mut single_occ).unwrap();
            for i in 0..16 {
                if !valid[p][i] {
                    assert_eq!(hits[p].lane(i), sentinel, "packet {p} lane {i}");
                    assert!(occ[p][i], "packet {p} lane {i}");
                    continue;
                }
                assert_eq!(hits[p].lane(i), single.lane(i), "packet {p} lane {i}");
                assert_eq!(occ[p][i], single_occ[i], "packet {p} lane {i}");
            }
        }
        assert!(hits.iter().any(|p| (0..16).any(|i| p.lane(i).is_hit())));
        assert!(hits.iter().any(|p| (0..16).any(|i| p.lane(i).t.is_infinite())));
    }
    // empty arrays pass NULL and succeed; lengths must agree
    s.intersect_packets16(&[], &[], &mut []).unwrap();
    s.occluded_packets16(&[], &[], &mut []).unwrap();
    let rays = vec![Ray16::from_rays(&[down_at(0.3, 0.2)]); 2];
    let mut hits = vec![Hit16::misses(); 2];
    let err = s.intersect_packets16(&[[true; 16]; 3], &rays, &mut hits).unwrap_err();
    assert_eq!(err.status(), Status::InvalidArgument);
    assert!(err.message().contains("2 ray packets but 3 valid masks"), "{}", err.message());
    let err = s.intersect_packets16(&[[true; 16]; 2], &rays, &mut hits[..1]).unwrap_err();
    assert_eq!(err.status(), Status::InvalidArgument);
    assert!(err.message().contains("room for 1 hit packets"), "{}", err.message());
    let err = s.occluded_packets16(&[[true; 16]; 2], &rays, &mut [[false; 16]; 3]).unwrap_err();
    assert_eq!(err.status(), Status::InvalidArgument);
    // a scene never committed: the library's error
    let uncommitted = Scene::new(&d).unwrap();
    let err = uncommitted.intersect_packets16(&[[true; 16]; 2], &rays, &mut hits).unwrap_err();
    assert_eq!(err.status(), Status::InvalidOperation);
}

#[test]
fn packet_alignment_and_ray_layout() {
    use std::mem::{align_of, size_of};
    assert_eq!((align_of::<Ray4>(), align_of::<Hit4>()), (16, 16));
    assert_eq!((align_of::<Ray8>(), align_of::<Hit8>()), (32, 32));
    assert_eq!((align_of::<Ray16>(), align_of::<Hit16>()), (64, 64));
    assert_eq!(size_of::<Ray>(), size_of::<sys::CorayRay>());
    assert_eq!(size_of::<Hit>(), 36);
    let boxed = Box::new([Ray16::default(); 2]);
    assert_eq!(boxed.as_ptr() as usize % 64, 0);
    let r = Ray4::from_rays(&[Ray::new([1.0, 2.0, 3.0], [4.0, 5.0, 6.0]).with_range(0.5, 9.0)]);
    assert_eq!(r.lane(0), Ray { org: [1.0, 2.0, 3.0], tnear: 0.5, dir: [4.0, 5.0, 6.0], tfar: 9.0 });
    assert_eq!(Hit::MISS.to_bytes()[24..28], [0xFF; 4]);
}

#[test]
fn intersect_all_reports_transparent_layers() {
    let d = device();
    let mut glass = Geometry::new(&d).unwrap();
    glass.set_vertices(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]]).unwrap();
    glass.set_indices(&[[0, 1, 2], [0, 2, 3]]).unwrap();
    glass.set_transparent(true).unwrap();
    glass.commit().unwrap();
    let wall = quad(&d);
    let mut s = Scene::new(&d).unwrap();
    let mut lower = Instance::new(&d, &wall).unwrap();
    lower.set_transform([1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0]).unwrap();
    s.attach(&Instance::new(&d, &glass).unwrap()).unwrap(); // z = 0, transparent
    s.attach(&lower).unwrap(); // z = -1, opaque
    s.commit().unwrap();
    // through the shared diagonal edge: the glass is reported once
    let ray = down_at(0.5, 0.5);
    let hits = s.intersect_all(&ray, 8).unwrap();
    assert_eq!(hits.len(), 2);
    assert!((hits[0].t - 1.0).abs() < 1e-5 && (hits[1].t - 2.0).abs() < 1e-5);
    assert_eq!((hits[0].instance_id, hits[1].instance_id), (0, 1));
    assert_eq!(s.intersect_all(&ray, 1).unwrap().len(), 1);
    assert_eq!(s.intersect_all_into(&ray, &mut []).unwrap(), 2);
    assert!(s.intersect_all(&ray, 0).unwrap().is_empty());
}

// --- Threads ----------------------------------------------------------------------

fn assert_send_sync<T: Send + Sync>() {}

#[test]
fn handle_types_are_send_and_sync() {
    assert_send_sync::<Device>();
    assert_send_sync::<Geometry>();
    assert_send_sync::<Instance>();
    assert_send_sync::<Scene>();
    assert_send_sync::<Error>();
}

#[test]
fn many_threads_query_one_committed_scene() {
    let d = Device::new("threads=2").unwrap();
    let scene = Arc::new(quad_scene(&d));
    let rays: Arc<Vec<Ray>> = Arc::new((0..512).map(|k| down_at(0.0137 + (k % 32) as f32 / 20.0, 0.0291 + (k / 32) as f32 / 12.0)).collect());
    let mut expected = vec![Hit::MISS; rays.len()];
    scene.intersect_stream(&rays, &mut expected).unwrap();
    let expected = Arc::new(expected);
    let workers: Vec<_> = (0..6)
        .map(|w| {
            let (scene, rays, expected) = (scene.clone(), rays.clone(), expected.clone());
            std::thread::spawn(move || {
                for round in 0..20 {
                    if (w + round) % 2 == 0 {
                        let mut hits = vec![Hit::MISS; rays.len()];
                        scene.intersect_stream(&rays, &mut hits).unwrap();
                        assert_eq!(hits, *expected);
                    } else {
                        for (r, e) in rays.iter().zip(expected.iter()) {
                            assert_eq!(scene.intersect(r).unwrap(), *e);
                            assert_eq!(scene.occluded(r).unwrap(), e.is_hit());
                        }
                    }
                }
            })
        })
        .collect();
    for w in workers {
        w.join().unwrap();
    }
}

#[test]
fn objects_move_between_threads() {
    let d = device();
    let handle = std::thread::spawn(move || {
        let g = quad(&d);
        let i = Instance::new(&d, &g).unwrap();
        (d, g, i)
    });
    let (d, _g, i) = handle.join().unwrap();
    let mut s = Scene::new(&d).unwrap();
    s.attach(&i).unwrap();
    let s = std::thread::spawn(move || {
        s.commit().unwrap();
        s
    })
    .join()
    .unwrap();
    assert!(s.intersect(&down_at(0.5, 0.5)).unwrap().is_hit());
}

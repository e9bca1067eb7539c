//! Tests of the raw bindings: layout of the packet structs, the version constants, and
//! the misuse safe Rust cannot express (double release, use after release).

use std::ffi::CStr;
use std::mem::{align_of, size_of};
use std::ptr;

use coray_sys::*;

fn last_error() -> String {
    unsafe { CStr::from_ptr(coray_last_error()) }.to_string_lossy().into_owned()
}

#[test]
fn packet_structs_keep_the_header_alignment() {
    assert_eq!(align_of::<CorayRay4>(), 16);
    assert_eq!(align_of::<CorayHit4>(), 16);
    assert_eq!(align_of::<CorayRay8>(), 32);
    assert_eq!(align_of::<CorayHit8>(), 32);
    assert_eq!(align_of::<CorayRay16>(), 64);
    assert_eq!(align_of::<CorayHit16>(), 64);
    assert_eq!(size_of::<CorayRay>(), 32);
    assert_eq!(size_of::<CorayHit>(), 36);
    assert_eq!(size_of::<CorayRay16>(), 8 * 16 * 4);
    assert_eq!(size_of::<CorayHit16>() % 64, 0);
    // Elements of an array of packets stay aligned.
    let packets = [CorayRay8::default(); 3];
    for p in &packets {
        assert_eq!(p as *const CorayRay8 as usize % 32, 0);
    }
}

#[test]
fn library_version_matches_the_header() {
    let lib = unsafe { coray_version_number() };
    assert_eq!(lib / 10000, CORAY_VERSION_NUMBER / 10000);
    assert!(lib / 100 % 100 >= CORAY_VERSION_MINOR);
    let s = unsafe { CStr::from_ptr(coray_version()) }.to_str().unwrap();
    assert!(!s.is_empty());
    assert_eq!(CORAY_VERSION_NUMBER, CORAY_VERSION_MAJOR * 10000 + CORAY_VERSION_MINOR * 100 + CORAY_VERSION_PATCH);
}

#[test]
fn status_names() {
    let name = |s| unsafe { CStr::from_ptr(coray_status_name(s)) }.to_str().unwrap().to_owned();
    assert_eq!(name(CORAY_OK), "CORAY_OK");
    assert_eq!(name(CORAY_ERROR_INTERNAL), "CORAY_ERROR_INTERNAL");
    assert_eq!(name(12345), "CORAY_STATUS_UNKNOWN");
}

#[test]
fn release_of_null_is_a_no_op() {
    assert_eq!(unsafe { coray_release(ptr::null_mut()) }, CORAY_OK);
    assert_eq!(unsafe { coray_retain(ptr::null_mut()) }, CORAY_ERROR_INVALID_ARGUMENT);
}

#[test]
fn double_release_and_use_after_release_are_reported() {
    unsafe {
        let mut device: CorayDevice = ptr::null_mut();
        assert_eq!(coray_device_create(c"threads=1".as_ptr(), &mut device), CORAY_OK);
        let mut geometry: CorayGeometry = ptr::null_mut();
        assert_eq!(coray_geometry_create(device, &mut geometry), CORAY_OK);
        let mut scene: CorayScene = ptr::null_mut();
        assert_eq!(coray_scene_create(device, &mut scene), CORAY_OK);

        // retain + release keeps the handle alive
        assert_eq!(coray_retain(scene.cast()), CORAY_OK);
        assert_eq!(coray_release(scene.cast()), CORAY_OK);
        assert_eq!(coray_scene_commit(scene), CORAY_OK);

        assert_eq!(coray_release(scene.cast()), CORAY_OK);
        assert_eq!(coray_release(scene.cast()), CORAY_ERROR_INVALID_ARGUMENT, "double release");
        assert!(!last_error().is_empty());
        assert_eq!(coray_scene_commit(scene), CORAY_ERROR_INVALID_ARGUMENT, "use after release");
        let ray = CorayRay { dir_z: 1.0, tfar: f32::INFINITY, ..Default::default() };
        let mut hit = CorayHit::default();
        assert_eq!(coray_intersect1(scene, &ray, &mut hit), CORAY_ERROR_INVALID_ARGUMENT);
        assert_eq!(coray_retain(scene.cast()), CORAY_ERROR_INVALID_ARGUMENT);

        // the device may go first: its geometry keeps it alive, the handle is dead
        assert_eq!(coray_release(device.cast()), CORAY_OK);
        let mut other: CorayGeometry = ptr::null_mut();
        assert_eq!(coray_geometry_create(device, &mut other), CORAY_ERROR_INVALID_ARGUMENT);
        assert!(other.is_null());
        let v = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
        let i = [0u32, 1, 2];
        assert_eq!(coray_geometry_set_vertices(geometry, v.as_ptr(), 3, 0, CORAY_BUFFER_COPY), CORAY_OK);
        assert_eq!(coray_geometry_set_indices(geometry, i.as_ptr(), 1, 0, CORAY_BUFFER_COPY), CORAY_OK);
        assert_eq!(coray_geometry_commit(geometry), CORAY_OK);
        assert_eq!(coray_release(geometry.cast()), CORAY_OK);
        assert_eq!(coray_geometry_commit(geometry), CORAY_ERROR_INVALID_ARGUMENT);
        assert_eq!(coray_release(geometry.cast()), CORAY_ERROR_INVALID_ARGUMENT);
    }
}

#[test]
fn null_out_pointers_are_rejected() {
    unsafe {
        assert_eq!(coray_device_create(ptr::null(), ptr::null_mut()), CORAY_ERROR_INVALID_ARGUMENT);
        let mut device: CorayDevice = ptr::null_mut();
        assert_eq!(coray_device_create(ptr::null(), &mut device), CORAY_OK);
        assert_eq!(coray_device_get_property(device, CORAY_DEVICE_PROPERTY_ISA, ptr::null_mut()), CORAY_ERROR_INVALID_ARGUMENT);
        let mut value = 0i64;
        assert_eq!(coray_device_get_property(device, 99, &mut value), CORAY_ERROR_INVALID_ARGUMENT);
        assert_eq!(coray_release(device.cast()), CORAY_OK);
    }
}

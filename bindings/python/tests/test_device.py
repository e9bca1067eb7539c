"""coray.Device: config, properties, error callback, release."""
from __future__ import annotations

import gc

import pytest

import coray


def test_default_device_properties(device):
    assert device.isa in coray.ISA_NAMES[1:]
    assert device.native_width == coray.Isa[device.isa.upper()].value
    assert device.threads >= 1
    assert "scalar" in device.cpu_isas and device.isa in device.cpu_isas
    assert device.version_number == coray.version_number


def test_keyword_config():
    with coray.Device(isa="scalar", threads=1) as device:
        assert device.isa == "scalar" and device.native_width == 1 and device.threads == 1
        assert device.config == "isa=scalar,threads=1"
    with coray.Device("threads=1", isa=coray.Isa.SCALAR, verbose=0) as device:
        assert device.isa == "scalar"


@pytest.mark.parametrize("isa", ["scalar", "sse4", "avx2", "avx512"])
def test_each_isa_is_chosen_or_unsupported(isa):
    with coray.Device(threads=1) as probe:
        available = probe.cpu_isas
    if isa in available:
        try:
            device = coray.Device(isa=isa, threads=1)
        except coray.Unsupported as error:  # the CPU has it, this build may not
            assert isa in error.message
            return
        assert device.isa == isa
        device.release()
    else:
        with pytest.raises(coray.Unsupported) as caught:
            coray.Device(isa=isa)
        assert caught.value.status_name == "CORAY_ERROR_UNSUPPORTED"


@pytest.mark.parametrize("config, part", [("isa=neon", "isa=neon"), ("threads=many", "threads=many"),
                                          ("colour=blue", "colour")])
def test_bad_config_names_the_value(config, part):
    with pytest.raises(coray.InvalidArgument) as caught:
        coray.Device(config)
    assert part in caught.value.message


def test_bad_python_arguments():
    with pytest.raises(coray.InvalidArgument):
        coray.Device(42)
    with pytest.raises(coray.InvalidArgument):
        coray.Device(threads="2")


def test_error_callback_receives_status_and_message(device):
    seen = []
    device.on_error = lambda status, message: seen.append((status, message))
    scene = coray.Scene(device)
    with pytest.raises(coray.InvalidOperation) as caught:
        scene.intersect(((0, 0, 0), (1, 0, 0)))
    assert seen == [(coray.Status.ERROR_INVALID_OPERATION, caught.value.message)]
    device.on_error = None
    with pytest.raises(coray.InvalidOperation):
        scene.intersect(((0, 0, 0), (1, 0, 0)))
    assert len(seen) == 1 and device.on_error is None


def test_error_callback_is_kept_alive_by_the_device(device):
    seen = []

    def install():
        device.on_error = lambda status, message: seen.append(status)  # only the Device holds it

    install()
    gc.collect()
    geometry = coray.Geometry(device)
    geometry.set_vertices([[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    geometry.set_indices([[0, 1, 7]])
    with pytest.raises(coray.InvalidArgument):
        geometry.commit()
    assert seen == [coray.Status.ERROR_INVALID_ARGUMENT]


def test_error_callback_exception_is_printed_not_raised(device, capsys):
    def boom(status, message):
        raise RuntimeError("callback failed")

    device.on_error = boom
    with pytest.raises(coray.InvalidOperation):
        coray.Scene(device).intersect(((0, 0, 0), (1, 0, 0)))
    assert "callback failed" in capsys.readouterr().err


def test_error_callback_must_be_callable(device):
    with pytest.raises(coray.InvalidArgument):
        device.on_error = 3


def test_release_clears_callback_while_objects_live():
    device = coray.Device()
    seen = []
    device.on_error = lambda status, message: seen.append(status)
    scene = coray.Scene(device)
    device.release()
    del device
    gc.collect()
    with pytest.raises(coray.InvalidOperation):  # the C device lives on through the scene
        scene.intersect(((0, 0, 0), (1, 0, 0)))
    assert seen == []

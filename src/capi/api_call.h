// api_call(): the one place where C API entry points catch exceptions. The body
// runs with a CallContext; looking up a handle through it records the device whose
// error callback should hear about a failure.
#pragma once
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "capi/device.h"
#include "capi/errors.h"
#include "capi/handles.h"

namespace coray {

struct CallContext {
  const char* function;
  Device* device = nullptr;

  // The live object of type T behind handle, or ApiFailure naming the argument.
  template <class T>
  T& get(const void* handle, const char* argument) {
    if (!handle) fail(CORAY_ERROR_INVALID_ARGUMENT, "%s is NULL", argument);
    Object* object = handle_lookup(handle);
    if (!object)
      fail(CORAY_ERROR_INVALID_ARGUMENT,
           "%s = %p is not a live handle (already released, or never created by coray)", argument,
           handle);
    if (object->type() != T::kType)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "%s is a %s, expected a %s", argument,
           object_type_name(object->type()), object_type_name(T::kType));
    T& typed = static_cast<T&>(*object);
    if constexpr (std::is_same_v<T, Device>) {
      if (!device) device = &typed;
    } else {
      if (!device) device = &typed.device();
    }
    return typed;
  }

  template <class T>
  std::shared_ptr<T> get_shared(const void* handle, const char* argument) {
    get<T>(handle, argument);  // validates and names the argument
    auto shared = std::static_pointer_cast<T>(handle_lookup_shared(handle));
    if (!shared) fail(CORAY_ERROR_INVALID_ARGUMENT, "%s was released during the call", argument);
    return shared;
  }
};

CorayStatus report_failure(CallContext& context, CorayStatus status, const std::string& message) noexcept;

template <class Body>
CorayStatus api_call(const char* function, Body&& body) noexcept {
  CallContext context{function};
  try {
    body(context);
    return CORAY_OK;
  } catch (const ApiFailure& failure) {
    return report_failure(context, failure.status, failure.message);
  } catch (const std::bad_alloc&) {
    return report_failure(context, CORAY_ERROR_OUT_OF_MEMORY, "out of memory");
  } catch (const std::length_error& e) {
    return report_failure(context, CORAY_ERROR_OUT_OF_MEMORY, std::string("too large: ") + e.what());
  } catch (const std::exception& e) {
    return report_failure(context, CORAY_ERROR_INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return report_failure(context, CORAY_ERROR_INTERNAL, "internal error: unknown exception");
  }
}

// Checks an output pointer argument.
template <class T>
inline void require_pointer(T* pointer, const char* argument) {
  if (!pointer) fail(CORAY_ERROR_INVALID_ARGUMENT, "%s is NULL", argument);
}

}  // namespace coray

// Owning wrappers for OpenCL objects: one reference each, released on destruction.
#pragma once

#include "cl/Error.hpp"

#include <utility>

namespace semshade::cl {

template <typename T, cl_int (*Release)(T)> class Handle {
  public:
    Handle() = default;
    explicit Handle(T object) : object_(object) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& other) noexcept : object_(std::exchange(other.object_, nullptr)) {}
    Handle& operator=(Handle&& other) noexcept {
        if (this != &other) {
            reset();
            object_ = std::exchange(other.object_, nullptr);
        }
        return *this;
    }
    ~Handle() { reset(); }

    void reset() {
        if (object_) Release(object_);
        object_ = nullptr;
    }
    T get() const { return object_; }
    explicit operator bool() const { return object_ != nullptr; }

  private:
    T object_ = nullptr;
};

using ContextHandle = Handle<cl_context, clReleaseContext>;
using QueueHandle = Handle<cl_command_queue, clReleaseCommandQueue>;
using ProgramHandle = Handle<cl_program, clReleaseProgram>;
using KernelHandle = Handle<cl_kernel, clReleaseKernel>;
using MemHandle = Handle<cl_mem, clReleaseMemObject>;
using EventHandle = Handle<cl_event, clReleaseEvent>;

} // namespace semshade::cl

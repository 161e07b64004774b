// OpenCL error reporting: every call is checked, and a failure names the call, the error
// code by name and the source line that made it.
#pragma once

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 300
#endif
#include <CL/cl.h>
#include <stdexcept>
#include <string>

namespace semshade::cl {

/// Name of an OpenCL error code, e.g. "CL_OUT_OF_RESOURCES"; "CL error -9999" when unknown.
std::string errorName(cl_int code);

class Error : public std::runtime_error {
  public:
    Error(const std::string& what, cl_int code) : std::runtime_error(what), code_(code) {}
    cl_int code() const { return code_; }

  private:
    cl_int code_;
};

[[noreturn]] void throwCallError(const char* call, cl_int code, const char* file, int line);

inline void check(cl_int code, const char* call, const char* file, int line) {
    if (code != CL_SUCCESS) throwCallError(call, code, file, line);
}

} // namespace semshade::cl

/// Wraps an OpenCL call returning cl_int: SEMSHADE_CL(clFinish(queue));
#define SEMSHADE_CL(call) ::semshade::cl::check((call), #call, __FILE__, __LINE__)
/// Checks the error out-parameter of an OpenCL create call after it returns.
#define SEMSHADE_CL_ERR(err, what) ::semshade::cl::check((err), what, __FILE__, __LINE__)

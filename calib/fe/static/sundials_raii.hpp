// RAII owners for the SUNDIALS C objects used by the static path (SUNDIALS 6.4: every object
// belongs to a SUNContext, which must outlive it; declare the context first so it is destroyed
// last). No raw new/delete anywhere: each handle is a unique_ptr with the library's destructor.
#pragma once

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace calib::fe::sundials {

struct ContextDeleter {
  void operator()(std::remove_pointer_t<SUNContext>* c) const {
    SUNContext ctx = c;
    SUNContext_Free(&ctx);
  }
};
struct VectorDeleter {
  void operator()(std::remove_pointer_t<N_Vector>* v) const { N_VDestroy(v); }
};
struct LinearSolverDeleter {
  void operator()(std::remove_pointer_t<SUNLinearSolver>* s) const { SUNLinSolFree(s); }
};
struct MatrixDeleter {
  void operator()(std::remove_pointer_t<SUNMatrix>* m) const { SUNMatDestroy(m); }
};
struct KinsolDeleter {
  void operator()(void* mem) const {
    void* m = mem;
    KINFree(&m);
  }
};

using Context = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using Vector = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using LinearSolver = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using Matrix = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using Kinsol = std::unique_ptr<void, KinsolDeleter>;

inline void check(int flag, const char* what) {
  if (flag < 0)
    throw std::runtime_error(std::string("SUNDIALS: ") + what + " failed (flag " +
                             std::to_string(flag) + ")");
}

inline Context make_context() {
  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  return Context(ctx);
}

inline Vector make_serial_vector(long n, SUNContext ctx) {
  N_Vector v = N_VNew_Serial(n, ctx);
  if (!v) throw std::runtime_error("SUNDIALS: N_VNew_Serial failed");
  return Vector(v);
}

}  // namespace calib::fe::sundials

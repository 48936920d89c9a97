// A thin, allocation-free-after-setup wrapper around one CVODES instance: integrate one mode of a
// hybrid system from (t0, y0) until a root of the event functions or a final time, optionally with
// forward sensitivities dy/dy0. Every SUNDIALS return code is checked and turned into a status.
// Created once per simulator and re-initialised at each mode start (CVodeReInit, CVodeSensReInit),
// so the stride map allocates nothing.
#pragma once

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <string>

namespace stridemap {

// CVODES Adams (nonstiff, variable order) or BDF (stiff), or ARKODE's explicit Runge-Kutta of order 8
// (Fehlberg 8(7), 13 stages); sensitivities come from CVODES in every case (ARKODE has no sensitivity module).
// kAdamsInline: the same Adams method as CVODES's, on fixed-size arrays (hybrid/adams_integrator.hpp).
enum class IntegratorMethod { kBDF, kAdams, kERK, kAdamsInline };

// The config value of a method (integrator.method).
inline const char* integrator_method_name(IntegratorMethod m) {
  return m == IntegratorMethod::kBDF ? "bdf" : m == IntegratorMethod::kERK ? "erk" : m == IntegratorMethod::kAdamsInline ? "adams_inline" : "adams";
}

struct IntegratorOptions {
  IntegratorMethod method = IntegratorMethod::kAdamsInline;  // chosen by measurement (bench/bench_stride_map.cpp)
  double rtol = 1e-10;
  double atol = 1e-10;
  long max_steps = 200000;
  int max_order = 0;  // 0: the method's default (12 Adams, 5 BDF)
};

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, sens_rhs_evals = 0, root_evals = 0, jac_evals = 0;
  void add(const IntegratorStats& o) {
    steps += o.steps;
    rhs_evals += o.rhs_evals;
    sens_rhs_evals += o.sens_rhs_evals;
    root_evals += o.root_evals;
    jac_evals += o.jac_evals;
  }
};

// What the hybrid simulator needs from an integrator: one mode at a time, roots with directions.
// Implemented by CvodesIntegrator and ArkodeErkIntegrator; one virtual call per mode, not per RHS.
class ModeIntegrator {
 public:
  enum class Status { kReachedTime, kRoot, kError };
  virtual ~ModeIntegrator() = default;
  virtual bool reinit(double t0, const double* y0, const double* S0 = nullptr) = 0;
  virtual Status advance(double tout, double& t, double* y) = 0;
  virtual const int* roots_found() const = 0;
  virtual IntegratorStats stats() const = 0;
  virtual const std::string& last_error() const = 0;
  virtual bool supports_sensitivities() const { return false; }
};

class CvodesIntegrator final : public ModeIntegrator {
 public:

  CvodesIntegrator(int n, int n_roots, CVRhsFn rhs, CVRootFn roots, const int* root_dirs, void* user_data,
                   const IntegratorOptions& opt);
  ~CvodesIntegrator();
  CvodesIntegrator(const CvodesIntegrator&) = delete;
  CvodesIntegrator& operator=(const CvodesIntegrator&) = delete;

  // Enables forward sensitivities with respect to the n initial conditions.
  void enable_sensitivities(CVSensRhsFn fS);
  bool sensitivities_enabled() const { return sens_; }
  // Turns sensitivity computation on or off for the following reinit (cheap).
  void set_sensitivities_active(bool on) { sens_active_ = on && sens_; }

  // Starts a mode at (t0, y0); with sensitivities, S0 is n x n column-major (nullptr: identity).
  bool reinit(double t0, const double* y0, const double* S0 = nullptr) override;
  // Integrates towards tout. On kRoot, `roots_found` tells which functions crossed.
  Status advance(double tout, double& t, double* y) override;
  const int* roots_found() const override { return root_info_; }
  bool supports_sensitivities() const override { return true; }
  // Sensitivities at the last returned time (n x n, column-major).
  bool sensitivities(double t, double* S);
  // Solution at a time within the last step (for dense output).
  bool interpolate(double t, double* y);
  IntegratorStats stats() const override;  // cumulative since the last reinit
  const std::string& last_error() const override { return error_; }
  int size() const { return n_; }

 private:
  bool check(int flag, const char* what);
  int n_, n_roots_;
  SUNContext ctx_ = nullptr;
  void* mem_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector* yS_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver LS_ = nullptr;
  SUNNonlinearSolver NLS_ = nullptr;
  SUNNonlinearSolver NLS_sens_ = nullptr;
  bool sens_ = false;
  bool sens_active_ = false;
  int root_info_[16] = {0};
  IntegratorOptions opt_;
  std::string error_;
  std::string sundials_message_;
};

// ARKODE explicit Runge-Kutta (ERKStep), Fehlberg 8(7); no sensitivities.
class ArkodeErkIntegrator final : public ModeIntegrator {
 public:
  ArkodeErkIntegrator(int n, int n_roots, CVRhsFn rhs, CVRootFn roots, const int* root_dirs, void* user_data,
                      const IntegratorOptions& opt);
  ~ArkodeErkIntegrator() override;
  ArkodeErkIntegrator(const ArkodeErkIntegrator&) = delete;
  ArkodeErkIntegrator& operator=(const ArkodeErkIntegrator&) = delete;
  bool reinit(double t0, const double* y0, const double* S0 = nullptr) override;
  Status advance(double tout, double& t, double* y) override;
  const int* roots_found() const override { return root_info_; }
  IntegratorStats stats() const override;
  const std::string& last_error() const override { return error_; }

 private:
  bool check(int flag, const char* what);
  int n_;
  CVRhsFn rhs_;
  SUNContext ctx_ = nullptr;
  void* mem_ = nullptr;
  N_Vector y_ = nullptr;
  int root_info_[16] = {0};
  std::string error_, sundials_message_;
};

}  // namespace stridemap

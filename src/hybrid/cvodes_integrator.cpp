// CVODES wrapper (see the header). Adams uses a fixed-point nonlinear solver (no Jacobian needed: the
// walking dynamics are not stiff); BDF uses Newton with a dense difference-quotient Jacobian.
#include "stridemap/hybrid/cvodes_integrator.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvodes/cvodes_ls.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace stridemap {

namespace {
// SUNDIALS prints errors to stderr by default; we keep the message and report a labelled outcome.
void keep_error(int, const char* module, const char* function, char* msg, void* user) {
  *static_cast<std::string*>(user) = std::string(module) + " " + function + ": " + msg;
}
}  // namespace

CvodesIntegrator::CvodesIntegrator(int n, int n_roots, CVRhsFn rhs, CVRootFn roots, const int* root_dirs,
                                   void* user_data, const IntegratorOptions& opt)
    : n_(n), n_roots_(n_roots), opt_(opt) {
  if (n_roots > 16) throw std::logic_error("too many root functions");
  if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
  y_ = N_VNew_Serial(n, ctx_);
  if (!y_) throw std::runtime_error("N_VNew_Serial failed");
  N_VConst(0.0, y_);
  // fused vector operations (one call for a linear combination): measured 2% faster for Adams
  N_VEnableFusedOps_Serial(y_, SUNTRUE);
  const bool adams = opt.method == IntegratorMethod::kAdams;
  mem_ = CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx_);
  if (!mem_) throw std::runtime_error("CVodeCreate failed");
  bool ok = check(CVodeInit(mem_, rhs, 0.0, y_), "CVodeInit") &&
            check(CVodeSetUserData(mem_, user_data), "CVodeSetUserData") &&
            check(CVodeSetErrHandlerFn(mem_, keep_error, &sundials_message_), "CVodeSetErrHandlerFn") &&
            check(CVodeSStolerances(mem_, opt.rtol, opt.atol), "CVodeSStolerances") &&
            check(CVodeSetMaxNumSteps(mem_, opt.max_steps), "CVodeSetMaxNumSteps");
  if (ok && opt.max_order > 0) ok = check(CVodeSetMaxOrd(mem_, opt.max_order), "CVodeSetMaxOrd");
  if (ok && adams) {
    NLS_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
    ok = NLS_ && check(CVodeSetNonlinearSolver(mem_, NLS_), "CVodeSetNonlinearSolver");
  } else if (ok) {
    A_ = SUNDenseMatrix(n, n, ctx_);
    LS_ = SUNLinSol_Dense(y_, A_, ctx_);
    ok = A_ && LS_ && check(CVodeSetLinearSolver(mem_, LS_, A_), "CVodeSetLinearSolver");
  }
  if (ok && n_roots > 0) {
    ok = check(CVodeRootInit(mem_, n_roots, roots), "CVodeRootInit") &&
         check(CVodeSetRootDirection(mem_, const_cast<int*>(root_dirs)), "CVodeSetRootDirection") &&
         check(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
  }
  if (!ok) throw std::runtime_error("CVODES set-up failed: " + error_);
}

CvodesIntegrator::~CvodesIntegrator() {
  if (yS_) N_VDestroyVectorArray(yS_, n_);
  if (mem_) CVodeFree(&mem_);
  if (NLS_) SUNNonlinSolFree(NLS_);
  if (NLS_sens_) SUNNonlinSolFree(NLS_sens_);
  if (LS_) SUNLinSolFree(LS_);
  if (A_) SUNMatDestroy(A_);
  if (y_) N_VDestroy(y_);
  if (ctx_) SUNContext_Free(&ctx_);
}

bool CvodesIntegrator::check(int flag, const char* what) {
  if (flag >= 0) return true;
  char* name = CVodeGetReturnFlagName(flag);  // malloc'd by SUNDIALS: ours to free
  error_ = std::string(what) + " failed: " + (name ? name : "unknown flag");
  std::free(name);
  return false;
}

void CvodesIntegrator::enable_sensitivities(CVSensRhsFn fS) {
  if (sens_) return;
  yS_ = N_VCloneVectorArray(n_, y_);
  for (int i = 0; i < n_; ++i) N_VConst(0.0, yS_[i]);
  bool ok = check(CVodeSensInit(mem_, n_, CV_STAGGERED, fS, yS_), "CVodeSensInit") &&
            check(CVodeSensEEtolerances(mem_), "CVodeSensEEtolerances") &&
            check(CVodeSetSensErrCon(mem_, SUNTRUE), "CVodeSetSensErrCon");
  if (ok && opt_.method == IntegratorMethod::kAdams) {
    // staggered corrector: one fixed-point solver over the n sensitivity vectors
    NLS_sens_ = SUNNonlinSol_FixedPointSens(n_, y_, 0, ctx_);
    ok = NLS_sens_ && check(CVodeSetNonlinearSolverSensStg(mem_, NLS_sens_), "CVodeSetNonlinearSolverSensStg");
  }
  if (!ok) throw std::runtime_error("CVODES sensitivity set-up failed: " + error_);
  sens_ = true;
  sens_active_ = true;
}

bool CvodesIntegrator::reinit(double t0, const double* y0, const double* S0) {
  std::memcpy(N_VGetArrayPointer(y_), y0, sizeof(double) * n_);
  if (!check(CVodeReInit(mem_, t0, y_), "CVodeReInit")) return false;
  if (sens_ && !sens_active_) return check(CVodeSensToggleOff(mem_), "CVodeSensToggleOff");
  if (sens_) {
    for (int j = 0; j < n_; ++j) {
      double* s = N_VGetArrayPointer(yS_[j]);
      for (int i = 0; i < n_; ++i) s[i] = S0 ? S0[j * n_ + i] : (i == j ? 1.0 : 0.0);
    }
    if (!check(CVodeSensReInit(mem_, CV_STAGGERED, yS_), "CVodeSensReInit")) return false;
  }
  return true;
}

CvodesIntegrator::Status CvodesIntegrator::advance(double tout, double& t, double* y) {
  const int flag = CVode(mem_, tout, y_, &t, CV_NORMAL);
  std::memcpy(y, N_VGetArrayPointer(y_), sizeof(double) * n_);
  if (flag == CV_ROOT_RETURN) {
    if (!check(CVodeGetRootInfo(mem_, root_info_), "CVodeGetRootInfo")) return Status::kError;
    return Status::kRoot;
  }
  if (flag < 0) {
    check(flag, "CVode");
    if (!sundials_message_.empty()) error_ += " (" + sundials_message_ + ")";
    return Status::kError;
  }
  return Status::kReachedTime;
}

bool CvodesIntegrator::sensitivities(double t, double* S) {
  double tret;
  if (!check(CVodeGetSens(mem_, &tret, yS_), "CVodeGetSens")) return false;
  (void)t;
  for (int j = 0; j < n_; ++j) std::memcpy(S + j * n_, N_VGetArrayPointer(yS_[j]), sizeof(double) * n_);
  return true;
}

bool CvodesIntegrator::interpolate(double t, double* y) {
  N_Vector tmp = N_VMake_Serial(n_, y, ctx_);
  const bool ok = check(CVodeGetDky(mem_, t, 0, tmp), "CVodeGetDky");
  N_VDestroy(tmp);
  return ok;
}

IntegratorStats CvodesIntegrator::stats() const {
  IntegratorStats s;
  CVodeGetNumSteps(mem_, &s.steps);
  CVodeGetNumRhsEvals(mem_, &s.rhs_evals);
  CVodeGetNumGEvals(mem_, &s.root_evals);
  if (sens_active_) CVodeGetSensNumRhsEvals(mem_, &s.sens_rhs_evals);
  if (opt_.method == IntegratorMethod::kBDF) CVodeGetNumLinRhsEvals(mem_, &s.jac_evals);
  return s;
}

ArkodeErkIntegrator::ArkodeErkIntegrator(int n, int n_roots, CVRhsFn rhs, CVRootFn roots, const int* root_dirs,
                                         void* user_data, const IntegratorOptions& opt)
    : n_(n), rhs_(rhs) {
  if (n_roots > 16) throw std::logic_error("too many root functions");
  if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
  y_ = N_VNew_Serial(n, ctx_);
  if (!y_) throw std::runtime_error("N_VNew_Serial failed");
  N_VConst(0.0, y_);
  // fused vector operations: the 13 stages' linear combinations in one call each, measured 13% faster
  N_VEnableFusedOps_Serial(y_, SUNTRUE);
  mem_ = ERKStepCreate(rhs, 0.0, y_, ctx_);
  if (!mem_) throw std::runtime_error("ERKStepCreate failed");
  bool ok = check(ERKStepSetUserData(mem_, user_data), "ERKStepSetUserData") &&
            check(ERKStepSetErrHandlerFn(mem_, keep_error, &sundials_message_), "ERKStepSetErrHandlerFn") &&
            check(ERKStepSStolerances(mem_, opt.rtol, opt.atol), "ERKStepSStolerances") &&
            check(ERKStepSetTableNum(mem_, ARKODE_FEHLBERG_13_7_8), "ERKStepSetTableNum") &&
            check(ERKStepSetMaxNumSteps(mem_, opt.max_steps), "ERKStepSetMaxNumSteps");
  if (ok && n_roots > 0)
    ok = check(ERKStepRootInit(mem_, n_roots, roots), "ERKStepRootInit") &&
         check(ERKStepSetRootDirection(mem_, const_cast<int*>(root_dirs)), "ERKStepSetRootDirection") &&
         check(ERKStepSetNoInactiveRootWarn(mem_), "ERKStepSetNoInactiveRootWarn");
  if (!ok) throw std::runtime_error("ARKODE set-up failed: " + error_);
}

ArkodeErkIntegrator::~ArkodeErkIntegrator() {
  if (mem_) ERKStepFree(&mem_);
  if (y_) N_VDestroy(y_);
  if (ctx_) SUNContext_Free(&ctx_);
}

bool ArkodeErkIntegrator::check(int flag, const char* what) {
  if (flag >= 0) return true;
  error_ = std::string(what) + " failed: flag " + std::to_string(flag);
  if (!sundials_message_.empty()) error_ += " (" + sundials_message_ + ")";
  return false;
}

bool ArkodeErkIntegrator::reinit(double t0, const double* y0, const double*) {
  std::memcpy(N_VGetArrayPointer(y_), y0, sizeof(double) * n_);
  return check(ERKStepReInit(mem_, rhs_, t0, y_), "ERKStepReInit");
}

ModeIntegrator::Status ArkodeErkIntegrator::advance(double tout, double& t, double* y) {
  const int flag = ERKStepEvolve(mem_, tout, y_, &t, ARK_NORMAL);
  std::memcpy(y, N_VGetArrayPointer(y_), sizeof(double) * n_);
  if (flag == ARK_ROOT_RETURN) {
    if (!check(ERKStepGetRootInfo(mem_, root_info_), "ERKStepGetRootInfo")) return Status::kError;
    return Status::kRoot;
  }
  if (flag < 0) {
    check(flag, "ERKStepEvolve");
    return Status::kError;
  }
  return Status::kReachedTime;
}

IntegratorStats ArkodeErkIntegrator::stats() const {
  IntegratorStats s;
  ERKStepGetNumSteps(mem_, &s.steps);
  ERKStepGetNumRhsEvals(mem_, &s.rhs_evals);
  ERKStepGetNumGEvals(mem_, &s.root_evals);
  return s;
}

}  // namespace stridemap

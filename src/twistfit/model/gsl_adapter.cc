// The GSL adapter of the model layer (declared in master_internal.h).
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_ellint.h>

#include <cmath>
#include <memory>

#include "master_internal.h"

namespace twistfit::model::gsl {
namespace {

void HandlerOff() {
  static const bool once = [] {
    gsl_set_error_handler_off();
    return true;
  }();
  (void)once;
}

double Value(int status, const gsl_sf_result& r) { return status == GSL_SUCCESS ? r.val : NAN; }

}  // namespace

double EllipticK(double k) {
  HandlerOff();
  gsl_sf_result r;
  return Value(gsl_sf_ellint_Kcomp_e(k, GSL_PREC_DOUBLE, &r), r);
}

double EllipticE(double k) {
  HandlerOff();
  gsl_sf_result r;
  return Value(gsl_sf_ellint_Ecomp_e(k, GSL_PREC_DOUBLE, &r), r);
}

double CarlsonRF(double x, double y, double z) {
  HandlerOff();
  gsl_sf_result r;
  return Value(gsl_sf_ellint_RF_e(x, y, z, GSL_PREC_DOUBLE, &r), r);
}

double CarlsonRD(double x, double y, double z) {
  HandlerOff();
  gsl_sf_result r;
  return Value(gsl_sf_ellint_RD_e(x, y, z, GSL_PREC_DOUBLE, &r), r);
}

Quadrature Integrate(const std::function<double(double)>& fn, double lo, double hi, double epsrel) {
  HandlerOff();
  constexpr std::size_t kLimit = 200;
  std::unique_ptr<gsl_integration_workspace, decltype(&gsl_integration_workspace_free)> ws(
      gsl_integration_workspace_alloc(kLimit), &gsl_integration_workspace_free);
  gsl_function F;
  F.function = [](double t, void* p) { return (*static_cast<const std::function<double(double)>*>(p))(t); };
  F.params = const_cast<std::function<double(double)>*>(&fn);
  double value = NAN, abserr = NAN;
  const int status =
      gsl_integration_qag(&F, lo, hi, 0.0, epsrel, kLimit, GSL_INTEG_GAUSS61, ws.get(), &value, &abserr);
  return {value, abserr, status == GSL_SUCCESS};
}

}  // namespace twistfit::model::gsl

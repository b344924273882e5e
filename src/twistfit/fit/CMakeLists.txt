# twistfit::fit — generic least-squares engine (Ceres) and its statistics (Eigen, GSL).
# Ceres and GSL stay private: the public headers include only the standard library and
# nlohmann/json (fit_json.h).
add_library(twistfit_fit least_squares.cc solve.cc gram.cc intervals.cc statistics.cc gsl_adapter.cc fit_json.cc)
add_library(twistfit::fit ALIAS twistfit_fit)
target_include_directories(twistfit_fit PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(twistfit_fit
  PUBLIC twistfit::common nlohmann_json::nlohmann_json
  PRIVATE Ceres::ceres Eigen3::Eigen GSL::gsl twistfit_warnings)

# twistfit::dem — contact parameters for DEM codes from a fit: the material mapping, the
# candidate twisting laws and their errors against the exact model, and one writer per code.
# Depends on model (the exact moment, Hertz) and common only.
add_library(twistfit_dem material.cc twist_laws.cc source.cc export.cc dem_json.cc writer_lammps.cc writers_other.cc)
add_library(twistfit::dem ALIAS twistfit_dem)
target_link_libraries(twistfit_dem PUBLIC twistfit::model twistfit::common nlohmann_json::nlohmann_json
  PRIVATE twistfit_warnings twistfit_flags)

# The dem layer: mapping and law errors (closed forms), the CLI, and LAMMPS itself (lmp).
twistfit_add_test(test_dem SOURCES test_dem.cc LIBS twistfit::dem)
twistfit_add_test(test_dem_cli CLI SOURCES test_dem_cli.cc LIBS nlohmann_json::nlohmann_json)
twistfit_add_test(test_dem_lammps CLI SOURCES test_dem_lammps.cc LIBS nlohmann_json::nlohmann_json)

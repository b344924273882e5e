# The batch layer's pieces (hash, manifest, statistics, store) and, driving the built binary,
# `twistfit batch` / `merge` end to end (generated exports, broken files, SIGKILL, shards).
twistfit_add_test(test_batch_lib SOURCES test_batch_lib.cc LIBS twistfit::batch)
twistfit_add_test(test_batch_slip SOURCES test_batch_slip.cc LIBS twistfit::batch)
twistfit_add_test(test_batch_cli CLI SOURCES test_batch_cli.cc LIBS twistfit::analysis SQLite::SQLite3)
if(TARGET test_batch_cli)
  target_include_directories(test_batch_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/analysis ${PROJECT_SOURCE_DIR}/tests/cli)
endif()

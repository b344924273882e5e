# twistfit::batch — many samples: manifest, thread pool, the SQLite results store, summaries and
# group statistics. Depends on analysis (the per-sample fit) and SQLite (libsqlite3-dev).
add_library(twistfit_batch sha256.cc result.cc command.cc command_util.cc fit_command.cc slip_command.cc manifest.cc store.cc runner.cc
  group_stats.cc summary.cc)
add_library(twistfit::batch ALIAS twistfit_batch)
target_link_libraries(twistfit_batch PUBLIC twistfit::analysis nlohmann_json::nlohmann_json
  PRIVATE SQLite::SQLite3 Threads::Threads twistfit_warnings)
